"""A load case (``model/loadcases.py``) as a load vector on an FE model of the chassis: the
nodal forces and moments at the named nodes, and the d'Alembert body load of the chassis's
rigid-body motion on its own mass, F = M U with U the field b(r) at every node's translations
and -alpha (the angular acceleration) at its rotations: the rigid-body acceleration field
itself, so M U is the consistent load of the motion, rotary inertia included."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError, LoadBalanceError
from ..fe.dofs import DOFS_PER_NODE
from ..fe.model import FEModel
from ..model.loadcases import LoadCase


def body_field(model: FEModel, case: LoadCase, centre) -> np.ndarray:
    """(n_dof,) the body load per unit mass b(r) at every node's translational DOFs and the
    angular acceleration's -alpha at its rotations (module docstring)."""
    U = np.zeros((model.n_nodes, DOFS_PER_NODE))
    U[:, :3] = case.body_load(model.xyz, centre)
    U[:, 3:] = -np.asarray(case.angular_acceleration, float)
    return U.ravel()


def nodal_loads(model: FEModel, case: LoadCase) -> np.ndarray:
    """(n_dof,) the case's forces and moments at its named nodes."""
    F = np.zeros(model.n_dof)
    for node, value in case.loads.items():
        if node not in model.index:
            raise InputError(f"load case {case.name!r}: node {node!r} is not a chassis node",
                             field=f"load_cases.{case.name}.loads.{node}")
        k = DOFS_PER_NODE * model.node(node)
        value = np.asarray(value, dtype=float)              # (fx, fy, fz[, mx, my, mz])
        F[k:k + len(value)] += value
    return F


def load_vector(model: FEModel, case: LoadCase, centre, mass=None) -> np.ndarray:
    """Nodal loads plus the body load M b of the chassis's motion (``mass`` the model's
    consistent mass matrix, assembled here if not given)."""
    M = model.mass() if mass is None else mass
    return nodal_loads(model, case) + M @ body_field(model, case, centre)


#: The balance a load case that comes from a model must meet: the resultant force, and the
#: resultant moment over the chassis's size, within this share of its largest nodal force.
BALANCE_TOLERANCE = 1e-6


@dataclass(frozen=True)
class Balance:
    """The resultant of a case's loads and body load on the chassis: ``force`` (N) and
    ``moment`` (N m, about ``centre``), against ``largest_n`` (the largest nodal force) and
    ``size_m`` (the chassis's largest extent)."""

    case: str
    force: np.ndarray
    moment: np.ndarray
    largest_n: float
    size_m: float

    @property
    def force_share(self) -> float:
        return float(np.linalg.norm(self.force)) / max(self.largest_n, 1e-300)

    @property
    def moment_share(self) -> float:
        return float(np.linalg.norm(self.moment)) / max(self.largest_n * self.size_m, 1e-300)

    def holds(self, tolerance: float = BALANCE_TOLERANCE) -> bool:
        return self.force_share <= tolerance and self.moment_share <= tolerance

    def describe(self) -> str:
        f, m = self.force, self.moment
        return (f"the loads and the chassis's inertia leave {np.linalg.norm(f):.4g} N "
                f"({f[0]:.4g}, {f[1]:.4g}, {f[2]:.4g}) and {np.linalg.norm(m):.4g} N m about "
                f"the centre of mass ({self.force_share:.2e} and {self.moment_share:.2e} of "
                f"the largest nodal load {self.largest_n:.4g} N)")


def balance(model: FEModel, case: LoadCase, centre, mass=None) -> Balance:
    """Sum F + M b over the chassis, forces and moments about ``centre`` (the rigid-body
    fields' work on the load vector, R^T F)."""
    R = model.rigid_body_fields(about=centre)
    resultant = R.T @ load_vector(model, case, centre, mass)
    largest = max((float(np.linalg.norm(np.asarray(v)[:3])) for v in case.loads.values()),
                  default=0.0)
    return Balance(case.name, resultant[:3], resultant[3:], largest,
                   float(np.ptp(model.xyz, axis=0).max()))


def require_balance(model: FEModel, cases, centre, mass=None,
                    tolerance: float = BALANCE_TOLERANCE) -> list[Balance]:
    """Every case balanced to ``tolerance``, or :class:`LoadBalanceError` naming the first
    case that is not and its most loaded nodes."""
    M = model.mass() if mass is None else mass
    out = [balance(model, c, centre, M) for c in cases]
    for case, b in zip(cases, out):
        if not b.holds(tolerance):
            top = sorted(case.loads, key=lambda n: -np.linalg.norm(np.asarray(case.loads[n])[:3]))
            raise LoadBalanceError(f"load case {case.name!r}: {b.describe()}; above "
                                   f"{tolerance:g}: a load is missing or counted twice "
                                   f"(largest at {', '.join(top[:4]) or 'no node'})")
    return out


def rigid_inertia(model: FEModel, centre, mass=None) -> np.ndarray:
    """(6, 6) R^T M R, R the rigid-body fields about ``centre``: the resultant force and
    moment (about ``centre``) of the body load of a rigid-body acceleration (a, alpha) is
    -R^T M R (a, alpha) (``body_field``, rotary inertia included)."""
    M = model.mass() if mass is None else mass
    R = model.rigid_body_fields(about=centre)
    return R.T @ (M @ R)


def balanced(model: FEModel, case: LoadCase, centre, mass=None) -> tuple[LoadCase, Balance]:
    """``case`` with the rigid-body acceleration of the chassis (a, alpha about ``centre``)
    that its loads give it exactly: the x = (da, dalpha) with R^T (F - M R x) = 0, R the
    rigid-body fields about ``centre`` (the body field of a rigid-body acceleration is R x,
    its rotations included: ``body_field``). For a case recorded from a multibody run, whose
    frame acceleration balances its loads only to the solver's tolerance and without the
    chassis's elastic inertia; returns the case and the :class:`Balance` it had before (what
    the correction took)."""
    M = model.mass() if mass is None else mass
    before = balance(model, case, centre, M)
    x = np.linalg.solve(rigid_inertia(model, centre, M),
                        np.concatenate([before.force, before.moment]))
    a = np.asarray(case.acceleration) + x[:3]
    alpha = np.asarray(case.angular_acceleration) + x[3:]
    out = LoadCase(case.name, case.loads, tuple(float(v) for v in a),
                   tuple(float(v) for v in alpha), case.angular_velocity, case.gravity,
                   {**case.source, "recorded_acceleration": list(case.acceleration),
                    "recorded_angular_acceleration": list(case.angular_acceleration)})
    return out, before
