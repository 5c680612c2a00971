"""``chassisfe study examples/fsae2012`` (all 5 variants, the CLI's defaults) as a user runs it,
this tree against an older one (``--baseline SRC``: that tree's ``src``, e.g. a
``git worktree add /tmp/study-base e1591e8``) in the same run, alternately: the wall time and
the CPU time of the process, and its summary.json's ``wall_s`` / ``cpu_s`` by phase (and
``variants_s`` per variant, where the tree writes it).

Bytecode cached as on a user's machine: each tree's interpreter writes and reads a private
``PYTHONPYCACHEPREFIX`` (also where ``PYTHONDONTWRITEBYTECODE`` is set: without a cache every
run compiles dask, yaml, ... from source, 1.5-10 s of the study before), warmed by one
untimed run of each tree. Output folders go to a temporary folder, removed at the end.

    python benchmarks/study_speed.py [--baseline SRC] [--repeat 2] [--args "..."]
        [--json OUT]        # default: benchmarks/results/study_speed.json
"""

from __future__ import annotations

import json
import os
import resource
import shlex
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conditions import ROOT, Run, json_path, parser, source_tree

CLI = str(Path(sys.executable).with_name("chassisfe"))
EXAMPLE = "examples/fsae2012"


def _children_cpu() -> float:
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return c.ru_utime + c.ru_stime


def once(src: Path, out: Path, pycache: Path, extra: list[str]) -> dict:
    env = dict(os.environ, PYTHONPATH=str(src), PYTHONPYCACHEPREFIX=str(pycache))
    env.pop("PYTHONDONTWRITEBYTECODE", None)
    cmd = [CLI, "study", EXAMPLE, "--out", str(out), *extra]
    c0, t0 = _children_cpu(), time.perf_counter()
    done = subprocess.run(cmd, cwd=ROOT, env=env, capture_output=True, text=True)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - c0
    if done.returncode != 0:
        raise SystemExit(f"exit code {done.returncode}: {' '.join(cmd)}\n{done.stderr[-2000:]}")
    summary = json.loads((out / "summary.json").read_text())
    return {"wall_s": wall, "cpu_s": cpu, "summary_wall_s": summary.get("wall_s"),
            "summary_cpu_s": summary.get("cpu_s"), "variants_s": summary.get("variants_s"),
            "stdout_tail": done.stdout[-700:], "load_after": os.getloadavg()[0]}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "study_speed")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree, default=None,
                    help="an older tree's src folder, run alternately with this one")
    ap.add_argument("--repeat", type=int, default=2, help="timed runs of each (best of)")
    ap.add_argument("--args", default="", help="more options for study (both trees)")
    args = ap.parse_args(argv)
    extra = shlex.split(args.args)
    trees = {"this": ROOT / "src"}
    if args.baseline is not None:
        trees["baseline"] = Path(args.baseline)
    run = Run("study_speed")
    out: dict = {"command": f"chassisfe study {EXAMPLE} {' '.join(extra)}".strip(),
                 "trees": {k: str(v) for k, v in trees.items()}, "runs": {k: [] for k in trees}}
    with tempfile.TemporaryDirectory(prefix="bench-study-") as tmp:
        for name, src in trees.items():        # warm each tree's bytecode cache, not timed
            once(src, Path(tmp) / f"warm-{name}", Path(tmp) / f"pyc-{name}", extra + [
                "--variants", "base", "--modes", "4"])
        for k in range(args.repeat):
            for name, src in trees.items():
                r = once(src, Path(tmp) / f"{name}-{k}", Path(tmp) / f"pyc-{name}", extra)
                out["runs"][name].append(r)
                print(f"{name} run {k + 1}: {r['wall_s']:.1f} s wall, {r['cpu_s']:.1f} s CPU "
                      f"(load {r['load_after']:.1f})", flush=True)
    for name, rs in out["runs"].items():
        top = min(rs, key=lambda r: r["wall_s"])
        out[name] = {"best_wall_s": top["wall_s"], "cpu_s_of_best": top["cpu_s"],
                     "best_cpu_s": min(r["cpu_s"] for r in rs),
                     "median_wall_s": statistics.median(r["wall_s"] for r in rs),
                     "summary_wall_s": top["summary_wall_s"],
                     "summary_cpu_s": top["summary_cpu_s"]}
    if "baseline" in out:
        out["speedup_wall"] = out["baseline"]["best_wall_s"] / out["this"]["best_wall_s"]
        out["speedup_cpu"] = out["baseline"]["best_cpu_s"] / out["this"]["best_cpu_s"]
        print(f"study: {out['this']['best_wall_s']:.1f} s wall ({out['this']['best_cpu_s']:.1f} "
              f"s CPU) against {out['baseline']['best_wall_s']:.1f} s "
              f"({out['baseline']['best_cpu_s']:.1f} s CPU): {out['speedup_wall']:.2f}x wall, "
              f"{out['speedup_cpu']:.2f}x CPU", flush=True)
    run.write(json_path(args, "study_speed"), out)


if __name__ == "__main__":
    main()
