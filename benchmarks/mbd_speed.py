"""Speed of the flexible (FFRF, Craig-Bampton) chassis in exudyn: a gravity drop on springs.

The test box frame (90 nodes, 2-node beams, 4 elements per member) with Craig-Bampton modes for
its 4 bottom corners sits on grounded x/y/z spring-dampers at those corners and falls under
gravity for 0.5 s at a fixed step h = 1e-4 (generalized-alpha). Printed: steps/s, real-time
factor (simulated / wall time) and the ratio to a rigid-body peer (same mass, same springs,
same solver) run in the same process. Variants: full vs modified Newton, sparse vs dense linear
solver, more spring markers on the FFRF body, and the ``exudynCPPfast`` module (no range
checks), which has to be chosen before exudyn is imported, so it runs in a child process with
``EXUDYN_MODULE=fast``.

    python benchmarks/mbd_speed.py              # all variants
    python benchmarks/mbd_speed.py --quick      # 0.1 s instead of 0.5 s
    python benchmarks/mbd_speed.py --repeat 1   # one run per case instead of best of 3
    python benchmarks/mbd_speed.py --json OUT   # default: benchmarks/results/mbd_speed[_quick].json

Not tried: ``ss.parallel.numberOfThreads = 2`` stalled on this machine.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
from conditions import Run, json_path, parser

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

CORNERS = ["S00", "S01", "S20", "S21"]
MORE = CORNERS + ["S02", "S03", "S22", "S23", "S10", "S11", "S12", "S13"]   # 12 markers
K_XYZ, C_XYZ = [1e4, 1e4, 2e4], [150.0, 150.0, 250.0]
H = 1e-4
N_FIXED = 14          # 12 constraint + 14 fixed-interface + 6 inertia - 6 rigid = 26 modes


def _build(flexible: bool, spring_nodes, reduction):
    import exudyn as exu
    import exudyn.itemInterface as eii

    from chassisfe.mbd import GRAVITY_SAE, add_flexible_chassis

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    cm = reduction.condensed
    if flexible:
        body = add_flexible_chassis(mbs, reduction, gravity=GRAVITY_SAE, stiffness_damping=1e-3)
        markers = [body.position_marker(n) for n in spring_nodes]
    else:   # rigid peer: same mass, centre of mass and inertia as the lumped frame
        m = cm.M.diagonal().reshape(-1, 3)[:, 0]
        com = (m[:, None] * cm.xyz).sum(axis=0) / m.sum()
        r = cm.xyz - com
        J = np.einsum("n,nij->ij", m, (r * r).sum(1)[:, None, None] * np.eye(3)
                      - np.einsum("ni,nj->nij", r, r))
        from exudyn.rigidBodyUtilities import RigidBodyInertia

        rb = mbs.CreateRigidBody(referencePosition=list(com), gravity=list(GRAVITY_SAE),
                                 inertia=RigidBodyInertia(mass=float(m.sum()), inertiaTensor=J))
        markers = [mbs.AddMarker(eii.MarkerBodyPosition(
            bodyNumber=rb, localPosition=list(cm.xyz[cm.labels.index(n)] - com)))
            for n in spring_nodes]
    ground = mbs.AddObject(eii.ObjectGround())
    for name, marker in zip(spring_nodes, markers):
        mg = mbs.AddMarker(eii.MarkerBodyPosition(
            bodyNumber=ground, localPosition=list(cm.xyz[cm.labels.index(name)])))
        mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[mg, marker], stiffness=K_XYZ, damping=C_XYZ))
    mbs.Assemble()
    return mbs, markers[0]


def _run(mbs, end_time: float, modified_newton: bool, dense: bool) -> float:
    import exudyn as exu

    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = end_time
    ss.timeIntegration.numberOfSteps = int(round(end_time / H))
    ss.timeIntegration.adaptiveStep = False
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.generalizedAlpha.spectralRadius = 0.8
    ss.timeIntegration.newton.useModifiedNewton = modified_newton
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 1e3
    ss.linearSolver.solverType = (exu.LinearSolverType.EigenDense if dense
                                  else exu.LinearSolverType.EigenSparse)
    start = time.perf_counter()
    mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    return time.perf_counter() - start


def measure(end_time: float, repeat: int = 3) -> list[dict]:
    """Best of ``repeat`` runs per case (the machine is shared; the minimum is the least
    disturbed measurement)."""
    import exudyn as exu
    from frames import box_frame

    from chassisfe.fe.mesh import MeshOptions, frame_model
    from chassisfe.mbd import reduce_chassis

    model = frame_model(box_frame(), MeshOptions(order=1, elements_per_member=4))
    reduce_chassis(model, [[n] for n in CORNERS], n_modes=N_FIXED)   # warm-up (LAPACK imports)
    reductions, seconds = {}, {}
    for n_fixed in (N_FIXED, 4, 24, 44):
        t0 = time.perf_counter()
        reductions[n_fixed] = reduce_chassis(model, [[n] for n in CORNERS], n_modes=n_fixed)
        seconds[n_fixed] = time.perf_counter() - t0
    steps = int(round(end_time / H))
    rows = []
    # label, flexible?, spring nodes, modified Newton?, dense solver?, fixed-interface modes
    cases = [("rigid peer", False, CORNERS, False, False, N_FIXED),
             ("rigid peer, modified Newton", False, CORNERS, True, False, N_FIXED),
             ("FFRF, Newton, sparse", True, CORNERS, False, False, N_FIXED),
             ("FFRF, modified Newton, sparse", True, CORNERS, True, False, N_FIXED),
             ("FFRF, Newton, dense", True, CORNERS, False, True, N_FIXED),
             ("FFRF, modified Newton, dense", True, CORNERS, True, True, N_FIXED),
             ("FFRF, modified Newton, sparse, 12 markers", True, MORE, True, False, N_FIXED),
             ("FFRF, modified Newton, sparse", True, CORNERS, True, False, 4),
             ("FFRF, modified Newton, sparse", True, CORNERS, True, False, 24),
             ("FFRF, modified Newton, sparse", True, CORNERS, True, False, 44)]
    for label, flexible, nodes, modified, dense, n_fixed in cases:
        reduction = reductions[n_fixed]
        walls = []
        for _ in range(repeat):
            mbs, marker = _build(flexible, nodes, reduction)
            walls.append(_run(mbs, end_time, modified, dense))
        wall = min(walls)
        z = mbs.GetMarkerOutput(marker, exu.OutputVariableType.Position)[2]
        rows.append({"case": label, "module": _module(), "z_mm": 1e3 * z,
                     "wall_s": wall, "steps_per_s": steps / wall, "realtime": end_time / wall,
                     "modes": reduction.basis.n_modes if flexible else 0,
                     "reduce_s": seconds[n_fixed]})
    return rows


def _module() -> str:
    """Which compiled exudyn module this process really loaded."""
    return "exudynCPPfast" if any(m.endswith("exudynCPPfast") for m in sys.modules) else "exudynCPP"


def _print(rows: list[dict], peer: float, title: str) -> None:
    print(f"\n{title} [{rows[0]['module']}]  (h = {H:g} s; Craig-Bampton reduction of "
          f"the 90-node frame {rows[2]['reduce_s'] * 1e3:.0f} ms)")
    print(f"{'case':46s} {'modes':>5s} {'steps/s':>9s} {'x real time':>12s} {'vs rigid':>9s} "
          f"{'z(S00) at end, mm':>18s}")
    for r in rows:
        print(f"{r['case']:46s} {r['modes']:5d} {r['steps_per_s']:9.0f} {r['realtime']:12.3f} "
              f"{r['steps_per_s'] / peer:9.2f} {r['z_mm']:18.6f}")


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "mbd_speed")
    ap.add_argument("--quick", action="store_true", help="0.1 s simulated instead of 0.5 s")
    ap.add_argument("--repeat", type=int, default=3, help="runs per case, best of (default 3)")
    ap.add_argument("--child", action="store_true", help=argparse.SUPPRESS)   # EXUDYN_MODULE
    args = ap.parse_args(argv)
    end_time = 0.1 if args.quick else 0.5
    if args.child:                  # run inside a child with EXUDYN_MODULE set; report JSON
        print(json.dumps(measure(end_time, args.repeat)))
        return
    path = json_path(args, "mbd_speed", "quick" if args.quick else "")
    run = Run("mbd_speed")
    rows = measure(end_time, args.repeat)
    peer = rows[0]["steps_per_s"]
    _print(rows, peer, "exudyn default module")
    env = dict(os.environ, EXUDYN_MODULE="fast")
    child_args = ["--child", "--repeat", str(args.repeat)] + (["--quick"] if args.quick else [])
    out = subprocess.run([sys.executable, __file__, *child_args], env=env,
                         capture_output=True, text=True, check=True).stdout
    fast = json.loads(out.strip().splitlines()[-1])
    _print(fast, peer, "EXUDYN_MODULE=fast (exudynCPPfast); 'vs rigid' against the default peer")
    for a, b in zip(rows, fast):
        print(f"  fast / default, {a['case']:44s} {a['modes']:3d} modes "
              f"{b['steps_per_s'] / a['steps_per_s']:.2f}")
    run.write(path, {"end_time_s": end_time, "step_s": H, "default_module": rows,
                     "fast_module": fast})


if __name__ == "__main__":
    main()
