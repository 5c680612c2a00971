"""The slip tyre (thesis 7.2.1) on the multibody wheels, and the rear-wheel speed controller.

Each wheel (``manoeuvres/tyres/wheels.py``) carries the whole tyre as one load: the vertical load
from the
disc's penetration into the ground on the tyre's radial rate (as the rolling disc; computed here
because exudyn's disc output is not current inside a load function) and the horizontal forces of
the vehicle's tyre law (``model/tyre_law.TyreLaw``; the Pacejka Magic Formula of ``model/tyre.py``,
*Tire and Vehicle Dynamics*, 3rd ed., Sec. 4.3.2, combined slip, unless its file names another)
from the wheel's state: contact axes from the spin axis and the road
normal, slip ratio and slip angle from the wheel-centre velocity and the spin (``slip_quantities``,
regularised below ``v_low``), inclination from the axis. They act at the contact point: an
exudyn force and torque load on the wheel centre, F = F_x x + F_y y and M = (p - c) x F + M_z z.
exudyn differentiates the loads numerically for the implicit solver
(``computeLoadsJacobian = 2``): without it a tyre's slip stiffness (tens of kN per unit slip on a
wheel of 0.2 kg m^2) makes the Newton iteration diverge.

The four tyres are evaluated together, once per system state (:class:`SlipTyres`): every
Newton residual calls the eight loads (force and torque per wheel) in the same state, and one
wheel's law on floats (``TyreLaw.wheel_forces``) costs a tenth of one vectorised evaluation
(numpy's per-call overhead dominates arrays of four); the state is recognised by the system's
coordinates and velocities.

The **speed controller** stands in for the engine and an open differential: a drive torque
T = T_ff + K_p (v_target - v) + K_i integral(v_target - v) dt, split equally between the rear
wheels and reacted by the chassis (a torque on its floating frame), with v the chassis's forward
speed, the feed-forward T_ff = m a_target r during the speed ramp, K_p = m r / tau and
K_i = K_p / tau_i (m the car's mass, r the tyre radius).
"""

from __future__ import annotations

import math
from collections import OrderedDict
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ...model.tyre import contact_axes, rolling_speed, slip_quantities
from ...model.tyre_law import TyreLaw
from ...mbd.vehicle import VehicleMBD
from .wheels import Wheel

DOWN = np.array([0.0, 0.0, 1.0])
RECENT = 16        # states kept by SlipTyres (a wheel's Jacobian: 12 perturbed states + 1)


@dataclass(frozen=True)
class SpeedController:
    """PI speed control by the rear-wheel torque (module docstring); ``tau`` and
    ``integral_time`` in s."""

    tau: float = 0.5
    integral_time: float = 2.0


def _state(mbs, node):
    import exudyn as exu

    out = exu.OutputVariableType
    return (np.asarray(mbs.GetNodeOutput(node, out.Position)),
            np.asarray(mbs.GetNodeOutput(node, out.Velocity)),
            np.asarray(mbs.GetNodeOutput(node, out.RotationMatrix)).reshape(3, 3),
            np.asarray(mbs.GetNodeOutput(node, out.AngularVelocity)))


@dataclass
class ContactState:
    """One tyre's contact, arrays over samples: ``force``/``moment`` on the wheel centre
    (global), the load ``fz``, the law's ``fx``, ``fy`` (SAE contact axes), the slips
    and the contact ``point``."""

    force: np.ndarray
    moment: np.ndarray
    fz: np.ndarray
    fx: np.ndarray
    fy: np.ndarray
    kappa: np.ndarray
    alpha: np.ndarray
    point: np.ndarray
    heading: np.ndarray


def _cross(a, b):
    """a x b over the last axis of (n, 3) arrays (np.cross costs ~15 us a call on small
    arrays; this is a tenth)."""
    a0, a1, a2 = a[:, 0], a[:, 1], a[:, 2]
    b0, b1, b2 = b[:, 0], b[:, 1], b[:, 2]
    return np.stack([a1 * b2 - a2 * b1, a2 * b0 - a0 * b2, a0 * b1 - a1 * b0], axis=1)


@dataclass(frozen=True)
class WheelSet:
    """The contact parameters of several wheels, arrays (n,), for one evaluation of all:
    tyre ``radius`` (m), ``ground_z`` (m), radial ``stiffness`` (N/m) and ``damping``
    (N s/m); a :class:`~chassisfe.manoeuvres.tyres.wheels.Wheel` has the same fields (scalars)."""

    radius: np.ndarray
    ground_z: np.ndarray
    stiffness: np.ndarray
    damping: np.ndarray

    @classmethod
    def of(cls, wheels) -> "WheelSet":
        return cls(*(np.array([getattr(w, k) for w in wheels], float)
                     for k in ("radius", "ground_z", "stiffness", "damping")))


def contact_forces(tyre: TyreLaw, wheel: Wheel | WheelSet, c, v, R, om,
                   v_low: float = 1.0) -> ContactState:
    """The slip tyre's forces from wheel-centre positions ``c``, velocities ``v``, rotation
    matrices ``R`` (local z the spin axis) and angular velocities ``om`` (arrays (..., 3));
    ``wheel`` one wheel (its samples over time) or a :class:`WheelSet` (one row each).

    Vertical: the lowest point of the disc of radius r in the wheel plane, p = c + r d, pushed
    into the flat ground by pen = p_z - z_ground, F_z = max(k pen + c_d pen', 0) with the tyre's
    radial rate and damping (pen' the vertical velocity of p). Horizontal: the tyre's law
    (``TyreLaw.forces``) at F_z with ``slip_quantities`` of the wheel centre."""
    c, v, om = (np.atleast_2d(np.asarray(a, float)) for a in (c, v, om))
    R = np.asarray(R, float).reshape(-1, 3, 3)
    radius = np.reshape(np.asarray(wheel.radius, float), (-1, 1))
    axis = R[:, :, 2]
    x, y, gamma = contact_axes(axis, DOWN)
    down = DOWN[None] - axis[:, 2:3] * axis                 # DOWN minus its part along the axis
    arm = radius * down / np.sqrt(np.einsum("ni,ni->n", down, down))[:, None]
    p = c + arm
    pen = p[:, 2] - np.asarray(wheel.ground_z, float)
    rate = v[:, 2] + _cross(om, arm)[:, 2]
    fz = np.where(pen > 0, np.maximum(np.asarray(wheel.stiffness, float) * pen
                                      + np.asarray(wheel.damping, float) * rate, 0.0), 0.0)
    s = slip_quantities(v, rolling_speed(om, axis), radius[:, 0], x, y, gamma, v_low)
    f = tyre.forces(fz, s.kappa, s.alpha, s.gamma)
    on = fz > 0
    fx, fy = np.where(on, f.fx, 0.0), np.where(on, f.fy, 0.0)
    F = fx[:, None] * x + fy[:, None] * y - fz[:, None] * DOWN[None]
    M = _cross(arm, F)
    M[:, 2] += np.where(on, f.mz, 0.0)
    return ContactState(F, M, fz, fx, fy, s.kappa, s.alpha, p, x)


def wheel_contact(tyre: TyreLaw, radius: float, ground_z: float, stiffness: float,
                  damping: float, c, v, R, om, v_low: float = 1.0):
    """:func:`contact_forces` of one wheel in one state, on Python floats (``c``, ``v``,
    ``om`` 3 floats, ``R`` the 9 of the rotation matrix row by row): the same geometry, slips
    and the law's ``wheel_forces``, without numpy's per-call overhead
    (a tenth of the time on four wheels; tests/test_slip_tyre_loads.py checks both agree to
    round-off). Returns the force and the moment on the wheel centre (global, 3 floats)."""
    ax, ay, az = R[2], R[5], R[8]                          # spin axis: local z
    na = math.sqrt(ax * ax + ay * ay + az * az)
    ux, uy, uz = ax / na, ay / na, az / na
    # heading x = a x DOWN (DOWN = +z), y = DOWN x x, inclination arcsin(a . DOWN)
    hx, hy = uy, -ux
    nh = math.sqrt(hx * hx + hy * hy)
    hx, hy = hx / nh, hy / nh
    yx, yy = -hy, hx
    gamma = math.asin(min(1.0, max(-1.0, uz)))
    # lowest point of the disc: DOWN minus its part along the (unnormalised) axis, as
    # contact_forces
    dx, dy, dz = -az * ax, -az * ay, 1.0 - az * az
    nd = math.sqrt(dx * dx + dy * dy + dz * dz)
    rx, ry, rz = radius * dx / nd, radius * dy / nd, radius * dz / nd
    pen = c[2] + rz - ground_z
    rate = v[2] + (om[0] * ry - om[1] * rx)
    fz = max(stiffness * pen + damping * rate, 0.0) if pen > 0 else 0.0
    if fz > 0:
        omega = -(om[0] * ux + om[1] * uy + om[2] * uz)
        vx, vy = v[0] * hx + v[1] * hy, v[0] * yx + v[1] * yy
        speed = math.sqrt(vx * vx + v_low * v_low)
        fx, fy, mz = tyre.wheel_forces(fz, (radius * omega - vx) / speed,
                                         math.atan2(vy, speed), gamma)
    else:
        fx = fy = mz = 0.0
    Fx, Fy, Fz = fx * hx + fy * yx, fx * hy + fy * yy, -fz
    return ((Fx, Fy, Fz),
            (ry * Fz - rz * Fy, rz * Fx - rx * Fz, rx * Fy - ry * Fx + mz))


class SlipTyres:
    """The slip tyres of all wheels as loads (module docstring): evaluated together once per
    system state, each wheel's force and torque load reading its row; zero until
    ``active``."""

    def __init__(self, tyre: TyreLaw, wheels: dict[str, Wheel], v_low: float = 1.0):
        self.tyre, self.v_low = tyre, v_low
        self.corners = tuple(wheels)
        self.nodes = [w.node for w in wheels.values()]
        self.params = WheelSet.of(wheels.values())
        self._wheel_params = [(float(w.radius), float(w.ground_z), float(w.stiffness),
                               float(w.damping)) for w in wheels.values()]
        self.active = False
        self.evaluations = 0
        self._zero = np.zeros(3)
        self._recent: OrderedDict[bytes, tuple[np.ndarray, np.ndarray]] = OrderedDict()

    def forces(self, mbs, j: int) -> tuple[np.ndarray, np.ndarray]:
        """Force and moment (global, on the wheel centre) of wheel ``j`` in the current state.
        The last ``RECENT`` states are kept: exudyn differentiates the force and the torque
        load of a wheel one after the other through the same perturbed states."""
        if not self.active:
            return self._zero, self._zero
        sd = mbs.systemData
        key = sd.GetODE2Coordinates().tobytes() + sd.GetODE2Coordinates_t().tobytes()
        value = self._recent.get(key)
        if value is None:
            value = self._recent[key] = self._evaluate(mbs)
            if len(self._recent) > RECENT:
                self._recent.popitem(last=False)
            self.evaluations += 1
        return value[0][j], value[1][j]

    def _evaluate(self, mbs) -> tuple[np.ndarray, np.ndarray]:
        """Forces and moments (4, 3) of all wheels in the current state (:func:`wheel_contact`
        per wheel)."""
        import exudyn as exu

        out, get = exu.OutputVariableType, mbs.GetNodeOutput
        F, M = [], []
        for node, (r, z, k, d) in zip(self.nodes, self._wheel_params):
            c, v, R, om = (np.ravel(get(node, var)).tolist() for var in (
                out.Position, out.Velocity, out.RotationMatrix, out.AngularVelocity))
            f, m = wheel_contact(self.tyre, r, z, k, d, c, v, R, om, v_low=self.v_low)
            F.append(f)
            M.append(m)
        return np.array(F), np.array(M)


def add_slip_tyres(vm: VehicleMBD, wheels: dict[str, Wheel], tyre: TyreLaw,
                   v_low: float = 1.0) -> SlipTyres:
    """The tyre law's force and torque load on every wheel (zero until the tyres are on)."""
    import exudyn.itemInterface as eii

    tyres = SlipTyres(tyre, wheels, v_low)
    for j, w in enumerate(wheels.values()):
        vm.mbs.AddLoad(eii.LoadForceVector(
            markerNumber=w.marker, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, j=j: tyres.forces(mbs, j)[0]))
        vm.mbs.AddLoad(eii.LoadTorqueVector(
            markerNumber=w.marker, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, j=j: tyres.forces(mbs, j)[1]))
    return tyres


class TorqueDrive(Protocol):
    """A wheel torque controller (SpeedDrive, drivers.SlipRatioDrive, a logging wrapper)."""

    def torque(self, mbs, t: float) -> float: ...


class SpeedDrive:
    """The controller's state and its torque at time t (module docstring)."""

    def __init__(self, vm: VehicleMBD, controller: SpeedController, target, accel, radius,
                 mass: float):
        self.vm, self.target, self.accel = vm, target, accel
        self.radius, self.mass = radius, mass
        self.kp = mass * radius / controller.tau
        self.ki = self.kp / controller.integral_time
        self.t_last: float | None = None
        self.e_last, self.integral = 0.0, 0.0
        self.active = False

    def speed(self, mbs) -> float:
        _, v, R, _ = _state(mbs, self.vm.chassis_node)
        return float(v @ R[:, 0])

    def torque(self, mbs, t: float) -> float:
        if not self.active:
            return 0.0
        e = self.target(t) - self.speed(mbs)
        if self.t_last is not None and t > self.t_last:   # a new step: integrate the last one
            self.integral += self.e_last * (t - self.t_last)
        self.t_last, self.e_last = t, e
        return self.mass * self.accel(t) * self.radius + self.kp * e + self.ki * self.integral


def couple_drive_to_chassis(vm: VehicleMBD, wheel_loads) -> None:
    """Tell exudyn that the drive torques on the wheels (``add_rear_drive``'s loads) depend on
    the chassis's coordinates (the controller reads the chassis's forward speed), after
    ``Assemble``: exudyn differentiates a load only by its own marker's coordinates, and
    without the chassis's the Newton matrix missed the speed loop's -K_p dv."""
    sd = vm.mbs.systemData
    chassis = list(sd.GetNodeLTGODE2(vm.chassis_node))
    for load in wheel_loads:
        sd.AddODE2LoadDependencies(load, chassis)


def add_rear_drive(vm: VehicleMBD, wheels: dict[str, Wheel], drive: TorqueDrive,
                   driven: tuple[str, ...]) -> list[int]:
    """Half the controller's torque on each driven wheel about its spin axis (forward), the
    sum reacted on the chassis's floating frame; returns the wheels' torque loads. The
    reaction is logged per time step in ``vm.user['frame_torques']`` (the standard history
    ``frame_torque``, ``manoeuvres/records.py``: no pickup carries it, so a load case must)."""
    import exudyn.itemInterface as eii

    mbs = vm.mbs
    share = 1.0 / len(driven)

    def axis(mbs, c):
        _, _, R, _ = _state(mbs, wheels[c].node)
        return R[:, 2]
    loads = []
    for c in driven:
        def wheel_torque(mbs, t, load, c=c):
            return -share * drive.torque(mbs, t) * axis(mbs, c)   # forward: about -axis
        loads.append(mbs.AddLoad(eii.LoadTorqueVector(
            markerNumber=wheels[c].marker, loadVector=[0, 0, 0],
            loadVectorUserFunction=wheel_torque)))
    frame = mbs.AddMarker(eii.MarkerNodeRigid(nodeNumber=vm.chassis_node))
    log: list[tuple[float, np.ndarray]] = []       # (t, torque on the frame), the last per t
    vm.user.setdefault("frame_torques", []).append(log)

    def reaction(mbs, t, load):
        a = np.mean([axis(mbs, c) for c in driven], axis=0)
        value = drive.torque(mbs, t) * a
        if log and t <= log[-1][0] + 1e-12:
            log[-1] = (float(t), value)
        else:
            log.append((float(t), value))
        return value
    mbs.AddLoad(eii.LoadTorqueVector(markerNumber=frame, loadVector=[0, 0, 0],
                                     loadVectorUserFunction=reaction))
    return loads
