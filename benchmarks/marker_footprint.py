"""How well a rigid marker's moment stands for the FE's moment at the node: the footprint
of the multibody chassis's rigid markers (``mbd/flexible.py``, ``mesh_graph``).

The thesis's Abaqus connectors sit on beam nodes and load their rotations. The condensed
multibody chassis has no rotations: a rigid marker spreads a moment over the node and its
neighbours as forces (``mbd.reduction.moment_patterns``). For each rotational pickup of the
example (rockers, rack mounts) and each axis, the chassis (pinned statically determinately)
is loaded once by the unit nodal moment of the full FE model and once by the marker's force
pattern; printed is the relative difference of the two translation fields of the kept nodes
(the global 2-norm), for the old footprint (every node sharing an element with the pickup:
a whole quadratic element) and the current one (the nearest node in each direction: half an
element). Smaller is closer to the nodal moment.

    python benchmarks/marker_footprint.py [--json OUT]
                        # default JSON: benchmarks/results/marker_footprint.json

On the manoeuvres' default chassis mesh (3-node beams x 4 per member, as ``chassisfe bump``).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from conditions import Run, json_path, parser

D = 6                             # DOFs per node (chassisfe.fe.dofs.DOFS_PER_NODE)

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def element_adjacency(model, cm) -> sp.csr_matrix:
    """The old footprint: every kept node sharing an element with the centre."""
    K = model.stiffness().tocoo()
    where = np.full(model.n_nodes, -1)
    where[cm.nodes] = np.arange(cm.n_nodes)
    a, b = where[K.row // D], where[K.col // D]
    ok = (a >= 0) & (b >= 0) & (a != b) & (K.data != 0)
    A = sp.csr_matrix((np.ones(ok.sum(), dtype=bool), (a[ok], b[ok])), shape=(cm.n_nodes,) * 2)
    return (A + A.T).astype(bool).tocsr()


def main(argv: list[str] | None = None) -> None:
    args = parser(__doc__, "marker_footprint").parse_args(argv)
    path = json_path(args, "marker_footprint")
    from chassisfe.assembly.vehicle import build_vehicle_model
    from chassisfe.fe.dofs import DOFS_PER_NODE
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd import condense_rotations
    from chassisfe.mbd.bodies import suspension_layout
    from chassisfe.mbd.flexible import ChassisReduction, mesh_graph
    from chassisfe.mbd.reduction import moment_patterns
    from chassisfe.mbd.vehicle import rotational_pickups

    assert DOFS_PER_NODE == D
    run = Run("marker_footprint")
    rows = []
    mesh = MeshOptions(order=2, elements_per_member=4)          # the manoeuvres' default
    fe = build_vehicle_model(load_vehicle(EXAMPLE), mesh=mesh, occupants=False)
    model = fe.bare_chassis.model
    cm = condense_rotations(model)
    xyz = cm.xyz
    # three far-apart nodes pinned in 3 + 2 + 1 directions: statically determinate
    far = cm.nodes[[int(np.argmin(xyz[:, 0])), int(np.argmax(xyz[:, 0])),
                    int(np.argmax(xyz[:, 1]))]]
    fixed = np.r_[D * far[0] + np.arange(3), D * far[1] + np.array([1, 2]), D * far[2] + 2]
    K = model.stiffness().tocsc()
    free = np.setdiff1d(np.arange(K.shape[0]), fixed)
    lu = spla.splu(K[free][:, free].tocsc())

    def translations(load: np.ndarray) -> np.ndarray:
        u = np.zeros(K.shape[0])
        u[free] = lu.solve(load[free])
        return u.reshape(-1, D)[cm.nodes, :3]

    footprints = {"whole element": element_adjacency(model, cm),
                  "half element": mesh_graph(model, cm)}
    print(f"{'pickup':8s} {'footprint':14s} {'nodes':>5s}   difference about x, y, z")
    for pickup in rotational_pickups(suspension_layout(fe)):
        c = model.node(pickup)
        for name, adjacency in footprints.items():
            red = ChassisReduction(cm, None, adjacency)
            patterns = moment_patterns(red, pickup, 1)
            n = int(adjacency[:, cm.nodes.tolist().index(c)].sum()) + 1
            diff = []
            for k in range(3):
                nodal = np.zeros(K.shape[0])
                nodal[D * c + 3 + k] = 1.0
                spread = np.zeros(K.shape[0])
                spread.reshape(-1, D)[cm.nodes, :3] = patterns[:, k].reshape(-1, 3)
                u_fe, u_marker = translations(nodal), translations(spread)
                diff.append(np.linalg.norm(u_marker - u_fe) / np.linalg.norm(u_fe))
            print(f"{pickup:8s} {name:14s} {n:5d}   " + "  ".join(f"{d:6.3f}" for d in diff))
            rows.append({"pickup": pickup, "footprint": name, "nodes": n,
                         "difference_xyz": [float(d) for d in diff]})
    run.write(path, rows)


if __name__ == "__main__":
    main()
