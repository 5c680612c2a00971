"""The chassis with its driver and engine (thesis 7.2.2): FE mass and centre of mass against
the closed form, and the free-free modes (``assembly/occupants.py`` places them)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...assembly.chassis import ChassisModel, build_chassis
from ...assembly.occupants import OccupantNodes, add_occupants, expected_centre_of_mass
from ...fe.mesh import MeshOptions
from ...fe.solvers import ModalResult, solve_modes
from ...model.occupants import Occupants


@dataclass
class OccupantsResult:
    """The chassis with its occupants: FE mass and centre of mass beside the closed form,
    and the free-free modes (rigid-body modes kept apart)."""

    chassis: ChassisModel
    nodes: dict[str, OccupantNodes]
    chassis_mass_kg: float
    chassis_centre: np.ndarray
    mass_kg: float
    centre_of_mass: np.ndarray
    expected_mass_kg: float
    expected_centre: np.ndarray
    modes: ModalResult | None


def run(vehicle, occupants: Occupants, n_modes: int = 12,
        mesh: MeshOptions = MeshOptions()) -> OccupantsResult:
    """Build the chassis, add the occupants, and solve its free-free modes (``n_modes`` = 0
    skips the eigen solve)."""
    chassis = build_chassis(vehicle, mesh)
    model = chassis.model
    m0, c0 = model.structural_mass(), model.centre_of_mass()
    nodes = add_occupants(model, occupants)
    m_expected, c_expected = expected_centre_of_mass(m0, c0, occupants)
    modes = None
    if n_modes:
        modes = solve_modes(model.stiffness(), model.mass(), n_modes, model.reduction(),
                            model.rigid_body_fields(), labels=lambda i: model.labels[i])
    return OccupantsResult(chassis, nodes, m0, c0, model.structural_mass(),
                           model.centre_of_mass(), m_expected, c_expected, modes)
