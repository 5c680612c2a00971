"""Constant-radius turns on spinning wheels (``mbd/wheels.py``).

**Rolling tyre** (thesis 6.2.2, Tables 6.6-6.8), :class:`RollingTurn`:

1. **gravity**: the static settle on the connector tyres, as in the bump (a rolling disc cannot
   be settled statically in exudyn); the wheels' spin locked; then **release**
   (``release_time``, at rest): the ground nodes slide (Table 6.2) and the settle's in-plane
   reactions are let go gradually (``mbd/settle.py``), so the suspension relaxes its scrub
   before the discs take over (switched at once, the discs took 1.7 kN of stored in-plane force
   and slid);
2. the connector tyres are switched off and the rigid rolling discs on (friction mu, penetration
   on the tyre's radial rate); **velocity**: the front wheels' spin rate relative to their
   uprights ramps linearly to omega = v / r (Eq. 6.10) over ``ramp_time`` and holds; the rear
   wheels roll freely; the rack held (STEER NODE U1 = 0); nothing else drives the car;
3. **turn**: over ``steer_time`` the rack moves linearly to the steering input of Eq. 6.4 and
   the front wheel speeds follow: at each intermediate rack travel the mean steer delta (the
   steering calibration) gives the radius R = l / delta and Eqs. 6.5-6.9 the inside and outside
   wheel speeds (``kinematics`` as in ``mbd/turn.py``: "thesis", Eq. 6.7 v_wc = sqrt(R_wc a);
   "rigid", v_wc = v R_wc / R), each turned into omega = v_wc / r; then both are held until the
   car has gone ``angle`` round the circle.

**Slip tyre** (7.2.1), :class:`SlipTurn`: the same settle, release and switch, but the discs
stay off: the slip tyre of ``mbd/tyre_force.py`` (vertical load from the penetration, Magic
Formula forces at the contact point) acts on each wheel; the rear wheels are driven by a torque from a speed controller
(``SpeedController``: a PI law on the chassis's forward speed, the stand-in for engine and
differential; open differential: equal torque left and right, reacted by the chassis), the front
wheels roll freely; the rack ramps to the Eq. 6.4 input and is held: the path follows from the
tyre forces.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .manoeuvres import Phase, run_phases
from .settle import settle
from .tyre_force import SpeedController, SpeedDrive, add_rear_drive, add_slip_tyres
from .turn import TurnRun, _add_steer_offset, _steered_front
from .vehicle import DOF_NAMES, TABLE_6_2, VehicleMBD
from .settle import RELEASE_TIME
from .wheels import WheelOptions, add_wheels, attach_wheel_sensors, switch_to_wheels

ROLLING = DOF_NAMES               # ground nodes after the switch: all pinned (they carry nothing)


@dataclass(frozen=True)
class SteerTable:
    """Mean front steer (rad) against rack travel (m) from the steering calibration, and the
    geometry Eqs. 6.4-6.9 need (m)."""

    rack: np.ndarray
    delta: np.ndarray
    wheelbase: float
    track: float

    def radius(self, rack: float) -> float:
        """Signed turn radius l / delta (Eq. 6.4) at a rack travel; inf when straight."""
        d = float(np.interp(rack, self.rack, self.delta))
        return math.inf if abs(d) < 1e-9 else self.wheelbase / d


@dataclass(frozen=True)
class WheelTurn:
    """Common inputs (SI): ``radius`` signed (+ right turn), ``rack_travel`` the Eq. 6.4 input."""

    speed: float
    radius: float
    rack_travel: float
    steer: SteerTable
    angle: float = math.pi / 2
    ramp_time: float = 5.0
    hold_time: float = 4.5
    steer_time: float = 1.0
    gravity_time: float = 1.0
    load_steps: int = 2
    ramp_step: float = 0.02
    turn_step: float = 0.005
    rho_inf: float = 0.8
    wheels: WheelOptions = WheelOptions()
    release_time: float = 0.8
    newton_contractivity: float = 0.5
    newton_iterations: int = 8

    @property
    def lateral_acceleration(self) -> float:
        return self.speed ** 2 / abs(self.radius)          # Eq. 6.5

    @property
    def ramp_start(self) -> float:
        """End of the release step: the wheels take over and the speed ramp starts."""
        return self.gravity_time + self.release_time

    @property
    def turn_start(self) -> float:
        return self.ramp_start + self.ramp_time + self.hold_time

    def tune_settings(self, ss) -> None:
        """Modified Newton: how slowly it may contract (and for how many iterations) before
        it builds a new Jacobian, the costly part with a flexible chassis."""
        ss.timeIntegration.newton.modifiedNewtonContractivity = self.newton_contractivity
        ss.timeIntegration.newton.maxModifiedNewtonIterations = self.newton_iterations

    def __post_init__(self):
        if self.release_time < RELEASE_TIME:
            raise ValueError(f"release_time {self.release_time} s is shorter than the settle's "
                             f"release of its reactions ({RELEASE_TIME} s)")

    @property
    def turn_duration(self) -> float:
        """Long enough for ``angle`` of yaw: the steer ramp's curvature grows linearly, so it
        turns the car by (v / R) steer_time / 2."""
        return 0.5 * self.steer_time + self.angle * abs(self.radius) / self.speed

    def rack_at(self, t: float) -> float:
        s = (t - self.turn_start) / self.steer_time if self.steer_time > 0 else float(
            t >= self.turn_start)
        return self.rack_travel * min(1.0, max(0.0, s))

    def speed_at(self, t: float) -> float:
        """Target straight-line speed: a linear ramp from the end of the release step."""
        return self.speed * min(1.0, max(0.0, (t - self.ramp_start) / self.ramp_time))

    def phases(self) -> list[Phase]:
        t0, t1 = self.gravity_time, self.ramp_start
        t2, t3 = t1 + self.ramp_time, t1 + self.ramp_time + self.hold_time
        out = [Phase("release", t0, t1, self.ramp_step, TABLE_6_2),
               Phase("ramp", t1, t2, self.ramp_step, ROLLING),
               Phase("hold", t2, t3, self.ramp_step, ROLLING),
               Phase("turn", t3, t3 + self.turn_duration, self.turn_step, ROLLING)]
        return [p for p in out if p.t1 - p.t0 > 1e-12]


@dataclass(frozen=True)
class RollingTurn(WheelTurn):
    kinematics: str = "thesis"

    def wheel_speed(self, side: int, t: float) -> float:
        """Prescribed ground speed (m/s) of a front wheel (``side`` -1 left, +1 right):
        the ramp, then Eqs. 6.5-6.9 at the radius of the current rack travel."""
        v = self.speed_at(t)
        R = self.steer.radius(self.rack_at(t))
        if not math.isfinite(R) or t < self.turn_start:
            return v
        r_wc = abs(R) - math.copysign(1.0, R) * side * self.steer.track / 2   # Eq. 6.6
        if self.kinematics == "thesis":
            return math.sqrt(max(r_wc, 0.0) * v * v / abs(R))                  # Eq. 6.7
        if self.kinematics == "rigid":
            return v * r_wc / abs(R)
        raise ValueError(f"unknown kinematics {self.kinematics!r}")


@dataclass
class WheelTurnRun(TurnRun):
    wheels: dict = None
    tyre: str = "rolling"
    drive: object = None         # the slip tyre's speed controller


def _prepare(vm: VehicleMBD, m: WheelTurn, nodes):
    import exudyn as exu
    import exudyn.itemInterface as eii

    from .history import attach_recorder

    if vm.steer_hold is None:
        raise ValueError("the vehicle has no steering rack to steer with")
    wheels = add_wheels(vm, m.wheels)
    _add_steer_offset(vm)
    rec = attach_recorder(vm, nodes)
    attach_wheel_sensors(rec, wheels)
    out = exu.OutputVariableType
    for c in vm.corners:
        _, unode = vm.bodies[f"{c}.UPRIGHT"]
        rec.add("upright_q", vm.mbs.AddSensor(eii.SensorNode(
            nodeNumber=unode, outputVariableType=out.Coordinates, storeInternal=True,
            writeToFile=False)), (c,))
    return wheels, rec


def _settle_and_run(vm, m: WheelTurn, wheels, rec, on_switch, tyre, progress):
    vm.mbs.Assemble()
    t_start = time.perf_counter()
    settled = settle(vm, m.load_steps, m.gravity_time)
    wall = {"settle_s": time.perf_counter() - t_start}
    phases = m.phases()
    front = _steered_front(vm)
    run = WheelTurnRun(m, settled, rec, phases, wall, front=front, wheels=wheels, tyre=tyre)
    vm.user["drive"] = None
    vm.user["bump"] = None
    vm.user["rack"] = m.rack_at
    vm.set_drive(False)
    vm.set_steering_held(True)

    def on_phase(ph: Phase) -> None:
        if ph.name == "release":
            vm.set_ground(ph.pinned)
        elif ph.name == "ramp":
            on_switch()
    return run_phases(vm, m, phases, run, rec, t_start, progress, on_phase)


def run_rolling_turn(vm: VehicleMBD, m: RollingTurn, nodes=(),
                     progress: Callable[[float, float, str], None] | None = None
                     ) -> WheelTurnRun:
    """Settle, switch to rolling discs, speed up on the front wheels' spin, steer and turn
    (module docstring)."""
    wheels, rec = _prepare(vm, m, nodes)
    front = _steered_front(vm)
    sides = {c.name: c.side for c in vm.fe.suspension.corners}
    for c in front:
        w = wheels[c]
        vm.user["wheel_omega"][c] = (lambda t, side=sides[c], r=w.radius:
                                     -m.wheel_speed(side, t) / r)          # Eq. 6.10

    def switch():
        switch_to_wheels(vm, wheels, driven=front)
    return _settle_and_run(vm, m, wheels, rec, switch, "rolling", progress)


@dataclass(frozen=True)
class SlipTurn(WheelTurn):
    """The force-driven turn (module docstring); ``tyre`` a Magic Formula parameter set."""

    tyre: object = None
    controller: SpeedController = SpeedController()
    v_low: float = 1.0

    def tune_settings(self, ss) -> None:
        super().tune_settings(ss)
        ss.timeIntegration.computeLoadsJacobian = 2       # the tyre loads' stiffness

    def target_accel(self, t: float) -> float:
        inside = self.ramp_start < t < self.ramp_start + self.ramp_time
        return self.speed / self.ramp_time if inside else 0.0


def run_slip_turn(vm: VehicleMBD, m: SlipTurn, nodes=(),
                  progress: Callable[[float, float, str], None] | None = None) -> WheelTurnRun:
    """Settle, switch to the slip tyres, speed up on the rear-wheel speed controller, steer to
    the Eq. 6.4 input and hold it: the path follows from the tyre forces."""
    if m.tyre is None:
        raise ValueError("SlipTurn needs a tyre parameter set")
    wheels, rec = _prepare(vm, m, nodes)
    tyres = add_slip_tyres(vm, wheels, m.tyre, m.v_low)
    rear = tuple(c.name for c in vm.fe.suspension.corners if c.axle == "rear")
    mass = vm.total_mass
    r = float(np.mean([wheels[c].radius for c in rear]))
    drive = SpeedDrive(vm, m.controller, m.speed_at, m.target_accel, r, mass)
    add_rear_drive(vm, wheels, drive, rear)

    def switch():
        switch_to_wheels(vm, wheels, driven=(), discs=False)
        for st in tyres.values():
            st.active = True
        drive.active = True
    run = _settle_and_run(vm, m, wheels, rec, switch, "slip", progress)
    run.drive = drive
    return run
