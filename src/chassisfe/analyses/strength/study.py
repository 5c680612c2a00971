"""Strength of the chassis tubes under design load cases: stresses, buckling, reserve factors.

Each load case (``loadcases.yaml``, or the quasi-static and twist cases) is solved on the bare
chassis by inertia relief (``analyses/loads/chassis_loads.py``). For every tube element, at both
ends, the section forces (``fe/beam_forces.section_forces``) give the outer-fibre stresses at
``points`` angles round the tube, combined axial, bending, torsional and transverse shear
(``fe/beam_forces.tube_stresses``); the von Mises stress against the yield strength gives the
yield utilisation, with the *welded* yield at a member's ends (its welded joints; Formula SAE
Rules 2021 F.3.4.2 where the material carries those values) and the continuous yield inside.

Compression members: the most compressive axial force of a member against its buckling load
with the effective length K L (L the member's node-to-node length, K ``effective_length``,
1.0 by default: pinned ends, conservative for a welded space frame whose joints restrain
rotation): Euler P = pi^2 E I / (K L)^2 for slenderness K L / r above
lambda_c = pi sqrt(2 E / S_y), Johnson's parabola P = A S_y (1 - S_y (K L / r)^2 / (4 pi^2 E))
below it (Shigley's Mechanical Engineering Design, 10th ed., Sec. 4.12-4.13); r = sqrt(I / A).

Reserve factor RF = 1 / utilisation (an RF below 1 fails). Tubes only among the beams; a
rectangular or other section is listed as not checked. Per member and case the governing
station (the element end of the largest yield utilisation) is kept with its section forces,
stress components and allowable (``Station``), so that a row can be redone by hand.

A stiffness case (the Table 4.1 twist; analyses/strength/rows.case_type) is checked and
reported like the others, but the minimum, the critical cases and the failing members are
those of the strength cases (the design load cases) only.

Composite panels (``check_panels``): for every shell element of every panel and every case,
the centre membrane strains, curvatures and transverse shear resultants in the panel's
material axes (fe/shell_strains.py), the ply stresses at the bottom and top of every ply by
CLT, the first-ply-failure reserve factor by the chosen criterion (``max-stress``,
``tsai-wu``, ``hashin``; fe/failure.py), and for a sandwich the core shear (L and W against
the ribbon direction = the material axis), face wrinkling and intracell dimpling. A panel
element's reserve factor is the smallest of these; a panel's row per case is its worst
element. Also per element: the interlaminar shear at the ply interfaces from the
transverse shear resultants, against the plies' interlaminar strength where the material
gives one (fe/through_thickness.py; the library's AS4/3501-6 has none), and for a sandwich
the core's flatwise compression under the panel's own normal inertia (the only out-of-plane
load in the load cases; analyses/strength/panels.py). Optionally (``panel_buckling``) each
panel's buckling as a simply supported plate under its mean resultants, one reserve factor
per panel and case, shared by its elements (analyses/strength/panels.py).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...assembly.chassis import build_chassis
from ...errors import InputError
from ...fe.beam import BeamBlock
from ...fe.beam_forces import section_forces, tube_stresses
from ...fe.failure import CRITERIA, PLY_MODES, LaminateCheck, check_laminate
from ...fe.mesh import MeshOptions
from ...fe.shell import ShellBlock
from ...fe.shell_strains import shell_strains
from ...model.layup import lookup_material
from ...model.loadcases import LoadCase
from ...model.vehicle import Vehicle
from ..loads import chassis_loads
from .panels import Plate, inertia_normal_stress, panel_buckling
from .rows import case_type, panel_rows, tube_rows


@dataclass
class TubeResult:
    """Per member (one row per load case in the arrays): the yield utilisation (max von Mises
    over the allowable), where it occurs (``station``), the buckling utilisation (0 if in
    tension) and its inputs."""

    name: str
    group: str
    section: str
    material: str
    length_m: float
    yield_utilisation: np.ndarray       # (n_cases,)
    max_von_mises_pa: np.ndarray        # (n_cases,)
    at_weld: np.ndarray                 # (n_cases,) bool: the maximum is at a member end
    compression_n: np.ndarray           # (n_cases,) most compressive axial force (<= 0)
    buckling_load_n: float
    buckling_utilisation: np.ndarray    # (n_cases,)
    station: Station | None = None      # the yield check's governing station per case
    buckling_length_m: float = float("nan")   # K L
    E: float = float("nan")                   # Pa, the buckling check's modulus
    yield_strength: float = float("nan")      # Pa, the (non-welded) yield of Johnson's curve

    def utilisation(self) -> np.ndarray:
        return np.maximum(self.yield_utilisation, self.buckling_utilisation)


@dataclass
class Station:
    """Per case (arrays (n_cases, ...)) the station of a member whose von Mises over its
    allowable is the largest (an element end), and the governing point round its section.

    Axes: the member's local e1 runs from its first node to its second, e2 is
    fe/beam.local_frames's reference axis made normal to e1, e3 = e1 x e2 (``axes``: the rows
    e1, e2, e3, global; every element of a member has the same).
    ``forces``: N, V2, V3, T, M2, M3 (N, N m) on the cut face whose outward normal is +e1,
    i.e. what the part of the member towards its second node exerts on the part towards its
    first (fe/beam_forces.py): N > 0 tension, M2 = int z sigma dA, M3 = -int y sigma dA.
    The point: y = r_o cos(theta) along e2, z = r_o sin(theta) along e3 (theta from e2
    towards e3, rad). ``stresses`` (Pa) there: N / A, the bending M2 z / I22 - M3 y / I33,
    the torsion T r_o / J and the transverse shear (V3 cos theta - V2 sin theta) /
    (pi r_m t), the shears tangential and positive about e1, so that von Mises is
    sqrt((axial + bending)^2 + 3 (torsion + shear)^2) (``von_mises_pa``). The allowable used
    (Pa) and which (strength_rows.ALLOWABLES: 0 yield, 1 welded yield, 2 yield at a weld of a
    material without a welded value), its source, the tube's outer diameter and wall (m)."""

    distance_m: np.ndarray              # (nc,) from the member's first node
    forces: np.ndarray                  # (nc, 6)
    theta: np.ndarray                   # (nc,)
    stresses: np.ndarray                # (nc, 4) axial, bending, torsion, transverse shear
    allowable_pa: np.ndarray            # (nc,)
    allowable: np.ndarray               # (nc,) index into strength_rows.ALLOWABLES
    allowable_source: str
    outer_diameter: float
    wall: float
    axes: np.ndarray = field(default_factory=lambda: np.full((3, 3), np.nan))  # e1, e2, e3

    def von_mises_pa(self) -> np.ndarray:
        """(nc,) von Mises at the governing point from ``stresses``."""
        a, b, t, v = self.stresses.T
        return np.sqrt((a + b) ** 2 + 3 * (t + v) ** 2)

    def point_direction(self) -> np.ndarray:
        """(nc, 3) the unit vector from the tube's axis to the governing point, global."""
        return (np.cos(self.theta)[:, None] * self.axes[1]
                + np.sin(self.theta)[:, None] * self.axes[2])


SANDWICH_MODES = ("core shear", "face wrinkling", "intracell dimpling")
PANEL_MODES = SANDWICH_MODES + ("interlaminar shear", "core flatwise compression",
                                "panel buckling")


@dataclass
class PanelResult:
    """One panel: its shell block, layup and, per element and case (ne, nc), the checks of
    fe/failure.check_laminate; ``reserve_factor`` the smallest of them and ``mode`` which;
    ``plate`` the panel as a buckling plate (None when buckling is not checked)."""

    name: str
    layup: str
    criterion: str
    block: ShellBlock
    check: LaminateCheck
    plate: Plate | None = None

    def _factors(self) -> list[np.ndarray]:
        c = self.check
        shape = c.ply_rf.shape
        inf = np.full(shape, np.inf)
        buckling = inf if self.plate is None else \
            np.broadcast_to(self.plate.reserve_factor[None, :], shape)
        return [c.ply_rf, c.core_shear_rf, c.wrinkling_rf, c.dimpling_rf,
                inf if c.interlaminar_rf is None else c.interlaminar_rf,
                inf if c.flatwise_rf is None else c.flatwise_rf, buckling]

    def reserve_factor(self) -> np.ndarray:
        return np.minimum.reduce(self._factors())

    def mode(self, e: int, j: int) -> str:
        c = self.check
        k = int(np.argmin([f[e, j] for f in self._factors()]))
        if k:
            return PANEL_MODES[k - 1]
        return f"ply {self.ply_label(e, j)}: {PLY_MODES[c.ply_mode[e, j]]}"

    def ply_label(self, e: int, j: int) -> str:
        k = int(self.check.ply[e, j])
        angle = self.block.laminate.angles[k]
        where = ("bottom", "top")[int(self.check.position[e, j])]
        return f"{k + 1} ({angle:g} deg, {where})"

    def utilisation(self, cases=None) -> np.ndarray:
        """(ne,) the largest utilisation 1 / RF of each element over the cases (``cases``, a
        boolean mask or indices, over those)."""
        rf = self.reserve_factor()
        if cases is not None:
            rf = rf[:, cases]
        with np.errstate(divide="ignore"):
            return (1.0 / rf).max(axis=1)


@dataclass
class StrengthResult:
    vehicle: str
    variant: str
    cases: list[LoadCase]
    tubes: list[TubeResult]
    not_checked: list[str]
    response: chassis_loads.ChassisLoadResponse
    panels: list[PanelResult] = field(default_factory=list)
    criterion: str = "tsai-wu"
    materials: dict | None = None        # the vehicle's, for the panel rows' ply strengths

    def rows(self, stiffness: bool = True) -> list[dict]:
        """One row per member and load case (a panel's row: its worst element), the lowest
        reserve factor first (analyses/strength/rows.py); ``stiffness`` False leaves out the
        stiffness cases' rows."""
        out = [r for t in self.tubes for r in tube_rows(t, self.cases)]
        out += [r for p in self.panels for r in panel_rows(p, self.cases, self.materials)]
        if not stiffness:
            out = [r for r in out if r["case_type"] == "strength"]
        return sorted(out, key=lambda r: r["reserve_factor"])

    def case_types(self) -> list[str]:
        """Per case ``strength`` or ``stiffness`` (strength_rows.case_type)."""
        return [case_type(c) for c in self.cases]

    def strength_cases(self) -> np.ndarray:
        """(n_cases,) bool: the strength cases (not the stiffness ones)."""
        return np.array([t == "strength" for t in self.case_types()], bool)

    def critical(self) -> dict[str, dict]:
        """Per member its critical strength case (the lowest reserve factor; over every
        case when there are only stiffness cases)."""
        out: dict[str, dict] = {}
        for r in self.rows(stiffness=not self.strength_cases().any()):
            out.setdefault(r["member"], r)
        return out

    def minimum(self, kind: str | None = None, stiffness: bool = False) -> dict:
        """The row of the lowest reserve factor (of ``kind``, tube or panel) over the strength
        cases, or (``stiffness``) over every case; {} if none."""
        rows = [r for r in self.rows(stiffness) if kind is None or r["kind"] == kind]
        return rows[0] if rows else {}


def buckling_load(E: float, yield_strength: float, area: float, inertia: float,
                  effective_length: float) -> float:
    """Euler or Johnson (module docstring) critical load (N) of a pin-ended column."""
    r = np.sqrt(inertia / area)
    slender = effective_length / r
    if slender >= np.pi * np.sqrt(2 * E / yield_strength):
        return float(np.pi ** 2 * E * inertia / effective_length ** 2)
    return float(area * yield_strength * (1 - yield_strength * slender ** 2
                                          / (4 * np.pi ** 2 * E)))


def _frame_block(model) -> BeamBlock:
    blocks = [b for b in model.blocks if isinstance(b, BeamBlock) and hasattr(b, "members")]
    if not blocks:
        raise InputError("the chassis has no tubes to check", field="frame")
    return blocks[0]


def check_tubes(vehicle: Vehicle, response: chassis_loads.ChassisLoadResponse,
                effective_length: float = 1.0, points: int = 36):
    """The module docstring's checks for every tube member under every case of ``response``."""
    model = response.chassis.model
    block = _frame_block(model)
    frame = vehicle.frame
    named = np.zeros(model.n_nodes, bool)
    named[[model.node(n) for n in frame.names]] = True
    forces = np.stack([section_forces(block, response.u[:, j])
                       for j in range(response.u.shape[1])], axis=-1)  # (ne, 2, 6, nc)
    ends = block.nodes[:, [0, -1]]
    tubes, skipped = [], []
    for m, member in enumerate(block.members):
        section = frame.sections[member.section]
        name = f"{member.a}-{member.b}"
        if section.shape != "tube":
            skipped.append(f"{name} ({section.shape})")
            continue
        mat = frame.materials[member.material or frame.default_material]
        if mat.yield_strength is None:
            raise InputError(f"material {mat.name!r} has no yield strength: give it in "
                             f"vehicle.yaml, allowables: {{{mat.name}: {{yield_mpa: ..., "
                             "welded_yield_mpa: ...}} (docs/vehicle-format.md)", field="materials")
        elements = np.flatnonzero(block.member_of == m)
        f = np.moveaxis(forces[elements], -1, 0)                       # (nc, ne_m, 2, 6)
        od, wall = section.dims
        _, _, vm = tube_stresses(f, od, wall, section.area, section.i22, section.i33,
                                 section.j, points)
        peak = vm.max(axis=-1)                                         # (nc, ne_m, 2)
        weld = named[ends[elements]]                                   # (ne_m, 2)
        allow = np.where(weld, mat.welded_yield or mat.yield_strength, mat.yield_strength)
        util = peak / allow[None]
        flat = util.reshape(len(util), -1)
        k = flat.argmax(axis=1)
        length = float(np.linalg.norm(frame.position(member.b) - frame.position(member.a)))
        pcr = buckling_load(mat.E, mat.yield_strength, section.area,
                            min(section.i22, section.i33), effective_length * length)
        compression = np.minimum(f[..., 0].min(axis=(1, 2)), 0.0)
        station = _station(f, vm, k, model.xyz[ends[elements]] - frame.position(member.a),
                           weld, allow, mat, section, points, block.rotation[elements[0]])
        tubes.append(TubeResult(name, member.group, member.section, mat.name, length,
                                flat.max(axis=1), peak.reshape(len(util), -1).max(axis=1),
                                weld.ravel()[k], compression, pcr, np.abs(compression) / pcr,
                                station, effective_length * length, float(mat.E),
                                float(mat.yield_strength)))
    return tubes, skipped


def _station(f, vm, k, offsets, weld, allow, mat, section, points, axes) -> Station:
    """The Station of ``check_tubes``'s member: ``f`` (nc, ne_m, 2, 6) its section forces,
    ``vm`` (nc, ne_m, 2, points) the von Mises stresses, ``k`` (nc,) the governing
    (element, end) flattened, ``offsets`` (ne_m, 2, 3) the ends from the member's first
    node, ``weld`` and ``allow`` (ne_m, 2), ``axes`` (3, 3) the member's e1, e2, e3 (every
    element of a member has the same: fe/mesh.add_members)."""
    nc = len(k)
    cases = np.arange(nc)
    forces = f.reshape(nc, -1, 6)[cases, k]                            # (nc, 6)
    point = vm.reshape(nc, -1, vm.shape[-1])[cases, k].argmax(axis=1)
    theta = 2 * np.pi * point / points                      # tube_stresses's angles
    od, wall = section.dims
    ro, rm = od / 2, od / 2 - wall / 2
    N, V2, V3, T, M2, M3 = forces.T
    stresses = np.stack([N / section.area,
                         M2 * ro * np.sin(theta) / section.i22
                         - M3 * ro * np.cos(theta) / section.i33,
                         T * ro / section.j,
                         (V3 * np.cos(theta) - V2 * np.sin(theta)) / (np.pi * rm * wall)], axis=1)
    at_weld = weld.ravel()[k]
    which = np.where(at_weld, 1 if mat.welded_yield else 2, 0)
    source = mat.allowables_source or mat.source or f"material {mat.name}"
    return Station(np.linalg.norm(offsets.reshape(-1, 3)[k], axis=1), forces, theta, stresses,
                   allow.ravel()[k], which, source, float(od), float(wall),
                   np.array(axes, float))


def check_panels(vehicle: Vehicle, response: chassis_loads.ChassisLoadResponse,
                 criterion: str = "tsai-wu", buckling: bool = False
                 ) -> tuple[list[PanelResult], list[str]]:
    """The module docstring's panel checks for every panel under every case of ``response``
    (``buckling``: the panels' plate buckling too); also what could not be checked."""
    model = response.chassis.model
    materials = dict(vehicle.frame.materials)
    centre = model.centre_of_mass()
    out, skipped, no_ils = [], [], set()
    for spec in vehicle.panels:
        block = next(b for b in model.blocks if getattr(b, "name", "") == f"panels.{spec.name}")
        strains = shell_strains(block, response.u)
        lam = block.laminate
        plies = {p.material_name for p in lam.layup.plies}
        sigma_z = inertia_normal_stress(block, response.cases, centre, response.acceleration)
        check = check_laminate(lam, strains.eps0, strains.kappa, strains.Q, criterion,
                               materials, sigma_z=sigma_z)
        plate = panel_buckling(vehicle, spec, block, strains.N) if buckling else None
        out.append(PanelResult(spec.name, lam.layup.text, criterion, block, check, plate))
        if not np.isfinite(check.ply_rf).any():
            skipped.append(f"panel {spec.name} plies ({', '.join(sorted(plies))}: no strengths)")
        if check.interlaminar_rf is None:       # check_laminate always gives it
            raise ValueError(f"panel {spec.name}: the laminate check has no interlaminar "
                             "reserve factors")
        if not np.isfinite(check.interlaminar_rf).any():
            no_ils |= {n for n in plies
                       if not getattr(lookup_material(n, materials), "is_core", False)}
    if no_ils:
        skipped.append(f"panel ply interlaminar shear ({', '.join(sorted(no_ils))}: no "
                       "interlaminar strength; the stress is in interlaminar_mpa)")
    if out:
        skipped.append("panel core flatwise compression under local loads (none in the model; "
                       "checked under the panels' own inertia)")
        if not buckling:
            skipped.append("panel buckling (off: --panel-buckling)")
    return out, skipped


def run(vehicle: Vehicle, cases: list[LoadCase], mesh: MeshOptions = MeshOptions(),
        effective_length: float = 1.0, points: int = 36,
        criterion: str = "tsai-wu", panel_buckling: bool = False) -> StrengthResult:
    """Solve ``cases`` on the vehicle's chassis and check its tubes and panels (module
    docstring); ``criterion`` the ply failure criterion (fe/failure.CRITERIA);
    ``panel_buckling`` adds the panels' plate buckling."""
    if not cases:
        raise InputError("no load cases to check", field="loads")
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r} (one of {', '.join(CRITERIA)})",
                         field="criterion")
    if not (np.isfinite(effective_length) and effective_length > 0):
        raise InputError(f"must be > 0, got {effective_length!r}", field="effective_length")
    chassis = build_chassis(vehicle, mesh)
    response = chassis_loads.solve(chassis, cases)
    tubes, skipped = check_tubes(vehicle, response, effective_length, points)
    panels, panel_skipped = check_panels(vehicle, response, criterion, panel_buckling)
    return StrengthResult(vehicle.name, vehicle.variant, list(cases), tubes,
                          skipped + panel_skipped, response, panels, criterion,
                          dict(vehicle.frame.materials))
