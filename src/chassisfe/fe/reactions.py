"""The constraint forces of an equilibrium solution, recovered from its residual.

A solution u of the constraint-reduced equilibrium T^T (K u - F) = 0 leaves an unreduced
residual r = K u - F in the null space of T^T, which is the row space of the constraint
matrix C (fe/constraints.py): r = C^T lambda, the reactions the constraints put on the nodes
(the Lagrange multipliers of the same problem solved without elimination; Cook et al.,
*Concepts and Applications of FEA*, 4th ed., Sec. 9.4). The equations are independent (the
reduction needs it), so C C^T is positive definite and lambda = (C C^T)^-1 C r. Equation i's
force on the nodes is c_i lambda_i: summed over a subset of the equations (those of one part,
e.g. the chassis's own ties), it is that part's internal constraint force, and what is left
of a part's own equilibrium is what the rest of the model puts on it.
"""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ..errors import SolverError

CONSISTENCY = 1e-8        # of |r|: a residual C^T lambda must reproduce


def multipliers(C: sp.spmatrix, r: np.ndarray) -> np.ndarray:
    """lambda with C^T lambda = r (module docstring); ``r`` (n_dof,) or (n_dof, k). Raises
    :class:`SolverError` when r is not a constraint force (u is not an equilibrium of the
    constrained problem), so a wrong recovery cannot pass silently."""
    C = sp.csr_matrix(C)
    r = np.asarray(r, dtype=float)
    if C.shape[0] == 0:
        lam = np.zeros((0,) + r.shape[1:])
    else:
        lam = spla.splu((C @ C.T).tocsc()).solve(np.asarray(C @ r))
    miss = np.linalg.norm(C.T @ lam - r)
    if miss > CONSISTENCY * max(float(np.linalg.norm(r)), 1e-300) and miss > 1e-9:
        raise SolverError(f"constraint forces: the residual is not a constraint force "
                          f"(|r - C^T lambda| = {miss:.3g} of |r| = {np.linalg.norm(r):.3g}): "
                          f"the displacement is not an equilibrium")
    return lam
