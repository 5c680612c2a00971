"""Dask speed-up of ``chassisfe loads``'s manoeuvre batch (issue 28 item 5): the same 8 bump
runs (the speed swept, 8 distinct tasks sharing one reduced chassis) on an embedded
LocalCluster of 1 worker and of ``--workers`` (2), measured alternately (1, 2, 2, 1, 1, 2 for
3 repeats), each run as the command makes it (``analyses/loads/study.run``): the cluster started
in the background with its warm-ups queued (``start_batch``), the quasi-static states solved
meanwhile (the command's own work), then the batch (``run_batch``).

Per run: ``own_s`` (the quasi-static states, while the workers start), ``batch_s`` (what the
batch adds after them, to the last result: the figure compared), the busiest worker's task
time, the fixed overhead (``batch_s`` less it) and its share of ``batch_s`` (goal < 5 %), split
per worker into the wait before its first task (a start or warm-up not hidden), the gaps
between its tasks (transfers, scheduling) and the time after its last one; the cluster's close
(in the background, as the command does while it solves the chassis), each task's wall and CPU
time (their ratio: the share of a core it got) and the load average before and after. The
speed-up of each adjacent pair, its min and median (goal >= 1.8x), and the speed-up the CPU
the tasks got implies with no overhead: 2 x (core share with 2) / (core share with 1) x (CPU
per task with 1) / (CPU per task with 2), which on a shared machine is below 2.

The tasks are ``chassisfe loads EXAMPLE --manoeuvres bump --sweep speed=8,...,15 --modes 20
--set ramp_time=1 --set hold_time=0.5`` (the CLI's multibody mesh, 3-node x 4; a fixed mode
count so the 8 speeds share one reduced chassis, which the rule would not: 1 / (25 h) moves
with the bump step). ``--cold``: each run with an empty cache folder (the shared reduction
built once by the warm-up, or, with ``--no-warm``, by every worker's first task);
``--short``: the short, coarse bumps of the figures before issue 28.

    python benchmarks/loads_batch.py [--tasks 8] [--workers 2] [--repeats 3] [--short]
                                     [--cold] [--no-warm] [--json OUT]

The JSON goes to ``benchmarks/results/loads_batch[_short][_cold][_nowarm].json`` unless
``--json`` says otherwise.
"""

from __future__ import annotations

import os
import statistics
import tempfile
import time
from pathlib import Path

from conditions import Run, json_path, parser

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def one_run(vehicle, tasks, n: int, warm: bool, cold: bool) -> dict:
    from chassisfe.analyses.loads import quasi_static
    from chassisfe.analyses.loads.batch import run_batch, start_batch

    if cold:                                   # the workers inherit the environment
        os.environ["CHASSISFE_CACHE_DIR"] = tempfile.mkdtemp(prefix="loads-batch-cache-")
    load0 = os.getloadavg()[0]
    t0, c0 = time.perf_counter(), time.process_time()
    batch = start_batch(vehicle, tasks, n_workers=n, warm=warm)
    quasi_static.run(vehicle)                   # the command's own work meanwhile
    t1 = time.perf_counter()
    batch.close_later = True                    # as the command: closed in the background
    res = run_batch(vehicle, tasks, n, started=batch)
    t2 = time.perf_counter()
    batch.wait_closed()                         # the command solves the chassis meanwhile
    t3 = time.perf_counter()
    main_cpu = time.process_time() - c0
    busiest: dict[str, float] = {}
    for r in res:
        busiest[r.worker] = busiest.get(r.worker, 0.0) + r.wall_s
    batch_s = t2 - t1
    overhead = batch_s - max(busiest.values())
    # where the overhead goes, per worker (time.time() in the workers and here)
    t1_at = batch.started_at + (t1 - batch.starting.started_s)
    t2_at = batch.started_at + (t2 - batch.starting.started_s)
    per_worker = {}
    for w in busiest:
        mine = sorted((r for r in res if r.worker == w), key=lambda r: r.started_at)
        per_worker[w] = {
            "wait_before_first_s": mine[0].started_at - t1_at,
            "gaps_s": sum(b.started_at - a.ended_at for a, b in zip(mine, mine[1:])),
            "after_last_s": t2_at - mine[-1].ended_at, "tasks": len(mine),
            "task_s": sum(r.wall_s for r in mine)}
    wall = [r.wall_s for r in res]
    cpu = [r.cpu_s for r in res]
    return {"workers": n, "whole_s": t2 - t0, "own_s": t1 - t0, "batch_s": batch_s,
            "busiest_worker_s": max(busiest.values()), "overhead_s": overhead,
            "overhead_share": overhead / batch_s, "workers_used": len(busiest),
            "task_wall_s": wall, "task_cpu_s": cpu, "core_share": sum(cpu) / sum(wall),
            "cpu_per_task_s": sum(cpu) / len(cpu), "main_cpu_s": main_cpu,
            "cold_imports": sorted({m for r in res for m in r.cold_imports}),
            "cache_hits": [r.cache_hits for r in res],
            "failed": [r.task.label for r in res if not r.ok],
            "parts_s": {k: sum(r.distilled.summary["wall_s"].get(k, 0.0) for r in res
                               if r.ok) / len(res)
                        for k in ("build_s", "settle_s", "dynamic_s")},
            "timings": batch.timings(), "per_worker": per_worker, "close_s": t3 - t2,
            "load_before": load0,
            "load_after": os.getloadavg()[0]}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "loads_batch")
    ap.add_argument("--tasks", type=int, default=8, help="bump tasks in the batch (default 8)")
    ap.add_argument("--workers", type=int, default=2,
                    help="workers of the parallel side (default 2, the CLI's --workers)")
    ap.add_argument("--repeats", type=int, default=3,
                    help="runs of each side, alternately (default 3)")
    ap.add_argument("--short", action="store_true",
                    help="the short, coarse bumps of the figures before issue 28")
    ap.add_argument("--cold", action="store_true",
                    help="every run with an empty reduction cache")
    ap.add_argument("--no-warm", action="store_true",
                    help="no warm-ups (workers importing in their first task; every worker's "
                         "first task building the reduction when --cold)")
    args = ap.parse_args(argv)
    modes = [m for m, on in (("short", args.short), ("cold", args.cold),
                             ("nowarm", args.no_warm)) if on]
    path = json_path(args, "loads_batch", *modes)

    from chassisfe.analyses.loads.batch import run_batch
    from chassisfe.analyses.loads.tasks import make_tasks, model_overrides
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle

    if args.short:
        overrides = dict(ramp_time=0.5, hold_time=0.3, pad=0.02, after=0.15)
        model = model_overrides(MeshOptions(order=1, elements_per_member=2), 10)
    else:                                       # the CLI's mesh, a shorter speed hold
        overrides = dict(ramp_time=1.0, hold_time=0.5)
        model = model_overrides(MeshOptions(order=2, elements_per_member=4), 20)
    run = Run("loads_batch")
    vehicle = load_vehicle(EXAMPLE)
    speeds = [8.0 + k for k in range(args.tasks)]                   # 8 distinct runs
    tasks = make_tasks(["bump"], {"speed": speeds}, overrides, model)
    print(f"{len(tasks)} tasks ({' '.join(modes) or 'default'})", flush=True)
    if not args.cold:
        run_batch(vehicle, tasks[:1], n_workers=1)      # the reduced chassis into the cache
    order = [1, args.workers, args.workers, 1] * args.repeats
    order = order[:2 * args.repeats]
    runs = []
    for n in order:
        r = one_run(vehicle, tasks, n, not args.no_warm, args.cold)
        runs.append(r)
        print(f"{n} worker(s): batch {r['batch_s']:.1f} s after the own work "
              f"{r['own_s']:.1f} s (whole {r['whole_s']:.1f} s); busiest worker "
              f"{r['busiest_worker_s']:.1f} s; overhead {r['overhead_s']:.2f} s "
              f"({r['overhead_share']:.1%}: " + "; ".join(
                  f"wait {w['wait_before_first_s']:.2f}, gaps {w['gaps_s']:.2f}, after "
                  f"{w['after_last_s']:.2f}" for w in r["per_worker"].values())
              + f"; close {r['close_s']:.1f} s in the background); CPU per task "
              f"{r['cpu_per_task_s']:.2f} s, core share {r['core_share']:.2f}; cache hits "
              f"{r['cache_hits']}; cold imports "
              f"{r['cold_imports'] or 'none'}; load {r['load_before']:.2f} -> "
              f"{r['load_after']:.2f}" + (f"; FAILED {r['failed']}" if r["failed"] else ""),
              flush=True)
    pairs = []
    for a, b in zip(runs[0::2], runs[1::2]):
        one, two = (a, b) if a["workers"] == 1 else (b, a)
        ideal = (2 * two["core_share"] / one["core_share"]
                 * one["cpu_per_task_s"] / two["cpu_per_task_s"])
        pairs.append({"speedup": one["batch_s"] / two["batch_s"],
                      "speedup_whole": one["whole_s"] / two["whole_s"],
                      "cpu_implied_ideal": ideal,
                      "load": [one["load_before"], two["load_before"]]})
    sp = [p["speedup"] for p in pairs]
    summary = {"speedup_min": min(sp), "speedup_median": statistics.median(sp),
               "speedup_whole_median": statistics.median(p["speedup_whole"] for p in pairs),
               "cpu_implied_ideal_median": statistics.median(p["cpu_implied_ideal"]
                                                             for p in pairs),
               "overhead_share_max": max(r["overhead_share"] for r in runs),
               "overhead_share_median": statistics.median(r["overhead_share"] for r in runs),
               "overhead_s_median": {str(n): statistics.median(
                   r["overhead_s"] for r in runs if r["workers"] == n)
                   for n in (1, args.workers)}}
    for p in pairs:
        print(f"pair: {p['speedup']:.2f}x (whole run {p['speedup_whole']:.2f}x; the CPU the "
              f"tasks got implies {p['cpu_implied_ideal']:.2f}x; load {p['load'][0]:.2f} / "
              f"{p['load'][1]:.2f})")
    print(f"speed-up {args.workers} vs 1 worker: min {summary['speedup_min']:.2f}x, median "
          f"{summary['speedup_median']:.2f}x (goal >= 1.8x; CPU-implied ideal median "
          f"{summary['cpu_implied_ideal_median']:.2f}x); overhead share median "
          f"{summary['overhead_share_median']:.1%}, max {summary['overhead_share_max']:.1%} "
          f"(goal < 5 %); cpus {os.cpu_count()}")
    run.write(path, {"tasks": len(tasks), "speeds": speeds, "short": args.short,
                     "cold": args.cold, "warm": not args.no_warm, "overrides": overrides,
                     "mesh": {"order": model["mesh"].order,
                              "elements_per_member": model["mesh"].elements_per_member},
                     "n_modes": model["n_modes"], "workers": args.workers,
                     "runs": runs, "pairs": pairs, "summary": summary,
                     # results_table.py's summary line
                     "speedup": summary["speedup_median"]})


if __name__ == "__main__":
    main()
