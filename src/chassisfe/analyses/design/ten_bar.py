"""The classic 10-bar truss sizing problem, through the chassis's optimiser and sensitivities.

Venkayya, "Design of optimum structures", Computers & Structures 1 (1971) 265-309; the problem
as stated in Haftka and Gurdal, *Elements of Structural Optimization*, 3rd ed. (1992),
pp. 238 and 244: six nodes of a cantilever truss of two 360 in bays, ten bars, E = 10^7 psi,
rho = 0.1 lb/in^3, 100 kip downward at the two free lower nodes, every bar's stress within
+-25 ksi, the vertical displacement of the four free nodes within +-2 in, areas >= 0.1 in^2.
Its published least weight with the displacement limits is 5060.85 lb (5060.9; areas 30.52,
0.1, 23.20, 15.22, 0.1, 0.55, 7.46, 21.04, 21.53, 0.1 in^2); 1593.2 lb with stress limits
alone.

The bars are ``fe/truss.py`` elements, the stiffness a ``fe/parametric.LinearFamily`` in the
areas, the stress and displacement constraints' gradients by the adjoint (one factorisation,
one solve per constraint: d h / d A_j = -lambda^T K_j u), the optimiser
``analyses/design/optimise.minimise`` (SLSQP) as for the chassis. Units: lb, in, psi.
"""

from __future__ import annotations

import numpy as np

from ...fe.parametric import LinearFamily, coo_matrix
from ...fe.solvers import factor_symmetric
from ...fe.truss import TrussBlock

PUBLISHED_WEIGHT_LB = 5060.85          # with the displacement limits (Haftka & Gurdal p. 244)
PUBLISHED_STRESS_ONLY_LB = 1593.2      # stress limits only (p. 238)
L = 360.0
NODES = np.array([[2 * L, L, 0], [2 * L, 0, 0], [L, L, 0], [L, 0, 0], [0, L, 0], [0, 0, 0]])
# Haftka & Gurdal's numbering (nodes 1-6 as above, 5 and 6 supported)
BARS = np.array([[3, 5], [1, 3], [4, 6], [2, 4], [3, 4], [1, 2], [4, 5], [3, 6], [2, 3],
                 [1, 4]]) - 1


class TenBarTruss:
    """``responses(A) -> (weight, d weight, g, dg)`` with g >= 0 the stress limits of each bar
    (both signs) and, when ``displacement_limit``, the vertical displacement of nodes 1-4."""

    def __init__(self, displacement_limit: float | None = 2.0, stress_limit: float = 25e3,
                 E: float = 1e7, rho: float = 0.1, load: float = 1e5, min_area: float = 0.1):
        self.block = TrussBlock("ten-bar", NODES, BARS, E=E, rho=rho, A=1.0)
        n = 6 * len(NODES)
        unit = self.block.unit_matrices()
        free = np.array([6 * i + k for i in range(4) for k in (0, 1)])
        self.free = free
        parts = []
        for j in range(len(BARS)):
            rows, cols, vals = self.block.coo(unit[j:j + 1], [j])
            parts.append(coo_matrix((rows, cols, vals), n)[free][:, free])
        self.K = LinearFamily(0 * parts[0], parts)
        self.F = np.zeros(len(free))
        self.F[[3, 7]] = -load                          # nodes 2 and 4, -y
        S = np.zeros((len(BARS), len(free)))            # stress = S u
        op = self.block.stress_operator()
        where = {d: k for k, d in enumerate(free)}
        for e, dofs in enumerate(self.block.dofs()):
            for s, d in zip(op[e], dofs):
                if d in where:
                    S[e, where[d]] += s
        self.S = S
        C = [S / stress_limit, -S / stress_limit]       # g = 1 - C u
        if displacement_limit is not None:
            V = np.zeros((4, len(free)))
            V[np.arange(4), 2 * np.arange(4) + 1] = 1.0
            C += [V / displacement_limit, -V / displacement_limit]
        self.C = np.vstack(C)
        self.unit_weight = rho * self.block.length
        self.x0 = np.full(len(BARS), 10.0)
        self.lower = np.full(len(BARS), min_area)
        self.upper = np.full(len(BARS), 100.0)

    def weight(self, A) -> float:
        return float(self.unit_weight @ A)

    def solve(self, A):
        lu = factor_symmetric(self.K.matrix(A))
        return lu, lu.solve(self.F)

    def responses(self, A):
        lu, u = self.solve(A)
        g = 1 - self.C @ u
        lam = lu.solve(np.ascontiguousarray(self.C.T))           # (n, n_constraints)
        dg = (self.K.bilinear_columns(lam, np.repeat(u[:, None], lam.shape[1], 1))).T
        return self.weight(A), self.unit_weight, g, dg

    def stresses(self, A) -> np.ndarray:
        """Bar stresses (psi, tension +)."""
        return self.S @ self.solve(A)[1]
