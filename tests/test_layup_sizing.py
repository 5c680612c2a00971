"""Layups as design variables (docs/optimisation.md, "Layups"): the stacking-sequence
generator and each layup rule, the CLT coefficients against the laminate and the shells,
and the panel sensitivities against central differences on the example."""

from __future__ import annotations

import itertools
from dataclasses import replace

import numpy as np
import pytest
import scipy.sparse as sp
from sensitivities import RESPONSES, central_differences

from chassisfe.analyses.design import sizing_panels as panels
from chassisfe.analyses.design.discrete import DiscreteDesigns, layup_ok, round_up
from chassisfe.analyses.design.esl import load_change
from chassisfe.analyses.design.optimise import ChassisProblem, TargetValues
from chassisfe.errors import InputError
from chassisfe.fe.laminate import build_laminate
from chassisfe.fe.shell import ShellBlock, mesh_patch
from chassisfe.io.design_file import parse_design
from chassisfe.model.design import PanelGroup
from chassisfe.model.layup import parse_layup
from chassisfe.model.loadcases import LoadCase
from chassisfe.model.stacking import (PlyCounts, face_sequence, laminate_angles, layup_text,
                                      layup_violations, possible)


# --- the stacking-sequence generator and the rules ----------------------------------------

def _run_length(angles):
    best = run = 1
    for a, b in zip(angles, angles[1:]):
        run = run + 1 if a == b else 1
        best = max(best, run)
    return best


def test_every_generated_face_obeys_every_rule():
    """All counts of one face up to 12 per family whose runs can be broken: the laminate is
    symmetric, balanced, within 4 equal plies in a row, and keeps each family's count."""
    tried = 0
    for n0, k45, n90 in itertools.product(range(0, 13), range(0, 7), range(0, 13)):
        counts = PlyCounts(n0, 2 * k45, n90)
        if counts.total == 0 or not possible(counts):
            continue
        face = face_sequence(counts)
        tried += 1
        full = laminate_angles(face)
        assert full == tuple(reversed(full))
        assert sum(a == 45 for a in full) == sum(a == -45 for a in full)
        assert _run_length(face) <= 4
        assert (face.count(0.0), face.count(45.0) + face.count(-45.0), face.count(90.0)) == \
            (n0, 2 * k45, n90)
        rules = layup_violations(full, min_fraction=0.0)
        assert rules == [], (counts, face, rules)
    assert tried > 500


def test_impossible_counts_are_refused():
    assert not possible(PlyCounts(9, 0, 1))            # 9 zeros need 2 breaks, 1 given
    assert possible(PlyCounts(8, 0, 1))                # 0000 90 0000
    with pytest.raises(ValueError, match="runs"):
        face_sequence(PlyCounts(9, 0, 1))
    with pytest.raises(ValueError, match="balanced"):
        face_sequence(PlyCounts(2, 3, 1))


@pytest.mark.parametrize("angles, broken", [
    ((45, -45, 0, 90, 90, 0, -45, 45), None),
    ((45, -45, 0, 90, 0, 90, -45, 45), "not symmetric"),
    ((45, 45, 0, 90, 90, 0, 45, 45), "not balanced"),
    ((45, -45, 0, 0, 0, 0, -45, 45), "family 90 has 0"),
    ((0, 0, 0, 0, 0, 45, -45, 90, 90, -45, 45, 0, 0, 0, 0, 0), "more than 4 plies at 0"),
    ((30, -30, 0, 90, 90, 0, -30, 30), "outside the 0, +-45, 90"),
])
def test_each_rule_is_detected(angles, broken):
    found = layup_violations(tuple(float(a) for a in angles))
    if broken is None:
        assert found == []
    else:
        assert any(broken in f for f in found), found


def test_the_core_breaks_a_run_and_the_text_round_trips():
    face = face_sequence(PlyCounts(4, 2, 1))
    text = layup_text(face, 12.7)
    layup = parse_layup(text)
    plies = [p.angle_deg for p in layup.plies]
    core = len(plies) // 2
    assert layup.plies[core].thickness_m == pytest.approx(12.7e-3)
    assert tuple(plies[:core] + plies[core + 1:]) == laminate_angles(face)
    # four zeros each side of the core are two runs of four, not one of eight
    assert layup_violations((0.0,) * 4 + (45.0, -45.0, 90.0, 90.0, -45.0, 45.0) + (0.0,) * 4
                            ) == []


def test_layup_ok_applies_the_fraction_and_the_bounds():
    grp = PanelGroup("G", ("p",), (6.35e-3,))
    assert layup_ok(PlyCounts(2, 4, 1), grp)
    assert not layup_ok(PlyCounts(12, 2, 1), grp)         # 90: 1 of 15 < 10 %
    assert not layup_ok(PlyCounts(2, 3, 1), grp)          # unbalanced
    assert not layup_ok(PlyCounts(2, 2, 0), grp)          # under the minimum of 90


# --- CLT coefficients ---------------------------------------------------------------------

LAYUP = "[45/-45/0/45/-45/0/90/0/c12.7]_S"


@pytest.fixture(scope="module")
def layup():
    return parse_layup(LAYUP)


@pytest.fixture(scope="module")
def mats(layup):
    return panels.LayupMaterials.of_layup(layup)


def test_exact_coefficients_rebuild_the_laminate(layup, mats):
    """A = sum a_m Qbar_m and D = sum d_m Qbar_m reproduce composites' ABD (Hyer 7.2)."""
    lam = build_laminate(layup)
    c = panels.exact_coefficients(layup, mats)
    A = sum(c[k] * mats.qbar[m] for k, m in enumerate(panels.MATERIALS))
    D = sum(c[5 + k] * mats.qbar[m] for k, m in enumerate(panels.MATERIALS))
    assert np.allclose(A, lam.A, rtol=1e-12, atol=1e-12 * np.abs(lam.A).max())
    assert np.allclose(D, lam.D, rtol=1e-12, atol=1e-12 * np.abs(lam.D).max())
    assert c[13] == pytest.approx(lam.areal_mass, rel=1e-12)
    assert c[14] == pytest.approx(lam.rotary_inertia, rel=1e-12)


def test_smeared_faces_are_exact_for_one_family_and_close_otherwise(mats):
    layup = parse_layup("[0_4/c10]_S")
    x = panels.face_thicknesses(layup)
    c, _ = panels.smeared_coefficients(x, mats)
    exact = panels.exact_coefficients(layup, mats)
    assert np.allclose(c[:10], exact[:10], rtol=1e-12, atol=1e-18)
    assert c[13:] == pytest.approx(exact[13:], rel=1e-12)


def test_smeared_jacobian_matches_central_differences(mats):
    x = np.array([0.5e-3, 0.5e-3, 0.127e-3, 9.525e-3])
    _, J = panels.smeared_coefficients(x, mats)
    for j in range(4):
        h = 1e-4 * x[j]
        up, down = x.copy(), x.copy()
        up[j] += h
        down[j] -= h
        fd = (panels.smeared_coefficients(up, mats)[0]
              - panels.smeared_coefficients(down, mats)[0]) / (2 * h)
        assert np.allclose(J[:, j], fd, rtol=1e-6, atol=1e-9 * np.abs(J[:, j]).max())


@pytest.mark.parametrize("axis, tol", [((1.0, 0.0, 0.0), 1e-12), ((0.6, 0.8, 0.0), 3e-4)])
def test_shell_parts_rebuild_the_assembled_shells(layup, mats, axis, tol):
    """K and M of a shell patch from the 15 parts with the exact coefficients against
    pyfe3d's with the laminate's own prop: equal to round-off when the material axis is
    the elements' own x (the stiffness is linear in A, D, A_s). Skewed to them, pyfe3d
    rotates Rohwer's transverse-shear compliance to each element, the parts rotate A_s as a
    tensor: the largest difference measured is 1.7e-4 of the largest entry
    (docs/optimisation.md)."""
    mesh = mesh_patch([[0, 0, 0], [0.4, 0, 0], [0.4, 0.3, 0.05], [0, 0.3, 0.05]], 5, 4)
    block = ShellBlock("patch", mesh.coords, mesh.quads, build_laminate(layup),
                       material_axes=np.array(axis))
    n = 6 * len(mesh.coords)
    as_matrix = lambda t: sp.coo_matrix((t[2], (t[0], t[1])), shape=(n, n)).tocsr()  # noqa
    k_parts, m_parts = panels.shell_parts(block, mats)
    c = panels.exact_coefficients(layup, mats)
    K = sum(ci * as_matrix(k) for ci, k in zip(c[:13], k_parts))
    M = sum(ci * as_matrix(m) for ci, m in zip(c[13:], m_parts))
    Kr, Mr = as_matrix(block.stiffness_coo()), as_matrix(block.mass_coo())
    assert abs(K - Kr).max() < tol * abs(Kr).max()
    assert abs(M - Mr).max() < 1e-12 * abs(Mr).max()


def test_unsymmetric_design_layup_is_refused(mats):
    with pytest.raises(InputError, match="not symmetric"):
        panels.exact_coefficients(parse_layup("[0/45/-45/c10/90/0/0]"), mats)


def test_load_change_is_the_largest_pickup_move_over_the_largest_load():
    old = [LoadCase("a", {"P": (100.0, 0.0, 0.0), "Q": (0.0, 0.0, -400.0)}),
           LoadCase("b", {"P": (0.0, 50.0, 0.0)})]
    new = [LoadCase("a", {"P": (100.0, 0.0, 0.0), "Q": (0.0, 12.0, -404.0)}),
           LoadCase("b", {"P": (0.0, 50.5, 0.0)})]
    out = load_change(old, new)
    assert out["cases"]["a"]["change_pct"] == pytest.approx(np.hypot(12, 4) / 400 * 100)
    assert out["cases"]["b"]["change_pct"] == pytest.approx(1.0)
    assert out["max"]["case"] == "a" and out["max"]["node"] == "Q"


# --- design.yaml panels -------------------------------------------------------------------

_DESIGN = """catalogue: {units: in, sizes: [[1.0, 0.065], [1.0, 0.095]]}
groups:
  MH: {}
panels:
  cores_mm: [6.35, 12.7]
  groups:
    FLOOR: [floor_driver, floor_feet_rear]
"""


@pytest.mark.parametrize("edit, line, message", [
    (("floor_feet_rear]", "floor_nowhere]"), 7, "no panel 'floor_nowhere'"),
    (("  groups:\n    FLOOR", "  plies_per_face: {p45: [1, 4]}\n  groups:\n    FLOOR"), 6,
     "must lie in 2..200"),
    (("  groups:\n    FLOOR", "  plies_per_face: {p45: [2, 5]}\n  groups:\n    FLOOR"), 6,
     "come in pairs"),
    (("cores_mm: [6.35, 12.7]", "cores_mm: []"), 5, "non-empty list"),
    (("FLOOR: [floor_driver, floor_feet_rear]",
      "FLOOR: [floor_driver]\n    SIDE: [floor_driver]"), 8, "already in group 'FLOOR'"),
])
def test_design_panel_errors_are_one_line(edit, line, message):
    text = _DESIGN.replace(*edit)
    with pytest.raises(InputError) as err:
        parse_design(text, "d.yaml", panels=["floor_driver", "floor_feet_rear"])
    shown = str(err.value)
    assert "\n" not in shown and f"d.yaml:{line}" in shown and message in shown, shown


def test_separation_raises_the_frequency_target():
    """torsion_separation: the target is the larger of the frequency target and the highest
    on-suspension rigid-chassis mode plus the separation; without the modes, an error."""
    from types import SimpleNamespace

    from chassisfe.analyses.design.optimise import target_values

    text = _DESIGN + "targets:\n  torsion_frequency: {min_hz: 20}\n" \
        "  torsion_separation: {above_suspension_hz: 30}\n"
    d = parse_design(text, "d.yaml")
    initial = SimpleNamespace(twist=2000.0, frequency=50.0)
    assert target_values(d, initial, None, 3.3).frequency == pytest.approx(33.3)
    assert target_values(replace(d, targets=replace(d.targets, frequency_hz=40.0)), initial,
                         None, 3.3).frequency == pytest.approx(40.0)
    with pytest.raises(InputError, match="torsion_separation"):
        target_values(d, initial, None, None)


def test_design_panels_read():
    d = parse_design(_DESIGN, "d.yaml", panels=["floor_driver", "floor_feet_rear"])
    (grp,) = d.panel_groups
    assert grp.panels == ("floor_driver", "floor_feet_rear")
    assert grp.cores == pytest.approx((6.35e-3, 12.7e-3))
    assert grp.min_plies == {"0": 1, "45": 2, "90": 1} and grp.max_run == 4


# --- the example: panel sensitivities -----------------------------------------------------

@pytest.mark.slow
def test_panel_sensitivities_match_central_differences():
    """On the Semi-monocoque, every response's gradient with respect to one face's ply
    family thicknesses and the core of the floor group and the side group's core (the
    adjoint and the eigenvalue derivative through the shells' parts and the smeared-face
    Jacobian) against central differences (step 1e-3 of the variable), within 1e-4
    relative; then the layup-rule constraints and the rounded-up layups."""
    from chassisfe.analyses.design.sizing import SizingModel
    from chassisfe.io.vehicle_folder import load_vehicle
    from paths import EXAMPLE

    vehicle = load_vehicle(EXAMPLE).with_variant("semimonocoque")
    text = _DESIGN.replace("FLOOR: [floor_driver, floor_feet_rear]",
                           "FLOOR: [floor_driver, floor_feet_rear]\n"
                           "    SIDE: [side_driver_left, side_driver_right]") \
        .replace("groups:\n  MH: {}", "groups:\n  MH: {}\nanalysis: {elements_per_member: 4}")
    design = parse_design(text, "d.yaml", vehicle.frame, [p.name for p in vehicle.panels])
    turn = LoadCase("turn", {"FUCAF1": (300.0, 900.0, -400.0),
                             "RUCAF2": (-200.0, 700.0, 300.0)},
                    acceleration=(-5.0, 12.0, 0.0), angular_acceleration=(3.0, -2.0, 5.0),
                    angular_velocity=(0.1, 0.2, 0.8))
    model = SizingModel(vehicle, design, [turn])
    x = model.x0.copy()
    x[model.n_tube_x:] *= 1.1                   # off the hand-made layup
    ev = model.evaluate(x)
    worst = 0.0
    for j in list(range(model.n_tube_x, model.n_tube_x + 4)) + [len(x) - 1]:
        fds = central_differences(model, x, j, 1e-3 * x[j])
        for name in RESPONSES:
            fd = fds[name]
            an = getattr(ev, "d" + name)[j]
            err = abs(an - fd) / max(abs(fd), 1e-12 * abs(getattr(ev, name)) / x[j])
            worst = max(worst, err)
            assert err < 1e-4, (j, name, an, fd)
        fd_bays = fds["bays"]
        assert np.allclose(ev.dbays[:, j], fd_bays, rtol=1e-4, atol=1e-4 * np.abs(fd_bays).max())
    assert worst < 1e-4
    # the layup-rule constraints' rows are their exact (linear) gradients
    problem = ChassisProblem(model, TargetValues(None, None, None, 1.0))
    g, dg = problem.constraints(ev)
    names = problem.constraint_names()
    rows = [k for k, n in enumerate(names) if "plies >=" in n or "runs <=" in n]
    assert len(rows) == 5 * 2
    step = np.zeros(len(x))
    step[model.n_tube_x:] = 1e-5 * x[model.n_tube_x:]
    g2, _ = problem.constraints(model.evaluate(x + step, False), gradients=False)
    assert np.allclose(g2[rows] - g[rows], dg[rows] @ step, rtol=1e-9, atol=1e-12)
    # the rounded-up discrete design: whole plies and catalogue cores obeying every rule
    _, layups = round_up(problem, x)
    designs = DiscreteDesigns(problem)
    for g_, (n0, n45, n90, core) in enumerate(layups):
        layup = designs.layup(g_, PlyCounts(n0, n45, n90), core)
        angles = tuple(p.angle_deg for k, p in enumerate(layup.plies) if k != len(layup) // 2)
        assert layup_violations(angles) == []
        core_m = layup.plies[len(layup) // 2].thickness_m
        assert min(abs(c - core_m) for c in design.panel_groups[g_].cores) < 1e-12
        t = x[model.n_tube_x + 4 * g_: model.n_tube_x + 4 * g_ + 3]
        assert n0 * 0.127e-3 >= t[0] - 1e-12 and n90 * 0.127e-3 >= t[2] - 1e-12


@pytest.mark.slow
def test_written_variant_carries_the_new_layups(tmp_path):
    """The optimised variant of a Semi-monocoque run: the design panels renamed
    ``<name>_optimised`` with the new layups, the other panels and the geometry kept, the
    tubes resized; it loads back through vehicle.yaml."""
    from types import SimpleNamespace

    from chassisfe.io.design_file import load_design
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.report.optimise import write_vehicle_variant
    from paths import EXAMPLE

    vehicle = load_vehicle(EXAMPLE).with_variant("semimonocoque")
    design = load_design(EXAMPLE / "design_semimonocoque.yaml", vehicle.frame,
                         [p.name for p in vehicle.panels])
    layups = [layup_text(face_sequence(PlyCounts(1 + g, 2, 1)), 6.35)
              for g in range(len(design.panel_groups))]
    sizes = [g.sizes[-1] for g in design.groups]
    result = SimpleNamespace(vehicle=vehicle, design=design,
                             discrete=SimpleNamespace(sizes=sizes, layups=layups))
    write_vehicle_variant(tmp_path / "vehicle", result)
    back = load_vehicle(tmp_path / "vehicle").with_variant("optimised")
    by_name = {p.name: p for p in back.panels}
    assert len(back.panels) == len(vehicle.panels)
    for grp, text in zip(design.panel_groups, layups):
        for name in grp.panels:
            assert by_name[f"{name}_optimised"].layup.text == text
            old = next(p for p in vehicle.panels if p.name == name)
            assert by_name[f"{name}_optimised"].loft_from == old.loft_from
    fh = next(m for m in back.frame.members if m.group == "FH")
    assert back.frame.sections[fh.section].dims == pytest.approx(
        (sizes[[g.name for g in design.groups].index("FH")].od,
         sizes[[g.name for g in design.groups].index("FH")].wall))
