"""Dask speed-up of ``chassisfe loads``'s manoeuvre batch: the same 8 bump runs (the bump
height swept, 8 distinct tasks) on an embedded LocalCluster of 1 worker and of 2 workers, in
one run, after one untimed task has put the reduced chassis in the disk cache (so neither side
pays the build; the workers share the cache); prints wall times, where a task's time goes
(model build, settle, dynamic solve, the rest: distillation), the ratio (goal >= 1.8x on 2
free cores), the fixed overhead of a batch (its wall time less the tasks' own on the busiest
worker: cluster start, worker imports, transfers) and the machine's load average before and
after.

The tasks are at ``chassisfe loads EXAMPLE --manoeuvres bump --sweep bump.height=...``'s
defaults: the whole Table 6.2 bump (5 s ramp, 4.5 s hold), the multibody chassis of 2-node
beams x 4 per member (``--mbd-order 1 --mbd-elements 4``) with 20 fixed-interface modes
(``--modes 20``). ``--short`` runs the short bumps of the figures before issue 28 instead
(2-node x 2 per member, 10 modes, a 0.5 s ramp, 0.3 s hold, 0.02 s pad, 0.15 s after).

    python benchmarks/loads_batch.py [--tasks 8] [--workers 2] [--short] [--json OUT]

The JSON goes to ``benchmarks/results/loads_batch[_short].json`` unless ``--json`` says
otherwise.
"""

from __future__ import annotations

import os
import time
from pathlib import Path

from conditions import Run, json_path, parser

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "loads_batch")
    ap.add_argument("--tasks", type=int, default=8, help="bump tasks in the batch (default 8)")
    ap.add_argument("--workers", type=int, default=2,
                    help="workers of the parallel side (default 2, the CLI's --workers)")
    ap.add_argument("--short", action="store_true",
                    help="the short, coarse bumps of the figures before issue 28")
    args = ap.parse_args(argv)
    path = json_path(args, "loads_batch", "short" if args.short else "")

    from chassisfe.analyses.loads.study import make_tasks, model_overrides, run_batch
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle

    if args.short:
        overrides = dict(ramp_time=0.5, hold_time=0.3, pad=0.02, after=0.15)
        model = model_overrides(MeshOptions(order=1, elements_per_member=2), 10)
    else:                                       # the loads command's defaults
        overrides = {}
        model = model_overrides(MeshOptions(order=1, elements_per_member=4), 20)
    run = Run("loads_batch")
    vehicle = load_vehicle(EXAMPLE)
    heights = [0.0254 * (1 + 0.05 * k) for k in range(args.tasks)]   # 8 distinct runs
    tasks = make_tasks(["bump"], {"height": heights}, overrides, model)
    print(f"{len(tasks)} tasks ({'short' if args.short else 'the CLI defaults'})", flush=True)
    run_batch(vehicle, tasks[:1], n_workers=1)          # the reduced chassis into the cache
    walls, sides = {}, {}
    for n in (1, args.workers):
        t0 = time.perf_counter()
        res = run_batch(vehicle, tasks, n_workers=n)
        walls[n] = time.perf_counter() - t0
        failed = [r.task.label for r in res if not r.ok]
        per = sum(r.wall_s for r in res) / len(res)
        parts = {k: sum(r.distilled.summary["wall_s"].get(k, 0.0) for r in res if r.ok)
                 / len(res) for k in ("build_s", "settle_s", "dynamic_s")}
        rest = per - sum(parts.values())
        share = sum(r.cpu_s for r in res) / max(sum(r.wall_s for r in res), 1e-9)
        busiest: dict[str, float] = {}
        for r in res:
            busiest[r.worker] = busiest.get(r.worker, 0.0) + r.wall_s
        overhead = walls[n] - max(busiest.values())
        sides[n] = {"wall_s": walls[n], "task_wall_s": [r.wall_s for r in res],
                    "task_cpu_s": [r.cpu_s for r in res], "per_task_s": per,
                    "parts_s": parts, "rest_s": rest, "core_share": share,
                    "overhead_s": overhead, "workers_used": len(busiest), "failed": failed,
                    "simulated_s": [r.distilled.summary.get("simulated_s") for r in res
                                    if r.ok]}
        print(f"{n} worker(s): {walls[n]:.1f} s wall, {per:.1f} s per task in the worker ("
              + ", ".join(f"{k} {v:.1f}" for k, v in parts.items()) + f", rest {rest:.1f}); "
              f"each task got {share:.2f} of a core (CPU / wall); fixed overhead "
              f"{overhead:.1f} s" + (f", FAILED {failed}" if failed else ""), flush=True)
    speedup = walls[1] / walls[args.workers]
    print(f"speed-up {args.workers} vs 1 worker: {speedup:.2f}x "
          f"(goal >= 1.8x); cpus {os.cpu_count()}")
    run.write(path, {"tasks": len(tasks), "short": args.short, "overrides": overrides,
                     "mesh": {"order": model["mesh"].order,
                              "elements_per_member": model["mesh"].elements_per_member},
                     "n_modes": model["n_modes"], "workers": args.workers,
                     "sides": {str(k): v for k, v in sides.items()}, "speedup": speedup})


if __name__ == "__main__":
    main()
