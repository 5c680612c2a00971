"""Speed of the model build before any time step: the free-free FE modal study and the
multibody chassis reduction (rotation condensation, Craig-Bampton basis, vehicle moment and
coupling modes) on the example vehicle, with the pieces timed separately.

    python benchmarks/build_speed.py [--json out.json] [--no-cache] [--blas] [--baseline SRC]

The multibody chassis is built as ``chassisfe bump`` builds it (``MBDOptions()``: the mode
rule of the bump's step, 3-node x 4 per member, driver and engine), twice, with a new, empty
cache folder (``CHASSISFE_CACHE_DIR``, ``mbd/cache.py``): cold (a miss: the reduction is
built and stored, its pieces timed) and cached (a hit: loaded). exudyn's modules are imported
before the clock starts (an import is not the build; it is in ``imports_s``). Printed also:
the cache file's size and how far the hit's basis, frequencies and reduced matrices are from
the miss's (they should be equal). ``--no-cache`` builds once without the cache. ``--blas``
adds the reason for one BLAS thread (``fe/blas.one_blas_thread``): a dense Cholesky of 3687
unknowns on 1 and on 2 OpenBLAS threads, interleaved, best of 3 each, under the run's load
(on a shared 2-core machine the other core is busy). ``--baseline SRC`` (an older source tree,
e.g. from ``git archive``) times the cold and cached builds of SRC and of this tree's src,
each in a fresh interpreter with its own empty cache folder, alternately, in the same run (the
peer). The JSON goes to
``benchmarks/results/build_speed[_no_cache][_blas].json`` unless ``--json`` says otherwise.

Printed: wall time per piece (the pieces are wrapped with timers, nothing else changes;
``vehicle_reduction`` includes the condensation and Craig-Bampton, ``cached_vehicle_reduction``
the cache's key, load or store too, ``build_vehicle_mbd`` all), the
first elastic frequencies of the FE study and of the vehicle's Craig-Bampton basis (to compare
runs of two versions of the code: same frequencies, less time).
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from conditions import Run, json_path, parser, source_tree

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"
SRC = Path(__file__).resolve().parents[1] / "src"

#: a cold and a cached build in a fresh interpreter (``--baseline``): sys.argv[1] the vehicle
CHILD = r"""
import json, os, sys, time
from pathlib import Path
sys.exudynFast = True
import exudyn, exudyn.FEM, exudyn.itemInterface, exudyn.rigidBodyUtilities
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd
vehicle = load_vehicle(sys.argv[1])
out = {}
for case in ("cold", "cached"):
    t0 = time.perf_counter()
    build_vehicle_mbd(vehicle, MBDOptions())
    out[case + "_s"] = time.perf_counter() - t0
out["cache_files_mb"] = [f.stat().st_size / 1e6 for f in
                         Path(os.environ["CHASSISFE_CACHE_DIR"]).glob("reduction-*.npz")]
print("RESULT " + json.dumps(out))
"""


def child_builds(src: Path) -> dict:
    """Cold and cached build of the tree ``src`` in a fresh interpreter, new cache folder."""
    with tempfile.TemporaryDirectory(prefix="build_speed_child.") as folder:
        env = {**os.environ, "PYTHONPATH": str(src), "CHASSISFE_CACHE_DIR": folder}
        env.pop("CHASSISFE_CACHE", None)
        done = subprocess.run([sys.executable, "-c", CHILD, str(EXAMPLE)], env=env,
                              capture_output=True, text=True, check=True)
    line = next(x for x in done.stdout.splitlines() if x.startswith("RESULT "))
    return {"src": str(src), **json.loads(line[len("RESULT "):])}


def _timed(module, name: str, times: dict) -> None:
    """Replace ``module.name`` by a wrapper that adds its wall time to ``times[name]``."""
    fn = getattr(module, name)

    def wrapper(*args, **kwargs):
        t0 = time.perf_counter()
        try:
            return fn(*args, **kwargs)
        finally:
            times[name] = times.get(name, 0.0) + time.perf_counter() - t0
    setattr(module, name, wrapper)


def blas_threads(n: int = 3687, repeat: int = 3) -> dict:
    """A dense Cholesky of ``n`` unknowns on 1 and on 2 BLAS threads, interleaved; best of
    ``repeat`` each."""
    import scipy.linalg as sla
    from threadpoolctl import threadpool_limits

    rng = np.random.default_rng(0)
    a = rng.standard_normal((n, n))
    a = a @ a.T + n * np.eye(n)
    times: dict[int, list[float]] = {1: [], 2: []}
    for _ in range(repeat):
        for threads in (1, 2):
            with threadpool_limits(threads, "blas"):
                t0 = time.perf_counter()
                sla.cho_factor(a, check_finite=False)
                times[threads].append(time.perf_counter() - t0)
    out = {"n": n, "one_thread_s": times[1], "two_threads_s": times[2],
           "two_over_one": min(times[2]) / min(times[1])}
    print(f"dense Cholesky n = {n}: 1 BLAS thread {min(times[1]):.3f} s, 2 threads "
          f"{min(times[2]):.3f} s (best of {repeat}; 2 / 1 = {out['two_over_one']:.2f})")
    return out


def _hit_vs_miss(miss, hit) -> dict:
    """Largest differences of the hit's reduction from the miss's (relative to the largest
    entry): basis, frequencies, reduced stiffness and mass."""
    def rel(x, y):
        return float(np.abs(x - y).max() / max(np.abs(y).max(), 1e-300))
    a, b = miss.basis.matrix, hit.basis.matrix
    M = miss.condensed.M
    return {"basis": rel(b, a), "frequencies": rel(hit.basis.frequencies_hz,
                                                   miss.basis.frequencies_hz),
            "reduced_stiffness": rel(hit.reduced_stiffness(), miss.reduced_stiffness()),
            "reduced_mass": rel(b.T @ (M @ b), a.T @ (M @ a))}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "build_speed")
    ap.add_argument("--no-cache", action="store_true",
                    help="build the multibody chassis once, without the disk cache")
    ap.add_argument("--blas", action="store_true",
                    help="also a dense Cholesky on 1 and on 2 BLAS threads")
    ap.add_argument("--baseline", metavar="SRC", type=source_tree, default=None,
                    help="also the cold and cached builds of the source tree SRC and of this "
                         "one, each in a fresh interpreter, alternately (the peer)")
    args = ap.parse_args(argv)
    path = json_path(args, "build_speed", "no_cache" if args.no_cache else "",
                     "blas" if args.blas else "", "baseline" if args.baseline else "")
    run = Run("build_speed")
    sys.exudynFast = True
    t0 = time.perf_counter()
    import exudyn  # noqa: F401  (imported before the clock: an import is not the build)
    import exudyn.FEM  # noqa: F401
    import exudyn.itemInterface  # noqa: F401
    import exudyn.rigidBodyUtilities  # noqa: F401

    from chassisfe.analyses.modal.free_free import run_free_free
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd import cache as cache_mod
    from chassisfe.mbd import flexible
    from chassisfe.mbd import vehicle as vehicle_mod
    from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd
    imports = time.perf_counter() - t0

    vehicle = load_vehicle(EXAMPLE)
    times: dict[str, float] = {}
    t0 = time.perf_counter()
    study = run_free_free(vehicle.frame, 20)
    times["fe_free_free_modes"] = time.perf_counter() - t0

    _timed(flexible, "condense_rotations", times)
    _timed(flexible, "craig_bampton_modes", times)
    _timed(cache_mod, "vehicle_reduction", times)             # where it is called now
    _timed(vehicle_mod, "cached_vehicle_reduction", times)    # with the cache's load/store
    out: dict = {"imports_s": imports, "cache": not args.no_cache}
    with tempfile.TemporaryDirectory(prefix="build_speed_cache.") as folder:
        os.environ[cache_mod.ENV_DIR] = folder
        os.environ.pop(cache_mod.ENV_SWITCH, None)
        t0 = time.perf_counter()
        vm = build_vehicle_mbd(vehicle, MBDOptions(cache=not args.no_cache))
        times["build_vehicle_mbd"] = time.perf_counter() - t0
        if not args.no_cache:
            hit_times: dict[str, float] = {}
            vehicle_mod.cached_vehicle_reduction = cache_mod.cached_vehicle_reduction
            _timed(vehicle_mod, "cached_vehicle_reduction", hit_times)
            t0 = time.perf_counter()
            vm_hit = build_vehicle_mbd(vehicle, MBDOptions())
            hit_times["build_vehicle_mbd"] = time.perf_counter() - t0
            out["cached_times_s"] = hit_times
            files = sorted(Path(folder).glob("reduction-*.npz"))
            out["cache_files_mb"] = [f.stat().st_size / 1e6 for f in files]
            out["hit_vs_miss"] = _hit_vs_miss(vm.reduction, vm_hit.reduction)
    basis = vm.reduction.basis if vm.reduction is not None else None

    print(f"{'imports (not timed)':24s} {imports:8.2f} s")
    for k, v in times.items():
        print(f"{k:24s} {v:8.2f} s")
    if "cached_times_s" in out:
        for k, v in out["cached_times_s"].items():
            print(f"{k + ' (hit)':24s} {v:8.2f} s")
        print(f"cache file(s): {', '.join(f'{m:.2f} MB' for m in out['cache_files_mb'])}; "
              "hit vs miss (largest relative difference): "
              + ", ".join(f"{k} {v:.1e}" for k, v in out["hit_vs_miss"].items()))
    f_fe = study.frequencies_hz[:6]
    print("FE free-free (Hz):", np.array2string(f_fe, precision=6))
    out.update({"times_s": times, "fe_hz": study.frequencies_hz.tolist()})
    if basis is not None:
        print(f"vehicle basis: {basis.n_modes} columns, lowest (Hz):",
              np.array2string(basis.frequencies_hz[:6], precision=6))
        out["basis_hz"] = basis.frequencies_hz.tolist()
    out["reduction_built"] = "vehicle_reduction" in times      # False: a cache hit
    if args.blas:
        out["blas"] = blas_threads()
    if args.baseline:
        out["baseline"] = child_builds(Path(args.baseline))
        out["current"] = child_builds(SRC)
        for k in ("baseline", "current"):
            r = out[k]
            print(f"{k:9s} cold {r['cold_s']:.2f} s, cached {r['cached_s']:.2f} s, cache "
                  f"{sum(r['cache_files_mb']):.1f} MB  ({r['src']})")
    run.write(path, out)


if __name__ == "__main__":
    main()
