"""The elastic chassis as an exudyn floating-frame body (``ObjectFFRFreducedOrder``).

Steps: condense the FE model's beam rotations (``condensed``), choose a mode basis without
rigid-body content (``modes``: free-free normal modes, or Craig-Bampton with the suspension
pickups as single-node interfaces), and fill exudyn's ``ObjectFFRFreducedOrderInterface``
with the FFRF inertia invariants of nodes, M3 and the basis and with Psi^T K3 Psi
(``ffrf_interface``: what its constructor computes, vectorised, without a dense K3; Shabana,
*Dynamics of Multibody Systems*, 4th ed., Ch. 5; Zwoelfer & Gerstmayr, Acta Mech. 2021), which
adds the body in its C++ form.

Markers are created on demand and cached per node. Joints (algebraic constraints) on FFRF
markers cost most of the step time of a full car (~75 % measured), so a model should ask only
for the pickups it connects; spring-dampers on position markers are cheap (benchmarks/mbd_speed.py:
4 or 12 of them run at the same speed). The step cost of the body itself grows with the number
of modes (roughly m^2), not with the number of mesh nodes.
Axes are SAE (z down): gravity defaults to +9.81 m/s^2 along z.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
import scipy.sparse as sp

from ..fe.dofs import DOFS_PER_NODE
from ..fe.model import FEModel
from ..fe.blas import one_blas_thread
from ..units import GRAVITY_SAE  # m/s^2, z down (the thesis used 9810 mm/s^2)
from .condensed import CondensedModel, condense_rotations
from .modes import ModeBasis, craig_bampton_modes, free_free_modes
from .ffrf_terms import FFRFInertia


@dataclass(frozen=True)
class ChassisReduction:
    """What the multibody chassis is built from: condensed matrices, mode basis, node graph.

    ``adjacency`` (n, n) boolean: the mesh graph (``mesh_graph``: a node's nearest
    neighbour in each direction), used to find nearby nodes for rigid markers;
    ``interfaces`` the pickup sets by node name.
    """

    condensed: CondensedModel
    basis: ModeBasis
    adjacency: sp.csr_matrix
    interfaces: tuple[tuple[str, ...], ...] = ()
    stored_stiffness: np.ndarray | None = None     # Psi^T K3 Psi as the cache stored it

    def reduced_stiffness(self) -> np.ndarray:
        """Psi^T K3 Psi (m, m): the stored one, else by sparse products (no dense K3)."""
        if self.stored_stiffness is not None:
            return self.stored_stiffness
        psi = self.basis.matrix
        return psi.T @ self.condensed.stiffness_product(psi)

    def mesh_node(self, name: str) -> int:
        try:
            return self.condensed.labels.index(name)
        except ValueError:
            raise KeyError(f"no chassis node named {name!r}") from None


def reduce_chassis(model: FEModel, interfaces: Sequence[Sequence[str]] | None = None,
                   n_modes: int | None = 20, cutoff_hz: float | None = None,
                   progress: Callable[[str], None] | None = None) -> ChassisReduction:
    """Condense ``model`` and build its basis: Craig-Bampton on the union of the interface node
    sets (each pickup one node) with ``n_modes`` fixed-interface modes (``None``: those below
    ``cutoff_hz``), or, without interfaces, the first ``n_modes`` free-free normal modes.
    ``progress(stage)`` is told when ``"condensation"`` and ``"mode basis"`` start."""
    if progress is not None:
        progress("condensation")
    cm = condense_rotations(model)
    if progress is not None:
        progress("mode basis")
    sets = tuple(tuple(s) for s in (interfaces or ()))
    if sets:
        names = [n for s in sets for n in s]
        missing = [n for n in names if n not in cm.labels]
        if missing:
            raise KeyError(f"interface node(s) {', '.join(missing)} are not chassis nodes")
        nodes = [cm.labels.index(n) for n in names]
        basis = craig_bampton_modes(cm, nodes, n_modes, cutoff_hz=cutoff_hz)
    else:
        basis = free_free_modes(cm, n_modes)
    return ChassisReduction(cm, basis, mesh_graph(model, cm), sets)


SAME_DIRECTION = 0.999           # cos of the angle within which two neighbours line up


def mesh_graph(model: FEModel, cm: CondensedModel) -> sp.csr_matrix:
    """The mesh graph of the kept nodes: A[i, c] when i is c's nearest neighbour in its
    direction. Neighbours are nodes coupled by an element (the FE stiffness pattern); of
    those on one line from c (a quadratic beam's mid and far nodes) only the nearest is kept,
    so a rigid marker over one ring spans half an element, not a whole one: on the example
    the rigid markers' 121 nodes became 71 (each node costs every Newton iteration a product
    with its mode-basis rows), and the car's linearised frequencies on its suspension stayed
    within 0.21 % of the FE twin, whose connectors sit on the nodes (0.22 % over a whole
    element; docs/multibody.md)."""
    K = model.stiffness().tocoo()
    a, b = K.row // DOFS_PER_NODE, K.col // DOFS_PER_NODE
    where = np.full(model.n_nodes, -1)
    where[cm.nodes] = np.arange(cm.n_nodes)
    a, b = where[a], where[b]
    ok = (a >= 0) & (b >= 0) & (a != b) & (K.data != 0)
    n = cm.n_nodes
    coupled = sp.csr_matrix((np.ones(ok.sum(), dtype=bool), (a[ok], b[ok])), shape=(n, n))
    coupled = (coupled + coupled.T).astype(bool).tocsr()
    rows, cols = [], []
    for c in range(n):
        near = coupled.indices[coupled.indptr[c]:coupled.indptr[c + 1]]
        d = cm.xyz[near] - cm.xyz[c]
        length = np.linalg.norm(d, axis=1)
        u = d / np.maximum(length, 1e-300)[:, None]
        kept: list[int] = []
        for k in np.argsort(length, kind="stable"):
            # a coincident node (a tie) has no direction: always a neighbour
            if length[k] == 0.0 or all(u[k] @ u[j] < SAME_DIRECTION for j in kept):
                kept.append(k)
        rows.extend(near[kept])
        cols.extend([c] * len(kept))
    return sp.csr_matrix((np.ones(len(rows), dtype=bool), (rows, cols)), shape=(n, n))


def nearby_mesh_nodes(adjacency, centre: int, rings: int = 1) -> np.ndarray:
    """Mesh node ``centre`` and the nodes at most ``rings`` steps away on the mesh graph
    (breadth-first; a step is to the nearest node in a direction)."""
    seen = np.zeros(adjacency.shape[0], dtype=bool)
    seen[centre] = True
    front = seen.copy()
    for _ in range(int(rings)):
        front = (adjacency @ front) & ~seen
        seen |= front
    return np.flatnonzero(seen)


@dataclass
class FlexibleChassis:
    """The chassis body in an exudyn ``mbs`` and its markers.

    ``object_number``: the ``ObjectFFRFreducedOrder``; ``rigid_node`` its floating-frame node
    (Euler parameters), ``modal_node`` the NodeGenericODE2 of the modal coordinates.
    """

    mbs: object
    reduction: ChassisReduction
    object_number: int
    rigid_node: int
    modal_node: int
    gravity_load: int | None
    inertia: FFRFInertia | None = None     # the inertia user functions (None: exudyn's own)
    _markers: dict = field(default_factory=dict)

    def mesh_node(self, name: str) -> int:
        return self.reduction.mesh_node(name)

    def position_marker(self, name: str):
        """``MarkerSuperElementPosition`` at one named node (cached)."""
        import exudyn.itemInterface as eii

        key = ("position", name)
        if key not in self._markers:
            self._markers[key] = self.mbs.AddMarker(eii.MarkerSuperElementPosition(
                bodyNumber=self.object_number, meshNodeNumbers=[self.mesh_node(name)],
                weightingFactors=[1.0], visualization={"show": False, "showMarkerNodes": False}))
        return self._markers[key]

    def rigid_marker(self, name: str, rings: int = 1):
        """``MarkerSuperElementRigid`` at a named node, carried by the node and its
        neighbours up to ``rings`` steps away on the mesh graph (equal weights; the offset
        puts the marker point back on the named node). Refused if those nodes are collinear
        (exudyn cannot define a rotation from them); raise ``rings`` or use a node at a joint
        of members."""
        import exudyn.itemInterface as eii

        key = ("rigid", name, int(rings))
        if key not in self._markers:
            centre = self.mesh_node(name)
            nodes = self.nearby_nodes(centre, rings)
            xyz = self.reduction.condensed.xyz[nodes]
            s = np.linalg.svd(xyz - xyz.mean(axis=0), compute_uv=False)
            if len(nodes) < 3 or s[1] <= 1e-6 * s[0]:
                raise ValueError(f"rigid marker at {name}: the nodes within {rings} element(s) "
                                 "are collinear; use more rings or a joint node")
            w = np.full(len(nodes), 1.0 / len(nodes))
            offset = self.reduction.condensed.xyz[centre] - w @ xyz
            self._markers[key] = self.mbs.AddMarker(eii.MarkerSuperElementRigid(
                bodyNumber=self.object_number, meshNodeNumbers=[int(i) for i in nodes],
                weightingFactors=list(w), offset=list(offset),
                visualization={"show": False, "showMarkerNodes": False}))
        return self._markers[key]

    def nearby_nodes(self, centre: int, rings: int = 1) -> np.ndarray:
        """Mesh node ``centre`` and the nodes at most ``rings`` elements away."""
        return nearby_mesh_nodes(self.reduction.adjacency, centre, rings)

    def displacements(self, names: Sequence[str] | None = None) -> np.ndarray:
        """Global displacements (k, 3) of named nodes (all kept nodes if None), current state:
        floating-frame motion plus elastic deformation."""
        import exudyn as exu

        idx = (range(self.reduction.condensed.n_nodes) if names is None
               else [self.mesh_node(n) for n in names])
        out = exu.OutputVariableType.Displacement
        return np.array([self.mbs.GetObjectOutputSuperElement(self.object_number, out, int(i))
                         for i in idx])

    def modal_coordinates(self) -> np.ndarray:
        import exudyn as exu

        return np.asarray(self.mbs.GetNodeOutput(self.modal_node,
                                                 exu.OutputVariableType.Coordinates))


def _skew(v: np.ndarray) -> np.ndarray:
    """exudyn's ``ComputeSkewMatrix`` without its Python loop over nodes and columns: for v
    (3n,) the (3n, 3) stacked node skew matrices, for v (3n, m) the (3n, 3m) ones."""
    V = v.reshape(-1, 3, 1) if v.ndim == 1 else v.reshape(-1, 3, v.shape[1])
    x, y, z = V[:, 0], V[:, 1], V[:, 2]
    S = np.zeros((V.shape[0], 3, V.shape[2], 3))
    S[:, 0, :, 1], S[:, 0, :, 2] = -z, y
    S[:, 1, :, 0], S[:, 1, :, 2] = z, -x
    S[:, 2, :, 0], S[:, 2, :, 1] = -y, x
    return S.reshape(3 * V.shape[0], 3 * V.shape[2])


def _node_masses(M: sp.csr_matrix) -> np.ndarray | None:
    """The node masses (n,) of a lumped mass matrix (diagonal, one mass for a node's three
    translations), else None."""
    d = M.diagonal()
    w = d.reshape(-1, 3)
    if abs(M - sp.diags(d)).sum() != 0 or np.any(w != w[:, :1]):
        return None
    return w[:, 0].copy()


def _skew_mass_products(psi: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """PsiTilde^T M Psi (3m, m) and PsiTilde^T M PsiTilde (3m, 3m) for a lumped M (node
    masses ``w``) from the six products C_ab = P_a^T W P_b (P_a: the a-components of the
    columns, n x m), by S(u)^T v = v x u and S(u)^T S(v) = (u.v) I - v u^T: 6 m^2 n
    multiply-adds instead of the dense product's 27 m^2 n (1.15 GFLOP on the example)."""
    n, m = len(w), psi.shape[1]
    P = psi.reshape(n, 3, m)
    WP = w[:, None, None] * P
    C = [[None] * 3 for _ in range(3)]
    for a in range(3):
        for b in range(a, 3):
            C[a][b] = P[:, a].T @ WP[:, b]                # sum_n w_n psi[n, a, i] psi[n, b, j]
            C[b][a] = C[a][b].T
    G = C[0][0] + C[1][1] + C[2][2]                       # Psi^T M Psi
    Y = np.empty((m, 3, m))                               # [i, a, j] = sum w (psi_j x psi_i)_a
    Y[:, 0], Y[:, 1], Y[:, 2] = C[2][1] - C[1][2], C[0][2] - C[2][0], C[1][0] - C[0][1]
    Z = np.empty((m, 3, m, 3))                            # [i, a, j, b] = G d_ab - C[b][a]
    for a in range(3):
        for b in range(3):
            Z[:, a, :, b] = (G if a == b else 0.0) - C[b][a]
    return Y.reshape(3 * m, m), Z.reshape(3 * m, 3 * m)


@one_blas_thread                                   # dense products: see fe.blas
def ffrf_interface(cms, reduction: ChassisReduction):
    """Fill an empty exudyn ``ObjectFFRFreducedOrderInterface`` with what its constructor
    computes from an ``FEMinterface`` (nodes, M, K, basis; exudyn 1.13 ``FEM.py``), the same
    products written without its Python loops (``_skew``: 0.35 s of a 0.5 s constructor on
    the example) and with Psi^T K3 Psi from ``reduction.reduced_stiffness`` (sparse, or the
    cache's) instead of a product with a dense K3, rounded as exudyn rounds both reduced
    matrices; tests/test_reduction_cache.py compares every attribute with exudyn's own."""
    import exudyn as exu

    cm, basis = reduction.condensed, reduction.basis
    M = cm.M.tocsr()
    psi = np.asarray(basis.matrix, dtype=float)
    n = cm.n_nodes
    cms.modeBasis = psi
    cms.trigList, cms.postProcessingModes = [], {}
    cms.massMatrixReduced = psi.T @ (M @ psi)
    cms.stiffnessMatrixReduced = np.array(reduction.reduced_stiffness(), dtype=float)
    for A in (cms.massMatrixReduced, cms.stiffnessMatrixReduced):   # exudyn's RoundMatrix
        A[np.abs(A) < 1e-13 * np.abs(A).max()] = 0.0
    cms.nModes, cms.nNodes, cms.dim3D = psi.shape[1], n, 3
    cms.rigidBodyNodeType = exu.NodeType.RotationEulerParameters
    cms.nODE2rot = 4
    cms.nODE2rigid = cms.dim3D + cms.nODE2rot
    cms.nODE2FFRFreduced = cms.nODE2rigid + cms.nModes
    Phit = np.tile(np.eye(3), (n, 1))                        # (3n, 3) unit translations
    MPhit = M @ Phit
    PhitTM = MPhit.T
    cms.xRef = cm.xyz.flatten()
    xRefTilde = _skew(cms.xRef)
    MxRefTilde = M @ xRefTilde
    cms.inertiaLocal = xRefTilde.T @ MxRefTilde
    cms.Mtt = PhitTM @ Phit
    cms.totalMass = cms.Mtt[0, 0]
    cms.PsiTilde = _skew(psi)
    cms.chiU = 1.0 / cms.totalMass * (PhitTM @ cms.xRef)
    cms.chiUtilde = _skew(cms.chiU)
    MPsi, MPsiTilde = M @ psi, M @ cms.PsiTilde
    w = _node_masses(M)
    if w is None:
        cms.mPsiTildePsi = cms.PsiTilde.T @ MPsi
        cms.mPsiTildePsiTilde = cms.PsiTilde.T @ MPsiTilde
    else:
        cms.mPsiTildePsi, cms.mPsiTildePsiTilde = _skew_mass_products(psi, w)
    cms.mPhitTPsi = Phit.T @ MPsi
    cms.mPhitTPsiTilde = Phit.T @ MPsiTilde
    cms.mXRefTildePsi = xRefTilde.T @ MPsi
    cms.mXRefTildePsiTilde = xRefTilde.T @ MPsiTilde
    cms.massMatrixFFRFreduced = np.zeros((cms.nODE2FFRFreduced, cms.nODE2FFRFreduced))
    cms.massMatrixFFRFreduced[0:3, 0:3] = cms.Mtt
    cms.massMatrixFFRFreduced[cms.nODE2rigid:, cms.nODE2rigid:] = cms.massMatrixReduced
    return cms


def add_flexible_chassis(mbs, reduction: ChassisReduction, gravity=GRAVITY_SAE,
                         position=(0.0, 0.0, 0.0), velocity=(0.0, 0.0, 0.0),
                         mass_damping: float = 0.0, stiffness_damping: float = 0.0,
                         name: str = "chassis", exudyn_inertia: bool = False
                         ) -> FlexibleChassis:
    """Add the chassis to ``mbs`` as an ``ObjectFFRFreducedOrder`` with gravity.

    The body frame coincides with the FE axes, shifted by ``position`` (the mesh reference
    positions are the FE node coordinates). Rayleigh damping D = a M_red + b K_red acts on the
    modal coordinates only (exudyn's ``massProportionalDamping``/``stiffnessProportionalDamping``).
    The inertia terms are ``mbd.ffrf_terms.FFRFInertia`` (the same equations, as BLAS products)
    unless ``exudyn_inertia`` asks for exudyn's own.
    """
    from exudyn.FEM import ObjectFFRFreducedOrderInterface

    cms = ffrf_interface(ObjectFFRFreducedOrderInterface(), reduction)
    added = cms.AddObjectFFRFreducedOrder(
        mbs, positionRef=list(map(float, position)), initialVelocity=list(map(float, velocity)),
        massProportionalDamping=mass_damping, stiffnessProportionalDamping=stiffness_damping,
        gravity=list(map(float, gravity)), name=name)
    body = added["oFFRFreducedOrder"]
    inertia = None
    if not exudyn_inertia:
        p_ref = mbs.GetNodeParameter(added["nRigidBody"], "referenceCoordinates")[3:7]
        inertia = FFRFInertia(cms, cms.dampingMatrixReduced, p_ref)
        mbs.SetObjectParameter(body, "computeFFRFterms", False)
        mbs.SetObjectParameter(body, "forceUserFunction", inertia.force)
        mbs.SetObjectParameter(body, "massMatrixUserFunction", inertia.mass_matrix)
    return FlexibleChassis(mbs, reduction, body, added["nRigidBody"],
                           added["nGenericODE2"], added["loadGravity"], inertia)
