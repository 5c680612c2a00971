"""3D shear-flexible (Timoshenko) beam elements, vectorised over elements.

- ``BeamBlock(order=1)``: 2-node element (like Abaqus B31 in topology). Its stiffness is the
  exact shear-flexible beam matrix (Przemieniecki, *Theory of Matrix Structural Analysis*,
  1968, Sec. 5.6, shear parameter Phi = 12 EI / (k G A L^2)); its consistent mass integrates
  the interdependent interpolation of Friedman & Kosmatka (Computers & Structures 47, 1993)
  with rotary inertia. Static end loads are reproduced exactly by one element.
- ``BeamBlock(order=2)``: 3-node quadratic element (like Abaqus B32): independent quadratic
  Lagrange interpolation of displacements and rotations, bending/axial/torsion integrated
  exactly (2 Gauss points), transverse shear with 2-point reduced integration against
  locking (Zienkiewicz & Taylor, *The Finite Element Method* vol. 2, Ch. 10);
  consistent mass with 3 points; lumped mass by HRZ (1/6, 2/3, 1/6).

Lumped mass (either order) is translational only, with zero rotary inertia: that makes the
static condensation of rotations onto 3 DOF per node exact (the multibody chassis needs it).

Local axes: e1 along the member; e2 from the reference vector ``ref`` (orthogonalised, the
Abaqus n1 direction), e3 = e1 x e2. Bending about e3 (EI33) moves along e2.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from .blocks import dense_to_coo
from .dofs import node_dofs

if TYPE_CHECKING:
    from ..model.frame import Member

_G4_X, _G4_W = np.polynomial.legendre.leggauss(4)


def default_reference(axis: np.ndarray) -> np.ndarray:
    """The global axis least aligned with each member axis (the thesis's Listing B.1 rule)."""
    ref = np.zeros_like(axis)
    ref[np.arange(len(axis)), np.argmin(np.abs(axis), axis=1)] = 1.0
    return ref


def local_frames(xa: np.ndarray, xb: np.ndarray, ref: np.ndarray | None = None):
    """Lengths (ne,) and rotations (ne, 3, 3) whose rows are e1, e2, e3 in global axes."""
    axis = xb - xa
    length = np.linalg.norm(axis, axis=1)
    e1 = axis / length[:, None]
    ref = default_reference(e1) if ref is None else np.asarray(ref, dtype=float)
    e2 = ref - np.sum(ref * e1, axis=1)[:, None] * e1
    norm = np.linalg.norm(e2, axis=1)
    bad = norm < 1e-8
    if np.any(bad):  # reference parallel to the member: fall back to the default rule
        alt = default_reference(e1[bad])
        e2[bad] = alt - np.sum(alt * e1[bad], axis=1)[:, None] * e1[bad]
        norm[bad] = np.linalg.norm(e2[bad], axis=1)
    e2 /= norm[:, None]
    e3 = np.cross(e1, e2)
    return length, np.stack([e1, e2, e3], axis=1)


def _planar_stiffness(EI, phi, L):
    """Shear-flexible bending stiffness on (v1, t1, v2, t2) with dv/dx = t (Przemieniecki)."""
    c = EI / (L**3 * (1 + phi))
    k = np.empty((len(L), 4, 4))
    L2 = L * L
    k[:, 0] = np.stack([12 + 0 * L, 6 * L, -12 + 0 * L, 6 * L], axis=1)
    k[:, 1] = np.stack([6 * L, (4 + phi) * L2, -6 * L, (2 - phi) * L2], axis=1)
    k[:, 2] = -k[:, 0]
    k[:, 3] = np.stack([6 * L, (2 - phi) * L2, -6 * L, (4 + phi) * L2], axis=1)
    return k * c[:, None, None]


def _planar_mass(rhoA, rhoI, phi, L):
    """Consistent mass of the shear-flexible beam on (v1, t1, v2, t2): integral of
    rhoA Nv^T Nv + rhoI Npsi^T Npsi with Friedman-Kosmatka interpolation (4-point Gauss,
    exact for these degree-6 integrands)."""
    xi = 0.5 * (_G4_X + 1.0)
    w = 0.5 * _G4_W
    p = phi[:, None]
    Lc = L[:, None]
    s = 1.0 / (1.0 + p)
    x, x2, x3 = xi[None], xi[None] ** 2, xi[None] ** 3
    nv = np.stack([s * (2 * x3 - 3 * x2 - p * x + 1 + p),
                   Lc * s * (x3 - (2 + p / 2) * x2 + (1 + p / 2) * x),
                   s * (-2 * x3 + 3 * x2 + p * x),
                   Lc * s * (x3 - (1 - p / 2) * x2 - (p / 2) * x)], axis=1)
    npsi = np.stack([6 * s / Lc * (x2 - x),
                     s * (3 * x2 - (4 + p) * x + 1 + p),
                     -6 * s / Lc * (x2 - x),
                     s * (3 * x2 - (2 - p) * x)], axis=1)
    mv = np.einsum("eig,ejg,g->eij", nv, nv, w)
    mp = np.einsum("eig,ejg,g->eij", npsi, npsi, w)
    return (rhoA * L)[:, None, None] * mv + (rhoI * L)[:, None, None] * mp


# the xz-plane uses (w, -ry) as (v, t): dw/dx = -ry
_FLIP = np.array([1.0, -1.0, 1.0, -1.0])


def _two_node_local(L, E, G, A, I22, I33, J, k, rho, Ip):
    ne = len(L)
    K = np.zeros((ne, 12, 12))
    M = np.zeros((ne, 12, 12))
    bar = np.array([[1.0, -1.0], [-1.0, 1.0]])
    bar_m = np.array([[2.0, 1.0], [1.0, 2.0]]) / 6.0
    ax, tor = np.ix_([0, 6], [0, 6]), np.ix_([3, 9], [3, 9])
    K[:, ax[0], ax[1]] = (E * A / L)[:, None, None] * bar
    K[:, tor[0], tor[1]] = (G * J / L)[:, None, None] * bar
    M[:, ax[0], ax[1]] = (rho * A * L)[:, None, None] * bar_m
    M[:, tor[0], tor[1]] = (rho * Ip * L)[:, None, None] * bar_m
    kGA = k * G * A
    # xy plane: v (1, 7), rz (5, 11), EI33; xz plane: w (2, 8), -ry (4, 10), EI22
    for idx, EI, I, flip in (([1, 5, 7, 11], E * I33, I33, None),
                             ([2, 4, 8, 10], E * I22, I22, _FLIP)):
        phi = 12 * EI / (kGA * L**2)
        kp = _planar_stiffness(EI, phi, L)
        mp = _planar_mass(rho * A, rho * I, phi, L)
        if flip is not None:
            kp = kp * np.outer(flip, flip)
            mp = mp * np.outer(flip, flip)
        r, c = np.ix_(idx, idx)
        K[:, r, c] = kp
        M[:, r, c] = mp
    return K, M


def _lagrange3(xi):
    n = np.stack([xi * (xi - 1) / 2, 1 - xi**2, xi * (xi + 1) / 2])
    dn = np.stack([xi - 0.5, -2 * xi, xi + 0.5])
    return n, dn


def _three_node_integrals():
    g2x, g2w = np.polynomial.legendre.leggauss(2)
    g3x, g3w = np.polynomial.legendre.leggauss(3)
    n2, dn2 = _lagrange3(g2x)
    n3, _ = _lagrange3(g3x)
    dd = np.einsum("ag,bg,g->ab", dn2, dn2, g2w)      # int dN dN^T dxi (exact)
    nd = np.einsum("ag,bg,g->ab", n2, dn2, g2w)       # int N dN^T dxi (2-pt reduced)
    nn_red = np.einsum("ag,bg,g->ab", n2, n2, g2w)    # int N N^T dxi (2-pt reduced, shear)
    nn = np.einsum("ag,bg,g->ab", n3, n3, g3w)        # int N N^T dxi (exact, mass)
    return dd, nd, nn_red, nn


_DD, _ND, _NN_RED, _NN = _three_node_integrals()


def _three_node_local(L, E, G, A, I22, I33, J, k, rho, Ip):
    ne = len(L)
    K = np.zeros((ne, 3, 6, 3, 6))
    M = np.zeros((ne, 3, 6, 3, 6))
    s = (2.0 / L)[:, None, None]
    h = (L / 2.0)[:, None, None]
    kGA = (k * G * A)[:, None, None]
    for dof, stiff in ((0, E * A), (3, G * J), (4, E * I22), (5, E * I33)):
        K[:, :, dof, :, dof] += stiff[:, None, None] * s * _DD
    for dof in (1, 2):  # shear: kGA (dN/dx)^2 on v and w
        K[:, :, dof, :, dof] += kGA * s * _DD
    for dof in (4, 5):  # shear: kGA N^2 on ry and rz
        K[:, :, dof, :, dof] += kGA * h * _NN_RED
    # gamma2 = v' - rz ; gamma3 = w' + ry  (coupling terms)
    K[:, :, 1, :, 5] += -kGA * _ND.T
    K[:, :, 5, :, 1] += -kGA * _ND
    K[:, :, 2, :, 4] += kGA * _ND.T
    K[:, :, 4, :, 2] += kGA * _ND
    for dof, inertia in ((0, A), (1, A), (2, A), (3, Ip), (4, I22), (5, I33)):
        M[:, :, dof, :, dof] = (rho * inertia)[:, None, None] * h * _NN
    return K.reshape(ne, 18, 18), M.reshape(ne, 18, 18)


def _to_global(mats, R, nnodes):
    """T^T m T with T = blockdiag(R) over the 2 * nnodes (translation, rotation) triples."""
    ne = len(mats)
    blocks = mats.reshape(ne, 2 * nnodes, 3, 2 * nnodes, 3)
    out = np.einsum("eki,eakbl,elj->eaibj", R, blocks, R, optimize=True)
    return out.reshape(ne, 6 * nnodes, 6 * nnodes)


class BeamBlock:
    """Straight Timoshenko beams with section and material properties per element.

    ``nodes`` (ne, 2) for order 1 or (ne, 3) for order 2 (end, mid, end) index into ``xyz``.
    Property arrays have shape (ne,): E, G, rho (Pa, Pa, kg/m^3), A, I22, I33, J (m^2, m^4),
    k (shear factor), Ip (polar moment of area for rotary inertia, m^4).
    """

    # the tubes' blocks (fe.mesh.add_members) also carry the members they mesh and each
    # element's member index (other beam blocks have none: read with hasattr)
    members: Sequence[Member]
    member_of: np.ndarray

    def __init__(self, name, xyz, nodes, *, E, G, rho, A, I22, I33, J, k, Ip, ref=None,
                 order=1):
        self.name = name
        self.order = order
        self.nodes = np.asarray(nodes, dtype=np.int64)
        if self.nodes.shape[1] != order + 1:
            raise ValueError(f"order {order} beams need {order + 1} nodes per element")
        xa, xb = xyz[self.nodes[:, 0]], xyz[self.nodes[:, -1]]
        self.length, self.rotation = local_frames(xa, xb, ref)
        n = len(self.nodes)
        self.props = {key: np.broadcast_to(np.asarray(val, dtype=float), (n,)).copy()
                      for key, val in dict(E=E, G=G, rho=rho, A=A, I22=I22, I33=I33, J=J,
                                           k=k, Ip=Ip).items()}

    def local_matrices(self):
        p = self.props
        build = _two_node_local if self.order == 1 else _three_node_local
        return build(self.length, p["E"], p["G"], p["A"], p["I22"], p["I33"], p["J"],
                     p["k"], p["rho"], p["Ip"])

    def global_matrices(self):
        K, M = self.local_matrices()
        nn = self.order + 1
        return _to_global(K, self.rotation, nn), _to_global(M, self.rotation, nn)

    def stiffness_coo(self):
        K, _ = self.local_matrices()
        return dense_to_coo(node_dofs(self.nodes), _to_global(K, self.rotation, self.order + 1))

    def mass_coo(self, lumped=False):
        if lumped:
            return self._lumped_coo()
        _, M = self.local_matrices()
        return dense_to_coo(node_dofs(self.nodes), _to_global(M, self.rotation, self.order + 1))

    def _lumped_coo(self):
        share = np.array([0.5, 0.5]) if self.order == 1 else np.array([1 / 6, 2 / 3, 1 / 6])
        m = self.props["rho"] * self.props["A"] * self.length
        rows = (6 * self.nodes[:, :, None] + np.arange(3)).ravel()
        vals = (m[:, None, None] * share[None, :, None] * np.ones(3)).ravel()
        return rows, rows.copy(), vals

    def mass_total(self) -> float:
        return float(np.sum(self.props["rho"] * self.props["A"] * self.length))
