"""The table of benchmarks/README.md from the results in benchmarks/results/*.json: per
benchmark the command, what it measures, its peer in the same run, the conditions (date, load
average before -> after, the share of the cores other jobs took, the commit) and the last
measured value. A helper, not a benchmark: it measures nothing.

    python benchmarks/results_table.py            # print the table
    python benchmarks/results_table.py --write    # replace it in benchmarks/README.md
    python benchmarks/results_table.py --json OUT # the rows as JSON (default: none)
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

HERE = Path(__file__).resolve().parent
BEGIN, END = "<!-- results table: begin -->", "<!-- results table: end -->"


def _f(x, fmt=".2f"):
    return "-" if x is None else format(x, fmt)


def modal(r):
    c, x = r["chassisfe"], r["calculix"]
    return (f"{c['best_s']:.3f} s vs {x['best_s']:.1f} s: **{r['ratio_ccx_over_chassisfe']:.0f}x** "
            f"(chassisfe 3-node x {c['elements_per_member']}, {c['dof']} DOF, "
            f"{c['max_error'] * 100:.2f} % from converged; ccx B32R x "
            f"{x['elements_per_member']}, {x['max_error'] * 100:.2f} %)")


def opensees(r):
    c, o, e = r["chassisfe"], r["opensees"], r.get("opensees_equal_accuracy")
    d = r["frequency_difference"]
    out = (f"modal {c['modal_best_s']:.3f} s vs {o['modal_best_s']:.3f} s: OpenSees / chassisfe "
           f"**{r['ratio_opensees_over_chassisfe_modal']:.2f}x** (same {r['mesh']['dof']} "
           f"DOF; {c['max_error'] * 100:.2f} % / {o['max_error'] * 100:.3f} % from converged; "
           f"frequencies {d[0] * 100:+.2f} to {d[1] * 100:+.2f} %)")
    if e:
        out += (f"; OpenSees at equal accuracy (2-node x {e['elements_per_member']}, "
                f"{e['max_error'] * 100:.2f} %) {e['modal_best_s']:.3f} s: "
                f"{r['ratio_opensees_over_chassisfe_modal_equal_accuracy']:.2f}x; chassisfe's "
                f"2-node element there {e['chassisfe_best_s']:.3f} s: "
                f"{r['ratio_opensees_over_chassisfe_modal_same_2node_mesh']:.2f}x")
    return out + (f"; twist {c['twist_best_s']:.3f} s vs {o['twist_best_s']:.3f} s: "
                  f"**{r['ratio_opensees_over_chassisfe_twist']:.2f}x** (stiffness "
                  f"{c['twist_stiffness_nm_per_deg']:.1f} N m/deg, "
                  f"{r['twist_stiffness_difference'] * 100:+.5f} %)")


def build(r):
    t = r["times_s"]
    if "cached_times_s" in r:                  # cold (an empty cache) and cached, one run
        d = r["hit_vs_miss"]
        out = (f"FE free-free modes {t['fe_free_free_modes']:.2f} s; multibody car cold "
               f"**{t['build_vehicle_mbd']:.2f} s** (reduction "
               f"{t.get('vehicle_reduction', 0.0):.2f} s), cached "
               f"**{r['cached_times_s']['build_vehicle_mbd']:.2f} s**; cache file "
               f"{sum(r['cache_files_mb']):.1f} MB; hit vs miss: basis {d['basis']:.0e}, "
               f"frequencies {d['frequencies']:.0e}")
    else:
        how = "reduction built" if r.get("reduction_built") else "cache hit"
        out = (f"FE free-free modes {t['fe_free_free_modes']:.2f} s; multibody car "
               f"{t['build_vehicle_mbd']:.2f} s ({how})")
    if "baseline" in r:
        o, c = r["baseline"], r["current"]
        out += (f"; fresh interpreters: old tree cold {o['cold_s']:.2f} s, cached "
                f"{o['cached_s']:.2f} s ({sum(o['cache_files_mb']):.0f} MB) -> this tree "
                f"{c['cold_s']:.2f} s, {c['cached_s']:.2f} s ({sum(c['cache_files_mb']):.1f} "
                f"MB): **{o['cold_s'] / c['cold_s']:.1f}x**, "
                f"**{o['cached_s'] / c['cached_s']:.1f}x**")
    if "blas" in r:
        b = r["blas"]
        out += (f"; Cholesky n = {b['n']}: 1 BLAS thread {min(b['one_thread_s']):.2f} s, 2 "
                f"threads {min(b['two_threads_s']):.2f} s (**{b['two_over_one']:.1f}x**)")
    return out


def critical(rows):
    out = []
    for x in rows:
        if x.get("src", "this tree") != "this tree":
            continue
        a = x.get("answers", {})
        what = {"skidpad": ("lateral_acceleration_g", "g lateral"),
                "braking": ("steady_deceleration_g", "g"),
                "launch": ("steady_acceleration_g", "g")}.get(x["manoeuvre"])
        answer = (f", {a[what[0]]:.3f} {what[1]}" if what and a.get(what[0]) is not None
                  else "")
        b = x.get("against_baseline")
        before = (f"; old tree x{b['cpu_speedup']:.2f} slower, peaks "
                  f"{(b['peak_pickup_max'] or 0) * 100:+.3f} %" if b else "")
        out.append(f"{x['manoeuvre']} **{x['rtf_cpu']:.2f}x** CPU ({x['simulated_s']:.2f} s in "
                   f"{x['cpu_dynamic_s']:.2f} s CPU, {x['dynamic_s']:.2f} s wall: "
                   f"{x['rtf_dynamic']:.2f}x{answer}{before})")
    return "; ".join(out)


def _case(rows, **match):
    return next((x for x in rows if all(x.get(k) == v for k, v in match.items())), None)


def bump(rows):
    cases = [x for x in rows if "cache" not in x and "baseline" not in x]
    out = []
    cache = {x["cache"]: x for x in rows if "cache" in x}
    if cache:
        mb = sum(cache["hit"].get("cache_files_mb") or [0])
        out.append("build: " + ", ".join(f"{k} **{v['build_s']:.2f} s**" for k, v in
                                         cache.items()) + f" (cache {mb:.0f} MB)")
    if cases:
        a = cases[0]
        out.append(f"dynamic part {a['simulated_s']:.2f} s simulated in {a['dynamic_s']:.2f} s: "
                   f"**{a['rtf_dynamic']:.2f}x** real time (CPU {a['rtf_cpu']:.2f}x; with the "
                   f"settle {a['rtf_manoeuvre']:.2f}x), {a['chassis_modes']} modes")
        b = next((x for x in cases[1:] if x["module"] != a["module"]), None)
        if b:
            out.append(f"peer {b['module']}: {b['rtf_dynamic']:.2f}x (fast module "
                       f"x{b['dynamic_s'] / a['dynamic_s']:.2f})")
    old = next((x for x in rows if x.get("baseline")), None)
    if cases and old:
        a = cases[0]
        out.append(f"the older tree: CPU {old['cpu_dynamic_s']:.2f} -> {a['cpu_dynamic_s']:.2f} s "
                   f"(RTF CPU {old['rtf_cpu']:.2f}x -> {a['rtf_cpu']:.2f}x), Newton "
                   f"{old['newton_iterations']} -> {a['newton_iterations']} ({old['jacobians']} -> "
                   f"{a['jacobians']} matrices)")
    return "; ".join(out)


def turn(rows):
    peer = _case(rows, tyre="connector", src="this tree")
    out = []
    for x in rows:
        if x["src"] != "this tree" or not x.get("wheel_first", True):
            continue
        sat = x.get("saturation") or []
        o = x.get("options", {})
        extra = f", mu {o['mu']:g}" if x["tyre"] == "rolling" and o else ""
        old = next((y for y in rows if y["tyre"] == x["tyre"] and y["src"] != "this tree"
                    and y.get("wheel_first", True)), None)
        cpu = (f"; CPU {x['rtf_cpu']:.2f}x" + (f", the older tree {old['rtf_cpu']:.2f}x"
                                                if old else "")) if "rtf_cpu" in x else ""
        out.append(f"{x['tyre']} **{x['rtf_dynamic']:.2f}x** ({x['simulated_s']:.2f} s in "
                   f"{x['dynamic_s']:.2f} s{extra}{cpu}"
                   + (f"; {len(sat)} tyre(s) saturated" if sat else "") + ")")
    if peer:
        out.append("wheels / peer: " + ", ".join(
            f"{x['tyre']} {x['rtf_dynamic'] / peer['rtf_dynamic']:.2f}" for x in rows
            if x["tyre"] != "connector" and x["src"] == "this tree"
            and x.get("wheel_first", True)))
    return "; ".join(out)


def loads(r):
    if "summary" in r:                          # issue 28 item 5: repeats, alternately
        m = r["summary"]
        med = {n: sorted(x["batch_s"] for x in r["runs"] if x["workers"] == n)
               for n in (1, r["workers"])}
        mid = {n: v[len(v) // 2] for n, v in med.items()}
        return (f"{r['tasks']} tasks x {len(r['pairs'])} pairs: batch 1 worker "
                f"{mid[1]:.1f} s, {r['workers']} workers {mid[r['workers']]:.1f} s (medians): "
                f"**{m['speedup_median']:.2f}x** median, {m['speedup_min']:.2f}x min (CPU-implied"
                f" ideal {m['cpu_implied_ideal_median']:.2f}x); overhead "
                f"{m['overhead_share_median']:.1%} of a batch (max {m['overhead_share_max']:.1%})"
                + ("" if r.get("warm", True) else ", no warm-up")
                + (", cold cache" if r.get("cold") else ""))
    s = r["sides"]
    one, two = s["1"], s[str(r["workers"])]
    return (f"{r['tasks']} tasks: 1 worker {one['wall_s']:.1f} s, {r['workers']} workers "
            f"{two['wall_s']:.1f} s: **{r['speedup']:.2f}x** (core share {one['core_share']:.2f}"
            f" / {two['core_share']:.2f}; fixed overhead {one['overhead_s']:.1f} / "
            f"{two['overhead_s']:.1f} s)")


def optimise(r):
    if "layups_evaluate_s" in r:
        cpu = (f", CPU {r['layups_evaluate_cpu_s']:.3f} s" if "layups_evaluate_cpu_s" in r
               else "")
        base = (f"; the base tree in the same run {r['base_layups_evaluate_s']:.3f} s, CPU "
                f"{r['base_layups_evaluate_cpu_s']:.3f} s" if "base_layups_evaluate_s" in r
                else "")
        slsqp = (f"; continuous SLSQP {r['layups_continuous_s']:.0f} s"
                 if "layups_continuous_s" in r else "")
        return (f"evaluation with every sensitivity **{r['layups_evaluate_s']:.3f} s**{cpu} "
                f"({r['dofs']} DOF; tubes only {r['tubes_evaluate_s']:.3f} s, "
                f"x{r['layups_over_tubes']:.1f}){base}{slsqp}")
    return (f"evaluation {r['evaluate_s']:.3f} s ({r['dofs']} DOF), continuous "
            f"{r['continuous_s']:.1f} s; generation of {r.get('pop', 40)}: 1 worker "
            f"{r['generation_1w_s']:.2f} s, 2 workers {r['generation_2w_s']:.2f} s: "
            f"**{r['speedup']:.2f}x** (core share {r['core_share_1w']:.2f} / "
            f"{r['core_share_2w']:.2f})")


def cli(r):
    out = [f"`--help` {r['help']['wall_s']:.2f} s (import {r['import']['wall_s']:.2f} s)"]
    st = r.get("study")
    if st:
        w = st.get("summary_wall_s") or {}
        out.append(f"study **{st['wall_s']:.1f} s** wall, {st['cpu_s']:.1f} s CPU (own total "
                   f"{_f(w.get('total'), '.1f')} s)")
    for k, name in (("study_report", "study page"), ("bump_report", "bump page")):
        if k in r:
            out.append(f"{name} {r[k]['wall_s']:.2f} s, {_f(r[k]['page_mb'], '.1f')} MB")
    if "bump" in r:
        out.append(f"bump command {r['bump']['wall_s']:.1f} s")
    if "correlate" in r:
        out.append(f"correlate example {r['correlate']['wall_s']:.1f} s")
    return "; ".join(out)


def study(r):
    t, b = r["this"], r.get("baseline")
    w = t.get("summary_wall_s") or {}
    out = (f"**{t['best_wall_s']:.1f} s** wall, {t['cpu_s_of_best']:.1f} s CPU (own total "
           f"{_f(w.get('total'), '.1f')} s: "
           + ", ".join(f"{k.replace('_', ' ')} {v:.2f}" for k, v in w.items() if k != "total")
           + ")")
    if b:
        out += (f"; the baseline tree {b['best_wall_s']:.1f} s wall, {b['cpu_s_of_best']:.1f} s "
                f"CPU: **{r['speedup_wall']:.2f}x** wall, {r['speedup_cpu']:.2f}x CPU")
    return out


def generic(r):
    return "see the JSON"


#: file stem -> (command, what it measures, its peer in the same run, value)
SPECS = {
    "modal_vs_calculix": ("`modal_vs_calculix.py`", "free-free modes, 20, at `chassisfe "
                          "modal`'s mesh", "CalculiX B32R at its 1 % mesh", modal),
    "modal_vs_calculix_equal_accuracy": ("`modal_vs_calculix.py --equal-accuracy`", "the "
                                         "same, chassisfe at its coarsest 1 % mesh",
                                         "CalculiX B32R at its 1 % mesh", modal),
    "modal_vs_opensees": ("`modal_vs_opensees.py --ccx`", "free-free modes, 20, and the "
                          "Table 4.1 spider twist, 12 loads, at the CLI's mesh",
                          "OpenSeesPy ElasticTimoshenkoBeam on the same nodes", opensees),
    "build_speed_blas": ("`build_speed.py --blas`", "the model build's pieces; dense "
                         "Cholesky on 1 and 2 BLAS threads", "2 BLAS threads", build),
    "build_speed": ("`build_speed.py`", "the model build's pieces, cold (empty cache) and "
                    "cached", "the cold build", build),
    "build_speed_baseline": ("`build_speed.py --baseline OLD_SRC`", "the same, and cold and "
                             "cached builds of an older tree in fresh interpreters",
                             "the older tree OLD_SRC", build),
    "bump_speed_quick_first_cache": ("`bump_speed.py --quick --first --cache`", "multibody "
                                     "car build: no cache, miss, hit", "no cache", bump),
    "bump_speed": ("`bump_speed.py --repeat 2`", "the whole Table 6.2 bump at the CLI's "
                   "defaults", "exudyn's default module", bump),
    "bump_speed_baseline": ("`bump_speed.py --baseline SRC`", "the whole Table 6.2 bump at the "
                            "CLI's defaults, and the older tree SRC", "exudyn's default "
                            "module; the older tree SRC (named in the JSON's command)", bump),
    "bump_speed_quick": ("`bump_speed.py --quick`", "a 1.5 s ramp + hold bump", "exudyn's "
                         "default module", bump),
    "turn_speed_quick": ("`turn_speed.py --quick`", "turns on three tyres at the CLI's "
                         "defaults (20 deg)", "connector-tyre turn", turn),
    "turn_speed_quick_thesis_mu": ("`turn_speed.py --quick --thesis-mu`", "the same, rolling "
                                   "tyre at mu 4.5", "connector-tyre turn", turn),
    "turn_speed": ("`turn_speed.py`", "the whole turns at the CLI's defaults",
                   "connector-tyre turn", turn),
    "turn_speed_baseline": ("`turn_speed.py --baseline SRC`", "the whole turns at the CLI's "
                            "defaults, and the older tree SRC interleaved",
                            "connector-tyre turn; the older tree SRC (named in the JSON's "
                            "command)", turn),
    "critical_speed": ("`critical_speed.py`", "skidpad, braking, launch on the slip tyre at "
                       "the CLI's defaults", "the braking", critical),
    "critical_speed_baseline": ("`critical_speed.py --baseline SRC`", "the same, and the "
                                "older tree SRC interleaved",
                                "the older tree SRC (named in the JSON's command)",
                                critical),
    "loads_batch": ("`loads_batch.py`", "`chassisfe loads` Dask batch of 8 bumps (speed "
                    "swept, the CLI's mesh, 20 modes, 1 s ramp, 0.5 s hold), warm workers",
                    "1 worker, alternately", loads),
    "loads_batch_rerun": ("`loads_batch.py --json results/loads_batch_rerun.json`",
                          "the same, run again right after (the load falling)",
                          "1 worker, alternately", loads),
    "loads_batch_short": ("`loads_batch.py --short`", "the same, 8 short coarse bumps",
                          "1 worker", loads),
    "loads_batch_cold": ("`loads_batch.py --cold`", "the same, an empty reduction cache "
                         "each run (the shared reduction built once)", "1 worker", loads),
    "loads_batch_cold_nowarm": ("`loads_batch.py --cold --no-warm`", "the same, no warm-up "
                                "(every worker's first task builds the reduction)",
                                "1 worker", loads),
    "optimise_speed": ("`optimise_speed.py`", "sizing: evaluation, SLSQP, NSGA-II "
                       "generation", "1 worker", optimise),
    "optimise_speed_layups": ("`optimise_speed.py --layups`", "Semi-monocoque layups: "
                              "evaluation, SLSQP", "its tubes only", optimise),
    "cli_speed": ("`cli_speed.py`", "the README's commands end to end", "`chassisfe --help`",
                  cli),
    "study_speed": ("`study_speed.py --baseline SRC`", "`chassisfe study examples/fsae2012` "
                    "(5 variants), bytecode cached", "the baseline tree (e1591e8), "
                    "alternately", study),
}
def mbd(r):
    d, f = r["default_module"], r["fast_module"]
    pick = "FFRF, modified Newton, sparse"
    a = next(x for x in d if x["case"] == pick)
    b = next(x for x in f if x["case"] == pick)
    return (f"{pick}: {a['realtime']:.3f}x real time ({b['realtime']:.3f}x fast module); "
            f"rigid peer {d[0]['realtime']:.2f}x")


def footprint(rows):
    worst = {}
    for x in rows:
        worst[x["footprint"]] = max(worst.get(x["footprint"], 0.0), max(x["difference_xyz"]))
    return "largest difference " + ", ".join(f"{k} {v:.2f}" for k, v in worst.items())


def convergence(r):
    box = {(o, n): e for o, n, e in r["box"]}
    return (f"box torsion at 4 per member: 2-node {box.get((1, 4), float('nan')):+.3f} %, "
            f"3-node {box.get((2, 4), float('nan')):+.3f} %")


def rack(r):
    return (f"gap {r['gap_straight_n']:.1f} N + {r['gap_slope_n_m']:.0f} N m / R "
            f"({'coarse' if r['coarse'] else 'the CLI mesh'})")


def layup(r):
    best = max((x for x in r["rows"] if x.get("gain_hz") is not None),
               key=lambda x: x["gain_hz"], default=None)
    return "-" if best is None else f"largest gain {best['gain_hz']:+.1f} Hz ({best['design']})"


OTHERS = {
    "mbd_speed": ("`mbd_speed.py`", "FFRF box frame drop in exudyn", "rigid body", mbd),
    "mbd_speed_quick": ("`mbd_speed.py --quick`", "the same, 0.1 s", "rigid body", mbd),
    "marker_footprint": ("`marker_footprint.py`", "rigid markers' moment footprint (a study)",
                         "the FE nodal moment", footprint),
    "convergence": ("`convergence.py`", "2- vs 3-node beam convergence (docs/convergence.md)",
                    "closed forms, NAFEMS", convergence),
    "layup_frequency": ("`layup_frequency.py`", "torsion frequency by layups (a study)",
                        "the hand-made car", layup),
    "rack_steering_force": ("`rack_steering_force.py`", "skidpad rack force vs quasi-static "
                            "(a study)", "the quasi-static state", rack),
    "rack_steering_force_coarse": ("`rack_steering_force.py --coarse`", "the same, coarse "
                                   "mesh", "the quasi-static state", rack),
}


def conditions(d: dict) -> str:
    c = d["conditions"]
    a, b = c["load_average_before"], c.get("load_average_after")
    others = c.get("others_share")
    return (f"{c['date'][:16].replace('T', ' ')} UTC, load {a[0]:.1f} -> "
            f"{_f(b[0] if b else None, '.1f')}"
            + (f", others {others:.0%} of the cores" if others is not None else "")
            + f", {c['git_commit'][:7] if c.get('git_commit') else '?'}"
            + (f" + {len(c['src_uncommitted'])} uncommitted src files"
               if c.get("src_uncommitted") else ""))


def rows() -> list[dict]:
    out = []
    for stem, (cmd, what, peer, fmt) in SPECS.items():
        f = HERE / "results" / f"{stem}.json"
        if not f.exists():
            continue
        d = json.loads(f.read_text())
        out.append({"file": f"results/{stem}.json", "command": cmd, "what": what, "peer": peer,
                    "conditions": conditions(d), "value": fmt(d["results"])})
    known = set(SPECS) | set(OTHERS)
    for f in sorted((HERE / "results").glob("*.json")):     # another script's results
        if f.stem in known:
            continue
        d = json.loads(f.read_text())
        if not isinstance(d, dict) or "conditions" not in d:
            continue
        cmd = d.get("command", "").split("benchmarks/", 1)[-1]
        out.append({"file": f"results/{f.name}", "command": f"`{cmd}`",
                    "what": f"see `{d.get('benchmark', f.stem)}.py --help`", "peer": "-",
                    "conditions": conditions(d), "value": "see the JSON"})
    for stem, (cmd, what, peer, fmt) in OTHERS.items():
        f = HERE / "results" / f"{stem}.json"
        d = json.loads(f.read_text()) if f.exists() else None
        if d is None and stem.endswith(("_quick", "_coarse")):
            continue                            # a mode not run: its main row says so
        try:
            value = fmt(d["results"]) if d else "-"
        except (KeyError, TypeError, ValueError, StopIteration):
            value = "see the JSON"
        out.append({"file": f"results/{stem}.json" if d else "-", "command": cmd, "what": what,
                    "peer": peer, "conditions": conditions(d) if d else "not run since issue 28",
                    "value": value})
    return out


def table() -> str:
    lines = ["| command | what it measures | peer in the same run | conditions | last "
             "measured value | JSON |", "|---|---|---|---|---|---|"]
    for r in rows():
        lines.append(f"| {r['command']} | {r['what']} | {r['peer']} | {r['conditions']} | "
                     f"{r['value']} | {r['file']} |")
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> None:
    ap = argparse.ArgumentParser(prog="benchmarks/results_table.py", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--write", action="store_true",
                    help="replace the table between its markers in benchmarks/README.md")
    ap.add_argument("--json", metavar="OUT", type=Path, help="the rows as JSON")
    args = ap.parse_args(argv)
    text = table()
    if args.json:
        args.json.write_text(json.dumps(rows(), indent=1) + "\n")
    if args.write:
        readme = HERE / "README.md"
        s = readme.read_text()
        i, j = s.index(BEGIN) + len(BEGIN), s.index(END)
        readme.write_text(s[:i] + "\n" + text + "\n" + s[j:])
    print(text)


if __name__ == "__main__":
    main()
