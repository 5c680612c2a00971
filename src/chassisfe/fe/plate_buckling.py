"""Buckling of a simply supported rectangular laminated or sandwich plate under uniform
in-plane resultants (N_x, N_y, N_xy), by the double sine series.

The plate a x b (x along a) is simply supported on its four edges; w = sum W_mn
sin(m pi x / a) sin(n pi y / b), m = 1..M, n = 1..N. For a specially orthotropic plate
(D16 = D26 = 0, B = 0) these are the plate's own bending modes, so the bending energy is
diagonal,

    U = 1/2 sum (a b / 4) k_mn W_mn^2,
    k_mn = D11 alpha^4 + 2 (D12 + 2 D66) alpha^2 beta^2 + D22 beta^4,
    alpha = m pi / a, beta = n pi / b

(classical; Jones, Mechanics of Composite Materials, 2nd ed., 1999, Ch. 5: buckling of
simply supported specially orthotropic plates; Kassapoglou, Design and Analysis of
Composite Structures, 2nd ed., 2013, Eq. 6.6 for N_x alone),

and with the transverse shear flexibility of first-order shear deformation theory (the
sandwich's soft core; S_x = A55, S_y = A44 the laminate's shear stiffnesses) the rotations
(psi_x, psi_y) = (X cos sin, Y sin cos) of each mode condense exactly (the Navier solution
of FSDT for simply supported cross-ply plates; Reddy, Mechanics of Laminated Composite
Plates and Shells, 2nd ed., 2004):

    k_mn = S_x alpha^2 + S_y beta^2 - s^T K^-1 s,   s = (S_x alpha, S_y beta),
    K = [[D11 alpha^2 + D66 beta^2 + S_x, (D12 + D66) alpha beta],
         [(D12 + D66) alpha beta, D66 alpha^2 + D22 beta^2 + S_y]],

which tends to the classical k_mn as S -> infinity, and for a long strut (beta -> 0) to
Engesser's P_E / (1 + P_E / S_x) (Allen, Analysis and Design of Structural Sandwich Panels,
1969). The in-plane loads do the work

    V = 1/2 int (N_x w_x^2 + N_y w_y^2 + 2 N_xy w_x w_y) dA
      = 1/2 sum (a b / 4) (N_x alpha^2 + N_y beta^2) W_mn^2
        + N_xy sum_{mn, pq} W_mn W_pq 4 m n p q / ((p^2 - m^2)(n^2 - q^2))

(the shear term couples modes with m + p and n + q both odd; Timoshenko & Gere, Theory of
Elastic Stability, 2nd ed., 1961, Ch. 9; with the modes (1, 1) and (2, 2) alone it is
Kassapoglou's two-term solution, Eqs. 6.31-6.34). Buckling under lambda (N_x, N_y, N_xy) is
det(K + lambda G) = 0; the smallest positive lambda is the buckling reserve factor, from the
most negative eigenvalue mu of K^-1/2 G K^-1/2 (lambda = -1 / mu). Under biaxial loads alone
G is diagonal and the result is the exact one of each mode; with shear the series is a Ritz
solution, converging from above (the square isotropic plate: k_s = 9.34 within 0.3 % at the
default 12 x 12 terms).

Not represented: D16, D26 (bend-twist coupling, lowering the load a few per cent for
+-45-rich laminates), an unsymmetric laminate's B (the reduced bending stiffness
D - B A^-1 B is used instead), the edges' rotational restraint (conservative), curvature.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..errors import InputError
from .blas import one_blas_thread


def mode_stiffness(a: float, b: float, D: np.ndarray, m: np.ndarray, n: np.ndarray,
                   shear: Sequence[float] | None = None) -> np.ndarray:
    """k_mn (module docstring) of the modes (m, n): classical, or with the transverse shear
    stiffnesses ``shear`` = (S_x, S_y) (N/m) condensed out."""
    D11, D12, D22, D66 = D[0, 0], D[0, 1], D[1, 1], D[2, 2]
    al, be = np.pi * np.asarray(m, float) / a, np.pi * np.asarray(n, float) / b
    if shear is None:
        return D11 * al ** 4 + 2 * (D12 + 2 * D66) * al ** 2 * be ** 2 + D22 * be ** 4
    Sx, Sy = (float(s) for s in shear)
    k11 = D11 * al ** 2 + D66 * be ** 2 + Sx
    k12 = (D12 + D66) * al * be
    k22 = D66 * al ** 2 + D22 * be ** 2 + Sy
    s1, s2 = Sx * al, Sy * be
    det = k11 * k22 - k12 ** 2
    sKs = (s1 ** 2 * k22 - 2 * s1 * s2 * k12 + s2 ** 2 * k11) / det
    return Sx * al ** 2 + Sy * be ** 2 - sKs


def default_terms(a: float, b: float, base: int = 12, cap: int = 40) -> tuple[int, int]:
    """Half-wave counts (M, N): ``base`` across the short side, as many per unit length
    along the long one (a long plate buckles in many half-waves), at most ``cap``."""
    if a >= b:
        return min(cap, int(np.ceil(base * a / b))), base
    return base, min(cap, int(np.ceil(base * b / a)))


def buckling_factor(a: float, b: float, D: np.ndarray, N: Sequence[float],
                    shear: Sequence[float] | None = None,
                    terms: tuple[int, int] | None = None,
                    modes: Sequence[tuple[int, int]] | None = None) -> float:
    """The factor lambda on the resultants ``N`` = (N_x, N_y, N_xy) (N/m, tension positive)
    at which the plate buckles (module docstring); inf if they cannot buckle it (tension).
    ``D`` the 3 x 3 bending stiffness in the plate's axes (x along ``a``); ``shear``
    (S_x, S_y) or None (classical); ``terms`` (M, N) of the series (default_terms), or the
    explicit ``modes`` [(m, n), ...]."""
    if not (np.isfinite(a) and np.isfinite(b) and a > 0 and b > 0):
        raise InputError(f"plate sides must be > 0, got {a!r} x {b!r}", field="panel")
    Nx, Ny, Nxy = (float(v) for v in N)
    if modes is None:
        M, Nn = terms or default_terms(a, b)
        m, n = (g.ravel() for g in np.meshgrid(np.arange(1, M + 1), np.arange(1, Nn + 1),
                                                indexing="ij"))
    else:
        m, n = (np.array(v) for v in zip(*modes))
    k = mode_stiffness(a, b, np.asarray(D, float), m, n, shear)
    al, be = np.pi * m / a, np.pi * n / b
    G = np.diag(Nx * al ** 2 + Ny * be ** 2)                 # per (a b / 4)
    if Nxy:
        dm = m[:, None] ** 2 - m[None, :] ** 2               # m^2 - p^2
        dn = n[:, None] ** 2 - n[None, :] ** 2               # n^2 - q^2
        odd = ((m[:, None] + m[None, :]) % 2 == 1) & ((n[:, None] + n[None, :]) % 2 == 1)
        with np.errstate(divide="ignore", invalid="ignore"):
            c = np.where(odd, 4.0 * np.outer(m * n, m * n) / (-dm * dn), 0.0)
        # N_xy sum W_i W_j c_ij = 1/2 W^T (2 N_xy c) W, over the diagonal's a b / 4
        G = G + 8 * Nxy * c / (a * b)
    scale = 1 / np.sqrt(k)
    H = scale[:, None] * G * scale[None, :]
    # shear couples (m, n) to (p, q) with m + p and n + q odd: m + n keeps its parity, so the
    # problem is two independent halves
    low = min(_lowest(H[np.ix_(g, g)]) for g in ((m + n) % 2 == 0, (m + n) % 2 == 1)
              if g.any())
    return float(-1 / low) if low < -1e-300 else float("inf")


@one_blas_thread
def _lowest(H: np.ndarray) -> float:
    return float(np.linalg.eigvalsh(H).min())


__all__ = ["buckling_factor", "default_terms", "mode_stiffness"]
