"""The equivalent-static-loads outer loop of ``chassisfe optimise --refresh-loads``
(docs/optimisation.md, "Closing the loop").

The load cases the optimiser sizes for are the chassis loads of a car state: the quasi-static
standard states (``analyses/loads/quasi_static.py``) solve the whole car on its suspension, so its
pickup loads depend on the chassis's stiffness and mass (how the load shares between the
corners, the inertia of a lighter chassis). The loop (Park's equivalent static loads
method, Struct. Multidisc. Optim. 2011, one outer iteration):

1. the cases of the hand-made car; optimise;
2. the cases recomputed on the optimised car; how far each pickup load moved
   (``load_change``);
3. optimise once more, from the hand-made design, under the refreshed cases.

With ``manoeuvres`` (``--refresh-manoeuvres bump,skidpad``) the named manoeuvres
(``analyses/loads/batch.py``) are run as Dask tasks on the hand-made car, their distilled critical
instants join the quasi-static cases in step 1, and run again on the optimised car in step 2.
A manoeuvre's critical instants move in time when the car changes, so its cases are not paired
one to one: the change is that of the envelope, per pickup node the peak force over the
manoeuvres' cases (``envelope_change``), over the largest old peak, in per cent.

The change of a case is max over its pickup nodes of |F_new - F_old| (the force vector's
norm) over the largest |F_old| of the case, in per cent; the loop reports the largest over the
cases and where it is.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import SolverError
from ...model.loadcases import LoadCase
from ...model.vehicle import Vehicle
from ..loads import batch, quasi_static
from ..loads.tasks import Task
from . import optimise


def load_change(old: list[LoadCase], new: list[LoadCase]) -> dict:
    """Per case and overall the largest pickup load change (module docstring), per cent."""
    per_case, worst = {}, {"change_pct": 0.0, "case": None, "node": None}
    for a, b in zip(old, new):
        nodes = sorted(set(a.loads) | set(b.loads))
        fa = np.array([np.asarray(a.loads.get(n, (0.0,) * 3), float)[:3] for n in nodes])
        fb = np.array([np.asarray(b.loads.get(n, (0.0,) * 3), float)[:3] for n in nodes])
        scale = np.linalg.norm(fa, axis=1).max() if len(nodes) else 0.0
        if scale == 0:
            continue
        diff = np.linalg.norm(fb - fa, axis=1) / scale * 100
        k = int(np.argmax(diff))
        per_case[a.name] = {"change_pct": float(diff[k]), "node": nodes[k],
                            "largest_n": float(scale)}
        if diff[k] > worst["change_pct"]:
            worst = {"change_pct": float(diff[k]), "case": a.name, "node": nodes[k]}
        accel = np.linalg.norm(np.subtract(b.acceleration, a.acceleration))
        per_case[a.name]["acceleration_change"] = float(accel)
    return {"max": worst, "cases": per_case}


def envelope_change(old: list[LoadCase], new: list[LoadCase]) -> dict:
    """Per pickup node the peak force |F| over the cases, old and new; the largest change
    over the largest old peak, per cent (module docstring)."""
    def peaks(cases):
        out: dict[str, float] = {}
        for c in cases:
            for n, v in c.loads.items():
                out[n] = max(out.get(n, 0.0), float(np.linalg.norm(np.asarray(v, float)[:3])))
        return out
    a, b = peaks(old), peaks(new)
    scale = max(a.values(), default=0.0)
    if scale == 0:
        return {"change_pct": 0.0, "node": None, "largest_n": 0.0}
    nodes = sorted(set(a) | set(b))
    diff = [abs(b.get(n, 0.0) - a.get(n, 0.0)) / scale * 100 for n in nodes]
    k = int(np.argmax(diff))
    return {"change_pct": float(diff[k]), "node": nodes[k], "largest_n": float(scale),
            "peak_old_n": a.get(nodes[k], 0.0), "peak_new_n": b.get(nodes[k], 0.0)}


class TaskFailed(SolverError):
    """A manoeuvre task of the loop failed or did not complete: the loop stops (the optimum
    would miss its loads); ``chassisfe optimise`` exits with code 3, nothing written."""


def manoeuvre_cases(vehicle: Vehicle, tasks: list[Task], workers: int = 2,
                    scheduler: str | None = None) -> list[LoadCase]:
    """The distilled critical instants of ``tasks`` run on Dask (``batch.run_batch``); a
    task that failed or did not complete stops the loop with its one-line error
    (:class:`TaskFailed`)."""
    results = batch.run_batch(vehicle, tasks, workers, scheduler)
    for r in results:
        if not r.completed:
            why = r.error if not r.ok else f"did not complete ({r.distilled.summary['stop']})"
            raise TaskFailed(f"{r.task.label} on {vehicle.variant}: {why}")
    return [c.case for r in results for c in r.distilled.cases]


def quasi_static_cases(vehicle: Vehicle) -> list[LoadCase]:
    return [c.load_case for c in quasi_static.run(vehicle).cases]


@dataclass
class RefreshResult:
    first: optimise.OptimisationResult
    second: optimise.OptimisationResult
    change: dict


def run(vehicle: Vehicle, design, options: optimise.OptimiseOptions,
        cases: list[LoadCase] | None = None, manoeuvres: list[Task] = (),
        progress=None, phases=None) -> RefreshResult:
    """The loop of the module docstring on the quasi-static standard states (``cases``: the
    hand-made car's, when already computed) and the critical instants of ``manoeuvres``;
    ``progress(iteration, maxiter, row)`` told of each SLSQP iteration of both optimisations
    (``optimise.minimise``), ``row["pass"]`` 1 or 2; ``phases(phase, row)`` of the later
    phases of both (``optimise.run``, ``row["pass"]`` too) and of the refresh between them
    (``"refresh"``, row ``{"what": ...}``: the manoeuvres on the hand-made car, the
    quasi-static states and the manoeuvres on the optimised one)."""
    def told(n):
        if progress is None:
            return None
        return lambda iteration, maxiter, row: progress(iteration, maxiter, {**row, "pass": n})

    def phases_of(n):
        if phases is None:
            return None
        return lambda phase, row: phases(phase, {**row, "pass": n})

    def refresh(what: str) -> None:
        if phases is not None:
            phases("refresh", {"what": what})
    cases = quasi_static_cases(vehicle) if cases is None else cases
    if manoeuvres:
        refresh(f"{len(manoeuvres)} manoeuvre(s) on the hand-made car")
    mbd_old = manoeuvre_cases(vehicle, list(manoeuvres), options.workers,
                              options.scheduler) if manoeuvres else []
    first = optimise.run(vehicle, design, cases + mbd_old, options, told(1), phases_of(1))
    optimised = first.optimised_vehicle()
    refresh("the quasi-static states of the optimised car")
    refreshed = quasi_static_cases(optimised)
    change = load_change(cases, refreshed)
    mbd_new = []
    if manoeuvres:
        refresh(f"{len(manoeuvres)} manoeuvre(s) on the optimised car")
        mbd_new = manoeuvre_cases(optimised, list(manoeuvres), options.workers,
                                  options.scheduler)
        change["manoeuvres"] = envelope_change(mbd_old, mbd_new)
    second = optimise.run(vehicle, design, refreshed + mbd_new, options, told(2),
                          phases_of(2))
    second.timings["refresh_first_run_s"] = sum(v for k, v in first.timings.items()
                                                if k.endswith("_s"))
    return RefreshResult(first, second, change)
