"""Speed of the model build before any time step: the free-free FE modal study and the
multibody chassis reduction (rotation condensation, Craig-Bampton basis, vehicle moment and
coupling modes) on the example vehicle, with the pieces timed separately.

    python benchmarks/build_speed.py [--json out.json] [--no-cache] [--blas]

The multibody chassis is built as ``chassisfe bump`` builds it (``MBDOptions()``: the mode
rule of the bump's step, 3-node x 4 per member, driver and engine, the disk cache as a user
has it: on a hit the reduction pieces are not timed; ``--no-cache`` builds it without the
cache). ``--blas`` adds the reason for one BLAS thread (``fe/solvers.one_blas_thread``): a
dense Cholesky of 3687 unknowns on 1 and on 2 OpenBLAS threads, interleaved, best of 3 each,
under the run's load (on a shared 2-core machine the other core is busy). The JSON goes to
``benchmarks/results/build_speed[_no_cache][_blas].json`` unless ``--json`` says otherwise.

Printed: wall time per piece (the pieces are wrapped with timers, nothing else changes;
``vehicle_reduction`` includes the condensation and Craig-Bampton, ``cached_vehicle_reduction``
the cache's load or store too, ``build_vehicle_mbd`` all), the
first elastic frequencies of the FE study and of the vehicle's Craig-Bampton basis (to compare
runs of two versions of the code: same frequencies, less time).
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import numpy as np
from conditions import Run, json_path, parser

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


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


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "build_speed")
    ap.add_argument("--no-cache", action="store_true",
                    help="build the multibody chassis without the disk cache")
    ap.add_argument("--blas", action="store_true",
                    help="also a dense Cholesky on 1 and on 2 BLAS threads")
    args = ap.parse_args(argv)
    path = json_path(args, "build_speed", "no_cache" if args.no_cache else "",
                     "blas" if args.blas else "")
    run = Run("build_speed")
    sys.exudynFast = True
    from chassisfe.analyses.modal.free_free import run_free_free
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd import cache as cache_mod
    from chassisfe.mbd import flexible
    from chassisfe.mbd import vehicle as vehicle_mod
    from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd

    vehicle = load_vehicle(EXAMPLE)
    times: dict[str, float] = {}
    t0 = time.perf_counter()
    study = run_free_free(vehicle.frame, 20)
    times["fe_free_free_modes"] = time.perf_counter() - t0

    _timed(flexible, "condense_rotations", times)
    _timed(flexible, "craig_bampton_modes", times)
    _timed(cache_mod, "vehicle_reduction", times)             # where it is called now
    _timed(vehicle_mod, "cached_vehicle_reduction", times)    # with the cache's load/store
    t0 = time.perf_counter()
    vm = build_vehicle_mbd(vehicle, MBDOptions(cache=not args.no_cache))
    times["build_vehicle_mbd"] = time.perf_counter() - t0
    basis = vm.reduction.basis if vm.reduction is not None else None

    for k, v in times.items():
        print(f"{k:24s} {v:8.2f} s")
    f_fe = study.frequencies_hz[:6]
    print("FE free-free (Hz):", np.array2string(f_fe, precision=6))
    out = {"times_s": times, "fe_hz": study.frequencies_hz.tolist()}
    if basis is not None:
        print(f"vehicle basis: {basis.n_modes} columns, lowest (Hz):",
              np.array2string(basis.frequencies_hz[:6], precision=6))
        out["basis_hz"] = basis.frequencies_hz.tolist()
    out["cache"] = not args.no_cache
    out["reduction_built"] = "vehicle_reduction" in times      # False: a cache hit
    if args.blas:
        out["blas"] = blas_threads()
    run.write(path, out)


if __name__ == "__main__":
    main()
