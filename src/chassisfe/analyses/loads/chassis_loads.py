"""The bare chassis under design load cases (``model/loadcases.py``), solved by inertia relief:
no artificial supports, the chassis's own rigid-body inertia balancing whatever the recorded
loads and accelerations leave unbalanced (``fe/inertia_relief.py``).

For each case: the elastic displacement (no rigid-body part in the mass metric), the strain
energy U = u^T K u / 2, and the unbalance of the applied loads, the resultant force and moment
(about the chassis centre of mass) of the nodal loads and the body load, as fractions of the
largest nodal force (and of that force times the chassis's size for the moment). A
self-consistent case (the loads the suspension and occupants put on the chassis, with the
chassis's own acceleration) has an unbalance near zero; a large one says the case is not the
state of one instant.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...assembly.chassis import ChassisModel, build_chassis
from ...assembly.loads import BALANCE_TOLERANCE, load_vector
from ...fe.inertia_relief import inertia_relief
from ...fe.mesh import MeshOptions
from ...model.loadcases import LoadCase
from ...model.vehicle import Vehicle


@dataclass
class ChassisLoadResponse:
    """``u`` (n_dof, n_cases); ``energy_j`` (n_cases,); ``force_unbalance`` and
    ``moment_unbalance`` (n_cases,) as in the module docstring; ``acceleration`` (6, n_cases)
    the rigid-body accelerations inertia relief added (m/s^2, rad/s^2)."""

    chassis: ChassisModel
    cases: list[LoadCase]
    u: np.ndarray
    energy_j: np.ndarray
    force_unbalance: np.ndarray
    moment_unbalance: np.ndarray
    acceleration: np.ndarray


def solve(chassis: ChassisModel, cases: list[LoadCase]) -> ChassisLoadResponse:
    """Every case on the chassis model in one factorisation."""
    model = chassis.model
    K, M, red = model.stiffness(), model.mass(), model.reduction()
    centre = model.centre_of_mass()
    R = model.rigid_body_fields(about=centre)
    F = np.column_stack([load_vector(model, c, centre, M) for c in cases])
    sol = inertia_relief(K, M, F, red, R)
    energy = 0.5 * np.einsum("ij,ij->j", sol.u, K @ sol.u)
    resultant = R.T @ F                                     # (6, n_cases) about the centre
    size = float(np.ptp(model.xyz, axis=0).max())
    largest = np.array([max((float(np.linalg.norm(v[:3])) for v in c.loads.values()), default=0.0)
                        for c in cases])
    largest = np.maximum(largest, 1e-300)
    return ChassisLoadResponse(chassis, list(cases), sol.u, energy,
                               np.linalg.norm(resultant[:3], axis=0) / largest,
                               np.linalg.norm(resultant[3:], axis=0) / (largest * size),
                               sol.acceleration)


def unbalance_notes(response: ChassisLoadResponse, tolerance: float = BALANCE_TOLERANCE
                    ) -> list[str]:
    """One line per case whose loads leave more than ``tolerance`` unbalanced (a hand-written
    case: inertia relief takes the rest, as an acceleration of the chassis)."""
    out = []
    for k, case in enumerate(response.cases):
        f, m = response.force_unbalance[k], response.moment_unbalance[k]
        if f > tolerance or m > tolerance:
            a = response.acceleration[:, k]
            out.append(f"load case {case.name!r} is not balanced: {f:.2e} of its largest "
                       f"nodal load in force, {m:.2e} in moment; inertia relief adds "
                       f"({a[0]:.3g}, {a[1]:.3g}, {a[2]:.3g}) m/s^2 and ({a[3]:.3g}, "
                       f"{a[4]:.3g}, {a[5]:.3g}) rad/s^2 to take it")
    return out


def run(vehicle: Vehicle, cases: list[LoadCase], mesh: MeshOptions = MeshOptions()
        ) -> ChassisLoadResponse:
    """The vehicle's chassis (its variant applied) under ``cases``."""
    return solve(build_chassis(vehicle, mesh), cases)
