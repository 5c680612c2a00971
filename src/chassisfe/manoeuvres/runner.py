"""The manoeuvre contract: a manoeuvre is a list of phases run by one runner into one run record.

A :class:`Manoeuvre` says what it adds to the multibody vehicle (:meth:`~Manoeuvre.prepare`),
its phases after the gravity settle (:meth:`~Manoeuvre.phases`: name, time span, step,
the ground boundary conditions, and a ``start`` hook that switches drivers and connectors in
the current state), its own history variables, events and summary. :func:`run_manoeuvre`
does the rest for every manoeuvre alike:

1. the recorder's standard channels (``manoeuvres/history.py``) and the manoeuvre's items, one
   ``Assemble``;
2. the gravity settle (Table 6.1, ``manoeuvres/settle.py``);
3. the phases on one generalized-alpha solver (a new step size needs a new Newton matrix, so
   one Jacobian per phase; modified Newton keeps it otherwise). A phase whose Newton
   iteration fails ends the run with a ``diverged`` event, the histories up to it kept; an
   exception inside a user function is raised as :class:`~chassisfe.errors.UserFunctionError`
   (a bug, not a divergence); Ctrl-C ends the run with an ``interrupted`` event;
4. the :class:`RunRecord`: the histories as an xarray Dataset (units and a description on
   every variable), the events, the phases as run with their wall times and Newton counts.

Adding a manoeuvre means writing a class with these methods (``manoeuvres/speed_step.py`` is
the smallest, the thesis's straight-line speed step of Table 6.2 alone).
"""

from __future__ import annotations

import logging
import time
from typing import Any, Callable

import numpy as np

from ..errors import UserFunctionError
from ..fe.blas import one_blas_thread
from .contract import Event, Manoeuvre, Phase, RunRecord, SolverSettings, Variable
from .history import attach_recorder
from .newton_matrix import NewtonMatrixRenewal
from .records import (history_dataset, peak_pickup_loads, plausibility_events,
                      spring_and_tyre_events)
from .settle import settle
from ..mbd.vehicle import VehicleMBD

__all__ = ["Event", "Manoeuvre", "Phase", "RunRecord", "SolverSettings", "Variable",
           "run_manoeuvre", "history_dataset", "peak_pickup_loads", "spring_and_tyre_events",
           "speed_ramp", "chassis_x0"]
log = logging.getLogger(__name__)


def run_manoeuvre(vm: VehicleMBD, manoeuvre: Manoeuvre, nodes=(),
                  progress: Callable[[float, float, str], None] | None = None) -> RunRecord:
    """Settle, run the phases and collect the record (module docstring); histories of
    ``nodes`` (chassis node names) besides the standard channels."""
    rec = attach_recorder(vm, nodes)
    record = RunRecord(manoeuvre, None, rec, [])
    manoeuvre.prepare(vm, record)
    vm.mbs.Assemble()
    t_start = time.perf_counter()
    record.settle = settle(vm, manoeuvre.load_steps, manoeuvre.gravity_time)
    record.wall_s["settle_s"] = time.perf_counter() - t_start
    record.phases = manoeuvre.phases(vm, record)
    log.info("%s: %d phases to t = %.3f s", manoeuvre.name, len(record.phases),
             record.phases[-1].t1)
    _run_phases(vm, manoeuvre, record, progress)
    record.wall_s["total_s"] = time.perf_counter() - t_start
    record.dataset = history_dataset(vm, record)
    record.events.extend(spring_and_tyre_events(vm, record.dataset))
    record.events.extend(plausibility_events(vm, record.dataset))
    record.events.extend(manoeuvre.events(vm, record))
    return record


@one_blas_thread     # the chassis's inertia user functions: BLAS-2 products of ~130 columns
def _run_phases(vm: VehicleMBD, manoeuvre: Manoeuvre, record: RunRecord, progress) -> None:
    import exudyn as exu

    phases, rec = record.phases, record.recorder
    t_total = phases[-1].t1
    state = {"phase": phases[0].name, "wall": 0.0}
    # Any: exudyn's stub declares the solver's methods without self (InitializeSolver(mbs, ss)
    # is read as two arguments too many)
    solver: Any = exu.MainSolverImplicitSecondOrder()
    renew = (NewtonMatrixRenewal(solver, manoeuvre.solver.renewal_cost)
             if manoeuvre.solver.renewal_cost is not None else None)

    def pre_step(mbs, t):
        if renew is not None:
            renew()
        if progress is not None and time.perf_counter() - state["wall"] > 0.1:
            state["wall"] = time.perf_counter()
            progress(float(t), t_total, state["phase"])
        return True
    vm.mbs.SetPreStepUserFunction(pre_step)
    ss = manoeuvre.solver.exudyn_settings()
    ss.timeIntegration.startTime = phases[0].t0
    ss.timeIntegration.endTime = t_total
    ss.timeIntegration.numberOfSteps = max(1, int(round((t_total - phases[0].t0)
                                                        / phases[0].step)))
    ss.solution.sensors.writePeriod = 1e-12        # every step
    t0_dyn = time.perf_counter()
    try:
        solver.InitializeSolver(vm.mbs, ss)
        for ph in phases:
            t_phase = time.perf_counter()
            state["phase"] = ph.name
            if ph.pinned is not None:
                vm.set_ground(ph.pinned)
            if ph.start is not None:
                ph.start(vm, record)
            h_ph = (ph.t1 - ph.t0) / ph.n_steps
            it = solver.it
            it.currentStepSize = it.initialStepSize = it.maxStepSize = it.minStepSize = h_ph
            it.endTime = ph.t1
            # exudyn's fixed-step time is startTime + index * h: restart the count per phase
            it.startTime, it.currentTime, it.currentStepIndex = ph.t0, ph.t0, 0
            stop, why = _solve(vm, solver, ss)
            done = int(round((min(float(it.currentTime), ph.t1) - ph.t0) / h_ph))
            record.steps += done
            record.phase_wall.append((ph.name, done, time.perf_counter() - t_phase,
                                      int(it.newtonStepsCount), int(it.newtonJacobiCount)))
            if stop:
                record.completed, record.stop = False, stop
                t_fail = float(it.currentTime)
                detail = (f"solve stopped in step {record.steps + 1} (h = {h_ph:.3g} s) at "
                          f"t = {t_fail:.6f} s: {why}" if stop == "diverged" else
                          f"stopped by the user at t = {t_fail:.6f} s; the histories up to "
                          "there are kept")
                record.events.append(Event(stop, t_fail, ph.name, detail))
                log.warning("%s in phase %s at t = %.6f s", stop, ph.name, t_fail)
                break
            record.simulated_s = ph.t1 - manoeuvre.gravity_time
            if progress is not None:
                progress(ph.t1, t_total, ph.name)
    finally:
        try:
            solver.FinalizeSolver(vm.mbs, ss)
        finally:
            vm.mbs.SetPreStepUserFunction(0)
            rec.collect(skip_first=False)
            record.wall_s["dynamic_s"] = time.perf_counter() - t0_dyn
    if not record.completed and len(rec.times()):
        record.simulated_s = float(rec.times()[-1]) - manoeuvre.gravity_time


def _solve(vm: VehicleMBD, solver, ss) -> tuple[str, str]:
    """One phase's steps: ("", "") if done, ("diverged", why) or ("interrupted", "").

    exudyn reports an exception in a Python user function as a ModelError naming it: a
    KeyboardInterrupt there is Ctrl-C; anything else is a bug or a bad input, raised."""
    import exudyn as exu

    try:
        ok = bool(solver.SolveSteps(vm.mbs, ss))
    except KeyboardInterrupt:
        return "interrupted", ""
    except exu.ModelError as exc:
        text = str(exc)
        if "KeyboardInterrupt" in text:
            return "interrupted", ""
        if "USER FUNCTION" in text:
            lines = [s.strip() for s in text.splitlines() if s.strip()]
            raise UserFunctionError(" ".join(lines[:2])) from None
        return "diverged", text.splitlines()[0][:200]
    except Exception as exc:              # exudyn raises on a singular system
        return "diverged", str(exc).splitlines()[0][:200]
    if not ok:
        return "diverged", "Newton did not converge"
    if not np.all(np.isfinite(vm.mbs.systemData.GetODE2Coordinates())):
        return "diverged", "the state is not finite"
    return "", ""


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


def chassis_x0(vm: VehicleMBD) -> float:
    """The chassis frame's x coordinate now (the start of a drive)."""
    import exudyn as exu

    return float(vm.mbs.GetNodeOutput(vm.chassis_node, exu.OutputVariableType.Coordinates)[0])
