"""The Dask options every batch shares (``chassisfe loads``, ``chassisfe optimise``), checked
before anything starts: the number of local workers, the scheduler's address and that a
scheduler answers there; the client on it with a bounded wait; what the scheduler knows of
workers lost under a task.

``--workers`` lies in 1..(cores x :data:`WORKERS_PER_CORE`): each worker is a process with
one solver thread, so more than a few per core only queue for the cores and hold a model's
memory each. ``--scheduler`` is ``tcp://host:port`` (``host:port`` is read as tcp; ``tls://``
is accepted); a port where nothing answers, or something that is not a Dask scheduler, is a
one-line error within :data:`CONNECT_TIMEOUT` + :data:`CLIENT_TIMEOUT` seconds (a TCP probe,
then Dask's own handshake), before any model is built.

:class:`StartingClient` starts the embedded cluster (or connects) in a background thread, so a
command reads its inputs and does its own work while the workers start; :meth:`join
<StartingClient.join>` hands over the client, :meth:`close <StartingClient.close>` stops it,
interrupted or not.
"""

from __future__ import annotations

import os
import socket
import threading
import time
from typing import Any
from urllib.parse import urlsplit

from ..errors import InputError
from ..fe.blas import single_blas_thread

WORKERS_PER_CORE = 4
CONNECT_TIMEOUT = 3.0        # s: the TCP probe of a scheduler address
CLIENT_TIMEOUT = 5.0         # s: the Dask client's handshake with it
SCHEMES = ("tcp", "tls")


def max_workers() -> int:
    """The largest ``--workers``: the machine's cores times :data:`WORKERS_PER_CORE`."""
    return (os.cpu_count() or 1) * WORKERS_PER_CORE


def check_workers(n, option: str = "--workers") -> int:
    """``n`` local workers in 1..:func:`max_workers`, else a one-line InputError."""
    top = max_workers()
    if isinstance(n, bool) or not isinstance(n, int) or not 1 <= n <= top:
        raise InputError(f"must be a whole number in 1..{top} ({os.cpu_count() or 1} cores x "
                         f"{WORKERS_PER_CORE}), got {n!r}", field=option)
    return n


def quiet_distributed() -> None:
    """distributed sets its logger to INFO when imported (every connection a line): back to
    the root's level, at least warnings, so ``-q`` (errors) holds for it too."""
    import logging

    root = logging.getLogger().getEffectiveLevel()
    logging.getLogger("distributed").setLevel(max(logging.WARNING, root))


#: what the workers of an embedded cluster import before their first task, once, in
#: multiprocessing's fork server that then forks them. Spawned, each worker imported them
#: anew (7 s of CPU a worker, while the command did its own work on the same two cores);
#: forked from the server, a batch's first task waits 0.1-0.5 s (benchmarks/loads_batch.py;
#: the workers' share of a core: :data:`QUIET_WORKERS`). Not exudyn: its fast or checked
#: module is chosen per batch before its first import
#: (``manoeuvres/simulate.choose_exudyn_module``).
WORKER_PRELOAD = ("scipy.sparse.linalg", "scipy.linalg", "xarray", "pint",
                  "chassisfe.analyses.loads.batch", "chassisfe.analyses.loads.study",
                  "chassisfe.analyses.design.optimise")


#: the embedded cluster's background work cut down. A task is seconds of Python callbacks
#: under exudyn, and every wake-up of a worker's event loop (its tick monitor every 20 ms,
#: the system monitor every 0.5 s, the nanny's memory check every 0.1 s) takes the GIL or a
#: core from it: with these settings each of two workers of benchmarks/loads_batch.py gets
#: 0.95-0.98 of a core, 0.81-0.92 before them (its JSON at e860631; the profiler was off)
QUIET_WORKERS = {"distributed.worker.profile.enabled": False,
                 "distributed.admin.tick.interval": "1s",
                 "distributed.admin.tick.limit": "60s",
                 "distributed.admin.system-monitor.interval": "5s",
                 "distributed.worker.memory.monitor-interval": "2s"}


def local_cluster(workers: int):
    """The embedded Dask cluster (``workers`` processes of one thread each), quiet: no
    dashboard, the workers' logs silenced (a task's failure comes back as its result; an
    interrupt's cancellations and the nanny's "killing" are not news), the statistical profiler
    off (the tasks are long pure computation), and no "port 8787 is already in use" when
    another cluster runs (the scheduler's HTTP server then takes any free port)."""
    import logging
    import multiprocessing
    import warnings
    from multiprocessing import forkserver

    import dask
    from dask.distributed import LocalCluster

    # workers forked from a server that imported WORKER_PRELOAD: started here, before
    # distributed sets its own list (its packages only) and starts it; later clusters of this
    # process fork from the same server
    multiprocessing.get_context("forkserver").set_forkserver_preload(
        ["distributed", "dask", *WORKER_PRELOAD])
    forkserver.ensure_running()
    dask.config.set(QUIET_WORKERS)
    n = check_workers(workers)
    # quiet while it starts: an interrupt then has the nannies log "failed to start" with
    # their tracebacks; a cluster that truly cannot start raises all the same
    logging.getLogger("distributed").setLevel(logging.CRITICAL)
    try:
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="Port .* is already in use")
            # the fork server for this cluster's workers only (a worker restarted after a
            # crash is spawned, as is any other cluster of this process); env: this process's
            # environment now, as a spawned worker would see it (a fork server keeps the one
            # it started with: CHASSISFE_CACHE_DIR set since, say)
            with dask.config.set({"distributed.worker.multiprocessing-method": "forkserver"}):
                cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=logging.CRITICAL,
                                       env=dict(os.environ))
    except KeyboardInterrupt:
        abandon_cluster()
        raise
    quiet_distributed()
    return cluster


def forked_map(fn, items: list, workers: int) -> list:
    """``[fn(x) for x in items]`` on Dask's multiprocessing scheduler: up to ``workers``
    processes forked from this one, in the order given. For a small batch of short tasks
    (the study's variants, seconds each): a forked worker inherits the command's imports and
    state and starts in milliseconds, where an embedded :func:`local_cluster` starts its
    cluster and a fork server (1-3 s, the length of the batch). ``workers`` 1, or one item:
    in this process. Call it with no other thread of this process running (a spinner's, a
    client's): a fork copies the locks they hold, not the threads that release them."""
    n = min(check_workers(workers), len(items))
    if n <= 1:
        return [fn(x) for x in items]
    import dask

    # dask's local scheduler starts independent tasks from the last key in sort order: keys
    # counted down, so the first item starts first (the caller puts the longest first)
    # each item a named leaf, not traversed: dask otherwise walks every argument for dask
    # objects (a Vehicle's dataclasses: 92k calls, 0.55 s for the study's five) or tokenises it
    tasks = [dask.delayed(_on_one_blas_thread, pure=False)(
        fn, dask.delayed(x, name=f"item-{i:04d}", traverse=False),
        dask_key_name=f"task-{len(items) - i:04d}") for i, x in enumerate(items)]
    with dask.config.set({"multiprocessing.context": "fork"}):
        return list(dask.compute(*tasks, scheduler="processes", num_workers=n,
                                 chunksize=1))


def _on_one_blas_thread(fn, x):
    """``fn(x)`` on one BLAS thread: a forked worker per core inherits the parent's two
    (the study's variants: 2.78 s on two threads each, 2.30 s on one, warm)."""
    with single_blas_thread():
        return fn(x)


class StartingClient:
    """A Dask client being made in a background thread: on an embedded :func:`local_cluster`
    of ``workers`` processes, or on the scheduler at ``scheduler`` (:func:`connect`), then
    ``then(client)`` (e.g. warm-up tasks submitted, not awaited) in the same thread. The
    calling thread goes on with its own work meanwhile; :meth:`join` waits for the client
    (the thread's exception, an InputError of :func:`connect` say, raised there),
    :meth:`close` closes it. ``started_s`` / ``ready_s``: when the start began / the client
    was ready (``time.perf_counter()``)."""

    def __init__(self, workers: int = 2, scheduler: str | None = None, then=None):
        self.workers, self.scheduler, self.then = workers, scheduler, then
        self.client: Any = None
        self.cluster: Any = None
        self.after: object = None                  # what ``then`` returned
        self.error: BaseException | None = None
        self.started_s, self.ready_s = time.perf_counter(), float("nan")
        self._closing = False
        self._thread = threading.Thread(target=self._start, name="chassisfe-dask-start",
                                        daemon=True)
        self._thread.start()

    def _start(self) -> None:
        try:
            from dask.distributed import Client

            if self.scheduler is None:
                self.cluster = local_cluster(int(self.workers))
                if self._closing:
                    return
                self.client = Client(self.cluster)
            else:
                self.client = connect(self.scheduler)
            if self.then is not None and not self._closing:
                self.after = self.then(self.client)
            self.ready_s = time.perf_counter()
        except BaseException as exc:       # re-raised by join(); never printed by threading
            self.error = exc

    def join(self):
        """The client once started (waiting for it); the start's exception otherwise."""
        while self._thread.is_alive():         # short waits: Ctrl-C stays deliverable
            self._thread.join(0.1)
        if self.error is not None:
            raise self.error
        return self.client

    def close(self, interrupted: bool = False, wait: bool = True) -> None:
        """Close the client and the cluster; ``interrupted`` (Ctrl-C, perhaps before the
        start finished): the workers are terminated first (:func:`abandon_cluster`), the
        start is given a few seconds to give up, and whatever it left is stopped too. Not
        ``wait``: closed in a background thread (a cluster's close takes seconds), which
        :meth:`wait_closed` waits for."""
        self._closing = True
        if not wait and not interrupted:
            self._closer = threading.Thread(target=self._close_quietly, daemon=True,
                                            name="chassisfe-dask-close")
            self._closer.start()
            return
        closer = getattr(self, "_closer", None)
        if closer is not None and closer.is_alive():      # closing already
            if interrupted:
                abandon_cluster()
            else:
                self.wait_closed()
            return
        if interrupted:
            abandon_cluster()
            self._thread.join(5.0)
            abandon_cluster()
            close_cluster(self.client, self.cluster)
            return
        try:
            while self._thread.is_alive():
                self._thread.join(0.1)
        except KeyboardInterrupt:
            self.close(interrupted=True)
            raise
        close_cluster(self.client, self.cluster)

    def _close_quietly(self) -> None:
        try:
            self.close()
        except BaseException:                # never printed by threading; workers stopped
            abandon_cluster()

    def wait_closed(self) -> None:
        """Wait for a close in the background (:meth:`close` ``wait=False``); on Ctrl-C the
        workers are terminated instead."""
        closer = getattr(self, "_closer", None)
        try:
            while closer is not None and closer.is_alive():
                closer.join(0.1)
        except KeyboardInterrupt:
            abandon_cluster()
            raise


def close_cluster(client, cluster) -> None:
    """Close the client and the embedded cluster (either may be None); interrupted or failing
    as it closes, its workers are stopped by :func:`abandon_cluster` instead."""
    try:
        if client is not None:
            client.close()
        if cluster is not None:
            cluster.close()
    except (Exception, KeyboardInterrupt):
        abandon_cluster()


def abandon_cluster() -> None:
    """After Ctrl-C while an embedded cluster starts or stops: its worker processes terminated
    and distributed's own exit hook dropped (on a half-started cluster it fails with a
    traceback, ``AssertionError: Status.init``), its loggers silenced: one line, no worker
    left (tests/test_interrupt_dask.py)."""
    import atexit
    import logging
    import multiprocessing

    # and asyncio's "Task exception was never retrieved" for the nannies' unfinished start
    for name in ("distributed", "asyncio"):
        logging.getLogger(name).setLevel(logging.CRITICAL)
    for child in multiprocessing.active_children():
        child.terminate()
    for child in multiprocessing.active_children():
        child.join(timeout=5)
    try:
        from distributed.deploy import spec

        atexit.unregister(spec.close_clusters)
    except (ImportError, AttributeError):
        pass


def parse_scheduler(address: str, option: str = "--scheduler") -> tuple[str, str, int]:
    """(the address as Dask takes it, host, port) of ``tcp://host:port`` or ``host:port``;
    a one-line InputError otherwise."""
    text = (address or "").strip()
    usage = "use tcp://host:port (e.g. tcp://10.0.0.5:8786)"
    if not text:
        raise InputError(f"empty address: {usage}", field=option)
    parts = urlsplit(text if "://" in text else "tcp://" + text)
    if parts.scheme not in SCHEMES:
        raise InputError(f"{address!r}: the scheme must be {' or '.join(SCHEMES)}; {usage}",
                         field=option)
    try:
        port = parts.port
    except ValueError:
        port = None
    host = parts.hostname
    if not host or port is None or not 0 < port < 65536 or parts.path not in ("", "/") \
            or parts.query or parts.fragment:
        raise InputError(f"{address!r}: {usage}", field=option)
    shown = f"[{host}]" if ":" in host else host
    return f"{parts.scheme}://{shown}:{port}", host, port


def probe(address: str, option: str = "--scheduler", timeout: float = CONNECT_TIMEOUT) -> str:
    """The parsed address (:func:`parse_scheduler`) once something accepts a TCP connection at
    it within ``timeout`` s; a one-line InputError naming the option otherwise."""
    url, host, port = parse_scheduler(address, option)
    try:
        with socket.create_connection((host, port), timeout=timeout):
            pass
    except socket.gaierror:
        raise InputError(f"{url}: unknown host {host!r}", field=option) from None
    except (TimeoutError, socket.timeout):
        raise InputError(f"{url}: no answer within {timeout:g} s (is the scheduler "
                         "running?)", field=option) from None
    except OSError as exc:
        reason = exc.strerror or type(exc).__name__
        raise InputError(f"{url}: no Dask scheduler answers ({reason})",
                         field=option) from None
    return url


def connect(address: str, option: str = "--scheduler", timeout: float = CLIENT_TIMEOUT):
    """A ``dask.distributed.Client`` on the scheduler at ``address`` (:func:`probe` first),
    its handshake bounded by ``timeout`` s; a one-line InputError if it does not complete."""
    import logging

    from dask.distributed import Client

    url = probe(address, option)
    quiet = logging.getLogger("distributed")
    level = quiet.level
    quiet.setLevel(logging.CRITICAL)         # a failed handshake is reported below, once
    try:
        return Client(url, timeout=timeout)
    except Exception as exc:                 # refused, timed out, garbage: not a scheduler
        raise InputError(f"{url}: not a Dask scheduler, or it did not answer within "
                         f"{timeout:g} s ({type(exc).__name__})", field=option) from None
    finally:
        quiet.setLevel(level)


def check_scheduler(address: str, option: str = "--scheduler") -> str:
    """The parsed address once a Dask scheduler answers there (:func:`connect`, then the
    client closed): the check a command makes before anything starts."""
    client = connect(address, option)
    url = str(client.scheduler.address)
    client.close()
    return url


def _suspicious(dask_scheduler, keys):
    """On the scheduler: per task key, how often a worker died while it ran it."""
    return {k: dask_scheduler.tasks[k].suspicious for k in keys if k in dask_scheduler.tasks}


def worker_restarts(client, keys) -> dict[str, int]:
    """Per task key, the number of times a worker died running it (the scheduler then ran it
    again elsewhere; Dask gives up after ``distributed.scheduler.allowed-failures``); empty
    if the scheduler cannot tell (one that does not have this package)."""
    try:
        return {str(k): int(v) for k, v in
                client.run_on_scheduler(_suspicious, keys=list(keys)).items()}
    except Exception:                 # a remote scheduler without chassisfe: not known
        return {}


__all__ = ["WORKERS_PER_CORE", "StartingClient", "check_scheduler", "check_workers", "connect",
           "max_workers", "parse_scheduler", "probe", "worker_restarts"]
