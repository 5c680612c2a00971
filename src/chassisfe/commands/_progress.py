"""Progress of the long steps on stderr: the multibody build's stages and the manoeuvre's
simulated time (a live bar on a terminal), the optimiser's iterations and the fit's
evaluations (a line each), every one with its elapsed wall time and an estimate of what is
left.

On a terminal the bar is rich's live display; on anything else (a pipe, a file, CliRunner) the
build's stages are plain lines and the bar prints its last state once, with no cursor
movement or colour codes (rich leaves them out when the console is not a terminal). ``-q``
(``console.quiet``) prints none of it. The estimates: the build's from the stages' shares
measured on the example (``mbd.build_progress.BUILD_STAGES``) scaled by how long the stages so far
took against them; an iteration's or evaluation's from the mean time per item so far and the
items the limit leaves (``--maxiter``, ``--max-evaluations``): an upper bound, as the
optimiser and the fit usually stop before their limits.
"""

from __future__ import annotations

import math
import time

from rich.markup import escape
from rich.progress import (BarColumn, Progress, ProgressColumn, TaskID, TextColumn,
                           TimeElapsedColumn, TimeRemainingColumn)
from rich.text import Text

from ._common import console


def clock(seconds: float | None) -> str:
    """``4.2 s`` under a minute, ``m:ss`` (``h:mm:ss`` from an hour), ``-:--`` unknown."""
    if seconds is None or not seconds == seconds or seconds == float("inf"):
        return "-:--"
    if seconds < 59.95:
        return f"{max(seconds, 0.0):.1f} s"
    s = int(round(seconds))
    h, m = divmod(s // 60, 60)
    return f"{h}:{m:02d}:{s % 60:02d}" if h else f"{m}:{s % 60:02d}"


def build_left(elapsed: float, done: float, total: float, elapsed_at_done: float) -> float:
    """Seconds left of a build ``done`` of ``total`` expected seconds in (the stages' shares,
    ``BUILD_STAGES``), ``elapsed`` now and ``elapsed_at_done`` when the last stage started:
    the example's times scaled by this build's pace so far (none yet: the example's)."""
    pace = elapsed_at_done / done if done > 0 and elapsed_at_done > 0 else 1.0
    return max(total * pace - elapsed, 0.0)


def items_left(elapsed: float, done: int, limit: int) -> float | None:
    """Seconds left if each of the ``limit - done`` items still allowed takes the mean so far."""
    if done <= 0:
        return None
    return elapsed / done * max(limit - done, 0)


def say_plain(text: str) -> None:
    console.print(escape(text), highlight=False, soft_wrap=True)


class _Left(ProgressColumn):
    """Time left: the build's estimate (``build_left``) for the build's row, rich's own
    (recent speed) for the manoeuvre's."""

    def __init__(self):
        super().__init__()
        self.rich = TimeRemainingColumn()

    def render(self, task) -> Text:
        if "at_done" in task.fields:          # as rich's columns: h:mm:ss
            left = 0.0 if task.finished else build_left(
                task.elapsed or 0.0, task.completed, task.total or 0.0, task.fields["at_done"])
            m, s = divmod(int(math.ceil(left)), 60)
            return Text(f"{m // 60:d}:{m % 60:02d}:{s:02d}", style="progress.remaining")
        return self.rich.render(task)


class BuildDisplay:
    """``progress(stage, done, total)`` for ``mbd.vehicle.build_vehicle_mbd``: a row of
    ``bar`` on a terminal, else a plain line per stage."""

    def __init__(self, bar: Progress | None = None, indent: str = "  "):
        self.bar, self.indent = bar, indent
        self.task: TaskID | None = None
        self.t0 = time.perf_counter()
        self.stage = 0

    def __call__(self, stage: str, done: float, total: float) -> None:
        from ..mbd.build_progress import BUILT

        elapsed = time.perf_counter() - self.t0
        finished = stage == BUILT
        self.stage += 0 if finished else 1
        label = "model built" if finished else f"building the model: {stage}"
        detail = (f"{self.stage} stages" if finished else f"stage {self.stage}")
        if self.bar is not None:
            if self.task is None:
                self.task = self.bar.add_task(label, total=total, at_done=0.0, detail=detail)
            self.bar.update(self.task, description=label, completed=done, total=total,
                            at_done=elapsed, detail=detail)
            return
        left = build_left(elapsed, done, total, elapsed)
        say_plain(f"{self.indent}{label} ({detail}), {clock(elapsed)} elapsed"
                  + ("" if finished else f", about {clock(left)} left"))


def manoeuvre_columns() -> tuple:
    """The bar's columns: what runs, the bar, its ``detail`` (the stage; the model's time),
    elapsed and left."""
    return (TextColumn("[bold]{task.description}"), BarColumn(),
            TextColumn("{task.fields[detail]}"), TimeElapsedColumn(), TextColumn("left"),
            _Left())


def run_manoeuvre(vehicle, options):
    """The spec run on the vehicle (``manoeuvres.simulate``) with its build's stages and then
    a bar in simulated time (the model's t from 0, the gravity step included), each with
    its elapsed and remaining wall time."""
    from ..manoeuvres.simulate import simulate

    live = console.is_terminal and not console.quiet
    with Progress(*manoeuvre_columns(), console=console, transient=False) as bar:
        build = BuildDisplay(bar if live else None)
        task = None

        def progress(t, total, phase):
            nonlocal task
            detail = f"t = {t:.3f} / {total:.3f} s"
            if task is None:
                task = bar.add_task(phase, total=total, detail=detail)
            bar.update(task, total=total, completed=t, description=phase, detail=detail)
        result = simulate(vehicle, options, progress=progress, build_progress=build)
        if task is not None:
            bar.update(task, description="done")
    return result


class IterationLines:
    """``progress(iteration, maxiter, row)`` for ``analyses.design.optimise.minimise``: a
    line per SLSQP iteration with the mass, the worst constraint, the minimum reserve factor,
    the elapsed time and at most how long the iteration limit leaves."""

    def __init__(self, indent: str = "  "):
        self.indent = indent
        self.t0 = time.perf_counter()
        self.started = self.t0
        self.passes = None

    def __call__(self, iteration: int, maxiter: int, row: dict) -> None:
        now = time.perf_counter()
        if row.get("pass") != self.passes:
            self.passes = row.get("pass")
            self.started = now
            if self.passes is not None:
                say_plain(f"{self.indent}optimisation {self.passes} of 2"
                          + (" (the refreshed loads)" if self.passes == 2 else ""))
        if iteration == 0:
            self.started = now                 # the rate from the first iteration on
        say_plain(self.indent + iteration_text(iteration, maxiter, row, now - self.t0,
                                               items_left(now - self.started, iteration,
                                                          maxiter)))

    def phase(self, phase: str, row: dict) -> None:
        """``phases(phase, row)`` for ``analyses.design.optimise.run`` and ``esl.run``: a
        line per report of the discrete repair, the NSGA-II generations, the checks and the
        refresh (:func:`phase_text`)."""
        say_plain(self.indent + phase_text(phase, row))


def phase_text(phase: str, row: dict) -> str:
    """One line for a later phase of the optimisation, e.g. ``discrete 57/2000 evaluations:
    25.941 kg, feasible, 3.2 s elapsed, at most 0:40 left; up FB: violation 0.003`` or
    ``NSGA-II 3/20: 120 designs, 37 feasible, the lightest 25.802 kg, 2.1 s elapsed, at most
    12.0 s left``."""
    if phase == "discrete":
        n, limit, elapsed = row["evaluations"], row["max_evaluations"], row["elapsed_s"]
        left = items_left(elapsed, n, limit)
        if row.get("max_seconds") is not None:
            left = min(left if left is not None else math.inf,
                       max(row["max_seconds"] - elapsed, 0.0))
        state = "feasible" if row["feasible"] else f"violation {row['violation']:.3g}"
        tail = "" if left is None else f", at most {clock(left)} left"
        move = f"; {row['move']}" if row.get("move") else ""
        return (f"discrete {n}/{limit} evaluations: {row['mass_kg']:.3f} kg, {state}, "
                f"{clock(elapsed)} elapsed{tail}{move}")
    if phase == "pareto_start":
        where = (f"connecting to {row['scheduler']}" if row.get("scheduler")
                 else f"starting {row['workers']} Dask worker(s)")
        return f"NSGA-II: {where}"
    if phase == "generation":
        g, total, elapsed = row["generation"], row["generations"], row["elapsed_s"]
        left = items_left(elapsed, g, total)
        lightest = ("none feasible yet" if row["lightest_kg"] is None
                    else f"the lightest {row['lightest_kg']:.3f} kg")
        tail = "" if left is None else f", at most {clock(left)} left"
        return (f"NSGA-II {g}/{total}: {row['evaluations']} designs, {row['feasible']} "
                f"feasible, {lightest}, {clock(elapsed)} elapsed{tail}")
    if phase == "checks":
        return f"checks: twist, free-free modes and strength of the {row['car']} car"
    if phase == "refresh":
        return f"refresh: {row['what']}"
    return f"{phase}: {row}"


def iteration_text(iteration: int, maxiter: int, row: dict, elapsed: float,
                   left: float | None) -> str:
    """``SLSQP 3/200: 24.512 kg, worst constraint strength (KS) +0.012 (feasible), min RF 1.53,
    0:04 elapsed, at most 3:10 left`` (``left`` None: the start, no rate yet)."""
    what = (f"{row['mass_kg']:.3f} kg" if "mass_kg" in row
            else f"objective {row['objective']:.6g}")
    value = row.get("worst_value", -row.get("max_violation", 0.0)) + 0.0   # no -0
    state = "feasible" if row.get("max_violation", 0.0) <= 1e-6 else "infeasible"
    worst = f"worst constraint {row.get('worst_constraint', '?')} {value:+.3g} ({state})"
    rf = (f", min RF {row['min_reserve_factor']:.3f}"
          if row.get("min_reserve_factor") is not None else "")
    tail = "" if left is None else f", at most {clock(left)} left"
    return (f"SLSQP {iteration}/{maxiter}: {what}, {worst}{rf}, {clock(elapsed)} elapsed"
            + tail)


class EvaluationLines:
    """``on_evaluation(n, limit, values, objective)`` for
    ``analyses.testdata.calibration.calibrate``: a line per run of the fit with the
    objective, the parameters, the elapsed time and at most how long the limit leaves."""

    def __init__(self, indent: str = "  "):
        self.indent = indent
        self.t0 = time.perf_counter()

    def __call__(self, n: int, limit: int, values: dict, objective: float) -> None:
        from ..analyses.testdata.calibration_parameters import parameter_units

        elapsed = time.perf_counter() - self.t0
        params = ", ".join(f"{name} {v:.6g}" + (f" {parameter_units(name)}"
                                                 if parameter_units(name) else "")
                           for name, v in values.items())
        left = items_left(elapsed, n, limit)
        say_plain(f"{self.indent}evaluation {n} of at most {limit}: objective {objective:.6g}; "
                  f"{params}; {clock(elapsed)} elapsed"
                  + ("" if left is None else f", at most {clock(left)} left"))
