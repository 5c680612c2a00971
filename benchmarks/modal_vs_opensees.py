"""Free-free modes and the static twist, chassisfe against OpenSeesPy (a true beam peer) on
the same mesh, in one run.

chassisfe runs at the defaults of ``chassisfe modal`` and ``chassisfe twist`` (3-node beams x
4 per member, the first 20 elastic modes; loads 50:600:50 N), the twist on Riley's rigid
spiders (``--suspension spider``: the CLI's ``auto`` picks the suspension's connectors for
the example, which the peer does not model). OpenSees (analyses/opensees_peer.py) gets the
same nodes: each 3-node element becomes two ElasticTimoshenkoBeam elements (exact 2-node
shear-flexible stiffness, consistent mass with rotary inertia), the same sections, material,
local axes and supports; free-free modes from its ARPACK eigensolver (rigid-body modes
dropped), the twist as 12 steps of one linear analysis (K factorised once, penalty
constraints for the spiders).

Each code's modal error against its own converged value (x 16 per member) is printed.
OpenSees is also timed at ``--equal-accuracy``'s mesh: the coarsest 2-node mesh (1, 2, 3, 4,
6, 8 per member) whose every frequency lies as close to its converged value as chassisfe's
at the CLI mesh. The static twist is exact at the nodes in both element formulations (end-
loaded members), so its stiffness does not depend on the mesh. chassisfe's own 2-node element
(the same formulation as OpenSees's) is timed on that coarse mesh too. Times: best of ``--repeat``,
alternating; chassisfe's whole study (mesh, assembly, solve, post-processing) against
OpenSees's domain definition, solve and result read-out (the mesh it is given is chassisfe's,
not timed for it). ``--ccx`` also runs CalculiX once (B32R x 16, the 1 % mesh of
modal_vs_calculix.py) to read how many equations it solves after expanding the beams.

    python benchmarks/modal_vs_opensees.py [VEHICLE_FOLDER] [--modes 20] [--elements 4]
        [--repeat 3] [--ccx] [--json OUT]   # default benchmarks/results/modal_vs_opensees.json
"""

from __future__ import annotations

import re
import tempfile
import time
from pathlib import Path

import numpy as np
from conditions import Run, _version, json_path, parser


def _best(fn, repeat):
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t0)
    return out, times


def _ccx_equations(frame, folder: Path, per_member: int) -> dict:
    from chassisfe.io.calculix import run_frame

    sol = run_frame(folder, frame, job="modal", elements_per_member=per_member, modes=26)
    text = sol.run.log.read_text() if sol.run.log.exists() else sol.run.log_text
    eq = re.search(r"number of equations\s+(\d+)", text)
    nodes = re.search(r"nodes:\s+(\d+)", text)
    beam_nodes = len(re.findall(r"^\d+,", sol.run.inp.read_text().split("*ELEMENT")[0],
                                re.M))
    return {"elements_per_member": per_member, "beam_nodes": beam_nodes,
            "expanded_nodes_upper_bound": int(nodes.group(1)) if nodes else None,
            "equations": int(eq.group(1)) if eq else None, "seconds": sol.run.seconds}


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "modal_vs_opensees")
    ap.add_argument("vehicle", nargs="?", default="examples/fsae2012")
    ap.add_argument("--modes", type=int, default=20, help="elastic modes (default 20, the "
                    "CLI's)")
    ap.add_argument("--elements", type=int, default=4,
                    help="chassisfe's 3-node beams per member (default 4, the CLI's)")
    ap.add_argument("--repeat", type=int, default=3, help="timed runs of each (best of)")
    ap.add_argument("--ccx", action="store_true",
                    help="also run CalculiX once (B32R x 16) for the size of what it solves")
    args = ap.parse_args(argv)
    path = json_path(args, "modal_vs_opensees")

    from chassisfe.analyses.statics import twist
    from chassisfe.analyses.modal.free_free import run_free_free
    from chassisfe.analyses.opensees_peer import ops_free_free, ops_twist
    from chassisfe.assembly.chassis import build_chassis
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle

    run = Run("modal_vs_opensees")
    vehicle = load_vehicle(args.vehicle)
    frame = vehicle.frame
    n = args.modes
    mesh = MeshOptions(order=2, elements_per_member=args.elements)

    # accuracy: each against its own converged value
    ref_ours = run_free_free(frame, n, MeshOptions(order=2, elements_per_member=16)
                             ).frequencies_hz
    ref_ops = ops_free_free(frame, n, MeshOptions(order=1, elements_per_member=16)
                            ).frequencies_hz
    ours = run_free_free(frame, n, mesh)
    err_ours = float(np.max(np.abs(ours.frequencies_hz / ref_ours - 1)))
    same_model = build_chassis(frame, mesh).model
    peer = ops_free_free(frame, n, model=same_model)
    err_ops = float(np.max(np.abs(peer.frequencies_hz / ref_ops - 1)))
    coarse = None
    for per_member in (1, 2, 3, 4, 6, 8):
        m = MeshOptions(order=1, elements_per_member=per_member)
        f = ops_free_free(frame, n, m).frequencies_hz
        err = float(np.max(np.abs(f / ref_ops - 1)))
        if err <= err_ours:
            f1 = run_free_free(frame, n, m).frequencies_hz    # chassisfe on that mesh too
            coarse = {"elements_per_member": per_member, "max_error": err, "mesh": m,
                      "model": build_chassis(frame, m).model,
                      "ours_max_error": float(np.max(np.abs(f1 / ref_ours - 1)))}
            break

    # times, alternating
    t_ours, t_ops, t_ops_eq, t_ours_eq, t_tw, t_tw_ops = [], [], [], [], [], []
    tw = tw_ops = peer_eq = None
    for _ in range(args.repeat):
        _, t = _best(lambda: run_free_free(frame, n, mesh), 1)
        t_ours += t
        peer = ops_free_free(frame, n, model=same_model)
        t_ops.append(peer.timings["total_s"])
        if coarse:
            peer_eq = ops_free_free(frame, n, model=coarse["model"])
            t_ops_eq.append(peer_eq.timings["total_s"])
            _, t = _best(lambda: run_free_free(frame, n, coarse["mesh"]), 1)
            t_ours_eq += t
        tw, t = _best(lambda: twist.run(vehicle, twist.DEFAULT_LOADS, "spider", mesh), 1)
        t_tw += t
        tw_ops = ops_twist(vehicle, twist.DEFAULT_LOADS, mesh)
        t_tw_ops.append(tw_ops.timings["total_s"])
    ccx = None
    if args.ccx:
        with tempfile.TemporaryDirectory(prefix="bench-ccx-") as folder:
            ccx = _ccx_equations(frame, Path(folder), 16)

    diff = peer.frequencies_hz / ours.frequencies_hz - 1
    conv = ref_ops / ref_ours - 1
    stiff_diff = tw_ops.stiffness_nm_per_deg / tw.stiffness_nm_per_deg - 1
    b = {k: min(v) for k, v in (("ours", t_ours), ("ops", t_ops), ("tw", t_tw),
                                ("tw_ops", t_tw_ops))}
    dof = ours.chassis.model.n_dof
    print(f"frame: {args.vehicle} ({len(frame.names)} nodes, {len(frame.members)} members), "
          f"first {n} elastic free-free modes; twist {len(tw.loads_n)} loads on spiders")
    print(f"mesh: {same_model.n_nodes} nodes, {dof} DOF; chassisfe 3-node x "
          f"{args.elements}/member, OpenSees {peer.n_elements} ElasticTimoshenkoBeam")
    print("mode  chassisfe Hz  OpenSees Hz  diff %")
    for i, (a, c) in enumerate(zip(ours.frequencies_hz, peer.frequencies_hz)):
        print(f"{i + 1:4d}  {a:12.3f}  {c:11.3f}  {(c / a - 1) * 100:+.3f}")
    print(f"max error vs own converged (x16): chassisfe {err_ours * 100:.3f} %, OpenSees "
          f"{err_ops * 100:.3f} %; converged values differ {conv.min() * 100:+.3f} to "
          f"{conv.max() * 100:+.3f} %")
    print(f"modal : chassisfe {b['ours']:.3f} s, OpenSees {b['ops']:.3f} s -> OpenSees / "
          f"chassisfe {b['ops'] / b['ours']:.2f}x (best of {args.repeat})")
    if coarse:
        print(f"modal at equal accuracy: OpenSees 2-node x {coarse['elements_per_member']}/"
              f"member ({coarse['max_error'] * 100:.3f} %, {6 * coarse['model'].n_nodes} DOF) "
              f"{min(t_ops_eq):.3f} s -> {min(t_ops_eq) / b['ours']:.2f}x chassisfe's time at "
              "the CLI mesh")
        print(f"  chassisfe 2-node (the same element formulation) on that mesh "
              f"({coarse['ours_max_error'] * 100:.3f} %): {min(t_ours_eq):.3f} s -> OpenSees / "
              f"chassisfe {min(t_ops_eq) / min(t_ours_eq):.2f}x")
    print(f"twist : stiffness chassisfe {tw.stiffness_nm_per_deg:.3f}, OpenSees "
          f"{tw_ops.stiffness_nm_per_deg:.3f} N m/deg ({stiff_diff * 100:+.5f} %; spider "
          f"residual {tw_ops.spider_residual:.1e}); chassisfe {b['tw']:.3f} s, OpenSees "
          f"{b['tw_ops']:.3f} s -> {b['tw_ops'] / b['tw']:.2f}x")
    if ccx:
        print(f"CalculiX B32R x 16: {ccx['beam_nodes']} beam nodes expanded to "
              f"{ccx['equations']} equations (chassisfe {dof} DOF) in {ccx['seconds']:.1f} s")
    run.write(path, {
        "vehicle": args.vehicle, "modes": n, "loads_n": tw.loads_n.tolist(),
        "twist_support": "spider", "openseespy": _version("openseespy"),
        "mesh": {"order": 2, "elements_per_member": args.elements,
                 "nodes": int(same_model.n_nodes), "dof": int(dof)},
        "chassisfe": {"element": "3-node Timoshenko (reduced shear), consistent mass",
                      "max_error": err_ours, "modal_times_s": t_ours, "modal_best_s": b["ours"],
                      "frequencies_hz": ours.frequencies_hz.tolist(),
                      "twist_times_s": t_tw, "twist_best_s": b["tw"],
                      "twist_stiffness_nm_per_deg": tw.stiffness_nm_per_deg},
        "opensees": {"element": "ElasticTimoshenkoBeam -cMass, 2 per 3-node element",
                     "eigen": "-genBandArpack (ProfileSPD, RCM)", "twist_system": "UmfPack, "
                     "Penalty 1e14, Linear -factorOnce", "elements": peer.n_elements,
                     "max_error": err_ops, "modal_times_s": t_ops, "modal_best_s": b["ops"],
                     "frequencies_hz": peer.frequencies_hz.tolist(),
                     "twist_times_s": t_tw_ops, "twist_best_s": b["tw_ops"],
                     "twist_stiffness_nm_per_deg": tw_ops.stiffness_nm_per_deg,
                     "spider_residual": tw_ops.spider_residual},
        "opensees_equal_accuracy": None if not coarse else {
            "order": 1, "elements_per_member": coarse["elements_per_member"],
            "dof": 6 * int(coarse["model"].n_nodes), "max_error": coarse["max_error"],
            "modal_times_s": t_ops_eq, "modal_best_s": min(t_ops_eq),
            "frequencies_hz": peer_eq.frequencies_hz.tolist(),
            "chassisfe_max_error": coarse["ours_max_error"], "chassisfe_times_s": t_ours_eq,
            "chassisfe_best_s": min(t_ours_eq)},
        "frequency_difference": [float(diff.min()), float(diff.max())],
        "converged_difference": [float(conv.min()), float(conv.max())],
        "twist_stiffness_difference": stiff_diff,
        "ratio_opensees_over_chassisfe_modal": b["ops"] / b["ours"],
        "ratio_opensees_over_chassisfe_modal_equal_accuracy":
            None if not coarse else min(t_ops_eq) / b["ours"],
        "ratio_opensees_over_chassisfe_modal_same_2node_mesh":
            None if not coarse else min(t_ops_eq) / min(t_ours_eq),
        "ratio_opensees_over_chassisfe_twist": b["tw_ops"] / b["tw"],
        "calculix": ccx})


if __name__ == "__main__":
    main()
