"""Speed of the critical manoeuvres on the slip tyre (issue 14: ``chassisfe skidpad``,
``braking``, ``launch``) at the CLI's defaults on the example vehicle (flexible chassis, the
chassis modes of the rule in mbd/vehicle.py, exudyn's fast module, occupants on): per
manoeuvre the wall time and real-time factor (simulated / wall) of the dynamic part (the
phases after the gravity settle), the process CPU time of the dynamic part and simulated /
CPU (``cpu_of_phases``: the real-time factor on a core of its own), the steps, Newton
iterations and Newton matrices per phase, and the answers (the skidpad's steady lateral
acceleration and radius, the braking's steady deceleration, the launch's steady
acceleration and rear slip, the peak pickup loads) so that a faster run can be checked for the
same physics. The peer in the same run is the braking (the first case).

The manoeuvres, as ``chassisfe skidpad|braking|launch EXAMPLE`` with no options: each the
gravity settle, the release (0.8 s), the speed ramp by the rear drive and a 0.3 s hold, then

- skidpad: R = 9.125 m at sqrt(0.9 mu_y g R), 70 deg of yaw (speed ramp 2 s);
- braking: 10 m/s, 1 g with a 0.6 front bias down to 2 m/s (speed ramp 2 s);
- launch: from 3 m/s for 1.5 s at the rear tyres' slip peak, 1500 N m at most (ramp 1 s).

    python benchmarks/critical_speed.py                  # all three
    python benchmarks/critical_speed.py --manoeuvres launch --repeat 2
    python benchmarks/critical_speed.py --json out.json  # default: benchmarks/results/
                                                         # critical_speed.json

``--repeat N`` runs each case N times and keeps the fastest (by CPU time of the dynamic part;
the machine is shared). ``--baseline SRC`` runs every manoeuvre a second time with the package
imported from ``SRC`` (an older source tree, e.g. ``git archive <commit> src | tar -x -C
/tmp/old``), old and new interleaved, and prints the CPU times side by side with the
differences of the answers (the largest relative difference of the peak pickup loads, of the
steady values). Each case runs in its own interpreter (exudyn's module is chosen at its first
import).

    python benchmarks/critical_speed.py --baseline /tmp/old/src --repeat 2
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
from pathlib import Path

from conditions import Run, json_path, parser, source_tree
from phase_timing import cpu_of_phases

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"
G = 9.80665
MANOEUVRES = ("braking", "skidpad", "launch")


def options(name: str):
    """The CLI's defaults (commands/critical.py), spelled out."""
    from chassisfe.manoeuvres import braking, launch, skidpad

    if name == "braking":
        return braking.BrakingOptions(speed=10.0, decel=1.0 * G, bias=0.6, end_speed=2.0,
                                      ramp_time=2.0, hold_time=0.3)
    if name == "launch":
        return launch.LaunchOptions(speed=3.0, launch_time=1.5, max_torque=1500.0,
                                    ramp_time=1.0, hold_time=0.3)
    if name == "skidpad":
        return skidpad.SkidpadOptions(radius=9.125, direction="right", margin=0.9,
                                      angle=math.radians(70.0), ramp_time=2.0, hold_time=0.3)
    raise SystemExit(f"unknown manoeuvre {name!r}: one of {', '.join(MANOEUVRES)}")


def _answers(name: str, s: dict) -> dict:
    peaks = next((v for k, v in s.items() if k.startswith("peak_pickup_loads_")), {})
    out = {"peak_pickup_n": {k: v["peak_n"] for k, v in peaks.items()}}
    if name == "skidpad":
        st = s.get("steady") or {}
        out.update(speed_m_per_s=s.get("speed_m_per_s"),
                   lateral_acceleration_g=st.get("lateral_acceleration_g"),
                   radius_m=st.get("radius_m"))
    elif name == "braking":
        out.update(steady_deceleration_g=s.get("steady_deceleration_g"))
    else:
        out.update(steady_acceleration_g=s.get("steady_acceleration_g"),
                   steady_rear_slip_ratio=s.get("steady_rear_slip_ratio"))
    return out


def child(name: str) -> dict:
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.manoeuvres.simulate import simulate

    cpu = cpu_of_phases()
    result = simulate(load_vehicle(EXAMPLE), options(name))
    s = result.summary()
    wall = s["wall_s"]
    return {"manoeuvre": name, "steps": s["steps"], "chassis_modes": s["chassis_modes"],
            "simulated_s": s["simulated_s"], "build_s": wall["build_s"],
            "settle_s": wall["settle_s"], "dynamic_s": wall["dynamic_s"],
            "rtf_dynamic": s["simulated_s"] / wall["dynamic_s"],
            "cpu_dynamic_s": cpu["cpu_dynamic_s"],
            "rtf_cpu": s["simulated_s"] / max(cpu["cpu_dynamic_s"], 1e-9),
            "completed": s["completed"], "phases": s["phases"],
            "events": sorted({e["kind"] for e in s["events"]}), "answers": _answers(name, s)}


def _run(name: str, src: str | None = None) -> dict:
    env = dict(os.environ)
    if src:                                        # the package from another source tree
        env["PYTHONPATH"] = os.pathsep.join([src] + [p for p in [env.get("PYTHONPATH")] if p])
    out = subprocess.run([sys.executable, __file__, "--child", name], capture_output=True,
                         text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    return {**json.loads(out.stdout.strip().splitlines()[-1]), "src": src or "this tree"}


def compare(old: dict, new: dict) -> dict:
    """Relative differences new / old - 1 of the answers, and old / new of the CPU time."""
    a, b = old["answers"], new["answers"]
    peaks = [b["peak_pickup_n"][k] / v - 1 for k, v in a["peak_pickup_n"].items()
             if k in b["peak_pickup_n"] and v > 1.0]
    steady = {k: (b[k] / v - 1 if v and b.get(k) is not None else None)
              for k, v in a.items() if k != "peak_pickup_n"}
    return {"peak_pickup_max": max(peaks, key=abs) if peaks else None, "steady": steady,
            "cpu_speedup": old["cpu_dynamic_s"] / new["cpu_dynamic_s"]}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "critical_speed")
    ap.add_argument("--child", metavar="NAME", help=argparse.SUPPRESS)
    ap.add_argument("--manoeuvres", default=",".join(MANOEUVRES),
                    help="comma-separated (default: braking,skidpad,launch)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="run each case N times, keep the fastest (CPU)")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree,
                    help="every manoeuvre also from the package in SRC (an older source tree)")
    args = ap.parse_args(argv)
    if args.child is not None:
        print(json.dumps(child(args.child)))
        return
    names = [m.strip() for m in args.manoeuvres.split(",") if m.strip()]
    for name in names:
        if name not in MANOEUVRES:
            ap.error(f"unknown manoeuvre {name!r}")
    run = Run("critical_speed")
    rows = []
    trees = [None] + ([args.baseline] if args.baseline else [])
    for name in names:
        print(f"running the {name} ...", flush=True)
        runs: dict = {t: [] for t in trees}
        for _ in range(args.repeat):                    # old and new interleaved
            for t in trees:
                runs[t].append(_run(name, t))
        for t in trees:
            best = min(runs[t], key=lambda r: r["cpu_dynamic_s"])
            rows.append({**best, "cpu_runs_s": [r["cpu_dynamic_s"] for r in runs[t]],
                         "dynamic_runs_s": [r["dynamic_s"] for r in runs[t]]})
    print(f"\n{'manoeuvre':10s} {'tree':>5s} {'steps':>6s} {'sim s':>6s} {'dynamic s':>10s} "
          f"{'RTF':>6s} {'CPU s':>6s} {'RTF CPU':>8s} {'Newton/step':>12s} {'matrices':>9s}")
    for r in rows:
        newton = sum(p["newton_iterations"] for p in r["phases"])
        jac = sum(p["jacobians"] for p in r["phases"])
        tree = "new" if r["src"] == "this tree" else "old"
        print(f"{r['manoeuvre']:10s} {tree:>5s} {r['steps']:6d} {r['simulated_s']:6.2f} "
              f"{r['dynamic_s']:10.2f} {r['rtf_dynamic']:6.2f} {r['cpu_dynamic_s']:6.2f} "
              f"{r['rtf_cpu']:8.2f} {newton / max(r['steps'], 1):12.2f} {jac:9d}")
    for r in rows:
        a = {k: v for k, v in r["answers"].items() if k != "peak_pickup_n"}
        peak = max(r["answers"]["peak_pickup_n"].values(), default=None)
        print(f"  {r['manoeuvre']} ({r['src']}): completed {r['completed']}, {a}, largest peak "
              f"pickup load {peak} N, events {r['events']}")
    for new in rows:
        old = next((r for r in rows if r["manoeuvre"] == new["manoeuvre"]
                    and r["src"] != "this tree"), None)
        if old is None or new["src"] != "this tree":
            continue
        d = new["against_baseline"] = compare(old, new)
        steady = ", ".join(f"{k} {v * 100:+.4f} %" for k, v in d["steady"].items()
                           if v is not None)
        print(f"  {new['manoeuvre']}: old -> new tree: CPU {old['cpu_dynamic_s']:.2f} -> "
              f"{new['cpu_dynamic_s']:.2f} s (x{d['cpu_speedup']:.2f}), RTF CPU "
              f"{old['rtf_cpu']:.2f} -> {new['rtf_cpu']:.2f}, wall RTF {old['rtf_dynamic']:.2f} "
              f"-> {new['rtf_dynamic']:.2f}; {steady}; largest peak pickup load difference "
              f"{(d['peak_pickup_max'] or 0) * 100:+.4f} %")
    run.write(json_path(args, "critical_speed", "baseline" if args.baseline else ""), rows)


if __name__ == "__main__":
    main()
