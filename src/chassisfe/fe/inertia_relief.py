"""Inertia relief: the static response of an unsupported (or partly supported) structure to a load
that its own rigid-body inertia balances (MSC Nastran's INREL, Abaqus's *INERTIA RELIEF).

With the rigid-body fields R (n_dof, k) the supports allow, the load F is balanced by the
rigid-body acceleration a that makes the d'Alembert load orthogonal to R:

    R^T (F - M R a) = 0   =>   a = (R^T M R)^-1 R^T F,

and the elastic displacement u is the one with no rigid-body part in the mass metric:

    [ K       M R ] [u]   [F - M R a]
    [ R^T M   0   ] [l] = [    0    ],

solved on the constraint-reduced system (u = T q, R = T R_q) in one sparse factorisation
(SuperLU; the bordered matrix is symmetric indefinite). The multiplier l is zero for a balanced
load (l = 0 is the check that the solve is consistent). ``unbalance`` is |R^T F| measured against
the largest nodal force: the part of the load the structure's inertia had to take.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SolverError
from .constraints import Reduction


@dataclass
class InertiaRelief:
    """``u`` (n_dof, n_cases) elastic displacements; ``acceleration`` (k, n_cases) the
    rigid-body accelerations in the order of R's columns; ``unbalance`` (n_cases,) |R^T F|
    over the largest load entry (force or moment) of each case."""

    u: np.ndarray
    acceleration: np.ndarray
    unbalance: np.ndarray


def inertia_relief(K: sp.spmatrix, M: sp.spmatrix, F: np.ndarray, reduction: Reduction,
                   R: np.ndarray) -> InertiaRelief:
    """Solve the module docstring's system for loads ``F`` (n_dof,) or (n_dof, n_cases);
    ``R`` the rigid-body fields the constraints allow (T R_q = R)."""
    F = np.asarray(F, dtype=float)
    single = F.ndim == 1
    F = F[:, None] if single else F
    T = reduction.T
    Kr = (T.T @ K @ T).tocsc()
    Mr = (T.T @ M @ T).tocsc()
    Rq = R[reduction.masters]
    if np.linalg.norm(T @ Rq - R) > 1e-8 * max(float(np.linalg.norm(R)), 1.0):
        raise SolverError("inertia relief: a rigid-body field violates the constraints")
    Fr = T.T @ F
    MR = Mr @ Rq
    mass = Rq.T @ MR                                   # (k, k) rigid-body mass
    a = np.linalg.solve(mass, Rq.T @ Fr)
    Fb = Fr - MR @ a
    active = np.flatnonzero(np.abs(Kr).sum(axis=1).A1 + np.abs(Mr).sum(axis=1).A1 > 0)
    k = Rq.shape[1]
    A = sp.bmat([[Kr[active][:, active], sp.csc_matrix(MR[active])],
                 [sp.csc_matrix(MR[active].T), None]], format="csc")
    rhs = np.vstack([Fb[active], np.zeros((k, F.shape[1]))])
    try:
        x = spla.splu(A).solve(rhs)
    except RuntimeError as exc:
        raise SolverError(f"inertia relief: the stiffness is singular beyond the rigid-body "
                          f"modes ({exc}): a mechanism") from None
    q = np.zeros((Kr.shape[0], F.shape[1]))
    q[active] = x[:len(active)]
    if not np.all(np.isfinite(q)):
        raise SolverError("inertia relief: the solution is not finite")
    if np.abs(x[len(active):]).max(initial=0.0) > 1e-6 * max(np.abs(Fr).max(), 1.0):
        raise SolverError("inertia relief: the balanced load is not orthogonal to the rigid "
                          "modes (inconsistent system)")
    u = T @ q
    scale = np.maximum(np.abs(F).max(axis=0), 1e-300)
    unbalance = np.linalg.norm(Rq.T @ Fr, axis=0) / scale
    if single:
        return InertiaRelief(u[:, 0], a[:, 0], unbalance[:1])
    return InertiaRelief(u, a, unbalance)
