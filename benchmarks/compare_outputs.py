"""Compare two output folders of a command number by number: every CSV, JSON and Markdown
file present in both (cells and values that parse as numbers within |a - b| <= atol +
rtol max(|a|, |b|), the rest exactly), optionally every NetCDF variable (its largest
difference against atol + rtol times its largest value); times (keys ``time_s``, ``wall_s``,
``cpu_s``, ``variants_s``, ``phases_s``) are skipped. Lists the files only one side has.

    python benchmarks/compare_outputs.py BEFORE AFTER [--rtol 1e-9] [--atol 0] [--netcdf]

Exit code 0 when everything compared agrees, 1 otherwise.
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import re
import sys
from pathlib import Path

TIME_KEYS = {"time_s", "wall_s", "cpu_s", "variants_s", "phases_s"}
NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


class Diff:
    def __init__(self, rtol: float, atol: float):
        self.rtol, self.atol = rtol, atol
        self.values = 0
        self.problems: list[str] = []
        self.worst = (0.0, "")

    def number(self, a: float, b: float, where: str) -> None:
        self.values += 1
        if a == b or (math.isnan(a) and math.isnan(b)):
            return
        err = abs(a - b) / max(abs(a), abs(b))
        if err > self.worst[0]:
            self.worst = (err, f"{where}: {a!r} vs {b!r}")
        if abs(a - b) > self.atol + self.rtol * max(abs(a), abs(b)):
            self.problems.append(f"{where}: {a!r} vs {b!r} (relative {err:.2e})")

    def text(self, a: str, b: str, where: str) -> None:
        """Strings: the numbers in them compared as numbers, the rest exactly."""
        na, nb = NUMBER.findall(a), NUMBER.findall(b)
        if NUMBER.sub("#", a) != NUMBER.sub("#", b) or len(na) != len(nb):
            self.problems.append(f"{where}: {a[:80]!r} vs {b[:80]!r}")
            return
        for x, y in zip(na, nb):
            self.number(float(x), float(y), where)

    def value(self, a, b, where: str) -> None:
        if isinstance(a, dict) and isinstance(b, dict):
            for k in sorted(set(a) | set(b)):
                if k in TIME_KEYS:
                    continue
                if k not in a or k not in b:
                    self.problems.append(f"{where}/{k}: only in {'after' if k in b else 'before'}")
                    continue
                self.value(a[k], b[k], f"{where}/{k}")
        elif isinstance(a, list) and isinstance(b, list):
            if len(a) != len(b):
                self.problems.append(f"{where}: {len(a)} vs {len(b)} items")
                return
            for i, (x, y) in enumerate(zip(a, b)):
                self.value(x, y, f"{where}[{i}]")
        elif isinstance(a, bool) or isinstance(b, bool) or a is None or b is None:
            if a != b:
                self.problems.append(f"{where}: {a!r} vs {b!r}")
        elif isinstance(a, (int, float)) and isinstance(b, (int, float)):
            self.number(float(a), float(b), where)
        elif isinstance(a, str) and isinstance(b, str):
            self.text(a, b, where)
        elif a != b:
            self.problems.append(f"{where}: {a!r} vs {b!r}")


def compare_csv(d: Diff, a: Path, b: Path, name: str) -> None:
    ra = list(csv.reader(a.open()))
    rb = list(csv.reader(b.open()))
    d.value(ra, rb, name)


def compare_netcdf(d: Diff, a: Path, b: Path, name: str) -> None:
    import numpy as np
    import xarray as xr

    with xr.open_dataset(a) as x, xr.open_dataset(b) as y:
        for v in sorted(set(x.variables) | set(y.variables)):
            if v not in x.variables or v not in y.variables:
                d.problems.append(f"{name}:{v}: only on one side")
                continue
            p, q = x[v].values, y[v].values
            if p.shape != q.shape:
                d.problems.append(f"{name}:{v}: shape {p.shape} vs {q.shape}")
            elif p.dtype.kind in "fc":
                scale = max(float(np.nanmax(np.abs(p))) if p.size else 0.0, 1e-300)
                diff = float(np.nanmax(np.abs(p - q))) if p.size else 0.0
                err = diff / scale
                d.values += p.size
                if err > d.worst[0]:
                    d.worst = (err, f"{name}:{v} (largest difference / largest value)")
                if diff > d.atol + d.rtol * scale:
                    d.problems.append(f"{name}:{v}: largest difference {err:.2e} of the "
                                      "largest value")
            elif not np.array_equal(p, q):
                d.problems.append(f"{name}:{v}: differs")


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("before", type=Path)
    ap.add_argument("after", type=Path)
    ap.add_argument("--rtol", type=float, default=1e-9)
    ap.add_argument("--atol", type=float, default=0.0)
    ap.add_argument("--netcdf", action="store_true", help="compare the .nc files too")
    args = ap.parse_args(argv)
    d = Diff(args.rtol, args.atol)
    files_a = {p.relative_to(args.before) for p in args.before.rglob("*") if p.is_file()}
    files_b = {p.relative_to(args.after) for p in args.after.rglob("*") if p.is_file()}
    kinds = {".csv", ".json", ".md"} | ({".nc"} if args.netcdf else set())
    counted = 0
    for rel in sorted(files_a & files_b):
        a, b, name = args.before / rel, args.after / rel, str(rel)
        if rel.suffix == ".csv":
            compare_csv(d, a, b, name)
        elif rel.suffix == ".json":
            d.value(json.loads(a.read_text()), json.loads(b.read_text()), name)
        elif rel.suffix == ".md":
            d.value(a.read_text().splitlines(), b.read_text().splitlines(), name)
        elif rel.suffix == ".nc" and args.netcdf:
            compare_netcdf(d, a, b, name)
        else:
            continue
        counted += 1
    only_a = sorted(str(p) for p in files_a - files_b)
    only_b = sorted(str(p) for p in files_b - files_a)
    print(f"{counted} files ({', '.join(sorted(kinds))}) compared, {d.values} numbers, "
          f"rtol {args.rtol:g}: {len(d.problems)} differences")
    print(f"largest relative difference {d.worst[0]:.2e} {d.worst[1]}")
    for p in d.problems[:40]:
        print("  " + p)
    by_suffix: dict[str, int] = {}
    for p in only_a:
        by_suffix[Path(p).suffix] = by_suffix.get(Path(p).suffix, 0) + 1
    if only_a:
        print(f"only in {args.before}: {len(only_a)} files "
              f"({', '.join(f'{n} {s}' for s, n in sorted(by_suffix.items()))})")
    if only_b:
        print(f"only in {args.after}: {', '.join(only_b)}")
    return 1 if d.problems or only_b else 0


if __name__ == "__main__":
    sys.exit(main())
