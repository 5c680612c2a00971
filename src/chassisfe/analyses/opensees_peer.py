"""The same studies through OpenSeesPy: a true beam peer, for tests and benchmarks.

CalculiX (peer.py) expands each B32R beam into 20-node bricks, so it solves a 3D continuum
model of the tubes. OpenSees solves beams: here each of chassisfe's elements becomes
``ElasticTimoshenkoBeam`` elements on chassisfe's own mesh nodes (a 3-node element of
``order`` 2 two of them, end-mid and mid-end), with the element's section (A, I22 -> Iy,
I33 -> Iz, J), shear areas k A (chassisfe's shear factor k), material (E, G) and local axes
(the geomTransf's x-z plane vector is chassisfe's e3, so OpenSees's y is chassisfe's e2).
The OpenSees element's stiffness is the exact 2-node shear-flexible beam (Przemieniecki);
with ``-cMass`` its consistent mass has the shear-dependent translational and the rotary
(rho I) parts and rho J in torsion, as chassisfe's consistent mass (rho Ip, Ip = I22 + I33 =
J for round tubes). chassisfe's modal study uses its consistent mass, so both are consistent.

- :func:`ops_free_free`: free-free modes. OpenSees's ARPACK eigensolver factorises K itself
  (no shift in OpenSeesPy's ``eigen``); its profile solver gets through the singular K of a
  free-free model and returns the six rigid-body modes near 0 Hz, which are dropped.
- :func:`ops_twist`: Table 4.1's static twist on Riley's rigid spiders (twist.py
  ``suspension="spider"``): the wheel centre carries each pickup's translation as a rigid
  body (``rigidLink beam`` to a helper node at the pickup, ``equalDOF`` 1-3 from it to the
  pickup: the pickup's rotations stay free, as chassisfe's translation-only rigid links),
  LR and RR fixed in all DOF, UR3 fixed at LF and RF, +Fz at LF and -Fz at RF.

Only beam blocks are translated: a model with panels or point masses raises InputError (the
example's Base variant is tubes only). OpenSees holds one global model: not thread-safe.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ..errors import InputError
from ..fe.beam import BeamBlock
from ..fe.mesh import MeshOptions
from ..fe.model import FEModel
from ..model.frame import Frame
from ..model.vehicle import Vehicle
from ..assembly.chassis import build_chassis
from .statics.twist import DEFAULT_LOADS, station_angles

CORNERS = ("LF", "RF", "LR", "RR")
#: the spiders' penalty factor (N/m, N m/rad). OpenSees's Transformation handler refuses the
#: chain a translation-only rigid link needs (rigidLink into a helper node, equalDOF out of
#: it) and its Lagrange handler fails on rigidLink: the penalty handler it is. Measured on the
#: example: 1e12 -> -3.7e-5, 1e14 -> +2.8e-7, 1e16 -> -2e-4 (round-off) in the stiffness
#: against chassisfe's exact constraint elimination; ops_twist checks the constraints' residual.
PENALTY = 1e14


@dataclass
class OpenSeesModes:
    """Elastic free-free frequencies from OpenSees and what was solved."""

    frequencies_hz: np.ndarray          # (n_modes,) elastic
    rigid_hz: np.ndarray                # the near-zero modes dropped
    n_nodes: int
    n_elements: int                     # OpenSees 2-node elements
    n_dof: int
    timings: dict[str, float] = field(default_factory=dict)


@dataclass
class OpenSeesTwist:
    """Table 4.1 twist from OpenSees, post-processed as twist.run does."""

    loads_n: np.ndarray
    angle_deg: np.ndarray               # (n_stations, n_loads) Eq. 4.1
    front_angle_deg: np.ndarray         # (n_loads,)
    torque_nm: np.ndarray
    stiffness_nm_per_deg: float         # torque / chassis twist between the axles
    n_dof: int
    spider_residual: float              # max |u_pickup - u_c - theta_c x r| / max |u_pickup|
    timings: dict[str, float] = field(default_factory=dict)


def _ops():
    try:
        import openseespy.opensees as ops
    except ImportError as exc:          # pragma: no cover - depends on the machine
        raise InputError("the OpenSees peer needs openseespy (pip install -e '.[test]')",
                         field="openseespy") from exc
    return ops


def _define(ops, model: FEModel) -> int:
    """Nodes (tag = chassisfe index + 1) and 2-node Timoshenko beams of ``model``'s beam
    blocks in a fresh OpenSees domain; returns the number of elements."""
    bad = [type(b).__name__ for b in model.blocks if not isinstance(b, BeamBlock)]
    if bad:
        raise InputError(f"the OpenSees peer translates beams only, not {', '.join(bad)} "
                         "(use a tubes-only variant)", field="variant")
    ops.wipe()
    ops.model("basic", "-ndm", 3, "-ndf", 6)
    for i, (x, y, z) in enumerate(model.xyz):
        ops.node(i + 1, float(x), float(y), float(z))
    n_el = 0
    transf = 0
    for block in model.blocks:
        p = {k: v.astype(float) for k, v in block.props.items()}
        for e, conn in enumerate(block.nodes):
            transf += 1
            ops.geomTransf("Linear", transf, *(float(c) for c in block.rotation[e, 2]))
            A, kA = p["A"][e], p["k"][e] * p["A"][e]
            for a, b in zip(conn[:-1], conn[1:]):
                n_el += 1
                ops.element("ElasticTimoshenkoBeam", n_el, int(a) + 1, int(b) + 1, p["E"][e],
                            p["G"][e], A, p["J"][e], p["I22"][e], p["I33"][e], kA, kA, transf,
                            "-mass", p["rho"][e] * A, "-cMass")
    return n_el


def ops_free_free(source: Vehicle | Frame, n_modes: int = 20,
                  mesh: MeshOptions = MeshOptions(), rigid_tol_hz: float = 0.5,
                  model: FEModel | None = None) -> OpenSeesModes:
    """The first ``n_modes`` elastic free-free frequencies of chassisfe's mesh of ``source``
    (or of ``model``, an FE model of beams) through OpenSees. ``timings``: ``mesh_s``
    (chassisfe's mesh, 0 if ``model`` is given), ``define_s`` (the OpenSees domain),
    ``solve_s`` (eigen), ``total_s`` (define + solve: OpenSees's own work)."""
    ops = _ops()
    t0 = time.perf_counter()
    if model is None:
        model = build_chassis(source, mesh).model
    t1 = time.perf_counter()
    n_el = _define(ops, model)
    t2 = time.perf_counter()
    lam = np.asarray(ops.eigen("-genBandArpack", n_modes + 6), dtype=float)
    t3 = time.perf_counter()
    ops.wipe()
    f = np.sign(lam) * np.sqrt(np.abs(lam)) / (2 * np.pi)
    rigid = f[np.abs(f) < rigid_tol_hz]
    if len(rigid) != 6:
        raise RuntimeError(f"OpenSees returned {len(rigid)} modes below {rigid_tol_hz} Hz, not "
                           f"the 6 rigid-body modes of a free-free frame: {f[:8]}")
    elastic = f[np.abs(f) >= rigid_tol_hz][:n_modes]
    return OpenSeesModes(elastic, rigid, model.n_nodes, n_el, 6 * model.n_nodes,
                         {"mesh_s": t1 - t0, "define_s": t2 - t1, "solve_s": t3 - t2,
                          "total_s": t3 - t1})


def ops_twist(vehicle: Vehicle, loads=DEFAULT_LOADS, mesh: MeshOptions = MeshOptions(),
              model: FEModel | None = None, penalty: float = PENALTY) -> OpenSeesTwist:
    """Table 4.1's static twist on rigid spiders through OpenSees, each load a step of one
    linear analysis (K factorised once), the stiffness as twist.run's: torque over the
    station twist interpolated at the front and rear wheel-centre x."""
    ops = _ops()
    missing = [c for c in CORNERS if c not in vehicle.corners]
    if missing or len(vehicle.stations) < 2:
        raise InputError("the twist needs corners LF, RF, LR, RR and two stations",
                         file=vehicle.file, field="corners")
    loads = np.asarray(loads, dtype=float)
    t0 = time.perf_counter()
    if model is None:
        model = build_chassis(vehicle, mesh).model
    t1 = time.perf_counter()
    _define(ops, model)
    n = model.n_nodes
    tag = n
    centre = {}
    for c in CORNERS:
        tag += 1
        centre[c] = tag
        ops.node(tag, *(float(v) for v in vehicle.corners[c].wheel_centre))
    links = []
    for c in CORNERS:
        for pickup in vehicle.corners[c].pickups:
            node = model.node(pickup) + 1
            links.append((centre[c], node, model.xyz[node - 1] - vehicle.corners[c].wheel_centre))
            tag += 1
            ops.node(tag, *(float(v) for v in model.xyz[node - 1]))
            ops.rigidLink("beam", centre[c], tag)
            ops.equalDOF(tag, node, 1, 2, 3)
    for c in ("LR", "RR"):
        ops.fix(centre[c], 1, 1, 1, 1, 1, 1)
    for c in ("LF", "RF"):
        ops.fix(centre[c], 0, 0, 0, 0, 0, 1)
    ops.timeSeries("Path", 1, "-time", *range(1, len(loads) + 1), "-values", *loads.tolist())
    ops.pattern("Plain", 1, 1)
    ops.load(centre["LF"], 0.0, 0.0, 1.0, 0.0, 0.0, 0.0)
    ops.load(centre["RF"], 0.0, 0.0, -1.0, 0.0, 0.0, 0.0)
    ops.constraints("Penalty", penalty, penalty)
    ops.numberer("RCM")
    ops.system("UmfPack")
    ops.algorithm("Linear", "-factorOnce")
    ops.integrator("LoadControl", 1.0)
    ops.analysis("Static")
    names = sorted({nm for s in vehicle.stations for nm in (s.left, s.right)})
    tags = [model.node(nm) + 1 for nm in names] + [centre["LF"], centre["RF"]]
    u = np.zeros((len(tags), 3, len(loads)))
    t2 = time.perf_counter()
    for k in range(len(loads)):
        if ops.analyze(1) != 0:
            raise RuntimeError(f"OpenSees static analysis failed at load {loads[k]:g} N")
        u[:, :, k] = [[ops.nodeDisp(t, d) for d in (1, 2, 3)] for t in tags]
    t3 = time.perf_counter()
    residual = _spider_residual(ops, links)
    n_dof = 6 * (n + len(CORNERS))
    ops.wipe()
    index = {nm: i for i, nm in enumerate(names)}
    xyz = np.array([model.xyz[t - 1] for t in tags[:-2]]
                   + [vehicle.corners[c].wheel_centre for c in ("LF", "RF")])
    left = np.array([index[s.left] for s in vehicle.stations])
    right = np.array([index[s.right] for s in vehicle.stations])
    angles, _ = station_angles(xyz, u, left, right)
    front, _ = station_angles(xyz, u, np.array([len(tags) - 2]), np.array([len(tags) - 1]))
    stiffness, torque = twist_stiffness(vehicle, loads, angles)
    return OpenSeesTwist(loads, angles, front[0], torque, stiffness, n_dof, residual,
                         {"mesh_s": t1 - t0, "define_s": t2 - t1, "solve_s": t3 - t2,
                          "total_s": t3 - t1})


def _spider_residual(ops, links) -> float:
    """How far the penalty leaves the pickups from the wheel centre's rigid motion (at the
    last load), relative to the pickups' largest translation."""
    err, size = 0.0, 0.0
    for c, node, r in links:
        uc = np.array(ops.nodeDisp(c))
        up = np.array(ops.nodeDisp(node)[:3])
        err = max(err, float(np.max(np.abs(up - uc[:3] - np.cross(uc[3:], r)))))
        size = max(size, float(np.max(np.abs(up))))
    return err / size if size > 0 else 0.0


def twist_stiffness(vehicle: Vehicle, loads: np.ndarray, angles: np.ndarray):
    """twist.run's chassis stiffness from station angles (n_stations, n_loads): the torque
    Fz x front track over the twist between the stations interpolated at the front and rear
    wheel-centre x, averaged over the loads. Returns (stiffness N m/deg, torque (n_loads,))."""
    wc = {c: np.asarray(vehicle.corners[c].wheel_centre, dtype=float) for c in CORNERS}
    torque = np.asarray(loads, dtype=float) * (wc["RF"][1] - wc["LF"][1])
    x = vehicle.station_x()
    order = np.argsort(x)

    def at(x0):
        return np.array([np.interp(x0, x[order], a[order]) for a in angles.T])

    twist = at(0.5 * (wc["LF"][0] + wc["RF"][0])) - at(0.5 * (wc["LR"][0] + wc["RR"][0]))
    return float(np.mean(torque / twist)), torque
