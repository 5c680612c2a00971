"""Read ``suspension.yaml`` (docs/suspension-format.md) into
:class:`~chassisfe.model.suspension.Suspension`.

Coordinates are converted to metres with the file's ``units`` (or the vehicle's); hardpoints
given as names are resolved against the chassis nodes. Every error is one line naming the
file, the line, the field and, for hardpoints, the corner and the point.
"""

from __future__ import annotations

from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..model.connectors import ConnectorBehaviour
from ..model.materials import material
from ..model.sections import BeamSection, decode_tube_key
from ..model.layouts import AntiRollBar, CornerLayout, HeaveSpring
from ..model.suspension import (AXLE_PREFIX, HARDPOINTS, Axle, Corner, MemberSections, Rack,
                                Suspension, Tyre, hardpoint_name)
from ..units import length_factor
from .hardpoint_table import HardpointTable, corner_points, read_hardpoint_table
from .table_layout import fill
from .yaml_doc import YamlDoc as _Doc
from .yaml_doc import mapping as _mapping
from .yaml_doc import number as _number
from .yaml_doc import coordinate, read_input
from .yaml_doc import pair as _pair

MM = 1e-3


def _spring(doc: _Doc, value, path: tuple) -> tuple[ConnectorBehaviour, tuple | None]:
    """Table 3.2: stiffness, damping and either travel_mm (+-t, or [lo, hi] about the initial
    length) or stops_mm (absolute lengths, checked per corner)."""
    v = _mapping(doc, value, path, ("stiffness_n_per_mm", "damping_ns_per_mm", "travel_mm",
                                    "stops_mm"), ("stiffness_n_per_mm",))
    k = _number(doc, v["stiffness_n_per_mm"], path + ("stiffness_n_per_mm",), strict=True) / MM
    c = _number(doc, v.get("damping_ns_per_mm", 0.0), path + ("damping_ns_per_mm",)) / MM
    if "travel_mm" in v and "stops_mm" in v:
        raise doc.error(path, "give travel_mm or stops_mm, not both")
    stops, absolute = None, None
    if "stops_mm" in v:
        lo, hi = _pair(doc, v["stops_mm"], path + ("stops_mm",))
        absolute = (lo * MM, hi * MM)
    elif "travel_mm" in v:
        t = v["travel_mm"]
        if isinstance(t, list):
            lo, hi = _pair(doc, t, path + ("travel_mm",))
            if not lo <= 0.0 <= hi:
                raise doc.error(path + ("travel_mm",), f"travel [{lo:g}, {hi:g}] mm about the "
                                "initial length must contain 0 (the stops must contain it)")
            stops = (lo * MM, hi * MM)
        else:
            t = _number(doc, t, path + ("travel_mm",), strict=True) * MM
            stops = (-t, t)
    return ConnectorBehaviour(k, c, stops), absolute


def _choice(doc: _Doc, v: dict, key: str, path: tuple, options, default):
    value = v.get(key, default)
    if value not in options:
        raise doc.error(path + (key,), f"must be one of {', '.join(map(str, options))}, got "
                        f"{value!r}")
    return value


def _direction(doc: _Doc, value, path: tuple) -> tuple[float, float, float]:
    xyz = coordinate(doc, value, path, 1.0)
    if not np.linalg.norm(xyz) > 0:
        raise doc.error(path, "a direction [x, y, z] must not be zero")
    return tuple(float(x) for x in xyz)


def _tube(doc: _Doc, value, path: tuple) -> str:
    key = str(value).strip()
    try:
        decode_tube_key(key)
    except InputError as e:
        raise doc.error(path, e.detail) from None
    return key


def _layout(doc: _Doc, v: dict, path: tuple) -> tuple[CornerLayout, AntiRollBar | None,
                                                      HeaveSpring | None]:
    """An axle's ``layout``, ``anti_roll_bar`` and ``heave_spring`` (docs/own-car.md)."""
    lp = path + ("layout",)
    lay = _mapping(doc, v.get("layout", {}) or {}, lp, ("rod", "rod_on", "spring_on",
                                                         "rocker_axis"))
    _choice(doc, lay, "rod", lp, ("push", "pull"), "pull")
    rod_on = _choice(doc, lay, "rod_on", lp, ("upright", "lower_wishbone", "upper_wishbone"),
                     "upright")
    spring_on = _choice(doc, lay, "spring_on", lp, ("rocker", "lower_wishbone",
                                                     "upper_wishbone"), "rocker")
    if spring_on != "rocker" and "rod_on" in lay:
        raise doc.error(lp + ("rod_on",), "a direct-acting spring (spring_on a wishbone) has "
                        "no rod")
    axis = _direction(doc, lay["rocker_axis"], lp + ("rocker_axis",)) \
        if "rocker_axis" in lay else None
    bar = heave = None
    if v.get("anti_roll_bar") is not None:
        bp = path + ("anti_roll_bar",)
        b = _mapping(doc, v["anti_roll_bar"], bp, ("type", "rate_nm_per_deg", "links_to",
                                                   "mass_kg", "drop_link", "pivot_axis"),
                     ("type", "rate_nm_per_deg"))
        kind = _choice(doc, b, "type", bp, ("U", "T"), "U")
        links = _choice(doc, b, "links_to", bp, ("rocker", "lower_wishbone", "upper_wishbone"),
                        "rocker")
        if links == "rocker" and spring_on != "rocker":
            raise doc.error(bp + ("links_to",), "a direct-acting corner has no rocker: link "
                            "the bar to a wishbone")
        rate = _number(doc, b["rate_nm_per_deg"], bp + ("rate_nm_per_deg",), strict=True,
                       maximum=1e6) * 180.0 / np.pi
        bar = AntiRollBar(kind, rate, links,
                          _number(doc, b.get("mass_kg", 0.5), bp + ("mass_kg",), strict=True,
                                  maximum=100.0),
                          _tube(doc, b["drop_link"], bp + ("drop_link",)) if "drop_link" in b
                          else "",
                          _direction(doc, b["pivot_axis"], bp + ("pivot_axis",))
                          if "pivot_axis" in b else (0.0, 1.0, 0.0))
    if v.get("heave_spring") is not None:
        hp = path + ("heave_spring",)
        h = dict(_mapping(doc, v["heave_spring"], hp, ("stiffness_n_per_mm",
                                                       "damping_ns_per_mm", "travel_mm", "on"),
                          ("stiffness_n_per_mm",)))
        on = _choice(doc, h, "on", hp, ("rocker", "lower_wishbone", "upper_wishbone"), "rocker")
        if on == "rocker" and spring_on != "rocker":
            raise doc.error(hp + ("on",), "a direct-acting corner has no rocker")
        h.pop("on", None)
        behaviour, _ = _spring(doc, h, hp)
        heave = HeaveSpring(behaviour, on)
    layout = CornerLayout(rod_on, spring_on, axis, bar.kind if bar else None,
                          bar.links_to if bar else "rocker", heave.on if heave else None)
    return layout, bar, heave


def _axle(doc: _Doc, name: str, value, path: tuple,
          table: HardpointTable | None = None) -> Axle:
    if name not in AXLE_PREFIX:
        raise doc.error(path, f"axle must be front or rear, got {name}")
    if table is not None and table.layout.get(name) and isinstance(value, dict):
        value = fill(doc, value, path, table.layout[name], table.file)
    v = _mapping(doc, value, path, ("spring", "tyre", "upright_mass_kg", "wheel_mass_kg",
                                    "camber_deg", "toe_deg", "layout", "anti_roll_bar",
                                    "heave_spring"), ("spring", "tyre"))
    spring, stop_lengths = _spring(doc, v["spring"], path + ("spring",))
    tp = path + ("tyre",)
    t = _mapping(doc, v["tyre"], tp, ("stiffness_n_per_mm", "damping_ns_per_mm", "radius_mm"),
                 ("stiffness_n_per_mm", "radius_mm"))
    tyre = Tyre(_number(doc, t["stiffness_n_per_mm"], tp + ("stiffness_n_per_mm",), strict=True)
                / MM, _number(doc, t.get("damping_ns_per_mm", 0.0), tp + ("damping_ns_per_mm",))
                / MM, _number(doc, t["radius_mm"], tp + ("radius_mm",), strict=True) * MM)
    masses = [_number(doc, v.get(k, 0.0), path + (k,), maximum=1e3)
              for k in ("upright_mass_kg", "wheel_mass_kg")]
    layout, bar, heave = _layout(doc, v, path)
    return Axle(name, spring, tyre, *masses, spring_stop_lengths=stop_lengths, layout=layout,
                anti_roll_bar=bar, heave_spring=heave)


def _chassis_node(doc: _Doc, name, path: tuple, chassis: Mapping[str, np.ndarray],
                  what: str) -> np.ndarray:
    if not isinstance(name, str) or name not in chassis:
        raise doc.error(path, f"{what} names {name}, which is not a chassis node")
    return np.asarray(chassis[name], dtype=float).reshape(3)


def _rack(doc: _Doc, value, path: tuple, chassis) -> Rack:
    v = _mapping(doc, value, path, ("stiffness_n_per_mm", "travel_mm", "mounts"),
                 ("travel_mm", "mounts"))
    k = _number(doc, v.get("stiffness_n_per_mm", 0.0), path + ("stiffness_n_per_mm",)) / MM
    travel = _number(doc, v["travel_mm"], path + ("travel_mm",), strict=True) * MM
    mounts = v["mounts"]
    if not isinstance(mounts, list) or not mounts:
        raise doc.error(path + ("mounts",), "must list the chassis nodes carrying the rack")
    xyz = [_chassis_node(doc, m, path + ("mounts", i), chassis, "rack mount")
           for i, m in enumerate(mounts)]
    return Rack(k, travel, tuple(mounts), np.array(xyz))


def _section_key(doc: _Doc, value, path: tuple, sections) -> str:
    key = str(value).strip()
    if key not in sections:
        try:
            decode_tube_key(key)
        except InputError as e:
            raise doc.error(path, e.detail) from None
    return key


def _members(doc: _Doc, value, path: tuple, has_rack: bool, sections) -> MemberSections:
    names = ("control_arm", "pull_rod", "tie_rod", "bell_crank", "rack")
    v = _mapping(doc, value, path, names, names[:4] + (("rack",) if has_rack else ()))
    keys = {n: _section_key(doc, v[n], path + (n,), sections) for n in names[:3]}
    keys["rack"] = _section_key(doc, v["rack"], path + ("rack",), sections) if "rack" in v else ""
    bp = path + ("bell_crank",)
    bc = _mapping(doc, v["bell_crank"], bp, ("shape", "width_mm", "height_mm", "material",
                                              "mass_kg"), ("width_mm", "height_mm"))
    if bc.get("shape", "rectangle") != "rectangle":
        raise doc.error(bp + ("shape",), "the bell crank is a solid rectangle (3.4.2)")
    mat = str(bc.get("material", "aluminium"))
    try:
        mat = material(mat).name
    except InputError as e:
        raise doc.error(bp + ("material",), e.detail) from None
    section = BeamSection.rectangle("BELLCRANK", *(
        _number(doc, bc[k], bp + (k,), strict=True) * MM for k in ("width_mm", "height_mm")))
    return MemberSections(keys["control_arm"], keys["pull_rod"], keys["tie_rod"], keys["rack"],
                          section, mat, _number(doc, bc.get("mass_kg", 0.0), bp + ("mass_kg",)))


def _corner(doc: _Doc, name: str, value, path: tuple, factor: float, chassis,
            axles: Mapping[str, Axle]) -> Corner:
    v = _mapping(doc, value, path, ("axle", "camber_deg", "toe_deg", "hardpoints"),
                 ("axle", "hardpoints"))
    axle = v["axle"]
    if not isinstance(axle, str) or axle not in AXLE_PREFIX:
        raise doc.error(path + ("axle",), f"corner {name}: axle must be front or rear")
    layout = axles[axle].layout if axle in axles else CornerLayout()
    roles = {hardpoint_name(axle, r): r for r in HARDPOINTS}
    hp = path + ("hardpoints",)
    points, nodes = {}, {}
    listed = _mapping(doc, v["hardpoints"], hp)
    on_chassis = layout.chassis_roles({roles.get(k) for k in listed})
    for key, given in listed.items():
        role = roles.get(key)
        where = ("chassis" if role in on_chassis else
                 HARDPOINTS[role][1] if role in HARDPOINTS and role != "ROCKER_MOUNT" else
                 "point" if role else "")
        what = f"corner {name}: {key}"
        if isinstance(given, str):
            if where == "point":
                raise doc.error(hp + (key,), f"{what} must be a coordinate [x, y, z], not a "
                                "node name")
            points[key] = _chassis_node(doc, given, hp + (key,), chassis, what)
            nodes[key] = given
        elif isinstance(given, list) and len(given) == 3:
            if where == "chassis":
                raise doc.error(hp + (key,), f"{what} is an inboard point: name its chassis node")
            if key == "TIE_ROD_INNER" and axle == "rear":
                raise doc.error(hp + (key,), f"{what}: the rear toe rod's inner end must be a "
                                "chassis node (3.5.1)")
            points[key] = np.array(coordinate(doc, given, hp + (key,), factor))
        else:
            raise doc.error(hp + (key,), f"{what} must be a chassis node name or [x, y, z]")
    angles = [np.radians(_number(doc, v.get(k, 0.0), path + (k,), None))
              for k in ("camber_deg", "toe_deg")]
    return Corner(name, axle, points, nodes, *angles, layout=layout)


def _table(doc: _Doc, top: dict) -> HardpointTable:
    """The hardpoint table ``hardpoints: TABLE`` names (docs/hardpoints.md)."""
    name = top["hardpoints"]
    if not isinstance(name, str) or not name.strip():
        raise doc.error(("hardpoints",), "must name a hardpoint table (.csv or .yaml)")
    path = Path(doc.file).parent / name
    if not path.is_file():
        raise doc.error(("hardpoints",), f"file {name!r} not found")
    return read_hardpoint_table(path)


def _table_corners(doc: _Doc, table: HardpointTable, top: dict, chassis_nodes, members,
                   axles: Mapping[str, Axle]) -> tuple[Corner, ...]:
    """The corners of the hardpoint table, camber and toe per axle."""
    if not members:
        raise doc.error(("hardpoints",), "a hardpoint table needs the frame's tubes")
    corners = []
    for corner in table.corners():
        axle = table.axle(corner)
        if axle not in top["axles"]:
            raise InputError(f"corner {corner}: axle {axle} is not defined under axles",
                             file=doc.file, field="axles")
        spec = top["axles"][axle]
        angles = [np.radians(_number(doc, spec.get(k, 0.0), ("axles", axle, k), None))
                  for k in ("camber_deg", "toe_deg")]
        layout = axles[axle].layout
        points, nodes, attachments = corner_points(table, corner, chassis_nodes, members,
                                                   layout)
        try:
            corners.append(Corner(corner, axle, points, nodes, *angles, attachments, layout))
        except InputError as e:
            raise InputError(e.detail, file=table.file, field=e.field) from None
    return tuple(corners)


def parse_suspension(text: str, chassis_nodes: Mapping[str, np.ndarray],
                     units: str | None = None, file: str = "suspension.yaml",
                     sections: Mapping[str, BeamSection] | None = None,
                     members=()) -> Suspension:
    """Parse suspension.yaml text. ``chassis_nodes`` maps node name -> xyz (m); ``units`` is
    the vehicle's length unit, used when the file gives none; ``sections`` are extra section
    keys (the vehicle's sections table) besides the decodable tube keys; ``members`` the
    frame's tubes as (a, b) node names, which pickups of a hardpoint table are tied to."""
    doc = _Doc(text, file)
    top = _mapping(doc, doc.data, (), ("units", "axles", "rack", "members", "corners",
                                       "hardpoints"), ("axles",))
    if ("corners" in top) == ("hardpoints" in top):
        raise doc.error((), "give the corners (corners:) or a hardpoint table (hardpoints: "
                        "FILE), one of them")
    for axle, spec in (top["axles"].items() if isinstance(top["axles"], dict) else ()):
        for k in ("camber_deg", "toe_deg"):
            if isinstance(spec, dict) and k in spec and "corners" in top:
                raise doc.error(("axles", axle, k), "camber and toe per axle go with a "
                                "hardpoint table; with corners: give them per corner")
    unit = top.get("units", units)
    if unit is None:
        raise doc.error(("units",), "the coordinates' units are not given (in, mm or m)")
    try:
        factor = length_factor(str(unit))
    except InputError as e:
        raise doc.error(("units",), e.detail) from None
    table = _table(doc, top) if "hardpoints" in top else None
    axles = {n: _axle(doc, n, a, ("axles", n), table)
             for n, a in _mapping(doc, top["axles"], ("axles",)).items()}
    if table is not None:
        for axle, stated in table.layout.items():
            if axle not in axles:
                s = next(iter(stated.values()))
                raise InputError(f"the table states {s.key} but suspension.yaml defines no "
                                 f"axle {axle}", file=table.file, line=s.line, field=s.key)
    rack = _rack(doc, top["rack"], ("rack",), chassis_nodes) if "rack" in top else None
    members_ = (_members(doc, top["members"], ("members",), rack is not None, sections or {})
                if "members" in top else None)
    try:
        if "hardpoints" in top:
            corners = _table_corners(doc, table, top, chassis_nodes, list(members), axles)
        else:
            corners = tuple(_corner(doc, n, c, ("corners", n), factor, chassis_nodes, axles)
                            for n, c in _mapping(doc, top["corners"], ("corners",)).items())
        return Suspension(axles, corners, rack, members_)
    except InputError as e:
        if e.file is not None:
            raise
        raise doc.error(doc.path_of(e.field), e.detail) from None


def load_suspension(path: str | Path, chassis_nodes: Mapping[str, np.ndarray],
                    units: str | None = None,
                    sections: Mapping[str, BeamSection] | None = None,
                    members=()) -> Suspension:
    """Read a suspension.yaml file; see :func:`parse_suspension`."""
    path = Path(path)
    return parse_suspension(read_input(path, "suspension file"), chassis_nodes, units,
                            str(path), sections, members)
