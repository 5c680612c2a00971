"""Quasi-static design load cases: the car in a steady acceleration state (a_x, a_y, n_z), its
loads found through the same FE vehicle model as every other study (``assembly/vehicle.py``:
chassis, suspension members and connectors, occupants).

For a state (``model/loadcases.AccelerationState``) every mass of the car carries its
d'Alembert load m (g - a) with a = (a_x, a_y, (1 - n_z) g): n_z g down, the inertia of braking,
accelerating or cornering. The road holds each contact patch vertically (GROUND-xx on a stiff
vertical spring): the four vertical reactions are statically indeterminate, so the weight
transfer (longitudinal and lateral, with the suspension's roll stiffness distribution and its
geometry) is what the suspension's own static equilibrium gives. In the road plane each tyre
takes its share of m (a_x, a_y) in proportion to its vertical load (the friction ellipse's
assumption of one mu for all four tyres), iterated with the vertical loads to a fixed point;
what the tyre forces leave of the in-plane balance (a yaw moment when the front and rear shares
differ from the load split) is taken by the car's own in-plane inertia (inertia relief on x, y
and yaw, ``fe/inertia_relief.py``), reported as a yaw acceleration.

The design load case is then what the bare chassis needs (``model/loadcases.LoadCase``): the
forces and moments the suspension, the driver and the engine put on each chassis node, from the
chassis's own equilibrium, K_c u_c - M_c b - C_c^T lambda_c (chassis elements only, less the
forces of the chassis's own constraints, recovered with every constraint force of the vehicle
from its residual, ``fe/reactions.py``): the ties of its panels stay internal, and a pickup
tied to a tube or bracketed to a node carries its load at its own node (the tie takes it on to
the tube), and its rigid-body acceleration. Two invariants are enforced, not reported: every
other chassis node carries nothing (the largest force there, ``stray_n``, below 1e-6 of the
largest pickup load), and every case balances the chassis's inertia (forces, and moments
about its centre of mass, to 1e-6: ``assembly/loads.require_balance``); either failing is a
:class:`LoadBalanceError` naming the state and the nodes.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ..assembly.loads import require_balance
from ..assembly.vehicle import VehicleModel, build_vehicle_model
from ..errors import InputError, LoadBalanceError
from ..fe.discrete import SpringBlock
from ..fe.dofs import DOFS_PER_NODE
from ..fe.inertia_relief import inertia_relief
from ..fe.reactions import multipliers
from ..fe.mesh import MeshOptions
from ..model.loadcases import GRAVITY_SAE, STANDARD_STATES, AccelerationState, LoadCase
from ..model.vehicle import Vehicle

log = logging.getLogger(__name__)
ITERATIONS = 30
ROAD_RATE = 1e10           # N/m: the road under a contact patch (the tyre is 1.2e5 N/m)
TOLERANCE = 1e-9           # relative change of the vertical loads between iterations
STRAY_TOLERANCE = 1e-6     # of the largest pickup load: the most a free chassis node may carry


@dataclass
class QuasiStaticCase:
    """One state's result: ``tyre_force`` (road on tyre, N, SAE: fz < 0 pushes up) per
    corner, ``wheel_load`` (N, >= 0 when the tyre touches), the in-plane rigid-body
    accelerations (x, y m/s^2, yaw rad/s^2) inertia relief needed, the chassis load case."""

    state: AccelerationState
    tyre_force: dict[str, np.ndarray]
    wheel_load: dict[str, float]
    inplane_acceleration: np.ndarray
    load_case: LoadCase
    stray_n: float
    iterations: int
    displacement: np.ndarray = field(repr=False, default=None)


@dataclass
class QuasiStaticResult:
    vehicle: str
    variant: str
    mass_kg: float
    centre_of_mass: np.ndarray
    chassis_centre_of_mass: np.ndarray
    cases: list[QuasiStaticCase]


def _chassis_parts(vm: VehicleModel):
    """The bare chassis's stiffness, mass and reduction, on the first DOFs of ``vm``."""
    bare = vm.bare_chassis.model
    return bare, bare.stiffness(), bare.mass(), bare.reduction()


def solve_state(vm: VehicleModel, state: AccelerationState) -> QuasiStaticCase:
    """The module docstring's solve for one state on the FE vehicle model ``vm``."""
    model = vm.model.copy()
    ground_nodes = [model.node(f"GROUND-{c}") for c in vm.corners]
    # the road: a stiff vertical spring under each contact patch, whose force is the wheel
    # load (a pinned DOF's reaction would also hold the tyre connector's constraint forces)
    model.add_block(SpringBlock(-np.ones(len(ground_nodes), int), ground_nodes,
                                np.tile([0.0, 0.0, 1.0], (len(ground_nodes), 1)), ROAD_RATE))
    K, M, red = model.stiffness(), model.mass(), model.reduction()
    com = model.centre_of_mass()
    R6 = model.rigid_body_fields(about=com)
    mass = float(R6[:, 0] @ (M @ R6[:, 0]))
    b = np.asarray(GRAVITY_SAE) - np.asarray(state.acceleration)     # d'Alembert per kg
    F_body = M @ (R6[:, :3] @ b)
    ground = np.array([DOFS_PER_NODE * model.node(f"GROUND-{c}") for c in vm.corners])
    horizontal = mass * np.array([state.ax, state.ay])               # road on car, in total
    share = np.full(len(vm.corners), 1.0 / len(vm.corners))
    for it in range(1, ITERATIONS + 1):
        F = F_body.copy()
        for k, dof in enumerate(ground):
            F[dof:dof + 2] += share[k] * horizontal
        sol = inertia_relief(K, M, F, red, R6[:, [0, 1, 5]])
        fz = ROAD_RATE * sol.u[ground + 2]            # load on the tyre: the road pushes -z
        new = np.maximum(fz, 0.0) / max(np.maximum(fz, 0.0).sum(), 1e-300)
        change = np.abs(new - share).max()
        share = new
        if change < TOLERANCE:
            break
    total = fz.sum()
    if not np.isclose(total, state.nz * mass * GRAVITY_SAE[2], rtol=1e-6):
        raise InputError(f"state {state.name!r}: the vertical reactions sum to {total:.1f} N, "
                         f"not n_z m g = {state.nz * mass * GRAVITY_SAE[2]:.1f} N",
                         field="states")
    tyre = {c: np.array([share[k] * horizontal[0], share[k] * horizontal[1], -fz[k]])
            for k, c in enumerate(vm.corners)}
    case, stray = chassis_load_case(vm, model, K, F, sol, b, com, state)
    return QuasiStaticCase(state, tyre, {c: float(f) for c, f in zip(vm.corners, fz)},
                           sol.acceleration, case, stray, it, sol.u)


def chassis_load_case(vm: VehicleModel, model, K, F, sol, b: np.ndarray, com,
                      state: AccelerationState):
    """The chassis's loads at its nodes from its own equilibrium (module docstring), and the
    largest force at a node that should carry none. ``model``, ``K`` and ``F`` are the
    vehicle model, its stiffness and the load ``sol`` (an inertia-relief solution on x, y
    and yaw) answers.

    The chassis's own constraints (the ties and brackets of its off-frame pickups, its
    panels' ties) are internal: their forces, recovered with every other constraint's from
    the vehicle's residual (``fe/reactions.py``), are taken out of the chassis elements'
    K_c u_c - M_c b, so a pickup tied to a tube carries its load at its own node."""
    bare, Kc, Mc, _ = _chassis_parts(vm)
    n = bare.n_dof
    ch_com = bare.centre_of_mass()
    inplane = sol.acceleration
    # the chassis's rigid-body motion: the state's acceleration and the in-plane correction
    # inertia relief found (x, y and a yaw acceleration about the car's centre of mass)
    accel = np.asarray(state.acceleration) + np.array([inplane[0], inplane[1], 0.0])
    yaw = np.array([0.0, 0.0, inplane[2]])
    accel = accel + np.cross(yaw, ch_com - com)      # the chassis centre's share of the yaw
    case = LoadCase(state.name, {}, tuple(accel), tuple(yaw), source={
        "kind": "quasi-static", "ax_m_per_s2": state.ax, "ay_m_per_s2": state.ay,
        "nz": state.nz})
    R3 = model.rigid_body_fields(about=com)[:, [0, 1, 5]]
    residual = K @ sol.u - (F - model.mass() @ (R3 @ inplane))
    C = model.constraints.matrix(model.n_dof)
    lam = multipliers(C, residual)
    own = len(bare.constraints)
    internal = C[:own].T @ lam[:own]
    U = np.zeros((bare.n_nodes, DOFS_PER_NODE))
    U[:, :3] = case.body_load(bare.xyz, ch_com)
    nodal = (Kc @ sol.u[:n] - Mc @ U.ravel() - internal[:n]).reshape(-1, DOFS_PER_NODE)
    loaded = set(vm.chassis_attachments())
    free = np.array([label not in loaded for label in bare.labels])
    force = np.linalg.norm(nodal[:, :3], axis=1)
    largest = float(force[~free].max(initial=0.0))
    stray = float(force[free].max(initial=0.0))
    if stray > STRAY_TOLERANCE * largest:
        worst = np.flatnonzero(free & (force > STRAY_TOLERANCE * largest))
        names = ", ".join(f"{bare.labels[i]} {force[i]:.3g} N" for i in worst[:5])
        raise LoadBalanceError(f"state {state.name!r}: chassis nodes nothing acts on carry "
                               f"load ({names}; the largest pickup load is {largest:.4g} N): "
                               f"a pickup's load is not where its connector acts")
    nodal[np.abs(nodal) < 1e-9 * np.abs(nodal).max()] = 0.0    # round-off, not a load
    loads = {label: tuple(float(x) for x in nodal[i])
             for i, label in enumerate(bare.labels) if label in loaded}
    return LoadCase(case.name, loads, case.acceleration, case.angular_acceleration,
                    source=case.source), stray


def run(vehicle: Vehicle, states=STANDARD_STATES, mesh: MeshOptions = MeshOptions()
        ) -> QuasiStaticResult:
    """Every state of ``states`` on the vehicle with its driver and engine (module docstring)."""
    vm = build_vehicle_model(vehicle, mesh=mesh, occupants=True)
    cases = [solve_state(vm, s) for s in states]
    bare = vm.bare_chassis.model
    require_balance(bare, [c.load_case for c in cases], bare.centre_of_mass())
    for c in cases:
        log.info("%s: wheel loads %s N, %d iterations", c.state.name,
                 ", ".join(f"{k} {v:.0f}" for k, v in c.wheel_load.items()), c.iterations)
    model = vm.model
    return QuasiStaticResult(vehicle.name, vehicle.variant, float(model.structural_mass()),
                             model.centre_of_mass(), vm.bare_chassis.model.centre_of_mass(),
                             cases)
