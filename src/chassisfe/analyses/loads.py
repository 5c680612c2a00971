"""Design loads of the chassis: the load cases, their envelope per pickup, and their ranking by
the chassis strain energy (``chassisfe loads``).

The quasi-static states (``analyses/quasi_static.py``, by default the common "3 g bump, 2 g
braking, 1.5 g cornering" set and its combinations) give one load case each; every case is
solved on the bare chassis by inertia relief (``analyses/chassis_loads.py``), which gives its
strain energy (the ranking) and its unbalance (the check that the case is self-consistent).

Manoeuvres add the distilled cases (``analyses/distill.py``): each manoeuvre run, and each
point of a parameter sweep, is one independent :class:`Task` on Dask (``run_batch``: an
embedded ``dask.distributed.LocalCluster`` of processes, or an existing scheduler). A task
runs the manoeuvre and distils it in the worker (the multibody objects do not pickle) and
returns a :class:`TaskResult`: the distilled cases and checks, or the error, so one failing
task loses nothing else. A manoeuvre plugs in through :data:`MANOEUVRES`
(:func:`register_manoeuvre`: a name, an options factory taking field overrides, and the run
function ``run(vehicle, options) -> ManoeuvreResult``).
"""

from __future__ import annotations

import itertools
import logging
import time
import traceback
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from ..assembly.chassis import build_chassis
from ..assembly.loads import require_balance
from ..errors import InputError
from ..fe.mesh import MeshOptions
from ..fe.solvers import one_blas_thread
from ..model.loadcases import STANDARD_STATES, LoadCase
from ..model.vehicle import Vehicle
from . import bump, chassis_loads, quasi_static, turn
from .distill import Distilled, distill

COMPONENTS = ("fx", "fy", "fz")


# --- the manoeuvre registry and the tasks ----------------------------------------------------

@dataclass(frozen=True)
class ManoeuvreEntry:
    """``options(**overrides)`` the manoeuvre's options dataclass (its defaults, then the
    overrides); ``run(vehicle, options) -> ManoeuvreResult``; ``extra_times``: instants (s
    after the settle ends, e.g. a steady phase) distilled besides the critical ones."""

    name: str
    options: Callable[..., object]
    run: Callable
    extra_times: Callable[[object], tuple[float, ...]] = lambda options: ()


def _turn_options(**overrides):
    """A short connector turn: 30 m radius at 11.2 m/s (thesis 6.2.1), a 2 s ramp, the rigid
    kinematics (one yaw rate: the thesis's Eq. 6.7 pulls the front track apart over a turn,
    21 mm in 20 deg on examples/pushrod_arb, whose springs then sit on their stops at up to
    53 kN: loads of the kinematics, not of the car; docs/own-car.md)."""
    base = dict(tyre="connector", ramp_time=2.0, hold_time=0.5, kinematics="rigid")
    return turn.TurnOptions(**{**base, **overrides})


MANOEUVRES: dict[str, ManoeuvreEntry] = {}


def register_manoeuvre(name: str, options: Callable[..., object], run: Callable,
                       extra_times=lambda options: ()) -> None:
    """Make a manoeuvre available to ``chassisfe loads --manoeuvres`` (module docstring)."""
    MANOEUVRES[name] = ManoeuvreEntry(name, options, run, extra_times)


def _steady(options) -> tuple[float, ...]:
    """The end of the steady speed hold (s after the settle), just before what follows."""
    return (options.ramp_time + 0.9 * options.hold_time,)


register_manoeuvre("bump", bump.BumpOptions, bump.run, _steady)
register_manoeuvre("turn", _turn_options, turn.run, _steady)


@dataclass(frozen=True)
class Task:
    """One manoeuvre run: ``label`` (the manoeuvre and its sweep values), the registry name,
    the option overrides (field -> value, SI as the options dataclass takes them)."""

    label: str
    manoeuvre: str
    overrides: tuple[tuple[str, object], ...] = ()


@dataclass
class TaskResult:
    """What a task sends back: the distilled cases (``distilled``) or ``error`` (one line) and
    its ``traceback``; the worker's wall time and CPU time (their ratio: the share of a core
    the task got)."""

    task: Task
    distilled: Distilled | None = None
    error: str = ""
    traceback: str = ""
    wall_s: float = 0.0
    cpu_s: float = 0.0

    @property
    def ok(self) -> bool:
        return self.distilled is not None


def parse_value(text: str):
    """A sweep or option value: int, float, true/false, or the text itself."""
    low = text.strip().lower()
    if low in ("true", "false"):
        return low == "true"
    for kind in (int, float):
        try:
            return kind(text)
        except ValueError:
            pass
    return text.strip()


def make_tasks(manoeuvres, sweeps: dict[str, list] | None = None,
               overrides: dict[str, object] | None = None) -> list[Task]:
    """Every manoeuvre at every point of the sweeps (the product of their values). A field
    ``name.field`` applies to manoeuvre ``name`` only (``bump.height``); a field a manoeuvre's
    options do not have fails that task."""
    sweeps = dict(sweeps or {})
    overrides = dict(overrides or {})
    tasks = []
    for name in manoeuvres:
        if name not in MANOEUVRES:
            raise InputError(f"unknown manoeuvre {name!r} (one of {', '.join(MANOEUVRES)})",
                             field="--manoeuvres")
        keys = list(sweeps)
        for values in itertools.product(*(sweeps[k] for k in keys)) if keys else [()]:
            point = dict(zip(keys, values))
            mine = {k.split(".", 1)[-1]: v for k, v in {**overrides, **point}.items()
                    if "." not in k or k.split(".", 1)[0] == name}
            label = name + "".join(f" {k.split('.', 1)[-1]}={v}" for k, v in point.items()
                                   if "." not in k or k.split(".", 1)[0] == name)
            tasks.append(Task(label, name, tuple(mine.items())))
    return tasks


def model_overrides(mesh: MeshOptions | None, n_modes: int | None) -> dict:
    out = {}
    if mesh is not None:
        out["mesh"] = mesh
    if n_modes is not None:
        out["n_modes"] = n_modes
    return out


@one_blas_thread          # two workers on two cores: two BLAS threads each would oversubscribe
def run_task(vehicle: Vehicle, task: Task) -> TaskResult:
    """Run and distil one task (in a worker, one BLAS thread); any error is caught and
    returned."""
    t0, c0 = time.perf_counter(), time.process_time()
    try:
        entry = MANOEUVRES[task.manoeuvre]
        options = entry.options(**dict(task.overrides))
        result = entry.run(vehicle, options)
        gravity = result.record.manoeuvre.gravity_time
        extra = tuple(gravity + t for t in entry.extra_times(options))
        return TaskResult(task, distill(result, task.label, extra_times=(gravity,) + extra),
                          wall_s=time.perf_counter() - t0, cpu_s=time.process_time() - c0)
    except Exception as exc:                          # reported, the batch goes on
        line = f"{type(exc).__name__}: {exc}".splitlines()[0]
        return TaskResult(task, None, line, traceback.format_exc(),
                          time.perf_counter() - t0, time.process_time() - c0)


def run_batch(vehicle: Vehicle, tasks: list[Task], n_workers: int = 2,
              scheduler: str | None = None,
              progress: Callable[[TaskResult, int, int], None] | None = None
              ) -> list[TaskResult]:
    """Every task on Dask: an embedded ``LocalCluster`` of ``n_workers`` processes with one
    thread each (the solver is single-threaded), or the scheduler at ``scheduler``;
    ``progress(result, done, total)`` after each finished task. Results in task order."""
    from dask.distributed import Client, LocalCluster, as_completed

    if scheduler is None:
        cluster = LocalCluster(n_workers=int(n_workers), threads_per_worker=1,
                               processes=True, dashboard_address=None,
                               silence_logs=logging.WARNING)
        client = Client(cluster)
    else:
        cluster, client = None, Client(scheduler)
    try:
        shared = client.scatter(vehicle, broadcast=True)
        futures = {client.submit(run_task, shared, t, pure=False, key=f"task-{k}"): k
                   for k, t in enumerate(tasks)}
        out: list[TaskResult | None] = [None] * len(tasks)
        done = 0
        for fut in as_completed(futures):
            k = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:                  # the worker itself died
                res = TaskResult(tasks[k], None, f"{type(exc).__name__}: {exc}")
            out[k] = res
            done += 1
            if progress is not None:
                progress(res, done, len(tasks))
        return out
    finally:
        client.close()
        if cluster is not None:
            cluster.close()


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
        return [t.distilled for t in self.tasks if t.ok]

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
        tasks: list[Task] = (), n_workers: int = 2, scheduler: str | None = None,
        progress=None) -> LoadsResult:
    """Quasi-static load cases of ``states``, the distilled cases of the manoeuvre ``tasks``
    (on Dask, :func:`run_batch`), and the chassis's response to each (on ``mesh``)."""
    qs = quasi_static.run(vehicle, states, mesh)
    cases = [c.load_case for c in qs.cases]
    t0 = time.perf_counter()
    done = run_batch(vehicle, list(tasks), n_workers, scheduler, progress) if tasks else []
    wall = time.perf_counter() - t0
    for t in done:
        if t.ok:
            cases += [replace(c.case, source={**c.case.source, "label": t.task.label})
                      for c in t.distilled.cases]
    chassis = build_chassis(vehicle, mesh)
    require_balance(chassis.model, cases, chassis.model.centre_of_mass())   # the invariant
    response = chassis_loads.solve(chassis, cases)
    held = {name: how.describe() for c in vehicle.require_suspension().corners
            for name, (_, how) in c.off_frame_points().items()}
    return LoadsResult(vehicle.name, vehicle.variant, cases, qs, response, done, wall, held)


__all__ = ["MANOEUVRES", "LoadsResult", "Task", "TaskResult", "make_tasks",
           "register_manoeuvre", "run", "run_batch", "run_task"]
