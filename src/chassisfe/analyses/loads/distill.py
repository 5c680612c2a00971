"""Load distillation: from a manoeuvre's histories to equivalent static load cases on the chassis.

Pure post-processing of a :class:`~chassisfe.manoeuvres.simulate.ManoeuvreResult` and the
multibody vehicle it ran on (``result.vehicle_mbd``), after the run:

1. **critical instants** in the dynamic part of the run (after the settle): the peak resultant
   force of every pickup, the peak chassis strain energy E = q^T K_r q / 2 of the FFRF modal
   coordinates (K_r = Psi^T K Psi on the condensed chassis, ``mbd/condensed.py``), and the
   peak twist between the axles (front minus rear bulkhead angle from the bulkhead nodes'
   elastic displacements ``node_e``, Eq. 4.1); instants that coincide are one, with every
   reason kept;
2. at each, the **equivalent static load case** (``model/loadcases.LoadCase``) in the chassis
   frame's axes (the FE model's axes; the chassis turns by a few mrad): the pickup forces and,
   where a connector's chassis marker is rigid, their moments; the driver's coupling load
   (force and moment at the coupling centre) spread onto its nodes by the transpose of the
   distributing coupling (``fe/coupling.py``); each engine mount's force and moment at its
   node; the chassis's rigid-body acceleration, angular acceleration and angular velocity, and
   gravity. The speed drive (Table 6.2) pushes on the chassis frame's translation, a
   mass-proportional load: it enters as the acceleration a - F_drive / m (the source keeps
   both); likewise a torque on the floating frame (``frame_torque``: the reaction of the
   slip-tyre manoeuvres' drive torque, engine and differential) enters as the angular
   acceleration alpha - J^-1 T (J the chassis's inertia about its centre of mass), so the
   case carries it as the FFRF body does, on its rigid-body coordinates only;
   An off-frame pickup's load is named by its own node (``LF.CHASSIS.FUCAF``), which the FE
   chassis ties to its tube or bracket; on the condensed chassis it acts at the frame node its
   marker is anchored to, with the lever (``mbd/offframe.py``);
   a run with a pickup moment beyond the largest pickup force of its instant times the
   frame's size is refused (``manoeuvres/records.implausible_moments``: a redundant pair of rigid
   markers on too coarse a mesh, the rack's two mounts at 1 element per member, took
   +-7.8e11 N m, which balanced and gave strength RF 7e-11);
3. **the balance**: the recorded frame acceleration balances the recorded loads only to the
   multibody solver's tolerance (~3e-5 of the larger of the largest pickup load and the car's
   weight, in force) and leaves out the
   chassis's elastic inertia (up to ~8e-3 in moment); the case takes the rigid-body
   acceleration that balances its loads exactly (``assembly/loads.balanced``, the recorded one
   kept in ``source``), and what that correction took is the recorded unbalance
   (``force_unbalance``, ``moment_unbalance``), refused above ``RECORDED_FORCE_LIMIT`` and
   ``RECORDED_MOMENT_LIMIT`` (a lost or doubled pickup load) by :class:`LoadBalanceError`;
   the case is then solved on the **full FE chassis by inertia relief**
   (``analyses/chassis_loads``) for its strain energy;
4. **the check**: the same case on the condensed chassis the FFRF body is built on (its K and
   M, inertia relief with its ``rigid_body_fields``), a load at a rigid marker spread as that
   marker spreads it (:meth:`CondensedSolver.load_vector`), compared with the FFRF body's own
   elastic field Psi q at that instant in the energy norm, ||Psi q - u_s||_K / ||u_s||_K (K is
   blind to rigid-body motion, and both fields are mean-axis). The difference has two parts,
   told apart by the same static solve within the FFRF basis (K_r q_s = Psi^T F): the
   *dynamic part* ||Psi q - Psi q_s||_K / ||u_s||_K (the chassis's own inertia in its modes,
   damping: the FFRF body is exactly in static equilibrium in its basis when nothing moves),
   flagged as significant above ``tolerance`` (5 %); and the *basis truncation*
   ||Psi q_s - u_s||_K / ||u_s||_K, flagged likewise, which vanishes on a statically complete
   basis (``MBDOptions.all_pickups``: every load node an interface, the markers' force and
   moment patterns; 22 % at the example's settled state on the default basis of 10
   fixed-interface modes, 0.4 % on the complete one).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field

import numpy as np

from ...assembly.loads import balanced, rigid_inertia
from ...errors import InputError, LoadBalanceError
from ...fe.coupling import distributing_coupling
from ...manoeuvres.records import implausible_moments, moment_message
from ...mbd.vehicle import VehicleMBD
from ...model.loadcases import LoadCase
from . import chassis_loads
from .condensed_solver import CondensedSolver
from ...manoeuvres.simulate import ManoeuvreResult

log = logging.getLogger(__name__)
TOLERANCE = 0.05            # FFRF vs equivalent static, energy norm
#: What a recorded instant's frame acceleration may leave unbalanced (of the largest pickup
#: load; the moment over that load times the chassis's size) before the balancing
#: acceleration takes it: the multibody solver's Newton tolerance leaves up to ~3e-5 in force;
#: the chassis's elastic inertia, which the rigid frame's Euler equations leave out, up to
#: ~9e-5 in moment on the examples' default bumps and ~2e-3 on the tests' coarse models (the
#: off-frame pickups' lost lever was 4.6e-3 before they were recorded under their own names).
#: A lost or doubled pickup load is far above the force limit. The Newton residual is relative
#: to the system's forces, whose scale is the car's weight, not the instant's largest pickup
#: load: the limits are shares of the larger of the two (examples/deck_table's bump at
#: t = 6.19 s, its largest pickup load 191 N, left 0.053 N: 2.8e-4 of that load, 2e-5 of the
#: car's weight).
RECORDED_FORCE_LIMIT = 1e-4
RECORDED_MOMENT_LIMIT = 2e-2


def check_recorded_balance(case: LoadCase, before, pickups, weight_n: float = 0.0) -> None:
    """A recorded case's unbalance within the limits above, as shares of the larger of its
    largest pickup load and ``weight_n`` (the car's weight, N), or :class:`LoadBalanceError`
    naming the case (its loads are then not those of one instant: a load lost or doubled)."""
    largest = max((np.linalg.norm(np.asarray(v)[:3]) for n, v in case.loads.items()
                   if n in pickups), default=0.0)
    scale = before.largest_n / max(largest, weight_n, 1e-300)
    force, moment = before.force_share * scale, before.moment_share * scale
    if force > RECORDED_FORCE_LIMIT or moment > RECORDED_MOMENT_LIMIT:
        raise LoadBalanceError(f"load case {case.name!r}: the recorded loads and the frame's "
                               f"acceleration leave {np.linalg.norm(before.force):.4g} N and "
                               f"{np.linalg.norm(before.moment):.4g} N m ({force:.2e} and "
                               f"{moment:.2e} of the largest pickup load, limits "
                               f"{RECORDED_FORCE_LIMIT:g} and {RECORDED_MOMENT_LIMIT:g}): a "
                               f"pickup's load is missing or counted twice")


@dataclass
class DistilledCase:
    """One critical instant: its load case and the checks (module docstring). Energies in J;
    ``ffrf_vs_static`` and ``ffrf_vs_basis_static`` relative energy-norm differences;
    unbalances as fractions."""

    case: LoadCase
    time_s: float
    reasons: list[str]
    ffrf_energy_j: float
    static_energy_j: float            # condensed chassis, inertia relief
    basis_static_energy_j: float      # within the FFRF basis
    full_fe_energy_j: float           # full FE chassis, inertia relief
    ffrf_vs_static: float
    ffrf_vs_basis_static: float
    basis_truncation: float
    force_unbalance: float
    moment_unbalance: float
    largest_pickup_n: float
    tolerance: float = TOLERANCE

    @property
    def dynamic_significant(self) -> bool:
        """The dynamic part (FFRF against the static solve in its own basis) over the
        tolerance."""
        return bool(self.ffrf_vs_basis_static > self.tolerance)

    @property
    def truncation_significant(self) -> bool:
        return bool(self.basis_truncation > self.tolerance)

    def as_dict(self) -> dict:
        return {"case": self.case.name, "time_s": self.time_s, "reasons": self.reasons,
                "ffrf_energy_j": self.ffrf_energy_j, "static_energy_j": self.static_energy_j,
                "basis_static_energy_j": self.basis_static_energy_j,
                "full_fe_energy_j": self.full_fe_energy_j,
                "ffrf_vs_static": self.ffrf_vs_static,
                "ffrf_vs_basis_static": self.ffrf_vs_basis_static,
                "dynamic_significant": self.dynamic_significant,
                "basis_truncation": self.basis_truncation,
                "truncation_significant": self.truncation_significant,
                "force_unbalance": self.force_unbalance,
                "moment_unbalance": self.moment_unbalance,
                "largest_pickup_n": self.largest_pickup_n}


@dataclass
class Distilled:
    """A manoeuvre's distilled cases and the small histories a report needs: ``label`` names
    the run (manoeuvre and sweep values); ``summary`` the manoeuvre's summary
    (``ManoeuvreResult.summary``); ``histories`` time, strain energy and twist."""

    label: str
    manoeuvre: str
    cases: list[DistilledCase]
    summary: dict
    histories: dict = field(default_factory=dict)

    def check(self) -> dict:
        """The FFRF-vs-static check per instant, for summary.json."""
        worst = max((c.ffrf_vs_static for c in self.cases), default=float("nan"))
        return {"tolerance": TOLERANCE, "max_ffrf_vs_static": worst,
                "max_dynamic_part": max((c.ffrf_vs_basis_static for c in self.cases),
                                        default=float("nan")),
                "max_basis_truncation": max((c.basis_truncation for c in self.cases),
                                            default=float("nan")),
                "dynamic_significant": any(c.dynamic_significant for c in self.cases),
                "truncation_significant": any(c.truncation_significant for c in self.cases),
                "max_force_unbalance": max((c.force_unbalance for c in self.cases),
                                           default=float("nan")),
                "instants": [c.as_dict() for c in self.cases]}


# --- histories -----------------------------------------------------------------------------

def strain_energy(vm: VehicleMBD, q: np.ndarray) -> np.ndarray:
    """E = q^T K_r q / 2 (J) per row of ``q`` (time, mode), K_r = Psi^T K Psi."""
    Kr = reduced_stiffness(vm)
    return 0.5 * np.einsum("ti,ij,tj->t", q, Kr, q)


def reduced_stiffness(vm: VehicleMBD) -> np.ndarray:
    """K_r = Psi^T K3 Psi, the FFRF body's own (``ChassisReduction.reduced_stiffness``)."""
    return vm.reduction.reduced_stiffness()


def axle_twist(vm: VehicleMBD, ds) -> np.ndarray:
    """(time,) front minus rear bulkhead angle (rad, Eq. 4.1: left side down positive) from
    the bulkhead nodes' elastic displacements; zeros without four bulkhead nodes."""
    nodes = str(ds.attrs.get("bulkhead_nodes", "")).split()
    if len(nodes) != 4:
        return np.zeros(ds.sizes["time"])
    e = ds["node_e"].sel(node=nodes).values[..., 2]          # (time, 4) z
    cm = vm.reduction.condensed
    y = np.array([cm.xyz[cm.labels.index(n), 1] for n in nodes])
    front = np.arcsin(np.clip((e[:, 0] - e[:, 1]) / abs(y[0] - y[1]), -1, 1))
    rear = np.arcsin(np.clip((e[:, 2] - e[:, 3]) / abs(y[2] - y[3]), -1, 1))
    return front - rear


def critical_instants(vm: VehicleMBD, ds, extra_times=()) -> list[tuple[int, list[str]]]:
    """(index, reasons) of the critical instants after the settle (module docstring), in time
    order; ``extra_times`` (s) add the nearest samples (reason ``at t = ...``; the settled
    state at ``gravity_step_s`` is the static reference)."""
    t = ds["time"].values
    dynamic = np.flatnonzero(t > float(ds.attrs["gravity_step_s"]) + 1e-9)
    if not len(dynamic):
        return []
    found: dict[int, list[str]] = {}
    f = np.linalg.norm(ds["pickup_force"].values[dynamic], axis=2)      # (time, pickup)
    for k, p in enumerate(ds["pickup"].values):
        i = int(dynamic[np.argmax(f[:, k])])
        found.setdefault(i, []).append(f"peak |F| at {p}")
    energy = strain_energy(vm, ds["modal_q"].values[dynamic])
    found.setdefault(int(dynamic[np.argmax(energy)]), []).append("peak strain energy")
    twist = axle_twist(vm, ds)[dynamic]
    if np.any(twist):
        found.setdefault(int(dynamic[np.argmax(np.abs(twist))]), []).append("peak axle twist")
    after = np.flatnonzero(t >= float(ds.attrs["gravity_step_s"]) - 1e-9)   # with the settle
    for tt in extra_times:
        i = int(after[np.argmin(np.abs(t[after] - tt))])
        found.setdefault(i, []).append(f"at t = {tt:g} s")
    return sorted(found.items())


# --- the equivalent static case ------------------------------------------------------------

def load_case_at(vm: VehicleMBD, ds, i: int, name: str, reasons=()) -> LoadCase:
    """The equivalent static load case at sample ``i`` of the record ``ds`` (module
    docstring, item 2), in the chassis frame's axes."""
    return load_parts_at(vm, ds, i, name, reasons)[0]


def rigid_body_inertia(vm: VehicleMBD) -> np.ndarray:
    """(6, 6) the bare FE chassis's rigid-body inertia about its centre of mass in its own
    axes (``assembly/loads.rigid_inertia``): a (da, dalpha) gives the body load resultant
    -A (da, dalpha)."""
    model = vm.fe.bare_chassis.model
    return rigid_inertia(model, model.centre_of_mass())


def load_parts_at(vm: VehicleMBD, ds, i: int, name: str, reasons=(), inertia=None):
    """The load case and its parts as the multibody model applies them: a list of (node,
    six load components, on a rigid marker?) for the condensed check, where a node can carry
    a point force (a spherical joint) and a load on a rigid marker (an engine mount) at once,
    which the case's one load per node merges; ``inertia`` (:func:`rigid_body_inertia`,
    computed here when needed) turns a frame torque into its angular acceleration."""
    R = _rotation(ds, i)
    loads: dict[str, np.ndarray] = {}
    parts: list[tuple[str, np.ndarray, bool]] = []

    def add(node, value, marker=False):
        v = np.zeros(6)
        v[:len(value)] = value
        loads[node] = loads.get(node, np.zeros(6)) + v
        anchor = vm.layout.anchor(node) if node in vm.layout.owner else node
        if anchor != node:   # an off-frame pickup: on the condensed chassis, at its marker's
            arm = vm.layout.xyz[node] - vm.layout.xyz[anchor]     # node, with the lever
            v = np.concatenate([v[:3], v[3:] + np.cross(arm, v[:3])])
            marker = True
        parts.append((anchor, v, marker))
    moments = ds["pickup_moment"].values[i]
    rigid = set(str(ds.attrs.get("rigid_pickups", "")).split())
    for k, p in enumerate(ds["pickup"].values):
        f = R.T @ ds["pickup_force"].values[i, k]
        add(str(p), np.concatenate([f, R.T @ moments[k]]) if p in rigid else f, p in rigid)
    cm = vm.reduction.condensed
    for k, key in enumerate(ds["attachment"].values):
        occupant, place = str(key).split(":", 1)
        load = ds["occupant_load"].values[i, k]
        f, m = R.T @ load[:3], R.T @ load[3:]
        if place == "coupling":
            coupling = vm.occupants[occupant].occupant.coupling
            xyz = np.array([cm.xyz[cm.labels.index(n)] for n in coupling.nodes])
            w = coupling.weight_array()
            centre = (w / w.sum()) @ xyz
            nodal = distributing_coupling(xyz, w, centre).T @ np.concatenate([f, m])
            for n, fn in zip(coupling.nodes, nodal.reshape(-1, 3)):
                add(n, fn)
        else:
            add(place, np.concatenate([f, m]), True)
    drive = float(ds["drive_force"].values[i]) if "drive_force" in ds else 0.0
    a = R.T @ (ds["chassis_a"].values[i] - np.array([drive, 0.0, 0.0]) / vm.chassis_mass)
    alpha = R.T @ ds["chassis_alpha"].values[i]
    torque = (R.T @ ds["frame_torque"].values[i] if "frame_torque" in ds else np.zeros(3))
    if np.any(torque):         # carried by the body load: -A (da, dalpha) = (0, T)
        A = rigid_body_inertia(vm) if inertia is None else inertia
        x = np.linalg.solve(A, np.concatenate([np.zeros(3), torque]))
        a, alpha = a - x[:3], alpha - x[3:]
    g = R.T @ np.asarray(vm.options.gravity, dtype=float)
    t = float(ds["time"].values[i])
    source = {"kind": "manoeuvre", "manoeuvre": str(ds.attrs.get("manoeuvre", "")),
              "time_s": t, "critical": "; ".join(reasons), "axes": "chassis frame",
              "drive_force_n": drive,
              "frame_acceleration": [float(x) for x in R.T @ ds["chassis_a"].values[i]]}
    if np.any(torque):
        source["frame_torque_nm"] = [float(x) for x in torque]
        source["frame_angular_acceleration"] = [
            float(x) for x in R.T @ ds["chassis_alpha"].values[i]]
    six = rigid | {str(k).split(":", 1)[1] for k in ds["attachment"].values
                   if not str(k).endswith(":coupling")}
    case = LoadCase(name, {n: tuple(float(x) for x in (v if n in six else v[:3]))
                           for n, v in loads.items()},
                    tuple(float(x) for x in a),
                    tuple(float(x) for x in alpha),
                    tuple(float(x) for x in R.T @ ds["chassis_omega"].values[i]),
                    tuple(float(x) for x in g), source)
    return case, parts


def _rotation(ds, i: int) -> np.ndarray:
    """The chassis frame's rotation matrix (local to global) at sample ``i``."""
    return ds["chassis_rot"].values[i]


def distill(result: ManoeuvreResult, label: str | None = None, extra_times=(),
            tolerance: float = TOLERANCE) -> Distilled:
    """Critical instants, their load cases and checks (module docstring) of one manoeuvre."""
    vm = result.vehicle_mbd
    if vm is None or vm.chassis is None:
        raise ValueError("distillation needs the flexible chassis the manoeuvre ran on")
    ds = result.dataset
    label = label or result.record.manoeuvre.name
    bad = implausible_moments(vm, ds)      # no such load case: the mesh cannot carry them
    if bad:
        raise InputError(moment_message(bad))
    instants = critical_instants(vm, ds, extra_times)
    inertia = (rigid_body_inertia(vm) if "frame_torque" in ds
               and np.any(ds["frame_torque"].values) else None)
    both = [load_parts_at(vm, ds, i, f"{label} t={ds['time'].values[i]:.4f}s", reasons,
                          inertia) for i, reasons in instants]
    chassis = vm.fe.bare_chassis.model
    centre, M = chassis.centre_of_mass(), chassis.mass()
    pickups = set(str(p) for p in ds["pickup"].values)
    weight = vm.total_mass * float(np.linalg.norm(vm.options.gravity))
    cases, recorded = [], []
    for case, _ in both:
        case, before = balanced(chassis, case, centre, M)
        check_recorded_balance(case, before, pickups, weight)
        cases.append(case)
        recorded.append(before)
    solver = CondensedSolver(vm)
    full = chassis_loads.solve(vm.fe.bare_chassis, cases) if cases else None
    out = []
    for k, ((i, reasons), case) in enumerate(zip(instants, cases)):
        q = ds["modal_q"].values[i]
        u_ffrf = solver.psi @ q
        u_s = solver.static(case, both[k][1])
        u_b = solver.basis_static(case, both[k][1])
        largest_all = max(np.linalg.norm(v[:3]) for v in case.loads.values())
        largest = max(np.linalg.norm(v[:3]) for n, v in case.loads.items() if n in pickups)
        scale = largest_all / largest
        before = recorded[k]
        out.append(DistilledCase(
            case, float(ds["time"].values[i]), list(reasons),
            ffrf_energy_j=solver.energy(u_ffrf), static_energy_j=solver.energy(u_s),
            basis_static_energy_j=solver.energy(u_b),
            full_fe_energy_j=float(full.energy_j[k]),
            ffrf_vs_static=solver.relative(u_ffrf, u_s),
            ffrf_vs_basis_static=solver.relative(u_ffrf, u_b),
            basis_truncation=solver.relative(u_b, u_s),
            force_unbalance=float(before.force_share * scale),
            moment_unbalance=float(before.moment_share * scale),
            largest_pickup_n=float(largest), tolerance=tolerance))
        log.info("%s: FFRF vs static %.3f (dynamic %.3f, truncation %.3f), unbalance %.2e",
                 case.name, out[-1].ffrf_vs_static, out[-1].ffrf_vs_basis_static,
                 out[-1].basis_truncation, out[-1].force_unbalance)
    t = ds["time"].values
    keep = t > float(ds.attrs["gravity_step_s"]) - 1e-9
    histories = {"time_s": t[keep].tolist(),
                 "strain_energy_j": strain_energy(vm, ds["modal_q"].values[keep]).tolist(),
                 "axle_twist_rad": axle_twist(vm, ds)[keep].tolist()}
    return Distilled(label, result.record.manoeuvre.name, out, result.summary(), histories)
