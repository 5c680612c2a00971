"""Lab exports as coupon records (issue 29, items 2 and 4; docs/testdata.md): an Instron
Bluehill-style raw data export (metadata rows, the names row, a units row in parentheses,
strains in %), a lab's own ';' CSV with decimal commas, German names mapped by coupons.yaml's
``columns`` and a units row in kN and microstrain, and a generic CSV with a units row
(tests/data/coupons_lab, made-up linear curves of a lamina whose constants are known). One
specimen per test: reported without a spread; the stress-strain plots with the chord lines."""

from __future__ import annotations

import json

import pytest
from typer.testing import CliRunner

from chassisfe.analyses.testdata.coupons import reduce_coupons
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.io.coupon_file import load_coupons, read_record

from paths import DATA

LAB = DATA / "coupons_lab"


def test_lab_exports_reduce_to_the_known_lamina():
    result = reduce_coupons(load_coupons(LAB))
    s = result.statistics
    assert s["E1"].mean == pytest.approx(135e9, rel=1e-6)        # Bluehill, strain in %
    assert s["nu12"].mean == pytest.approx(0.30, rel=1e-6)
    assert s["E2"].mean == pytest.approx(9.0e9, rel=1e-5)        # ';', decimal comma, kN, ue
    assert s["G12"].mean == pytest.approx(5.0e9, rel=1e-6)       # units row N, ue
    assert s["xt"].mean == pytest.approx(1620e6, rel=1e-6)       # the peak, not the break
    for stat in s.values():                                      # one specimen: no spread
        assert stat.n == 1 and stat.std is None and stat.cv_percent is None


def test_coupons_command_plots_and_reports_no_spread(tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["coupons", str(LAB), "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "n = 1: one specimen, no spread" in res.output and "std 0" not in res.output
    measured = json.loads((out / "summary.json").read_text())["measured"]
    assert measured["E1_mpa"]["std"] is None and measured["E1_mpa"]["cv_percent"] is None
    assert "std" not in (out / "specimens.csv").read_text()
    for test in ("tension_0", "tension_90", "shear_pm45"):
        png = out / f"coupons_{test}.png"
        assert png.is_file() and png.read_bytes()[:4] == b"\x89PNG"


def test_lab_export_errors_name_file_line_and_column(tmp_path):
    p = tmp_path / "c.csv"
    p.write_text('"Time","Load","Strain 1"\n"(s)","(mm)","(%)"\n"0","0","0"\n"1","2","3"\n')
    with pytest.raises(InputError, match=r"c.csv:2: Load: unit '\(mm\)' is not a unit of force"):
        read_record(p)
    p.write_text("Zeit;Kraft;Dehnung\ns;kN;%\n0;0;0\n1;1,5;0,1\n")
    with pytest.raises(InputError, match=r"c.csv:1: no column 'Force'"):
        read_record(p, columns={"load": "Force", "axial": "Dehnung"})
    load, axial, transverse = read_record(p, columns={"load": "Kraft", "axial": "Dehnung"})
    assert load[1] == pytest.approx(1500.0) and axial[1] == pytest.approx(1e-3)
    assert transverse is None
    p.write_text("Load (N),Strain 1 (%),Axial strain (%)\n0,0,0\n1,1,1\n")
    with pytest.raises(InputError, match=r"axial given twice \(Strain 1, Axial strain\)"):
        read_record(p)
