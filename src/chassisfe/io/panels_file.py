"""``panels:`` of vehicle.yaml (docs/panels.md): each panel checked into a
:class:`~chassisfe.model.panels.PanelSpec` (a one-line InputError naming vehicle.yaml, the line
and the field otherwise). A panel is a four-sided patch outlined by four chassis nodes, or a
*loft* between two open polylines of chassis nodes (the thesis's top panel, Fig. 3.4).
"""

from __future__ import annotations

import math

import numpy as np

from ..errors import InputError
from ..model.frame import Frame
from ..model.geometry import quad_fault, strip_corners
from ..model.layup import (DEFAULT_CORE_MATERIAL, DEFAULT_PLY_MATERIAL, DEFAULT_PLY_THICKNESS,
                           Layup, lookup_material, parse_layup)
from ..model.panels import PanelSpec

MM = 1e-3
DEFAULT_ELEMENT_SIZE = 25 * MM
PANEL_KEYS = ("outline", "loft", "layup", "ply", "ply_thickness_mm", "core",
              "element_size_mm", "material_axis", "description")


def _positive_mm(spec: dict, key: str, default: float, error, name: str) -> float:
    value = spec.get(key, default)
    try:
        value = float(value)
    except (TypeError, ValueError):
        raise error(f"not a number: {value!r}", "panels", name, key) from None
    if not (value > 0 and math.isfinite(value)):
        raise error(f"must be positive, got {value:g}", "panels", name, key)
    return value * MM


def _node_list(value, error, name: str, *key) -> tuple[str, ...]:
    if not isinstance(value, (list, tuple)) or not all(isinstance(v, (str, int)) for v in value):
        raise error(f"expected a list of node names, got {value!r}", "panels", name, *key)
    return tuple(str(v) for v in value)


def read_panel(frame: Frame, panels: dict, name: str, error) -> PanelSpec:
    """The panel ``name`` of the raw ``panels:`` mapping, checked against ``frame`` (its nodes
    and materials); ``error(message, *path)`` makes the one-line InputError."""
    spec = panels.get(name)
    if not isinstance(spec, dict):
        raise error("expected a mapping (outline or loft, layup, ...)", "panels", name)
    unknown = [k for k in spec if k not in PANEL_KEYS]
    if unknown:
        raise error(f"unknown key (known: {', '.join(PANEL_KEYS)})", "panels", name, unknown[0])
    sides = _read_sides(frame, spec, error, name)
    size = _positive_mm(spec, "element_size_mm", DEFAULT_ELEMENT_SIZE / MM, error, name)
    where = error("", "panels", name)
    return PanelSpec(name, sides[0], sides[1], _read_layup(frame, spec, error, name), size,
                     _read_axis(spec, error, name), (where.file or "", where.line))


def parse_panels(frame: Frame, panels: dict, names=None, file: str | None = None
                 ) -> tuple[PanelSpec, ...]:
    """The panels ``names`` (default: all) of a ``panels:`` mapping built in Python, checked
    against ``frame``; errors name ``file`` (if any) and the field."""
    def error(message, *path):
        return InputError(message, file=file, field=".".join(str(p) for p in path))
    return tuple(read_panel(frame, panels, n, error) for n in (names or panels))


def variant_panels(frame: Frame, panels: dict, names, variant: str, error
                   ) -> tuple[PanelSpec, ...]:
    """The checked panels ``names`` a variant adds, on that variant's frame."""
    specs = []
    for name in names:
        if name not in panels:
            raise error(f"panel {name!r} is not defined under panels "
                        f"(have: {', '.join(panels) or 'none'})", "variants", variant, "panels")
        specs.append(read_panel(frame, panels, name, error))
    return tuple(specs)


def _read_sides(frame: Frame, spec: dict, error, name: str):
    """The loft's two polylines (an outline a, b, c, d is the loft from [a, b] to [d, c])."""
    if ("outline" in spec) == ("loft" in spec):
        raise error("give either outline (four nodes) or loft (from, to)", "panels", name)
    polylines: tuple[tuple[str, ...], ...]
    sides: tuple[tuple[str, ...], ...]
    if "outline" in spec:
        where = ("outline",)
        outline = _node_list(spec["outline"], error, name, *where)
        if len(outline) != 4:
            raise error(f"an outline has four nodes, got {len(outline)}", "panels", name, *where)
        polylines, sides = (outline,), ((outline[0], outline[1]), (outline[3], outline[2]))
    else:
        where, loft = ("loft",), spec["loft"]
        if not isinstance(loft, dict) or set(loft) != {"from", "to"}:
            raise error("a loft is {from: [nodes], to: [nodes]}", "panels", name, *where)
        sides = polylines = tuple(_node_list(loft[k], error, name, "loft", k)
                                  for k in ("from", "to"))
        if len(sides[0]) != len(sides[1]):
            raise error(f"from has {len(sides[0])} nodes but to has {len(sides[1])}; a loft "
                        "joins outlines of the same length", "panels", name, *where)
        if len(sides[0]) < 2:
            raise error("each outline of a loft needs at least two nodes", "panels", name,
                        *where)
    for line in polylines:
        twice = sorted({n for n in line if line.count(n) > 1})
        if twice:
            raise error(f"node {twice[0]} appears twice", "panels", name, *where)
    for node in sides[0] + sides[1]:
        if not frame.has_node(node):
            raise error(f"node {node!r} is not in the node file", "panels", name, *where)
    _check_strips(strip_corners(frame.position, sides), sides, error, name, where)
    return sides


def _read_layup(frame: Frame, spec: dict, error, name: str) -> Layup:
    """The layup string with its ply and core materials (library or the vehicle's own)."""
    if "layup" not in spec:
        raise error("missing", "panels", name, "layup")
    materials = dict(frame.materials)
    ply, core = (str(spec.get(k, d)) for k, d in (("ply", DEFAULT_PLY_MATERIAL),
                                                   ("core", DEFAULT_CORE_MATERIAL)))
    for key, value in (("ply", ply), ("core", core)):
        try:
            lookup_material(value, materials, f"{key} material")
        except InputError as exc:
            raise error(exc.detail, "panels", name, key) from None
    thickness = _positive_mm(spec, "ply_thickness_mm", DEFAULT_PLY_THICKNESS / MM, error, name)
    try:
        layup = parse_layup(str(spec["layup"]), ply, thickness, core, materials)
    except InputError as exc:
        raise error(exc.detail, "panels", name, "layup") from None
    if not len(layup):
        raise error("layup has no plies", "panels", name, "layup")
    for key, value in (("ply", ply), ("core", core)):    # a panel's mass needs every density
        if lookup_material(value, materials).rho is None:
            raise error(f"{key} material {value!r} has no density", "panels", name, key)
    return layup


def _read_axis(spec: dict, error, name: str):
    """The direction ply angles are measured from (None: Abaqus's default, fe/shell.py)."""
    axis = spec.get("material_axis")
    if axis is None:
        return None
    try:
        axis = tuple(float(v) for v in axis)
    except (TypeError, ValueError):
        axis = ()
    if len(axis) != 3 or not np.linalg.norm(axis) > 0:
        raise error("expected a non-zero direction [x, y, z]", "panels", name, "material_axis")
    return axis


def _check_strips(corners: np.ndarray, sides, error, name: str, where) -> None:
    """Each strip must be a proper quad: no repeated corners, no crossing or reflex corner."""
    a, b = sides
    for k, x in enumerate(corners):
        fault = quad_fault(x, (a[k], a[k + 1], b[k + 1], b[k]))
        if fault:
            what = "the outline" if where == ("outline",) else f"strip {k + 1} of the loft"
            raise error(f"{what} is not a proper quad, {fault}", "panels", name, *where)


