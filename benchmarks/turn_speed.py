"""Speed of the constant-radius turn (thesis 6.2) with each tyre model on the example vehicle
(flexible chassis, the chassis modes of the rule in mbd/vehicle.py or ``--modes N``
fixed-interface modes, exudyn's fast module, occupants on): wall time
and real-time factor (simulated / wall) of the settle + dynamic part, and the steps and Newton
work per phase; the process CPU time of the dynamic part and simulated / CPU, the real-time
factor on a core of its own (``cpu_of_phases``). The peer in the same run is the
connector-tyre turn, which has the same chassis and suspension but no spinning wheels: the
ratio says what the wheels and tyres cost.

The manoeuvre, at ``chassisfe turn EXAMPLE --tyre T --speed 11.176 --radius 30``'s defaults
(TurnOptions: mu = 1.0 on the rolling tyre, the rigid kinematics, the slip tyre's yaw-rate
steering, each tyre's own steer time, turn step and angle: 90 deg on connector tyres, 60 on
wheels): settle, speed ramp to 11.176 m/s over 5 s, 4.5 s at speed, then a right turn of
R = 30 m (4.16 m/s^2). ``--quick``: 3 s ramp, 0.5 s hold, 20 deg. Whether a tyre reached its
friction limit (the CLI's "saturated" lines) is in each row's ``saturation``: a turn that
slides is not a fast turn.

The settings of the figures before issue 28: ``--thesis-mu`` (the rolling tyre at mu = 4.5,
the thesis's value, so nothing slides; the rigid kinematics were already the default) and
``--angle 60`` for the full run.

    python benchmarks/turn_speed.py                 # ramp 5 s, hold 4.5 s, 90 / 60 deg
    python benchmarks/turn_speed.py --quick         # ramp 3 s, hold 0.5 s, 20 deg
    python benchmarks/turn_speed.py --json out.json # default: benchmarks/results/
                                                    # turn_speed[_quick][_thesis_mu].json
    python benchmarks/turn_speed.py --quick --thesis-mu   # the old settings: mu = 4.5
    python benchmarks/turn_speed.py --quick --baseline /tmp/old/src --repeat 2   # old vs new
    python benchmarks/turn_speed.py --quick --tyres slip                         # one tyre
    python benchmarks/turn_speed.py --quick --modes 20   # 20 fixed-interface modes
    python benchmarks/turn_speed.py --quick --old-joint   # wheel tyres also with the old
                                                          # spindle joint order, side by side

``--old-joint`` runs the rolling and slip turns a second time with the spindle's revolute joint
in its old order [upright, wheel] (``manoeuvres.tyres.wheels.WHEEL_FIRST = False``,
docs/multibody.md) and
prints the wall times, real-time factors and the difference in the answer (steady lateral
acceleration) of the two orders.

``--baseline SRC`` runs every tyre a second time with the package imported from ``SRC`` (an
older source tree, e.g. ``git archive <commit> src | tar -x -C /tmp/old``), old and new
interleaved, and prints them side by side: dynamic wall time, real-time factor, Newton
iterations and Jacobians, and the differences of the answers (steady lateral acceleration,
roll over the turn, every pickup's peak load in the turn: the largest relative difference).
The old tree gets the steer times and turn steps explicitly (0.5 s and 0.005 s on connector
tyres, 1.0 s and 0.01 s on wheels; an old TurnOptions may not fill them in).
``--repeat N`` runs each case N times and keeps the fastest (the machine is shared: the
minimum is the least disturbed run); the load average is printed before and after.

Each case runs in its own interpreter (exudyn's module is chosen at its first import).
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


def child(spec: dict) -> dict:
    from chassisfe.manoeuvres.turn import TurnOptions, run
    from chassisfe.manoeuvres.tyres import wheels

    wheels.WHEEL_FIRST = spec.get("wheel_first", True)
    from chassisfe.io.vehicle_folder import load_vehicle

    connector = spec["tyre"] == "connector"
    angle = spec.get("angle")
    fields = dict(speed=11.176, radius=30.0, angle=None if angle is None else math.radians(angle),
                  ramp_time=spec["ramp"], hold_time=spec["hold"], tyre=spec["tyre"],
                  mu=spec.get("mu", 1.0), kinematics=spec.get("kinematics", "rigid"),
                  n_modes=spec.get("modes"))
    if spec.get("src"):        # an old tree: the steps and angle as the CLI's defaults, given
        fields.update(steer_time=0.5 if connector else 1.0,
                      turn_step=0.005 if connector else 0.01)
        if angle is None:
            fields["angle"] = math.radians(90.0 if connector else 60.0)
    opts = TurnOptions(**fields)
    cpu = cpu_of_phases()
    result = run(load_vehicle(EXAMPLE), opts)
    s = result.summary()
    wall = s["wall_s"]
    manoeuvre = wall["settle_s"] + wall["dynamic_s"]
    lat = s.get("steady_lateral_acceleration_m_per_s2",
                s.get("steady_lateral_acceleration_front_m_per_s2"))
    resolved = opts.resolved() if hasattr(opts, "resolved") else opts
    return {"tyre": spec["tyre"], "wheel_first": wheels.WHEEL_FIRST, "steps": s["steps"],
            "src": spec.get("src", "this tree"),
            "options": {"mu": opts.mu, "kinematics": opts.kinematics,
                        "angle_deg": math.degrees(resolved.angle),
                        "steer_time": resolved.steer_time, "turn_step": resolved.turn_step,
                        "steering": getattr(resolved, "steering", None),
                        "ramp_time": opts.ramp_time, "hold_time": opts.hold_time},
            "chassis_modes": s["chassis_modes"], "roll_deg": s.get("roll_deg"),
            "peaks_n": {k: v["peak_n"] for k, v in s.get("peak_pickup_loads_turn",
                                                          {}).items()},
            "peak_pickup_n": max((v["peak_n"] for v in s.get("peak_pickup_loads_turn",
                                                              {}).values()), default=None),
            "simulated_s": s["simulated_s"],
            "build_s": wall["build_s"], "settle_s": wall["settle_s"],
            "dynamic_s": wall["dynamic_s"], "rtf_dynamic": s["simulated_s"] / wall["dynamic_s"],
            "cpu_dynamic_s": cpu["cpu_dynamic_s"],
            "rtf_cpu": s["simulated_s"] / max(cpu["cpu_dynamic_s"], 1e-9),
            "rtf_manoeuvre": s["simulated_s"] / manoeuvre, "completed": s["completed"],
            "lateral_acceleration": lat, "phases": s["phases"],
            "steady_chassis": s.get("steady_chassis"), "saturation": s.get("saturation"),
            "events": sorted({e["kind"] for e in s["events"]})}


def _run(spec: dict) -> dict:
    env = dict(os.environ)
    if spec.get("src"):                            # the package from another source tree
        env["PYTHONPATH"] = os.pathsep.join([spec["src"]] + [p for p in
                                                             [env.get("PYTHONPATH")] if p])
    out = subprocess.run([sys.executable, __file__, "--child", json.dumps(spec)],
                         capture_output=True, text=True, env=env)
    if out.returncode != 0:
        raise RuntimeError(out.stderr[-2000:])
    return json.loads(out.stdout.strip().splitlines()[-1])


def _fastest(spec: dict, repeat: int) -> dict:
    runs = [_run(spec) for _ in range(repeat)]
    best = min(runs, key=lambda r: r["dynamic_s"])
    return {**best, "dynamic_runs_s": [r["dynamic_s"] for r in runs]}


def _roll(r: dict):
    return (r.get("roll_deg") or {}).get("change")


def compare(old: dict, new: dict) -> dict:
    """The answers' differences new - old (relative) and the speed-up of the dynamic part."""
    def rel(a, b):
        if isinstance(a, dict):                    # per front corner (the connector turn)
            d = [rel(a[k], b[k]) for k in b if k in a]
            return max((x for x in d if x is not None), key=abs, default=None)
        return None if a is None or b is None or b == 0 else a / b - 1
    peaks = [rel(new["peaks_n"][k], v) for k, v in old["peaks_n"].items()
             if k in new["peaks_n"] and v > 1.0]
    return {"lateral_acceleration": rel(new["lateral_acceleration"],
                                        old["lateral_acceleration"]),
            "roll": rel(_roll(new), _roll(old)),
            "peak_pickup_max": max(peaks, key=abs) if peaks else None,
            "speedup": old["dynamic_s"] / new["dynamic_s"]}


def _pct(x) -> str:
    return "n/a" if x is None else f"{x * 100:+.3f} %"


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "turn_speed")
    ap.add_argument("--child", metavar="SPEC", help=argparse.SUPPRESS)   # one case, as JSON
    ap.add_argument("--quick", action="store_true", help="3 s ramp, 0.5 s hold, 20 deg")
    ap.add_argument("--modes", type=int, metavar="N",
                    help="fixed-interface chassis modes (default: the rule, as the CLI)")
    ap.add_argument("--tyres", default="connector,rolling,slip",
                    help="comma-separated tyre models (default: all three)")
    ap.add_argument("--mu", type=float, default=1.0,
                    help="the rolling tyre's friction (default 1.0, the CLI's)")
    ap.add_argument("--thesis-mu", action="store_true",
                    help="mu = 4.5 (the thesis's; the benchmark's setting before issue 28)")
    ap.add_argument("--kinematics", default="rigid", choices=("rigid", "thesis"),
                    help="front wheel speeds (default rigid, the CLI's)")
    ap.add_argument("--angle", type=float, metavar="DEG", help="the turn's angle (default: "
                    "the CLI's, 90 deg on connector tyres and 60 on wheels; --quick: 20)")
    ap.add_argument("--repeat", type=int, default=1, metavar="N",
                    help="run each case N times, keep the fastest")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree,
                    help="every tyre also from the package in SRC (an older source tree)")
    ap.add_argument("--old-joint", action="store_true",
                    help="the wheel tyres also with the old spindle joint order")
    args = ap.parse_args(argv)
    if args.child is not None:
        print(json.dumps(child(json.loads(args.child))))
        return
    quick = args.quick
    mu = 4.5 if args.thesis_mu else args.mu
    base = dict(ramp=3.0, hold=0.5, angle=20.0) if quick else dict(ramp=5.0, hold=4.5,
                                                                   angle=None)
    if args.angle is not None:
        base["angle"] = args.angle
    base.update(mu=mu, kinematics=args.kinematics)
    if args.modes is not None:
        base["modes"] = args.modes
    tyres = tuple(t.strip() for t in args.tyres.split(",") if t.strip())
    repeat, baseline = args.repeat, args.baseline
    cases = []
    for t in tyres:
        cases.append(dict(base, tyre=t))
        if baseline:
            cases.append(dict(base, tyre=t, src=baseline))
    if args.old_joint:
        cases += [dict(base, tyre=t, wheel_first=False) for t in ("rolling", "slip")]
    not_cli = (mu != 1.0 or args.kinematics != "rigid" or args.modes is not None
               or args.angle is not None)
    out_path = json_path(args, "turn_speed", "quick" if quick else "",
                         "thesis_mu" if args.thesis_mu else ("not_cli" if not_cli else ""),
                         "baseline" if baseline else "")
    run = Run("turn_speed")
    rows = []
    for spec in cases:
        old = " (old joint order)" if spec.get("wheel_first") is False else ""
        src = f" from {spec['src']}" if spec.get("src") else ""
        print(f"running the {spec['tyre']}-tyre turn{old}{src} ...", flush=True)
        try:
            rows.append(_fastest(spec, repeat))
        except RuntimeError as exc:             # e.g. an old tree that cannot run a case
            print(f"  failed: {str(exc).strip().splitlines()[-1]}")
    if not rows:
        run.write(out_path, rows)
        raise SystemExit("every case failed")
    loads = os.getloadavg()
    print(f"load average {loads[0]:.2f} {loads[1]:.2f} {loads[2]:.2f} (after the cases)")
    print(f"\n{'tyre':10s} {'tree':>5s} {'joint':>6s} {'steps':>6s} {'sim s':>6s} {'build s':>8s} "
          f"{'settle s':>9s} {'dynamic s':>10s} {'RTF dyn':>8s} {'CPU s':>6s} {'RTF CPU':>8s} "
          f"{'x peer':>7s} "
          f"{'Newton/step':>12s} {'Jacobians':>10s}")
    peer = next((r["dynamic_s"] / r["simulated_s"] for r in rows if r["tyre"] == "connector"
                 and r["src"] == "this tree"), rows[0]["dynamic_s"] / rows[0]["simulated_s"])
    for r in rows:
        newton = sum(p["newton_iterations"] for p in r["phases"])
        jac = sum(p["jacobians"] for p in r["phases"])
        joint = "-" if r["tyre"] == "connector" else ("new" if r["wheel_first"] else "old")
        tree = "new" if r["src"] == "this tree" else "old"
        print(f"{r['tyre']:10s} {tree:>5s} {joint:>6s} {r['steps']:6d} {r['simulated_s']:6.2f} "
              f"{r['build_s']:8.1f} {r['settle_s']:9.2f} {r['dynamic_s']:10.1f} "
              f"{r['rtf_dynamic']:8.3f} {r['cpu_dynamic_s']:6.1f} {r['rtf_cpu']:8.3f} "
              f"{r['dynamic_s'] / r['simulated_s'] / peer:7.1f} "
              f"{newton / max(r['steps'], 1):12.1f} {jac:10d}")
    for r in rows:
        print(f"  {r['tyre']}: {r['chassis_modes']} chassis modes, completed {r['completed']}, "
              f"lateral acceleration {r['lateral_acceleration']}, roll {_roll(r)}, "
              f"peak pickup load {r['peak_pickup_n']} N, events {r['events']}")
    for new in rows:                                   # the two joint orders side by side
        old = next((r for r in rows if r["tyre"] == new["tyre"] and not r["wheel_first"]
                    and new["wheel_first"] and new["tyre"] != "connector"), None)
        if old is None:
            continue
        a_new, a_old = new["lateral_acceleration"], old["lateral_acceleration"]
        diff = (f"{a_new - a_old:+.3e} m/s^2 ({(a_new / a_old - 1) * 100:+.2e} %)"
                if a_new is not None and a_old is not None else "n/a")
        print(f"  {new['tyre']}: joint order old -> new: dynamic {old['dynamic_s']:.1f} -> "
              f"{new['dynamic_s']:.1f} s (x{old['dynamic_s'] / new['dynamic_s']:.1f}), "
              f"RTF {old['rtf_dynamic']:.3f} -> {new['rtf_dynamic']:.3f}, steps "
              f"{old['steps']} -> {new['steps']}, lateral acceleration difference {diff}")
    for r in rows:
        if r["tyre"] != "connector" and r["src"] == "this tree" and r["wheel_first"]:
            print(f"  {r['tyre']} against the connector peer (same run): RTF "
                  f"{r['rtf_dynamic']:.2f} / {1 / peer:.2f} = {r['rtf_dynamic'] * peer:.2f}; "
                  f"saturated: {[x['tyre'] for x in r.get('saturation') or []] or 'none'}")
    for new in rows:                                   # old and new trees side by side
        old = next((r for r in rows if r["tyre"] == new["tyre"] and r["src"] != "this tree"),
                   None)
        if old is None or new["src"] != "this tree" or not new["wheel_first"]:
            continue
        if not (old["completed"] and new["completed"]):
            print(f"  {new['tyre']}: completed old {old['completed']}, new {new['completed']}:"
                  " answers not compared")
            continue
        d = compare(old, new)
        new["against_baseline"] = d
        print(f"  {new['tyre']}: old -> new tree: dynamic {old['dynamic_s']:.1f} -> "
              f"{new['dynamic_s']:.1f} s (x{d['speedup']:.2f}), RTF {old['rtf_dynamic']:.3f} -> "
              f"{new['rtf_dynamic']:.3f}, CPU {old['cpu_dynamic_s']:.1f} -> "
              f"{new['cpu_dynamic_s']:.1f} s (RTF on a free core {old['rtf_cpu']:.2f} -> "
              f"{new['rtf_cpu']:.2f}); lateral acceleration {_pct(d['lateral_acceleration'])},"
              f" roll {_pct(d['roll'])}, largest peak pickup load difference "
              f"{_pct(d['peak_pickup_max'])}")
    run.write(out_path, rows)


if __name__ == "__main__":
    main()
