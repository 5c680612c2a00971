"""Inertia relief on the condensed chassis the multibody FFRF body uses
(``mbd/condensed.py``): the distilled instants' check of the FFRF deformation against the
equivalent static one (analyses/loads/distill.py, its module docstring), one dense factorisation for
every case; the FFRF basis and its reduced stiffness."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ...fe.coupling import distributing_coupling
from ...mbd.flexible import nearby_mesh_nodes
from ...mbd.vehicle import VehicleMBD
from ...model.loadcases import LoadCase


@dataclass
class CondensedSolver:
    """Inertia relief on the condensed chassis the FFRF body uses (dense: K is dense there),
    one factorisation for every case; the FFRF basis and its reduced stiffness."""

    vm: VehicleMBD
    lu: tuple = None
    Kr_lu: tuple = None

    def __post_init__(self):
        cm = self.vm.reduction.condensed
        self.centre = cm.centre_of_mass()
        self.R = cm.rigid_body_fields(about=self.centre)
        self.M = cm.M.toarray() if hasattr(cm.M, "toarray") else np.asarray(cm.M)
        MR = self.M @ self.R
        self.MR = MR
        k = self.R.shape[1]
        A = np.block([[cm.K, MR], [MR.T, np.zeros((k, k))]])
        self.lu = sla.lu_factor(A)
        psi = self.vm.reduction.basis.matrix
        self.psi = psi
        self.Kr = psi.T @ cm.K @ psi
        self.Kr_lu = sla.cho_factor(0.5 * (self.Kr + self.Kr.T))
        self._moments: dict[str, np.ndarray] = {}

    def load_vector(self, case: LoadCase, parts=None) -> np.ndarray:
        """Nodal forces on the condensed chassis plus the body load M b of ``case``: the
        ``parts`` (node, six components, on a rigid marker?) of :func:`load_parts_at`, or the
        case's loads (six components: on a rigid marker). A point force acts at its node (a
        position marker); a load on a rigid marker as that marker spreads it, over the node
        and its neighbours ``marker_rings`` elements away with equal weights, through the
        transpose of the marker's (distributing-coupling) kinematics about the node."""
        cm = self.vm.reduction.condensed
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
            red, cm = self.vm.reduction, self.vm.reduction.condensed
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
        a = np.linalg.solve(self.R.T @ self.MR, self.R.T @ F)
        rhs = np.concatenate([F - self.MR @ a, np.zeros(self.R.shape[1])])
        return sla.lu_solve(self.lu, rhs)[:len(F)]

    def basis_static(self, case: LoadCase, parts=None) -> np.ndarray:
        """The static response within the FFRF basis: Psi K_r^-1 Psi^T F."""
        return self.psi @ sla.cho_solve(self.Kr_lu,
                                        self.psi.T @ self.load_vector(case, parts))

    def energy(self, u: np.ndarray) -> float:
        return float(0.5 * u @ (self.vm.reduction.condensed.K @ u))

    def relative(self, u: np.ndarray, ref: np.ndarray) -> float:
        return float(np.sqrt(self.energy(u - ref) / max(self.energy(ref), 1e-300)))


# --- the whole distillation ----------------------------------------------------------------
