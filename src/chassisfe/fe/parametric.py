"""Matrices linear in design parameters, for sizing optimisation and its sensitivities.

A stiffness or mass matrix whose element properties enter linearly is

    A(c) = A_0 + sum_j c_j A_j

(the 3-node beam: E A, k G A and rho A proportional to the area; E I22, E I33, G J and rho I
to the second moment of a tube, J = Ip = 2 I; a truss bar: E A / L). ``LinearFamily`` keeps
A_0 and every A_j on one sparsity pattern, so that A(c) is one sparse product and every
design derivative of a bilinear form, d(a^T A b)/dc_j = a^T A_j b, is one more
(``bilinear``): the adjoint and eigenvalue sensitivities need nothing else.
"""

from __future__ import annotations

import copy

import numpy as np
import scipy.sparse as sp

from .beam import BeamBlock, _three_node_local, _to_global
from .blocks import dense_to_coo
from .dofs import node_dofs


class LinearFamily:
    """A(c) = A_0 + sum_j c_j A_j (n x n) on the union pattern of its terms (CSC)."""

    def __init__(self, base: sp.spmatrix, parts: list[sp.spmatrix]):
        n = base.shape[0]
        mats = [sp.coo_matrix(base)] + [sp.coo_matrix(p) for p in parts]
        rows = np.concatenate([m.row for m in mats])
        cols = np.concatenate([m.col for m in mats])
        pattern = sp.csc_matrix((np.ones(len(rows)), (rows, cols)), shape=(n, n))
        pattern.sum_duplicates()
        pattern.sort_indices()
        self.n = n
        self.indices, self.indptr = pattern.indices.copy(), pattern.indptr.copy()
        self.cols = np.repeat(np.arange(n), np.diff(self.indptr))
        self.rows = self.indices
        keys = self.cols.astype(np.int64) * n + self.rows
        entries_r, entries_c, entries_v = [], [], []
        for j, m in enumerate(mats):
            pos = np.searchsorted(keys, m.col.astype(np.int64) * n + m.row)
            entries_r.append(pos)
            entries_c.append(np.full(len(pos), j))
            entries_v.append(m.data)
        self.D = sp.csr_matrix((np.concatenate(entries_v),
                                (np.concatenate(entries_r), np.concatenate(entries_c))),
                               shape=(len(keys), len(mats)))
        self.n_params = len(parts)

    def matrix(self, c: np.ndarray) -> sp.csc_matrix:
        data = self.D @ np.concatenate([[1.0], np.asarray(c, float)])
        return sp.csc_matrix((data, self.indices, self.indptr), shape=(self.n, self.n))

    def bilinear(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(n_params,) sum over columns k of a[:, k]^T A_j b[:, k] (a, b (n,) or (n, k))."""
        a = a[:, None] if a.ndim == 1 else a
        b = b[:, None] if b.ndim == 1 else b
        w = np.einsum("ik,ik->i", a[self.rows], b[self.cols])
        return (self.D.T @ w)[1:]

    def bilinear_columns(self, a: np.ndarray, b: np.ndarray) -> np.ndarray:
        """(n_params, k): a[:, k]^T A_j b[:, k] for each column k."""
        W = a[self.rows] * b[self.cols]
        return (self.D.T @ W)[1:]

    def restrict(self, keep: np.ndarray) -> "LinearFamily":
        """The same family on the DOFs ``keep`` (rows and columns), in ``keep``'s order (a
        permutation, e.g. a fill-reducing one: ``fe.solvers.symmetric_order``)."""
        new = copy.copy(self)
        where = np.full(self.n, -1)
        where[keep] = np.arange(len(keep))
        r, c = where[self.rows], where[self.cols]
        sel = np.flatnonzero((r >= 0) & (c >= 0))
        sel = sel[np.lexsort((r[sel], c[sel]))]          # CSC order (kept if keep ascends)
        new.n = len(keep)
        new.rows, new.cols = r[sel], c[sel]
        counts = np.bincount(new.cols, minlength=new.n)
        new.indptr = np.concatenate([[0], np.cumsum(counts)])
        new.indices = new.rows
        new.D = self.D[sel]
        return new


def beam_linear_parts(block: BeamBlock, elements: np.ndarray):
    """Global (K, M) COO triplets of the 3-node tube elements ``elements`` per unit area
    (``"A"``: E A, k G A, rho A) and per unit second moment (``"I"``: E I22 = E I33, G J and
    rho Ip with J = Ip = 2 I), the block's E, G, k and rho kept."""
    if block.order != 2:
        raise ValueError("sizing sensitivities need the 3-node beams (order 2): the 2-node "
                         "element's shear parameter makes its stiffness nonlinear in A and I")
    p = {k: v[elements] for k, v in block.props.items()}
    L, zero, one = block.length[elements], np.zeros(len(elements)), np.ones(len(elements))
    dofs = node_dofs(block.nodes[elements])
    out = {}
    for name, (A, I) in (("A", (one, zero)), ("I", (zero, one))):
        K, M = _three_node_local(L, p["E"], p["G"], A, I, I, 2 * I, p["k"], p["rho"], 2 * I)
        R = block.rotation[elements]
        out[name] = (dense_to_coo(dofs, _to_global(K, R, 3)), dense_to_coo(dofs,
                                                                        _to_global(M, R, 3)))
    return out


def beam_local_parts(block: BeamBlock):
    """Per element the local 3-node stiffness per unit area and per unit second moment
    (ne, 18, 18) each, as ``beam_linear_parts``."""
    p = block.props
    zero, one = np.zeros(len(block.length)), np.ones(len(block.length))
    KA, _ = _three_node_local(block.length, p["E"], p["G"], one, zero, zero, zero, p["k"],
                              p["rho"], zero)
    KI, _ = _three_node_local(block.length, p["E"], p["G"], zero, one, one, 2 * one, p["k"],
                              p["rho"], 2 * one)
    return KA, KI


def zeroed(block: BeamBlock, elements: np.ndarray) -> BeamBlock:
    """A copy of ``block`` with no area and no second moment on ``elements`` (what the
    design parts then add back)."""
    new = copy.copy(block)
    new.props = {k: v.copy() for k, v in block.props.items()}
    for key in ("A", "I22", "I33", "J", "Ip"):
        new.props[key][elements] = 0.0
    return new


def coo_matrix(triplets, n: int) -> sp.csr_matrix:
    rows, cols, vals = triplets
    return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()
