"""Material cards from coupon tests (docs/testdata.md): the ASTM D3039 / D3518 reductions
against hand calculation on a made-up specimen set, the statistics, the file formats and
their errors, and the round trip card -> simulated coupons (CLT) -> reduced card."""

from __future__ import annotations

import math

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.testdata.coupons import reduce_coupons, simulated_coupons
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.laminate import build_laminate
from chassisfe.io.coupon_file import load_coupons
from chassisfe.io.material_card import load_material_card
from chassisfe.model.layup import parse_layup
from chassisfe.model.materials import AS4_3501_6, GLASS_POLYMER
from chassisfe.report.material_card import write_card, write_coupon_records

CARD_FIELDS = ("E1", "E2", "E3", "nu12", "nu13", "nu23", "G12", "G13", "G23", "xt", "xc",
               "yt", "yc", "s12", "rho")


def _csv(path, header, rows, comment="# made-up specimen"):
    path.write_text(comment + "\n" + header + "\n"
                    + "\n".join(",".join(str(v) for v in r) for r in rows) + "\n")


@pytest.fixture
def made_up(tmp_path):
    """Two 0 deg, one 90 deg, two +-45 and one 0 deg compression coupon, chosen so that the
    standards' formulas can be worked by hand (the numbers in the test)."""
    d = tmp_path / "coupons"
    d.mkdir()
    # 0 deg #1: 15 x 1 mm, samples exactly on the chord points
    _csv(d / "t0-1.csv", "time_s,load_N,axial_strain,transverse_strain",
         [(0, 0, 0, 0), (1, 2100, 0.001, -0.0003), (2, 4300, 0.002, -0.0006),
          (3, 6450, 0.003, -0.00086), (4, 30000, 0.0135, -0.004), (5, 100, 0.0136, -0.004)])
    # 0 deg #2: 15 x 1.0 mm, kN and microstrain, chord points between samples
    _csv(d / "t0-2.csv", "load_kN,axial_microstrain,transverse_microstrain",
         [(0, 0, 0), (1.6, 800, -240), (2.4, 1200, -360), (5.6, 2800, -812),
          (6.4, 3200, -940), (31.5, 15000, -4300)])
    # 90 deg: 25 x 2 mm, extensometer with a 25 mm gauge length
    _csv(d / "t90-1.csv", "load_N,extension_mm",
         [(0, 0), (500, 0.025), (1500, 0.075), (2850, 0.14)])
    # +-45: 25 x 2 mm; gamma = eps_x - eps_y
    _csv(d / "s45-1.csv", "load_N,axial_strain,transverse_strain",
         [(0, 0, 0), (1400, 0.0012, -0.0008), (4200, 0.0036, -0.0024),
          (7000, 0.025, -0.02), (7200, 0.06, -0.05)])
    _csv(d / "s45-2.csv", "load_N,axial_strain,transverse_strain",
         [(0, 0, 0), (1300, 0.0012, -0.0008), (4000, 0.0036, -0.0024),
          (6600, 0.02, -0.018)])
    _csv(d / "c0-1.csv", "load_N,axial_strain", [(0, 0), (-10000, -0.005), (-18000, -0.009),
                                                  (-3000, -0.0095)])
    (d / "coupons.yaml").write_text("""\
material: made-up
source: test fixture
assumed: {nu23: 0.4, rho_kg_m3: 1550}
specimens:
  - {file: t0-1.csv, test: tension_0, width_mm: 15, thickness_mm: 1}
  - {file: t0-2.csv, test: tension_0, width_mm: 15, thickness_mm: 1.0}
  - {file: t90-1.csv, test: tension_90, width_mm: 25, thickness_mm: 2, gauge_length_mm: 25}
  - {file: s45-1.csv, test: shear_pm45, width_mm: 25, thickness_mm: 2}
  - {file: s45-2.csv, test: shear_pm45, width_mm: 25, thickness_mm: 2}
  - {file: c0-1.csv, test: compression_0, width_mm: 12, thickness_mm: 2}
""")
    return d


def test_reduction_is_the_standards_formulas_by_hand(made_up):
    r = reduce_coupons(load_coupons(made_up))
    s = r.statistics
    A0 = 15e-3 * 1e-3
    # D3039 chord modulus: (sigma(3000 ue) - sigma(1000 ue)) / 0.002
    e1_1 = (6450 - 2100) / A0 / 0.002
    # #2 interpolated: P(1000 ue) = 1600 + (2400 - 1600) * 200 / 400 = 2000 N,
    # P(3000 ue) = 5600 + (6400 - 5600) * 200 / 400 = 6000 N
    e1_2 = (6000 - 2000) / A0 / 0.002
    assert s["E1"].values == pytest.approx((e1_1, e1_2), rel=1e-14)
    assert s["E1"].values[0] == pytest.approx(145e9, rel=1e-14)
    assert s["E1"].values[1] == pytest.approx(4000 / 3e-8, rel=1e-14)
    # nu12 = -(eps_t(3000) - eps_t(1000)) / 0.002: #1 (-0.00086 + 0.0003) / 0.002 = 0.28;
    # #2 eps_t(1000) = -300 ue, eps_t(3000) = -812 - 128 * 0.5 = -876 ue -> 0.288
    assert s["nu12"].values == pytest.approx((0.28, 0.288), rel=1e-12)
    # strength P_max / A (the unloading sample after failure does not count)
    assert s["xt"].values == pytest.approx((30000 / A0, 31500 / A0), rel=1e-14)
    # 90 deg from the extensometer: eps = ext / 25 mm -> 0.001 at 0.025 mm, 0.003 at 0.075 mm
    A90 = 25e-3 * 2e-3
    assert s["E2"].values[0] == pytest.approx((1500 - 500) / A90 / 0.002, rel=1e-12)
    assert s["yt"].values[0] == pytest.approx(2850 / A90, rel=1e-14)
    # D3518: tau12 = P / (2 A), gamma12 = eps_x - eps_y: 0.002 at 1400 N, 0.006 at 4200 N
    g1 = (4200 - 1400) / (2 * A90) / 0.004
    g2 = (4000 - 1300) / (2 * A90) / 0.004
    assert s["G12"].values == pytest.approx((g1, g2), rel=1e-12)
    # shear strength: #1 passes gamma = 5 % between 0.045 (7000 N) and 0.11 (7200 N): the
    # stress at 5 %, 7000 + 200 * 0.005 / 0.065 N over 2 A; #2 fails at 6600 N, gamma 3.8 %
    p5 = 7000 + 200 * 0.005 / 0.065
    assert s["s12"].values == pytest.approx((p5 / (2 * A90), 6600 / (2 * A90)), rel=1e-12)
    assert s["xc"].values == pytest.approx((18000 / (12e-3 * 2e-3),), rel=1e-14)
    # statistics: mean, sample standard deviation (n - 1), CV
    m = (e1_1 + e1_2) / 2
    sd = math.sqrt(((e1_1 - m) ** 2 + (e1_2 - m) ** 2) / 1)
    assert s["E1"].mean == pytest.approx(m, rel=1e-14)
    assert s["E1"].std == pytest.approx(sd, rel=1e-12)
    assert s["E1"].cv_percent == pytest.approx(100 * sd / m, rel=1e-12)
    assert s["E2"].std is None and s["E2"].cv_percent is None and s["E2"].n == 1
    # the card: means, transversely isotropic where not measured, nu23 as given
    mat = r.material
    assert mat.E1 == pytest.approx(m, rel=1e-14)
    assert mat.E3 == mat.E2 and mat.nu13 == mat.nu12 and mat.G13 == mat.G12
    assert mat.nu23 == 0.4 and mat.G23 == pytest.approx(mat.E2 / 2.8, rel=1e-14)
    assert mat.rho == 1550 and mat.yc is None
    assert "E3" in r.assumed and "ASTM D3039" in mat.source


@pytest.mark.parametrize("card", [AS4_3501_6, GLASS_POLYMER])
def test_round_trip_card_to_coupons_to_card(card, tmp_path):
    """A card's CLT coupons (fe/laminate.py, noise-free) written in the input format and
    reduced give the card back (1e-9), through the card file."""
    write_coupon_records(simulated_coupons(card), tmp_path / "coupons")
    r = reduce_coupons(load_coupons(tmp_path / "coupons"))
    path = write_card(r.material, tmp_path / "card.yaml", r.summary()["measured"], r.assumed)
    back = load_material_card(path)
    for f in CARD_FIELDS:
        a, b = getattr(card, f), getattr(back, f)
        if a is None:      # a card without strengths: coupons loaded to 1 % strain
            assert f != "rho" or b is None
        else:
            assert b == pytest.approx(a, rel=1e-9), f
    # a read card works wherever a ply material does
    lam = build_laminate(parse_layup("[0/90]_s", back.name, 1.25e-4, materials={back.name: back}),
                         materials={back.name: back})
    assert lam.constants.Ex > 0


def test_cli_writes_the_card(made_up, tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["coupons", str(made_up), "--out", str(out)])
    assert res.exit_code == 0, res.output
    mat = load_material_card(out / "material.yaml")
    assert mat.E1 == pytest.approx((145e9 + 4000 / 3e-8) / 2, rel=1e-12)
    assert (out / "specimens.csv").is_file() and (out / "summary.json").is_file()


@pytest.mark.parametrize("edit, message", [
    (("t0-1.csv", "load_N,axial_strain\n0,0\n100,0.002\n"), "reaches only 2000 microstrain"),
    (("t0-1.csv", "force,axial_strain\n0,0\n1,1\n"),
         r"t0-1.csv:1: force: unit '\(none\)' is not a unit of force"),
        (("t0-1.csv", "time_s,axial_strain\n0,0\n1,1\n"), "no load column"),
    (("t0-1.csv", "load_N,axial_strain\n0,0\n1,x\n"), "t0-1.csv:3: not a number"),
])
def test_bad_records_name_file_and_line(made_up, edit, message):
    (made_up / edit[0]).write_text(edit[1])
    with pytest.raises(InputError, match=message):
        reduce_coupons(load_coupons(made_up))


def test_bad_coupons_yaml_names_the_field(made_up):
    text = (made_up / "coupons.yaml").read_text()
    (made_up / "coupons.yaml").write_text(text.replace("test: tension_90", "test: tension90"))
    with pytest.raises(InputError, match=r"coupons.yaml:7: specimens\[2\]\.test: unknown test"):
        load_coupons(made_up)
    (made_up / "coupons.yaml").write_text(text.replace("assumed: {nu23: 0.4, rho_kg_m3: 1550}",
                                                       "assumed: {rho_kg_m3: 1550}"))
    with pytest.raises(InputError, match="assumed.nu23"):
        reduce_coupons(load_coupons(made_up))


def test_simulated_coupon_is_clt(tmp_path):
    """The +-45 coupon's D3518 reduction is exact in CLT: tau12 = sigma_x / 2 and
    gamma12 = eps_x - eps_y in every ply of a balanced +-45 laminate."""
    c = simulated_coupons(AS4_3501_6, tests=["shear_pm45"], per_test=1)
    s = c.specimens[0]
    gamma = s.axial - s.transverse
    tau = s.load / (2 * s.area)
    assert np.allclose(tau[1:] / gamma[1:], AS4_3501_6.G12, rtol=1e-12)
