"""Design loads of the chassis: the load cases, their envelope per pickup, and their ranking by
the chassis strain energy (``chassisfe loads``).

The quasi-static states (``analyses/loads/quasi_static.py``, by default the common "3 g bump, 2 g
braking, 1.5 g cornering" set and its combinations) give one load case each; every case is
solved on the bare chassis by inertia relief (``analyses/loads/chassis_loads.py``), which gives its
strain energy (the ranking) and its unbalance (the check that the case is self-consistent).

Manoeuvres add the distilled cases (``analyses/loads/distill.py``): each manoeuvre run, and each
point of a parameter sweep, is one independent :class:`Task` on Dask (``run_batch``: an
embedded ``dask.distributed.LocalCluster`` of processes, or an existing scheduler). A task
runs the manoeuvre and distils it in the worker (the multibody objects do not pickle) and
returns a :class:`TaskResult`: the distilled cases and checks, or the error, so one failing
task loses nothing else. The manoeuvres are those of the registry (``manoeuvres/registry.py``:
a name, the options dataclass with its defaults, the run function ``run(vehicle, options) ->
ManoeuvreResult`` and the steady instants); :func:`make_tasks` checks every option a task
gets, and :func:`check_tasks` what needs the vehicle, before anything is built or started.

**A batch** (issue 28 item 5): :func:`start_batch` starts the cluster in the background
(``analyses/cluster.StartingClient``) while the command does its own work (the quasi-static
states), and queues on each worker a warm-up (:func:`warm_worker`: exudyn, the manoeuvres, the
multibody build, the distillation, xarray's lazy imports) and, with two workers or more, for
every reduced chassis that two or more tasks share, one build of it into the disk cache
(``mbd/cache.py``; :func:`warm_reduction`), which those tasks wait for: the first tasks do
not all build it at once. :func:`run_batch` then submits the tasks.
``TaskResult.cold_imports`` (the heavy modules a task still had to import) and
``cache_hits`` (its reduced chassis loaded from the cache) tell how warm it was.
"""

from __future__ import annotations

import itertools
import logging
import sys
import time
import traceback
from dataclasses import dataclass, field, replace
from typing import Callable

import numpy as np

from ...assembly.chassis import build_chassis
from ...assembly.loads import require_balance
from ...errors import InputError
from ...fe.mesh import MeshOptions
from ...fe.solvers import one_blas_thread
from ...model.loadcases import STANDARD_STATES, LoadCase
from ...model.vehicle import Vehicle
from . import chassis_loads, quasi_static
from ..cluster import StartingClient, check_scheduler, quiet_distributed, worker_restarts
from .distill import Distilled, distill
from ...manoeuvres.registry import MANOEUVRES, ManoeuvreSpec, lookup, register

COMPONENTS = ("fx", "fy", "fz")


# --- the manoeuvre registry and the tasks ----------------------------------------------------

def register_manoeuvre(spec: ManoeuvreSpec) -> None:
    """Make a manoeuvre available to ``chassisfe loads --manoeuvres`` and ``optimise
    --refresh-manoeuvres`` (``manoeuvres/registry.py``)."""
    register(spec)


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
    the task got); ``restarts``: how often a worker died running it (Dask then ran it again
    on another; ``analyses/cluster.worker_restarts``), ``worker`` the one that finished it."""

    task: Task
    distilled: Distilled | None = None
    error: str = ""
    traceback: str = ""
    wall_s: float = 0.0
    cpu_s: float = 0.0
    restarts: int = 0
    worker: str = ""
    cold_imports: tuple[str, ...] = ()   # of :data:`HEAVY_MODULES`, not imported at its start
    cache_hits: int = 0                  # reduced chassis loaded from the disk cache
    started_at: float = 0.0              # its start and end in the worker (time.time())
    ended_at: float = 0.0

    @property
    def ok(self) -> bool:
        return self.distilled is not None

    @property
    def completed(self) -> bool:
        """Distilled from a run that reached its end (not diverged, not interrupted)."""
        return self.ok and bool(self.distilled.summary.get("completed"))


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


def split_key(key: str, option: str = "--set") -> tuple[str | None, str]:
    """(registry name or None, field) of a ``--set``/``--sweep`` key ``name.field`` or
    ``field`` (``turn-braking.decel``; dashes in a field read as underscores)."""
    name, dot, fld = key.strip().rpartition(".")
    fld = fld.strip().replace("-", "_")
    if not fld or (dot and not name.strip()):
        raise InputError(f"{key!r}: use field=... or manoeuvre.field=...", field=option)
    return (lookup(name, f"{option} {key}").name if dot else None), fld


def _targets(key: str, option: str, chosen: list[str]) -> list[tuple[str, str]]:
    """The (manoeuvre, field) pairs a key sets: its own manoeuvre's, or every chosen
    manoeuvre's that has the field."""
    name, fld = split_key(key, option)
    if name is not None:
        if name not in chosen:
            raise InputError(f"{name} is not one of the manoeuvres run ({', '.join(chosen)})",
                             field=f"{option} {key}")
        return [(name, fld)]
    have = [n for n in chosen if fld in MANOEUVRES[n].fields()]
    if not have:
        raise InputError(f"none of {', '.join(chosen)} has a field {fld!r}",
                         field=f"{option} {key}")
    return [(n, fld) for n in have]


def _checked(spec: ManoeuvreSpec, fld: str, value, where: str):
    """``value`` of ``spec``'s field ``fld``, its type and its own range checked, or the
    one-line InputError at ``where`` (the option and key)."""
    try:
        value = spec.value(fld, value)
        spec.make(**{fld: value})
    except InputError as exc:
        other = f"{exc.field}: " if exc.field and exc.field != fld else ""
        raise InputError(f"{spec.name}: {other}{exc.detail}", field=where) from None
    return value


def make_tasks(manoeuvres, sweeps: dict[str, list] | None = None,
               overrides: dict[str, object] | None = None,
               model: dict[str, object] | None = None) -> list[Task]:
    """Every manoeuvre at every point of its sweeps (the product of their values), every
    option checked against the manoeuvre's spec (``manoeuvres/registry.py``) before anything
    runs. A key ``name.field`` (``bump.height``) applies to that manoeuvre only and must be
    one of ``manoeuvres``; a bare ``field`` to every manoeuvre that has it, and to at least
    one. ``sweeps`` (``--sweep``) and ``overrides`` (``--set``) errors name their option and
    key; ``model`` (the command's own options: ``mesh``, ``n_modes``) errors name the field,
    which the command maps to its option."""
    chosen = list(dict.fromkeys(lookup(n).name for n in manoeuvres))
    per: dict[str, dict] = {n: {"set": {}, "sweep": {}} for n in chosen}
    for key, value in (overrides or {}).items():
        for name, fld in _targets(key, "--set", chosen):
            per[name]["set"][fld] = _checked(MANOEUVRES[name], fld, value, f"--set {key}")
    for key, values in (sweeps or {}).items():
        values = list(values)
        if not values:
            raise InputError(f"{key!r}: no values", field=f"--sweep {key}")
        for name, fld in _targets(key, "--sweep", chosen):
            per[name]["sweep"][fld] = [_checked(MANOEUVRES[name], fld, v, f"--sweep {key}")
                                       for v in values]
    tasks = []
    for name in chosen:
        spec = MANOEUVRES[name]
        for fld, value in (model or {}).items():
            spec.value(fld, value)                    # InputError naming the field
        keys = list(per[name]["sweep"])
        for values in itertools.product(*(per[name]["sweep"][k] for k in keys)):
            point = dict(zip(keys, values))
            mine = {**(model or {}), **per[name]["set"], **point}
            label = name + "".join(f" {k}={v}" for k, v in point.items())
            try:
                spec.make(**mine)
            except InputError as exc:
                if exc.field in (model or {}):
                    raise
                raise InputError(f"{label}: {exc}", field="--set/--sweep") from None
            tasks.append(Task(label, name, tuple(mine.items())))
    return tasks


def check_tasks(vehicle: Vehicle, tasks) -> None:
    """What the tasks need of the vehicle, checked before anything is built (the steering
    input of a radius, the tyre set, the bumped corners): a one-line InputError naming the
    task otherwise."""
    for task in tasks:
        spec = lookup(task.manoeuvre)
        try:
            spec.prepare(vehicle, spec.make(**dict(task.overrides)))
        except InputError as exc:
            where = f"{task.label}: {exc.field}" if exc.field else task.label
            raise InputError(exc.detail, file=exc.file, line=exc.line, field=where) from None


def model_overrides(mesh: MeshOptions | None, n_modes: int | None) -> dict:
    out = {}
    if mesh is not None:
        out["mesh"] = mesh
    if n_modes is not None:
        out["n_modes"] = n_modes
    return out


def _worker() -> str:
    """The Dask worker running this (its address), or "" outside one."""
    try:
        from distributed import get_worker
        return str(get_worker().address)
    except Exception:
        return ""


#: what a task imports on its first run in a fresh worker (several seconds): :func:`warm_worker`
HEAVY_MODULES = ("exudyn", "exudyn.itemInterface", "exudyn.rigidBodyUtilities",
                 "scipy.sparse.linalg", "scipy.linalg", "xarray", "pint",
                 "chassisfe.mbd.vehicle", "chassisfe.manoeuvres.registry",
                 "chassisfe.manoeuvres.simulate", "chassisfe.analyses.loads.distill")
CACHE_LOGGER = "chassisfe.mbd.cache"
CACHE_HIT = "chassis reduction from the cache"     # mbd/cache.py's log line of a hit


class _CacheHits(logging.Handler):
    """Counts the disk cache's hits (its INFO line) while a task runs; every record at or
    above the logger's own level is passed on as before."""

    def __init__(self):
        super().__init__(logging.DEBUG)
        self.hits = 0
        self.logger = logging.getLogger(CACHE_LOGGER)

    def emit(self, record: logging.LogRecord) -> None:
        if record.getMessage().startswith(CACHE_HIT):
            self.hits += 1
        if record.levelno >= self.before and self.logger.parent is not None:
            self.logger.parent.handle(record)

    def __enter__(self):
        self.before, self.propagate = self.logger.getEffectiveLevel(), self.logger.propagate
        self.level_set = self.logger.level
        self.logger.setLevel(logging.INFO)
        self.logger.propagate = False
        self.logger.addHandler(self)
        return self

    def __exit__(self, *exc) -> None:
        self.logger.removeHandler(self)
        self.logger.setLevel(self.level_set)
        self.logger.propagate = self.propagate


def _cold() -> tuple[str, ...]:
    return tuple(m for m in HEAVY_MODULES if m not in sys.modules)


@one_blas_thread          # two workers on two cores: two BLAS threads each would oversubscribe
def run_task(vehicle: Vehicle, task: Task, *after) -> TaskResult:
    """Run and distil one task (in a worker, one BLAS thread); any error is caught and
    returned. ``after``: the warm-ups it waited for (:func:`start_batch`), not used."""
    t0, c0, at = time.perf_counter(), time.process_time(), time.time()
    cold = _cold()
    with _CacheHits() as hits:
        try:
            spec = lookup(task.manoeuvre)
            result = spec.run(vehicle, spec.make(**dict(task.overrides)))
            m = result.record.manoeuvre
            extra = (m.gravity_time,) + tuple(spec.steady(m))
            return TaskResult(task, distill(result, task.label, extra_times=extra),
                              wall_s=time.perf_counter() - t0,
                              cpu_s=time.process_time() - c0, worker=_worker(),
                              cold_imports=cold, cache_hits=hits.hits, started_at=at,
                              ended_at=time.time())
        except Exception as exc:                          # reported, the batch goes on
            line = f"{type(exc).__name__}: {exc}".splitlines()[0]
            return TaskResult(task, None, line, traceback.format_exc(),
                              time.perf_counter() - t0, time.process_time() - c0,
                              worker=_worker(), cold_imports=cold, cache_hits=hits.hits,
                              started_at=at, ended_at=time.time())


def warm_worker(fast: bool | None = None) -> dict:
    """A worker's warm-up: the modules a task imports on its first run (:data:`HEAVY_MODULES`;
    exudyn's fast module if ``fast``, its checked one if False, not imported if None: the
    tasks disagree, and each chooses as it runs), xarray's lazy ones (a Dataset made once).
    Returns the worker, its wall and CPU time, and what was still cold."""
    import importlib

    t0, c0, at = time.perf_counter(), time.process_time(), time.time()
    cold = _cold()
    from ...manoeuvres.simulate import choose_exudyn_module

    if fast is not None:
        choose_exudyn_module(fast)
    for name in HEAVY_MODULES:
        if name.startswith("exudyn") and fast is None:
            continue
        try:
            importlib.import_module(name)
        except ImportError:                # a task reports it as its own error
            pass
    import xarray as xr

    xr.Dataset({"a": ("t", np.zeros(2))}, coords={"t": [0.0, 1.0]}).sel(t=0.0)
    return {"worker": _worker(), "wall_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0, "cold": cold, "started_at": at,
            "ended_at": time.time()}


def _model_key(vehicle: Vehicle, task: Task) -> str | None:
    """What the task's reduced chassis depends on besides the vehicle: its multibody options
    (``manoeuvres/simulate.ManoeuvreSpecBase.model().mbd(step)``), as text; None for a
    manoeuvre whose options have no multibody model."""
    from ...manoeuvres.simulate import smallest_step

    try:
        options = lookup(task.manoeuvre).make(**dict(task.overrides))
        return repr(options.model().mbd(smallest_step(options.resolve(vehicle))))
    except Exception:
        return None


@one_blas_thread
def warm_reduction(vehicle: Vehicle, task: Task) -> dict:
    """``task``'s multibody vehicle built once (in a worker) and dropped: its reduced chassis is
    then in the disk cache for every task that shares it. ``built``: it was not there yet;
    an error is returned (the tasks meet it again and report it)."""
    from ...manoeuvres.simulate import choose_exudyn_module, smallest_step
    from ...mbd.cache import CACHED_STAGE
    from ...mbd.vehicle import build_vehicle_mbd

    t0, c0, at = time.perf_counter(), time.process_time(), time.time()
    stages: list[str] = []
    try:
        options = lookup(task.manoeuvre).make(**dict(task.overrides))
        model = options.model()
        choose_exudyn_module(model.fast_module)
        build_vehicle_mbd(vehicle, model.mbd(smallest_step(options.resolve(vehicle))),
                          lambda stage, done, total: stages.append(stage))
        error = ""
    except Exception as exc:
        error = f"{type(exc).__name__}: {exc}".splitlines()[0]
    return {"task": task.label, "built": "mode basis" in stages and CACHED_STAGE not in stages,
            "error": error, "wall_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0, "worker": _worker(), "started_at": at,
            "ended_at": time.time()}


@dataclass
class Batch:
    """A batch being started (:func:`start_batch`): the client being made, then per worker
    its warm-up and per shared reduced chassis its build, queued. ``warm`` (filled in the
    start's thread): model key -> the future of its :func:`warm_reduction`; ``workers``: the
    futures of :func:`warm_worker`."""

    starting: StartingClient
    warm: dict = field(default_factory=dict)
    workers: list = field(default_factory=list)
    group_of: list = field(default_factory=list)     # per task: its model key (or None)
    dispatched_s: float = float("nan")
    finished_s: float = float("nan")
    started_at: float = field(default_factory=time.time)       # the start (time.time())
    warm_results: dict = field(default_factory=dict)   # "workers", "reductions": their dicts

    close_later: bool = False     # run_batch closes it in the background (then wait_closed)
    closed_s: float = float("nan")

    def close(self, interrupted: bool = False) -> None:
        self.starting.close(interrupted, wait=not self.close_later)
        self.closed_s = time.perf_counter()

    def wait_closed(self) -> None:
        self.starting.wait_closed()

    def timings(self) -> dict:
        """The start, warm-ups and dispatch (s after the start began; the warm-ups' own wall
        and CPU time in the workers)."""
        t0 = self.starting.started_s
        return {"started_at": self.started_at,
                "client_ready_s": self.starting.ready_s - t0,
                "dispatched_s": self.dispatched_s - t0, "finished_s": self.finished_s - t0,
                "closed_s": self.closed_s - t0,
                "warm_workers": self.warm_results.get("workers", []),
                "warm_reductions": self.warm_results.get("reductions", [])}

    def keep_warm_results(self) -> None:
        """The finished warm-ups' results, kept before the client closes."""
        def done(futures):
            return [f.result() for f in futures if f.status == "finished"]
        try:
            self.warm_results = {"workers": done(self.workers),
                                 "reductions": done(self.warm.values())}
        except Exception:                            # diagnostics only
            pass


def _fast(tasks) -> bool | None:
    """exudyn's module every task asks for (``ModelOptions.fast_module``), None if they differ."""
    chosen = set()
    for t in tasks:
        try:
            chosen.add(bool(lookup(t.manoeuvre).make(**dict(t.overrides)).model().fast_module))
        except Exception:
            return None
    return chosen.pop() if len(chosen) == 1 else None


def start_batch(vehicle: Vehicle, tasks: list[Task], n_workers: int = 2,
                scheduler: str | None = None, warm: bool = True) -> Batch:
    """Start the batch's cluster in the background (module docstring) and queue its warm-ups
    (``warm``: off only to measure without them); :func:`run_batch` with ``started=`` takes it
    over. The caller goes on meanwhile, and closes it (:meth:`Batch.close`) if it does not get
    to :func:`run_batch`."""
    quiet_distributed()           # distributed logs every connection at INFO
    keys = [_model_key(vehicle, t) if warm else None for t in tasks]
    groups: dict[str, list[Task]] = {}
    for t, key in zip(tasks, keys):
        if key is not None:
            groups.setdefault(key, []).append(t)
    shared = {k: v[0] for k, v in groups.items() if len(v) > 1}
    fast = _fast(tasks)
    reductions: dict = {}
    workers: list = []

    def queue(client) -> None:           # in the start's thread, once the client is made
        if not warm:
            return
        addresses = list(client.scheduler_info()["workers"])
        for k, addr in enumerate(addresses):
            workers.append(client.submit(warm_worker, fast, pure=False, workers=[addr],
                                         allow_other_workers=True, key=f"warm-worker-{k}"))
        if len(addresses) < 2:               # one worker runs its tasks one after the other
            return
        for k, (key, first) in enumerate(shared.items()):
            reductions[key] = client.submit(warm_reduction, vehicle, first, pure=False,
                                            key=f"warm-reduction-{k}")

    return Batch(StartingClient(n_workers, scheduler, queue), reductions, workers, keys)


def run_batch(vehicle: Vehicle, tasks: list[Task], n_workers: int = 2,
              scheduler: str | None = None,
              progress: Callable[[TaskResult, int, int], None] | None = None,
              started: Batch | None = None) -> list[TaskResult]:
    """Every task on Dask: an embedded ``LocalCluster`` of ``n_workers`` processes with one
    thread each (the solver is single-threaded), or the scheduler at ``scheduler``
    (``analyses/cluster.connect``: a one-line InputError when none answers), warmed
    (:func:`start_batch`; ``started``: a batch started so, for these tasks, taken over and
    closed here); ``progress(result, done, total)`` after each finished task. Results in task
    order, each with the number of times a worker died under it (``restarts``)."""
    from dask.distributed import as_completed

    batch = started if started is not None else start_batch(vehicle, tasks, n_workers,
                                                            scheduler)
    interrupted = False
    try:
        client = batch.starting.join()
        keys = batch.group_of if len(batch.group_of) == len(tasks) else [None] * len(tasks)
        # the vehicle (0.1 MB pickled for the example) goes with every task rather than
        # scattered once: scattered data dies with the worker holding it and every task after
        # fails, while a task that carries its inputs is simply run again on another worker
        futures = {}
        for k, t in enumerate(tasks):
            after = [batch.warm[keys[k]]] if keys[k] in batch.warm else []
            futures[client.submit(run_task, vehicle, t, *after, pure=False,
                                  key=f"task-{k}")] = k
        batch.dispatched_s = time.perf_counter()
        out: list[TaskResult | None] = [None] * len(tasks)
        done = 0
        for fut in as_completed(futures):
            k = futures[fut]
            try:
                res = fut.result()
            except Exception as exc:                  # the worker itself died
                res = TaskResult(tasks[k], None,
                                 f"{type(exc).__name__}: {exc}".splitlines()[0])
            res.restarts = worker_restarts(client, [fut.key]).get(str(fut.key), 0)
            out[k] = res
            done += 1
            if progress is not None:
                progress(res, done, len(tasks))
        batch.finished_s = time.perf_counter()
        batch.keep_warm_results()
        return out  # type: ignore[return-value]
    except KeyboardInterrupt:
        # the nanny's "still alive, killing" as the workers are stopped is not news
        logging.getLogger("distributed").setLevel(logging.CRITICAL)
        interrupted = True
        raise
    finally:
        batch.close(interrupted)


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
        tasks: list[Task] = (), n_workers: int = 2, scheduler: str | None = None,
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
        if t.ok:
            cases += [replace(c.case, source={**c.case.source, "label": t.task.label})
                      for c in t.distilled.cases]
    chassis = build_chassis(vehicle, mesh)
    require_balance(chassis.model, cases, chassis.model.centre_of_mass())   # the invariant
    response = chassis_loads.solve(chassis, cases)
    held = {name: how.describe() for c in vehicle.require_suspension().corners
            for name, (_, how) in c.off_frame_points().items()}
    return LoadsResult(vehicle.name, vehicle.variant, cases, qs, response, done, wall, held)


__all__ = ["HEAVY_MODULES", "MANOEUVRES", "Batch", "LoadsResult", "Task", "TaskResult",
           "check_tasks", "make_tasks", "register_manoeuvre", "run", "run_batch", "run_task",
           "split_key", "start_batch", "warm_reduction", "warm_worker"]
