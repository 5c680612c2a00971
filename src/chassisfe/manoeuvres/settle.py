"""The gravity step of the bump manoeuvre (thesis 6.1.2, Table 6.1) and its check (6.1.3):
a static solve with gravity raised over load steps, ground nodes pinned in U1, U2, U3 and UR3,
steering held; the vertical ground reactions against Eqs. 6.2/6.3 from the centre of mass.
Mass and centre of mass are the whole vehicle's (``VehicleMBD.total_mass``,
``centre_of_mass``): chassis, suspension bodies and the occupants (driver, engine) if the
model carries them."""

from __future__ import annotations

import time
from dataclasses import dataclass

import numpy as np

from ..errors import SolverError
from ..mbd.vehicle import TABLE_6_1, VehicleMBD

RELEASE_TIME = 0.5       # s: the settle's in-plane ground reactions let go over this time



def check_release_time(release_time: float) -> None:
    """A manoeuvre's release step must outlast the settle's release of its in-plane
    reactions (``RELEASE_TIME``), or the wheels take over with load still stored."""
    if release_time < RELEASE_TIME:
        raise ValueError(f"release_time {release_time} s is shorter than the settle's "
                         f"release of its reactions ({RELEASE_TIME} s)")

@dataclass
class SettleResult:
    """Static equilibrium under gravity (Table 6.1).

    ``reactions``: force of the ground on each ground node (N, global SAE axes, so the
    vertical part is negative), the Lagrange multipliers of the U1-U3 pins; ``expected_z``
    the vertical loads of Eqs. 6.2/6.3 (N, positive) from the centre of mass."""

    reactions: dict[str, np.ndarray]
    expected_z: dict[str, float]
    centre_of_mass: np.ndarray
    total_mass: float
    wall_s: float
    occupant_mass: float = 0.0

    def vertical_load(self) -> dict[str, float]:
        """Wheel loads (N, positive): minus the vertical reaction."""
        return {c: -float(f[2]) for c, f in self.reactions.items()}

    def relative_error(self) -> dict[str, float]:
        return {c: f / self.expected_z[c] - 1 for c, f in self.vertical_load().items()}


def simulation_settings(h: float | None = None, rho_inf: float = 0.8):
    import exudyn as exu

    ss = exu.SimulationSettings()
    ss.timeIntegration.verboseMode = 0
    ss.staticSolver.verboseMode = 0
    ss.solution.file.write = False
    ss.solution.sensors.writePeriod = 1e9
    ss.timeIntegration.adaptiveStep = False
    ss.timeIntegration.newton.useModifiedNewton = True
    # 1e-6: spring travels agree with 1e-8 to 4e-9 m on the example, 30 % fewer iterations
    ss.timeIntegration.newton.relativeTolerance = 1e-6
    ss.timeIntegration.generalizedAlpha.spectralRadius = rho_inf
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    return ss


def expected_reactions(vm: VehicleMBD, gravity: float, com=None) -> dict[str, float]:
    """Eqs. 6.2/6.3: F_z1 = m g a_2 / (2 l) at each front ground node, F_z2 = m g a_1 / (2 l)
    at each rear one, a_1, a_2 the distances of the centre of mass to the front and rear axles
    (the ground nodes' mean x) and l = a_1 + a_2 (upward positive); m and the centre of mass
    those of the whole vehicle, occupants included."""
    com = vm.centre_of_mass() if com is None else com
    s = vm.fe.suspension
    x = {a: np.mean([vm.ground[c.name].xyz[0] for c in s.axle_corners(a)])
         for a in ("front", "rear")}
    a1, a2 = x["front"] - com[0], com[0] - x["rear"]
    l = a1 + a2
    w = vm.total_mass * gravity
    return {c.name: w * (a2 if c.axle == "front" else a1) / (2 * l) for c in s.corners}


def release_profile(tau: float, release_time: float = RELEASE_TIME) -> float:
    """1 before the release starts (tau <= 0), then a half cosine down to 0 at tau =
    ``release_time`` (zero slope at both ends)."""
    if tau <= 0.0:
        return 1.0
    if tau >= release_time:
        return 0.0
    return 0.5 * (1.0 + np.cos(np.pi * tau / release_time))


def _release(reactions: dict[str, np.ndarray], t0: float, release_time: float):
    """(corner, t) -> the in-plane (U1, U2) ground reaction of the settle, ramped down from
    ``t0`` over ``release_time`` (the force a released pin leaves behind, as Abaqus ramps a
    removed boundary condition's reaction off)."""
    planar = {c: np.array([f[0], f[1], 0.0]) for c, f in reactions.items()}

    def force(corner, t):
        return planar[corner] * release_profile(t - t0, release_time)
    return force


def settle(vm: VehicleMBD, load_steps: int = 2, duration: float = 1.0) -> SettleResult:
    """Gravity step (Table 6.1): static equilibrium, the state kept as the initial state
    (gravity raised linearly over ``load_steps`` steps of a ``duration`` s pseudo-time).

    With the contact patches pinned in U1 and U2 the settling car cannot scrub, so the ground
    holds each patch with an in-plane reaction (0.5-0.7 kN on the example without occupants,
    4.4 kN laterally at the rear with driver and engine). When a manoeuvre frees U1, U2
    (Tables 6.2, 6.3) these reactions are not dropped at once, which would strike the car
    like an impulse (with the occupants aboard, Newton failed on the second step of the
    speed ramp): each ground node keeps them as a force, ramped down to zero by a half
    cosine over ``RELEASE_TIME`` s from the end of the settle (``vm.user["release"]``)."""
    import exudyn as exu

    vm.set_ground(TABLE_6_1)
    vm.set_steering_held(True)
    vm.set_drive(False)
    vm.user["bump"] = None
    vm.user["release"] = None
    ss = simulation_settings()
    ss.staticSolver.numberOfLoadSteps = load_steps
    ss.staticSolver.loadStepDuration = duration
    ss.staticSolver.newton.useModifiedNewton = False
    ss.staticSolver.adaptiveStep = True
    t0 = time.perf_counter()
    try:
        vm.mbs.SolveStatic(ss, updateInitialValues=True)
    except Exception as exc:          # exudyn raises its own SolverError or RuntimeError
        if "KeyboardInterrupt" in str(exc):           # Ctrl-C inside a user function
            raise KeyboardInterrupt from None
        raise SolverError(f"gravity settle (Table 6.1) did not converge: {exc}") from None
    wall = time.perf_counter() - t0
    reactions = {}
    for corner, g in vm.ground.items():
        f = [float(vm.mbs.GetObjectOutput(item, exu.OutputVariableType.Force))
             for item in g.constraints[:3]]
        reactions[corner] = np.array(f)
    vm.user["release"] = _release(reactions, duration, RELEASE_TIME)
    gravity = float(np.linalg.norm(vm.options.gravity))
    com = vm.centre_of_mass()
    return SettleResult(reactions, expected_reactions(vm, gravity, com), com, vm.total_mass, wall,
                        vm.occupant_mass)
