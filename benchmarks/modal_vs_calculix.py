"""Free-free modal analysis, chassisfe against CalculiX on the same frame, in one run.

chassisfe runs at ``chassisfe modal``'s defaults (3-node beams x 4 per member, the first 20
elastic modes); CalculiX at the mesh it needs for 1 % accuracy on those modes: the coarsest
of 4, 8, 16 B32R per member whose every frequency lies within 1 % of its own converged value
(Richardson extrapolation of 8 and 16 per member, since B32R converges as 1/N; at 32 per
member the short tubes of a chassis give B32R elements shorter than their diameter, which ccx
refuses). Each code's error against its own converged value is printed, so the accuracy is
stated beside the time. ccx expands each B32R beam into 3D brick elements internally: it
solves a much larger model than the beam mesh (the ratio measures that too).

Both are then timed at those meshes, alternating (chassisfe, ccx, chassisfe, ...; best of
``--repeat``), and the ratio is printed. ``--equal-accuracy`` gives chassisfe the coarsest
3-node mesh within 1 % of its own converged value instead (the setting of the figures before
issue 28: 3 per member on the example).

    python benchmarks/modal_vs_calculix.py [VEHICLE_FOLDER] [--modes 20] [--equal-accuracy]
        [--repeat 3] [--json OUT]   # default benchmarks/results/modal_vs_calculix.json
"""

from __future__ import annotations

import tempfile
import time
from pathlib import Path

import numpy as np
from conditions import Run, json_path, parser


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "modal_vs_calculix")
    ap.add_argument("vehicle", nargs="?", default="examples/fsae2012")
    ap.add_argument("--modes", type=int, default=20, help="elastic modes (default 20, the "
                    "CLI's)")
    ap.add_argument("--elements", type=int, default=4,
                    help="chassisfe's 3-node beams per member (default 4, the CLI's)")
    ap.add_argument("--equal-accuracy", action="store_true",
                    help="chassisfe at its coarsest mesh within 1 %% instead")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of each (best of)")
    args = ap.parse_args(argv)
    path = json_path(args, "modal_vs_calculix", "equal_accuracy" if args.equal_accuracy
                     else "")

    from chassisfe.analyses.modal.free_free import run_free_free
    from chassisfe.analyses.peer import ccx_free_free
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle

    run = Run("modal_vs_calculix")
    frame = load_vehicle(args.vehicle).frame
    n = args.modes
    with tempfile.TemporaryDirectory(prefix="bench-ccx-") as folder:
        tmp = Path(folder)
        ref_ours = run_free_free(frame, n, MeshOptions(order=2, elements_per_member=16)
                                 ).frequencies_hz
        candidates = (1, 2, 3, 4, 6, 8) if args.equal_accuracy else (args.elements,)
        for per_member in candidates:
            mesh = MeshOptions(order=2, elements_per_member=per_member)
            f = run_free_free(frame, n, mesh).frequencies_hz
            err_ours = float(np.max(np.abs(f / ref_ours - 1)))
            if err_ours < 0.01:
                break

        f8, _ = ccx_free_free(frame, n, tmp / "n8", 8)
        f16, _ = ccx_free_free(frame, n, tmp / "n16", 16)
        ref_ccx = 2 * f16 - f8  # Richardson, error ~ 1/N
        for ccx_n in (4, 8, 16):
            f_ccx, _ = ccx_free_free(frame, n, tmp / f"m{ccx_n}", ccx_n)
            err_ccx = float(np.max(np.abs(f_ccx / ref_ccx - 1)))
            if err_ccx < 0.01:
                break

        times_ours, times_ccx, study = [], [], None
        for k in range(args.repeat):                   # alternating: the same minute
            t0 = time.perf_counter()
            study = run_free_free(frame, n, mesh)
            times_ours.append(time.perf_counter() - t0)
            t0 = time.perf_counter()
            ccx_free_free(frame, n, tmp / f"t{k}", ccx_n)
            times_ccx.append(time.perf_counter() - t0)
    t_ours, t_ccx = min(times_ours), min(times_ccx)
    model = study.chassis.model
    print(f"frame: {args.vehicle} ({len(frame.names)} nodes, {len(frame.members)} members), "
          f"first {n} elastic free-free modes")
    print(f"chassisfe: 3-node beams x {mesh.elements_per_member}/member, {model.n_dof} DOF, "
          f"max error {err_ours * 100:.2f} % -> {t_ours:.3f} s (best of {args.repeat}, "
          "whole study)")
    print(f"CalculiX : B32R x {ccx_n}/member, max error {err_ccx * 100:.2f} % -> {t_ccx:.3f} s "
          f"(best of {args.repeat}, deck + ccx + parse)")
    print(f"ratio chassisfe / CalculiX: {t_ours / t_ccx:.3g} (wall time; < 1: chassisfe faster)")
    print(f"ratio CalculiX / chassisfe: {t_ccx / t_ours:.1f}x")
    diff = study.frequencies_hz / f_ccx - 1
    print(f"chassisfe vs CalculiX at those meshes: {diff.min() * 100:+.2f} % "
          f"to {diff.max() * 100:+.2f} %")
    run.write(path, {
        "vehicle": args.vehicle, "modes": n,
        "chassisfe": {"order": 2, "elements_per_member": mesh.elements_per_member,
                      "dof": int(model.n_dof), "max_error": err_ours, "times_s": times_ours,
                      "best_s": t_ours, "frequencies_hz": study.frequencies_hz.tolist()},
        "calculix": {"element": "B32R", "elements_per_member": ccx_n, "max_error": err_ccx,
                     "times_s": times_ccx, "best_s": t_ccx,
                     "frequencies_hz": f_ccx.tolist()},
        "ratio_ccx_over_chassisfe": t_ccx / t_ours,
        "frequency_difference": [float(diff.min()), float(diff.max())]})


if __name__ == "__main__":
    main()
