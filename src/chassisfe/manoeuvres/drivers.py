"""The drivers of the critical manoeuvres on the slip tyre: brakes, a traction (slip-ratio)
controller and a steering controller. Every force they make enters at the contact patches:
the brake torque acts on the wheel about its spin axis and is reacted on its upright (the
caliper), so the braking force reaches the chassis through the upright, the arms and the
pickups; the drive torque acts on the rear wheels and is reacted on the chassis's floating
frame (engine and differential, as ``tyre_force.add_rear_drive``); the steering moves the rack
(the steering hold's offset, ``vm.user['rack']``).

- :func:`add_brakes`: the brake torque of a :class:`~chassisfe.manoeuvres.tyres.force.SpeedDrive`
  following a decreasing speed (T_brake = max(0, -T), with T = m a r + K_p e + K_i int e the
  controller's torque: the feed-forward m a r of the target deceleration a plus a PI correction
  on the speed error against the target speed ramp), split by the front share ``bias`` between
  the axles and equally left and right; a friction torque, which fades as a wheel stops
  (:func:`friction_share`): a locked wheel stays locked, it is not turned backwards.
- :class:`SlipRatioDrive`: the rear drive torque that holds the rear tyres' mean slip ratio at
  a target (the tyre law's peak): T = r sum F_x(F_z, kappa*) + K_p e + K_i int e, the
  feed-forward the tyres' force at the target slip at their current loads, e = kappa* - kappa,
  limited to ``max_torque`` (the engine).
- :class:`YawRateSteering`: rack travel = the feed-forward travel (Eq. 6.4 through the steering
  calibration) + a PI correction of the steer on the yaw-rate error against v / R (v the
  chassis's measured speed), delta_c = K (l / v) e + (K / T_i) int (l / v) e dt, turned into
  rack travel by the calibration's slope: the path's radius held.

The controllers sample the state once per time step (the first call at a new time) and hold
their output for the step: a constant load or offset within the Newton iteration, as a
digital controller does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model.tyre_law import TyreLaw
from .tyres.force import TorqueDrive, _state, contact_forces
from ..mbd.vehicle import VehicleMBD
from .tyres.wheels import Wheel


def add_brakes(vm: VehicleMBD, wheels: dict[str, Wheel], drive: TorqueDrive, bias: float,
               axle_of: dict[str, str]) -> dict[str, float]:
    """Brake torque on every wheel (module docstring), reacted on its upright; returns each
    corner's share of the total torque."""
    import exudyn.itemInterface as eii

    mbs = vm.mbs
    n = {a: sum(1 for c in wheels if axle_of[c] == a) for a in ("front", "rear")}
    share = {c: (bias if axle_of[c] == "front" else 1.0 - bias) / n[axle_of[c]]
             for c in wheels}

    def brake(mbs, t, c):
        total = max(0.0, -drive.torque(mbs, t))
        _, _, R, om = _state(mbs, wheels[c].node)
        axis = R[:, 2]                                 # forward rolling is about -axis
        return share[c] * total * friction_share(-float(om @ axis)) * axis
    for c, w in wheels.items():
        caliper = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=w.upright,
                                                    localPosition=[0.0, 0.0, 0.0]))
        mbs.AddLoad(eii.LoadTorqueVector(
            markerNumber=w.marker, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, c=c: brake(mbs, t, c)))
        mbs.AddLoad(eii.LoadTorqueVector(
            markerNumber=caliper, loadVector=[0, 0, 0],
            loadVectorUserFunction=lambda mbs, t, load, c=c: -brake(mbs, t, c)))
    return share


LOCK_SPIN = 0.5     # rad/s: the spin below which a brake's friction torque fades (0.12 m/s)


def friction_share(spin: float) -> float:
    """The share of its torque a brake applies to a wheel spinning forward at ``spin`` (rad/s):
    a friction torque, against the spin and none at rest, spin / sqrt(spin^2 + LOCK_SPIN^2)
    (1 - 8e-5 at the 40 rad/s of 10 m/s). A constant torque kept turning a locked wheel
    backwards: on examples/deck_table's 1 g braking the rear rims ran backwards at up to 3.8
    times the car's speed, and their angular momentum pitched the car."""
    return spin / float(np.hypot(spin, LOCK_SPIN))


def peak_slip_ratio(tyre: TyreLaw, fz: float) -> tuple[float, float]:
    """The slip ratio of the largest pure longitudinal force at load ``fz`` (N) and that force
    (N): the law scanned on a fine grid of kappa in (0, 1], refined once."""
    k = np.linspace(1e-4, 1.0, 2001)
    f = tyre.forces(fz, k, 0.0).fx
    i = int(np.argmax(f))
    k = np.linspace(k[max(i - 1, 0)], k[min(i + 1, len(k) - 1)], 2001)
    f = tyre.forces(fz, k, 0.0).fx
    i = int(np.argmax(f))
    return float(k[i]), float(f[i])


class SlipRatioDrive:
    """Rear drive torque holding the driven wheels' mean slip ratio at ``kappa`` (module
    docstring); ``tau`` (s) the slip loop's time constant: K_p = J V / (r tau) with J the
    driven wheels' spin inertia and V = sqrt(V_x^2 + v_low^2) their speed now (the slip's
    denominator: the loop stays as fast as the car speeds up); ``integral_time`` (s)."""

    def __init__(self, vm: VehicleMBD, wheels: dict[str, Wheel], driven, tyre, kappa: float,
                 v_low: float, max_torque: float, tau: float = 0.05,
                 integral_time: float = 0.1):
        self.vm, self.wheels, self.driven, self.tyre = vm, wheels, tuple(driven), tyre
        self.kappa, self.v_low, self.max_torque = kappa, v_low, max_torque
        self.radius = float(np.mean([wheels[c].radius for c in driven]))
        self.inertia = sum(wheels[c].spin_inertia for c in driven)
        self.tau, self.integral_time = tau, integral_time
        self.active = False
        self.t_last, self.e_last, self.integral, self.value = None, 0.0, 0.0, 0.0
        self.saturated: list[float] = []

    def slips(self, mbs) -> tuple[np.ndarray, np.ndarray, float]:
        """Slip ratios and loads of the driven wheels now, and their mean speed V (m/s)."""
        k, fz, v = [], [], []
        for c in self.driven:
            state = _state(mbs, self.wheels[c].node)
            cs = contact_forces(self.tyre, self.wheels[c], *state, v_low=self.v_low)
            k.append(cs.kappa[0])
            fz.append(cs.fz[0])
            v.append(float(np.hypot(state[1] @ cs.heading[0], self.v_low)))
        return np.array(k), np.array(fz), float(np.mean(v))

    def torque(self, mbs, t: float) -> float:
        if not self.active:
            return 0.0
        if self.t_last is None or t > self.t_last + 1e-12:        # a new step: sample
            kappa, fz, speed = self.slips(mbs)
            kp = self.inertia * speed / (self.radius * self.tau)
            e = self.kappa - float(kappa.mean())
            if self.t_last is not None:
                self.integral += kp * self.e_last * (t - self.t_last) / self.integral_time
            ff = self.radius * float(np.sum(self.tyre.forces(fz, self.kappa, 0.0).fx))
            value = ff + kp * e + self.integral
            if value > self.max_torque or value < 0:
                self.integral -= (kp * self.e_last * (t - self.t_last) / self.integral_time
                                  if self.t_last else 0.0)
                if value > self.max_torque:
                    self.saturated.append(float(t))
            self.value = float(np.clip(value, 0.0, self.max_torque))
            self.t_last, self.e_last = t, e
        return self.value


@dataclass(frozen=True)
class SteeringGains:
    """The steering controller's proportional gain (rad of steer per rad of heading error
    over l / v), integral time (s) and the time constant of the first-order filter on the
    measured yaw rate (s; the flexible chassis's frame carries its vibrations)."""

    gain: float = 0.8
    integral_time: float = 0.25
    filter_time: float = 0.05


class YawRateSteering:
    """The rack travel (m) at time t (module docstring): ``feed_forward(t)`` (m), the target
    curvature ``curvature(t)`` (1/m, signed: + right), ``slope`` the calibration's d delta /
    d rack (rad/m), ``wheelbase`` (m); active from ``t_on`` (s)."""

    def __init__(self, vm: VehicleMBD, feed_forward, curvature, slope: float, wheelbase: float,
                 gains: SteeringGains, t_on: float):
        self.vm, self.ff, self.curvature, self.slope = vm, feed_forward, curvature, slope
        self.wheelbase, self.gains, self.t_on = wheelbase, gains, t_on
        self.t_last, self.e_last, self.integral, self.correction = None, 0.0, 0.0, 0.0
        self.rate = None                                # the filtered yaw rate
        self.log: list[tuple[float, float]] = []       # (t, rack travel) per step

    def rack_at(self, t):
        """The rack travel as run (m), from the log; the feed-forward before it."""
        if not self.log or t < self.log[0][0]:
            return float(self.ff(t))
        a = np.array(self.log)
        return float(np.interp(t, a[:, 0], a[:, 1]))

    def yaw_rate_error(self, mbs, t: float) -> tuple[float, float]:
        """(v / R - r, v): target yaw rate of the measured speed minus the measured one
        (filtered, ``SteeringGains.filter_time``)."""
        _, v, R, om = _state(mbs, self.vm.chassis_node)
        speed = max(float(np.hypot(v[0], v[1])), 0.5)
        if self.rate is None or self.t_last is None:
            self.rate = float(om[2])
        else:
            k = min(1.0, (t - self.t_last) / self.gains.filter_time)
            self.rate += k * (float(om[2]) - self.rate)
        return self.curvature(t) * speed - self.rate, speed

    def __call__(self, t: float) -> float:
        if t < self.t_on:
            return float(self.ff(t))
        if self.t_last is None or t > self.t_last + 1e-12:
            e, speed = self.yaw_rate_error(self.vm.mbs, t)
            e *= self.wheelbase / speed                       # a steer-angle error (rad)
            if self.t_last is not None:
                self.integral += self.e_last * (t - self.t_last)
            g = self.gains
            self.correction = g.gain * (e + self.integral / g.integral_time)
            self.t_last, self.e_last = t, e
            self.log.append((float(t), float(self.ff(t)) + self.correction / self.slope))
        return float(self.ff(t)) + self.correction / self.slope
