"""A vehicle: its frame, twist stations, corners, variants, occupants (pure data)."""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import InputError
from .frame import Frame
from .sections import BeamSection
from .occupants import Occupants
from .panels import PanelSpec
from .suspension import Suspension
from .tyre_law import TyreLaw


@dataclass(frozen=True)
class Station:
    """A twist station: a pair of bottom-rail nodes at one x (thesis Fig. 4.3, Eq. 4.1)."""

    name: str
    left: str
    right: str


@dataclass(frozen=True)
class Corner:
    """A wheel corner for the rigid-spider twist: wheel centre (m) and its chassis pickups."""

    name: str
    wheel_centre: tuple[float, float, float]
    pickups: tuple[str, ...]


@dataclass(frozen=True)
class Variant:
    """A chassis variant as an option on the same geometry (3.2.2, 3.3.2).

    ``modulus_scale`` multiplies every material's E (the *Rigid* model); ``remove_groups``
    drops line-file groups (tubes replaced by panels); ``panels`` the panels it adds, read
    against its frame; ``frame`` is a redesigned geometry from the same generator (its own
    node and line files, e.g. the *Semi-monocoque* front), None for the base geometry, and
    ``suspension`` the suspension resolved against that geometry's nodes. ``resize`` gives
    members new sections by group: (group, only members of this section key or None, the new
    section), e.g. the gauges ``chassisfe optimise`` chose.
    """

    name: str
    description: str = ""
    modulus_scale: float = 1.0
    remove_groups: tuple[str, ...] = ()
    panels: tuple[PanelSpec, ...] = ()
    frame: Frame | None = None
    suspension: Suspension | None = None
    resize: tuple[tuple[str, str | None, BeamSection], ...] = ()

    @property
    def panel_names(self) -> tuple[str, ...]:
        return tuple(p.name for p in self.panels)


RIGID_MODULUS_SCALE = 10.0
BUILTIN_VARIANTS = {"rigid": Variant("rigid", "Rigid: E x 10 from the base, same density "
                                     "(3.2.2; built in)", RIGID_MODULUS_SCALE)}
"""Variants every vehicle has unless its folder defines one of the same name."""


def resized(frame: Frame, changes) -> Frame:
    """``frame`` with the members of each (group, from key or None, section) given that
    section."""
    members, sections = list(frame.members), dict(frame.sections)
    for group, old, section in changes:
        sections[section.key] = section
        members = [replace(m, section=section.key) if m.group == group
                   and (old is None or m.section == old) else m for m in members]
    used = {m.section for m in members}
    return frame.replace(members=tuple(members),
                         sections={k: v for k, v in sections.items() if k in used})


@dataclass(frozen=True)
class Vehicle:
    name: str
    folder: Path
    frame: Frame
    stations: tuple[Station, ...]
    corners: Mapping[str, Corner]
    variants: Mapping[str, Variant]
    variant: str = "base"
    description: str = ""
    units: str = "m"
    suspension: Suspension | None = None
    """The suspension (``suspension.yaml``) with its hardpoints resolved, None if none."""
    panels: tuple[PanelSpec, ...] = ()
    """The sandwich panels of the current variant (none for base and rigid)."""
    occupants: Occupants = field(default_factory=Occupants)
    """The driver and the engine (thesis 7.2.2), empty if ``vehicle.yaml`` names none."""
    tyre: TyreLaw | None = None
    """The slip tyre's Magic Formula set (``tyres:``), None if the vehicle names none."""
    source: str = ""
    """What the vehicle was read from when it is not a folder's vehicle.yaml (a bare frame's
    node file or Abaqus deck), for messages."""
    layout: Mapping[str, str] = field(default_factory=dict)
    """How the stations and corners were found: ``{"stations": "derived (rule ...)" or
    "given in FILE", "corners": ...}``; empty for a vehicle folder (given in vehicle.yaml)."""

    @property
    def file(self) -> str:
        """The vehicle.yaml this vehicle was read from, or its source file (for messages)."""
        return self.source or str(Path(self.folder) / "vehicle.yaml")

    def variant_names(self) -> tuple[str, ...]:
        """Every variant this vehicle can be, base first: the folder's and the built-in
        ``rigid`` (E x 10 from the base, 3.2.2) unless the folder defines its own."""
        return ("base", *dict.fromkeys([*self.variants, *BUILTIN_VARIANTS]))

    def require_suspension(self) -> Suspension:
        """The suspension, or a one-line InputError if the vehicle names none."""
        if self.suspension is None:
            raise InputError("this vehicle names no suspension file (suspension: "
                             "suspension.yaml)", file=self.file, field="suspension")
        return self.suspension

    def chassis_node_names(self) -> tuple[str, ...]:
        """Every chassis node a load case may name: the frame's nodes and the synthetic nodes
        of the suspension's pickups off them (``<corner>.CHASSIS.<name>``,
        docs/hardpoints.md), which the chassis model ties to their tube or bracket."""
        off = ([n for c in self.suspension.corners for n in c.off_frame_points()]
               if self.suspension is not None else [])
        return tuple(self.frame.names) + tuple(off)

    def without_occupants(self) -> "Vehicle":
        """The same vehicle with no driver and no engine: the bare chassis on its suspension,
        as the thesis modelled it (6.1)."""
        return replace(self, occupants=Occupants())

    def with_variant(self, name: str | None) -> "Vehicle":
        """The vehicle as the named variant (``base`` or None: unchanged)."""
        if name is None or name in ("", "base"):
            return self
        key = name.lower()
        variant = self.variants.get(key, BUILTIN_VARIANTS.get(key))
        if variant is None:
            raise InputError(f"unknown variant {name!r} (have: "
                             f"{', '.join(self.variant_names())})", file=self.file,
                             field="variants")
        frame = variant.frame if variant.frame is not None else self.frame
        if variant.modulus_scale != 1.0:
            frame = frame.replace(materials={k: m.scaled(variant.modulus_scale)
                                             for k, m in frame.materials.items()})
        if variant.remove_groups:
            groups = {m.group for m in frame.members}
            missing = [g for g in variant.remove_groups if g not in groups]
            if missing:
                raise InputError(f"variant {key}: no line group {missing[0]!r}",
                                 file=self.file, field="remove_groups")
            frame = frame.replace(members=tuple(m for m in frame.members
                                                if m.group not in variant.remove_groups))
        if variant.resize:
            frame = resized(frame, variant.resize)
        suspension = variant.suspension if variant.frame is not None else self.suspension
        return replace(self, frame=frame, variant=key, suspension=suspension,
                       panels=variant.panels)

    @property
    def front_corners(self) -> tuple[Corner, Corner]:
        return self.corners["LF"], self.corners["RF"]

    @property
    def rear_corners(self) -> tuple[Corner, Corner]:
        return self.corners["LR"], self.corners["RR"]

    def station_x(self) -> np.ndarray:
        return np.array([0.5 * (self.frame.position(s.left)[0] + self.frame.position(s.right)[0])
                         for s in self.stations])
