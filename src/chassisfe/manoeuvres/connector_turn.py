"""The connector-tyre constant-radius turn of the thesis (6.2.1, Table 6.5, Eqs. 6.4-6.9).

1. **gravity** (Table 6.1) and **velocity** (Table 6.2): as in the bump (``manoeuvres/bump.py``);
2. **steer** (end of the velocity step, Table 6.5): the rack moves linearly to the steering input
   of Eq. 6.4 (delta = l / R through the steering calibration) while the car still runs straight
   (the upright turns on the CYLINDRICAL tyre connector about the kingpin, ground UR3 held);
3. **turn**: the chassis drive is switched off, the front tyre connectors' rotation is held
   (the ground node yaws with its upright), the ground nodes' UR3 are released, and the two
   front ground nodes follow prescribed x/y paths whose velocities are Eqs. 6.5-6.9:
   R = v^2 / a, R_wc = R +- T/2, v_wc = sqrt(R_wc a), V = v_wc (cos theta, sin theta), theta the
   angle on the wheel's circle. The rear ground nodes trail freely (U3 held).

``kinematics="rigid"`` (the default) uses v_wc = v R_wc / R: Eq. 6.7 with each front wheel's
own lateral acceleration a R_wc / R in place of the car's a (the wheel centres of a car that
yaws at one rate v / R), so the paths keep the front track and never fight the car.
``kinematics="thesis"`` uses Eq. 6.7 as written (to reproduce 6.2.1); each front wheel then has
the lateral acceleration a on its own circle, but the two wheels turn at different rates
(omega = sqrt(a / R_wc), differing by ~ T / (2R)), so the outer node trails the inner by an
arc T theta / 2 after a turn of theta and the prescribed front track grows to
sqrt(T^2 + (T theta / 2)^2) ~ T + T theta^2 / 8: 4.6 mm after 10 deg, 325 mm after 90 deg
(the car is then torn apart: a ``track_change`` event says so; at 11.176 m/s on R = 30 m the
example's springs reach their stops and the solve diverges 1 s into the turn); the rigid
speeds are what the thesis's formula approximates to first order only in half. The speed
change at the turn's start (v to v_wc) is blended over ``blend`` s.

The hold of the tyre connector's rotation is a coordinate constraint between the ground node's
and the upright's z-rotation coordinates (both ``RotationRxyz``, offset = their difference when
the turn starts); the rack's travel is the steering hold's offset (``vehicle._add_steer_hold``),
so the rack is driven against the chassis at the middle of its mounts.

The manoeuvre follows the contract of ``manoeuvres/runner.py``; :func:`prepare_turn`,
:func:`turn_variables`, :func:`turn_attributes` and :func:`turn_summary` are shared with the
turns on wheels (``manoeuvres/wheel_turn.py``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Literal

import numpy as np

from .runner import (Event, Phase, RunRecord, SolverSettings, Variable, chassis_x0,
                     peak_pickup_loads, speed_ramp)
from .turn_steady import steady_motion
from ..mbd.vehicle import TABLE_6_2, VehicleMBD

TURN_RELEASED = ("U3",)           # turn step: ground nodes hold only U3 (UR3 released)
TRACK_TOLERANCE = 0.005           # m: a prescribed front-track change that strains the car
STEADY_DELAY = 0.3                # s after the speed blend: the roll has settled (steady window)
Kinematics = Literal["thesis", "rigid"]
KINEMATICS = ("thesis", "rigid")


@dataclass(frozen=True)
class ConnectorTurn:
    """SI. ``radius`` signed like the steer: + a right turn (SAE y right); ``rack_travel`` the
    steering input (m, from the calibration); ``angle`` the turn (rad) of the car's centre line
    on its circle."""

    # what the turn's spec gives (manoeuvres/turn.TurnOptions, the defaults there)
    speed: float
    radius: float
    rack_travel: float
    angle: float
    ramp_time: float
    hold_time: float
    steer_time: float
    blend: float
    ramp_step: float
    turn_step: float
    kinematics: Kinematics
    gravity_time: float = 1.0
    load_steps: int = 2
    # a new Jacobian when an iteration contracts by less than 4x or after 4 (the yawing car
    # ages it), tolerance 1e-5 instead of 1e-6: the quick turn of benchmarks/turn_speed.py
    # took 1431 Newton iterations instead of 1896, roll and peak pickup loads within 2e-5
    solver: SolverSettings = SolverSettings(newton_contractivity=0.25, newton_iterations=4,
                                            newton_tolerance=1e-5)
    name: str = "connector-tyre turn"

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

    def rack_at(self, t: float) -> float:
        """The steering input: a linear ramp over ``steer_time`` ending at the turn's start."""
        t3 = self.turn_start - self.steer_time
        if self.steer_time <= 0:
            return self.rack_travel if t >= t3 else 0.0
        return self.rack_travel * min(1.0, max(0.0, (t - t3) / self.steer_time))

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

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        front = prepare_turn(vm, record)
        record.extra["items"] = _add_turn_items(vm, front)

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        vm.user["drive"] = self.drive(self.gravity_time, chassis_x0(vm))
        vm.user["bump"] = None
        vm.user["rack"] = self.rack_at
        vm.set_drive(True)
        vm.set_steering_held(True)
        return self.schedule()

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        return turn_variables(vm, record, self.rack_at)

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        """``track_change`` when the prescribed paths pull the front ground nodes more than
        ``TRACK_TOLERANCE`` apart or together: Eq. 6.7 (``kinematics="thesis"``) gives the two
        front wheels different yaw rates, so over a long turn the prescribed front track
        grows by ~ T theta^2 / 8 (module docstring) and the loads then come from straining the
        car (a 90 deg turn of R = 30 m: 323 mm, 20 deg of roll and 140 kN at a pickup, against
        0.2 mm, 1.1 deg and 3.6 kN with ``kinematics="rigid"``)."""
        ds = record.dataset
        front = list(record.extra["front"])
        if len(front) != 2 or not ds.sizes["time"]:
            return []
        p = ds["ground_path"].sel(corner=front).values[:, :, :2]
        track = np.linalg.norm(p[:, 0] - p[:, 1], axis=1)
        t = ds["time"].values
        turn = t >= self.turn_start - 1e-9
        if not turn.any():
            return []
        change = track - track[np.argmax(turn)]
        over = np.flatnonzero(turn & (np.abs(change) > TRACK_TOLERANCE))
        if not len(over):
            return []
        i = over[0]
        return [Event("track_change", float(t[i]), "front",
                      f"the prescribed paths change the front track by "
                      f"{np.abs(change[turn]).max() * 1e3:.1f} mm over the turn "
                      f"(kinematics={self.kinematics}): the loads then strain the car; "
                      "kinematics=rigid keeps the track")]

    def attributes(self, record: RunRecord) -> dict:
        return {**turn_attributes(self, record), "kinematics": self.kinematics,
                "ramp_end_s": self.gravity_time + self.ramp_time,
                "hold_end_s": self.gravity_time + self.ramp_time + self.hold_time}

    def steady_window(self, ds) -> np.ndarray:
        return ds["time"].values >= self.turn_start + self.blend + STEADY_DELAY

    def summary(self, record: RunRecord) -> dict:
        """The chassis's steady motion (speed, lateral acceleration, radius of its centre of
        mass), the front ground nodes' steady lateral acceleration (the prescribed path's: it
        checks the path generator, not the car) and wheel radii, beside the turn summary."""
        ds = record.dataset
        motion = steady_motion(ds, self.steady_window(ds)) if ds.sizes["time"] else {}
        a = self.lateral_acceleration
        return {**turn_summary(self, record), "tyre": "connector",
                "kinematics": self.kinematics, "steady_chassis": motion,
                "steady_lateral_acceleration_m_per_s2":
                    motion.get("lateral_acceleration_m_per_s2"),
                "steady_vs_eq_6_5": {
                    "lateral_acceleration": motion["lateral_acceleration_m_per_s2"] / a - 1,
                    "radius": motion["radius_m"] / abs(self.radius) - 1} if motion else {},
                "steady_lateral_acceleration_front_m_per_s2":
                    front_lateral_acceleration(record.dataset, self.blend),
                "front_wheel_radius_m": record.extra["wheel_radius"]}

    def schedule(self) -> list[Phase]:
        t1 = self.gravity_time
        t2 = t1 + self.ramp_time
        t3 = t2 + self.hold_time
        t4 = t3 + self.steer_time
        out = [Phase("ramp", t1, t2, self.ramp_step, TABLE_6_2),
               Phase("hold", t2, t3, self.ramp_step, TABLE_6_2),
               Phase("steer", t3, t4, self.ramp_step, TABLE_6_2),
               Phase("turn", t4, t4 + self.turn_duration, self.turn_step, TURN_RELEASED,
                     start=self._start_turn)]
        return [p for p in out if p.t1 - p.t0 > 1e-12]


    def _start_turn(self, vm: VehicleMBD, record: RunRecord) -> None:
        """Switch to the turn step's boundary conditions in the current state."""
        _start_turn(vm, self, record, self.turn_start)


def _start_turn(vm, m: ConnectorTurn, record: RunRecord, t0: float) -> None:
    import exudyn as exu

    items, front = record.extra["items"], record.extra["front"]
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
        record.extra["wheel_radius"][c] = r_wc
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


def _add_turn_items(vm: VehicleMBD, front) -> dict:
    """The prescribed x/y of the front ground nodes and the tyre-rotation holds (all off)."""
    import exudyn.itemInterface as eii

    mbs, user = vm.mbs, vm.user
    user.setdefault("turn_path", {})
    gnode = mbs.AddNode(eii.NodePointGround())
    gm = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=gnode, coordinate=0))
    path: list[int] = []                       # exudyn object numbers
    yaw: dict[str, tuple[int, int]] = {}       # corner -> (its hold, the upright's node)
    for c in front:
        g = vm.ground[c]
        for k in (0, 1):
            mk = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=g.node, coordinate=k))

            def offset(mbs, t, itemNumber, lOffset, c=c, k=k):
                f = user["turn_path"].get(c)
                return 0.0 if f is None else f(t)[k]
            path.append(mbs.AddObject(eii.ObjectConnectorCoordinate(
                markerNumbers=[gm, mk], offset=0.0, offsetUserFunction=offset,
                activeConnector=False)))
        _, unode = vm.bodies[f"{c}.UPRIGHT"]
        mu = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=unode, coordinate=5))
        mg = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=g.node, coordinate=5))
        yaw[c] = (mbs.AddObject(eii.ObjectConnectorCoordinate(
            markerNumbers=[mu, mg], offset=0.0, activeConnector=False)), unode)
    return {"path": path, "yaw": yaw}


def add_steer_offset(vm: VehicleMBD) -> None:
    """The rack's travel as the steering hold's offset along its axis (``vm.user['rack']``)."""
    user = vm.user
    user.setdefault("rack", None)

    def offset(mbs, t, itemNumber, params):
        f = user["rack"]
        return [0.0 if f is None else float(f(t)), 0, 0, 0, 0, 0]
    vm.mbs.SetObjectParameter(vm.steer_hold, "offsetUserFunction", offset)




# --- shared with the turns on wheels ----------------------------------------------------------

def steered_front(vm: VehicleMBD) -> tuple[str, ...]:
    return tuple(c.name for c in vm.fe.suspension.corners if c.steered)


def prepare_turn(vm: VehicleMBD, record: RunRecord) -> tuple[str, ...]:
    """What every turn needs: a rack to steer with (its travel the steering hold's offset)
    and the uprights' coordinates recorded (the steer angle); returns the steered corners."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    if vm.steer_hold is None:
        raise ValueError("the vehicle has no steering rack to steer with")
    front = steered_front(vm)
    add_steer_offset(vm)
    rec = record.recorder
    for c in vm.corners:
        _, unode = vm.bodies[f"{c}.UPRIGHT"]
        rec.add("upright_q", vm.mbs.AddSensor(eii.SensorNode(
            nodeNumber=unode, outputVariableType=exu.OutputVariableType.Coordinates,
            storeInternal=True, writeToFile=False)), (c,))
    record.extra.update(front=front, wheel_radius={})
    return front


def turn_variables(vm: VehicleMBD, record: RunRecord, rack_at) -> dict[str, Variable]:
    """``ground_path`` (global ground-node position), ``yaw``, ``steer`` (upright yaw relative
    to the chassis) and ``rack_input``."""
    rec, corners = record.recorder, list(vm.corners)
    t = rec.times()
    n = len(t)
    xyz = np.array([vm.ground[c].xyz for c in corners])
    u = (np.stack([rec.array("ground_u", (c,))[:, :3] for c in corners], axis=1) if n else
         np.zeros((0, len(corners), 3)))
    R = rec.array("chassis_rot").reshape(n, 3, 3) if n else np.zeros((0, 3, 3))
    yaw = np.unwrap(np.arctan2(R[:, 1, 0], R[:, 0, 0])) if n else np.zeros(0)
    uq = (np.stack([rec.array("upright_q", (c,))[:, 5] for c in corners], axis=1) if n else
          np.zeros((0, len(corners))))
    return {
        "ground_path": Variable(("time", "corner", "axis"), u + xyz[None], "m",
                                "ground node (contact) position, global axes"),
        "yaw": Variable(("time",), yaw, "rad", "chassis yaw about SAE z (+ right turn)"),
        "steer": Variable(("time", "corner"), uq - yaw[:, None], "rad",
                          "upright z-rotation minus chassis yaw (+ nose right)"),
        "rack_input": Variable(("time",), np.array([rack_at(x) for x in t]), "m",
                               "rack travel prescribed (the steering input, Eq. 6.4)"),
    }


def turn_attributes(m, record: RunRecord) -> dict:
    return {"speed_m_per_s": m.speed, "turn_start_s": m.turn_start, "radius_m": m.radius,
            "lateral_acceleration_m_per_s2": m.lateral_acceleration,
            "front_corners": " ".join(record.extra["front"])}


def turn_summary(m, record: RunRecord) -> dict:
    """What every turn reports: inputs, steer at the turn's start, roll, pitch and yaw,
    spring travel over the turn, the peak pickup loads in the turn."""
    ds = record.dataset
    t = ds["time"].values
    i0 = min(int(np.searchsorted(t, ds.attrs["turn_start_s"] - 1e-9)), max(len(t) - 1, 0))
    roll, pitch = np.degrees(ds["roll"].values), np.degrees(ds["pitch"].values)
    dl = ds["spring_dl"].values
    peaks = peak_pickup_loads(ds, t >= ds.attrs["turn_start_s"] - 1e-9)
    for v in peaks.values():
        v["at_turn_start_xyz_n"] = v.pop("at_start_xyz_n")
    empty = not len(t)

    def change(x):
        return {"at_turn_start": float(x[i0]), "end": float(x[-1]),
                "change": float(x[-1] - x[i0])} if not empty else {}
    return {
        "direction": "right" if m.radius > 0 else "left", "speed_m_per_s": m.speed,
        "radius_m": abs(m.radius), "angle_deg": math.degrees(m.angle),
        "lateral_acceleration_eq_6_5_m_per_s2": m.lateral_acceleration,
        "rack_travel_mm": m.rack_travel * 1e3,
        "steer_deg_at_turn_start": {c: float(np.degrees(ds["steer"].sel(corner=c)[i0]))
                                    for c in record.extra["front"]} if not empty else {},
        "roll_deg": change(roll), "pitch_deg": change(pitch),
        "yaw_deg_end": float(np.degrees(ds["yaw"].values[-1])) if not empty else None,
        "spring_dl_change_mm": {c: float((dl[-1, k] - dl[i0, k]) * 1e3)
                                for k, c in enumerate(ds["corner"].values)} if not empty else {},
        "peak_pickup_loads_turn": peaks,
    }


def front_lateral_acceleration(ds, blend: float) -> dict[str, float]:
    """Mean lateral acceleration (m/s^2) of each front ground node's recorded path over the
    steady part of the turn (``blend`` + 0.05 s after its start): |v x a| / |v| from the
    positions."""
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]   # phase ends are repeated
    t = ds["time"].values[keep]
    win = (ds["time"].values >= ds.attrs["turn_start_s"] + blend + 0.05)[keep]
    out = {}
    for c in ds.attrs["front_corners"].split():
        p = ds["ground_path"].sel(corner=c).values[keep, :2]
        v = np.gradient(p, t, axis=0)
        a = np.gradient(v, t, axis=0)
        lat = np.abs(v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.linalg.norm(v, axis=1)
        w = win.copy()
        w[:2] = w[-2:] = False
        out[c] = float(lat[w].mean()) if w.any() else float("nan")
    return out
