"""Rows of ``chassisfe strength`` redone by hand from their printed columns only (issue 25,
item 5), and the twist labelled a stiffness case (item 6).

By hand means: the section properties from the printed OD and wall (A = pi (D^2 - d^2) / 4,
I = pi (D^4 - d^4) / 64, J = 2 I), the stresses by the closed-form tube formulas at the printed
point (y = r_o cos theta along the local y axis, z = r_o sin theta along z), von Mises
sqrt((sigma_axial + sigma_bending)^2 + 3 (tau_torsion + tau_shear)^2), Euler/Johnson from the
printed length, modulus and yield, the allowables as docs/strength.md publishes them, Tsai-Wu's
coefficients from the published ply strengths; nothing from the code's section or material
objects. Section forces against statics on self-balanced free frames (inertia relief with
nothing to relieve), where the side of the tube in tension is known without any convention:
a sign error in the bending term puts the governing point on the other side."""

from __future__ import annotations

import csv
import json
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.strength import study as strength
from chassisfe.cli import app
from chassisfe.fe.failure import PLY_MODES, criterion_terms, ply_reserve
from chassisfe.fe.mesh import MeshOptions
from chassisfe.model.frame import Frame, Member
from chassisfe.model.loadcases import LoadCase
from chassisfe.model.materials import AS4_3501_6, STEEL
from chassisfe.model.sections import BeamSection
from chassisfe.model.vehicle import Vehicle
from chassisfe.report.strength import write_strength
from paths import EXAMPLE

OD, WALL = 0.0254, 0.00165                       # m, the test frames' tube
# docs/strength.md: the library steel's allowables (Formula SAE Rules 2021, F.3.4.2)
YIELD, WELDED = 305.0, 180.0                     # MPa
# docs/strength.md: AS4/3501-6 (Daniel & Ishai, Table A.4)
XT, XC, YT, YC, S12 = 2280.0, 1725.0, 57.0, 228.0, 76.0   # MPa
FLOAT = ("reserve_factor", "yield_utilisation", "buckling_utilisation", "von_mises_mpa",
         "axial_n", "station_m", "point_deg", "od_mm", "wall_mm", "N_n", "Vy_n", "Vz_n",
         "T_nm", "My_nm", "Mz_nm", "sigma_axial_mpa", "sigma_bending_mpa", "tau_torsion_mpa",
         "tau_shear_mpa", "allowable_mpa", "buckling_load_n", "length_m", "buckling_length_m",
         "e_gpa", "yield_mpa", "ply_rf", "sigma1_mpa", "sigma2_mpa", "tau12_mpa", "xt_mpa",
         "xc_mpa", "yt_mpa", "yc_mpa", "s12_mpa", "criterion_a", "criterion_b",
         "core_shear_rf", "wrinkling_rf", "dimpling_rf", "interlaminar_rf", "flatwise_rf",
         "interlaminar_mpa")
PRINTED = 1e-7          # the CSV's 8 significant digits


def _read(path: Path) -> list[dict]:
    """strength.csv's rows, numbers as floats, vectors as arrays (nothing else read)."""
    out = []
    with Path(path).open() as handle:
        for row in csv.DictReader(handle):
            for k in FLOAT:
                if row.get(k) not in (None, ""):
                    row[k] = float(row[k])
            for k in ("x_axis", "y_axis", "point_direction"):
                if row.get(k):
                    row[k] = np.array([float(x) for x in row[k].split()])
            out.append(row)
    return out


def _section(od_mm, wall_mm):
    """A, I, J (mm^2, mm^4) of a round tube, exact thick-wall; r_o, r_m (mm)."""
    d = od_mm - 2 * wall_mm
    area = np.pi / 4 * (od_mm ** 2 - d ** 2)
    inertia = np.pi / 64 * (od_mm ** 4 - d ** 4)
    return area, inertia, 2 * inertia, od_mm / 2, (od_mm - wall_mm) / 2


def _stresses(row, theta_deg=None, bending_sign=1.0):
    """sigma_axial, sigma_bending, tau_torsion, tau_shear (MPa) at ``theta_deg`` (default the
    row's point) from the row's section forces and OD / wall (N, mm: N/mm^2 = MPa)."""
    area, inertia, polar, ro, rm = _section(row["od_mm"], row["wall_mm"])
    th = np.radians(row["point_deg"] if theta_deg is None else theta_deg)
    y, z = ro * np.cos(th), ro * np.sin(th)
    t = row["wall_mm"]
    my, mz, torque = (1e3 * row[k] for k in ("My_nm", "Mz_nm", "T_nm"))      # N mm
    return (row["N_n"] / area + 0 * th,
            bending_sign * (my * z / inertia - mz * y / inertia),
            torque * ro / polar + 0 * th,
            (row["Vz_n"] * np.cos(th) - row["Vy_n"] * np.sin(th)) / (np.pi * rm * t))


def _von_mises(axial, bending, torsion, shear):
    return np.sqrt((axial + bending) ** 2 + 3 * (torsion + shear) ** 2)


def _buckling_load(row) -> float:
    """Euler above the slenderness pi sqrt(2 E / S_y), Johnson below (Shigley 4.12-4.13)."""
    area, inertia, *_ = _section(row["od_mm"], row["wall_mm"])
    E, Sy, KL = row["e_gpa"] * 1e3, row["yield_mpa"], row["buckling_length_m"] * 1e3
    slender = KL / np.sqrt(inertia / area)
    if slender >= np.pi * np.sqrt(2 * E / Sy):
        return np.pi ** 2 * E * inertia / KL ** 2
    return area * Sy * (1 - Sy * slender ** 2 / (4 * np.pi ** 2 * E))


def check_tube_row(row) -> float:
    """Every by-hand identity of a tube row; returns the continuous ring maximum of von
    Mises over the 36-point one (>= 1: the code checks 36 points round the ring)."""
    parts = _stresses(row)
    printed = [row[k] for k in ("sigma_axial_mpa", "sigma_bending_mpa", "tau_torsion_mpa",
                                "tau_shear_mpa")]
    scale = max(abs(p) for p in printed)
    np.testing.assert_allclose(parts, printed, rtol=1e-6, atol=1e-6 * scale)
    vm = _von_mises(*printed)
    assert vm == pytest.approx(row["von_mises_mpa"], rel=1e-6)
    # the governing point is the largest of the 36 points round the ring
    grid = _von_mises(*_stresses(row, np.arange(36) * 10.0))
    assert grid.max() == pytest.approx(vm, rel=1e-6)
    fine = _von_mises(*_stresses(row, np.arange(3600) * 0.1)).max()
    # the allowable: welded at a member's ends (its joints), the tube's own inside
    end = min(row["station_m"], row["length_m"] - row["station_m"]) < 1e-9
    assert row["allowable"] == ("welded yield" if end else "yield")
    assert row["allowable_mpa"] == (WELDED if end else YIELD)
    assert row["yield_mpa"] == YIELD
    pcr = _buckling_load(row)
    assert pcr == pytest.approx(row["buckling_load_n"], rel=1e-6)
    assert row["axial_n"] <= 0.0
    rf = 1.0 / max(vm / row["allowable_mpa"], abs(row["axial_n"]) / pcr)
    assert rf == pytest.approx(row["reserve_factor"], rel=1e-6)
    mode = ("buckling" if abs(row["axial_n"]) / pcr > vm / row["allowable_mpa"] else
            "yield at weld" if end else "yield")
    assert row["mode"] == mode
    # the point's direction in space: cos theta e2 + sin theta e3, e3 = e1 x e2
    e1, e2 = row["x_axis"], row["y_axis"]
    th = np.radians(row["point_deg"])
    np.testing.assert_allclose(row["point_direction"],
                               np.cos(th) * e2 + np.sin(th) * np.cross(e1, e2), atol=2e-6)
    return fine / vm


def _free_frame(points: dict, members) -> Vehicle:
    tube = BeamSection.tube("t", OD, WALL)
    frame = Frame(tuple(points), np.array(list(points.values()), float),
                  tuple(Member(a, b, "t", "g") for a, b in members), {"t": tube},
                  {STEEL.name: STEEL}, STEEL.name)
    return Vehicle("free frame", Path("."), frame, (), {}, {})


def _rows_written(vehicle, cases, tmp_path, n=4) -> list[dict]:
    result = strength.run(vehicle, cases, MeshOptions(order=1, elements_per_member=n))
    assert np.abs(result.response.acceleration).max() < 1e-9    # nothing to relieve
    write_strength(tmp_path, result, vehicle)
    return _read(tmp_path / "strength.csv")


def test_three_point_bending_of_a_free_tube_by_hand(tmp_path):
    """A-C-B along x, self-balanced: -F/2 z at A and B, +F z at C, axial pull P and torque T
    at the ends. Statics at C: N = P, V = F/2, T, M = F L / 4 about y; the +z fibre is in
    tension (C is pushed towards +z past the ends), so with P > 0 the governing point is the
    +z side. The bending term with the opposite sign would put it at -z (checked)."""
    L, P, F, T = 0.8, 3000.0, 400.0, 30.0
    vehicle = _free_frame({"A": (0, 0, 0), "C": (L / 2, 0, 0), "B": (L, 0, 0)},
                          [("A", "C"), ("C", "B")])
    case = LoadCase("three-point", {"A": (-P, 0, -F / 2, -T, 0, 0), "C": (0, 0, F, 0, 0, 0),
                                    "B": (P, 0, -F / 2, T, 0, 0)}, gravity=(0.0, 0.0, 0.0))
    rows = {r["member"]: r for r in _rows_written(vehicle, [case], tmp_path)}
    for name, station, vz in (("A-C", L / 2, F / 2), ("C-B", 0.0, -F / 2)):
        row = rows[name]
        assert row["case_type"] == "strength"
        assert row["station_m"] == pytest.approx(station, abs=1e-12)
        # the cut face with outward normal +e1 (= +x): what the B side does to the A side
        forces = [row[k] for k in ("N_n", "Vy_n", "Vz_n", "T_nm", "My_nm", "Mz_nm")]
        np.testing.assert_allclose(forces, [P, 0, vz, T, F * L / 4, 0], rtol=1e-7, atol=1e-6)
        np.testing.assert_allclose(row["point_direction"], [0, 0, 1], atol=1e-6)
        # the ring's true peak is 0.7 deg off 90 (the shear flow): 1e-4 higher
        assert check_tube_row(row) < 1.001
        # by hand at the +z fibre: P/A + M r_o/I, tau = T r_o/J (the shear flow is 0 there)
        area, inertia, polar, ro, _ = _section(row["od_mm"], row["wall_mm"])
        sigma = P / area + F * L / 4 * 1e3 * ro / inertia
        tau = T * 1e3 * ro / polar
        assert row["von_mises_mpa"] == pytest.approx(np.hypot(sigma, np.sqrt(3) * tau),
                                                     rel=1e-7)
        assert row["reserve_factor"] == pytest.approx(
            WELDED / np.hypot(sigma, np.sqrt(3) * tau), rel=1e-7)      # C is a joint
        # a sign error in the bending term moves the peak to the compressed side
        flipped = _von_mises(*_stresses(row, np.arange(36) * 10.0, bending_sign=-1.0))
        assert np.argmax(flipped) * 10.0 == pytest.approx(270.0)


def test_bent_free_frame_section_forces_by_statics_in_the_printed_axes(tmp_path):
    """A-B along x, B-C along y, (0, P, Fz) at C, the opposite force and the balancing moment
    at A. By statics on the part beyond each cut (global axes), projected on the printed
    local axes (e3 = e1 x e2): in B-C at B the force (0, P, Fz) and the moment (b Fz, 0, 0);
    in A-B at A the same force and the moment (b Fz, -a Fz, a P): torsion b Fz."""
    a, b, Fz, P = 0.6, 0.4, 300.0, 500.0
    vehicle = _free_frame({"A": (0, 0, 0), "B": (a, 0, 0), "C": (a, b, 0)},
                          [("A", "B"), ("B", "C")])
    moment_c = np.cross([a, b, 0.0], [0.0, P, Fz])          # C's load about A
    case = LoadCase("bent", {"C": (0, P, Fz, 0, 0, 0),
                             "A": (0, -P, -Fz, *(-moment_c))}, gravity=(0.0, 0.0, 0.0))
    rows = {r["member"]: r for r in _rows_written(vehicle, [case], tmp_path)}
    cuts = {"B-C": (np.array([a, 0, 0]), "B"), "A-B": (np.zeros(3), "A")}
    for name, (cut, first) in cuts.items():
        row = rows[name]
        assert row["station_m"] == pytest.approx(0.0, abs=1e-12)      # the largest moment
        force = np.array([0.0, P, Fz])                              # the part beyond: C's
        moment = np.cross(np.array([a, b, 0.0]) - cut, force)
        e1, e2 = row["x_axis"], row["y_axis"]
        e3 = np.cross(e1, e2)
        expect = [force @ e1, force @ e2, force @ e3, moment @ e1, moment @ e2, moment @ e3]
        forces = [row[k] for k in ("N_n", "Vy_n", "Vz_n", "T_nm", "My_nm", "Mz_nm")]
        np.testing.assert_allclose(forces, expect, rtol=1e-7, atol=1e-6 * Fz)
        ratio = check_tube_row(row)
        assert ratio < 1.004                 # 10 deg grid: at most 1 - cos 5 deg off
    # the magnitudes a reader expects: torsion b Fz in A-B, none in B-C
    assert abs(rows["A-B"]["T_nm"]) == pytest.approx(b * Fz, rel=1e-7)
    assert abs(rows["B-C"]["T_nm"]) < 1e-6


@pytest.fixture(scope="module")
def example_run(tmp_path_factory):
    """``chassisfe strength`` on the bundled example, cheapest mesh, its default cases (the
    quasi-static standard states and the 600 N twist)."""
    out = tmp_path_factory.mktemp("strength") / "base"
    res = CliRunner().invoke(app, ["strength", str(EXAMPLE), "--order", "1", "--elements",
                                   "2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    return _read(out / "strength.csv"), json.loads((out / "summary.json").read_text()), \
        " ".join(res.output.split()), out


def _pick(rows):
    """The minimum of the strength cases, the twist's worst, the most compressed member's
    row, a row governed inside a member (continuous yield) and a buckling-governed one if
    any."""
    tubes = [r for r in rows if r["kind"] == "tube"]
    design = [r for r in tubes if r["case_type"] == "strength"]
    picked = {"minimum": min(design, key=lambda r: r["reserve_factor"]),
              "twist": min((r for r in tubes if r["case_type"] == "stiffness"),
                           key=lambda r: r["reserve_factor"]),
              "compressed": max(design, key=lambda r: r["buckling_utilisation"]),
              "inside": min((r for r in design if r["allowable"] == "yield"),
                            key=lambda r: r["reserve_factor"])}
    buckling = [r for r in tubes if r["mode"] == "buckling"]
    if buckling:
        picked["buckling"] = buckling[0]
    return picked


@pytest.mark.slow
def test_example_tube_rows_by_hand(example_run):
    rows, summary, _, _ = example_run
    picked = _pick(rows)
    ratios = {k: check_tube_row(r) for k, r in picked.items()}
    assert max(ratios.values()) < 1.004, ratios
    # the numbers the docs quote (docs/strength.md, the example)
    twist = picked["twist"]
    assert twist["member"] in ("FLCAA1-FLOOR2", "FLOOR2-FLCAA2")
    assert twist["reserve_factor"] == pytest.approx(0.969, abs=5e-4)
    assert twist["allowable_mpa"] == WELDED and twist["case"] == "twist 600 N (Table 4.1)"
    # every tube row's identities hold, not only the picked ones
    for row in rows:
        if row["kind"] == "tube":
            check_tube_row(row)


@pytest.mark.slow
def test_example_twist_is_a_stiffness_case_and_says_so(example_run):
    """Item 6: the twist's reserve factors are shown, not counted; the console and the
    summary say what they mean in one line."""
    rows, summary, output, out = example_run
    design = [r for r in rows if r["case_type"] == "strength"]
    stiff = [r for r in rows if r["case_type"] == "stiffness"]
    assert {r["case"] for r in stiff} == {"twist 600 N (Table 4.1)"}
    assert summary["stiffness_cases"] == ["twist 600 N (Table 4.1)"]
    assert summary["case_types"]["twist 600 N (Table 4.1)"] == "stiffness"
    low = min(design, key=lambda r: r["reserve_factor"])
    assert summary["minimum_reserve_factor"] == pytest.approx(low["reserve_factor"],
                                                              rel=PRINTED)
    assert summary["critical_case"] != "twist 600 N (Table 4.1)"
    assert summary["minimum_reserve_factor"] > 1.0 and summary["members_below_1"] == []
    assert summary["stiffness_minimum"]["reserve_factor"] == pytest.approx(0.969, abs=5e-4)
    assert set(summary["stiffness_members_below_1"]) == {"FLCAA1-FLOOR2", "FLOOR2-FLCAA2"}
    note = summary["stiffness_note"]
    assert "stiffness case" in note and "not a design load" in note and "0.969" in note
    assert note in output                                   # the same line on the console
    assert f"minimum reserve factor {summary['minimum_reserve_factor']:.3f}" in output
    with (out / "critical.csv").open() as handle:
        assert all(r["case_type"] == "strength" for r in csv.DictReader(handle))
    md = (out / "strength.md").read_text()
    assert note in md and "stiffness cases (shown, not counted)" in md
    assert all(r["case_type"] == "strength" for r in summary["worst"])


@pytest.mark.slow
def test_example_panel_rows_by_hand(tmp_path):
    """The C2012 floors (AS4/3501-6 plies, Tsai-Wu): the worst ply's stresses of each panel
    row and the published strengths give the row's ply reserve factor, solving
    a R^2 + b R = 1 with a, b from F1 = 1/Xt - 1/Xc, ..., F12 = -sqrt(F11 F22) / 2."""
    out = tmp_path / "c2012"
    res = CliRunner().invoke(app, ["strength", str(EXAMPLE), "--variant", "c2012", "--order",
                                   "1", "--elements", "2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    panels = [r for r in _read(out / "strength.csv") if r["kind"] == "panel"]
    assert len({r["member"] for r in panels}) == 3 and len({r["case"] for r in panels}) == 8
    F1, F2 = 1 / XT - 1 / XC, 1 / YT - 1 / YC
    F11, F22, F66 = 1 / (XT * XC), 1 / (YT * YC), 1 / S12 ** 2
    F12 = -0.5 * np.sqrt(F11 * F22)
    for row in panels:
        assert (row["xt_mpa"], row["xc_mpa"], row["yt_mpa"], row["yc_mpa"],
                row["s12_mpa"]) == (XT, XC, YT, YC, S12)
        s1, s2, t = row["sigma1_mpa"], row["sigma2_mpa"], row["tau12_mpa"]
        a = F11 * s1 ** 2 + F22 * s2 ** 2 + F66 * t ** 2 + 2 * F12 * s1 * s2
        b = F1 * s1 + F2 * s2
        R = (-b + np.sqrt(b * b + 4 * a)) / (2 * a)
        assert a * R ** 2 + b * R == pytest.approx(1.0, rel=1e-12)
        assert R == pytest.approx(row["ply_rf"], rel=1e-6)
        assert (a, b) == (pytest.approx(row["criterion_a"], rel=1e-6),
                          pytest.approx(row["criterion_b"], rel=1e-6))
        terms = dict(item.split(" = ") for item in row["criterion_terms"].split("; "))
        assert float(terms["F1 s1"]) == pytest.approx(F1 * s1, rel=1e-5)
        assert float(terms["2 F12 s1 s2"]) == pytest.approx(2 * F12 * s1 * s2, rel=1e-5)
        others = [row[k] for k in ("core_shear_rf", "wrinkling_rf", "dimpling_rf",
                                   "interlaminar_rf", "flatwise_rf")]
        assert row["reserve_factor"] == pytest.approx(min([R] + others), rel=1e-6)
        if row["mode"].startswith("ply"):
            assert row["reserve_factor"] == pytest.approx(R, rel=1e-6)


@pytest.mark.parametrize("criterion", ["tsai-wu", "hashin", "max-stress"])
def test_criterion_terms_give_the_criterions_reserve_factor_and_mode(criterion):
    """fe/failure.criterion_terms, what a panel row prints: its a, b solve to the criterion's
    own reserve factor and mode in all four sign quadrants of (sigma1, sigma2); the Hashin
    terms are the governing mode's (1980, with S_T = S12) and maximum stress's the ratios."""
    ply = AS4_3501_6
    rng = np.random.default_rng(7)
    for s1, s2 in ((1, 1), (1, -1), (-1, 1), (-1, -1)):
        for _ in range(5):
            stress = np.array([s1 * rng.uniform(100, 1500), s2 * rng.uniform(5, 150),
                               rng.uniform(-60, 60)]) * 1e6
            terms = criterion_terms(stress, ply, criterion)
            R, mode = ply_reserve(stress[None], ply, criterion)
            assert terms.reserve_factor == pytest.approx(R[0], rel=1e-12)
            assert terms.mode == PLY_MODES[int(mode[0])]
            assert terms.a == pytest.approx(sum(v for k, v in terms.terms.items()
                                                if k in terms.quadratic), rel=1e-12)
            x, y, t = stress / 1e6
            if criterion == "hashin" and terms.mode == "matrix compression":
                expect = (y / (2 * S12)) ** 2, ((YC / (2 * S12)) ** 2 - 1) * y / YC
                assert (terms.a, terms.b) == pytest.approx(
                    (expect[0] + (t / S12) ** 2, expect[1]), rel=1e-9)
            if criterion == "max-stress":
                ratios = [x / XT if x >= 0 else -x / XC, y / YT if y >= 0 else -y / YC,
                          abs(t) / S12]
                assert terms.reserve_factor == pytest.approx(1 / max(ratios), rel=1e-9)
