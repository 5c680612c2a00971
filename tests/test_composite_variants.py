"""The composite variants of examples/fsae2012 (thesis 3.3.2): C2012, Attached, Semi-monocoque.

What is checked, independently of chassisfe's readers and mass sums where it can be:

- the layups are the thesis's (3.3.2), the panels are flat and bounded by tubes (or by an
  edge of another panel of the variant, or the cockpit opening where the side impact tubes
  went);
- every variant loads and has exactly 6 free-free rigid-body modes;
- its mass is the tubes' rho A L (without the removed groups) plus each panel's areal mass
  (plies x 0.127 mm x 1600 kg/m^3 + core x 64 kg/m^3, thesis Appendix A) times its area;
- the direction of thesis 4.4 and Table 5.6: the composite floor (C2012) changes the
  torsion frequency little because it adds stiffness and mass in proportion; Attached and
  Semi-monocoque twist less than Base everywhere forward of the main hoop, are stiffer in
  torsion than C2012, and the Semi-monocoque's closed front is the stiffest;
- what this representative frame does *not* reproduce (thesis: torsion +42 % and +53 %),
  kept as strict xfails, and the reason shown by a physics check: the sandwich Side Driver
  panel is a weak replacement for the triangulated steel side impact truss once the upper
  side impact tube, its chord along the cockpit opening, is gone (README.md).
"""

from __future__ import annotations

import dataclasses
import math
import re
from pathlib import Path

import numpy as np
import pytest
import yaml

from chassisfe.analyses.statics import twist
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.io.vehicle_folder import load_vehicle

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "fsae2012"
INCH = 0.0254
STEEL_RHO = 7860.0          # kg/m^3, Table A.3
PLY_RHO = 1600.0            # AS4/3501-6, Table A.1: 1.6e-6 kg/mm^3
CORE_RHO = 64.0             # Hexcel A1-64, Table A.2: 6.4e-8 kg/mm^3
PLY_MM = 0.127
COMPOSITES = ("c2012", "attached", "semimonocoque")
LOADS = np.array([300.0, 600.0])

# thesis 3.3.2, by panel role (the Semi-monocoque's side and top panels are several flat pieces)
THESIS_LAYUPS = {
    "c2012": {"floor_driver": "[45/-45/0/90/45/-45/0/90/c12.7]_S",
              "floor_feet": "[45/-45/0/90/45/-45/c12.7]_S"},
    "attached": {"floor_driver": "[45/-45/0/45/-45/0/90/0/c12.7]_S",
                 "floor_feet": "[45/-45/0/45/-45/0/90/0/c6.35]_S",
                 "side_driver": "[0/45/-45/45/-45/0/90/0/0/c12.7]_S",
                 "firewall": "[45/-45/0/45/-45/90/0/90/c12.7]_S",
                 "top_panel": "[45/-45/45/-45/0/0/0/c6.35]_S"},
}
THESIS_LAYUPS["semimonocoque"] = dict(THESIS_LAYUPS["attached"],
                                      side_suspension="[0/45/-45/45/-45/0/90/0/0/c12.7]_S")


# --- independent readers (Appendix B, Figs. B.1 and B.2) ----------------------------------

def _read_nodes(path: Path) -> dict[str, np.ndarray]:
    nodes, current, count = {}, None, 0
    for line in path.read_text().splitlines():
        line = line.strip()
        if line.startswith("**"):
            m = re.search(r"name=(\w+)\s*$", line)
            if m:
                current, count = m.group(1), 0
        elif line:
            count += 1
            nodes[f"{current}{count}"] = np.array([float(v) for v in line.split(",")]) * INCH
    return nodes


def _read_lines(path: Path) -> list[tuple[str, str, str, str]]:
    members, group = [], None
    for line in path.read_text().splitlines():
        line = line.strip()
        if line.startswith("**"):
            m = re.search(r"name=(\w+)\s*$", line)
            if m:
                group = m.group(1)
        elif line:
            sa, ia, sb, ib, key = (p.strip() for p in line.split(","))
            members.append((f"{sa}{ia}", f"{sb}{ib}", key, group))
    return members


def _tube_area(key: str) -> float:
    od, wall = int(key[:-3]) / 1000 * INCH, int(key[-3:]) / 1000 * INCH
    return math.pi / 4 * (od ** 2 - (od - 2 * wall) ** 2)


def _areal_mass(layup: str) -> float:
    """kg/m^2 of a thesis layup string: each angle a ply, 'cX' an X mm core; _S mirrors the
    plies about the core (which appears once)."""
    m = re.fullmatch(r"\[(.*)\](_S)?", layup.replace(" ", ""))
    items = m.group(1).split("/")
    plies = [i for i in items if not i.startswith("c")]
    core_mm = sum(float(i[1:]) for i in items if i.startswith("c"))
    n = len(plies) * (2 if m.group(2) else 1)
    return n * PLY_MM * 1e-3 * PLY_RHO + core_mm * 1e-3 * CORE_RHO


def _strips(panel: dict) -> list[tuple[str, str, str, str]]:
    if "outline" in panel:
        return [tuple(panel["outline"])]
    a, b = panel["loft"]["from"], panel["loft"]["to"]
    return [(a[k], a[k + 1], b[k + 1], b[k]) for k in range(len(a) - 1)]


def _edges(panel: dict) -> list[tuple[str, str]]:
    """The boundary of a panel (an outline's four sides; a loft's two polylines and ends)."""
    if "outline" in panel:
        o = panel["outline"]
        return [(o[k], o[(k + 1) % 4]) for k in range(4)]
    a, b = panel["loft"]["from"], panel["loft"]["to"]
    return ([(a[k], a[k + 1]) for k in range(len(a) - 1)]
            + [(b[k], b[k + 1]) for k in range(len(b) - 1)] + [(a[0], b[0]), (a[-1], b[-1])])


@pytest.fixture(scope="module")
def spec():
    return yaml.safe_load((EXAMPLE / "vehicle.yaml").read_text())


def _geometry(spec, variant):
    """Nodes, members (removed groups left out) and panels of a variant, read directly."""
    v = spec["variants"].get(variant, {})
    nodes = _read_nodes(EXAMPLE / v.get("nodes", spec["nodes"]))
    removed = set(v.get("remove_groups", []))
    members = [m for m in _read_lines(EXAMPLE / v.get("lines", spec["lines"]))
               if m[3] not in removed]
    return nodes, members, {n: spec["panels"][n] for n in v.get("panels", [])}


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def results(vehicle):
    """Free-free modes and the static twist (Table 4.1 loads, rigid spider) of each model."""
    out = {}
    for name in ("base", *COMPOSITES):
        v = vehicle.with_variant(name)
        out[name] = run_free_free(v, 8), twist.run(v, LOADS, "spider")
    return out


# --- the models -------------------------------------------------------------------------

@pytest.mark.parametrize("variant", COMPOSITES)
def test_layups_are_the_thesis_layups(spec, variant):
    _, _, panels = _geometry(spec, variant)
    roles = set()
    for name, panel in panels.items():
        role = next(r for r in THESIS_LAYUPS[variant] if name.startswith(r))
        roles.add(role)
        assert panel["layup"] == THESIS_LAYUPS[variant][role], name
        assert (panel["ply"], panel["ply_thickness_mm"], panel["core"]) == (
            "AS4-3501-6", PLY_MM, "HEXCEL-A1-64"), name
        assert 40 <= panel["element_size_mm"] <= 60, name
    assert roles == set(THESIS_LAYUPS[variant])     # every panel of 3.3.2 is there


def _on_tubes(a, b, nodes, members) -> bool:
    """Whether members collinear with the segment a-b cover all of it."""
    pa, pb = nodes[a], nodes[b]
    d = pb - pa
    length = np.linalg.norm(d)
    spans = []
    for m, n, _, _ in members:
        t = [np.dot(nodes[k] - pa, d) / length ** 2 for k in (m, n)]
        off = [np.linalg.norm(nodes[k] - pa - tk * d) for k, tk in zip((m, n), t)]
        if max(off) < 1e-7 and min(t) > -1e-9 and max(t) < 1 + 1e-9:
            spans.append(sorted(t))
    reach = 0.0
    for lo, hi in sorted(spans):
        if lo > reach + 1e-9:
            return False
        reach = max(reach, hi)
    return reach > 1 - 1e-9


@pytest.mark.parametrize("variant", COMPOSITES)
def test_panels_are_flat_and_bounded_by_tubes(spec, variant):
    nodes, members, panels = _geometry(spec, variant)
    edges = {name: _edges(p) for name, p in panels.items()}
    opening = {frozenset(e) for e in (("MH3", "FH3"), ("MH4", "FH4"))}  # cockpit opening
    removed = set(spec["variants"][variant].get("remove_groups", []))
    for name, panel in panels.items():
        for strip in _strips(panel):
            x = np.array([nodes[n] for n in strip])
            normal = np.cross(x[2] - x[0], x[3] - x[1])
            normal /= np.linalg.norm(normal)
            assert np.abs((x - x.mean(axis=0)) @ normal).max() < 1e-8, (name, strip)
        for a, b in edges[name]:
            shared = any({a, b} == set(e) for other, es in edges.items() if other != name
                         for e in es)
            free_ok = "SIM_UPPER" in removed and frozenset((a, b)) in opening
            assert _on_tubes(a, b, nodes, members) or shared or free_ok, (name, a, b)


@pytest.mark.slow
@pytest.mark.parametrize("variant", COMPOSITES)
def test_each_variant_has_six_rigid_body_modes(results, variant):
    study, _ = results[variant]
    assert study.modes.n_rigid == 6
    assert study.frequencies_hz[0] > 30.0
    # no node hangs free: every frame node (CK3, CK4 lost their tubes) is in a beam or shell
    model = study.chassis.model
    used = np.unique(np.concatenate([np.ravel(getattr(b, "quads", getattr(b, "nodes", [])))
                                     for b in model.blocks]))
    assert set(used) >= set(range(model.n_nodes)), [model.labels[i] for i in
                                                      sorted(set(range(model.n_nodes)) - set(used))]


@pytest.mark.slow
@pytest.mark.parametrize("variant", COMPOSITES)
def test_mass_is_frame_plus_panels_minus_removed_tubes(spec, results, variant):
    nodes, members, panels = _geometry(spec, variant)
    tubes = sum(STEEL_RHO * _tube_area(key) * np.linalg.norm(nodes[b] - nodes[a])
                for a, b, key, _ in members)
    composite = 0.0
    for panel in panels.values():
        area = sum(0.5 * np.linalg.norm(np.cross(nodes[c] - nodes[a], nodes[d] - nodes[b]))
                   for a, b, c, d in _strips(panel))           # flat quads
        composite += _areal_mass(panel["layup"]) * area
    study, twisted = results[variant]
    assert study.mass_kg == pytest.approx(tubes + composite, rel=1e-9)
    assert twisted.mass_kg == pytest.approx(study.mass_kg, rel=1e-12)
    if variant != "semimonocoque":   # same geometry as Base: base + panels - removed tubes
        base_nodes, base_members, _ = _geometry(spec, "base")
        removed = set(spec["variants"][variant].get("remove_groups", []))
        gone = sum(STEEL_RHO * _tube_area(key) * np.linalg.norm(base_nodes[b] - base_nodes[a])
                   for a, b, key, g in base_members if g in removed)
        assert study.mass_kg == pytest.approx(results["base"][0].mass_kg + composite - gone,
                                              rel=1e-9)


# --- the direction of thesis 4.4 and Table 5.6 ------------------------------------------

def _first_torsion(results, name):
    return results[name][0].first["torsion"][1]


def _stiffness(results, name):
    return results[name][1].stiffness_nm_per_deg


@pytest.mark.slow
def test_c2012_floor_changes_torsion_little(results):
    # Table 5.6: 53.0 -> 55.1 Hz; the floor adds stiffness and mass in proportion
    assert _first_torsion(results, "c2012") == pytest.approx(_first_torsion(results, "base"),
                                                             rel=0.10)
    base, c2012 = results["base"], results["c2012"]
    assert c2012[0].mass_kg > base[0].mass_kg and _stiffness(results, "c2012") > _stiffness(
        results, "base")
    ratio = (_stiffness(results, "c2012") / c2012[0].mass_kg) / (
        _stiffness(results, "base") / base[0].mass_kg)
    assert ratio == pytest.approx(1.0, abs=0.15)


@pytest.mark.slow
def test_attached_and_semimonocoque_are_stiffer_in_torsion(results):
    k = {n: _stiffness(results, n) for n in ("base", *COMPOSITES)}
    assert k["base"] < k["c2012"] < k["attached"] < k["semimonocoque"]
    assert k["semimonocoque"] > 1.5 * k["base"]          # the closed front (4.4)
    for name in ("attached", "semimonocoque"):
        # Figs. 4.8, 4.9: the gains start in the cockpit; every station forward of the main
        # hoop twists less than on Base
        base, comp = results["base"][1], results[name][1]
        forward = np.asarray(base.station_x) >= base.station_x[base.stations.index("MH")]
        assert np.all(np.abs(comp.angle_deg[forward, -1]) < np.abs(base.angle_deg[forward, -1]))


THESIS_GAP = ("not reproduced by this representative frame: without the side impact tubes the "
              "Side Driver sandwich, free along the cockpit opening, is a weaker side wall "
              "than the steel truss, and the floor and firewall panels cover areas the frame "
              "already triangulates, adding mass (README.md, Composite variants)")


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=THESIS_GAP)
@pytest.mark.parametrize("variant", ("attached", "semimonocoque"))
def test_thesis_torsion_frequency_gain(results, variant):
    # Table 5.6: 75.0 and 81.2 Hz against 53.0 Hz, at similar mass
    assert _first_torsion(results, variant) > 1.2 * _first_torsion(results, "base")


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason=THESIS_GAP)
def test_thesis_twist_gain_attached(results):
    assert _stiffness(results, "attached") > 1.5 * _stiffness(results, "base")


@pytest.mark.slow
def test_side_driver_needs_a_chord_along_the_cockpit_opening(vehicle, results):
    """Why Attached gains little: keep the upper side impact tubes (the side panel's chord
    along the cockpit opening) and the cockpit bays become much stiffer."""
    attached = vehicle.variants["attached"]
    chord = dataclasses.replace(attached, name="attached_chord", remove_groups=tuple(
        g for g in attached.remove_groups if g != "SIM_UPPER"))
    v = dataclasses.replace(vehicle, variants={**vehicle.variants, chord.name: chord})
    with_chord = twist.run(v.with_variant(chord.name), LOADS, "spider")
    bays = results["attached"][1].bay_stiffness_nm_per_deg
    cockpit = [with_chord.stations.index(s) for s in ("FH", "COCKPIT")]
    assert np.all(with_chord.bay_stiffness_nm_per_deg[cockpit] > 1.2 * bays[cockpit])
    assert with_chord.stiffness_nm_per_deg > 1.15 * _stiffness(results, "attached")
