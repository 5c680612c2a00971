"""Every CLI command runs on a small vehicle and writes what it promises."""

import csv
import json
from pathlib import Path

import xarray as xr
from typer.testing import CliRunner

from chassisfe.cli import app

DATA = Path(__file__).parent / "data"
BOX = str(DATA / "box_vehicle")
runner = CliRunner()


def _ok(args):
    result = runner.invoke(app, args)
    assert result.exit_code == 0, result.output
    return result


def _rows(path):
    with open(path, newline="") as handle:
        return list(csv.DictReader(handle))


def test_modal_vehicle_and_appendix_b_files(tmp_path):
    _ok(["modal", BOX, "--modes", "8", "--out", str(tmp_path / "m")])
    rows = _rows(tmp_path / "m" / "modes.csv")
    assert {"mode", "frequency_hz", "kind", "generalized_mass"} <= set(rows[0])
    assert [r["kind"] for r in rows[:6]] == ["rigid"] * 6
    assert {r["kind"] for r in rows[6:]} <= {"torsion", "lateral_bending", "bending", "other"}
    assert "torsion" in {r["kind"] for r in rows}
    summary = json.loads((tmp_path / "m" / "summary.json").read_text())
    assert summary["mass_kg"] > 0 and summary["n_elements"] > 0 and "time_s" in summary
    ds = xr.open_dataset(tmp_path / "m" / "modal.nc")
    assert ds.sizes["mode"] == 8
    assert list((tmp_path / "m").glob("*.vtk")) and list((tmp_path / "m").glob("*.png"))
    _ok(["modal", "--nodes", str(DATA / "appendix_b" / "nodes.inp"), "--lines",
         str(DATA / "appendix_b" / "lines.inp"), "--units", "in", "--modes", "6",
         "--out", str(tmp_path / "f")])
    a = _rows(tmp_path / "f" / "modes.csv")
    assert float(a[6]["frequency_hz"]) == float(rows[6]["frequency_hz"])


def test_twist_writes_the_distribution(tmp_path):
    _ok(["twist", BOX, "--loads", "50:600:50", "--out", str(tmp_path / "t")])
    rows = _rows(tmp_path / "t" / "twist.csv")
    assert list(rows[0])[:4] == ["station", "x_m", "load_n", "angle_deg"]
    assert len(rows) == 4 * 12
    summary = json.loads((tmp_path / "t" / "summary.json").read_text())
    assert summary["stiffness_nm_per_deg"] > 0
    assert summary["references"]["rigid (spider)"] > 5 * summary["stiffness_nm_per_deg"]
    for name in ("twist_distribution_50N.png", "twist_distribution_600N.png", "twist.nc",
                 "twist.md", "twist_vs_load.png"):
        assert (tmp_path / "t" / name).exists()


def test_study_and_export_ccx(tmp_path):
    _ok(["study", BOX, "--modes", "6", "--out", str(tmp_path / "s")])
    table = _rows(tmp_path / "s" / "variants.csv")
    assert [r["variant"] for r in table] == ["base", "rigid"]
    assert (tmp_path / "s" / "report.html").exists()
    summary = json.loads((tmp_path / "s" / "summary.json").read_text())
    phases = {"load", "variants", "writing", "report", "total"}
    assert set(summary["wall_s"]) == phases == set(summary["cpu_s"])
    assert set(summary["phases_s"]["cpu_s"]) == {"chassis", "twist", "free_free_modes"}
    assert summary["wall_s"]["total"] >= summary["wall_s"]["writing"] > 0
    _ok(["export-ccx", BOX, "--out", str(tmp_path / "c")])
    assert "*FREQUENCY" in (tmp_path / "c" / "modal.inp").read_text()
    assert "*RIGID BODY" in (tmp_path / "c" / "twist.inp").read_text()
