"""The bundled example log (issue 29, item 5; docs/testdata.md): examples/fsae2012/logs holds a
SYNTHETIC twist-rig log made by its script from a chassisfe run with a known change
(FRONT_FLOOR's E x 0.92) and noise, and its channel map. The README's command fits the change
back within its stated 95 % interval, notes the unmapped channels, writes the metrics in
microstrain with a pass/fail per channel and the report page; the script reproduces the
committed log."""

from __future__ import annotations

import csv
import importlib.util
import json

import pytest
from typer.testing import CliRunner

from chassisfe.cli import app

from paths import EXAMPLE

LOGS = EXAMPLE / "logs"
pytestmark = pytest.mark.slow          # a handful of static solves: 8-10 s in all


def _script():
    spec = importlib.util.spec_from_file_location("make_twist_log", LOGS / "make_twist_log.py")
    mod = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(mod)
    return mod


def test_the_readme_command_recovers_the_known_change(tmp_path):
    out = tmp_path / "out"
    res = CliRunner().invoke(app, [
        "correlate", str(EXAMPLE), "--log", str(LOGS / "twist_rig_synthetic.csv"),
        "--map", str(LOGS / "twist_rig_channels.yaml"), "--fit", "tube_stiffness:FRONT_FLOOR",
        "--out", str(out)])
    assert res.exit_code == 0, res.output
    assert "4 channels not in the map, not read: Rig Temp (C)" in " ".join(res.output.split())
    summary = json.loads((out / "summary.json").read_text())
    p = summary["calibration"]["parameters"]["tube_stiffness:FRONT_FLOOR"]
    truth = _script().TRUTH * p["nominal"]
    assert p["ci95"][0] <= truth <= p["ci95"][1], p
    assert abs(p["fitted"] / truth - 1) < 0.01, p
    assert set(summary["ignored_channels"]) == {"Rig Temp", "Bridge Excitation",
                                                "Actuator Pos", "Sample Count"}
    after = summary["comparisons"]["after"]["metrics"]
    assert after["SG Floor Top"]["units"] == "µε" and after["SG Floor Top"]["pass"] is True
    assert after["SG Floor Top"]["r2"] > 0.99 and abs(after["SG Floor Top"]["peak_measured"]) > 200
    rows = list(csv.DictReader(open(out / "metrics.csv", encoding="utf-8")))
    assert {r["units"] for r in rows} == {"µε", "N"} and {r["pass"] for r in rows} == {"True"}
    assert (out / "history.nc").is_file()              # the fitted twist's run
    page = (out / "report.html").read_text()
    assert "SG Floor Top" in page and "95 % interval" in page


def test_the_script_reproduces_the_committed_log(tmp_path):
    fresh = _script().make(tmp_path / "log.csv")
    assert fresh.read_text() == (LOGS / "twist_rig_synthetic.csv").read_text()
