"""The conditions of a benchmark run, and its JSON: the helper every script in benchmarks/
uses (not a benchmark itself; run alone it prints the conditions of this moment).

A run's JSON (``--json OUT``, default ``benchmarks/results/<name>.json``) holds

- ``benchmark``: the name, ``command``: the exact command line (``argv`` too), ``cwd``;
- ``conditions``: the date (UTC, start and end), the load average (1, 5, 15 min) before
  and after, the machine's CPU use over the run from /proc/stat (``machine_busy_share``,
  ``steal_share``; ``others_share``: the CPU time not ours, of all cores, over the wall
  time: what other jobs took), our own CPU time (this process and its children; not the
  workers of an embedded Dask cluster, forked by multiprocessing's fork server, whose CPU
  ``others_share`` then counts: read a Dask benchmark's task CPU instead), the CPU
  count and model, the Python, exudyn, numpy and scipy versions, the git commit and the
  files under src/ with uncommitted changes at the start (the code measured is the
  working tree, not only the commit);
- ``results``: what the benchmark measured.

    python benchmarks/conditions.py     # the conditions now, as JSON
"""

from __future__ import annotations

import argparse
import datetime as _dt
import importlib.metadata
import json
import os
import platform
import resource
import shlex
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results"


def parser(doc: str | None, name: str) -> argparse.ArgumentParser:
    """An argument parser whose ``--help`` prints the script's docstring, with ``--json OUT``
    (None: ``benchmarks/results/<name>.json``, see :func:`json_path`)."""
    p = argparse.ArgumentParser(prog=f"benchmarks/{name}.py", description=doc,
                                formatter_class=argparse.RawDescriptionHelpFormatter)
    p.add_argument("--json", metavar="OUT", type=Path, default=None,
                   help=f"write the results and the run's conditions to OUT (default: "
                        f"benchmarks/results/{name}[_MODE].json, MODE the options that "
                        "change what is measured)")
    return p


def source_tree(text: str) -> str:
    """``--baseline SRC``'s type: SRC resolved, refused unless it holds a chassisfe package (a
    missing folder on PYTHONPATH is skipped silently, and the run would time this tree
    against itself)."""
    path = Path(text).expanduser().resolve()
    if not (path / "chassisfe" / "__init__.py").is_file():
        raise argparse.ArgumentTypeError(f"{text}: no chassisfe package there (give a source "
                                         "tree's src folder, e.g. /tmp/old/src)")
    return str(path)


def checkout_tree(text: str) -> str:
    """A checkout's root (``TREE/src/chassisfe``), resolved; as :func:`source_tree`."""
    source_tree(str(Path(text) / "src"))
    return str(Path(text).expanduser().resolve())


def json_path(args: argparse.Namespace, name: str, *modes: str) -> Path:
    """``--json`` if given, else ``benchmarks/results/<name>[_<mode>...].json`` with the
    modes that are set (e.g. ``bump_speed_quick``)."""
    if args.json is not None:
        return args.json
    return RESULTS / ("_".join([name, *[m for m in modes if m]]) + ".json")


def _cpu_times() -> list[int]:
    """The machine's CPU jiffies (user nice system idle iowait irq softirq steal ...)."""
    try:
        with open("/proc/stat") as f:
            return [int(x) for x in f.readline().split()[1:]]
    except OSError:
        return []


def _own_cpu() -> float:
    s, c = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return s.ru_utime + s.ru_stime + c.ru_utime + c.ru_stime


def _version(package: str) -> str | None:
    try:
        return importlib.metadata.version(package)     # without importing it (exudyn's
    except importlib.metadata.PackageNotFoundError:    # module is chosen at first import)
        return None


def _git(*args: str) -> str:
    try:
        return subprocess.run(["git", "--no-optional-locks", "-C", str(ROOT), *args],
                              capture_output=True, text=True, timeout=30).stdout
    except (OSError, subprocess.SubprocessError):
        return ""


def _cpu_model() -> str | None:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return None


def command_line() -> str:
    exe = sys.executable
    try:
        rel = os.path.relpath(exe)
        exe = rel if not rel.startswith("..") else exe
    except ValueError:
        pass
    return shlex.join([exe, *sys.argv])


class Run:
    """The conditions at the start of a run; :meth:`write` adds those at the end and writes
    the JSON."""

    def __init__(self, name: str):
        self.name = name
        self.t0 = time.perf_counter()
        self.cpu0 = _own_cpu()
        self.stat0 = _cpu_times()
        self.start = _dt.datetime.now(_dt.timezone.utc)
        self.load_before = [round(x, 2) for x in os.getloadavg()]
        dirty = _git("status", "--porcelain", "--", "src")
        self.conditions = {
            "date": self.start.isoformat(timespec="seconds"),
            "load_average_before": self.load_before,
            "cpus": os.cpu_count(), "cpu_model": _cpu_model(),
            "python": platform.python_version(), "exudyn": _version("exudyn"),
            "numpy": _version("numpy"), "scipy": _version("scipy"),
            "git_commit": _git("rev-parse", "HEAD").strip() or None,
            "src_uncommitted": [line[3:] for line in dirty.splitlines() if line.strip()],
        }
        print(f"load average {self.load_before[0]:.2f} {self.load_before[1]:.2f} "
              f"{self.load_before[2]:.2f} (1, 5, 15 min; before)", flush=True)

    def finish(self) -> dict:
        """The conditions with the end of the run."""
        wall = time.perf_counter() - self.t0
        own = _own_cpu() - self.cpu0
        la = [round(x, 2) for x in os.getloadavg()]
        c = dict(self.conditions, date_end=_dt.datetime.now(_dt.timezone.utc).isoformat(
            timespec="seconds"), load_average_after=la, wall_s=round(wall, 2),
            own_cpu_s=round(own, 2))
        stat1 = _cpu_times()
        if self.stat0 and stat1:
            d = [b - a for a, b in zip(self.stat0, stat1)]
            total = sum(d[:8]) or 1
            hz = os.sysconf("SC_CLK_TCK")
            busy = total - d[3] - d[4]
            c["machine_busy_share"] = round(busy / total, 3)
            c["steal_share"] = round(d[7] / total, 3) if len(d) > 7 else None
            c["others_share"] = round(max(busy / hz - own, 0.0) / max(
                wall * (os.cpu_count() or 1), 1e-9), 3)
        print(f"load average {la[0]:.2f} {la[1]:.2f} {la[2]:.2f} (after); machine busy "
              f"{c.get('machine_busy_share', float('nan')):.0%}, others' share of the cores "
              f"{c.get('others_share', float('nan')):.0%} over {wall:.0f} s", flush=True)
        return c

    def write(self, path: Path, results) -> Path:
        out = {"benchmark": self.name, "command": command_line(), "argv": sys.argv,
               "cwd": os.getcwd(), "conditions": self.finish(), "results": results}
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        path.write_text(json.dumps(out, indent=1, default=str) + "\n")
        print(f"results in {path}")
        return path


def main() -> None:
    args = parser(__doc__, "conditions").parse_args()
    run = Run("conditions")
    if args.json is not None:
        run.write(args.json, None)
    else:
        print(json.dumps({"command": command_line(), "conditions": run.finish()}, indent=1))


if __name__ == "__main__":
    main()
