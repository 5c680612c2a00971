"""Linear static and modal solvers on assembled sparse matrices.

- ``solve_static``: K u = F for many load cases from one sparse LU factorisation of the
  reduced stiffness T^T K T.
- ``solve_modes``: (K - w^2 M) phi = 0 by shift-invert Lanczos (ARPACK via scipy eigsh) with a
  negative shift, so free-free (singular K) structures factor. Rigid-body modes are found,
  counted against what the supports allow, and kept apart; more zero-frequency modes than
  that is a mechanism and is reported with the nodes that move.

Both factor their (symmetric) matrix with ``factor_symmetric``: SuperLU's default COLAMD
ordering works on A^T A and fills these matrices 3-5 times more than a minimum-degree ordering
of A + A^T; with the diagonal as pivots (SPD or positively shifted) the symmetric structure is
kept. The eigensolver gets that factor as its shift-invert operator, so it factors once.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import MechanismError, SolverError
from .blas import one_blas_thread, single_blas_thread
from .constraints import Reduction
from .dofs import DOFS_PER_NODE


def _identity(n):
    return Reduction(sp.identity(n, format="csr"), np.zeros(n), np.arange(n), np.array([], int))


def _active(Kr, Mr=None):
    """Reduced DOFs that carry stiffness or mass (a DOF with neither is simply absent)."""
    has = np.asarray(abs(Kr).sum(axis=1)).ravel() > 0
    if Mr is not None:
        has |= np.asarray(abs(Mr).sum(axis=1)).ravel() > 0
    return np.flatnonzero(has)


def start_vector(n: int) -> np.ndarray:
    """ARPACK's starting vector: a fixed pseudo-random one, so a run repeats to the last digit
    (ARPACK's own is drawn anew each call: frequencies then differ at 1e-9 between runs and
    the rigid-body modes' round-off wholesale). Random, not constant: a constant vector is
    symmetric and nearly orthogonal to the antisymmetric modes of a symmetric car."""
    return np.random.default_rng(20120).uniform(-1.0, 1.0, n)


def factor_symmetric(A: sp.spmatrix, ordered: bool = False) -> spla.SuperLU:
    """SuperLU factor of a symmetric matrix that needs no pivoting (SPD, or K - sigma M with
    sigma < 0): symmetric minimum-degree ordering, diagonal pivots (module docstring).
    ``ordered``: A's rows and columns are already in a fill-reducing order
    (``symmetric_order``), kept as they are (no ordering computed, a fifth of the time for
    the 14 000-DOF Semi-monocoque). Raises RuntimeError on an exactly singular matrix, as
    ``splu``."""
    return spla.splu(sp.csc_matrix(A), permc_spec="NATURAL" if ordered else "MMD_AT_PLUS_A",
                     diag_pivot_thresh=0.0, options={"SymmetricMode": True})


def symmetric_order(A: sp.spmatrix) -> np.ndarray:
    """``factor_symmetric``'s pivot order p of A: A[p][:, p] factors with ``ordered=True`` to
    the same fill, for every matrix of A's pattern (one ordering for a sizing run)."""
    return np.argsort(factor_symmetric(A).perm_c)


@one_blas_thread
def solve_static(K: sp.spmatrix, F: np.ndarray, reduction: Reduction | None = None,
                 labels=None) -> np.ndarray:
    """Displacements (n_dof,) or (n_dof, n_cases) for loads F of the same shape (one BLAS
    thread: SuperLU's solve of many load cases took 16x longer per case on two OpenBLAS
    threads than on one when the other core was busy, 20 against 1.2 ms for 14 000 DOF)."""
    red = reduction or _identity(K.shape[0])
    Kr = red.reduce_matrix(K)
    Fr = red.reduce_load(F, K)
    act = _active(Kr)
    Ka = Kr[act][:, act].tocsc()
    try:
        lu = factor_symmetric(Ka)
    except RuntimeError as exc:
        raise SolverError(f"stiffness matrix is singular ({exc}): the structure is a mechanism "
                          "or is not supported enough") from None
    q = np.zeros(Fr.shape)
    q[act] = lu.solve(np.asarray(Fr[act], dtype=float))
    u = red.expand(q)
    if not np.all(np.isfinite(u)):
        raise SolverError("static solution is not finite: the structure is not supported enough")
    residual = np.linalg.norm(Ka @ q[act] - Fr[act]) / max(float(np.linalg.norm(Fr[act])), 1e-300)
    if residual > 1e-6:
        raise SolverError(f"static solve inaccurate (relative residual {residual:.1e}): "
                          "the stiffness is near singular (a mechanism or a missing support?)")
    return u


@dataclass
class ModalResult:
    """Elastic modes (frequency order) apart from the rigid-body modes.

    Shapes are normalised to a largest translation of 1 (Abaqus' displacement
    normalisation); ``generalized_mass`` = phi^T M phi for those shapes;
    ``effective_mass`` (n, 6): (phi^T M r_k)^2 / (phi^T M phi) for unit rigid-body fields
    r_k (translations x, y, z; rotations about the centre of mass).
    """

    frequencies_hz: np.ndarray
    shapes: np.ndarray
    generalized_mass: np.ndarray
    effective_mass: np.ndarray
    rigid_frequencies_hz: np.ndarray
    rigid_shapes: np.ndarray
    expected_rigid: int
    rigid_generalized_mass: np.ndarray | None = None

    @property
    def n_rigid(self) -> int:
        return len(self.rigid_frequencies_hz)


def expected_rigid_modes(reduction: Reduction, rigid_fields: np.ndarray) -> int:
    """How many rigid-body motions the constraints allow: dim of {a : R a in range(T)}."""
    T = reduction.T
    # R a = T q  <=>  (I - T T^+) R a = 0 ; T has identity rows at the masters, so q = (R a)[m]
    Ra_m = rigid_fields[reduction.masters]
    resid = T @ Ra_m - rigid_fields
    s = np.linalg.svd(resid, compute_uv=False)
    scale = max(np.abs(rigid_fields).max(), 1.0)
    return int(6 - np.sum(s > 1e-8 * scale * np.sqrt(len(rigid_fields))))


@one_blas_thread
def solve_modes(K: sp.spmatrix, M: sp.spmatrix, n_modes: int,
                reduction: Reduction | None = None, rigid_fields: np.ndarray | None = None,
                labels=None, rigid_tol_hz: float = 0.05, shift_hz: float = 1.0,
                free_motions: int = 0) -> ModalResult:
    """The first ``n_modes`` elastic modes plus the rigid-body modes.

    ``rigid_fields`` (n_dof, 6) are the unit rigid-body fields (``FEModel.rigid_body_fields``);
    from them and the constraints the number of rigid modes the supports allow is computed.
    A mode below ``rigid_tol_hz`` is a zero-frequency mode. ``free_motions`` adds zero modes
    that are meant to be there although the supports hold (e.g. a car sliding on frictionless
    contact patches). One BLAS thread: the dense products after the eigensolver (the
    effective masses) took 0.24 s instead of a millisecond on two OpenBLAS threads when the
    other core was busy.
    """
    red = reduction or _identity(K.shape[0])
    Kr, Mr = red.reduce_matrix(K), red.reduce_matrix(M)
    act = _active(Kr, Mr)
    Ka, Ma = Kr[act][:, act].tocsc(), Mr[act][:, act].tocsc()
    expected = 6 if rigid_fields is None else expected_rigid_modes(red, rigid_fields)
    expected += free_motions
    sigma = -(2 * np.pi * shift_hz) ** 2
    w2, vecs = _shift_invert(Ka, Ma, n_modes + expected + 6, sigma)
    if not (np.all(np.isfinite(w2)) and np.all(np.isfinite(vecs))):
        raise SolverError("eigensolver returned non-finite values")
    order = np.argsort(w2)
    w2, vecs = w2[order], vecs[:, order]
    freq = np.sqrt(np.abs(w2)) / (2 * np.pi) * np.sign(w2)
    zero = np.abs(freq) < rigid_tol_hz
    q = np.zeros((Kr.shape[0], len(w2)))
    q[act] = vecs
    full = red.T @ q
    n_zero = int(zero.sum())
    if n_zero > expected:
        moving = _moving_nodes(full[:, zero], rigid_fields, labels)
        raise MechanismError(
            f"{n_zero} zero-frequency modes but the supports allow {expected} rigid-body "
            f"modes: a mechanism. Moving nodes: {', '.join(moving)}", moving)
    elastic = np.flatnonzero(~zero)[:n_modes]
    shapes = _normalise(full[:, elastic])
    rigid = _normalise(full[:, zero])
    Mphi = M @ shapes
    gen = np.einsum("ij,ij->j", shapes, Mphi)
    if rigid_fields is not None:
        eff = ((rigid_fields.T @ Mphi) ** 2 / gen).T
    else:
        eff = np.full((len(elastic), 6), np.nan)
    rigid_gen = np.einsum("ij,ij->j", rigid, M @ rigid)
    return ModalResult(freq[elastic], shapes, gen, eff, freq[zero], rigid, expected, rigid_gen)


def _normalise(shapes: np.ndarray) -> np.ndarray:
    """Scale each shape so that its largest translation is +1 (Abaqus DISPLACEMENT)."""
    if shapes.shape[1] == 0:
        return shapes
    trans = shapes.reshape(-1, DOFS_PER_NODE, shapes.shape[1])[:, :3].reshape(-1, shapes.shape[1])
    peak = np.argmax(np.abs(trans), axis=0)
    return shapes / trans[peak, np.arange(shapes.shape[1])]


def _shift_invert(Ka, Ma, k, sigma, dense_below=300):
    """Eigenpairs of K phi = w^2 M phi nearest the (negative) shift; M may be singular.

    Small systems go dense: eigh(M, K - sigma M) gives mu = 1 / (w^2 - sigma), and mu = 0
    belongs to massless DOFs (infinite frequency), which are dropped."""
    n = Ka.shape[0]
    if n <= dense_below:
        import scipy.linalg as sla

        mu, vecs = sla.eigh(Ma.toarray(), (Ka - sigma * Ma).toarray())
        keep = mu > 1e-12 * max(mu.max(), 1e-300)
        mu, vecs = mu[keep], vecs[:, keep]
        w2 = sigma + 1.0 / mu
        order = np.argsort(w2)[:k]
        return w2[order], vecs[:, order]
    try:
        # one BLAS thread (the factorisation too): ARPACK's small dense steps gain nothing
        # from a second thread, and lose a lot when the other core is busy
        with single_blas_thread():
            lu = factor_symmetric(Ka - sigma * Ma)
            opinv = spla.LinearOperator((n, n), matvec=lu.solve, dtype=float)
            return spla.eigsh(Ka, k=min(k, n - 2), M=Ma, sigma=sigma, which="LM", OPinv=opinv,
                              v0=start_vector(n))
    except (RuntimeError, spla.ArpackError) as exc:
        raise SolverError(f"eigensolver failed: {exc}") from None


def _moving_nodes(Z: np.ndarray, rigid_fields, labels, limit: int = 12) -> list[str]:
    """Nodes that move in the zero-frequency modes beyond rigid-body motion."""
    if rigid_fields is not None:
        coef, *_ = np.linalg.lstsq(rigid_fields, Z, rcond=None)
        Z = Z - rigid_fields @ coef
    amp = np.linalg.norm(Z.reshape(-1, DOFS_PER_NODE, Z.shape[1]), axis=(1, 2))
    if amp.max() <= 0:
        return []
    moving = np.flatnonzero(amp > 1e-3 * amp.max())
    moving = moving[np.argsort(-amp[moving])][:limit]
    return [labels(int(i)) if labels else f"node {int(i)}" for i in moving]
