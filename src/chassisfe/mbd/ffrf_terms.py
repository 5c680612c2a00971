"""The floating-frame inertia of the elastic chassis, evaluated as a few BLAS products.

exudyn's ``ObjectFFRFreducedOrder`` computes its mass matrix and quadratic velocity vector
(exudyn theory manual, ObjectFFRFreducedOrder; Zwoelfer & Gerstmayr, "The nodal-based
floating frame of reference formulation with modal reduction", Acta Mech. 232, 2021) from
the nine inertia invariants in element-by-element loops, and forms the Kronecker products
zeta (x) I (3m x 3) and I (x) omega (m x 3m) densely at every call: with the chassis's ~130
columns that was half of every Newton iteration of the bump (perf: 35 % of the process).
The same terms here, with the invariants reshaped once so that every product with the modal
coordinates zeta is a matrix-vector product (the largest, with the quadratic invariant
mPsiTildePsiTilde, 9 m^2 flops once per state), take ~0.15 ms for the mass matrix and the
forces together; the bump's dynamic part fell from 8.3 to 6.6 s with the same Newton
iterations. Nothing is neglected: all nine invariants enter, and tests/test_ffrf_terms.py
checks mass matrix and forces against exudyn's own to 1e-12 (measured 1e-16).

Notation (exudyn's): q = [R (3), p (4 Euler parameters), zeta (m)], A(p) the frame rotation,
G(p) the local G-matrix (omega_local = G p_t; for Euler parameters G_t p_t = 0), m the mass,
chi the centre of mass, J the inertia, Phi_t^T M Psi (3 x m), [Phi_t^T M Psi~] (3 x 3m),
[X_ref~^T M Psi] (3 x m), [X_ref~^T M Psi~] (3 x 3m), [Psi~^T M Psi] (3m x m),
[Psi~^T M Psi~] (3m x 3m). Contractions with zeta (x) I are written S(a) = sum_j a_j B_j
over the 3 x 3 blocks B_j of an invariant; S9(a, b) = sum_jk a_j b_k Z_jk."""

from __future__ import annotations

import numpy as np


def _cross(a, b) -> np.ndarray:
    """a x b of two 3-vectors (1 us; np.cross takes 16 us on vectors this small)."""
    return np.array([a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2],
                     a[0] * b[1] - a[1] * b[0]])


def _blocks(invariant: np.ndarray, n: int) -> np.ndarray:
    """(3, 3m) invariant -> (9, m): column j the 3 x 3 block j, so S(a) = (B @ a).reshape(3, 3)."""
    return np.ascontiguousarray(invariant.reshape(3, n, 3).transpose(0, 2, 1).reshape(9, n))


class FFRFInertia:
    """Mass matrix and generalized forces of the chassis's ``ObjectFFRFreducedOrder`` as
    exudyn user functions (``massMatrixUserFunction``, ``forceUserFunction``), to be used
    with ``computeFFRFterms=False``. ``cms`` is exudyn's ``ObjectFFRFreducedOrderInterface``
    after ``AddObjectFFRFreducedOrder`` (it holds the invariants); ``damping`` the reduced
    damping matrix (or None); ``reference_rotation`` the Euler parameters of the frame
    node's reference configuration (exudyn passes the coordinates relative to it). The
    force includes -K zeta - D zeta_t, which exudyn adds itself only with its own FFRF
    terms; gravity stays a ``LoadMassProportional``."""

    def __init__(self, cms, damping: np.ndarray | None = None, reference_rotation=(1, 0, 0, 0)):
        n = int(cms.nModes)
        self.n = n
        self.n_rigid = 7                       # 3 translations + 4 Euler parameters
        self.p0 = np.array(reference_rotation, dtype=float)   # the frame node's reference p
        self.mass = float(cms.totalMass)
        self.m_chi_skew = self.mass * np.asarray(cms.chiUtilde, dtype=float)
        self.inertia = np.asarray(cms.inertiaLocal, dtype=float)
        self.phi_psi = np.asarray(cms.mPhitTPsi, dtype=float)            # 3 x m
        self.phi_psi_tilde = _blocks(np.asarray(cms.mPhitTPsiTilde, dtype=float), n)
        self.x_psi = np.asarray(cms.mXRefTildePsi, dtype=float)          # 3 x m
        x_psi_tilde = np.asarray(cms.mXRefTildePsiTilde, dtype=float)    # 3 x 3m
        self.x_psi_tilde = _blocks(x_psi_tilde, n)
        self.x_psi_tilde_t = np.ascontiguousarray(x_psi_tilde.T)         # 3m x 3
        psi_psi = np.asarray(cms.mPsiTildePsi, dtype=float)              # 3m x m
        self.psi_psi_rows = np.ascontiguousarray(psi_psi.reshape(n, 3 * n))   # zeta^T-side
        self.psi_psi_t = np.ascontiguousarray(psi_psi.T)                 # m x 3m
        # Z[3j + a, 3k + b] -> row j, column (a, b, k): zeta @ it is T[a, b, k] below
        self.z_rows = np.ascontiguousarray(np.asarray(cms.mPsiTildePsiTilde, dtype=float)
                                           .reshape(n, 3, n, 3).transpose(0, 1, 3, 2)
                                           .reshape(n, 9 * n))
        self._last = (None, None)                # (zeta, T): mass and force share a state
        self.K = np.ascontiguousarray(np.asarray(cms.stiffnessMatrixReduced, dtype=float))
        self.D = None if damping is None or not np.any(damping) else np.ascontiguousarray(damping)
        size = self.n_rigid + n
        self._mass_matrix = np.zeros((size, size))
        self._mass_matrix[:3, :3] = self.mass * np.eye(3)
        self._mass_matrix[7:, 7:] = np.asarray(cms.massMatrixReduced, dtype=float)

    # -- kinematics of the frame ---------------------------------------------------------
    def _rotation(self, q) -> tuple[np.ndarray, np.ndarray]:
        """A(p) and the local G(p) of the Euler parameters p = p_ref + q[3:7]
        (omega_local = G p_t)."""
        e0, e1, e2, e3 = (q[3:7] + self.p0).tolist()       # Python floats: cheap arithmetic
        A = np.array([
            [1 - 2 * (e2 * e2 + e3 * e3), 2 * (e1 * e2 - e0 * e3), 2 * (e1 * e3 + e0 * e2)],
            [2 * (e1 * e2 + e0 * e3), 1 - 2 * (e1 * e1 + e3 * e3), 2 * (e2 * e3 - e0 * e1)],
            [2 * (e1 * e3 - e0 * e2), 2 * (e2 * e3 + e0 * e1), 1 - 2 * (e1 * e1 + e2 * e2)]])
        G = np.array([[-e1, e0, e3, -e2], [-e2, -e3, e0, e1], [-e3, e2, -e1, e0]])
        return A, 2.0 * G

    def _state(self, q):
        q = np.asarray(q, dtype=float)
        A, G = self._rotation(q)
        zeta = q[7:]
        base, T = self._last
        changed = None if base is None else np.flatnonzero(zeta != base)
        if changed is None or len(changed) > 1:
            # T[a, b, k] = sum_j zeta_j Z[3j + a, 3k + b]: every quadratic-invariant term
            T = (zeta @ self.z_rows).reshape(3, 3, self.n)
            self._last = (zeta.copy(), T)
        elif len(changed) == 1:
            # one modal coordinate perturbed from the last full state (exudyn differencing the
            # Newton matrix column by column): T is linear in zeta, so one row of Z updates it
            # (9 m flops for 9 m^2); the full state is kept as the base
            j = int(changed[0])
            T = T + (zeta[j] - base[j]) * self.z_rows[j].reshape(3, 3, self.n)
        c = self.m_chi_skew + (self.phi_psi_tilde @ zeta).reshape(3, 3)
        s8 = (self.x_psi_tilde @ zeta).reshape(3, 3)
        J = self.inertia + s8 + s8.T + T @ zeta
        return A, G, zeta, T, c, J

    # -- exudyn user functions -----------------------------------------------------------
    def mass_matrix(self, mbs, t, item, q, q_t):
        """M(q) (FFRF mass matrix, the invariant form of exudyn's ObjectFFRFreducedOrder)."""
        A, G, zeta, _, c, J = self._state(q)
        M = self._mass_matrix
        m_tr = -A @ c @ G
        M[:3, 3:7] = m_tr
        M[3:7, :3] = m_tr.T
        m_tf = A @ self.phi_psi
        M[:3, 7:] = m_tf
        M[7:, :3] = m_tf.T
        m_rf = -G.T @ (self.x_psi + (zeta @ self.psi_psi_rows).reshape(3, self.n))
        M[3:7, 7:] = m_rf
        M[7:, 3:7] = m_rf.T
        M[3:7, 3:7] = G.T @ J @ G
        return M

    def force(self, mbs, t, item, q, q_t):
        """Quadratic velocity vector and elastic forces (right-hand side, exudyn's sign)."""
        A, G, zeta, T, c, J = self._state(q)
        q_t = np.asarray(q_t, dtype=float)
        zeta_t = q_t[7:]
        w = G @ q_t[3:7]                                   # local angular velocity
        f = np.empty(self.n_rigid + self.n)
        c_t = (self.phi_psi_tilde @ zeta_t).reshape(3, 3)
        f[:3] = A @ (_cross(w, c @ w) + 2.0 * (c_t @ w))
        s8_t = (self.x_psi_tilde @ zeta_t).reshape(3, 3)
        f[3:7] = -G.T @ (_cross(w, J @ w) + 2.0 * ((s8_t + T @ zeta_t) @ w))
        # sum_ab w_a w_b (Z (zeta (x) w))_(3i+a), Z symmetric: from T with the roles swapped
        centrifugal = (self.x_psi_tilde_t @ w).reshape(self.n, 3) @ w \
            + w @ (w @ T.reshape(3, 3 * self.n)).reshape(3, self.n)
        coriolis = self.psi_psi_t @ np.outer(zeta_t, w).ravel()
        f[7:] = centrifugal + 2.0 * coriolis - self.K @ zeta
        if self.D is not None:
            f[7:] -= self.D @ zeta_t
        return f
