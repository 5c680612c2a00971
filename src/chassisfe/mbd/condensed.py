"""The chassis FE model condensed onto 3 translational DOF per node (exudyn FFRF wants that).

exudyn's FFRF bodies (``ObjectFFRFreducedOrder``) carry 3 displacement coordinates per mesh node,
our beams 6. With the lumped mass of ``fe`` (translational only, zero rotary inertia) the beam
rotations are massless and unloaded, so eliminating them by static condensation
(Guyan, AIAA J. 3, 1965; here exact, not an approximation) loses nothing:

    K3 = K_tt - K_tr K_rr^-1 K_rt,        M3 = M_tt,        theta = -K_rr^-1 K_rt u.

The constraints of the FE model (u = T q + g, ``FEModel.reduction``) are applied first; the
retained coordinates are the translations of nodes whose three translations are all masters,
everything else that is a master (rotations, a partly constrained node's free translations)
is condensed. That is exact only if what is condensed carries no mass: a point mass with
rotary inertia is refused rather than silently approximated.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Callable

import numpy as np
import scipy.sparse as sp

from ..errors import SolverError
from ..fe.dofs import DOFS_PER_NODE
from ..fe.model import FEModel
from ..fe.blas import one_blas_thread
from ..fe.solvers import factor_symmetric


@dataclass(frozen=True)
class CondensedModel:
    """Stiffness and mass on 3 translations per kept node, node-major (x, y, z of node 0, ...).

    ``nodes`` are the FE node indices of the kept (mesh) nodes in order, ``labels`` their names.
    ``M`` is sparse (diagonal for tube frames). The stiffness is kept as its sparse parts
    (:class:`Condensation`: K_tt, K_tr and one sparse factor of K_rr), made on first use:
    condensing the rotations of a connected frame couples every node with every other
    (K_rr^-1 is full), so K3 itself is dense, (3n)^2 doubles (118 MB on the example). The
    basis needs only products K3 X and fixed-interface solves, both sparse
    (:meth:`stiffness_product`, :meth:`fixed_solver`); :attr:`K` forms the dense K3 once, for
    the analyses that want it (``analyses/loads/condensed_solver.py``, ``free_free_modes``).
    """

    nodes: np.ndarray
    labels: tuple[str, ...]
    xyz: np.ndarray
    M: sp.csr_matrix
    _source: Callable[[], "Condensation"]   # the FE model's condensation (made when first used)
    _memo: dict = field(default_factory=dict, compare=False, repr=False)

    @property
    def condensation(self) -> "Condensation":
        if "c" not in self._memo:
            self._memo["c"] = self._source()
        return self._memo["c"]

    @property
    def K(self) -> np.ndarray:
        """The dense condensed stiffness K3 (3n, 3n), formed on first use and kept."""
        return self.condensation.dense()

    def stiffness_product(self, X: np.ndarray) -> np.ndarray:
        """K3 X without forming K3: K_tt X - K_tr K_rr^-1 K_rt X (sparse)."""
        return self.condensation.product(X)

    def fixed_solver(self, fixed: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """``solve(F)`` = K3_ii^-1 F for loads F on the DOFs not in ``fixed`` (condensed DOF
        indices, ascending order of the rest), by one sparse factor of the FE stiffness with
        those translations held (kept per ``fixed``): the Schur complement's inverse is the
        translation block of the inverse, so no dense K3 is needed."""
        return self.condensation.fixed_solver(fixed)

    @property
    def n_nodes(self) -> int:
        return len(self.nodes)

    @property
    def n_dof(self) -> int:
        return 3 * len(self.nodes)

    def mesh_index(self, fe_node: int) -> int:
        """Position of an FE node among the kept nodes (exudyn's mesh node number)."""
        hit = np.flatnonzero(self.nodes == fe_node)
        if not len(hit):
            raise KeyError(f"FE node {fe_node} is not a node of the condensed model")
        return int(hit[0])

    def total_mass(self) -> float:
        """e_x^T M e_x for the unit translation e_x (M need not be diagonal)."""
        ex = self.rigid_body_fields()[:, 0]
        return float(ex @ (self.M @ ex))

    def centre_of_mass(self) -> np.ndarray:
        """(Phi_t^T M x) / m with Phi_t the unit translations (exudyn's chi_u)."""
        t = self.rigid_body_fields()[:, :3]
        return t.T @ (self.M @ self.xyz.ravel()) / self.total_mass()

    def rigid_body_fields(self, about=None) -> np.ndarray:
        """(3n, 6) unit translations x, y, z and small rotations about x, y, z through ``about``."""
        r = self.xyz - (np.zeros(3) if about is None else np.asarray(about, dtype=float))
        R = np.zeros((self.n_nodes, 3, 6))
        R[:, :, :3] = np.eye(3)
        for k in range(3):
            R[:, :, 3 + k] = np.cross(np.eye(3)[k], r)
        return R.reshape(-1, 6)

    def expand(self, u3: np.ndarray) -> np.ndarray:
        """Full 6-DOF FE displacements (rotations recovered) from 3-DOF displacements.

        Valid for states with no load on the condensed (rotation) DOFs, which holds here."""
        return self.condensation.expand(np.asarray(u3, dtype=float))


class Condensation:
    """K3 = K_tt - K_tr K_rr^-1 K_rt as its sparse parts (reduced FE coordinates q: ``t`` the
    kept translations, ``r`` the condensed rest) and one SuperLU factor of K_rr."""

    def __init__(self, K: sp.csr_matrix, t: np.ndarray, r: np.ndarray, reduction) -> None:
        self.K_q, self.t, self.r, self.reduction = K, t, r, reduction
        self.Ktt, self.Ktr = K[t][:, t].tocsr(), K[t][:, r].tocsr()
        self.lu = None
        if len(r):
            try:
                self.lu = factor_symmetric(K[r][:, r])      # K_rr is SPD: a symmetric ordering
            except RuntimeError as exc:
                raise SolverError(f"rotation stiffness K_rr is singular ({exc}): a node has no "
                                  "bending/torsion restraint (a pin-jointed or hanging node?)"
                                  ) from None
        self._dense: np.ndarray | None = None
        self._fixed: dict[bytes, Callable] = {}

    def rotations(self, U: np.ndarray) -> np.ndarray:
        """q_r = -K_rr^-1 K_rt U for translations U (n_t,) or (n_t, k)."""
        if self.lu is None:
            return np.zeros((0,) + U.shape[1:])
        return -self.lu.solve(np.asarray(self.Ktr.T @ U, dtype=float))

    def product(self, U: np.ndarray) -> np.ndarray:
        return self.Ktt @ U + self.Ktr @ self.rotations(U)

    @one_blas_thread  # SuperLU's solve for thousands of columns: 1 s on one thread, 5-8 s on two
    def dense(self) -> np.ndarray:
        if self._dense is None:
            K3 = self.Ktt.toarray()
            if self.lu is not None:
                K3 -= self.Ktr @ self.lu.solve(self.Ktr.T.toarray())   # K_rr^-1 K_rt, dense
            self._dense = 0.5 * (K3 + K3.T)                            # symmetric to round-off
        return self._dense

    def expand(self, u3: np.ndarray) -> np.ndarray:
        q = np.zeros(self.K_q.shape[0])
        q[self.t] = u3
        q[self.r] = self.rotations(u3)
        return self.reduction.expand(q)

    def fixed_solver(self, fixed: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        fixed = np.unique(np.asarray(fixed, dtype=np.int64))
        key = fixed.tobytes()
        if key not in self._fixed:
            n_q = self.K_q.shape[0]
            held = np.zeros(n_q, dtype=bool)
            held[self.t[fixed]] = True
            free = np.flatnonzero(~held)
            where = np.full(n_q, -1)
            where[free] = np.arange(len(free))
            loaded = where[np.delete(self.t, fixed)]          # the inner translations
            try:
                lu = factor_symmetric(self.K_q[free][:, free])
            except RuntimeError as exc:
                raise SolverError(f"the chassis with its interface held is singular ({exc})"
                                  ) from None

            def solve(F: np.ndarray) -> np.ndarray:
                rhs = np.zeros((len(free),) + F.shape[1:])
                rhs[loaded] = F
                return lu.solve(rhs)[loaded]
            self._fixed[key] = solve
        return self._fixed[key]


def condense_rotations(model: FEModel) -> CondensedModel:
    """Condense an FE model (beams, springs, masses; constraints applied) onto 3 DOF per node.

    The stiffness is kept as the Schur complement's sparse parts with one sparse factor of
    K_rr (SuperLU through scipy, symmetric ordering: ``fe.solvers.factor_symmetric``;
    :class:`Condensation`), formed here; the translational mass is the model's lumped mass.
    """
    c, M, kept_nodes = _split(model)
    labels = tuple(model.labels[i] for i in kept_nodes)
    return CondensedModel(kept_nodes, labels, model.xyz[kept_nodes].copy(),
                          M[c.t][:, c.t].tocsr(), lambda: c)


def lazy_condensation(model: FEModel) -> Callable[[], Condensation]:
    """The condensation of ``model`` made when first asked for (a cached reduction's)."""
    return lambda: _split(model)[0]


def _split(model: FEModel) -> tuple[Condensation, sp.csr_matrix, np.ndarray]:
    red = model.reduction()
    if np.any(red.g):
        raise ValueError("the FE model prescribes non-zero displacements; condense the free model")
    K = red.reduce_matrix(model.stiffness()).tocsr()
    M = red.reduce_matrix(model.mass(lumped=True)).tocsr()
    masters = red.masters
    node, comp = np.divmod(masters, DOFS_PER_NODE)
    is_trans = comp < 3
    # a node is kept when its three translations are all masters
    count = np.bincount(node[is_trans], minlength=model.n_nodes)
    kept_nodes = np.flatnonzero(count == 3)
    keep = is_trans & np.isin(node, kept_nodes)
    t, r = np.flatnonzero(keep), np.flatnonzero(~keep)
    _check_massless(M, r, masters, model)
    return Condensation(K, t, r, red), M, kept_nodes


def _check_massless(M: sp.csr_matrix, condensed: np.ndarray, masters: np.ndarray,
                    model: FEModel) -> None:
    """Refuse mass on condensed DOFs: condensation would then be an approximation."""
    if not len(condensed):
        return
    weight = np.asarray(abs(M[condensed]).sum(axis=1)).ravel()
    heavy = condensed[weight > 0]
    if len(heavy):
        nodes = sorted({model.labels[int(masters[i]) // DOFS_PER_NODE] for i in heavy})
        raise ValueError("rotary inertia (or mass on a partly constrained node) at "
                         f"{', '.join(nodes[:8])}: condensing rotations would not be exact; "
                         "model that inertia as a separate rigid body in the multibody model")
