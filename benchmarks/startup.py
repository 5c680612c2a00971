"""Start-up of the command line (issue 26 item 6, issue 28 item 1; goal < 0.5 s of CPU): the
CPU and wall time of

- ``chassisfe --help``,
- ``chassisfe laminate --help``,
- ``python -c "import chassisfe.cli"``,

each the median of ``--repeat`` runs (default 5) in fresh subprocesses, after one untimed run
of each that writes the bytecode cache, as a user's first run does (to a private
``PYTHONPYCACHEPREFIX``, also where ``PYTHONDONTWRITEBYTECODE`` is set; otherwise every
module of the package would be compiled on every start). CPU is the child's user + system
time (``os.wait4``), wall its elapsed time; on a machine shared with other jobs the wall
time is an upper bound, the CPU time is what a start costs on a core of its own (read the
load average beside them).
``--real`` adds ``chassisfe laminate LAYUP --json`` end to end (start-up and its own work);
``--every-command`` adds each command's ``--help`` (every command starts in the same
modules, commands/_common.py); ``--baseline SRC`` runs every case also on the package in
``SRC`` (an older source tree, e.g. ``git archive COMMIT src | tar -x -C /tmp/old``, then
``--baseline /tmp/old/src``), interleaved with the working tree's runs, so before and after
are measured in the same minutes.

    python benchmarks/startup.py [--repeat 5] [--real] [--every-command] [--baseline SRC]
                                 [--json OUT]

The JSON goes to ``benchmarks/results/startup[_baseline].json`` unless ``--json`` says
otherwise.
"""

from __future__ import annotations

import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from conditions import ROOT, Run, json_path, parser, source_tree

GOAL_CPU_S = 0.5
LAYUP = "[45/-45/0/90/c12.7]_S"


def _chassisfe() -> list[str]:
    """The console script of this interpreter's environment (what a user types), else
    ``python -m chassisfe``."""
    script = Path(sys.executable).with_name("chassisfe")
    return [str(script)] if script.exists() else [sys.executable, "-m", "chassisfe"]


def cases(real: bool, every_command: bool) -> dict[str, list[str]]:
    cli = _chassisfe()
    out = {"chassisfe --help": [*cli, "--help"],
           "chassisfe laminate --help": [*cli, "laminate", "--help"],
           'python -c "import chassisfe.cli"': [sys.executable, "-c", "import chassisfe.cli"]}
    if real:
        out[f"chassisfe laminate '{LAYUP}' --json"] = [*cli, "laminate", LAYUP, "--json"]
    if every_command:
        for name in _command_names():
            out.setdefault(f"chassisfe {name} --help", [*cli, name, "--help"])
    return out


def _command_names() -> list[str]:
    code = ("import typer; from chassisfe.cli import app; "
            "print(' '.join(sorted(typer.main.get_command(app).commands)))")
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True, cwd=ROOT).stdout.split()


def once(argv: list[str], src: str | None = None, pycache: str | None = None
         ) -> tuple[float, float]:
    """(CPU s, wall s) of one run of ``argv`` in a fresh process; ``src``: the package's
    source tree to import instead of the installed one (PYTHONPATH); ``pycache``: the
    bytecode cache's folder (written and read)."""
    env = dict(os.environ)
    if pycache is not None:
        env.pop("PYTHONDONTWRITEBYTECODE", None)
        env["PYTHONPYCACHEPREFIX"] = pycache
    if src is not None:
        env["PYTHONPATH"] = os.pathsep.join([src, *filter(None, [env.get("PYTHONPATH")])])
    with tempfile.TemporaryFile() as err:
        t0 = time.perf_counter()
        proc = subprocess.Popen(argv, stdout=subprocess.DEVNULL, stderr=err, cwd=ROOT, env=env)
        _, status, usage = os.wait4(proc.pid, 0)
        wall = time.perf_counter() - t0
        proc.returncode = os.waitstatus_to_exitcode(status)
        if proc.returncode != 0:
            err.seek(0)
            raise SystemExit(f"{' '.join(argv)}: exit code {proc.returncode}\n"
                             f"{err.read().decode(errors='replace')[-2000:]}")
    return usage.ru_utime + usage.ru_stime, wall


def _summary(runs: list[tuple[float, float]]) -> dict:
    cpu, wall = [r[0] for r in runs], [r[1] for r in runs]
    return {"cpu_s": {"median": round(statistics.median(cpu), 3), "min": round(min(cpu), 3),
                      "max": round(max(cpu), 3)},
            "wall_s": {"median": round(statistics.median(wall), 3), "min": round(min(wall), 3),
                       "max": round(max(wall), 3)},
            "runs": [{"cpu_s": round(c, 3), "wall_s": round(w, 3)} for c, w in runs]}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "startup")
    ap.add_argument("--repeat", type=int, default=5, help="timed runs of each case (default 5; "
                    "the median is reported)")
    ap.add_argument("--real", action="store_true",
                    help=f"also chassisfe laminate '{LAYUP}' --json end to end")
    ap.add_argument("--every-command", action="store_true",
                    help="also each command's --help")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree,
                    help="also every case on the package in SRC (an older source tree), "
                         "interleaved")
    args = ap.parse_args(argv)
    if args.repeat < 1:
        ap.error("--repeat must be >= 1")
    path = json_path(args, "startup", "baseline" if args.baseline else "")
    baseline = str(Path(args.baseline).resolve()) if args.baseline else None
    todo = cases(args.real, args.every_command)
    run = Run("startup")
    sides = {"new": None, **({"baseline": baseline} if baseline else {})}
    with tempfile.TemporaryDirectory(prefix="startup-pycache-") as cache:
        results = _measure(todo, sides, args.repeat, baseline, cache)
    over = [k for k, v in results.items() if not v["meets_goal"]]
    print(f"median of {args.repeat} runs each; "
          + (f"over {GOAL_CPU_S} s CPU: {', '.join(over)}" if over
             else f"all under {GOAL_CPU_S} s CPU"))
    run.write(path, {"repeat": args.repeat, "goal_cpu_s": GOAL_CPU_S, "baseline": baseline,
                     "interpreter": sys.executable, "bytecode": "cached (private "
                     "PYTHONPYCACHEPREFIX, written by an untimed first run)",
                     "cases": results})


def _measure(todo: dict, sides: dict, repeat: int, baseline: str | None, cache: str) -> dict:
    for argv_ in todo.values():                     # untimed: writes the bytecode caches
        for side, src in sides.items():
            once(argv_, src, os.path.join(cache, side))
    results: dict[str, dict] = {}
    for label, argv_ in todo.items():
        runs: dict[str, list] = {side: [] for side in sides}
        for _ in range(repeat):                     # new and old alternately, same minutes
            for side, src in sides.items():
                runs[side].append(once(argv_, src, os.path.join(cache, side)))
        row = {"command": argv_, **{side: _summary(r) for side, r in runs.items()}}
        row["goal_cpu_s"] = GOAL_CPU_S
        row["meets_goal"] = row["new"]["cpu_s"]["median"] < GOAL_CPU_S
        results[label] = row
        line = (f"{label:58s} CPU {row['new']['cpu_s']['median']:.2f} s, wall "
                f"{row['new']['wall_s']['median']:.2f} s")
        if baseline:
            old = row["baseline"]
            line += (f"   (baseline: CPU {old['cpu_s']['median']:.2f} s, wall "
                     f"{old['wall_s']['median']:.2f} s)")
        print(line + ("" if row["meets_goal"] else f"   over the goal of {GOAL_CPU_S} s CPU"),
              flush=True)
    return results


if __name__ == "__main__":
    main()
