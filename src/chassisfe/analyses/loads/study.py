"""Design loads of the chassis: the load cases, their envelope per pickup, and their ranking by
the chassis strain energy (``chassisfe loads``).

The quasi-static states (``analyses/loads/quasi_static.py``, by default the common "3 g bump, 2 g
braking, 1.5 g cornering" set and its combinations) give one load case each; every case is
solved on the bare chassis by inertia relief (``analyses/loads/chassis_loads.py``), which gives its
strain energy (the ranking) and its unbalance (the check that the case is self-consistent).

Manoeuvres add the distilled cases (``analyses/loads/distill.py``): each manoeuvre run, and each
point of a parameter sweep, is one :class:`Task` (``analyses/loads/tasks.py``: the tasks and
their checks), run on Dask (``analyses/loads/batch.py``: the batch, its start in the background
while the quasi-static states are solved here, and its warm-ups). This module holds the result
(:class:`LoadsResult`: the cases, the envelope, the ranking) and the entry :func:`run`; the
names of ``tasks`` and ``batch`` are importable from here as before.
"""

from __future__ import annotations

import time
from collections.abc import Sequence
from dataclasses import dataclass, field, replace

import numpy as np

from ...assembly.chassis import build_chassis
from ...assembly.loads import require_balance
from ...fe.mesh import MeshOptions
from ...model.loadcases import STANDARD_STATES, LoadCase
from ...model.vehicle import Vehicle
from . import chassis_loads, quasi_static
from ..cluster import check_scheduler
from .distill import Distilled
from .tasks import (MANOEUVRES, Task, TaskResult, check_tasks, make_tasks, model_overrides,
                    parse_value, register_manoeuvre, split_key)
from .batch import (CACHE_HIT, CACHE_LOGGER, HEAVY_MODULES, Batch, run_batch, run_task,
                    start_batch, warm_reduction, warm_worker)

COMPONENTS = ("fx", "fy", "fz")


# --- the result ------------------------------------------------------------------------------

@dataclass
class LoadsResult:
    vehicle: str
    variant: str
    cases: list[LoadCase]
    quasi_static: quasi_static.QuasiStaticResult
    response: chassis_loads.ChassisLoadResponse
    tasks: list[TaskResult] = field(default_factory=list)
    batch_wall_s: float = 0.0
    held_by: dict[str, str] = field(default_factory=dict)   # off-frame pickup -> its tie

    @property
    def distilled(self) -> list[Distilled]:
        return [t.distilled for t in self.tasks if t.distilled is not None]

    @property
    def failed(self) -> list[TaskResult]:
        """The tasks that failed or whose manoeuvre did not reach its end (diverged): their
        cases are missing or partial, and the command exits with code 3."""
        return [t for t in self.tasks if not t.completed]

    def _where(self, case: LoadCase) -> tuple[str, object]:
        s = case.source
        if s.get("kind") == "manoeuvre":
            return str(s.get("label", s.get("manoeuvre"))), s.get("time_s")
        return "quasi-static", None

    def envelope(self) -> list[dict]:
        """Per loaded node and force component: the largest and the smallest value over the
        cases, with the case that gives it (N, global SAE axes)."""
        nodes = list(dict.fromkeys(n for c in self.cases for n in c.loads))
        rows = []
        for node in nodes:
            f = np.array([c.loads.get(node, (0.0,) * 6)[:3] for c in self.cases])
            for k, comp in enumerate(COMPONENTS):
                hi, lo = int(np.argmax(f[:, k])), int(np.argmin(f[:, k]))
                (hm, ht), (lm, lt) = self._where(self.cases[hi]), self._where(self.cases[lo])
                rows.append({"node": node, "held_by": self.held_by.get(node, "frame node"),
                             "component": comp,
                             "max_n": float(f[hi, k]), "max_case": self.cases[hi].name,
                             "max_manoeuvre": hm, "max_time_s": ht,
                             "min_n": float(f[lo, k]), "min_case": self.cases[lo].name,
                             "min_manoeuvre": lm, "min_time_s": lt})
        return rows

    def ranking(self) -> list[dict]:
        """The cases by chassis strain energy, largest first, with their largest nodal
        force and their unbalance."""
        r = self.response
        order = np.argsort(-r.energy_j)
        return [{"case": self.cases[i].name, "manoeuvre": self._where(self.cases[i])[0],
                 "time_s": self._where(self.cases[i])[1],
                 "critical": self.cases[i].source.get("critical", ""),
                 "strain_energy_j": float(r.energy_j[i]),
                 "largest_load_n": max((float(np.linalg.norm(v[:3]))
                                        for v in self.cases[i].loads.values()), default=0.0),
                 "force_unbalance": float(r.force_unbalance[i]),
                 "moment_unbalance": float(r.moment_unbalance[i])} for i in order]


def run(vehicle: Vehicle, states=STANDARD_STATES, mesh: MeshOptions = MeshOptions(),
        tasks: Sequence[Task] = (), n_workers: int = 2, scheduler: str | None = None,
        progress=None, steering: str = "held") -> LoadsResult:
    """Quasi-static load cases of ``states`` (the steering ``held`` or ``free``,
    analyses/loads/quasi_static.py), the distilled cases of the manoeuvre ``tasks`` (on Dask,
    :func:`run_batch`), and the chassis's response to each (on ``mesh``). The tasks'
    vehicle-dependent options and the scheduler's address are checked first."""
    tasks = list(tasks)
    batch = None
    if tasks:
        check_tasks(vehicle, tasks)
        if scheduler is not None:
            check_scheduler(scheduler)
        # the workers start and warm up while the quasi-static states are solved here
        batch = start_batch(vehicle, tasks, n_workers, scheduler)
    try:
        qs = quasi_static.run(vehicle, states, mesh, steering)
    except BaseException as exc:
        if batch is not None:
            batch.close(interrupted=isinstance(exc, KeyboardInterrupt))
        raise
    cases = [c.load_case for c in qs.cases]
    if not tasks:
        return _response(vehicle, mesh, qs, cases, [], 0.0)
    if batch is not None:
        batch.close_later = True          # the cluster stops while the chassis is solved
    t0 = time.perf_counter()
    try:
        done = run_batch(vehicle, tasks, n_workers, scheduler, progress, started=batch)
        result = _response(vehicle, mesh, qs, cases, done, time.perf_counter() - t0)
    except KeyboardInterrupt:
        if batch is not None:
            batch.close(interrupted=True)
        raise
    finally:
        if batch is not None:
            batch.wait_closed()
    return result


def _response(vehicle: Vehicle, mesh: MeshOptions, qs, cases: list[LoadCase],
              done: list[TaskResult], wall: float) -> LoadsResult:
    """The distilled cases added to ``cases`` and the chassis's response to them all."""
    for t in done:
        if t.distilled is not None:
            cases += [replace(c.case, source={**c.case.source, "label": t.task.label})
                      for c in t.distilled.cases]
    chassis = build_chassis(vehicle, mesh)
    require_balance(chassis.model, cases, chassis.model.centre_of_mass())   # the invariant
    response = chassis_loads.solve(chassis, cases)
    held = {name: how.describe() for c in vehicle.require_suspension().corners
            for name, (_, how) in c.off_frame_points().items()}
    return LoadsResult(vehicle.name, vehicle.variant, cases, qs, response, done, wall, held)


__all__ = ["CACHE_HIT", "CACHE_LOGGER", "HEAVY_MODULES", "MANOEUVRES", "Batch",
           "LoadsResult", "Task", "TaskResult", "check_tasks", "make_tasks", "model_overrides",
           "parse_value", "register_manoeuvre", "run", "run_batch", "run_task", "split_key",
           "start_batch", "warm_reduction", "warm_worker"]
