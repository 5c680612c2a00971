"""The Pareto front of mass against twist stiffness on the discrete catalogue: pymoo's
NSGA-II, its populations evaluated as tasks on Dask (docs/optimisation.md).

The panels (if the design has panel groups) keep the discrete repair's layups. Each design
group's gauge is an integer, the index of its size in the group's admitted
catalogue (lightest first); objectives mass (minimise) and twist stiffness (maximise), with
the strength constraint SF / RF_min - 1 <= 0 (the exact minimum reserve factor). A generation's
population is split into one batch per worker, each batch a Dask task evaluating its designs
on the ``SizingModel`` scattered to every worker once: an embedded
``dask.distributed.LocalCluster`` (processes, one thread each) unless a scheduler address is
given.
"""

from __future__ import annotations

import contextlib
import time
from dataclasses import dataclass, field

import numpy as np

from ...fe.blas import one_blas_thread
from ..cluster import connect, local_cluster, quiet_distributed
from .sizing import SizingModel
from .sizing_tubes import x_of


@one_blas_thread      # a worker per core: two BLAS threads each would oversubscribe the cores
def evaluate_batch(model: SizingModel, indices: np.ndarray, panels=None) -> np.ndarray:
    """(n, 4) mass, twist, max utilisation, torsion frequency of integer tube designs;
    ``panels`` (x, c) the panels' fixed part of x and their exact coefficients."""
    groups = model.design.groups
    out = np.zeros((len(indices), 4))
    px, pc = panels if panels is not None else (np.zeros(0), None)
    for r, idx in enumerate(np.asarray(indices, int)):
        x = np.concatenate([x_of([g.sizes[k] for g, k in zip(groups, idx)]), px])
        ev = model.evaluate(x, gradients=False, panel_c=pc)
        out[r] = ev.mass, ev.twist, ev.max_utilisation, ev.frequency
    return out


@contextlib.contextmanager
def dask_client(scheduler: str | None = None, workers: int = 2):
    """A Dask client on ``scheduler`` or on an embedded LocalCluster of ``workers``."""
    from dask.distributed import Client

    quiet_distributed()           # distributed logs every connection at INFO
    if scheduler:
        client = connect(scheduler)          # a one-line InputError when none answers
        try:
            yield client
        finally:
            client.close()
        return
    cluster = local_cluster(workers)
    client = Client(cluster)
    try:
        yield client
    finally:
        client.close()
        cluster.close()


class DaskEvaluator:
    """Evaluates a population on the client's workers, one batch per worker."""

    def __init__(self, client, model: SizingModel, panels=None):
        self.client = client
        self.model = client.scatter(model, broadcast=True)
        self.panels = panels
        self.n_workers = max(1, len(client.scheduler_info()["workers"]))

    def __call__(self, X: np.ndarray) -> np.ndarray:
        chunks = [c for c in np.array_split(np.asarray(X, int), self.n_workers) if len(c)]
        futures = self.client.map(evaluate_batch, [self.model] * len(chunks), chunks,
                                  [self.panels] * len(chunks), pure=False)
        return np.vstack(self.client.gather(futures))


@dataclass
class ParetoResult:
    indices: np.ndarray                 # (n, n_groups) the non-dominated designs
    mass: np.ndarray
    twist: np.ndarray
    min_rf: np.ndarray
    frequency: np.ndarray
    all_mass: np.ndarray                # every evaluated feasible design
    all_twist: np.ndarray
    generations: int
    evaluations: int
    seconds: float
    generation_seconds: list[float] = field(default_factory=list)


def nsga2(model: SizingModel, evaluate, safety_factor: float = 1.0, pop_size: int = 40,
          generations: int = 20, seed: int = 1, initial: np.ndarray | None = None,
          progress=None) -> ParetoResult:
    """NSGA-II (module docstring) with ``evaluate(X) -> (n, 4)`` (``DaskEvaluator`` or
    ``lambda X: evaluate_batch(model, X)``); ``initial`` designs seed the population.
    ``progress(row)`` is told of each generation evaluated: ``generation`` of
    ``generations``, ``evaluations`` so far, ``feasible`` designs seen, the lightest of them
    (``lightest_kg``, None before the first), ``elapsed_s``."""
    from pymoo.algorithms.moo.nsga2 import NSGA2
    from pymoo.core.problem import Problem
    from pymoo.operators.crossover.sbx import SBX
    from pymoo.operators.mutation.pm import PM
    from pymoo.operators.repair.rounding import RoundingRepair
    from pymoo.operators.sampling.rnd import IntegerRandomSampling
    from pymoo.optimize import minimize

    groups = model.design.groups
    upper = np.array([len(g.sizes) - 1 for g in groups])
    seen_m, seen_t, times = [], [], []
    evaluated, started = [0], time.perf_counter()

    class Gauges(Problem):
        def __init__(self):
            super().__init__(n_var=len(groups), n_obj=2, n_ieq_constr=1, xl=0, xu=upper,
                             vtype=int)

        def _evaluate(self, X, out, *args, **kwargs):
            t0 = time.perf_counter()
            R = evaluate(np.rint(X).astype(int))
            times.append(time.perf_counter() - t0)
            ok = safety_factor * R[:, 2] <= 1
            seen_m.extend(R[ok, 0])
            seen_t.extend(R[ok, 1])
            evaluated[0] += len(X)
            if progress is not None:
                progress({"generation": len(times), "generations": generations,
                          "evaluations": evaluated[0], "feasible": len(seen_m),
                          "lightest_kg": min(seen_m) if seen_m else None,
                          "elapsed_s": time.perf_counter() - started})
            out["F"] = np.column_stack([R[:, 0], -R[:, 1]])
            out["G"] = (safety_factor * R[:, 2] - 1)[:, None]

    sampling = IntegerRandomSampling()
    if initial is not None:
        rng = np.random.default_rng(seed)
        pop = rng.integers(0, upper + 1, size=(pop_size, len(groups)))
        pop[:len(initial)] = initial
        sampling = pop
    algorithm = NSGA2(pop_size=pop_size, sampling=sampling,
                      crossover=SBX(prob=0.9, eta=3.0, vtype=float, repair=RoundingRepair()),
                      mutation=PM(eta=3.0, vtype=float, repair=RoundingRepair()),
                      eliminate_duplicates=True)
    t0 = time.perf_counter()
    res = minimize(Gauges(), algorithm, ("n_gen", generations), seed=seed, verbose=False)
    seconds = time.perf_counter() - t0
    if res.X is None:
        X = np.zeros((0, len(groups)), int)
    else:
        X = np.atleast_2d(np.rint(res.X).astype(int))
    R = evaluate(X) if len(X) else np.zeros((0, 4))
    order = np.argsort(R[:, 0])
    X, R = X[order], R[order]
    return ParetoResult(X, R[:, 0], R[:, 1], 1 / R[:, 2], R[:, 3], np.array(seen_m),
                        np.array(seen_t), generations, res.algorithm.evaluator.n_eval,
                        seconds, times)
