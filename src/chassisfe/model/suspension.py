"""Suspension as pure data: axles, rack, member sections and corners with hardpoints (3.4).

Hardpoints carry the thesis's names (Nomenclature, 3.4, 3.5): the arm pickups are prefixed by
the axle (``FUCAF`` front, ``RUCAF`` rear), the other points are shared (``UBJ``, ``LBJ``,
``PULLROD_UPRIGHT`` ...). Coordinates are metres, SAE axes (x forward, y right, z down).
:func:`corner_parts` and :func:`rack_parts` list the element-level model of 3.5.1: the nodes,
members, rigid bodies and connectors of each corner, for the FE and multibody builders.

The layout of each axle (``model/layouts.py``: the rod on the upright or a wishbone, a rocker
by its axis, a direct-acting spring, an anti-roll bar, a heave spring) says which roles a
corner needs; ``model/suspension_parts.py`` builds the element-level parts from them.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError
from .connectors import ConnectorBehaviour
from .layouts import AntiRollBar, CornerLayout, HeaveSpring
from .sections import BeamSection

AXLE_PREFIX = {"front": "F", "rear": "R"}
ARM_ROLES = ("UCAF", "UCAA", "LCAF", "LCAA")
# role -> (description, where it lives): "chassis" must be a chassis node when loaded from a
# file, "point" is a coordinate, "either" may be both (the toe rod's inner end, 3.5.1). The
# rocker's pivot is a chassis pickup when no ROCKER_MOUNT node gives the axis
# (CornerLayout.chassis_roles).
HARDPOINTS = {
    "UCAF": ("upper control arm, fore inboard", "chassis"),
    "UCAA": ("upper control arm, aft inboard", "chassis"),
    "LCAF": ("lower control arm, fore inboard", "chassis"),
    "LCAA": ("lower control arm, aft inboard", "chassis"),
    "UBJ": ("upper ball joint", "point"),
    "LBJ": ("lower ball joint", "point"),
    "PULLROD_UPRIGHT": ("push/pull rod, outboard end (on the upright or a wishbone)", "point"),
    "PULLROD_ROCKER": ("push/pull rod, inboard end on the rocker", "point"),
    "ROCKER_PIVOT": ("rocker (bell-crank) pivot", "point"),
    "ROCKER_MOUNT": ("chassis node on the rocker's pivot axis", "chassis"),
    "ROCKER_AXIS": ("a second point on the rocker's pivot axis", "point"),
    "SPRING_ROCKER": ("spring/damper moving end (on the rocker, or a wishbone)", "point"),
    "SPRING_CHASSIS": ("spring/damper end on the chassis", "chassis"),
    "TIE_ROD_UPRIGHT": ("tie/toe rod, outboard end", "point"),
    "TIE_ROD_INNER": ("tie rod end on the rack / toe rod inner end", "either"),
    "WHEEL_CENTRE": ("wheel centre", "point"),
    "GROUND": ("ground node (contact patch)", "point"),
    "ARB_PIVOT": ("anti-roll bar bearing (U-bar) or shaft pivot (T-bar) on the chassis",
                  "chassis"),
    "ARB_JUNCTION": ("T-bar: where the shaft meets the lever", "point"),
    "ARB_ARM": ("anti-roll bar blade arm (U) or lever (T) end: the drop link's top", "point"),
    "ARB_LINK": ("drop link end on the rocker or wishbone", "point"),
    "HEAVE_SPRING": ("third (heave) spring end on this side", "point"),
}
OPTIONAL = ("GROUND",)
# Pairs that span a rigid link or an axis: coincident ends make it degenerate.
LINKS = (("UCAF", "UBJ"), ("UCAA", "UBJ"), ("LCAF", "LBJ"), ("LCAA", "LBJ"), ("UCAF", "UCAA"),
         ("LCAF", "LCAA"), ("UBJ", "LBJ"), ("PULLROD_UPRIGHT", "PULLROD_ROCKER"),
         ("ROCKER_PIVOT", "ROCKER_MOUNT"), ("ROCKER_PIVOT", "ROCKER_AXIS"),
         ("SPRING_ROCKER", "SPRING_CHASSIS"), ("TIE_ROD_UPRIGHT", "TIE_ROD_INNER"),
         ("ARB_ARM", "ARB_LINK"), ("ARB_PIVOT", "ARB_ARM"), ("ARB_PIVOT", "ARB_JUNCTION"))

SPIN_GYRATION = 0.7     # a wheel and tyre's spin radius of gyration / tyre radius


@dataclass(frozen=True)
class Attachment:
    """How an inboard pickup that is not a frame node holds on to the frame (docs/hardpoints.md):
    ``tube``: tied to member ``a``-``b`` at ``xi`` (0 at a, 1 at b) by the beam's own
    interpolation, with the rigid offset ``distance`` (m) from the tube's axis to the pickup;
    ``bracket``: a rigid bracket from frame node ``node``."""

    kind: str                      # "tube" or "bracket"
    node: str = ""                 # bracket: the frame node
    a: str = ""                    # tube: the member's end nodes
    b: str = ""
    xi: float = 0.0
    distance: float = 0.0

    @property
    def anchor(self) -> str:
        """The frame node the pickup holds on to: the bracket's node, or the nearer end of its
        tube (where the multibody chassis anchors it, mbd/offframe.py)."""
        if self.kind == "bracket":
            return self.node
        return self.a if self.xi <= 0.5 else self.b

    def describe(self) -> str:
        if self.kind == "bracket":
            return f"rigid bracket to node {self.node} ({self.distance * 1e3:.1f} mm)"
        return (f"tied to tube {self.a}-{self.b} at xi = {self.xi:.3f}, "
                f"{self.distance * 1e3:.1f} mm off its axis")


def hardpoint_name(axle: str, role: str) -> str:
    """Thesis name of a role on an axle: ``("front", "UCAF") -> "FUCAF"``, others unchanged."""
    return AXLE_PREFIX[axle] + role if role in ARM_ROLES else role


def _field(corner: str, point: str | None = None) -> str:
    return f"corners.{corner}" + (f".hardpoints.{point}" if point else "")


@dataclass(frozen=True)
class Corner:
    """One wheel's hardpoints (m). ``chassis_nodes`` maps a hardpoint to the chassis node it was
    given as (inboard points); ``camber`` and ``toe`` (rad, toe-in positive, SAE camber: top
    of the wheel outboard positive) fix the wheel's spin axis at the design position."""

    name: str
    axle: str
    hardpoints: Mapping[str, np.ndarray]
    chassis_nodes: Mapping[str, str] = field(default_factory=dict)
    camber: float = 0.0
    toe: float = 0.0
    attachments: Mapping[str, Attachment] = field(default_factory=dict)
    """Inboard pickups off the frame's nodes (thesis name -> :class:`Attachment`); their
    chassis node is ``<corner>.CHASSIS.<name>``, added to the chassis model and tied."""
    layout: CornerLayout = CornerLayout()
    """The axle's layout (model/layouts.py): which roles the corner needs."""

    def __post_init__(self):
        if self.axle not in AXLE_PREFIX:
            raise InputError(f"corner {self.name}: axle must be front or rear, got {self.axle!r}",
                             field=f"{_field(self.name)}.axle")
        expected = {hardpoint_name(self.axle, r): r for r in HARDPOINTS}
        given = {expected[k] for k in self.hardpoints if k in expected}
        allowed = self.layout.allowed(given)
        points = {}
        for key, xyz in self.hardpoints.items():
            if key not in expected:
                hint = (f" ({self.axle} corners use {AXLE_PREFIX[self.axle]}{key[1:]})"
                        if key[1:] in ARM_ROLES else "")
                raise InputError(f"corner {self.name}: unknown hardpoint {key}{hint}",
                                 field=_field(self.name, key))
            if expected[key] not in allowed:
                raise InputError(f"corner {self.name}: {key} has no place in this layout: "
                                 f"{self.layout.unused(expected[key])}",
                                 field=_field(self.name, key))
            v = np.array(xyz, dtype=float).reshape(-1)
            if v.shape != (3,) or not np.all(np.isfinite(v)):
                raise InputError(f"corner {self.name}: {key} must be three finite coordinates",
                                 field=_field(self.name, key))
            v.setflags(write=False)
            points[key] = v
        for role in self.layout.required(given):
            key = hardpoint_name(self.axle, role)
            if key not in points:
                raise InputError(f"corner {self.name} lacks hardpoint {key} "
                                 f"({HARDPOINTS[role][0]})", field=_field(self.name, key))
        if sum(r in given for r in ("ROCKER_MOUNT", "ROCKER_AXIS")) + (
                self.layout.rocker_axis is not None) > 1:
            raise InputError(f"corner {self.name}: give the rocker's axis once: ROCKER_MOUNT, "
                             "ROCKER_AXIS or layout.rocker_axis", field=_field(self.name))
        object.__setattr__(self, "hardpoints", MappingProxyType(points))
        object.__setattr__(self, "chassis_nodes", MappingProxyType(dict(self.chassis_nodes)))
        object.__setattr__(self, "attachments", MappingProxyType(dict(self.attachments)))
        for a, b in LINKS:
            if a not in given or b not in given:
                continue
            if np.linalg.norm(self.point(a) - self.point(b)) < 1e-6:
                na, nb = self.thesis_name(a), self.thesis_name(b)
                raise InputError(f"corner {self.name}: {na} and {nb} coincide",
                                 field=_field(self.name, nb))
        if abs(self.point("WHEEL_CENTRE")[1]) < 1e-6:
            raise InputError(f"corner {self.name}: WHEEL_CENTRE lies on the centreline (y = 0), "
                             "left or right?", field=_field(self.name, "WHEEL_CENTRE"))
        if not self.point("LBJ")[2] > self.point("UBJ")[2]:
            raise InputError(f"corner {self.name}: LBJ must lie below UBJ (z down)",
                             field=_field(self.name, "LBJ"))

    def thesis_name(self, role: str) -> str:
        return hardpoint_name(self.axle, role)

    def point(self, role: str) -> np.ndarray:
        """Coordinates (m) of a role (``"UCAF"``) or thesis name (``"FUCAF"``)."""
        return self.hardpoints[hardpoint_name(self.axle, role) if role in ARM_ROLES else role]

    def has(self, role: str) -> bool:
        return hardpoint_name(self.axle, role) in self.hardpoints

    def rocker_axis(self) -> np.ndarray:
        """Unit pivot axis of the rocker: ROCKER_PIVOT -> ROCKER_MOUNT (the thesis) or ->
        ROCKER_AXIS, or the layout's direction (mirrored y -> -y on a right corner)."""
        for role in ("ROCKER_MOUNT", "ROCKER_AXIS"):
            if self.has(role):
                axis = self.point(role) - self.point("ROCKER_PIVOT")
                return axis / np.linalg.norm(axis)
        axis = np.array(self.layout.rocker_axis, float) * np.array([1.0, -self.side, 1.0])
        return axis / np.linalg.norm(axis)

    def chassis_node(self, role: str) -> str:
        """The chassis node a hardpoint was given as (or a synthetic name ``LF.CHASSIS.X``)."""
        name = self.thesis_name(role)
        return self.chassis_nodes.get(name, f"{self.name}.CHASSIS.{name}")

    @property
    def side(self) -> int:
        """+1 for a right corner (y > 0), -1 for a left one."""
        return 1 if self.point("WHEEL_CENTRE")[1] > 0 else -1

    @property
    def steered(self) -> bool:
        """A front corner whose tie rod ends on the rack (a coordinate, not a chassis node)."""
        return (self.axle == "front" and "TIE_ROD_INNER" not in self.chassis_nodes
                and "TIE_ROD_INNER" not in self.attachments)

    def attachment(self, role: str) -> str:
        """How a chassis-side pickup is held: ``frame node N``, ``tied to tube ...``,
        ``rigid bracket to node N``, or ``""`` for a point of the suspension itself."""
        name = self.thesis_name(role)
        if name in self.chassis_nodes:
            return f"frame node {self.chassis_nodes[name]}"
        if name in self.attachments:
            return self.attachments[name].describe()
        return ""

    def off_frame_points(self) -> dict[str, tuple[np.ndarray, Attachment]]:
        """The synthetic chassis nodes of pickups off the frame's nodes: name -> (xyz, how)."""
        return {f"{self.name}.CHASSIS.{key}": (self.hardpoints[key], att)
                for key, att in self.attachments.items()}

    def spin_axis(self) -> np.ndarray:
        """Outboard unit spin axis at the design position from camber and toe:
        s = (cos g sin t, side cos g cos t, sin g), so camber = asin(s_z),
        toe-in = atan2(s_x, side s_y)."""
        g, t = self.camber, self.toe
        return np.array([np.cos(g) * np.sin(t), self.side * np.cos(g) * np.cos(t), np.sin(g)])

    def contact_point(self, tyre_radius: float) -> np.ndarray:
        """Where the tyre meets the road: GROUND if given, else the wheel centre's ground
        point (WHEEL_CENTRE + tyre radius down, SAE z). Unlike :meth:`ground_point` (the
        thesis's tyre connector, on the kingpin axis), it keeps the scrub radius and the
        mechanical trail; camber's shift of the patch (r sin(camber), 4 mm at 1 deg) is left
        out."""
        if "GROUND" in self.hardpoints:
            return self.hardpoints["GROUND"]
        return self.point("WHEEL_CENTRE") + np.array([0.0, 0.0, tyre_radius])

    def ground_point(self, tyre_radius: float) -> np.ndarray:
        """GROUND if given, else the kingpin axis (UBJ->LBJ) projected through the ground plane
        z = WHEEL_CENTRE z + tyre radius (3.4.6)."""
        if "GROUND" in self.hardpoints:
            return self.hardpoints["GROUND"]
        ubj, lbj = self.point("UBJ"), self.point("LBJ")
        zg = self.point("WHEEL_CENTRE")[2] + tyre_radius
        return lbj + (zg - lbj[2]) / (lbj[2] - ubj[2]) * (lbj - ubj)


@dataclass(frozen=True)
class Tyre:
    """Vertical tyre as a connector along the kingpin axis (3.4.6): N/m, N s/m, m."""

    stiffness: float
    damping: float
    radius: float


@dataclass(frozen=True)
class Axle:
    """Spring/damper (Table 3.2), tyre, and masses (kg) of one axle.

    ``spring`` holds stiffness, damping and the stops as travel about the initial length; if
    ``spring_stop_lengths`` (absolute lengths, m, as Abaqus wants them) is given it overrides
    the travel per corner, see :meth:`spring_behaviour`.
    """

    name: str
    spring: ConnectorBehaviour
    tyre: Tyre
    upright_mass: float = 0.0
    wheel_mass: float = 0.0
    spring_stop_lengths: tuple[float, float] | None = None
    layout: CornerLayout = CornerLayout()
    anti_roll_bar: AntiRollBar | None = None
    heave_spring: HeaveSpring | None = None

    def spin_inertia(self, gyration: float = SPIN_GYRATION) -> float:
        """The wheel and tyre's inertia about their spin axis, m (k r)^2 (kg m^2), with the
        radius of gyration k r (``gyration`` = k: most of a tyre's mass is in its tread and
        belts)."""
        return self.wheel_mass * (gyration * self.tyre.radius) ** 2

    def spring_behaviour(self, initial_length: float) -> ConnectorBehaviour:
        """The spring's AXIAL behaviour for a corner whose spring is ``initial_length`` long."""
        if self.spring_stop_lengths is None:
            return self.spring
        lo, hi = self.spring_stop_lengths
        return ConnectorBehaviour.from_stop_values(self.spring.stiffness, self.spring.damping,
                                                   initial_length, lo, hi)


@dataclass(frozen=True)
class Rack:
    """Steering rack on TRANSLATOR connectors along global y (3.4.4, Table 3.4)."""

    stiffness: float
    travel: float
    mounts: tuple[str, ...]
    mount_xyz: np.ndarray


@dataclass(frozen=True)
class MemberSections:
    """Section keys of the suspension members (3.4.1) and the bell crank's solid rectangle
    (3.4.2) with its material name and equivalent mass."""

    control_arm: str
    pull_rod: str
    tie_rod: str
    rack: str
    bell_crank: BeamSection
    bell_crank_material: str = "aluminium"
    bell_crank_mass: float = 0.0


@dataclass(frozen=True)
class Suspension:
    """All corners with their axles, the rack and the member sections."""

    axles: Mapping[str, Axle]
    corners: tuple[Corner, ...]
    rack: Rack | None = None
    members: MemberSections | None = None

    def __post_init__(self):
        object.__setattr__(self, "axles", MappingProxyType(dict(self.axles)))
        names = [c.name for c in self.corners]
        for c in self.corners:
            if names.count(c.name) > 1:
                raise InputError(f"corner {c.name} given twice", field=_field(c.name))
            if c.axle not in self.axles:
                raise InputError(f"corner {c.name}: axle {c.axle} is not defined under axles",
                                 field=f"{_field(c.name)}.axle")
            if c.steered and self.rack is None:
                raise InputError(f"corner {c.name}: its tie rod ends on the rack "
                                 "(TIE_ROD_INNER is a coordinate) but no rack is defined",
                                 field=_field(c.name, "TIE_ROD_INNER"))
            if c.layout != self.axles[c.axle].layout:
                raise InputError(f"corner {c.name}: its layout differs from axle {c.axle}'s",
                                 field=_field(c.name))
            self._check_spring(c)
        for name, axle in self.axles.items():
            if axle.anti_roll_bar or axle.heave_spring:
                self.pair(name)

    def pair(self, axle: str) -> tuple[Corner, Corner]:
        """The (left, right) corners of an axle; an anti-roll bar or heave spring needs both."""
        sides = {c.side: c for c in self.axle_corners(axle)}
        if set(sides) != {-1, 1} or len(self.axle_corners(axle)) != 2:
            raise InputError(f"axle {axle}: its anti-roll bar or heave spring needs one left "
                             "and one right corner", field=f"axles.{axle}")
        return sides[-1], sides[1]

    def _check_spring(self, c: Corner) -> None:
        """The spring's stops must contain its initial length (3.4.3)."""
        length = self.spring_length(c)
        axle = self.axles[c.axle]
        if axle.spring_stop_lengths is not None:
            lo, hi = axle.spring_stop_lengths
            if not lo <= length <= hi:
                raise InputError(f"corner {c.name}: spring is {length * 1e3:.2f} mm long "
                                 f"(SPRING_ROCKER to SPRING_CHASSIS), outside its stops "
                                 f"{lo * 1e3:.2f}..{hi * 1e3:.2f} mm",
                                 field=_field(c.name, "SPRING_ROCKER"))

    @staticmethod
    def spring_length(c: Corner) -> float:
        return float(np.linalg.norm(c.point("SPRING_ROCKER") - c.point("SPRING_CHASSIS")))

    def corner(self, name: str) -> Corner:
        for c in self.corners:
            if c.name == name:
                return c
        raise InputError(f"no corner {name} (corners: {', '.join(c.name for c in self.corners)})",
                         field="corners")

    def axle_corners(self, axle: str) -> tuple[Corner, ...]:
        return tuple(c for c in self.corners if c.axle == axle)

    def wheelbase(self) -> float:
        """Mean front wheel-centre x minus mean rear wheel-centre x (m)."""
        xs = {a: [c.point("WHEEL_CENTRE")[0] for c in self.axle_corners(a)] for a in AXLE_PREFIX}
        if not xs["front"] or not xs["rear"]:
            raise InputError("the wheelbase needs front and rear corners", field="corners")
        return float(np.mean(xs["front"]) - np.mean(xs["rear"]))
