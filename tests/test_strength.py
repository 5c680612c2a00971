"""Strength of the tubes (analyses/strength/study.py): section forces against hand statics, tube
stresses against the closed form, Euler/Johnson buckling, welded allowables, the command."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from beam_statics import clamped_section_forces

from chassisfe.analyses.strength import study as strength
from chassisfe.analyses.statics import twist
from chassisfe.cli import app
from chassisfe.fe.beam_forces import tube_stresses
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.frame import Frame, Member
from chassisfe.model.materials import STEEL
from chassisfe.model.sections import BeamSection
from paths import EXAMPLE

TUBE = BeamSection.tube("t", 0.0254, 0.00165)


def _frame(points: dict, members) -> Frame:
    names = tuple(points)
    return Frame(names, np.array([points[n] for n in names], float),
                 tuple(Member(a, b, TUBE.key, "g") for a, b in members), {TUBE.key: TUBE},
                 {STEEL.name: STEEL}, STEEL.name)


def _solve(frame: Frame, loads: dict, fixed: str, n=4):
    return clamped_section_forces(frame, loads, (fixed,), n)


def test_cantilever_section_forces_and_stresses_equal_the_closed_form():
    """A tube cantilever along x, tip loads P (axial), F (along y), T (torsion): at the root
    N = P, V2 = F, T, M3 = F L (statics), and the outer-fibre stresses
    sigma = P/A - M3 y / I, tau = T r_o / J - F sin(theta) / (pi r_m t)."""
    L, P, F, T = 0.8, 2000.0, 150.0, 40.0
    frame = _frame({"A": (0, 0, 0), "B": (L, 0, 0)}, [("A", "B")])
    model, block, f = _solve(frame, {"B": [P, F, 0, T, 0, 0]}, "A")
    root = f[0, 0]                                   # first element, end a (the root)
    np.testing.assert_allclose(root, [P, F, 0.0, T, 0.0, F * L], rtol=1e-9, atol=1e-6)
    tip = f[-1, 1]
    np.testing.assert_allclose(tip, [P, F, 0.0, T, 0.0, 0.0], rtol=1e-9, atol=1e-6)
    od, t = TUBE.dims
    sigma, tau, vm = tube_stresses(root, od, t, TUBE.area, TUBE.i22, TUBE.i33, TUBE.j, 72)
    theta = 2 * np.pi * np.arange(72) / 72
    ro, rm = od / 2, od / 2 - t / 2
    y = ro * np.cos(theta)
    np.testing.assert_allclose(sigma, P / TUBE.area - F * L * y / TUBE.i33, rtol=1e-6)
    np.testing.assert_allclose(tau, T * ro / TUBE.j - F * np.sin(theta) / (np.pi * rm * t),
                               rtol=1e-6, atol=1e-6 * np.abs(tau).max())
    np.testing.assert_allclose(vm, np.sqrt(sigma ** 2 + 3 * tau ** 2), rtol=1e-12)


def test_bent_frame_section_forces_equal_hand_statics():
    """An L frame fixed at A: A-B along x, B-C along y, a vertical force Fz at C. In B-C the
    section carries V = Fz and a moment growing to Fz |BC| at B; in A-B the lever |BC| turns
    Fz into a torsion Fz |BC| and the bending grows to Fz |AB| at A."""
    a, b, Fz = 0.6, 0.4, 300.0
    frame = _frame({"A": (0, 0, 0), "B": (a, 0, 0), "C": (a, b, 0)}, [("A", "B"), ("B", "C")])
    model, block, f = _solve(frame, {"C": [0, 0, Fz, 0, 0, 0]}, "A")
    ab = np.flatnonzero(block.member_of == 0)
    bc = np.flatnonzero(block.member_of == 1)
    at_a, at_b = f[ab[0], 0], f[bc[0], 0]
    # section forces in each member's local axes (e1 along it): magnitudes from statics
    assert np.abs(at_a[0]) < 1e-9 and np.hypot(at_a[1], at_a[2]) == pytest.approx(Fz)
    assert abs(at_a[3]) == pytest.approx(Fz * b, rel=1e-9)             # torsion in A-B
    assert np.hypot(at_a[4], at_a[5]) == pytest.approx(Fz * a, rel=1e-9)
    assert abs(at_b[3]) < 1e-9 * Fz * b                                 # no torsion in B-C
    assert np.hypot(at_b[4], at_b[5]) == pytest.approx(Fz * b, rel=1e-9)


def test_buckling_is_euler_when_slender_and_johnson_when_stocky():
    E, Sy, A, I = STEEL.E, 305e6, TUBE.area, TUBE.i22
    r = np.sqrt(I / A)
    crossover = np.pi * np.sqrt(2 * E / Sy) * r         # K L where the two curves meet
    long, short = 3 * crossover, 0.3 * crossover
    assert strength.buckling_load(E, Sy, A, I, long) == pytest.approx(np.pi ** 2 * E * I
                                                                      / long ** 2)
    johnson = A * Sy * (1 - Sy * (short / r) ** 2 / (4 * np.pi ** 2 * E))
    assert strength.buckling_load(E, Sy, A, I, short) == pytest.approx(johnson)
    at = strength.buckling_load(E, Sy, A, I, crossover)
    assert at == pytest.approx(A * Sy / 2, rel=1e-9)                    # both give Sy / 2 there
    assert strength.buckling_load(E, Sy, A, I, 1e-6) == pytest.approx(A * Sy, rel=1e-6)


@pytest.fixture(scope="module")
def example():
    vehicle = load_vehicle(EXAMPLE)
    result = strength.run(vehicle, [twist.twist_load_case(vehicle)],
                          MeshOptions(order=1, elements_per_member=2))
    return vehicle, result


def test_example_twist_reserve_factors_use_the_welded_yield_at_joints(example):
    vehicle, result = example
    rows = result.rows()
    assert len(rows) == len(result.tubes) == len(vehicle.frame.members)
    worst = rows[0]
    tube = next(t for t in result.tubes if t.name == worst["member"])
    allowable = STEEL.welded_yield if tube.at_weld[0] else STEEL.yield_strength
    assert worst["reserve_factor"] == pytest.approx(allowable / tube.max_von_mises_pa[0])
    assert result.response.force_unbalance[0] < 1e-8     # the twist case balances itself
    # mirror symmetry of the frame: the twist loads left and right members alike
    by = {t.name: t.max_von_mises_pa[0] for t in result.tubes}
    assert by["FLCAA1-FLOOR2"] == pytest.approx(by["FLOOR2-FLCAA2"], rel=1e-6)


def test_cli_strength_writes_tables_and_pictures(tmp_path):
    loads = tmp_path / "loads"
    res = CliRunner().invoke(app, ["loads", str(EXAMPLE), "--order", "1", "--elements", "2",
                                   "--state", "bump:0,0,3", "--out", str(loads)])
    assert res.exit_code == 0, res.output
    out = tmp_path / "s"
    res = CliRunner().invoke(app, ["strength", str(EXAMPLE), "--loads",
                                   str(loads / "loadcases.yaml"), "--order", "1",
                                   "--elements", "2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    for f in ("strength.csv", "strength.md", "critical.csv", "utilisation.png",
              "utilisation.vtk", "summary.json"):
        assert (out / f).exists(), f
    s = json.loads((out / "summary.json").read_text())
    assert s["load_cases"] == ["bump", "twist 600 N (Table 4.1)"]
    assert 0 < s["minimum_reserve_factor"] < 100 and s["critical_member"]
