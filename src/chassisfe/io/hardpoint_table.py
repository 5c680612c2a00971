"""Read a hardpoint table as teams keep them (docs/hardpoints.md): CSV or YAML rows of
name, x, y, z in vehicle coordinates (SAE: x forward, y right, z down), the unit in the file,
one side given and mirrored (y -> -y) or both sides; names map to the thesis's roles.

CSV::

    units,mm                 # key,value rows first: units (required), max_offset_mm
    max_offset_mm,25
    name,x,y,z,attach        # then the header; attach (optional): a frame node for a bracket
    front upper wishbone front pivot,1800,250,-120,
    LF.UBJ,...

YAML::

    units: mm
    max_offset_mm: 25
    points:
      front.UCAF: [1800, 250, -120]
      front.ROCKER_MOUNT: {xyz: [...], attach: FB3}

A name is ``<where>.<role>`` (any of ``. _ - space`` separates): ``where`` is a corner
(``LF``, ``RF``, ``LR``, ``RR``: as given) or an axle (``front``/``F``, ``rear``/``R``:
mirrored to both sides), the role a thesis name or an alias (:data:`ALIASES`). The thesis's
arm names carry their axle (``FUCAF``: mirrored; ``FUCAF1`` left, ``FUCAF2`` right, as in the
node file).
"""

from __future__ import annotations

import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..model.layouts import CornerLayout
from ..model.suspension import AXLE_PREFIX, HARDPOINTS, Attachment, hardpoint_name
from ..units import LENGTH
from .table_layout import SETTINGS, Stated, parse_setting, setting_key
from .yaml_doc import (COORDINATE_LIMIT_M, YamlDoc, check_number, coordinate, csv_rows, mapping,
                       number, read_input, text, units as unit_factor)

DEFAULT_MAX_OFFSET = 0.025     # m: a pickup farther than this from every tube is refused
NODE_TOL = 1e-6                # m: a pickup this close to a frame node is that node
MIRROR_TOL = 1e-3              # m: a mirrored row's attach node is the node this close to its
                               # mirror image (x, -y, z)
CORNERS = {"LF": ("front", -1), "RF": ("front", 1), "LR": ("rear", -1), "RR": ("rear", 1)}
AXLES = {"FRONT": "front", "F": "front", "REAR": "rear", "R": "rear"}

ALIASES = {
    "UCAF": ("UPPER_WISHBONE_FRONT", "UPPER_WISHBONE_FRONT_PIVOT", "UPPER_WISHBONE_FORE",
             "UCA_FRONT", "UCA_FORE"),
    "UCAA": ("UPPER_WISHBONE_REAR", "UPPER_WISHBONE_REAR_PIVOT", "UPPER_WISHBONE_AFT",
             "UCA_REAR", "UCA_AFT"),
    "LCAF": ("LOWER_WISHBONE_FRONT", "LOWER_WISHBONE_FRONT_PIVOT", "LOWER_WISHBONE_FORE",
             "LCA_FRONT", "LCA_FORE"),
    "LCAA": ("LOWER_WISHBONE_REAR", "LOWER_WISHBONE_REAR_PIVOT", "LOWER_WISHBONE_AFT",
             "LCA_REAR", "LCA_AFT"),
    "UBJ": ("UPPER_WISHBONE_OUTBOARD", "UPPER_BALL_JOINT", "UCA_OUTBOARD"),
    "LBJ": ("LOWER_WISHBONE_OUTBOARD", "LOWER_BALL_JOINT", "LCA_OUTBOARD"),
    "PULLROD_UPRIGHT": ("PULLROD_OUTBOARD", "PULL_ROD_OUTBOARD", "PUSHROD_OUTBOARD",
                        "PUSH_ROD_OUTBOARD"),
    "PULLROD_ROCKER": ("PULLROD_INBOARD", "PULL_ROD_INBOARD", "PUSHROD_INBOARD",
                       "PUSH_ROD_INBOARD"),
    "ROCKER_PIVOT": ("BELLCRANK_PIVOT", "BELL_CRANK_PIVOT"),
    "ROCKER_MOUNT": ("ROCKER_MOUNT_NODE", "BELLCRANK_MOUNT"),
    "ROCKER_AXIS": ("ROCKER_AXIS_POINT", "ROCKER_PIVOT_AXIS", "BELLCRANK_AXIS"),
    "SPRING_ROCKER": ("DAMPER_OUTBOARD", "SPRING_OUTBOARD", "DAMPER_ROCKER", "DAMPER_WISHBONE",
                      "SPRING_WISHBONE"),
    "SPRING_CHASSIS": ("DAMPER_INBOARD", "SPRING_INBOARD", "DAMPER_CHASSIS"),
    "TIE_ROD_UPRIGHT": ("TIE_ROD_OUTBOARD", "TIEROD_OUTBOARD", "TOE_LINK_OUTBOARD",
                        "TRACK_ROD_OUTBOARD"),
    "TIE_ROD_INNER": ("TIE_ROD_INBOARD", "TIEROD_INBOARD", "TOE_LINK_INBOARD",
                      "TRACK_ROD_INBOARD"),
    "WHEEL_CENTRE": ("WHEEL_CENTER",),
    "GROUND": ("CONTACT_PATCH", "TYRE_CONTACT", "TIRE_CONTACT"),
    "ARB_PIVOT": ("ARB_BEARING", "ANTI_ROLL_BAR_BEARING", "ARB_CHASSIS_PIVOT"),
    "ARB_JUNCTION": ("ARB_SHAFT_JUNCTION", "TBAR_JUNCTION"),
    "ARB_ARM": ("ARB_BLADE", "ARB_LEVER", "DROP_LINK_BAR", "DROPLINK_BAR"),
    "ARB_LINK": ("DROP_LINK_ROCKER", "DROP_LINK_OUTBOARD", "DROPLINK_ROCKER",
                 "DROP_LINK_WISHBONE"),
    "HEAVE_SPRING": ("THIRD_SPRING", "HEAVE_DAMPER"),
}
ROLE_OF = {r: r for r in HARDPOINTS} | {a: r for r, names in ALIASES.items() for a in names}
_ARM = re.compile(r"^([FR])(UCAF|UCAA|LCAF|LCAA)([12]?)$")


@dataclass(frozen=True)
class TablePoint:
    corner: str
    role: str
    xyz: np.ndarray        # m
    attach: str            # a frame node for a rigid bracket, or ""
    line: int
    name: str              # as written
    mirrored: bool
    flipped: bool = False  # this corner's point is the mirror image of the row (y -> -y):
                           # its attach node is mirrored too


@dataclass(frozen=True)
class HardpointTable:
    file: str
    points: Mapping[tuple[str, str], TablePoint]      # (corner, role) -> point
    max_offset: float
    layout: Mapping[str, Mapping[str, Stated]] = field(default_factory=dict)
    """What the table states per axle (io/table_layout.py): axle -> setting -> Stated."""

    def corners(self) -> tuple[str, ...]:
        return tuple(c for c in CORNERS if any(k[0] == c for k in self.points))

    def axle(self, corner: str) -> str:
        return CORNERS[corner][0]


def _normal(name: str) -> str:
    return re.sub(r"[\s.\-_]+", "_", name.strip().upper()).strip("_")


def _is_setting(key: str) -> bool:
    """A ``front.rod_on`` layout row (io/table_layout.py), not a point's name."""
    axle_key = setting_key(key)
    return axle_key is not None and (axle_key[1] in SETTINGS
                                     or _normal(axle_key[1]) not in ROLE_OF)


def parse_name(name: str, file: str, line: int, field: str) -> tuple[list[str], str, bool]:
    """(corners, role, mirrored) of a table name, else the one-line error."""
    key = _normal(name)
    arm = _ARM.match(key)
    if arm:
        axle = "front" if arm.group(1) == "F" else "rear"
        sides = {"": None, "1": -1, "2": 1}[arm.group(3)]
        corners = [c for c, (a, s) in CORNERS.items() if a == axle and sides in (None, s)]
        return corners, arm.group(2), sides is None
    where, _, rest = key.partition("_")
    if where in CORNERS and rest in ROLE_OF:
        return [where], ROLE_OF[rest], False
    if where in AXLES and rest in ROLE_OF:
        axle = AXLES[where]
        return [c for c, (a, _) in CORNERS.items() if a == axle], ROLE_OF[rest], True
    hint = ("; name its corner (LF, RF, LR, RR) or axle (front, rear) first, e.g. front.UBJ"
            if key in ROLE_OF else "")
    raise InputError(f"unknown hardpoint name {name!r} (roles and aliases: "
                     f"docs/hardpoints.md){hint}", file=file, line=line, field=field)


def _add(points: dict, file: str, name: str, xyz, attach: str, line: int, field: str):
    corners, role, mirrored = parse_name(name, file, line, field)
    xyz = np.asarray(xyz, float)
    for corner in corners:
        side = CORNERS[corner][1]
        p = xyz.copy()
        flipped = bool(mirrored and xyz[1] != 0 and np.sign(xyz[1]) != side)
        if mirrored:
            p[1] = side * abs(xyz[1]) if xyz[1] != 0 else 0.0
        elif np.sign(p[1]) * side < 0 and role in ("WHEEL_CENTRE", "UBJ", "LBJ"):
            raise InputError(f"{name}: y = {p[1]:g} m is on the other side of corner {corner} "
                             "(SAE y: left < 0, right > 0)", file=file, line=line, field=field)
        previous = points.get((corner, role))
        if previous is not None:
            raise InputError(f"{corner} {role} given twice: {previous.name!r} (line "
                             f"{previous.line}) and {name!r}", file=file, line=line,
                             field=field)
        points[(corner, role)] = TablePoint(corner, role, p, attach, line, name, mirrored,
                                            flipped)


def _csv_table(path: Path) -> HardpointTable:
    file = str(path)
    rows = csv_rows(read_input(path, "hardpoint table"), file)
    settings, stated, k = {}, {}, 0
    while k < len(rows) and (rows[k][1][0].lower() in ("units", "max_offset_mm")
                             or _is_setting(rows[k][1][0])):
        n, cells = rows[k]
        if len(cells) < 2 or not cells[1]:
            raise InputError(f"{cells[0]} needs a value", file=file, line=n, field=cells[0])
        if _is_setting(cells[0]):
            parse_setting(cells[0], cells[1:], file, n, stated)
        else:
            settings[cells[0].lower()] = (cells[1], n)
        k += 1
    if "units" not in settings:
        raise InputError("the unit is not given: start the table with a row 'units,mm' (or "
                         "in, m)", file=file, line=rows[0][0] if rows else 1, field="units")
    unit, n = settings["units"]
    if unit.strip().lower() not in LENGTH:
        raise InputError(f"must be one of {', '.join(LENGTH)}, got {unit!r}", file=file,
                         line=n, field="units")
    scale = LENGTH[unit.strip().lower()]
    offset = DEFAULT_MAX_OFFSET
    if "max_offset_mm" in settings:
        value, n = settings["max_offset_mm"]
        offset = check_number(value, file, n, "max_offset_mm", 0.0) * 1e-3
    if k >= len(rows) or [c.lower() for c in rows[k][1][:4]] != ["name", "x", "y", "z"]:
        raise InputError("header must be name,x,y,z (and optionally attach)", file=file,
                         line=rows[k][0] if k < len(rows) else None, field="header")
    header = [c.lower() for c in rows[k][1]]
    if header[4:] not in ([], ["attach"]):
        raise InputError(f"unknown column {header[4]!r} (known: name, x, y, z, attach)",
                         file=file, line=rows[k][0], field="header")
    points: dict = {}
    limit = COORDINATE_LIMIT_M / scale
    for n, cells in rows[k + 1:]:
        if len(cells) > len(header) or len(cells) < 4:
            raise InputError(f"expected {', '.join(header)}, got {len(cells)} fields",
                             file=file, line=n, field="row")
        name = cells[0]
        if not name:
            raise InputError("missing name", file=file, line=n, field="name")
        xyz = [check_number(c, file, n, f"{name}.{axis}", -limit, limit) * scale
               for axis, c in zip("xyz", cells[1:4])]
        attach = cells[4] if len(cells) > 4 else ""
        _add(points, file, name, xyz, attach, n, name)
    return HardpointTable(file, points, offset, stated)


def _yaml_table(path: Path) -> HardpointTable:
    doc = YamlDoc.load(path)
    top = mapping(doc, doc.data, (), ("units", "max_offset_mm", "axles", "points"),
                  ("units", "points"))
    scale = unit_factor(doc, top["units"])
    offset = (number(doc, top["max_offset_mm"], ("max_offset_mm",)) * 1e-3
              if "max_offset_mm" in top else DEFAULT_MAX_OFFSET)
    points: dict = {}
    for name, value in mapping(doc, top["points"], ("points",)).items():
        where = ("points", name)
        attach = ""
        if isinstance(value, dict):
            value = mapping(doc, value, where, ("xyz", "attach"), ("xyz",))
            attach = text(doc, value["attach"], where + ("attach",)) if "attach" in value else ""
            where_xyz, value = where + ("xyz",), value["xyz"]
        else:
            where_xyz = where
        xyz = coordinate(doc, value, where_xyz, scale)
        _add(points, doc.file, str(name), xyz, attach, doc.line(where), f"points.{name}")
    stated: dict = {}
    for axle, spec in mapping(doc, top.get("axles") or {}, ("axles",)).items():
        for key, value in mapping(doc, spec or {}, ("axles", axle)).items():
            name = f"{axle}.{key}"
            if setting_key(name) is None:
                raise doc.error(("axles", axle), "an axle is front or rear")
            parse_setting(name, value if isinstance(value, list) else [value], doc.file,
                          doc.line(("axles", axle, key)), stated)
    return HardpointTable(doc.file, points, offset, stated)


def read_hardpoint_table(path: str | Path) -> HardpointTable:
    """A CSV (``.csv``) or YAML (``.yaml``, ``.yml``) hardpoint table (module doc)."""
    path = Path(path)
    if path.suffix.lower() == ".csv":
        return _csv_table(path)
    if path.suffix.lower() in (".yaml", ".yml"):
        return _yaml_table(path)
    raise InputError("a hardpoint table is .csv or .yaml", file=str(path))


def nearest_tube(xyz: np.ndarray, nodes: Mapping[str, np.ndarray],
                 members) -> tuple[str, str, float, float]:
    """(a, b, xi, distance) of the member (pairs of node names) nearest the point."""
    a = np.array([nodes[m[0]] for m in members])
    b = np.array([nodes[m[1]] for m in members])
    d = b - a
    t = np.clip(np.einsum("ek,ek->e", xyz - a, d) / np.einsum("ek,ek->e", d, d), 0.0, 1.0)
    gap = np.linalg.norm(a + t[:, None] * d - xyz, axis=1)
    k = int(np.argmin(gap))
    return members[k][0], members[k][1], float(t[k]), float(gap[k])


def attach_node(table: HardpointTable, p: TablePoint, names: list[str],
                xyz: np.ndarray) -> str:
    """The frame node of a point's ``attach``: as written, or on the side a mirrored row is
    mirrored to, the frame node at the written node's mirror image (x, -y, z) within
    :data:`MIRROR_TOL` (a row's every column is mirrored)."""
    if p.attach not in names:
        raise InputError(f"attach names {p.attach!r}, which is not a frame node",
                         file=table.file, line=p.line, field=f"{p.name}.attach")
    if not p.flipped:
        return p.attach
    image = xyz[names.index(p.attach)] * np.array([1.0, -1.0, 1.0])
    gap = np.linalg.norm(xyz - image, axis=1)
    k = int(np.argmin(gap))
    if gap[k] > MIRROR_TOL:
        raise InputError(f"attach {p.attach!r} mirrored to corner {p.corner}: no frame node at "
                         f"its mirror image ({', '.join(f'{v * 1e3:.1f}' for v in image)}) mm "
                         f"(nearest {names[k]}, {gap[k] * 1e3:.1f} mm off); give {p.corner}'s "
                         "point in its own row with its own attach", file=table.file,
                         line=p.line, field=f"{p.name}.attach")
    return names[k]


def chassis_role(axle: str, role: str, layout: CornerLayout = CornerLayout(),
                 given=()) -> bool:
    """Whether a role is a pickup on the chassis (inboard arm points, the rocker's mount node
    or, without one, its pivot; spring mount, anti-roll bar bearing; the rear toe rod's inner
    end)."""
    return role in layout.chassis_roles(given) or (role == "TIE_ROD_INNER" and axle == "rear")


def corner_points(table: HardpointTable, corner: str, nodes: Mapping[str, np.ndarray],
                  members, layout: CornerLayout | None = CornerLayout()
                  ) -> tuple[dict, dict, dict]:
    """The corner's points (thesis names -> m), its frame-node pickups and the attachments of
    its pickups off the frame's nodes, for the axle's ``layout`` (which roles it needs; None:
    any role, only the wheel centre required: a bare frame's spider corners); the errors name
    the table's line."""
    axle = table.axle(corner)
    names = list(nodes)
    xyz_all = np.array([nodes[n] for n in names])
    points, chassis_nodes, attachments = {}, {}, {}
    given = {role for (c, role) in table.points if c == corner}
    if layout is None:
        required, allowed, layout = ("WHEEL_CENTRE",), tuple(HARDPOINTS), CornerLayout(bar="U")
    else:
        required, allowed = layout.required(given), layout.allowed(given)
    for role in HARDPOINTS:
        p = table.points.get((corner, role))
        key = hardpoint_name(axle, role)
        if p is None:
            if role in required:
                raise InputError(f"corner {corner} lacks {role} ({HARDPOINTS[role][0]}): give "
                                 f"{corner}.{role} or {axle}.{role}", file=table.file,
                                 field=f"{corner}.{role}")
            continue
        if role not in allowed:
            raise InputError(f"{corner} {role} has no place in the {axle} axle's layout: "
                             f"{layout.unused(role)}", file=table.file, line=p.line,
                             field=p.name)
        points[key] = p.xyz
        if not chassis_role(axle, role, layout, given):
            if p.attach:
                raise InputError(f"{p.name}: attach is for chassis pickups, {role} is a point "
                                 "of the suspension", file=table.file, line=p.line,
                                 field=p.name)
            continue
        if p.attach:
            node = attach_node(table, p, names, xyz_all)
            gap = float(np.linalg.norm(np.asarray(nodes[node]) - p.xyz))
            if gap <= NODE_TOL:
                chassis_nodes[key] = node
            else:
                attachments[key] = Attachment("bracket", node=node, distance=gap)
            continue
        dist = np.linalg.norm(xyz_all - p.xyz, axis=1)
        k = int(np.argmin(dist))
        if dist[k] <= NODE_TOL:
            chassis_nodes[key] = names[k]
            points[key] = np.asarray(nodes[names[k]], float)
            continue
        a, b, xi, gap = nearest_tube(p.xyz, nodes, members)
        if gap > table.max_offset:
            raise InputError(f"{corner} {role} is {gap * 1e3:.1f} mm from the nearest tube "
                             f"{a}-{b}, more than max_offset_mm = {table.max_offset * 1e3:g}: "
                             "move it, raise max_offset_mm, or attach it to a frame node",
                             file=table.file, line=p.line, field=p.name)
        attachments[key] = Attachment("tube", a=a, b=b, xi=xi, distance=gap)
    if not AXLE_PREFIX.get(axle):
        raise InputError(f"corner {corner}: unknown axle {axle}", file=table.file)
    if layout is not None:
        _one_anchor_per_pivot(table, corner, chassis_nodes, attachments)
    return points, chassis_nodes, attachments


def _one_anchor_per_pivot(table: HardpointTable, corner: str, chassis_nodes: dict,
                          attachments: dict) -> None:
    """Refuse a wishbone whose two inboard pivots hold on to one frame node (the node, a
    bracket's node, the nearer end of a tube): the multibody model would join one rigid
    wishbone twice to one anchor, two redundant constraints (its settle does not converge)."""
    axle = table.axle(corner)

    def anchor(role):
        key = hardpoint_name(axle, role)
        if key in chassis_nodes:
            return chassis_nodes[key], f"frame node {chassis_nodes[key]}"
        return attachments[key].anchor, attachments[key].describe()

    for arm, (fore, aft) in (("UCA", ("UCAF", "UCAA")), ("LCA", ("LCAF", "LCAA"))):
        (a, how_a), (b, how_b) = anchor(fore), anchor(aft)
        if a != b:
            continue
        first, second = sorted((table.points[(corner, r)] for r in (fore, aft)),
                               key=lambda p: p.line)
        joints = " and ".join(f"{corner}.{arm}.{hardpoint_name(axle, r)}" for r in (fore, aft))
        raise InputError(f"corner {corner}: the joints {joints} (the "
                         f"{'upper' if arm == 'UCA' else 'lower'} wishbone's inboard pivots, "
                         f"{how_a}; {how_b}) both hold on to frame node {a}: redundant "
                         "constraints on one node (the multibody settle cannot converge); give "
                         f"one pivot another node (attach:, or a frame node of its own; "
                         f"{first.name!r} is line {first.line})", file=table.file,
                         line=second.line, field=second.name)
