"""Speed of the sizing optimisation on the example vehicle (docs/optimisation.md).

    python benchmarks/optimise_speed.py [--json out.json] [--pop 40] [--layups [--base TREE]
                                        [--no-continuous]]

At ``chassisfe optimise EXAMPLE``'s defaults: design.yaml, the quasi-static standard states'
load cases, the default mesh, a population of 40 (``--pop-size``). The JSON goes to
``benchmarks/results/optimise_speed[_layups].json`` unless ``--json`` says otherwise.

Measured (wall time, median of repeats):

- ``evaluate_s``: one design evaluation with every sensitivity: the load cases (the seven
  quasi-static standard states and the Table 4.1 twist case) in one factorisation, the KS
  strength adjoint (one solve per case), the twist adjoint (one solve per station), the
  explicit stress derivatives by complex step, 10 free-free modes and the torsion mode's
  eigenvalue derivative; goal < 0.1 s. ``evaluate_plain_s`` the same without sensitivities.
  The load cases (``quasi_static.run``) and the model set-up are not in it.
- ``continuous_s``: the whole SLSQP run from the hand-made gauges (goal < 2 min).
- ``generation_1w_s``, ``generation_2w_s``: one NSGA-II generation's population (``--pop``
  designs, no sensitivities) as Dask tasks on an embedded LocalCluster of 1 and of 2 worker
  processes (the model scattered once, before timing), and their ratio ``speedup``
  (goal >= 1.8 on an idle 2-core machine); ``generation_serial_s`` the same in-process;
  ``core_share_1w``, ``core_share_2w`` the workers' CPU time over their wall time (1.0: a
  whole core each), which says whether the machine's other jobs, not Dask, bound the speed-up.

``--layups`` instead times the Semi-monocoque (``design_semimonocoque.yaml``: its tubes and
the five panel groups' layups, 4 elements per member, 1166 shells) side by side with the same
car with its tubes only (the panels fixed): ``layups_setup_s``, ``layups_evaluate_s``
(every sensitivity), ``tubes_evaluate_s``, their ratio, and the continuous SLSQP run
``layups_continuous_s`` (goal < 2 min; ``--no-continuous`` skips it). Each evaluation is
timed in CPU time (``time.process_time``, ``*_cpu_s``) and wall time (``*_s``), medians.
``--base TREE`` times the same evaluation of another checkout (e.g. the commit before a
change, ``git worktree add TREE COMMIT``) in a subprocess with TREE's ``src`` alternately
with this tree's, rounds of 5, at the same load: ``base_layups_evaluate_cpu_s`` and so on.
"""

from __future__ import annotations

import argparse
import os
import time
from pathlib import Path

import numpy as np
from conditions import Run, checkout_tree, json_path, parser
from semimonocoque import sizing_inputs

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def _median(fn, repeats):
    times = []
    for _ in range(repeats):
        t0 = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t0)
    return float(np.median(times))


def _times(fn, repeats):
    """(wall, CPU) seconds of each of ``repeats`` calls."""
    out = []
    for _ in range(repeats):
        t0, c0 = time.perf_counter(), time.process_time()
        fn()
        out.append((time.perf_counter() - t0, time.process_time() - c0))
    return out


def _layups_models():
    from dataclasses import replace

    from chassisfe.analyses.design.sizing import SizingModel

    vehicle, design, cases = sizing_inputs()
    t0 = time.perf_counter()
    model = SizingModel(vehicle, design, cases)
    setup = time.perf_counter() - t0
    tubes = SizingModel(vehicle, replace(design, panel_groups=()), cases)
    return design, model, tubes, setup


def _serve() -> None:
    """The --base subprocess: builds the models with the ``src`` it was started with, then
    per line ``N`` on stdin times N evaluations of each and answers one JSON line."""
    import json
    import sys

    _, model, tubes, _ = _layups_models()
    model.evaluate(model.x0)
    tubes.evaluate(tubes.x0)
    print(json.dumps({"ready": True}), flush=True)
    for line in sys.stdin:
        n = int(line)
        print(json.dumps({"layups": _times(lambda: model.evaluate(model.x0), n),
                          "tubes": _times(lambda: tubes.evaluate(tubes.x0), n)}), flush=True)


def _timed_batch(model, X):
    """A worker's batch with its own wall and CPU time: CPU / wall is the share of a core the
    worker got (below 1 when other jobs hold the cores)."""
    from chassisfe.analyses.design.pareto import evaluate_batch

    t0, c0 = time.perf_counter(), time.process_time()
    evaluate_batch(model, X)
    return time.perf_counter() - t0, time.process_time() - c0


def main(args) -> dict:
    from chassisfe.analyses.design import optimise, pareto
    from chassisfe.analyses.loads import quasi_static
    from chassisfe.analyses.design.sizing import SizingModel
    from chassisfe.io.design_file import load_design
    from chassisfe.io.vehicle_folder import load_vehicle

    pop = args.pop
    vehicle = load_vehicle(EXAMPLE)
    design = load_design(EXAMPLE / "design.yaml", vehicle.frame)
    cases = [c.load_case for c in quasi_static.run(vehicle).cases]
    t0 = time.perf_counter()
    model = SizingModel(vehicle, design, cases)
    out = {"setup_s": time.perf_counter() - t0, "cases": len(model.cases),
           "variables": len(model.x0), "dofs": int(len(model.act)), "cpus": os.cpu_count(),
           "load_average": os.getloadavg()[0]}
    model.evaluate(model.x0)
    out["evaluate_s"] = _median(lambda: model.evaluate(model.x0), 15)
    out["evaluate_plain_s"] = _median(lambda: model.evaluate(model.x0, False), 15)
    rigid = SizingModel(vehicle.with_variant("rigid"), design, cases).evaluate(model.x0, False)
    problem = optimise.ChassisProblem(model, optimise.target_values(
        design, model.evaluate(model.x0, False), rigid))
    t0 = time.perf_counter()
    result = optimise.minimise(problem)
    out["continuous_s"] = time.perf_counter() - t0
    out["continuous_iterations"] = result.iterations
    out["continuous_evaluations"] = result.evaluations
    out["continuous_mass_kg"] = model.mass(result.x)
    rng = np.random.default_rng(0)
    X = np.column_stack([rng.integers(0, len(g.sizes), pop) for g in design.groups])
    out["generation_serial_s"] = _median(lambda: pareto.evaluate_batch(model, X), 2)
    for w in (1, 2):
        with pareto.dask_client(workers=w) as client:
            evaluator = pareto.DaskEvaluator(client, model)
            evaluator(X[:2 * w])                     # warm-up: workers hold the model
            out[f"generation_{w}w_s"] = _median(lambda: evaluator(X), 3)
            chunks = np.array_split(X, w)
            shares = client.gather(client.map(_timed_batch, [evaluator.model] * w, chunks,
                                              pure=False))
            out[f"core_share_{w}w"] = float(np.mean([c / t for t, c in shares]))
    out["speedup"] = out["generation_1w_s"] / out["generation_2w_s"]
    out["load_average_end"] = os.getloadavg()[0]
    for k, v in out.items():
        print(f"{k:24s} {v:.4g}" if isinstance(v, float) else f"{k:24s} {v}")
    return out


def layups(args) -> dict:
    import json
    import subprocess
    import sys

    from chassisfe.analyses.design import optimise

    out = {"cpus": os.cpu_count(), "load_average": os.getloadavg()[0]}
    base = None
    if args.base is not None:
        env = dict(os.environ, PYTHONPATH=str(Path(args.base).resolve() / "src"))
        base = subprocess.Popen([sys.executable, __file__, "--serve"], env=env, text=True,
                                stdin=subprocess.PIPE, stdout=subprocess.PIPE)
    design, model, tubes, out["layups_setup_s"] = _layups_models()
    out["variables"], out["parameters"] = len(model.x0), len(model.unit_mass)
    out["dofs"] = int(len(model.act))
    model.evaluate(model.x0)
    tubes.evaluate(tubes.x0)
    if base is not None:
        assert base.stdin is not None and base.stdout is not None
        json.loads(base.stdout.readline())                 # built and warmed up
    times: dict = {"layups": [], "tubes": [], "base_layups": [], "base_tubes": []}
    for _ in range(args.rounds):                   # interleaved: the same load for all
        times["layups"] += _times(lambda: model.evaluate(model.x0), 5)
        times["tubes"] += _times(lambda: tubes.evaluate(tubes.x0), 5)
        if base is not None:
            base.stdin.write("5\n")
            base.stdin.flush()
            answer = json.loads(base.stdout.readline())
            times["base_layups"] += answer["layups"]
            times["base_tubes"] += answer["tubes"]
    if base is not None:
        base.stdin.close()
        base.wait()
        out["base_tree"] = str(args.base)
    for key, t in times.items():
        if t:
            out[f"{key}_evaluate_s"] = float(np.median([w for w, _ in t]))
            out[f"{key}_evaluate_cpu_s"] = float(np.median([c for _, c in t]))
    out["layups_over_tubes"] = out["layups_evaluate_s"] / out["tubes_evaluate_s"]
    if base is not None:
        out["speedup_cpu"] = out["base_layups_evaluate_cpu_s"] / out["layups_evaluate_cpu_s"]
    out["load_average_timing_end"] = os.getloadavg()[0]
    if not args.no_continuous:
        initial = model.evaluate(model.x0, False, model.panel_c0)
        problem = optimise.ChassisProblem(model, optimise.target_values(design, initial, None))
        result = optimise.minimise(problem)
        out["layups_continuous_s"] = result.seconds
        out["layups_continuous_iterations"] = result.iterations
        out["layups_continuous_evaluations"] = result.evaluations
    out["load_average_end"] = os.getloadavg()[0]
    for k, v in out.items():
        print(f"{k:30s} {v:.4g}" if isinstance(v, float) else f"{k:30s} {v}")
    return out


def cli(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "optimise_speed")
    ap.add_argument("--pop", type=int, default=40,
                    help="designs in the NSGA-II generation (default 40, the CLI's --pop-size)")
    ap.add_argument("--layups", action="store_true",
                    help="the Semi-monocoque with its layups against its tubes only")
    ap.add_argument("--base", metavar="TREE", type=checkout_tree, default=None,
                    help="with --layups: time TREE's evaluation too, alternately (its src)")
    ap.add_argument("--rounds", type=int, default=3,
                    help="with --layups: alternating rounds of 5 evaluations (default 3)")
    ap.add_argument("--no-continuous", action="store_true",
                    help="with --layups: skip the SLSQP run")
    ap.add_argument("--serve", action="store_true", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.serve:
        _serve()
        return
    path = json_path(args, "optimise_speed", "layups" if args.layups else "")
    run = Run("optimise_speed")
    run.write(path, (layups if args.layups else main)(args))


if __name__ == "__main__":
    cli()
