"""Inertia relief on the condensed chassis the multibody FFRF body uses
(``mbd/condensed.py``): the distilled instants' check of the FFRF deformation against the
equivalent static one (analyses/loads/distill.py, its module docstring), one sparse
factorisation for every case; the FFRF basis and its reduced stiffness.

The condensed stiffness K3 = K_tt - K_tr K_rr^-1 K_rt is dense (every node coupled with
every other, (3n)^2 doubles), so nothing here forms it: the inertia-relief system
[K3, M R; (M R)^T, 0] [u; l] = [F - M R a; 0] is solved in the FE coordinates before the
condensation, [K_tt, K_tr, M R; K_rt, K_rr, 0; (M R)^T, 0, 0], where eliminating the unloaded
rotations q_r gives back the condensed system exactly (static condensation; Guyan, AIAA J. 3,
1965), and u^T K3 u is u^T (K3 u) by the condensation's sparse product. On the example that
is one sparse LU of ~7700 unknowns instead of forming the dense K3 (115 MB) and its dense LU
of 3800: 0.4 s of a distillation instead of 5.8 s, which was bandwidth-bound (two workers
slowed each other)."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ...fe.coupling import distributing_coupling
from ...mbd.flexible import nearby_mesh_nodes
from ...mbd.vehicle import VehicleMBD
from ...model.loadcases import LoadCase


@dataclass
class CondensedSolver:
    """Inertia relief on the condensed chassis the FFRF body uses, one sparse factorisation
    (module docstring) for every case; the FFRF basis and its reduced stiffness."""

    vm: VehicleMBD
    lu: spla.SuperLU = field(init=False)
    Kr_lu: tuple = field(init=False)

    def __post_init__(self) -> None:
        if self.vm.reduction is None:
            raise ValueError("the condensed solver needs the flexible chassis (a reduction)")
        self.reduction = self.vm.reduction
        cm = self.reduction.condensed
        self.centre = cm.centre_of_mass()
        self.R = cm.rigid_body_fields(about=self.centre)
        self.M = cm.M.tocsr() if sp.issparse(cm.M) else sp.csr_matrix(np.asarray(cm.M))
        self.MR = np.asarray(self.M @ self.R)
        self._RtMR = self.R.T @ self.MR
        c = cm.condensation
        self._t = c.t
        n_q, k = c.K_q.shape[0], self.R.shape[1]
        C = np.zeros((n_q, k))
        C[c.t] = self.MR                           # the mean-axis condition on translations
        C = sp.csc_matrix(C)
        # a saddle-point matrix: SuperLU with its default (partial) pivoting
        self.lu = spla.splu(sp.bmat([[c.K_q, C], [C.T, None]], format="csc"))
        self._n = n_q + k
        self.psi = self.reduction.basis.matrix
        self.Kr = self.reduction.reduced_stiffness()
        self.Kr_lu = sla.cho_factor(0.5 * (self.Kr + self.Kr.T))
        self._moments: dict[str, np.ndarray] = {}

    def load_vector(self, case: LoadCase, parts=None) -> np.ndarray:
        """Nodal forces on the condensed chassis plus the body load M b of ``case``: the
        ``parts`` (node, six components, on a rigid marker?) of :func:`load_parts_at`, or the
        case's loads (six components: on a rigid marker). A point force acts at its node (a
        position marker); a load on a rigid marker as that marker spreads it, over the node
        and its neighbours ``marker_rings`` elements away with equal weights, through the
        transpose of the marker's (distributing-coupling) kinematics about the node."""
        cm = self.reduction.condensed
        if parts is None:
            parts = [(n, np.asarray(v, float), len(v) > 3) for n, v in case.loads.items()]
        F = np.zeros(cm.n_dof)
        for node, v, marker in parts:
            j = cm.labels.index(node)
            if marker:
                F += self.marker_pattern(node) @ np.asarray(v[:6])
            else:
                F[3 * j:3 * j + 3] += v[:3]
        b = case.body_load(cm.xyz, self.centre).ravel()
        return F + self.M @ b

    def marker_pattern(self, node: str) -> np.ndarray:
        """(3n, 6) nodal forces of a unit force and moment at ``node`` on its rigid marker."""
        if node not in self._moments:
            red, cm = self.reduction, self.reduction.condensed
            j = cm.labels.index(node)
            ids = nearby_mesh_nodes(red.adjacency, j, self.vm.options.marker_rings)
            G = distributing_coupling(cm.xyz[ids], np.ones(len(ids)), cm.xyz[j])
            P = np.zeros((cm.n_dof, 6))
            P[(3 * ids[:, None] + np.arange(3)).ravel()] = G.T
            self._moments[node] = P
        return self._moments[node]

    def static(self, case: LoadCase, parts=None) -> np.ndarray:
        """Elastic displacement (3n,) by inertia relief, mean-axis."""
        F = self.load_vector(case, parts)
        a = np.linalg.solve(self._RtMR, self.R.T @ F)
        rhs = np.zeros(self._n)
        rhs[self._t] = F - self.MR @ a
        return self.lu.solve(rhs)[self._t]

    def basis_static(self, case: LoadCase, parts=None) -> np.ndarray:
        """The static response within the FFRF basis: Psi K_r^-1 Psi^T F."""
        return self.psi @ sla.cho_solve(self.Kr_lu,
                                        self.psi.T @ self.load_vector(case, parts))

    def energy(self, u: np.ndarray) -> float:
        """u^T K3 u / 2 (J) by the condensation's sparse product (no dense K3)."""
        return float(0.5 * u @ self.reduction.condensed.stiffness_product(u))

    def relative(self, u: np.ndarray, ref: np.ndarray) -> float:
        return float(np.sqrt(self.energy(u - ref) / max(self.energy(ref), 1e-300)))


# --- the whole distillation ----------------------------------------------------------------
