"""Quasi-static design load cases: the car in a steady acceleration state (a_x, a_y, n_z), its
loads found through the same FE vehicle model as every other study (``assembly/vehicle.py``:
chassis, suspension members and connectors, occupants).

For a state (``model/loadcases.AccelerationState``) every mass of the car carries its
d'Alembert load m (g - a) with a = (a_x, a_y, (1 - n_z) g): n_z g down, the inertia of braking,
accelerating or cornering. Each tyre meets the road at its real contact point
(``Corner.contact_point``: the wheel centre's ground point, or GROUND): a node rigid on the
upright there, on a vertical spring of the tyre's rate, so the scrub radius and the mechanical
trail put their moments on the upright and through the tie rods on the rack (the thesis's
tyre connector, 3.4.6, acts where the kingpin axis meets the ground: no scrub, no trail, a
track 6-8 % narrower on the example). The four vertical reactions are statically
indeterminate, so the weight transfer (longitudinal and lateral, with the suspension's roll
stiffness distribution and its geometry) is what the suspension's own static equilibrium
gives. In the road plane each tyre takes its share of m (a_x, a_y) in proportion to its
vertical load (the friction ellipse's assumption of one mu for all four tyres), iterated with
the vertical loads to a fixed point; what the tyre forces leave of the in-plane balance (a yaw
moment when the front and rear shares differ from the load split) is taken by the car's own
in-plane inertia (inertia relief on x, y and yaw, ``fe/inertia_relief.py``), reported as a yaw
acceleration. With a slip tyre set (``tyres:``, ``model/tyre.py``) each tyre also puts its
aligning moment on the upright: M_z of the Magic Formula at the slip angle that gives its side
force in pure side slip (``lateral_slip``; clipped at the peak; the longitudinal slip of a
combined state is left out of it). The spinning wheels add their d'Alembert moments
(``_spin_moments``): in a steady turn the gyroscopic roll moment I_s a_y / r per wheel (I_s the
wheel's spin inertia, ``Axle.spin_inertia``), which moves load to the outside wheels as the
multibody car's spinning wheels do (4 I_s a_y / r, 30 N m at the skidpad: three quarters of
the two models' lateral-transfer difference without it), and the spin's pitch moment
I_s a_x / r when the car brakes or accelerates.

The driver holds the wheel (``steering="held"``, the default): the rack is held at its
straight-ahead position on its mounts (their TRANSLATOR springs made rigid, ``HELD_RACK_RATE``)
and ``rack_force`` is the force it takes to hold it; ``steering="free"`` leaves the rack on the
thesis's mount springs (Table 3.4, 2 x 10 N/mm), so the wheels steer under load and the rack
force is those springs' reaction to that steer.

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
from dataclasses import dataclass, field, replace

import numpy as np

from ...assembly.loads import body_field, require_balance
from ...assembly.vehicle import VehicleModel, build_vehicle_model
from ...errors import InputError, LoadBalanceError
from ...fe.discrete import SpringBlock
from ...fe.dofs import DOFS_PER_NODE
from ...fe.inertia_relief import inertia_relief
from ...fe.reactions import multipliers
from ...fe.mesh import MeshOptions
from ...model.loadcases import GRAVITY_SAE, STANDARD_STATES, AccelerationState, LoadCase
from ...model.tyre import contact_axes
from ...model.tyre_law import lateral_slip
from ...model.vehicle import Vehicle

log = logging.getLogger(__name__)
ITERATIONS = 30
HELD_RACK_RATE = 1e8       # N/m per mount: the rack held (steer stiffness ~3e3 N/m at the rack:
                           # 3e-5 of its force lost; stiffer costs the solve its digits)
STEERING = ("held", "free")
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
    rack_force: float = 0.0
    """N along the rack (SAE y) on the chassis from its mounts: to hold the rack (held), or
    the mount springs' reaction to the wheels' steer (free)."""
    aligning_moment: dict[str, float] = field(default_factory=dict)
    """N m about SAE z at each contact patch: the slip tyre's M_z (vehicle.tyre) at the slip
    angle that gives its side force (pure side slip), 0 without a tyre set."""

    def lifted(self) -> list[str]:
        """The corners whose wheel load is negative: the wheel would leave the road, which the
        linear state (the tyre a spring in tension too) does not let it."""
        return [c for c, f in self.wheel_load.items() if f < 0]


@dataclass
class QuasiStaticResult:
    vehicle: str
    variant: str
    mass_kg: float
    centre_of_mass: np.ndarray
    chassis_centre_of_mass: np.ndarray
    cases: list[QuasiStaticCase]
    steering: str = "held"


def _chassis_parts(vm: VehicleModel):
    """The bare chassis's stiffness, mass and reduction, on the first DOFs of ``vm``."""
    bare = vm.bare_chassis.model
    return bare, bare.stiffness(), bare.mass(), bare.reduction()


def state_model(vehicle: Vehicle, mesh: MeshOptions = MeshOptions(),
                steering: str = "held") -> VehicleModel:
    """The FE vehicle model the states are solved on (module docstring): the thesis's tyre
    connectors left out (:func:`solve_state` puts each tyre at its contact point), the rack
    held or on its mount springs."""
    if steering not in STEERING:
        raise InputError(f"steering must be {' or '.join(STEERING)}, got {steering!r}",
                         field="--steering")
    suspension = vehicle.require_suspension()
    if steering == "held" and suspension.rack is not None:
        suspension = replace(suspension, rack=replace(suspension.rack,
                                                      stiffness=HELD_RACK_RATE))
    return build_vehicle_model(vehicle, suspension, mesh=mesh, tyres=False, occupants=True)


def _add_contacts(vm: VehicleModel, model) -> tuple[np.ndarray, np.ndarray]:
    """Each corner's contact node (``CONTACT-LF`` ...) rigid on its upright at the contact
    point, on a vertical spring to the road with its tyre's rate: their DOF offsets and
    rates."""
    s = vm.suspension
    nodes, rates = [], []
    for name in vm.corners:
        corner = s.corner(name)
        tyre = s.axles[corner.axle].tyre
        node = model.add_node(f"CONTACT-{name}", corner.contact_point(tyre.radius))
        model.constraints.rigid_link(model.node(name), node, model.xyz,
                                     why=f"{name}: the wheel on its contact patch")
        nodes.append(node)
        rates.append(tyre.stiffness)
    model.add_block(SpringBlock(-np.ones(len(nodes), int), nodes,
                                np.tile([0.0, 0.0, 1.0], (len(nodes), 1)), rates))
    return DOFS_PER_NODE * np.array(nodes), np.array(rates)


def rack_force(vm: VehicleModel, model, u: np.ndarray) -> float:
    """The force along the rack (SAE y) its mount springs put on the chassis (N)."""
    rack = vm.suspension.rack
    if rack is None:
        return 0.0
    total = 0.0
    for mount in rack.mounts:     # the TRANSLATOR's U1 along y (model/suspension_parts.py)
        a, b = DOFS_PER_NODE * model.node(mount), DOFS_PER_NODE * model.node(f"RACK.{mount}")
        total += rack.stiffness * (u[b + 1] - u[a + 1])
    return float(total)


def _spin_moments(vm: VehicleModel, model, state: AccelerationState) -> np.ndarray:
    """The spinning wheels' d'Alembert moments -dH/dt at the wheel nodes (module docstring):
    rolling forward at v, a wheel spins at omega = v / r about -y (SAE), H = -I_s omega y; in
    the car's steady turn (yaw rate Omega = a_y / v) and its speed change (d omega / dt =
    a_x / r), dH/dt = I_s (a_y x - a_x y) / r, so each wheel carries I_s (a_x y - a_y x) / r
    whatever the speed: the gyroscopic roll moment and the spin's pitch moment."""
    F = np.zeros(model.n_dof)
    s = vm.suspension
    for name in vm.corners:
        axle = s.axles[s.corner(name).axle]
        dof = DOFS_PER_NODE * model.node(name)
        k = axle.spin_inertia() / axle.tyre.radius
        F[dof + 3:dof + 5] += k * np.array([-state.ay, state.ax])
    return F


def _inclinations(vm: VehicleModel) -> np.ndarray:
    """Each wheel's inclination to the road at the design position (rad, SAE contact axes)."""
    s = vm.suspension
    axes = [s.corner(c).side * s.corner(c).spin_axis() for c in vm.corners]  # to its right
    return contact_axes(np.array(axes))[2]


def solve_state(vm: VehicleModel, state: AccelerationState,
                aligning: bool = True) -> QuasiStaticCase:
    """The module docstring's solve for one state on the FE vehicle model ``vm``
    (:func:`state_model`); ``aligning=False`` leaves the tyres' aligning moment out."""
    model = vm.model.copy()
    contact, rate = _add_contacts(vm, model)
    tyre_set = vm.vehicle.tyre if aligning else None
    gamma = _inclinations(vm)
    mz = np.zeros(len(contact))
    K, M, red = model.stiffness(), model.mass(), model.reduction()
    com = model.centre_of_mass()
    R6 = model.rigid_body_fields(about=com)
    mass = float(R6[:, 0] @ (M @ R6[:, 0]))
    b = np.asarray(GRAVITY_SAE) - np.asarray(state.acceleration)     # d'Alembert per kg
    F_body = M @ (R6[:, :3] @ b) + _spin_moments(vm, model, state)
    horizontal = mass * np.array([state.ax, state.ay])               # road on car, in total
    share = np.full(len(vm.corners), 1.0 / len(vm.corners))
    for it in range(1, ITERATIONS + 1):
        F = F_body.copy()
        for k, dof in enumerate(contact):
            F[dof:dof + 2] += share[k] * horizontal
            F[dof + 5] += mz[k]
        sol = inertia_relief(K, M, F, red, R6[:, [0, 1, 5]])
        fz = rate * sol.u[contact + 2]                # load on the tyre: the road pushes -z
        if tyre_set is not None:      # the slip tyre's M_z at the slip angle of its F_y
            _, mz, _ = lateral_slip(tyre_set, np.maximum(fz, 0.0), share * horizontal[1],
                                    gamma)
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
                           sol.acceleration, case, stray, it, sol.u,
                           rack_force(vm, model, sol.u),
                           {c: float(m) for c, m in zip(vm.corners, mz)})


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
    nodal = (Kc @ sol.u[:n] - Mc @ body_field(bare, case, ch_com)
             - internal[:n]).reshape(-1, DOFS_PER_NODE)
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


def run(vehicle: Vehicle, states=STANDARD_STATES, mesh: MeshOptions = MeshOptions(),
        steering: str = "held") -> QuasiStaticResult:
    """Every state of ``states`` on the vehicle with its driver and engine (module docstring),
    the steering ``held`` (the driver holds the wheel) or ``free``."""
    vm = state_model(vehicle, mesh, steering)
    cases = [solve_state(vm, s) for s in states]
    bare = vm.bare_chassis.model
    require_balance(bare, [c.load_case for c in cases], bare.centre_of_mass())
    for c in cases:
        log.info("%s: wheel loads %s N, rack force %.0f N (steering %s), %d iterations",
                 c.state.name, ", ".join(f"{k} {v:.0f}" for k, v in c.wheel_load.items()),
                 c.rack_force, steering, c.iterations)
        lifted = c.lifted()
        if lifted:      # the linear state holds that wheel down: say so, never silently
            log.warning("%s: %s would lift (wheel load %s N): the linear state holds it on "
                        "the road, so this case's loads there are not the car's", c.state.name,
                        ", ".join(lifted), ", ".join(f"{c.wheel_load[k]:.0f}" for k in lifted))
    model = vm.model
    return QuasiStaticResult(vehicle.name, vehicle.variant, float(model.structural_mass()),
                             model.centre_of_mass(), vm.bare_chassis.model.centre_of_mass(),
                             cases, steering)
