"""The README's commands end to end, as a user runs them (``.venv/bin/chassisfe`` at its
defaults, each in its own process): wall time, the CPU time of the process and its children,
and what the command says about its own time.

- start-up: ``python -c "import chassisfe"`` and ``chassisfe --help`` (best and median of
  ``--startup N`` runs; goal < 0.5 s, issue 28 item 1);
- ``chassisfe study examples/fsae2012 --out DIR``: the whole command, and its summary.json's
  ``wall_s`` and ``cpu_s`` by phase (load, variants, writing, report);
- ``chassisfe report DIR`` on that folder: the study page's build time and size;
- ``chassisfe bump examples/fsae2012 --out DIR`` (the whole Table 6.2 bump; ``--no-bump``
  leaves it out) and ``chassisfe report DIR`` on it: the playback page's time and size;
- the README's bundled correlate example (``chassisfe correlate examples/fsae2012 --log
  .../twist_rig_synthetic.csv --map .../twist_rig_channels.yaml --fit
  tube_stiffness:FRONT_FLOOR``; ``--no-correlate`` leaves it out).

The peer of each command in the same run is ``chassisfe --help``: the start-up every command
pays before its own work. Output folders go to a temporary folder, removed at the end.

    python benchmarks/cli_speed.py [--repeat 1] [--startup 5] [--no-bump] [--no-correlate]
        [--json OUT]        # default: benchmarks/results/cli_speed.json
"""

from __future__ import annotations

import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conditions import ROOT, Run, json_path, parser

EXAMPLE = ROOT / "examples" / "fsae2012"
CLI = str(Path(sys.executable).with_name("chassisfe"))


def _children_cpu() -> float:
    c = resource.getrusage(resource.RUSAGE_CHILDREN)
    return c.ru_utime + c.ru_stime


def timed(cmd: list[str]) -> dict:
    """Run ``cmd`` (from the repository's root); its wall and CPU time and exit code."""
    # bytecode cached as on a user's machine: without it every run compiles dask, yaml, ...
    # anew (1.5-10 s of the study when PYTHONDONTWRITEBYTECODE was set around the benchmark)
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    c0, t0 = _children_cpu(), time.perf_counter()
    out = subprocess.run(cmd, cwd=ROOT, capture_output=True, text=True, env=env)
    wall, cpu = time.perf_counter() - t0, _children_cpu() - c0
    if out.returncode != 0:
        print(f"  exit code {out.returncode}: {' '.join(cmd)}\n{out.stderr[-1500:]}",
              flush=True)
    return {"command": cmd, "wall_s": wall, "cpu_s": cpu, "exit_code": out.returncode,
            "stdout_tail": out.stdout[-600:]}


def best(cmd: list[str], repeat: int) -> dict:
    runs = [timed(cmd) for _ in range(repeat)]
    walls = [r["wall_s"] for r in runs]
    top = min(runs, key=lambda r: r["wall_s"])
    return {**top, "walls_s": walls, "median_s": statistics.median(walls)}


def _summary(folder: Path) -> dict:
    try:
        return json.loads((folder / "summary.json").read_text())
    except (OSError, ValueError):
        return {}


def _page(folder: Path) -> float | None:
    page = folder / "report.html"
    return page.stat().st_size / 1e6 if page.exists() else None


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "cli_speed")
    ap.add_argument("--repeat", type=int, default=1,
                    help="runs of study and report (best of; default 1)")
    ap.add_argument("--startup", type=int, default=5,
                    help="runs of the start-up commands (default 5)")
    ap.add_argument("--no-bump", action="store_true", help="leave the bump out")
    ap.add_argument("--no-correlate", action="store_true",
                    help="leave the correlate example out")
    args = ap.parse_args(argv)
    path = json_path(args, "cli_speed")
    run = Run("cli_speed")
    out: dict = {}
    py = sys.executable
    out["import"] = best([py, "-c", "import chassisfe"], args.startup)
    out["help"] = best([CLI, "--help"], args.startup)
    print(f"import chassisfe {out['import']['wall_s']:.2f} s (median "
          f"{out['import']['median_s']:.2f}); chassisfe --help {out['help']['wall_s']:.2f} s "
          f"(median {out['help']['median_s']:.2f})", flush=True)
    with tempfile.TemporaryDirectory(prefix="bench-cli-") as tmp:
        study = Path(tmp) / "study"
        out["study"] = best([CLI, "study", str(EXAMPLE.relative_to(ROOT)), "--out",
                             str(study)], args.repeat)
        s = _summary(study)
        out["study"]["summary_wall_s"] = s.get("wall_s")
        out["study"]["summary_cpu_s"] = s.get("cpu_s")
        print(f"chassisfe study: {out['study']['wall_s']:.1f} s wall, "
              f"{out['study']['cpu_s']:.1f} s CPU; summary wall_s {s.get('wall_s')}",
              flush=True)
        out["study_report"] = best([CLI, "report", str(study)], args.repeat)
        out["study_report"]["page_mb"] = _page(study)
        print(f"chassisfe report (study): {out['study_report']['wall_s']:.2f} s, "
              f"page {out['study_report']['page_mb']} MB", flush=True)
        if not args.no_bump:
            bump = Path(tmp) / "bump"
            out["bump"] = timed([CLI, "bump", str(EXAMPLE.relative_to(ROOT)), "--out",
                                 str(bump)])
            s = _summary(bump)
            out["bump"]["summary_wall_s"] = s.get("wall_s")
            out["bump"]["simulated_s"] = s.get("simulated_s")
            print(f"chassisfe bump: {out['bump']['wall_s']:.1f} s wall; summary wall_s "
                  f"{s.get('wall_s')}", flush=True)
            out["bump_report"] = best([CLI, "report", str(bump)], args.repeat)
            out["bump_report"]["page_mb"] = _page(bump)
            print(f"chassisfe report (bump): {out['bump_report']['wall_s']:.2f} s, page "
                  f"{out['bump_report']['page_mb']} MB", flush=True)
        if not args.no_correlate:
            logs = EXAMPLE.relative_to(ROOT) / "logs"
            out["correlate"] = timed([CLI, "correlate", str(EXAMPLE.relative_to(ROOT)),
                                      "--log", str(logs / "twist_rig_synthetic.csv"),
                                      "--map", str(logs / "twist_rig_channels.yaml"),
                                      "--fit", "tube_stiffness:FRONT_FLOOR", "--out",
                                      str(Path(tmp) / "correlate")])
            print(f"chassisfe correlate (bundled twist-rig example): "
                  f"{out['correlate']['wall_s']:.1f} s wall, {out['correlate']['cpu_s']:.1f} s "
                  "CPU", flush=True)
    startup = out["help"]["wall_s"]
    for k, v in out.items():
        if k not in ("import", "help") and isinstance(v, dict):
            v["help_share"] = startup / v["wall_s"] if v["wall_s"] else None
    print(f"cpus {os.cpu_count()}")
    run.write(path, out)


if __name__ == "__main__":
    main()
