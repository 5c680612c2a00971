"""Speed of the thesis's bump manoeuvre (6.1) on the multibody vehicle: wall time and
real-time factor for the whole manoeuvre (gravity settle, 5 s ramp to 11.176 m/s, 4.5 s hold,
0.25 s padding, both bumps, 0.5 s after the rear wheels land: 11.4 s simulated, of which the
10.4 s after the gravity step are dynamic), with the flexible chassis (Craig-Bampton, >= 20
modes) on the example vehicle.

Each case runs in its own interpreter, because exudyn's compiled module (``exudynCPP`` or
``exudynCPPfast``, no range checks) is chosen at its first import. Printed per case: model
build, settle and dynamic wall time, steps, steps per second, real-time factor of the dynamic
part (simulated / wall) and of the whole manoeuvre (settle included; the build is not part of
the manoeuvre), the process CPU time of the dynamic part and simulated / CPU (the real-time
factor on a core of its own: on a shared machine wall time measures the load), and a
per-phase breakdown.

The first case is ``chassisfe bump EXAMPLE`` at the CLI's defaults (BumpOptions(): 3-node
beams x 4 per member, the mode rule, exudyn's fast module, driver and engine aboard); its peer
in the same run is the same car on exudyn's default module (``exudynCPP``), then 20 and 40
fixed-interface modes.

    python benchmarks/bump_speed.py             # full manoeuvre: fast and default module,
                                                # the rule's / 20 / 40 fixed-interface modes
    python benchmarks/bump_speed.py --quick     # a 1.5 s ramp + hold instead of 9.5 s
    python benchmarks/bump_speed.py --json out.json   # default: benchmarks/results/
                                                # bump_speed[_quick][_first][_cache].json
    python benchmarks/bump_speed.py --quick --first --baseline /tmp/old/src  # old vs new
    python benchmarks/bump_speed.py --quick --first --cache   # build: no cache, miss, hit

``--baseline SRC`` runs the first case (fast module, the mode rule) a second time with the
package imported from ``SRC`` (an older source tree, e.g. ``git archive <commit> src | tar -x
-C /tmp/old``), just before the new one: model build, settle and dynamic time, real-time
factors, Newton iterations and Jacobians, and the difference of the answers (every pickup's
peak load: the one that moved most) of the two versions, side by side. ``--repeat N`` runs
each case N times and keeps the fastest; the load average is printed before and after.

``--cache`` runs the first case three more times in fresh interpreters with a new, empty cache
folder (``mbd/cache.py``): without the cache (``CHASSISFE_CACHE=0``), on a miss (build and
store) and on a hit (load), and prints the three build times. The cases above use the cache
as a user would (``CHASSISFE_CACHE_DIR`` if set, else the user's cache folder).

Cases with ``modes`` None use the rule of ``mbd/vehicle.py`` (modes below 1 / (k h)).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conditions import Run, json_path, parser, source_tree
from phase_timing import cpu_of_phases

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def child(spec: dict) -> dict:
    """One case, in this process (exudyn not imported yet)."""
    sys.exudynFast = bool(spec["fast"])
    from chassisfe.manoeuvres.bump import BumpOptions, run
    from chassisfe.io.vehicle_folder import load_vehicle

    opts = dict(n_modes=spec["modes"], fast_module=spec["fast"])   # None: the rule
    if spec.get("quick"):
        opts.update(ramp_time=1.0, hold_time=0.5)
    vehicle = load_vehicle(EXAMPLE)
    cpu = cpu_of_phases()
    t0 = time.perf_counter()
    result = run(vehicle, BumpOptions(**opts))
    total = time.perf_counter() - t0
    s = result.summary()
    loaded = "exudynCPPfast" if any(m.endswith("exudynCPPfast") for m in sys.modules) \
        else "exudynCPP"
    wall = s["wall_s"]
    manoeuvre = wall["settle_s"] + wall["dynamic_s"]
    sim = s["simulated_s"]
    return {"case": spec, "module": loaded, "chassis_modes": s["chassis_modes"],
            "steps": s["steps"], "simulated_s": sim, "gravity_step_s": s["gravity_step_s"],
            "build_s": wall["build_s"], "settle_s": wall["settle_s"],
            "dynamic_s": wall["dynamic_s"], "run_s": total,
            "steps_per_s": s["steps"] / wall["dynamic_s"],
            "rtf_dynamic": sim / wall["dynamic_s"],
            "cpu_dynamic_s": cpu["cpu_dynamic_s"],
            "rtf_cpu": sim / max(cpu["cpu_dynamic_s"], 1e-9),
            "rtf_manoeuvre": (sim + s["gravity_step_s"]) / manoeuvre,
            "phases": s["phases"], "completed": s["completed"],
            "events": [e["kind"] for e in s["events"]],
            "peak_pickup_n": max(v["peak_n"] for v in s["peak_pickup_loads"].values()),
            "peaks_n": {k: v["peak_n"] for k, v in s["peak_pickup_loads"].items()},
            "newton_iterations": sum(p["newton_iterations"] for p in s["phases"]),
            "jacobians": sum(p["jacobians"] for p in s["phases"])}


def _run(spec: dict, src: str | None = None, env_extra: dict | None = None) -> dict:
    env = dict(os.environ, **(env_extra or {}))
    if src:                                        # the package from another source tree
        env["PYTHONPATH"] = os.pathsep.join([src] + [p for p in [env.get("PYTHONPATH")] if p])
    out = subprocess.run([sys.executable, __file__, "--child", json.dumps(spec)],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    return json.loads(out.stdout.strip().splitlines()[-1])


def _fastest(spec: dict, repeat: int, src: str | None = None) -> dict:
    """The fastest of ``repeat`` runs (the least disturbed on a shared machine)."""
    runs = [_run(dict(spec), src) for _ in range(repeat)]
    return {**min(runs, key=lambda r: r["dynamic_s"]),
            "dynamic_runs_s": [r["dynamic_s"] for r in runs]}


def peak_difference(old: dict, new: dict) -> tuple[str, float]:
    """The pickup whose peak load moved most (relative, new / old - 1) and by how much."""
    d = {k: new["peaks_n"][k] / v - 1 for k, v in old["peaks_n"].items()
         if k in new["peaks_n"] and v > 1.0}
    k = max(d, key=lambda k: abs(d[k]))
    return k, d[k]


def _print(rows: list[dict]) -> None:
    print(f"\n{'module':14s} {'modes':>5s} {'steps':>6s} {'build s':>8s} {'settle s':>9s} "
          f"{'dynamic s':>10s} {'steps/s':>8s} {'RTF dyn':>8s} {'RTF all':>8s} {'CPU s':>6s} "
          f"{'RTF CPU':>8s} {'peak N':>8s}")
    for r in rows:
        print(f"{r['module']:14s} {r['chassis_modes']:5d} {r['steps']:6d} {r['build_s']:8.1f} "
              f"{r['settle_s']:9.2f} {r['dynamic_s']:10.2f} {r['steps_per_s']:8.0f} "
              f"{r['rtf_dynamic']:8.2f} {r['rtf_manoeuvre']:8.2f} {r['cpu_dynamic_s']:6.1f} "
              f"{r['rtf_cpu']:8.2f} {r['peak_pickup_n']:8.0f}")
    r = rows[0]
    print(f"\nphases of the first case ({r['module']}, {r['chassis_modes']} modes):")
    for ph in r["phases"]:
        print(f"  {ph['phase']:22s} {ph['steps']:5d} steps {ph['wall_s']:7.2f} s "
              f"{ph['steps'] / max(ph['wall_s'], 1e-9):7.0f} steps/s")


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "bump_speed")
    ap.add_argument("--child", metavar="SPEC", help=argparse.SUPPRESS)   # one case, as JSON
    ap.add_argument("--quick", action="store_true",
                    help="a 1.0 s ramp and 0.5 s hold instead of the CLI's 5 s + 4.5 s")
    ap.add_argument("--first", action="store_true",
                    help="only the first case (the CLI's defaults: fast module, the mode rule)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="run each case N times, keep the fastest (default 1)")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree,
                    help="the first case also from the package in SRC (an older source tree), "
                         "just before the new one")
    ap.add_argument("--cache", action="store_true", help="the first case's model build "
                    "without the cache, on a miss and on a hit (a new, empty cache folder)")
    args = ap.parse_args(argv)
    if args.child is not None:
        print(json.dumps(child(json.loads(args.child))))
        return
    cases = [dict(fast=True, modes=None), dict(fast=False, modes=None),
             dict(fast=True, modes=20), dict(fast=True, modes=40)]
    if args.first:                                 # only the first case (with --baseline)
        cases = cases[:1]
    out_path = json_path(args, "bump_speed", "quick" if args.quick else "",
                         "first" if args.first else "", "baseline" if args.baseline else "",
                         "cache" if args.cache else "")
    run = Run("bump_speed")
    repeat, baseline = args.repeat, args.baseline
    rows = []
    old_rows = []
    for spec in cases:
        spec["quick"] = args.quick
        if baseline and spec is cases[0]:          # old and new interleaved, same minute
            old_rows.append(_fastest(spec, repeat, baseline))
        rows.append(_fastest(spec, repeat))
        r = rows[-1]
        print(f"  done: {r['module']}, {r['chassis_modes']} modes, {r['dynamic_s']:.1f} s "
              f"dynamic, real-time factor {r['rtf_dynamic']:.2f}", flush=True)
    la = os.getloadavg()
    print(f"load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f} (after the cases)")
    _print(rows)
    if len(rows) > 1:                              # the peer: exudyn's default module
        a, b = rows[0], rows[1]
        print(f"\nfast module against the default module, same run: dynamic "
              f"{b['dynamic_s']:.2f} -> {a['dynamic_s']:.2f} s "
              f"(x{b['dynamic_s'] / a['dynamic_s']:.2f})"
              f", CPU {b['cpu_dynamic_s']:.2f} -> {a['cpu_dynamic_s']:.2f} s "
              f"(x{b['cpu_dynamic_s'] / a['cpu_dynamic_s']:.2f})")
    if baseline:
        old, new = old_rows[0], rows[0]
        print(f"\nbaseline {baseline} against this tree (first case, fastest of {repeat}):")
        _print([old, new])
        name, diff = peak_difference(old, new)
        print(f"  build {old['build_s']:.1f} -> {new['build_s']:.1f} s, dynamic "
              f"{old['dynamic_s']:.2f} -> {new['dynamic_s']:.2f} s "
              f"(x{old['dynamic_s'] / new['dynamic_s']:.2f}), RTF dynamic "
              f"{old['rtf_dynamic']:.2f} -> {new['rtf_dynamic']:.2f}, CPU of the dynamic part "
              f"{old['cpu_dynamic_s']:.1f} -> {new['cpu_dynamic_s']:.1f} s (RTF on a free core "
              f"{old['rtf_cpu']:.2f} -> {new['rtf_cpu']:.2f}), steps {old['steps']} -> "
              f"{new['steps']}, Newton iterations {old['newton_iterations']} -> "
              f"{new['newton_iterations']}, Jacobians {old['jacobians']} -> "
              f"{new['jacobians']}; largest peak pickup load {old['peak_pickup_n']:.1f} -> "
              f"{new['peak_pickup_n']:.1f} N; the pickup that moved most: {name} "
              f"{diff * 100:+.3f} %")
        rows.append({**old, "baseline": baseline})
    if args.cache:
        with tempfile.TemporaryDirectory() as folder:
            env = {"CHASSISFE_CACHE_DIR": folder}
            runs = {"no cache": _run(dict(cases[0]), env_extra={**env, "CHASSISFE_CACHE": "0"}),
                    "miss": _run(dict(cases[0]), env_extra=env),
                    "hit": _run(dict(cases[0]), env_extra=env)}
            sizes = [f.stat().st_size for f in Path(folder).rglob("*") if f.is_file()]
        print(f"\nmodel build ({runs['hit']['chassis_modes']} chassis modes): "
              + ", ".join(f"{k} {r['build_s']:.2f} s" for k, r in runs.items())
              + f"; peak pickup load miss/hit {runs['miss']['peak_pickup_n']:.3f} / "
              f"{runs['hit']['peak_pickup_n']:.3f} N; cache {len(sizes)} file(s), "
              f"{sum(sizes) / 1e6:.1f} MB")
        for k, r in runs.items():
            rows.append({**r, "cache": k, "cache_files_mb": [s / 1e6 for s in sizes]})
    run.write(out_path, rows)


if __name__ == "__main__":
    main()
