"""The steps of the thesis's bump manoeuvre (6.1) on the multibody vehicle.

1. **gravity** (Table 6.1, ``mbd/settle.py``): a static solve with gravity raised over the load steps of a
   1 s pseudo-time; ground nodes pinned in U1, U2, U3, UR3, steering held.
2. **velocity** (Table 6.2): the chassis is driven forward (its floating frame's x, whose origin
   is the chassis centre of mass: a mass-proportional drive, no pitching moment) with a speed
   rising linearly to ``speed`` over ``ramp_time`` and held for ``hold_time``; ground nodes
   free in U1, U2 (they slide with the car), pinned in U3, UR3.
3. **bump** (Table 6.3): after ``pad`` s of zeros the ground nodes rise by the cam profile of
   Eq. 6.1 (height ``height``, length ``length`` driven at ``speed``), both sides in phase, the
   rear delayed by wheelbase / speed; the step ends ``after`` s after the rear wheels land.

Time steps are chosen on physics (:class:`StepPolicy`): across a bump ``bump_points`` steps (the
thesis's amplitude table had 100 points); elsewhere in the bump step ``points_per_period``
steps per period of ``free_hz`` (the chassis interaction modes); in the slow velocity step the
same per period of ``ramp_hz`` (the wheel hop). Generalized-alpha (spectral radius
``rho_inf``) damps what a step cannot resolve.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field
from typing import Callable

import numpy as np

from .settle import SettleResult, expected_reactions, settle, simulation_settings
from .vehicle import TABLE_6_2, TABLE_6_3, VehicleMBD

__all__ = ["cam_bump", "speed_ramp", "StepPolicy", "BumpManoeuvre", "Phase", "Event",
           "BumpRun", "run_bump", "check_events", "settle", "SettleResult", "expected_reactions",
           "simulation_settings"]


def cam_bump(t, height: float, duration: float):
    """Eq. 6.1 (Mabie's cycloidal cam): ground rise b (m) and its rate (m/s) at time ``t``
    (s, from the bump's start) for a bump of ``height`` lasting ``duration``.

    With R = t / T_h (T_h = duration / 2, the time to the peak): rise b = h (R - sin(2 pi R) /
    2 pi) for 0 <= R <= 1, fall b = h (S - sin(2 pi S) / 2 pi) with S = 2 - R for 1 < R <= 2;
    zero outside. Velocity and acceleration vanish at both ends and at the peak."""
    t = np.asarray(t, dtype=float)
    th = 0.5 * duration
    r = np.clip(t / th, 0.0, 2.0)
    s = np.where(r <= 1.0, r, 2.0 - r)
    b = height * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
    rate = height / th * (1 - np.cos(2 * np.pi * s)) * np.where(r <= 1.0, 1.0, -1.0)
    outside = (t < 0) | (t > duration)
    return np.where(outside, 0.0, b), np.where(outside, 0.0, rate)


def speed_ramp(t0: float, x0: float, speed: float, ramp_time: float) -> Callable[[float], float]:
    """Chassis frame x (m) against time for the velocity step (Table 6.2): from ``x0`` at
    ``t0`` the speed rises linearly to ``speed`` over ``ramp_time``, then holds."""
    def x(t):
        s = t - t0
        if s <= 0:
            return x0
        if s <= ramp_time:
            return x0 + 0.5 * speed / ramp_time * s * s
        return x0 + 0.5 * speed * ramp_time + speed * (s - ramp_time)
    return x


@dataclass(frozen=True)
class StepPolicy:
    """Fixed time steps per phase, from what each phase must resolve:

    - across a bump, ``bump_points`` steps (the thesis's amplitude table had 100 points);
    - for ``ring_time`` after each bump, ``points_per_period`` steps per period of ``free_hz``
      (the first chassis interaction modes the bump excites, 30-50 Hz on the example; with the
      default chassis damping, zeta = pi f beta ~ 3 % at 50 Hz, 0.1 s is ~ three decay times);
    - for the rest of the bump step, the same per period of ``suspension_hz`` (the wheel hop);
    - in the velocity step and the zero padding, ``ramp_points`` steps per period of
      ``ramp_hz`` (heave, pitch and roll of the car: the slow ramp excites nothing faster).

    Measured on the example (short manoeuvre): halving every step changes the spring peaks by
    3 um and the peak pickup loads by 0.1 %; these defaults take 35 % fewer steps than
    (100 Hz, 10 points in the ramp) for differences of 2 um and 0.01 %.
    """

    bump_points: int = 100
    free_hz: float = 50.0
    suspension_hz: float = 20.0
    ramp_hz: float = 10.0
    points_per_period: int = 20
    ramp_points: int = 5
    ring_time: float = 0.1

    def bump_step(self, duration: float) -> float:
        return duration / self.bump_points

    def free_step(self) -> float:
        return 1.0 / (self.points_per_period * self.free_hz)

    def suspension_step(self) -> float:
        return 1.0 / (self.points_per_period * self.suspension_hz)

    def ramp_step(self) -> float:
        return 1.0 / (self.ramp_points * self.ramp_hz)


@dataclass(frozen=True)
class BumpManoeuvre:
    """Table 6.2 and 6.3 with the thesis's values (SI)."""

    speed: float = 11.176
    ramp_time: float = 5.0
    hold_time: float = 4.5
    height: float = 0.0254
    length: float = 0.1016
    pad: float = 0.25
    after: float = 0.5
    gravity_time: float = 1.0
    load_steps: int = 2            # the settle converges from the reference in one (10 Newton
                                   # iterations on the example); two for margin
    steps: StepPolicy = StepPolicy()
    rho_inf: float = 0.8
    bump: bool = True               # False: gravity and velocity steps only

    @property
    def bump_duration(self) -> float:
        return self.length / self.speed

    def bump_start(self) -> float:
        """Time the front ground nodes start to rise."""
        return self.gravity_time + self.ramp_time + self.hold_time + self.pad

    def drive(self, t0: float, x0: float) -> Callable[[float], float]:
        return speed_ramp(t0, x0, self.speed, self.ramp_time)

    def speed_at(self, t):
        s = np.clip((np.asarray(t, float) - self.gravity_time) / self.ramp_time, 0.0, 1.0)
        return self.speed * s

    def phases(self, wheelbase: float) -> list["Phase"]:
        """The dynamic phases (after gravity) with their steps (:class:`StepPolicy`)."""
        p = self.steps
        t1 = self.gravity_time
        t_ramp = t1 + self.ramp_time
        t_hold = t_ramp + self.hold_time
        front = self.bump_start()
        rear = front + wheelbase / self.speed
        dur = self.bump_duration
        end = rear + dur + self.after
        h_ramp, h_bump = p.ramp_step(), p.bump_step(dur)
        out = [Phase("ramp", t1, t_ramp, h_ramp, TABLE_6_2),
               Phase("hold", t_ramp, t_hold, h_ramp, TABLE_6_2)]
        if not self.bump:
            return [ph for ph in out if ph.t1 - ph.t0 > 1e-12]
        out.append(Phase("pad", t_hold, front, h_ramp, TABLE_6_3))
        # fine windows over each bump, ring-down after it, the wheel-hop step elsewhere; where
        # windows overlap the finer step wins
        windows = []
        for name, a in (("front bump", front), ("rear bump", rear)):
            windows.append((a, a + dur, name, h_bump))
            windows.append((a + dur, a + dur + p.ring_time,
                            name.replace("bump", "ring-down"), p.free_step()))
        cuts = sorted({front, end, *(w[0] for w in windows), *(w[1] for w in windows)})
        cuts = [c for c in cuts if front <= c <= end]
        for a, b in zip(cuts, cuts[1:]):
            if b - a <= 1e-12:
                continue
            cover = [w for w in windows if w[0] <= a + 1e-12 and w[1] >= b - 1e-12]
            name, h = min(((w[2], w[3]) for w in cover), key=lambda x: x[1],
                          default=("settling", p.suspension_step()))
            if out[-1].name == name and abs(out[-1].step - h) < 1e-15:
                out[-1] = Phase(name, out[-1].t0, b, h, TABLE_6_3)
            else:
                out.append(Phase(name, a, b, h, TABLE_6_3))
        return [ph for ph in out if ph.t1 - ph.t0 > 1e-12]


@dataclass(frozen=True)
class Phase:
    """A stretch of the manoeuvre with one fixed step and one set of ground boundary
    conditions (every step is recorded)."""

    name: str
    t0: float
    t1: float
    step: float
    pinned: tuple[str, ...]

    @property
    def n_steps(self) -> int:
        return max(1, int(math.ceil((self.t1 - self.t0) / self.step - 1e-9)))


@dataclass
class Event:
    """Something a user must know about a run: ``kind`` is ``spring_stop``, ``wheel_lift``
    or ``diverged``; ``time`` in s (simulated); ``where`` a corner or phase."""

    kind: str
    time: float
    where: str
    detail: str

    def as_dict(self):
        return {"kind": self.kind, "time_s": self.time, "where": self.where,
                "detail": self.detail}


@dataclass
class BumpRun:
    """What :func:`run_bump` produced: the recorder with the histories, the settle, the
    phases as run, timings and events (a diverged run keeps what was computed)."""

    manoeuvre: BumpManoeuvre
    settle: SettleResult
    recorder: object
    phases: list[Phase]
    wall_s: dict[str, float] = field(default_factory=dict)
    steps: int = 0
    simulated_s: float = 0.0
    events: list[Event] = field(default_factory=list)
    completed: bool = True
    axle_times: dict[str, float] = field(default_factory=dict)
    phase_wall: list = field(default_factory=list)   # (phase, steps, wall s, Newton, Jacobians)


def run_bump(vm: VehicleMBD, manoeuvre: BumpManoeuvre = BumpManoeuvre(), nodes=(),
             progress: Callable[[float, float, str], None] | None = None) -> BumpRun:
    """Gravity settle, speed ramp and hold, bump (module docstring) on ``vm``; histories of
    ``nodes`` (chassis node names) besides the standard channels (``mbd/history.py``).

    One generalized-alpha solver runs the whole dynamic part: each phase sets its step and
    runs to its end (a new step size needs a new Newton matrix, so one Jacobian per phase;
    modified Newton keeps it otherwise). Every step is recorded. A step whose Newton iteration
    fails ends the run: the histories up to it are kept and a ``diverged`` event names the time
    and the step."""
    from .history import attach_recorder

    rec = attach_recorder(vm, nodes)
    vm.mbs.Assemble()
    t_start = time.perf_counter()
    settled = settle(vm, manoeuvre.load_steps, manoeuvre.gravity_time)
    wall = {"settle_s": time.perf_counter() - t_start}
    wheelbase = vm.fe.suspension.wheelbase()
    phases = _merged(manoeuvre.phases(wheelbase))
    front = manoeuvre.bump_start()
    axle_t = {"front": front, "rear": front + wheelbase / manoeuvre.speed}
    run = BumpRun(manoeuvre, settled, rec, phases, wall, axle_times=axle_t)
    axle_of = {c.name: c.axle for c in vm.fe.suspension.corners}
    h, dur = manoeuvre.height, manoeuvre.bump_duration

    def bump(corner, t):
        b, _ = cam_bump(t - axle_t[axle_of[corner]], h, dur)
        return -float(b)                          # the ground rises: -z (SAE)
    x0 = float(vm.mbs.GetNodeOutput(vm.chassis_node, _coords())[0])
    vm.user["drive"] = manoeuvre.drive(manoeuvre.gravity_time, x0)
    vm.user["bump"] = bump
    vm.set_drive(True)
    vm.set_ground(phases[0].pinned)

    def on_phase(ph: Phase) -> None:
        if set(ph.pinned) != set(phases[0].pinned):
            vm.set_ground(ph.pinned)
    return run_phases(vm, manoeuvre, phases, run, rec, t_start, progress, on_phase)


def run_phases(vm: VehicleMBD, manoeuvre, phases: list[Phase], run, rec, t_start: float,
               progress=None, on_phase: Callable[[Phase], None] | None = None):
    """Run the dynamic phases with one generalized-alpha solver: each phase sets its fixed
    step and runs to its end (``on_phase(ph)`` first switches its boundary conditions); a
    phase whose Newton iteration fails ends the run with a ``diverged`` event, the histories
    up to it kept. Fills ``run`` (steps, wall times, events) and returns it."""
    import exudyn as exu

    t_total = phases[-1].t1
    state = {"phase": phases[0].name, "wall": 0.0}
    def pre_step(mbs, t):
        if progress is not None and time.perf_counter() - state["wall"] > 0.1:
            state["wall"] = time.perf_counter()
            progress(float(t), t_total, state["phase"])
        return True
    vm.mbs.SetPreStepUserFunction(pre_step)
    ss = simulation_settings(rho_inf=manoeuvre.rho_inf)
    tune = getattr(manoeuvre, "tune_settings", None)
    if tune is not None:                           # a manoeuvre's own Newton settings
        tune(ss)
    ss.timeIntegration.startTime = phases[0].t0
    ss.timeIntegration.endTime = t_total
    ss.timeIntegration.numberOfSteps = max(1, int(round((t_total - phases[0].t0)
                                                        / phases[0].step)))
    ss.solution.sensors.writePeriod = 1e-12        # every step
    solver = exu.MainSolverImplicitSecondOrder()
    t0_dyn = time.perf_counter()
    try:
        solver.InitializeSolver(vm.mbs, ss)
        for ph in phases:
            t_phase = time.perf_counter()
            state["phase"] = ph.name
            if on_phase is not None:
                on_phase(ph)
            h_ph = (ph.t1 - ph.t0) / ph.n_steps
            it = solver.it
            it.currentStepSize = it.initialStepSize = it.maxStepSize = it.minStepSize = h_ph
            it.endTime = ph.t1
            # exudyn's fixed-step time is startTime + index * h: restart the count per phase
            it.startTime, it.currentTime, it.currentStepIndex = ph.t0, ph.t0, 0
            try:
                ok = bool(solver.SolveSteps(vm.mbs, ss)) and _finite_state(vm)
                why = "Newton did not converge" if not ok else ""
            except Exception as exc:              # exudyn raises on a singular system
                ok, why = False, str(exc).splitlines()[0][:200]

            done = int(round((min(float(it.currentTime), ph.t1) - ph.t0) / h_ph))
            run.steps += done
            run.phase_wall.append((ph.name, done, time.perf_counter() - t_phase,
                                   int(it.newtonStepsCount), int(it.newtonJacobiCount)))
            if not ok:
                run.completed = False
                t_fail = float(it.currentTime)
                run.events.append(Event("diverged", t_fail, ph.name,
                                        f"solve stopped in step {run.steps + 1} "
                                        f"(h = {h_ph:.3g} s) at t = {t_fail:.6f} s: {why}"))
                break
            run.simulated_s = ph.t1 - manoeuvre.gravity_time
            if progress is not None:
                progress(ph.t1, t_total, ph.name)
    finally:
        try:
            solver.FinalizeSolver(vm.mbs, ss)
        finally:
            vm.mbs.SetPreStepUserFunction(0)
    rec.collect(skip_first=False)
    if not run.completed and len(rec.times()):
        run.simulated_s = float(rec.times()[-1]) - manoeuvre.gravity_time
    run.wall_s["dynamic_s"] = time.perf_counter() - t0_dyn
    run.wall_s["total_s"] = time.perf_counter() - t_start
    run.events.extend(check_events(vm, run))
    return run


def _merged(phases: list[Phase]) -> list[Phase]:
    """Neighbouring phases with the same step and boundary conditions run as one."""
    out = [phases[0]]
    for ph in phases[1:]:
        last = out[-1]
        if abs(ph.step - last.step) < 1e-15 and set(ph.pinned) == set(last.pinned):
            out[-1] = Phase(f"{last.name}+{ph.name}" if ph.name not in last.name else last.name,
                            last.t0, ph.t1, ph.step, last.pinned)
        else:
            out.append(ph)
    return out


def _coords():
    import exudyn as exu

    return exu.OutputVariableType.Coordinates


def _finite_state(vm: VehicleMBD) -> bool:
    q = vm.mbs.systemData.GetODE2Coordinates()
    return bool(np.all(np.isfinite(q)))


def check_events(vm: VehicleMBD, run: BumpRun) -> list[Event]:
    """Springs outside their stops and tyres in tension (a real wheel would lift), each with
    the first time it happens."""
    rec = run.recorder
    t = rec.times()
    events = []
    if not len(t):
        return events
    for c in vm.corners:
        mc = vm.spring(c)
        stops = mc.connector.behaviour.stops if mc.connector.behaviour else None
        dl = rec.array("spring_len", (c,))[:, 0] - mc.connector.initial_length
        if stops is not None:
            out = np.flatnonzero((dl < stops[0]) | (dl > stops[1]))
            if len(out):
                i = out[0]
                events.append(Event("spring_stop", float(t[i]), c,
                                    f"spring travel {dl[i] * 1e3:+.2f} mm beyond its stops "
                                    f"{stops[0] * 1e3:+.1f}/{stops[1] * 1e3:+.1f} mm"))
        f = rec.array("tyre_f", (c,))[:, 0]     # k U1 + c U1': negative in compression
        lift = np.flatnonzero(f > 0)
        if len(lift):
            i = lift[0]
            events.append(Event("wheel_lift", float(t[i]), c,
                                f"tyre connector in tension ({f[i]:.1f} N): the wheel would "
                                "leave the ground"))
    return events
