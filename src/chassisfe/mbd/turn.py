"""The connector-tyre constant-radius turn of the thesis (6.2.1, Table 6.5, Eqs. 6.4-6.9).

1. **gravity** (Table 6.1) and **velocity** (Table 6.2): as in the bump (``mbd/manoeuvres.py``);
2. **steer** (end of the velocity step, Table 6.5): the rack moves linearly to the steering input
   of Eq. 6.4 (delta = l / R through the steering calibration) while the car still runs straight
   (the upright turns on the CYLINDRICAL tyre connector about the kingpin, ground UR3 held);
3. **turn**: the chassis drive is switched off, the front tyre connectors' rotation is held
   (the ground node yaws with its upright), the ground nodes' UR3 are released, and the two
   front ground nodes follow prescribed x/y paths whose velocities are Eqs. 6.5-6.9:
   R = v^2 / a, R_wc = R +- T/2, v_wc = sqrt(R_wc a), V = v_wc (cos theta, sin theta), theta the
   angle on the wheel's circle. The rear ground nodes trail freely (U3 held).

``kinematics="thesis"`` uses Eq. 6.7 as written; each front wheel then has the lateral
acceleration a on its own circle, but the two wheels turn at different rates
(omega = sqrt(a / R_wc)), so the prescribed distance between the front ground nodes changes
through the turn (by ~ T/(4R) x arc length). ``kinematics="rigid"`` uses v_wc = v R_wc / R (one
yaw rate, the front track kept), which the thesis's formula approximates to first order only
in half. The speed change at the turn's start (v to v_wc) is blended over ``blend`` s.

The hold of the tyre connector's rotation is a coordinate constraint between the ground node's
and the upright's z-rotation coordinates (both ``RotationRxyz``, offset = their difference when
the turn starts); the rack's travel is the steering hold's offset (``vehicle._add_steer_hold``),
so the rack is driven against the chassis at the middle of its mounts.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .manoeuvres import Event, Phase, run_phases, speed_ramp
from .settle import SettleResult, settle
from .vehicle import TABLE_6_2, VehicleMBD

TURN_RELEASED = ("U3",)           # turn step: ground nodes hold only U3 (UR3 released)


@dataclass(frozen=True)
class TurnManoeuvre:
    """SI. ``radius`` signed like the steer: + a right turn (SAE y right); ``rack_travel`` the
    steering input (m, from the calibration); ``angle`` the turn (rad) of the car's centre line
    on its circle."""

    speed: float
    radius: float
    rack_travel: float
    angle: float = math.pi / 2
    ramp_time: float = 5.0
    hold_time: float = 4.5
    steer_time: float = 0.5
    blend: float = 0.1
    gravity_time: float = 1.0
    load_steps: int = 2
    ramp_step: float = 0.02
    turn_step: float = 0.005
    rho_inf: float = 0.8
    kinematics: str = "thesis"

    @property
    def lateral_acceleration(self) -> float:
        return self.speed ** 2 / abs(self.radius)          # Eq. 6.5

    @property
    def turn_start(self) -> float:
        return self.gravity_time + self.ramp_time + self.hold_time + self.steer_time

    @property
    def turn_duration(self) -> float:
        return self.angle * abs(self.radius) / self.speed + 0.5 * self.blend

    def drive(self, t0: float, x0: float) -> Callable[[float], float]:
        return speed_ramp(t0, x0, self.speed, self.ramp_time)

    def wheel_speed(self, r_wc: float) -> float:
        """Tangential speed of a front ground node on its circle (Eq. 6.7 or the rigid
        kinematics)."""
        if self.kinematics == "thesis":
            return math.sqrt(r_wc * self.lateral_acceleration)
        if self.kinematics == "rigid":
            return self.speed * r_wc / abs(self.radius)
        raise ValueError(f"unknown kinematics {self.kinematics!r}")

    def path(self, r_wc: float) -> Callable[[float], tuple[float, float]]:
        """Displacement (x, y) of a front ground node from where the turn starts, against the
        time tau since then: on a circle of radius r_wc, heading +x at tau = 0, centre to the
        right (+y) for a right turn; speed blended from v to v_wc over ``blend``."""
        v, w = self.speed, self.wheel_speed(r_wc)
        tb, sgn = max(self.blend, 1e-12), math.copysign(1.0, self.radius)

        def d(tau):
            if tau <= 0:
                s = v * tau
            elif tau < tb:
                s = v * tau + (w - v) * tau * tau / (2 * tb)
            else:
                s = w * tau - (w - v) * tb / 2
            th = s / r_wc
            return r_wc * math.sin(th), sgn * r_wc * (1 - math.cos(th))
        return d

    def phases(self) -> list[Phase]:
        t1 = self.gravity_time
        t2 = t1 + self.ramp_time
        t3 = t2 + self.hold_time
        t4 = t3 + self.steer_time
        out = [Phase("ramp", t1, t2, self.ramp_step, TABLE_6_2),
               Phase("hold", t2, t3, self.ramp_step, TABLE_6_2),
               Phase("steer", t3, t4, self.ramp_step, TABLE_6_2),
               Phase("turn", t4, t4 + self.turn_duration, self.turn_step, TURN_RELEASED)]
        return [p for p in out if p.t1 - p.t0 > 1e-12]


@dataclass
class TurnRun:
    manoeuvre: TurnManoeuvre
    settle: SettleResult
    recorder: object
    phases: list[Phase]
    wall_s: dict[str, float] = field(default_factory=dict)
    steps: int = 0
    simulated_s: float = 0.0
    events: list[Event] = field(default_factory=list)
    completed: bool = True
    phase_wall: list = field(default_factory=list)
    wheel_radius: dict[str, float] = field(default_factory=dict)   # R_wc of the front nodes
    front: tuple[str, ...] = ()


def _steered_front(vm: VehicleMBD) -> tuple[str, ...]:
    return tuple(c.name for c in vm.fe.suspension.corners if c.steered)


def _add_turn_items(vm: VehicleMBD, front) -> dict:
    """The prescribed x/y of the front ground nodes and the tyre-rotation holds (all off)."""
    import exudyn.itemInterface as eii

    mbs, user = vm.mbs, vm.user
    user.setdefault("turn_path", {})
    gnode = mbs.AddNode(eii.NodePointGround())
    gm = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    items = {"path": [], "yaw": {}}
    for c in front:
        g = vm.ground[c]
        for k in (0, 1):
            mk = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=g.node, coordinate=k))

            def offset(mbs, t, itemNumber, lOffset, c=c, k=k):
                f = user["turn_path"].get(c)
                return 0.0 if f is None else f(t)[k]
            items["path"].append(mbs.AddObject(eii.ObjectConnectorCoordinate(
                markerNumbers=[gm, mk], offset=0.0, offsetUserFunction=offset,
                activeConnector=False)))
        _, unode = vm.bodies[f"{c}.UPRIGHT"]
        mu = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=unode, coordinate=5))
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=g.node, coordinate=5))
        items["yaw"][c] = (mbs.AddObject(eii.ObjectConnectorCoordinate(
            markerNumbers=[mu, mg], offset=0.0, activeConnector=False)), unode)
    return items


def _add_steer_offset(vm: VehicleMBD) -> None:
    """The rack's travel as the steering hold's offset along its axis (``vm.user['rack']``)."""
    user = vm.user
    user.setdefault("rack", None)

    def offset(mbs, t, itemNumber, params):
        f = user["rack"]
        return [0.0 if f is None else float(f(t)), 0, 0, 0, 0, 0]
    vm.mbs.SetObjectParameter(vm.steer_hold, "offsetUserFunction", offset)


def run_turn(vm: VehicleMBD, manoeuvre: TurnManoeuvre, nodes=(),
             progress: Callable[[float, float, str], None] | None = None) -> TurnRun:
    """Gravity, speed, steer and turn (module docstring) on ``vm``."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    from .history import attach_recorder

    if vm.steer_hold is None:
        raise ValueError("the vehicle has no steering rack to steer with")
    front = _steered_front(vm)
    items = _add_turn_items(vm, front)
    _add_steer_offset(vm)
    rec = attach_recorder(vm, nodes)
    out = exu.OutputVariableType
    for c in vm.corners:
        _, unode = vm.bodies[f"{c}.UPRIGHT"]
        rec.add("upright_q", vm.mbs.AddSensor(eii.SensorNode(
            nodeNumber=unode, outputVariableType=out.Coordinates, storeInternal=True,
            writeToFile=False)), (c,))
    vm.mbs.Assemble()
    t_start = time.perf_counter()
    settled = settle(vm, manoeuvre.load_steps, manoeuvre.gravity_time)
    wall = {"settle_s": time.perf_counter() - t_start}
    phases = manoeuvre.phases()
    run = TurnRun(manoeuvre, settled, rec, phases, wall, front=front)
    x0 = float(vm.mbs.GetNodeOutput(vm.chassis_node, out.Coordinates)[0])
    vm.user["drive"] = manoeuvre.drive(manoeuvre.gravity_time, x0)
    vm.user["bump"] = None
    t3 = manoeuvre.turn_start - manoeuvre.steer_time
    rack, ts = manoeuvre.rack_travel, manoeuvre.steer_time

    def rack_at(t):
        return rack * min(1.0, max(0.0, (t - t3) / ts)) if ts > 0 else (rack if t >= t3 else 0)
    vm.user["rack"] = rack_at
    vm.set_drive(True)
    vm.set_steering_held(True)
    vm.set_ground(phases[0].pinned)

    def on_phase(ph: Phase) -> None:
        if ph.name == "turn":
            _start_turn(vm, manoeuvre, items, front, ph.t0, run)
    return run_phases(vm, manoeuvre, phases, run, rec, t_start, progress, on_phase)


def _start_turn(vm, m: TurnManoeuvre, items, front, t0: float, run: TurnRun) -> None:
    """Switch to the turn step's boundary conditions in the current state."""
    import exudyn as exu

    coords = exu.OutputVariableType.Coordinates
    mbs = vm.mbs
    q = {c: np.asarray(mbs.GetNodeOutput(vm.ground[c].node, coords)) for c in front}
    pos = {c: vm.ground[c].xyz + q[c][:3] for c in front}
    sides = {c.name: c.side for c in vm.fe.suspension.corners}
    track = abs(float(np.diff([pos[c][1] for c in sorted(front, key=lambda c: sides[c])])[0]))
    sgn = math.copysign(1.0, m.radius)
    paths = {}
    for c in front:
        r_wc = abs(m.radius) - sgn * sides[c] * track / 2          # Eq. 6.6, outer wheel +T/2
        run.wheel_radius[c] = r_wc
        d = m.path(r_wc)
        qx, qy = float(q[c][0]), float(q[c][1])
        paths[c] = (lambda t, d=d, qx=qx, qy=qy: (qx + d(t - t0)[0], qy + d(t - t0)[1]))
    vm.user["turn_path"] = paths
    for c, (item, unode) in items["yaw"].items():
        qu = float(np.asarray(mbs.GetNodeOutput(unode, coords))[5])
        mbs.SetObjectParameter(item, "offset", float(q[c][5]) - qu)
        mbs.SetObjectParameter(item, "activeConnector", True)
    for item in items["path"]:
        mbs.SetObjectParameter(item, "activeConnector", True)
    vm.set_drive(False)
    vm.set_ground(TURN_RELEASED)
