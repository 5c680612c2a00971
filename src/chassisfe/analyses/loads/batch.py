"""The manoeuvre tasks (``analyses/loads/tasks.py``) run on Dask (:func:`run_batch`: an
embedded ``dask.distributed.LocalCluster`` of processes, or an existing scheduler). A task
runs the manoeuvre and distils it in the worker (the multibody objects do not pickle) and
returns a :class:`~chassisfe.analyses.loads.tasks.TaskResult`, so one failing task loses
nothing else.

**A batch** (issue 28 item 5): :func:`start_batch` starts the cluster in the background
(``analyses/cluster.StartingClient``) while the command does its own work (the quasi-static
states), and queues on each worker a warm-up (:func:`warm_worker`: exudyn, the manoeuvres, the
multibody build, the distillation, xarray's lazy imports) and, with two workers or more, for
every reduced chassis that two or more tasks share, one build of it into the disk cache
(``mbd/cache.py``; :func:`warm_reduction`), which those tasks wait for: the first tasks do
not all build it at once. :func:`run_batch` then submits the tasks.
``TaskResult.cold_imports`` (the heavy modules a task still had to import) and
``cache_hits`` (its reduced chassis loaded from the cache) tell how warm it was.

:func:`run_task`, :func:`warm_worker` and :func:`warm_reduction` are sent to the workers by
reference (this module and their name): the workers import this module
(``analyses/cluster.WORKER_PRELOAD``).
"""

from __future__ import annotations

import logging
import sys
import time
import traceback
from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import xarray as xr

from ...fe.blas import one_blas_thread
from ...manoeuvres.simulate import choose_exudyn_module, smallest_step
from ...mbd.cache import CACHED_STAGE
from ...mbd.vehicle import build_vehicle_mbd
from ...model.vehicle import Vehicle
from ..cluster import StartingClient, quiet_distributed, worker_restarts
from .distill import distill
from ...manoeuvres.registry import lookup
from .tasks import Task, TaskResult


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
    if fast is not None:
        choose_exudyn_module(fast)
    for name in HEAVY_MODULES:
        if name.startswith("exudyn") and fast is None:
            continue
        try:
            importlib.import_module(name)
        except ImportError:                # a task reports it as its own error
            pass
    xr.Dataset({"a": ("t", np.zeros(2))}, coords={"t": [0.0, 1.0]}).sel(t=0.0)
    return {"worker": _worker(), "wall_s": time.perf_counter() - t0,
            "cpu_s": time.process_time() - c0, "cold": cold, "started_at": at,
            "ended_at": time.time()}


def _model_key(vehicle: Vehicle, task: Task) -> str | None:
    """What the task's reduced chassis depends on besides the vehicle: its multibody options
    (``manoeuvres/simulate.ManoeuvreSpecBase.model().mbd(step)``), as text; None for a
    manoeuvre whose options have no multibody model."""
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


__all__ = ["CACHE_HIT", "CACHE_LOGGER", "HEAVY_MODULES", "Batch", "run_batch", "run_task",
           "start_batch", "warm_reduction", "warm_worker"]
