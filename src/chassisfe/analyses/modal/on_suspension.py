"""Modes of the chassis on its suspension (thesis 5.1.3, Table 5.1: ground nodes pinned).

Modes are named from the chassis nodes' motion (classify.py): heave, pitch, roll when the
chassis moves as a rigid body on the suspension; torsion, lateral bending, bending for the
interaction modes. Beside them, the rigid-chassis closed form: each corner a wheel rate
k_w = k MR^2 in series with the tyre, the sprung mass and inertia from the FE mass matrix:
heave and pitch from the coupled bounce-pitch pair, det(K - w^2 M) = 0 with
M = diag(m, I_yy), K = [[sum k_w, -sum k_w dx], [-sum k_w dx, sum k_w dx^2]], and
f_roll = sqrt(sum k_w dy^2 / I_xx) / 2 pi (Milliken & Milliken, RCVD, 16.2; dx, dy from the
sprung centre of mass). The textbook rate assumes the contact patch can scrub; the thesis's
connector tyre (3.4.6) holds it on the kingpin line, which adds stiffness (and it cannot
change camber, as 6.2.1 notes): ``run(..., tyre_guides=False)`` is the closed form's model.

The vehicle's occupants (driver, engine, thesis 7.2.2) are part of the model unless
``occupants=False`` (the thesis's 5.1.3 model had neither): the closed form counts them as sprung
mass and inertia (the engine's mounts, ~20 Hz, are stiff against the ~3 Hz ride), and a mode
counts as a chassis mode by the kinetic energy of the chassis and the occupants tied to it by a
coupling (the driver), not of an engine rattling on its mounts.
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np

from ...assembly.ground import pin_ground
from ...errors import InputError
from ...fe.mesh import MeshOptions
from ...fe.model import FEModel
from ...fe.solvers import solve_modes
from ...model.vehicle import Vehicle
from ...kinematics.corner import motion_ratio
from ..statics.roll_stiffness import heave_rates, twist_rates
from ...fe.classify import (SUSPENSION_KINDS, first_of_each, mode_shares, name_modes, rigid_fit,
                            with_unsprung)
from ...assembly.chassis import ChassisModel
from ...assembly.vehicle import VehicleModel, build_vehicle_model
from .classified import ClassifiedModes


@dataclass
class SuspensionModalStudy(ClassifiedModes):
    """Modes of the chassis on its suspension, named, beside the rigid-chassis closed form
    (module docstring)."""

    vehicle_model: VehicleModel
    closed_form_hz: dict[str, float]
    wheel_rates_n_per_m: dict[str, float]
    motion_ratios: dict[str, float]
    timings: dict[str, float] = field(default_factory=dict)
    roll_rates_n_per_m: dict[str, float] = field(default_factory=dict)   # with the bars
    roll: "RollBreakdown | None" = None     # why the roll mode is where it is

    @property
    def chassis(self):
        return self.vehicle_model.chassis

    def fe_model(self) -> FEModel:
        return self.vehicle_model.model


def sprung_properties(vm: VehicleModel):
    """Sprung mass (chassis and occupants), centre of mass and inertia about it, from the
    lumped mass (an occupant's own inertia about its centre included)."""
    diagonal = vm.model.mass(lumped=True).diagonal().reshape(-1, 6)
    m_all = diagonal[:, 0]
    idx = np.concatenate([vm.sprung_nodes, vm.occupant_body_nodes()])
    m = m_all[idx]
    x = vm.model.xyz[idx]
    cg = (m[:, None] * x).sum(axis=0) / m.sum()
    d = x - cg
    own = diagonal[idx, 3:].sum(axis=0)             # occupants' I_xx, I_yy, I_zz (chassis: 0)
    ixx = float(np.sum(m * (d[:, 1] ** 2 + d[:, 2] ** 2)) + own[0])
    iyy = float(np.sum(m * (d[:, 0] ** 2 + d[:, 2] ** 2)) + own[1])
    return float(m.sum()), cg, ixx, iyy


def axle_extras(suspension) -> tuple[dict[str, float], dict[str, float]]:
    """Per corner, the wheel rate (N/m) an anti-roll bar adds in roll and a heave spring adds
    in heave (analyses/statics/roll_stiffness.py): the bar's K_bar = k_t (sum d theta/dz_s y_s)^2
    shared as K_bar / sum y_s^2, the heave spring's k_h (sum dl/dz_s)^2 halved per side."""
    roll, heave = {}, {}
    for name, axle in suspension.axles.items():
        if axle.anti_roll_bar is not None:
            rates = twist_rates(suspension, name)
            y = {c.name: c.point("WHEEL_CENTRE")[1] for c in suspension.axle_corners(name)}
            k_bar = axle.anti_roll_bar.rate * sum(rates[n] * y[n] for n in y) ** 2
            roll.update({n: k_bar / sum(v ** 2 for v in y.values()) for n in y})
        if axle.heave_spring is not None:
            rates = heave_rates(suspension, name)
            k = axle.heave_spring.behaviour.stiffness * sum(rates.values()) ** 2 / 2
            heave.update({n: k for n in rates})
    return roll, heave


def closed_form(vm: VehicleModel, motion_ratios: dict[str, float]):
    """Rigid-chassis heave, pitch, roll frequencies (Hz) and the wheel rates (N/m) in heave
    (:func:`closed_form_rates`)."""
    frequencies, rates, _ = closed_form_rates(vm, motion_ratios)
    return frequencies, rates


def closed_form_rates(vm: VehicleModel, motion_ratios: dict[str, float]):
    """Rigid-chassis heave, pitch, roll frequencies (Hz), the wheel rates (N/m) in heave and
    in roll (an anti-roll bar and a heave spring counted: :func:`axle_extras`)."""
    mass, cg, ixx, iyy = sprung_properties(vm)
    rates, roll_rates, pos = {}, {}, {}
    roll_extra, heave_extra = axle_extras(vm.suspension)
    for corner in vm.corners:
        c = vm.suspension.corner(corner)
        axle = vm.suspension.axles[c.axle]
        k_wheel = axle.spring.stiffness * motion_ratios[corner] ** 2
        k_tyre = axle.tyre.stiffness
        k_heave = k_wheel + heave_extra.get(corner, 0.0)
        k_roll = k_wheel + roll_extra.get(corner, 0.0)
        rates[corner] = k_heave * k_tyre / (k_heave + k_tyre)
        roll_rates[corner] = k_roll * k_tyre / (k_roll + k_tyre)
        pos[corner] = c.point("WHEEL_CENTRE")
    k = np.array(list(rates.values()))
    k_rolls = np.array(list(roll_rates.values()))
    p = np.array(list(pos.values())) - cg
    two_pi = 2 * np.pi
    kx = np.sum(k * p[:, 0])
    K = np.array([[k.sum(), -kx], [-kx, np.sum(k * p[:, 0] ** 2)]])
    w2, vec = np.linalg.eig(np.linalg.solve(np.diag([mass, iyy]), K))
    order = np.argsort(w2.real)
    w2, vec = w2.real[order], vec.real[:, order]
    # the mode whose centre of oscillation lies between the axles is pitch (RCVD 16.2)
    centre = vec[0] / np.where(vec[1] == 0, 1e-300, vec[1])
    span = sorted(p[:, 0])
    is_pitch = (centre >= span[0]) & (centre <= span[-1])
    pitch_i = int(np.flatnonzero(is_pitch)[0]) if is_pitch.any() else 1
    f = np.sqrt(w2) / two_pi
    return ({"heave": float(f[1 - pitch_i]), "pitch": float(f[pitch_i]),
             "roll": float(np.sqrt(np.sum(k_rolls * p[:, 1] ** 2) / ixx) / two_pi)}, rates,
            roll_rates)


@dataclass(frozen=True)
class RollBreakdown:
    """The FE roll mode as a Rayleigh quotient, f = sqrt(K / I) / 2 pi per unit chassis roll
    angle theta (the rigid fit of the chassis nodes): ``stiffness`` phi^T K phi / theta^2
    (N m/rad), ``inertia_sprung`` and ``inertia_unsprung`` phi^T M phi / theta^2 of the chassis
    with the coupled occupants and of everything else (kg m^2), ``axis_z`` the height (SAE z, m)
    where the chassis's lateral motion vanishes (its instant roll axis), and the closed forms
    beside them: ``closed_stiffness`` sum k_w dy^2, ``inertia_cg`` the sprung I_xx about its
    centre of mass, ``inertia_axis`` that plus m h^2 about the roll axis."""

    frequency_hz: float
    stiffness: float
    inertia_sprung: float
    inertia_unsprung: float
    axis_z: float
    closed_stiffness: float
    inertia_cg: float
    inertia_axis: float

    @property
    def closed_form_about_axis_hz(self) -> float:
        """sqrt(sum k_w dy^2 / (I_cg + m h^2 + I_unsprung)) / 2 pi."""
        return float(np.sqrt(self.closed_stiffness / (self.inertia_axis + self.inertia_unsprung))
                     / (2 * np.pi))


def roll_breakdown(study: "SuspensionModalStudy", matrices=None) -> RollBreakdown:
    """Why the roll mode's frequency is what it is (``RollBreakdown``); ``matrices``: the
    model's (K, M, reduction) when already assembled (else assembled here)."""
    if "roll" not in study.first:
        raise InputError("no roll mode among the modes found", field="modes")
    vm = study.vehicle_model
    model = vm.model
    k = study.first["roll"][0] - 1                     # mode numbers count from 1
    phi = study.modes.shapes[:, k]
    K, M, red = matrices or (model.stiffness(), model.mass(), model.reduction())
    q = phi[red.masters]                               # the mode in reduced coordinates
    Kr, Mr = red.reduce_matrix(K), red.reduce_matrix(M)
    sprung = np.concatenate([vm.sprung_nodes, vm.occupant_body_nodes(coupled_only=True)])
    u = phi.reshape(model.n_nodes, 6)[vm.sprung_nodes, :3]
    t, rot, _, c = rigid_fit(model.xyz[vm.sprung_nodes], u[:, :, None])
    theta = float(rot[0, 0])
    mask = np.zeros(model.n_dof)
    mask[(6 * sprung[:, None] + np.arange(6)).ravel()] = 1.0
    ps = phi * mask
    i_sprung = float(ps @ (M @ ps)) / theta ** 2
    i_total = float(q @ (Mr @ q)) / theta ** 2
    mass, cg, ixx, _ = sprung_properties(vm)
    axis_z = float(c[2] + t[1, 0] / theta)              # u_y = t_y - theta (z - c_z) = 0
    rates = study.roll_rates_n_per_m or study.wheel_rates_n_per_m
    dy = np.array([vm.suspension.corner(n).point("WHEEL_CENTRE")[1] - cg[1] for n in rates])
    closed = float(np.sum(np.array(list(rates.values())) * dy ** 2))
    return RollBreakdown(float(study.first["roll"][1]), float(q @ (Kr @ q)) / theta ** 2,
                         i_sprung, i_total - i_sprung, axis_z, closed, ixx,
                         ixx + mass * (cg[2] - axis_z) ** 2)


def run(vehicle: Vehicle, n_modes: int = 20, mesh: MeshOptions = MeshOptions(),
        tyre_guides: bool = True, suspension=None, occupants: bool = True,
        chassis: ChassisModel | None = None):
    """First ``n_modes`` modes of the chassis on its suspension, ground pinned (Table 5.1);
    ``occupants=False`` leaves the driver and the engine out (the thesis's model);
    ``chassis``: the vehicle's chassis already built with ``mesh`` (``build_chassis``),
    reused (copied, not changed) instead of built again."""

    t0 = time.perf_counter()
    vm = build_vehicle_model(vehicle, suspension, mesh=mesh, tyre_guides=tyre_guides,
                             occupants=occupants, chassis=chassis)
    pin_ground(vm.model, vm.corners)
    model = vm.model
    K, M = model.stiffness(), model.mass()
    red = model.reduction()
    t1 = time.perf_counter()
    modes = solve_modes(K, M, n_modes, red,
                        model.rigid_body_fields(about=model.centre_of_mass()),
                        labels=lambda i: model.labels[i],
                        free_motions=0 if tyre_guides else 3)  # x, y, yaw on sliding tyres
    t2 = time.perf_counter()
    u = modes.shapes.reshape(model.n_nodes, 6, -1)[vm.sprung_nodes, :3]
    axle_x = tuple(float(np.mean([vm.suspension.corner(c).point("WHEEL_CENTRE")[0]
                                  for c in vm.corners if vm.suspension.corner(c).axle == a]))
                   for a in ("rear", "front"))
    # the chassis's (and what rides on it's) share of each mode's kinetic energy: a mode in
    # which it carries little is a wheel-hop or a suspension-member mode (fe/classify.py)
    sprung = np.zeros(model.n_dof)
    carried = np.concatenate([vm.sprung_nodes, vm.occupant_body_nodes(coupled_only=True)])
    sprung[(6 * carried[:, None] + np.arange(6)).ravel()] = 1.0
    phi = modes.shapes
    share = np.einsum("ij,ij->j", phi * sprung[:, None], M @ (phi * sprung[:, None])) \
        / np.einsum("ij,ij->j", phi, M @ phi)
    shares = with_unsprung(mode_shares(model.xyz[vm.sprung_nodes], u, axle_x=axle_x), share)
    kinds, _ = name_modes(shares, SUSPENSION_KINDS + ("other",), on_suspension=True)
    first = first_of_each(kinds, modes.frequencies_hz, SUSPENSION_KINDS)
    ratios = {c: motion_ratio(vm.suspension.corner(c)) for c in vm.corners}
    closed, rates, roll_rates = closed_form_rates(vm, ratios)
    study = SuspensionModalStudy(vehicle.name, vehicle.variant, model.structural_mass(), modes,
                                 kinds, shares, first, vm, closed, rates, ratios,
                                 {"assemble_s": t1 - t0, "solve_s": t2 - t1}, roll_rates)
    if "roll" in first:
        study.roll = roll_breakdown(study, (K, M, red))
    study.timings["total_s"] = time.perf_counter() - t0
    return study
