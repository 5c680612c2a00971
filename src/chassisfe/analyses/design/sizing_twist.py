"""The twist stiffness of Table 4.1 as a sizing response, with its adjoint sensitivities
(docs/optimisation.md; the responses' assembly is ``analyses/design/sizing.py``).

Table 4.1's model (``analyses/statics/twist.py``: rigid spiders, the rear wheel centres fixed, +-F_z
at the front ones), the chassis's elements first in the same order, so the sizing model's
parts padded with zeros are this model's: K_t(c) = K_t0 + sum c_j K_tj. The station angles
theta_i = (u_z,left - u_z,right) / l_i (Eq. 4.1 linearised), interpolated at the axles, give
k = T / (theta_f - theta_r), and the bays between the axles T / |theta_i - theta_i+1|. One
adjoint per station: d theta_i / dc_j = -mu_i^T K_tj q, K_t mu_i = Theta_i^T.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla

from ...errors import SolverError
from ...fe.parametric import LinearFamily
from ...fe.solvers import factor_symmetric, symmetric_order
from ..statics.twist import supported_model


@dataclass
class TwistSolution:
    twist: float                 # N m / deg
    bays: np.ndarray             # N m / deg
    theta: np.ndarray            # rad, stations in file order
    q: np.ndarray
    lu: spla.SuperLU
    dtheta: float
    sign: np.ndarray
    bay_d: np.ndarray
    mu: np.ndarray | None = None         # the stations' adjoints (K_t mu_i = Theta_i^T)


class TwistModel:
    """Table 4.1's supported model on the sizing parameters c (module docstring)."""

    def __init__(self, vehicle, design, mesh, base, kfull, n_full: int, c0: np.ndarray):
        tmodel, _, centres = supported_model(vehicle, "spider", mesh)
        n_t = tmodel.n_dof
        Tt = tmodel.reduction().T.tocsr()
        extra = sp.csr_matrix((n_t - n_full, n_t - n_full))

        def pad(m):
            return sp.block_diag([m, extra], format="csr")

        KT = LinearFamily(Tt.T @ pad(base.stiffness()) @ Tt,
                          [Tt.T @ pad(kt) @ Tt for kt in kfull])
        act_t = np.flatnonzero(abs(KT.matrix(c0)).sum(axis=1).A1 > 0)
        act_t = act_t[symmetric_order(KT.restrict(act_t).matrix(c0))]    # pivot order
        self.KT = KT.restrict(act_t)
        Ft = np.zeros(n_t)
        Ft[tmodel.dof("LF", 2)] = design.twist_force_n
        Ft[tmodel.dof("RF", 2)] = -design.twist_force_n
        self.Ft = (Tt.T @ Ft)[act_t]
        xyz = tmodel.xyz
        stations = vehicle.stations
        left = np.array([tmodel.node(s.left) for s in stations])
        right = np.array([tmodel.node(s.right) for s in stations])
        length = np.linalg.norm(xyz[right] - xyz[left], axis=1)
        rows = np.concatenate([6 * left + 2, 6 * right + 2])
        vals = np.concatenate([1 / length, -1 / length])
        cols = np.concatenate([np.arange(len(stations))] * 2)
        Theta = sp.csr_matrix((vals, (cols, rows)), shape=(len(stations), n_t))
        self.Theta = (Theta @ Tt[:, act_t]).toarray()            # (ns, n_act_t)
        self.rhs = np.ascontiguousarray(np.column_stack([self.Ft, self.Theta.T]))
        self.station_x = vehicle.station_x()
        x_front = 0.5 * (xyz[centres["LF"], 0] + xyz[centres["RF"], 0])
        x_rear = 0.5 * (xyz[centres["LR"], 0] + xyz[centres["RR"], 0])
        self.torque = design.twist_force_n * (xyz[centres["RF"], 1] - xyz[centres["LF"], 1])
        self.axle_weights = np.stack([interp_weights(self.station_x, x_front),
                                      interp_weights(self.station_x, x_rear)])
        x = self.station_x
        self.bay_index = [i for i in range(len(x) - 1)
                          if min(x[i], x[i + 1]) >= x_rear - 1e-9
                          and max(x[i], x[i + 1]) <= x_front + 1e-9]
        self.bay_names = [f"{stations[i].name}-{stations[i + 1].name}" for i in self.bay_index]

    def solve(self, c: np.ndarray, adjoint: bool = False) -> TwistSolution:
        """The twist of c; ``adjoint``: the stations' adjoints too (``gradients``), solved
        with the load in one call."""
        try:
            lu = factor_symmetric(self.KT.matrix(c), ordered=True)
        except RuntimeError as exc:
            raise SolverError(f"sizing: the twist model is singular ({exc})") from None
        if adjoint:
            sol = lu.solve(self.rhs)
            q, mu = sol[:, 0], sol[:, 1:]
        else:
            q, mu = lu.solve(self.Ft), None
        theta = self.Theta @ q
        ends = self.axle_weights @ theta
        dtheta = ends[0] - ends[1]
        i0, i1 = self.bay_index, [i + 1 for i in self.bay_index]
        sign = np.sign(theta[i0] - theta[i1])
        bay_d = sign * (theta[i0] - theta[i1])
        return TwistSolution(float(self.torque / np.degrees(dtheta)),
                             self.torque / np.degrees(bay_d), theta, q, lu, dtheta, sign, bay_d,
                             mu)

    def gradients(self, s: TwistSolution):
        """d twist / dc (p,) and d bays / dc (p, n_bays)."""
        mu = s.mu if s.mu is not None else s.lu.solve(np.ascontiguousarray(self.Theta.T))
        dtheta_c = -self.KT.bilinear_columns(mu, np.repeat(s.q[:, None], mu.shape[1], 1))
        dends = dtheta_c @ self.axle_weights.T                  # (p, 2)
        dd = np.degrees(dends[:, 0] - dends[:, 1])
        i0, i1 = self.bay_index, [i + 1 for i in self.bay_index]
        dbay = s.sign[None] * np.degrees(dtheta_c[:, i0] - dtheta_c[:, i1])
        return (-self.torque / np.degrees(s.dtheta) ** 2 * dd,
                -self.torque / np.degrees(s.bay_d) ** 2 * dbay)


def interp_weights(x: np.ndarray, x0: float) -> np.ndarray:
    """Weights w with w . y = np.interp(x0, x, y) for any y (x unsorted)."""
    order = np.argsort(x)
    xs = x[order]
    w = np.zeros(len(x))
    if x0 <= xs[0]:
        w[order[0]] = 1.0
    elif x0 >= xs[-1]:
        w[order[-1]] = 1.0
    else:
        k = int(np.searchsorted(xs, x0)) - 1
        s = (x0 - xs[k]) / (xs[k + 1] - xs[k])
        w[order[k]], w[order[k + 1]] = 1 - s, s
    return w
