"""Mode bases for the floating-frame chassis: free-free normal modes and Craig-Bampton modes.

exudyn's ``ObjectFFRFreducedOrder`` writes the nodal displacements in its floating frame as
u_f = Psi zeta, and the rigid-body motion is carried by the frame itself (exudyn docs,
"Reference conditions" of the CMS theory section; Zwoelfer & Gerstmayr, Acta Mech. 2021). So
the basis Psi must not contain rigid-body motion, or the mass matrix of the body is singular.
exudyn's own helpers get that by dropping the 6 rigid eigenmodes, or by attaching the first
interface to the frame (``ComputeHurtyCraigBamptonModes(excludeRigidBodyMotion=True)``); the
latter needs an interface of several nodes, and with single-node interfaces (our suspension
pickups) that function builds a rank-deficient basis.

Here both bases satisfy the mean-axis (Tisserand) conditions R^T M Psi = 0 (Shabana,
*Dynamics of Multibody Systems*, 4th ed., Sec. 5.7 on reference conditions; Canavin &
Likins, J. Spacecraft 14, 1977): elastic shapes carry no linear or angular momentum about the
frame. The Craig-Bampton space (Craig & Bampton, AIAA J. 6, 1968: static constraint modes for
every interface DOF plus fixed-interface normal modes) contains the rigid-body motions when the
interface nodes are not collinear; solving the reduced free-free eigenproblem in that space
separates them out exactly (its 6 zero modes are the rigid fields, since K R = 0), and the
remaining columns are M-orthonormal and K-diagonal, which exudyn keeps sparse.

The few lowest modes of the large (condensed, dense-stiffness) problems come from shift-invert
Lanczos (``_lowest_modes``) rather than a dense generalized ``eigh``, which reduces the whole
matrix to tridiagonal form for 20 of its thousands of modes. The Craig-Bampton basis never
forms the dense condensed stiffness: its solves are one sparse factor of the FE stiffness
with the interface held (``CondensedModel.fixed_solver``: the Schur complement's inverse is the
translation block of the inverse), its products K3 X sparse ones (``stiffness_product``). A
dense Cholesky solve of the 3771 inner DOFs of the example read its 114 MB factor each time
(19 ms; the cut-off rule's 3 Lanczos runs made 329 of them, 6.2 s); the sparse ones cost
~1 ms.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla
import scipy.sparse.linalg as spla

from ..fe.blas import one_blas_thread
from ..fe.solvers import start_vector
from .condensed import CondensedModel

N_RIGID = 6
DENSE_BELOW = 300       # below this size (or for most of the modes) a dense eigh is cheaper


@dataclass(frozen=True)
class ModeBasis:
    """Columns of ``matrix`` (3n, m): M-orthonormal elastic shapes without rigid-body content.

    ``frequencies_hz`` (m,): sqrt(Psi_k^T K Psi_k) / 2 pi, the free-free frequency of each column
    (for Craig-Bampton, of the reduced model). ``interface_nodes``: mesh indices of the interface
    nodes the basis was built for (empty for normal modes).
    """

    matrix: np.ndarray
    frequencies_hz: np.ndarray
    kind: str
    interface_nodes: np.ndarray

    @property
    def n_modes(self) -> int:
        return self.matrix.shape[1]


@one_blas_thread                                   # dense factors: see fe.blas
def free_free_modes(cm: CondensedModel, n_modes: int) -> ModeBasis:
    """The first ``n_modes`` elastic free-free normal modes of the condensed model."""
    _require_free(cm)
    n_max = cm.n_dof - N_RIGID
    n_modes = min(int(n_modes), n_max)
    k = N_RIGID + n_modes
    if _use_dense(cm.n_dof, k):
        w2, phi = sla.eigh(cm.K, cm.M.toarray(), subset_by_index=[0, k - 1])
    else:
        # negative shift (1 Hz): K - sigma M is positive definite although K is singular
        sigma = -(2 * np.pi) ** 2
        cho = sla.cho_factor(cm.K - sigma * cm.M.toarray())
        w2, phi = _lowest_modes(cm.M, k, _cho_solver(cho), sigma)
    basis = _remove_rigid(cm, phi[:, N_RIGID:])
    return ModeBasis(basis, _frequencies(w2[N_RIGID:]), "normal", np.array([], dtype=int))


@one_blas_thread
def craig_bampton_modes(cm: CondensedModel, interface_nodes, n_modes: int | None,
                        inertia_modes: bool = True, cutoff_hz: float | None = None
                        ) -> ModeBasis:
    """Craig-Bampton basis for interface nodes (mesh indices) with ``n_modes`` fixed-interface
    modes (``None``: every fixed-interface mode below ``cutoff_hz``), turned into free-free,
    mean-axis, M-orthonormal shapes.

    Together with the rigid-body motion of the frame the columns span the Craig-Bampton space,
    so loads at interface nodes (the suspension pickups) are represented statically exactly.
    Distributed loads are not: gravity and the inertia of the frame's acceleration load every
    tube, and the few fixed-interface modes kept miss most of that sag. With ``inertia_modes``
    the fixed-interface static responses to the 6 rigid-body inertia loads M R are added
    (modal truncation augmentation: Dickens, Nakagawa & Wittbrodt, Comput. Struct. 62, 1997),
    which makes the static settle under gravity exact. Columns: 3 * len(interface_nodes) +
    n_modes (+ 6 with inertia modes) - 6.
    """
    _require_free(cm)
    nodes = np.unique(np.asarray(interface_nodes, dtype=int))
    _require_non_collinear(cm.xyz[nodes])
    b = (3 * nodes[:, None] + np.arange(3)).ravel()
    inner = np.setdiff1d(np.arange(cm.n_dof), b)
    M = cm.M                                       # M sparse (lumped)
    Mii = M[inner][:, inner]
    if n_modes is None:
        if cutoff_hz is None:
            raise ValueError("give n_modes or cutoff_hz")
        cutoff_omega2 = (2 * np.pi * float(cutoff_hz)) ** 2

    solve = cm.fixed_solver(b)                     # fixed interface: positive definite, sparse
    if n_modes is None:
        phi = _modes_below(cm, inner, Mii, solve, cutoff_omega2)
    else:
        n_fixed = min(int(n_modes), len(inner))
        phi = np.zeros((len(inner), 0))
        if n_fixed and _use_dense(len(inner), n_fixed):
            _, phi = sla.eigh(cm.K[np.ix_(inner, inner)], Mii.toarray(),
                              subset_by_index=[0, n_fixed - 1])
        elif n_fixed:                              # shift 0: K_ii is positive definite
            _, phi = _lowest_modes(Mii, n_fixed, solve, 0.0)
    unit = np.zeros((cm.n_dof, len(b)))
    unit[b, np.arange(len(b))] = 1.0
    psi = np.zeros((cm.n_dof, len(b) + phi.shape[1]))
    psi[:, :len(b)] = unit                         # constraint modes: unit interface DOF,
    psi[inner, :len(b)] = -solve(cm.stiffness_product(unit)[inner])  # interior in equilibrium
    psi[inner, len(b):] = phi                      # fixed-interface normal modes
    if inertia_modes:
        extra_i = _inertia_load_modes(cm, solve, inner, Mii, phi)
        extra = np.zeros((cm.n_dof, extra_i.shape[1]))
        extra[inner] = extra_i
        psi = np.hstack([psi, extra])

    # reduced free-free problem in the CB space: 6 zero modes (the rigid fields) + elastic ones
    Kr = psi.T @ cm.stiffness_product(psi)
    Mr = psi.T @ (M @ psi)
    w2, v = sla.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
    basis = _remove_rigid(cm, psi @ v[:, N_RIGID:])
    return ModeBasis(basis, _frequencies(w2[N_RIGID:]), "craig-bampton", nodes)


def _inertia_load_modes(cm: CondensedModel, solve, inner: np.ndarray, Mii: np.ndarray,
                        phi: np.ndarray) -> np.ndarray:
    """Fixed-interface static responses K_ii^-1 (M R)_i (``solve``) to unit rigid-body
    accelerations, M-orthogonalised against the kept fixed-interface modes ``phi`` and among
    themselves (directions already in the span are dropped, so the reduced mass stays
    regular)."""
    R = cm.rigid_body_fields(about=cm.centre_of_mass())
    X = solve((cm.M @ R)[inner])
    X -= phi @ (phi.T @ (Mii @ X))
    X -= phi @ (phi.T @ (Mii @ X))                 # twice: classical Gram-Schmidt re-pass
    gram = X.T @ (Mii @ X)
    w, v = np.linalg.eigh(0.5 * (gram + gram.T))
    keep = w > 1e-10 * max(w.max(), 1e-300)
    return X @ (v[:, keep] / np.sqrt(w[keep]))


def _modes_below(cm: CondensedModel, inner: np.ndarray, Mii, solve, w2_cut: float,
                 first: int = 16) -> np.ndarray:
    """The fixed-interface modes with w^2 <= ``w2_cut`` (``solve``: K_ii^-1), by Lanczos for
    ``first`` modes, doubled until one is above the cut-off."""
    n = len(inner)
    k = first
    while True:
        if _use_dense(n, k):
            w2, phi = sla.eigh(cm.K[np.ix_(inner, inner)], Mii.toarray())
            break
        w2, phi = _lowest_modes(Mii, k, solve, 0.0)
        if w2[-1] > w2_cut:
            break
        k *= 2
    return phi[:, w2 <= w2_cut]


@one_blas_thread
def fixed_interface_frequencies(cm: CondensedModel, interface_nodes, n_modes: int) -> np.ndarray:
    """The lowest ``n_modes`` frequencies (Hz) of the chassis with the interface nodes fixed:
    what a cut-off frequency selects (:func:`craig_bampton_modes`)."""
    nodes = np.unique(np.asarray(interface_nodes, dtype=int))
    b = (3 * nodes[:, None] + np.arange(3)).ravel()
    inner = np.setdiff1d(np.arange(cm.n_dof), b)
    Mii = cm.M[inner][:, inner]
    k = min(int(n_modes), len(inner))
    if _use_dense(len(inner), k):
        w2 = sla.eigh(cm.K[np.ix_(inner, inner)], Mii.toarray(), eigvals_only=True,
                      subset_by_index=[0, k - 1])
    else:
        w2, _ = _lowest_modes(Mii, k, cm.fixed_solver(b), 0.0)
    return _frequencies(w2)


def _use_dense(n: int, k: int) -> bool:
    """Lanczos needs k < n - 1 and pays off only for a few modes of a large matrix."""
    return n <= DENSE_BELOW or 3 * k >= n


def _cho_solver(cho):
    """(K - sigma M)^-1 x through a dense Cholesky factor (``sla.cho_factor``); the factor was
    checked when it was made: not again (a pass over n^2 numbers) per solve."""
    return lambda x: sla.cho_solve(cho, x, check_finite=False)


def _lowest_modes(M, k: int, solve, sigma: float) -> tuple[np.ndarray, np.ndarray]:
    """The ``k`` eigenpairs of K phi = w^2 M phi nearest ``sigma`` (below the lowest, so the
    lowest ones), ascending, M-normalised, by shift-invert Lanczos with ``solve`` x =
    (K - sigma M)^-1 x (a sparse factor, ``CondensedModel.fixed_solver``, or
    :func:`_cho_solver`)."""
    n = M.shape[0]
    opinv = spla.LinearOperator((n, n), matvec=solve, dtype=float)
    # A is only used through OPinv in shift-invert mode
    a = spla.LinearOperator((n, n), matvec=lambda x: x, dtype=float)
    w2, phi = spla.eigsh(a, k=k, M=M, sigma=sigma, which="LM", OPinv=opinv, v0=start_vector(n))
    order = np.argsort(w2)
    return w2[order], phi[:, order]


def _frequencies(w2: np.ndarray) -> np.ndarray:
    return np.sqrt(np.abs(w2)) / (2 * np.pi)


def _remove_rigid(cm: CondensedModel, shapes: np.ndarray) -> np.ndarray:
    """Project out rigid-body content (round-off of the eigensolver) and M-orthonormalise.

    P = I - R (R^T M R)^-1 R^T M leaves K-diagonality intact because K R = 0."""
    R = cm.rigid_body_fields(about=cm.centre_of_mass())
    MR = cm.M @ R
    shapes = shapes - R @ np.linalg.solve(R.T @ MR, MR.T @ shapes)
    gen = np.einsum("ij,ij->j", shapes, cm.M @ shapes)
    return shapes / np.sqrt(gen)


def _require_free(cm: CondensedModel) -> None:
    """The floating frame takes the rigid-body motion: the structure itself must be free."""
    R = cm.rigid_body_fields(about=cm.centre_of_mass())
    # |K3| <= max diag K3 <= max |K_tt| (K3 is K_tt less a positive semi-definite part)
    k_max = abs(cm.condensation.Ktt).max() if cm.n_dof else 0.0
    scale = k_max * np.abs(R).max() * np.sqrt(cm.n_dof)
    if np.abs(cm.stiffness_product(R)).max() > 1e-8 * scale:
        raise ValueError("the condensed chassis is supported (rigid-body motion strains it); "
                         "an FFRF body must be free-free: put supports in the multibody model")


def _require_non_collinear(xyz: np.ndarray) -> None:
    if len(xyz) < 3:
        raise ValueError(f"Craig-Bampton needs at least 3 non-collinear interface nodes "
                         f"(got {len(xyz)}); with fewer use free_free_modes")
    s = np.linalg.svd(xyz - xyz.mean(axis=0), compute_uv=False)
    if s[1] <= 1e-9 * max(s[0], 1e-300):
        raise ValueError("the interface nodes are collinear: fixing them leaves the rotation "
                         "about their line free; add a non-collinear interface node")
