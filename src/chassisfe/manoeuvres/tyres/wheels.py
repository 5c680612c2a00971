"""Spinning wheels for the multibody vehicle: the rolling tyre of the thesis (3.5.2, 6.2.2) and
the carrier of the slip tyre (``manoeuvres/tyres/force.py``).

Each corner gets a **wheel** body at its wheel centre on a spindle (a revolute joint to the
upright about the design spin axis, the thesis's JOIN + REVOLUTE, Fig. 3.25). The wheel takes the
axle's ``wheel_mass`` out of the upright body (the FE spreads upright + wheel mass over the
upright's nodes; the upright keeps the rest at the same centre, its inertia scaled), with the
inertia of a wheel and tyre: spin ``m (k r)^2`` with the radius of gyration ``k r`` (``k`` =
``spin_gyration``, 0.7 by default: most of a tyre's mass is in its tread and belts), half that
about a diameter.

The contact with the flat ground (SAE z = the ground nodes' height, normal up = -z) is exudyn's
penalty rolling disc (``ObjectConnectorRollingDiscPenalty``): a rigid disc of the tyre's radius
whose penetration is resisted by the tyre's radial stiffness and damping (so the car stands on
the same vertical tyre rate as on the connector tyre), with regularised Coulomb friction mu in
both directions (``dryFrictionProportionalZone``: the slip velocity at which the full mu F_n is
reached; a linear zone, which keeps the implicit Jacobian constant while the tyre grips).

Each wheel has two coordinate constraints on its spin relative to the upright: a **lock**
(position level, for the static settle: a free spin would make the settle singular) and a
**drive** (velocity level, ``vm.user['wheel_omega'][corner](t)``, rad/s; Eq. 6.10 omega = v / r).
Everything is created switched off except the lock; :func:`switch_to_wheels` turns the
connector tyres off and the contacts on once the car has settled (exudyn cannot settle a rolling
disc statically: its static solve is singular).

Spin sign: the wheel's spin coordinate is about its axis taken towards +y (both sides), so
forward rolling (x forward, z down) is a negative spin rate, omega_y = -v / r.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...errors import InputError
from ...model.suspension import SPIN_GYRATION
from ...mbd.vehicle import DOF_NAMES, VehicleMBD

UP = np.array([0.0, 0.0, -1.0])              # ground normal (SAE z down)
MAX_YAW = np.radians(80.0)                   # turn angle limit on wheels (``_frame``)
# The spindle's revolute joint takes the wheel as its first body (docs/multibody.md, "Joint
# order of the spindle"): exudyn keeps the first marker's z axis normal to the second marker's
# x and y axes, so with the wheel second those axes spin and the constraint rows turn every
# step. False restores the old order [upright, wheel] (same physics, for benchmarks/turn_speed.py).
WHEEL_FIRST = True


@dataclass(frozen=True)
class WheelOptions:
    """``mu``: friction coefficient of the rolling tyre's disc (both directions; the slip tyre
    switches the discs off and carries its own contact); ``slip_zone`` (m/s): slip velocity of
    full friction; ``spin_gyration``: spin radius of gyration / tyre radius."""

    mu: float = 1.0
    slip_zone: float = 0.05
    spin_gyration: float = SPIN_GYRATION


@dataclass
class Wheel:
    corner: str
    body: int
    node: int
    radius: float
    axis: np.ndarray            # spin axis (global, reference), towards +y
    centre: np.ndarray          # reference wheel centre (m)
    mass: float
    spin_inertia: float
    contact: int
    lock: int
    drive: int
    marker: int                 # MarkerBodyRigid at the wheel centre
    upright: int                # upright body (object number)
    ground_z: float = 0.0       # ground plane (SAE z, m)
    stiffness: float = 0.0      # tyre radial rate (N/m) and damping (N s/m)
    damping: float = 0.0
    data: int = -1              # the rolling disc's data node (gap and slip of the last step)


def _frame(axis: np.ndarray) -> np.ndarray:
    """Wheel body axes (columns): heading in the ground plane, their normal, the spin axis
    (local z: with Tait-Bryan xyz rotation coordinates the spin is the last angle, so a wheel
    with an axisymmetric inertia spins linearly in its coordinate; Euler parameters made the
    Newton iteration take twice the iterations on a small car and slid the wheels at the switch
    on the flexible one). The price: the car's yaw is the middle angle, singular at 90 deg, so
    a turn on wheels is limited to ``MAX_YAW``."""
    heading = np.cross(UP, axis)
    heading /= np.linalg.norm(heading)
    return np.column_stack([heading, np.cross(axis, heading), axis])


def add_wheels(vm: VehicleMBD, options: WheelOptions = WheelOptions()) -> dict[str, Wheel]:
    """A wheel at every corner of ``vm`` (module docstring), before ``mbs.Assemble``; the wheel
    masses move from the upright bodies to the wheels (``vm.layout.bodies`` updated, so the
    settle checks the mass and centre of mass as simulated: the total mass stays, the centre
    of mass moves by the few mm the wheel's mass moves from the upright's centre to the wheel
    centre)."""
    import exudyn as exu
    import exudyn.itemInterface as eii
    from exudyn.rigidBodyUtilities import RigidBodyInertia

    mbs, s = vm.mbs, vm.fe.suspension
    gravity = list(map(float, vm.options.gravity))
    ground = mbs.AddObject(eii.ObjectGround())
    coord_ground = mbs.AddMarker(eii.MarkerNodeCoordinate(
        nodeNumber=mbs.AddNode(eii.NodePointGround()), coordinate=0))
    vm.user.setdefault("wheel_omega", {})
    wheels = {}
    for corner in s.corners:
        c = corner.name
        axle = s.axles[corner.axle]
        r, m_w = float(axle.tyre.radius), float(axle.wheel_mass)
        up_name = f"{c}.UPRIGHT"
        up_obj, _ = vm.bodies[up_name]
        up = vm.layout.bodies[up_name]
        if not 0 < m_w < up.mass:
            raise InputError(f"corner {c}: a spinning wheel needs wheel_mass_kg > 0 and below "
                             f"the upright body's {up.mass:.3f} kg, got {m_w:g}",
                             field=f"axles.{corner.axle}.wheel_mass_kg")
        keep = (up.mass - m_w) / up.mass
        J = up.inertia * keep
        vm.layout.bodies[up_name] = replace(up, mass=up.mass - m_w, inertia=J)
        mbs.SetObjectParameter(up_obj, "mass", up.mass - m_w)
        mbs.SetObjectParameter(up_obj, "inertia",
                               [J[0, 0], J[1, 1], J[2, 2], J[1, 2], J[0, 2], J[0, 1]])
        axis = corner.spin_axis() * corner.side
        A0 = _frame(axis)
        centre = np.asarray(vm.layout.xyz[c], float)
        i_spin = axle.spin_inertia(options.spin_gyration)
        I_local = np.diag([0.5 * i_spin, 0.5 * i_spin, i_spin])
        d = mbs.CreateRigidBody(referencePosition=list(centre), referenceRotationMatrix=A0,
                                inertia=RigidBodyInertia(mass=m_w, inertiaTensor=I_local,
                                                         inertiaTensorAtCOM=True),
                                gravity=gravity, returnDict=True, name=f"{c}.WHEEL",
                                nodeType=exu.NodeType.RotationRxyz)
        body, node = d["bodyNumber"], d["nodeNumber"]
        vm.layout.bodies[f"{c}.WHEEL"] = replace(up, name=f"{c}.WHEEL", nodes=(), mass=m_w,
                                                 com=centre, inertia=A0 @ I_local @ A0.T)
        # wheel first: the joint's x, y axes are then the upright's, which do not spin
        # (WHEEL_FIRST); the axis and position are global, so the constraint is the same
        pair = [body, up_obj] if WHEEL_FIRST else [up_obj, body]
        mbs.CreateRevoluteJoint(itemNumbers=pair, position=list(centre),
                                axis=list(axis), useGlobalFrame=True, show=False)
        spin = mbs.AddMarker(eii.MarkerBodiesRelativeRotationCoordinate(
            bodyNumbers=[up_obj, body], axis0=list(axis)))
        lock = mbs.AddObject(eii.ObjectConnectorCoordinate(markerNumbers=[coord_ground, spin],
                                                           offset=0.0))
        omega = vm.user["wheel_omega"]

        def rate(mbs, t, itemNumber, lOffset, c=c):
            f = omega.get(c)
            return 0.0 if f is None else float(f(t))
        drive = mbs.AddObject(eii.ObjectConnectorCoordinate(
            markerNumbers=[coord_ground, spin], velocityLevel=True, offsetUserFunction_t=rate,
            activeConnector=False))
        marker = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=body, localPosition=[0, 0, 0]))
        z_ground = float(vm.ground[c].xyz[2])
        plane = mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground,
                                                  localPosition=[0.0, 0.0, z_ground]))
        data = mbs.AddNode(eii.NodeGenericData(numberOfDataCoordinates=3,
                                               initialCoordinates=[0, 0, 0]))
        contact = mbs.AddObject(eii.ObjectConnectorRollingDiscPenalty(
            markerNumbers=[plane, marker], nodeNumber=data, discRadius=r, discAxis=[0, 0, 1],
            planeNormal=list(UP), contactStiffness=float(axle.tyre.stiffness),
            contactDamping=float(axle.tyre.damping), dryFriction=[options.mu, options.mu],
            dryFrictionProportionalZone=options.slip_zone, useLinearProportionalZone=True,
            activeConnector=False))
        wheels[c] = Wheel(c, body, node, r, axis, centre, m_w, i_spin, contact, lock, drive,
                          marker, up_obj, z_ground, float(axle.tyre.stiffness),
                          float(axle.tyre.damping), data)
    return wheels


def switch_to_wheels(vm: VehicleMBD, wheels: dict[str, Wheel], driven=(),
                     discs: bool = True) -> None:
    """Connector tyres off, ground nodes pinned in all six DOFs (they carry nothing now), the
    rolling discs on (``discs``; off for the slip tyre, which carries its own contact), spin
    locks off; the wheels in ``driven`` follow their spin-rate drive."""
    mbs = vm.mbs
    for c, w in wheels.items():
        mc = vm.tyre(c)
        for item in (mc.constraint, mc.spring):
            if item is not None:
                mbs.SetObjectParameter(item, "activeConnector", False)
        mbs.SetObjectParameter(w.contact, "activeConnector", bool(discs))
        mbs.SetObjectParameter(w.lock, "activeConnector", False)
        mbs.SetObjectParameter(w.drive, "activeConnector", c in driven)
        if discs:
            _seed_disc_state(mbs, w)
    vm.set_ground(DOF_NAMES)


def _seed_disc_state(mbs, w: Wheel) -> None:
    """Give the rolling disc the contact state it has now (its data node: slip velocity of
    the last step, gap). exudyn's disc takes both from the last step's end: created with
    zeros, its first step after the switch had no contact (gap 0 counts as open) and no
    friction (a zero slip velocity gives none), so the car dropped and its driven wheels spun
    for one step; with the 3 s ramp of ``benchmarks/turn_speed.py --quick`` that kick grew
    until the Newton iteration failed. The gap is the disc's penetration of the ground; the
    slip, at rest after the release step, is in the proportional zone, where any data slip
    velocity gives the same linear law (the current slip's): a small one along the heading."""
    import exudyn as exu

    out, cfg = exu.OutputVariableType, exu.ConfigurationType
    c = np.asarray(mbs.GetNodeOutput(w.node, out.Position))
    axis = np.asarray(mbs.GetNodeOutput(w.node, out.RotationMatrix)).reshape(3, 3)[:, 2]
    down = -UP - (-UP @ axis) * axis
    lowest = c + w.radius * down / np.linalg.norm(down)
    gap = -(lowest[2] - w.ground_z)                      # (p - plane) . n, n = UP
    slip = 1e-3 * float(mbs.GetObjectParameter(w.contact, "dryFrictionProportionalZone"))
    ltg = mbs.systemData.GetNodeLTGData(w.data)
    for config in (cfg.Current, cfg.StartOfStep):
        d = np.array(mbs.systemData.GetDataCoordinates(configuration=config))
        d[ltg] = [0.0, slip, gap]
        mbs.systemData.SetDataCoordinates(d, configuration=config)


def attach_wheel_sensors(rec, wheels: dict[str, Wheel]) -> None:
    """Channels per corner: ``contact_force`` (contact-frame lateral, longitudinal, normal, N),
    ``contact_slip`` (slip velocity in that frame, m/s), ``contact_frame`` (its axes, 3x3),
    ``contact_point`` (m), ``trail_v`` (velocity of the contact point along the ground, m/s),
    ``wheel_omega`` (wheel angular velocity, global, rad/s), ``wheel_rot`` (wheel axes, 3x3),
    ``wheel_x``, ``wheel_v_centre`` (wheel-centre position and velocity)."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    out = exu.OutputVariableType
    mbs = rec.vm.mbs
    for c, w in wheels.items():
        for name, var in (("contact_force", out.ForceLocal), ("contact_slip", out.VelocityLocal),
                          ("contact_frame", out.RotationMatrix), ("contact_point", out.Position),
                          ("trail_v", out.Velocity)):
            rec.add(name, mbs.AddSensor(eii.SensorObject(
                objectNumber=w.contact, outputVariableType=var, storeInternal=True,
                writeToFile=False)), (c,))
        for name, var in (("wheel_omega", out.AngularVelocity), ("wheel_rot", out.RotationMatrix),
                          ("wheel_x", out.Position), ("wheel_v_centre", out.Velocity)):
            rec.add(name, mbs.AddSensor(eii.SensorNode(
                nodeNumber=w.node, outputVariableType=var, storeInternal=True,
                writeToFile=False)), (c,))


@dataclass
class ContactHistory:
    """The contact of each wheel over time, in SAE contact axes (x heading, y right, z down):
    forces ``fx``, ``fy`` (road on tyre) and ``fz`` (>= 0, load), slip ratio ``kappa``
    ((Omega r - V_cx) / |V_cx|), slip angle ``alpha`` (rad, arctan(V_cy / |V_cx|)), the
    rolling speed ``omega``, the contact point; arrays (time, corner)."""

    corners: tuple[str, ...]
    fx: np.ndarray
    fy: np.ndarray
    fz: np.ndarray
    kappa: np.ndarray
    alpha: np.ndarray
    omega: np.ndarray            # spin rate, + forward rolling (rad/s)
    speed: np.ndarray            # |V_cx| along the heading (m/s)
    heading: np.ndarray          # (time, corner, 3)
    point: np.ndarray            # contact point (time, corner, 3)


def contact_history(rec, wheels: dict[str, Wheel]) -> ContactHistory:
    """The rolling discs' slips and forces from the recorded channels."""
    corners = tuple(wheels)
    n = len(rec.times())
    out = {k: np.zeros((n, len(corners))) for k in ("fx", "fy", "fz", "kappa", "alpha", "omega",
                                                   "speed")}
    heading = np.zeros((n, len(corners), 3))
    point = np.zeros((n, len(corners), 3))
    for j, c in enumerate(corners):
        w = wheels[c]
        R = rec.array("wheel_rot", (c,)).reshape(n, 3, 3)
        axis = R[:, :, 2]
        hx = np.cross(UP[None], axis)
        hx /= np.linalg.norm(hx, axis=1, keepdims=True)
        hy = np.cross(-UP[None], hx)                       # right, in the ground plane
        F = rec.array("contact_frame", (c,)).reshape(n, 3, 3)
        f_local = rec.array("contact_force", (c,))
        f = np.einsum("nij,nj->ni", F, f_local)
        vt = rec.array("trail_v", (c,))
        om = rec.array("wheel_omega", (c,))
        vx = np.einsum("ni,ni->n", vt, hx)
        vy = np.einsum("ni,ni->n", vt, hy)
        spin = -np.einsum("ni,ni->n", om, axis)            # + forward rolling
        vabs = np.maximum(np.abs(vx), 1e-6)
        out["fx"][:, j] = np.einsum("ni,ni->n", f, hx)
        out["fy"][:, j] = np.einsum("ni,ni->n", f, hy)
        out["fz"][:, j] = np.maximum(f_local[:, 2], 0.0)
        out["kappa"][:, j] = np.where(np.abs(vx) > 0.1, (spin * w.radius - vx) / vabs, 0.0)
        out["alpha"][:, j] = np.where(np.abs(vx) > 0.1, np.arctan2(vy, vabs), 0.0)
        out["omega"][:, j] = spin
        out["speed"][:, j] = np.abs(vx)
        heading[:, j] = hx
        point[:, j] = rec.array("contact_point", (c,))
    return ContactHistory(corners, heading=heading, point=point, **out)
