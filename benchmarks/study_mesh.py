"""The study's three analyses (twist through the suspension and on spiders, free-free modes,
modes on the suspension) on two chassis meshes against a fine reference, for the question
whether ``chassisfe study``'s mesh default (3-node beams x 4 per member, MeshOptions()) could
be 2-node x 4: each mesh's twist stiffnesses and first frequencies of each kind, their
differences from the reference (3-node x 16), and the CPU time of the four analyses.

    python benchmarks/study_mesh.py [--variants base,semimonocoque] [--modes 20]
        [--json OUT]        # default: benchmarks/results/study_mesh.json
"""

from __future__ import annotations

import time

import numpy as np
from conditions import ROOT, Run, json_path, parser

from chassisfe.analyses.modal import on_suspension
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.analyses.statics import twist
from chassisfe.assembly.chassis import build_chassis
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

MESHES = {"2-node x 4": MeshOptions(order=1, elements_per_member=4),
          "3-node x 4 (default)": MeshOptions(order=2, elements_per_member=4),
          "reference 3-node x 16": MeshOptions(order=2, elements_per_member=16)}


def analyse(vehicle, mesh, n_modes):
    c = time.process_time()
    chassis = build_chassis(vehicle, mesh)
    t = twist.run(vehicle, twist.DEFAULT_LOADS, "connectors", mesh, chassis)
    s = twist.run(vehicle, twist.DEFAULT_LOADS, "spider", mesh, chassis)
    f = run_free_free(vehicle, n_modes, mesh, chassis=chassis)
    o = on_suspension.run(vehicle, n_modes, mesh, occupants=False, chassis=chassis)
    return {"cpu_s": time.process_time() - c, "dof": chassis.model.n_dof,
            "twist_connectors": t.stiffness_nm_per_deg, "twist_spider": s.stiffness_nm_per_deg,
            "free_free": {k: v[1] for k, v in f.first.items()},
            "free_free_all": f.frequencies_hz.tolist(),
            "on_suspension": {k: v[1] for k, v in o.first.items()},
            "on_suspension_all": o.frequencies_hz.tolist()}


def main(argv=None):
    ap = parser(__doc__, "study_mesh")
    ap.add_argument("--variants", default="base,semimonocoque")
    ap.add_argument("--modes", type=int, default=20)
    args = ap.parse_args(argv)
    run = Run("study_mesh")
    vehicle = load_vehicle(ROOT / "examples" / "fsae2012")
    out = {}
    for name in args.variants.split(","):
        v = vehicle.with_variant(name) if name != "base" else vehicle
        res = {m: analyse(v, mesh, args.modes) for m, mesh in MESHES.items()}
        ref = res["reference 3-node x 16"]
        for m, r in res.items():
            r["error"] = {
                "twist_connectors": r["twist_connectors"] / ref["twist_connectors"] - 1,
                "twist_spider": r["twist_spider"] / ref["twist_spider"] - 1,
                "free_free_max": float(np.max(np.abs(np.array(r["free_free_all"])
                                                     / ref["free_free_all"] - 1))),
                "on_suspension_max": float(np.max(np.abs(np.array(r["on_suspension_all"])
                                                         / ref["on_suspension_all"] - 1)))}
            e = r["error"]
            print(f"{name:13s} {m:22s} {r['dof']:6d} DOF {r['cpu_s']:5.2f} s CPU; twist "
                  f"{e['twist_connectors'] * 100:+.3f} % (connectors) "
                  f"{e['twist_spider'] * 100:+.3f} % (spider); free-free max "
                  f"{e['free_free_max'] * 100:.3f} %, on suspension max "
                  f"{e['on_suspension_max'] * 100:.3f} %", flush=True)
        out[name] = res
    run.write(json_path(args, "study_mesh"), out)


if __name__ == "__main__":
    main()
