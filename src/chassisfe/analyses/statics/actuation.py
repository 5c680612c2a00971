"""Static suspension actuation (thesis 4.1): the chassis pickups held, each ground node moved
up by a wheel travel, the spring's relative motion read: the FE motion ratio.

Linear FE gives the derivative at ride height, d spring / d wheel, which must equal the
rigid-link kinematic motion ratio of the same hardpoints (docs/validation.md: 1 %).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...fe.connectors import relative_motion
from ...fe.mesh import MeshOptions
from ...fe.solvers import solve_static
from ...model.vehicle import Vehicle
from ...assembly.vehicle import build_vehicle_model


@dataclass
class ActuationResult:
    corners: tuple[str, ...]
    ground_travel_m: float
    wheel_travel_m: dict[str, float]     # bump positive (wheel centre up)
    spring_travel_m: dict[str, float]    # compression positive
    motion_ratio: dict[str, float]


def run(vehicle: Vehicle, ground_travel: float = 0.0254,
        mesh: MeshOptions = MeshOptions()) -> ActuationResult:
    """Every corner actuated at once with the chassis held (the corners do not interact)."""
    vm = build_vehicle_model(vehicle, mesh=mesh)
    model = vm.model
    for node in vm.holdable_chassis_nodes():   # off-frame pickups follow their tubes
        model.constraints.fix(int(node), why="chassis held (4.1)")
    for corner in vm.corners:   # SAE z is down: the ground node moves up by -travel
        model.constraints.fix(model.node(f"GROUND-{corner}"), [0, 1, 2],
                              [0.0, 0.0, -ground_travel], why=f"GROUND-{corner} actuated")
    u = solve_static(model.stiffness(), np.zeros(model.n_dof), model.reduction())
    wheel = {c: -float(u[model.dof(c, 2)]) for c in vm.corners}
    spring = {c: -float(relative_motion(model, vm.connectors[f"{c}.SPRING"], u))
              for c in vm.corners}
    return ActuationResult(vm.corners, ground_travel, wheel, spring,
                           {c: spring[c] / wheel[c] for c in vm.corners})
