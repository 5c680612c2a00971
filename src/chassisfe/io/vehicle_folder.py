"""Load a vehicle folder (``vehicle.yaml`` and the files it names) into the model.

vehicle.yaml is checked with io/yaml_doc's readers; the frame's own files are read by
io/frame_files.py. Every error names the file and the field (and the line where the file has
lines).
"""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from ..errors import InputError
from ..model.frame import Frame, PointMass
from ..model.materials import IsotropicMaterial, OrthotropicMaterial, material
from ..model.occupants import Occupants
from ..model.sections import decode_tube_key
from ..model.spider import collinear
from ..model.vehicle import Corner, Station, Variant, Vehicle
from .abaqus_input import read_abaqus
from .frame_files import load_frame, read_sections_table
from .material_card import load_material_card
from .occupants_file import load_occupants
from .plausible import vehicle_warnings
from .panels_file import variant_panels
from .suspension_file import load_suspension
from .tyre_file import load_tyre
from .yaml_doc import (YamlDoc, _shown, coordinate, number, sequence, text,
                       units as unit_factor)

__all__ = ["load_frame", "load_layout", "load_vehicle", "parse_corners", "parse_stations",
           "read_sections_table"]

TOP_KEYS = ("name", "description", "units", "nodes", "lines", "sections", "material",
            "materials", "masses", "stations", "corners", "suspension", "occupants", "panels",
            "variants", "tyres", "material_cards", "abaqus", "allowables")
VARIANT_KEYS = ("description", "modulus_scale", "remove_groups", "panels", "nodes", "lines",
                "resize")


def _document(path: Path) -> YamlDoc:
    """vehicle.yaml or a --stations file, read by YamlDoc.load; its top level must be a
    mapping (the message io/tyre_file.py gives too, not mapping()'s "must be a mapping of
    fields")."""
    doc = YamlDoc.load(path)
    if not isinstance(doc.data, dict):
        raise doc.error((), "expected a mapping at the top level", line=1)
    return doc


# Thin wrappers, not yaml_doc.mapping: vehicle.yaml's messages differ from mapping()'s and
# the tests assert them. A missing key is the field itself (``stations[0].right: missing``,
# tests/test_bad_inputs_files.py; mapping(required=) says ``stations[0]: missing field
# right``); a block reads "expected a mapping, got ..." and "unknown key (known: ...)"
# (tests/test_manoeuvre_contract.py; the wording of io/tyre_file.py, loadcases_file.py and
# panels_file.py too); an absent (null) block or list is empty.

def _require(mapping, key, doc: YamlDoc, *path):
    if not isinstance(mapping, dict) or key not in mapping:
        raise doc.error((*path, key), "missing")
    return mapping[key]


def _fields(doc: YamlDoc, value, allowed: tuple[str, ...] | None, *path) -> dict:
    """``value`` as a mapping whose keys are all in ``allowed`` (unknown keys refused; None:
    any name); an absent (null) block is empty."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise doc.error(path, f"expected a mapping, got {_shown(value)}")
    for key in value:
        if allowed is not None and key not in allowed:
            raise doc.error((*path, key), f"unknown key (known: {', '.join(allowed)})")
    return value


def _list(doc: YamlDoc, value, *path) -> list:
    """An optional list (absent or null: empty), else yaml_doc.sequence."""
    return [] if value is None else sequence(doc, value, path)


def _materials(doc: YamlDoc) -> dict[str, IsotropicMaterial]:
    """User materials: ``materials: {name: {E_gpa, nu, rho_kg_m3}}`` (isotropic)."""
    out = {}
    for name, m in _fields(doc, doc.data.get("materials"), None, "materials").items():
        m = _fields(doc, m, ("E_gpa", "nu", "rho_kg_m3"), "materials", name)
        if m == {}:
            raise doc.error(("materials", name), "expected a mapping {E_gpa, nu, rho_kg_m3}")
        values = {key: number(doc, _require(m, key, doc, "materials", name),
                              ("materials", name, key), None if key == "nu" else 0.0,
                              strict=key != "nu")               # E and rho > 0
                  for key in ("E_gpa", "nu", "rho_kg_m3")}
        if not -1.0 < values["nu"] < 0.5:
            raise doc.error(("materials", name, "nu"),
                            f"must lie in (-1, 0.5), got {values['nu']:g}")
        for key, top in (("E_gpa", 1e4), ("rho_kg_m3", 1e5)):   # not maximum=: nu is checked first
            if values[key] > top:
                raise doc.error(("materials", name, key), f"must be <= {top:g}, got "
                                f"{values[key]:g}")
        out[str(name)] = IsotropicMaterial(str(name), values["E_gpa"] * 1e9, values["nu"],
                                           values["rho_kg_m3"], f"{doc.file}")
    return out


ALLOWABLE_KEYS = {"yield_mpa": "yield_strength", "ultimate_mpa": "ultimate_strength",
                  "welded_yield_mpa": "welded_yield", "welded_ultimate_mpa": "welded_ultimate"}


def _allowables(doc: YamlDoc, frame: Frame) -> Frame:
    """``allowables: {material: {yield_mpa, welded_yield_mpa, ultimate_mpa,
    welded_ultimate_mpa, source}}``: the strengths of a tube material the frame's files do
    not give (an Abaqus deck's *MATERIAL has none), for ``chassisfe strength``."""
    given = _fields(doc, doc.data.get("allowables"), None, "allowables")
    materials = dict(frame.materials)
    for name, spec in given.items():
        if name not in materials or not isinstance(materials[name], IsotropicMaterial):
            raise doc.error(("allowables", name), f"no tube material {name!r} (the frame has "
                            f"{', '.join(sorted(materials))})")
        spec = _fields(doc, spec, (*ALLOWABLE_KEYS, "source"), "allowables", name)
        values = {attr: number(doc, spec[key], ("allowables", name, key), 0.0, strict=True) * 1e6
                  for key, attr in ALLOWABLE_KEYS.items() if key in spec}
        if "yield_strength" not in values:
            raise doc.error(("allowables", name), "yield_mpa is required")
        source = text(doc, spec.get("source", doc.file), ("allowables", name, "source"))
        materials[name] = replace(materials[name], **values, allowables_source=source)
    return frame.replace(materials=materials)


def _material_cards(doc: YamlDoc, folder: Path, taken) -> dict[str, OrthotropicMaterial]:
    """``material_cards: {name: card.yaml}``: ply or core materials from material cards
    (``chassisfe coupons`` writes them; io/material_card.py), known by the key's name to the
    panels (``ply:``, ``core:``) beside the library's."""
    out = {}
    for name, path in _fields(doc, doc.data.get("material_cards"), None,
                              "material_cards").items():
        if str(name) in taken:
            raise doc.error(("material_cards", name), f"{name!r} is also a tube material")
        card = load_material_card(_file(doc, folder, path, "material_cards", name))
        out[str(name)] = replace(card, name=str(name))
    return out


def _check_names(doc: YamlDoc, frame: Frame, stations, corners, variant: str) -> None:
    """A variant's own geometry must still have the stations' and corners' nodes."""
    for s in stations:
        for node in (s.left, s.right):
            if not frame.has_node(node):
                raise doc.error(("variants", variant, "nodes"), f"variant {variant}: station "
                                f"{s.name} node {node!r} is not in its node file")
    for c in corners.values():
        for node in c.pickups:
            if not frame.has_node(node):
                raise doc.error(("variants", variant, "nodes"), f"variant {variant}: pickup "
                                f"{node!r} of corner {c.name} is not in its node file")


def _occupants(doc: YamlDoc, folder: Path, frame: Frame, units: str, frames) -> Occupants:
    """``occupants: occupants.yaml`` (docs/tyres-and-masses.md): the driver and the engine,
    read in the vehicle's units and checked against the frame's nodes (and those of every
    variant with its own geometry, ``frames``: name -> Frame); none if the key is absent."""
    name = doc.data.get("occupants")
    if name is None:
        return Occupants()
    path = _file(doc, folder, name, "occupants")
    occupants = load_occupants(path, frame.names, units)     # its errors name that file
    for variant, geometry in frames.items():
        for body in occupants:
            missing = [n for n in body.nodes if not geometry.has_node(n)]
            if missing:
                raise doc.error(("variants", variant, "nodes"), f"variant {variant}: occupant "
                                f"{body.name} node {missing[0]!r} is not in its node file")
    return occupants


def _file(doc: YamlDoc, folder: Path, name, *path) -> Path:
    """A file named in vehicle.yaml, relative to the folder; it must exist."""
    if not isinstance(name, str) or not name.strip():
        what = "an occupants file" if path[-1] == "occupants" else f"a {path[-1]} file"
        raise doc.error(path, f"must be the name of {what}, got {_shown(name)}")
    if (folder / name).is_dir():
        raise doc.error(path, f"{name!r} is a folder, expected a {path[-1]} file")
    if not (folder / name).is_file():
        raise doc.error(path, f"file {name!r} not found in {folder}")
    return folder / name


def _suspension(doc: YamlDoc, folder: Path, frame: Frame, units: str):
    """The suspension file resolved against ``frame``'s nodes (None if not named)."""
    name = doc.data.get("suspension")
    if name is None:
        return None
    path = _file(doc, folder, name, "suspension")
    return load_suspension(path, dict(zip(frame.names, frame.xyz)), units, frame.sections,
                           [(m.a, m.b) for m in frame.members])


def _masses(doc: YamlDoc, spec) -> tuple[PointMass, ...]:
    masses = []
    for k, m in enumerate(_list(doc, spec.get("masses"), "masses")):
        m = _fields(doc, m, ("name", "node", "mass_kg", "inertia_kgm2"), "masses", k)
        where = ("masses", k)
        inertia = sequence(doc, m.get("inertia_kgm2", [0.0] * 6), where + ("inertia_kgm2",), 6)
        masses.append(PointMass(
            text(doc, _require(m, "name", doc, *where), where + ("name",)),
            text(doc, _require(m, "node", doc, *where), where + ("node",)),
            number(doc, _require(m, "mass_kg", doc, *where), where + ("mass_kg",), 0.0, True,
                   maximum=1e4),
            tuple(number(doc, v, where + ("inertia_kgm2", i), None, maximum=1e4)
                  for i, v in enumerate(inertia))))
    return tuple(masses)


def _names(doc: YamlDoc, value, *path) -> tuple[str, ...]:
    """A list of names (node names, groups, panels)."""
    items = _list(doc, value, *path)
    return tuple(text(doc, v, tuple(path) + (i,)) if not isinstance(v, int) or
                 isinstance(v, bool) else str(v) for i, v in enumerate(items))


def parse_stations(doc: YamlDoc, spec: dict, frame: Frame) -> tuple[Station, ...]:
    """``stations:`` of vehicle.yaml (or of a --stations file): node pairs of the frame."""
    stations = []
    for k, s in enumerate(_list(doc, spec.get("stations"), "stations")):
        s = _fields(doc, s, ("name", "left", "right"), "stations", k)
        st = Station(*(text(doc, _require(s, key, doc, "stations", k), ("stations", k, key))
                       for key in ("name", "left", "right")))
        for side in ("left", "right"):
            if not frame.has_node(getattr(st, side)):
                raise doc.error(("stations", k, side), f"station {st.name} names node "
                                f"{getattr(st, side)!r}, not in the node file")
        stations.append(st)
    return tuple(stations)


def parse_corners(doc: YamlDoc, spec: dict, frame: Frame, scale: float) -> dict[str, Corner]:
    """``corners:`` of vehicle.yaml (or of a --stations file): wheel centres (in ``scale``
    metres per unit) and the chassis pickups of the rigid spider."""
    corners = {}
    for name, c in _fields(doc, spec.get("corners"), None, "corners").items():
        c = _fields(doc, c, ("wheel_centre", "pickups"), "corners", name)
        pickups = _names(doc, _require(c, "pickups", doc, "corners", name), "corners", name,
                         "pickups")
        for p in pickups:
            if not frame.has_node(p):
                raise doc.error(("corners", name, "pickups"),
                                f"pickup {p!r} of corner {name} is not a node of the frame")
        if collinear([frame.position(p) for p in pickups]):
            raise doc.error(("corners", name, "pickups"), f"corner {name}: its pickups "
                            f"{', '.join(pickups)} lie on one line, so its load spreader (the "
                            "twist's rigid spider) cannot carry a moment: add a frame node off "
                            "that line")
        centre = _require(c, "wheel_centre", doc, "corners", name)
        corners[name] = Corner(name, coordinate(doc, centre, ("corners", name, "wheel_centre"),
                                                scale), pickups)
    return corners


def _resize(doc: YamlDoc, spec, frame: Frame, sections: dict, variant: str):
    """A variant's ``resize: [{group, from (optional), to}]``: new section keys by group."""
    if spec is None:
        return ()
    if not isinstance(spec, list):
        raise doc.error(("variants", variant, "resize"),
                        f"expected a list of {{group, to}}, got {spec!r}")
    groups = {m.group: set() for m in frame.members}
    for m in frame.members:
        groups[m.group].add(m.section)
    out = []
    for k, r in enumerate(spec):
        path = ("variants", variant, "resize", k)
        r = _fields(doc, r, ("group", "from", "to"), *path)
        group = str(_require(r, "group", doc, *path))
        key = str(_require(r, "to", doc, *path))
        old = None if r.get("from") is None else str(r["from"])
        if group not in groups:
            raise doc.error((*path, "group"), f"no line group {group!r}")
        if old is not None and old not in groups[group]:
            raise doc.error((*path, "from"),
                            f"group {group!r} has no member of section {old!r}")
        try:
            section = sections[key] if key in sections else decode_tube_key(key)
        except InputError as exc:
            raise doc.error((*path, "to"), exc.detail) from None
        out.append((group, old, section))
    return tuple(out)


def load_vehicle(folder: str | Path) -> Vehicle:
    """Read ``folder/vehicle.yaml`` (format: docs/vehicle-format.md) and every file it names,
    once: frame, sections, suspension, panels and occupants of the base and every variant."""
    folder = Path(folder)
    file = folder / "vehicle.yaml"
    if not folder.is_dir():
        raise InputError("vehicle folder not found", file=str(folder))
    if not file.is_file():
        raise InputError("missing vehicle.yaml in the vehicle folder", file=str(file))
    doc = _document(file)
    spec = _fields(doc, doc.data, TOP_KEYS)
    scale = unit_factor(doc, _require(spec, "units", doc))       # units of every coordinate
    units = spec["units"].strip().lower()
    for key in ("name", "description"):
        if key in spec:
            text(doc, spec[key], (key,), empty=key == "description")
    sections = (read_sections_table(_file(doc, folder, spec["sections"], "sections"))
                if spec.get("sections") is not None else {})
    masses = _masses(doc, spec)
    user = _materials(doc)
    default = text(doc, spec.get("material", "steel"), ("material",))
    if default not in user:
        try:
            material(default, field="material")
        except InputError as exc:
            raise doc.error(("material",), exc.detail) from None
    if spec.get("abaqus") is not None:   # the frame from an Abaqus deck (docs/own-car.md)
        for key in ("nodes", "lines"):
            if spec.get(key) is not None:
                raise doc.error((key,),
                                "give the frame as abaqus: or as nodes:/lines:, not both")
        frame = read_abaqus(_file(doc, folder, spec["abaqus"], "abaqus"), units).frame
        frame = frame.replace(masses=masses)
        # a sections table beside a deck only adds keys for the variants' resize (what
        # chassisfe optimise writes): the deck's *BEAM SECTIONs are its own
        clash = sorted(set(sections) & set(frame.sections))
        if clash:
            raise doc.error(("sections",), f"the table redefines the deck's section "
                            f"{clash[0]!r}: with abaqus: it may only add keys (for a variant's "
                            "resize)")
    else:
        for key in ("nodes", "lines"):
            _file(doc, folder, _require(spec, key, doc), key)
        frame = load_frame(folder / str(spec["nodes"]), folder / str(spec["lines"]), units,
                           default if default not in user else "steel", sections, masses)
    if default in user:
        frame = frame.replace(materials={default: user[default]}, default_material=default)
    frame = _allowables(doc, frame)
    cards = _material_cards(doc, folder, {default, *user})
    if cards:
        frame = frame.replace(materials={**frame.materials, **cards})
    for k, m in enumerate(masses):
        if not frame.has_node(m.node):
            raise doc.error(("masses", k, "node"),
                            f"mass {m.name!r} names node {m.node!r}, not in the node file")
    stations = parse_stations(doc, spec, frame)
    corners = parse_corners(doc, spec, frame, scale)
    suspension = _suspension(doc, folder, frame, units)
    panels = _fields(doc, spec.get("panels"), None, "panels")
    variants, frames = {}, {}
    for name, v in _fields(doc, spec.get("variants"), None, "variants").items():
        v = _fields(doc, v, VARIANT_KEYS, "variants", name)
        geometry, geometry_suspension = None, None
        if "nodes" in v or "lines" in v:
            for key in ("nodes", "lines"):
                _file(doc, folder, v.get(key), "variants", name, key)
            geometry = load_frame(folder / str(v["nodes"]), folder / str(v["lines"]), units,
                                  frame.default_material if frame.default_material not in user
                                  else "steel", sections, masses)
            geometry = geometry.replace(materials=frame.materials,
                                        default_material=frame.default_material)
            _check_names(doc, geometry, stations, corners, name)
            geometry_suspension = _suspension(doc, folder, geometry, units)
            frames[name] = geometry
        scale_e = number(doc, v.get("modulus_scale", 1.0), ("variants", name, "modulus_scale"),
                         0.0, strict=True, maximum=1e6)
        names = _names(doc, v.get("panels"), "variants", name, "panels")
        groups = _names(doc, v.get("remove_groups"), "variants", name, "remove_groups")
        if "description" in v:
            text(doc, v["description"], ("variants", name, "description"), empty=True)
        specs = variant_panels(geometry or frame, panels, [str(n) for n in names], name,
                               lambda message, *path: doc.error(path, message))
        resize = _resize(doc, v.get("resize"), geometry or frame, sections, name)
        variant = Variant(str(name).lower(), str(v.get("description", "")), scale_e,
                          tuple(str(g) for g in groups), specs, geometry, geometry_suspension,
                          resize)
        variants[variant.name] = variant
    occupants = _occupants(doc, folder, frame, units, frames)
    tyre = (load_tyre(_file(doc, folder, spec["tyres"], "tyres"))
            if spec.get("tyres") is not None else None)
    vehicle = Vehicle(str(spec.get("name", folder.name)), folder, frame, tuple(stations),
                      corners, variants, "base", str(spec.get("description", "")), units,
                      suspension, (), occupants, tyre)
    vehicle_warnings(vehicle, str(spec.get("abaqus") or spec["nodes"]))   # logged
    return vehicle


LAYOUT_KEYS = ("units", "stations", "corners")


def load_layout(path: str | Path, frame: Frame) -> tuple[tuple[Station, ...], dict[str, Corner]]:
    """A ``--stations FILE`` for a bare frame (docs/own-car.md): the ``stations:`` and
    ``corners:`` blocks of vehicle.yaml, with the ``units:`` of the wheel centres (required
    if corners are given); either block may be left out (then derived)."""
    doc = _document(Path(path))
    spec = _fields(doc, doc.data, LAYOUT_KEYS)
    scale = unit_factor(doc, _require(spec, "units", doc)) if spec.get("corners") else 1.0
    return parse_stations(doc, spec, frame), parse_corners(doc, spec, frame, scale)
