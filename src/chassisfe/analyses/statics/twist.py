"""Static twist (thesis 4.2, Table 4.1): the twist *distribution* along the chassis.

Loads +Fz at LF and -Fz at RF (50-600 N), LR and RR fixed in all DOF, UR3 fixed at LF and RF.
A corner is either Riley's rigid suspension (a rigid spider from the wheel centre to the
corner's pickup nodes, tying their translations) or, once a suspension is defined, the
suspension on its connectors.
The twist at each station, from a pair of bottom-rail nodes a distance l apart, is
theta = arcsin((u_z,left - u_z,right) / l) (Eq. 4.1, positive for the left side going
down), and beside it the exact rotation of the deformed pair in the y-z plane.
"""

from __future__ import annotations

from typing import Literal

import time
from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import InputError
from ...fe.coupling import distributing_coupling
from ...fe.mesh import MeshOptions
from ...fe.solvers import solve_static
from ...model.loadcases import LoadCase
from ...model.vehicle import Vehicle
from ...assembly.chassis import ChassisModel, build_chassis
from ...assembly.vehicle import build_vehicle_model

DEFAULT_LOADS = np.arange(50.0, 601.0, 50.0)

TwistSupport = Literal["spider", "connectors"]
TWIST_SUPPORTS = ("spider", "connectors")


@dataclass
class TwistResult:
    name: str
    variant: str
    suspension: str
    loads_n: np.ndarray                 # (n_loads,)
    stations: list[str]
    station_x: np.ndarray               # (n_stations,) m
    angle_deg: np.ndarray               # (n_stations, n_loads) Eq. 4.1
    exact_angle_deg: np.ndarray         # (n_stations, n_loads)
    front_angle_deg: np.ndarray         # (n_loads,) from the front wheel centres
    torque_nm: np.ndarray               # (n_loads,) Fz x front track
    stiffness_nm_per_deg: float         # torque / chassis twist between the axles (stations
                                        # interpolated at the wheel-centre x)
    wheel_stiffness_nm_per_deg: float   # torque / front wheel-centre twist (with suspension)
    bay_stiffness_nm_per_deg: np.ndarray  # (n_stations - 1,) NaN where no torque passes
    linearity_r2: np.ndarray            # (n_stations,)
    mass_kg: float
    timings: dict[str, float] = field(default_factory=dict)


def _spider(model, vehicle: Vehicle, corner_name: str) -> int:
    corner = vehicle.corners[corner_name]
    centre = model.add_node(corner_name, corner.wheel_centre)
    # translations only: the pickups are ball joints, and a rigid body through three or
    # more non-collinear pickups already makes the corner rigid (as CalculiX's *RIGID BODY)
    for pickup in corner.pickups:
        model.constraints.rigid_link(centre, model.node(pickup), model.xyz, rotations=False,
                                     why=f"rigid spider {corner_name}")
    return centre


def _check(vehicle: Vehicle):
    file = vehicle.file
    missing = [c for c in ("LF", "RF", "LR", "RR") if c not in vehicle.corners]
    if missing:
        raise InputError(f"corner {missing[0]} is not defined", file=file, field="corners")
    if len(vehicle.stations) < 2:
        raise InputError("at least two twist stations are needed", file=file, field="stations")


def station_angles(xyz: np.ndarray, u: np.ndarray, left: np.ndarray, right: np.ndarray):
    """Eq. 4.1 and the exact y-z rotation of each (left, right) pair; u (n_nodes, 3, cases)."""
    d0 = xyz[right] - xyz[left]                              # (ns, 3)
    du = u[right] - u[left]                                  # (ns, 3, nc)
    length = np.linalg.norm(d0, axis=1)[:, None]
    eq41 = np.degrees(np.arcsin(np.clip(-du[:, 2] / length, -1, 1)))
    d1y = d0[:, 1, None] + du[:, 1]
    d1z = d0[:, 2, None] + du[:, 2]
    cross = d0[:, 1, None] * d1z - d0[:, 2, None] * d1y
    dot = d0[:, 1, None] * d1y + d0[:, 2, None] * d1z
    exact = -np.degrees(np.arctan2(cross, dot))
    return eq41, exact


def _model(vehicle: Vehicle, suspension: str, mesh: MeshOptions,
           chassis: ChassisModel | None = None):
    """The FE model and the wheel-centre node of each corner; ``chassis``: the vehicle's
    chassis already built with ``mesh`` (copied, not changed)."""
    if suspension == "spider":
        _check(vehicle)
        if chassis is None:
            chassis = build_chassis(vehicle, mesh)
        else:
            chassis = replace(chassis, model=chassis.model.copy())
        model = chassis.model
        return model, chassis.chassis_mass(), {c: _spider(model, vehicle, c)
                                               for c in ("LF", "RF", "LR", "RR")}
    if suspension == "connectors":
        if len(vehicle.stations) < 2:
            raise InputError("at least two twist stations are needed",
                             file=vehicle.file, field="stations")
        # the thesis's twist model: the full suspension without the tyre springs (4.2.2); a
        # chassis study, so the bare chassis: no driver, no engine
        vm = build_vehicle_model(vehicle, mesh=mesh, tyres=False, occupants=False,
                                 chassis=chassis)
        model = vm.model
        return model, vm.chassis.chassis_mass(), {c: model.node(c) for c in vm.corners}
    raise InputError(f"unknown corner model {suspension!r} (use connectors or spider)",
                     field="--suspension")


def supported_model(vehicle: Vehicle, suspension: TwistSupport = "spider",
                    mesh: MeshOptions = MeshOptions(), chassis: ChassisModel | None = None):
    """Table 4.1's model: (FE model, chassis mass, wheel-centre node per corner), LR and RR
    fixed in all DOF, UR3 fixed at LF and RF; loads go on LF and RF in z. ``chassis``: the
    vehicle's chassis already built with ``mesh`` (copied, not changed)."""
    model, chassis_mass, centres = _model(vehicle, suspension, mesh, chassis)
    for c in ("LR", "RR"):
        model.constraints.fix(centres[c], range(6), why=f"{c} fixed (Table 4.1)")
    for c in ("LF", "RF"):
        model.constraints.fix(centres[c], [5], why=f"{c} UR3 (Table 4.1)")
    return model, chassis_mass, centres


def run(vehicle: Vehicle, loads=DEFAULT_LOADS, suspension: TwistSupport = "spider",
        mesh: MeshOptions = MeshOptions(), chassis: ChassisModel | None = None) -> TwistResult:
    """Static twist of the vehicle's chassis (its variant applied) for each load Fz.

    ``suspension``: ``spider`` (rigid suspension) or ``connectors`` (the suspension);
    ``chassis``: the vehicle's chassis already built with ``mesh`` (``build_chassis``), reused
    (copied, not changed) instead of built again."""
    if suspension not in TWIST_SUPPORTS:
        raise InputError(f"must be one of {', '.join(TWIST_SUPPORTS)}, got {suspension!r}",
                         field="suspension")
    t0 = time.perf_counter()
    model, chassis_mass, centres = supported_model(vehicle, suspension, mesh, chassis)
    loads = np.asarray(loads, dtype=float)
    F = np.zeros((model.n_dof, len(loads)))
    F[model.dof("LF", 2)] = loads
    F[model.dof("RF", 2)] = -loads
    K = model.stiffness()
    t1 = time.perf_counter()
    u = solve_static(K, F, model.reduction()).reshape(model.n_nodes, 6, len(loads))[:, :3]
    t2 = time.perf_counter()
    left = np.array([model.node(s.left) for s in vehicle.stations])
    right = np.array([model.node(s.right) for s in vehicle.stations])
    eq41, exact = station_angles(model.xyz, u, left, right)
    front, _ = station_angles(model.xyz, u, np.array([centres["LF"]]), np.array([centres["RF"]]))
    track = model.xyz[centres["RF"], 1] - model.xyz[centres["LF"], 1]
    torque = loads * track
    x = vehicle.station_x()
    x_front = 0.5 * (model.xyz[centres["LF"], 0] + model.xyz[centres["RF"], 0])
    x_rear = 0.5 * (model.xyz[centres["LR"], 0] + model.xyz[centres["RR"], 0])
    chassis_twist = _angle_at(x_front, x, eq41) - _angle_at(x_rear, x, eq41)
    stiffness = float(np.mean(torque / chassis_twist))
    wheel_stiffness = float(np.mean(torque / front[0]))
    bay = np.full(len(x) - 1, np.nan)
    for i in range(len(x) - 1):
        lo, hi = sorted((x[i], x[i + 1]))
        if lo >= x_rear - 1e-9 and hi <= x_front + 1e-9:   # the full torque passes this bay
            dtheta = np.abs(eq41[i] - eq41[i + 1])
            bay[i] = float(np.mean(torque / dtheta)) if np.all(dtheta > 0) else np.inf
    r2 = np.array([_r_squared(loads, a) for a in eq41])
    return TwistResult(vehicle.name, vehicle.variant, suspension, loads,
                       [s.name for s in vehicle.stations], x, eq41, exact, front[0], torque,
                       stiffness, wheel_stiffness, bay, r2, chassis_mass,
                       {"assemble_s": t1 - t0, "solve_s": t2 - t1,
                        "total_s": time.perf_counter() - t0})


def _angle_at(x0: float, x: np.ndarray, angles: np.ndarray) -> np.ndarray:
    """Station angles (n_stations, n_loads) interpolated linearly at x0, per load."""
    order = np.argsort(x)
    return np.array([np.interp(x0, x[order], a[order]) for a in angles.T])


def _r_squared(x: np.ndarray, y: np.ndarray) -> float:
    """R^2 of a least-squares line through the (load, angle) points."""
    if len(x) < 3:
        return float("nan")
    coef = np.polyfit(x, y, 1)
    ss_res = np.sum((y - np.polyval(coef, x)) ** 2)
    ss_tot = np.sum((y - y.mean()) ** 2)
    return float(1 - ss_res / ss_tot) if ss_tot > 0 else float("nan")


def twist_load_case(vehicle: Vehicle, force: float = 600.0) -> LoadCase:
    """Table 4.1's twist as a self-balanced load case for inertia relief: +Fz at the left
    front wheel centre and -Fz at the right (SAE z down: the left side pushed down), the
    rear wheel centres the opposite couple (Fz t_front / t_rear), each wheel centre's force
    passed to its chassis pickups by a distributing coupling (fe/coupling.py), no gravity."""
    _check(vehicle)
    frame = vehicle.frame
    track = {axle: abs(vehicle.corners[r].wheel_centre[1] - vehicle.corners[lt].wheel_centre[1])
             for axle, (lt, r) in (("front", ("LF", "RF")), ("rear", ("LR", "RR")))}
    rear = force * track["front"] / track["rear"]
    loads: dict[str, np.ndarray] = {}
    for name, fz in (("LF", force), ("RF", -force), ("LR", -rear), ("RR", rear)):
        corner = vehicle.corners[name]
        xyz = np.array([frame.position(p) for p in corner.pickups])
        G = distributing_coupling(xyz, np.ones(len(xyz)), corner.wheel_centre)
        nodal = (G.T @ np.array([0.0, 0.0, fz, 0.0, 0.0, 0.0])).reshape(-1, 3)
        for p, f in zip(corner.pickups, nodal):
            loads[p] = loads.get(p, np.zeros(3)) + f
    return LoadCase(f"twist {force:g} N (Table 4.1)",
                    {p: tuple(float(x) for x in f) + (0.0, 0.0, 0.0) for p, f in loads.items()},
                    gravity=(0.0, 0.0, 0.0), source={"kind": "twist", "force_n": force})
