"""The axle blocks ``chassisfe new`` writes into suspension.yaml from a hardpoint table
(docs/hardpoints.md, "Layouts in the table"): what the table states (io/table_layout.py) is
left to the table, which the reader fills in; what it leaves out is inferred from the
geometry and written, each inference a note (a comment in suspension.yaml, a line of new's
report):

- the rod's member (``rod_on``): the body its outboard end lies nearest to (the upright's
  triangles UBJ-LBJ-WHEEL_CENTRE and UBJ-LBJ-TIE_ROD_UPRIGHT, each wishbone's pivots and
  ball joint); ``rod``: push if its inboard end lies higher (SAE z down), else pull;
- a direct-acting spring (no rod): on the wishbone its moving end lies nearest to;
- the rocker's axis, when no ROCKER_MOUNT or ROCKER_AXIS gives it: the normal of the rocker's
  plane (its pivot, the rod's and the spring's ends);
- an anti-roll bar (U, or T with ARB_JUNCTION) and a heave spring: on the body (rocker or a
  wishbone) their end lies nearest to;
- the tyre's radius: the wheel centre's height over GROUND when given.
"""

from __future__ import annotations

import numpy as np

from ..errors import InputError
from ..model.layouts import LOWER, ROCKER, UPPER, UPRIGHT
from .hardpoint_table import HardpointTable

TRIANGLES = {UPRIGHT: (("UBJ", "LBJ", "WHEEL_CENTRE"), ("UBJ", "LBJ", "TIE_ROD_UPRIGHT")),
             LOWER: (("LCAF", "LCAA", "LBJ"),), UPPER: (("UCAF", "UCAA", "UBJ"),),
             ROCKER: (("ROCKER_PIVOT", "PULLROD_ROCKER", "SPRING_ROCKER"),)}


def _segment(p, a, b) -> float:
    d = b - a
    t = np.clip(np.dot(p - a, d) / np.dot(d, d), 0.0, 1.0) if np.dot(d, d) > 0 else 0.0
    return float(np.linalg.norm(a + t * d - p))


def triangle_distance(p, a, b, c) -> float:
    """The distance (m) of point ``p`` from the triangle ``a b c``."""
    p, a, b, c = (np.asarray(x, float) for x in (p, a, b, c))
    A = np.array([b - a, c - a]).T
    if np.linalg.matrix_rank(A) == 2:
        s, t = np.linalg.lstsq(A, p - a, rcond=None)[0]
        if s >= 0 and t >= 0 and s + t <= 1:
            return float(np.linalg.norm(a + A @ (s, t) - p))
    return min(_segment(p, a, b), _segment(p, b, c), _segment(p, c, a))


def rocker_distance(p, pivot, a, b) -> float:
    """The distance (m) of ``p`` from a rocker: a disc in its plane (``pivot``, ``a``, ``b``)
    about its pivot, of 1.5 times its longer arm (a drop link's end may lie off the triangle
    of its pivot, rod end and spring end)."""
    p, pivot, a, b = (np.asarray(x, float) for x in (p, pivot, a, b))
    n = np.cross(a - pivot, b - pivot)
    if not np.linalg.norm(n) > 0:
        return min(_segment(p, pivot, a), _segment(p, pivot, b))
    n = n / np.linalg.norm(n)
    r = p - pivot
    h = float(r @ n)
    radial = float(np.linalg.norm(r - h * n))
    reach = 1.5 * max(np.linalg.norm(a - pivot), np.linalg.norm(b - pivot))
    return float(np.hypot(h, max(radial - reach, 0.0)))


def _body_distance(point, points: dict, body: str) -> float | None:
    tris = [tri for tri in TRIANGLES[body] if all(r in points for r in tri)]
    if not tris:
        return None
    if body == ROCKER:
        return rocker_distance(point, *(points[r] for r in tris[0]))
    return min(triangle_distance(point, *(points[r] for r in tri)) for tri in tris)


def nearest_body(point, points: dict, bodies) -> tuple[str, dict[str, float]]:
    """The body of ``bodies`` ``point`` lies nearest to (each wishbone its triangle of pivots
    and ball joint, the upright its two triangles, the rocker its disc), and every distance."""
    gaps = {body: _body_distance(point, points, body) for body in bodies}
    gaps = {b: g for b, g in gaps.items() if g is not None}
    return min(gaps, key=gaps.get), gaps


def _why(role: str, body: str, gaps: dict) -> str:
    others = ", ".join(f"{b} {g * 1e3:.1f}" for b, g in gaps.items() if b != body)
    return f"{role} lies {gaps[body] * 1e3:.1f} mm from the {body} ({others} mm)"


def rocker_normal(points: dict, side: int, table: str, axle: str) -> list[float]:
    """The normal of the rocker's plane (pivot, rod end, spring end), for the left corner."""
    p, a, b = (points[r] for r in ("ROCKER_PIVOT", "PULLROD_ROCKER", "SPRING_ROCKER"))
    n = np.cross(a - p, b - p)
    if not np.linalg.norm(n) > 1e-6 * np.linalg.norm(a - p) * np.linalg.norm(b - p):
        raise InputError("the rocker's pivot, rod end and spring end lie on one line, so its "
                         f"axis cannot be inferred: state {axle}.rocker_axis (or give "
                         f"{axle}.ROCKER_AXIS)", file=table, field=f"{axle}.rocker_axis")
    n = n / np.linalg.norm(n)
    n = n * np.sign(n[np.argmax(np.abs(n))])
    if side > 0:
        n = n * np.array([1.0, -1.0, 1.0])
    return [round(float(v), 6) + 0.0 for v in n]


def axle_layout(table: HardpointTable, axle: str) -> tuple[dict, list[str]]:
    """The axle's ``layout``, ``anti_roll_bar``, ``heave_spring`` and ``tyre`` keys for
    suspension.yaml (what the table states left out) and the notes of what was inferred."""
    stated = table.layout.get(axle, {})
    corners = [c for c in table.corners() if table.axle(c) == axle]
    corner = next((c for c in corners if c[0] == "L"), corners[0])
    side = -1 if corner[0] == "L" else 1
    points = {role: p.xyz for (c, role), p in table.points.items() if c == corner}
    out, notes = {"layout": {}}, []

    def note(key, value, why):
        notes.append(f"{axle}.{key} {value}: {why}")

    for key, s in stated.items():
        note(key, s.value, f"stated in the table (line {s.line})")
    spring_on = stated["spring_on"].value if "spring_on" in stated else None
    has_rod = "PULLROD_UPRIGHT" in points
    if spring_on is None and not has_rod and "SPRING_ROCKER" in points:
        spring_on, gaps = nearest_body(points["SPRING_ROCKER"], points, (LOWER, UPPER))
        out["layout"]["spring_on"] = spring_on
        note("spring_on", spring_on, "no rod in the table: a direct-acting spring; "
             + _why("SPRING_ROCKER", spring_on, gaps))
    rocker = spring_on in (None, ROCKER)
    if rocker and has_rod:
        if "rod_on" not in stated:
            body, gaps = nearest_body(points["PULLROD_UPRIGHT"], points, (UPRIGHT, LOWER, UPPER))
            out["layout"]["rod_on"] = body
            note("rod_on", body, _why("PULLROD_UPRIGHT", body, gaps))
        if "rod" not in stated and "PULLROD_ROCKER" in points:
            rod = "push" if points["PULLROD_ROCKER"][2] < points["PULLROD_UPRIGHT"][2] else "pull"
            out["layout"]["rod"] = rod
            note("rod", rod, f"its inboard end lies {'above' if rod == 'push' else 'below'} "
                 "its outboard end")
        axis_given = any(r in points for r in ("ROCKER_MOUNT", "ROCKER_AXIS"))
        if not axis_given and "rocker_axis" not in stated and all(
                r in points for r in TRIANGLES[ROCKER][0]):
            axis = rocker_normal(points, side, table.file, axle)
            out["layout"]["rocker_axis"] = axis
            note("rocker_axis", axis, "the normal of the rocker's plane (pivot, rod end, "
                 "spring end), left side")
    links = ((ROCKER,) if rocker else ()) + (LOWER, UPPER)
    if "ARB_LINK" in points:
        bar = {"type": "T" if "ARB_JUNCTION" in points else "U", "rate_nm_per_deg": 3.0}
        if "arb_links_to" not in stated:
            bar["links_to"], gaps = nearest_body(points["ARB_LINK"], points, links)
            note("anti_roll_bar.links_to", bar["links_to"],
                 _why("ARB_LINK", bar["links_to"], gaps))
        out["anti_roll_bar"] = bar
    if "HEAVE_SPRING" in points:
        heave = {"stiffness_n_per_mm": 30.0}
        if "heave_on" not in stated:
            heave["on"], gaps = nearest_body(points["HEAVE_SPRING"], points, links)
            note("heave_spring.on", heave["on"], _why("HEAVE_SPRING", heave["on"], gaps))
        out["heave_spring"] = heave
    if "tyre_radius_mm" not in stated:
        ground = [table.points[(c, "GROUND")].xyz[2] - table.points[(c, "WHEEL_CENTRE")].xyz[2]
                  for c in corners if (c, "GROUND") in table.points
                  and (c, "WHEEL_CENTRE") in table.points]
        if ground:
            out["tyre_radius_mm"] = round(float(np.mean(ground)) * 1e3, 3)
            note("tyre_radius_mm", out["tyre_radius_mm"], "the wheel centre's height over "
                 "GROUND")
        else:
            out["tyre_radius_mm"] = 254.0
            note("tyre_radius_mm", 254.0, f"a placeholder (the table gives no GROUND and no "
                 f"{axle}.tyre_radius_mm): EDIT")
    if not out["layout"]:
        del out["layout"]
    return out, notes
