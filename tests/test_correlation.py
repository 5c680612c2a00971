"""The must-show synthetic test (docs/testdata.md): a measurement made by the model with known
perturbed parameters (front damper rate +15 %, front tyre stiffness -15 %), sensor noise and a
time offset, written as a MoTeC i2 CSV export (with a strain gauge, compared, not fitted);
the correlation recovers the offset within one sample and the parameters within 2 %, with
95 % intervals that contain the truth. Plus the command line on the same log. Short bumps
on a coarse chassis mesh (multibody: slow)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.testdata.calibration import calibrate, parameter_value, with_parameters
from chassisfe.analyses.testdata.correlation import measured_series, synthetic_log
from chassisfe.analyses.testdata.recreations import (CorrelateOptions, logged_speed, recreate,
                                                     with_gauges)
from chassisfe.cli import app
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.report.correlation import write_motec_csv

from paths import EXAMPLE

pytest.importorskip("exudyn")
pytestmark = pytest.mark.slow

MAP = """\
test: {kind: bump, height_mm: 25.4, length_mm: 101.6, after_s: 0.15}
processing: {rate_hz: 500, cutoff_hz: 40, order: 4}
channels:
  Damper Pos FL: {quantity: spring_dl, corner: LF}
  Damper Pos FR: {quantity: spring_dl, corner: RF}
  Damper Pos RL: {quantity: spring_dl, corner: LR}
  Damper Pos RR: {quantity: spring_dl, corner: RR}
  Ground Speed: {quantity: speed}
  Pitch Rate: {quantity: angular_rate, axis: y}
  Steer: {quantity: rack_travel}
  SG Floor: {quantity: strain, member: [FLCAA1, FLOOR2], position: 0.5, facing: [0, 0, -1],
             gauge_factor: 2.1, fit: false}
"""
NAMES = ("front_damper_rate", "front_tyre_stiffness")
TRUTH = np.array([1.15, 0.85])
OFFSET, RATE = 3.2173, 500.0
OPTIONS = CorrelateOptions(model_kwargs=dict(
    n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2)))
UNITS = {"Ground Speed": "km/h", "Pitch Rate": "deg/s", "SG Floor": "ue"}
NOISE = {**{f"Damper Pos {k}": 5e-5 for k in ("FL", "FR", "RL", "RR")},
         "Ground Speed": 0.05, "Pitch Rate": 0.002, "SG Floor": 1e-6}


@pytest.fixture(scope="module")
def measurement(tmp_path_factory):
    """The synthetic MoTeC log (50 um damper-pot noise, 0.05 m/s speed noise) at 10 m/s."""
    d = tmp_path_factory.mktemp("synthetic")
    vehicle = load_vehicle(EXAMPLE)
    (d / "channels.yaml").write_text(MAP)
    cmap = load_channel_map(d / "channels.yaml")
    p0 = np.array([parameter_value(vehicle, n) for n in NAMES])
    truth = with_parameters(vehicle, dict(zip(NAMES, p0 * TRUTH)))
    ds = with_gauges(recreate(truth, 10.0, cmap, OPTIONS), cmap)
    t, values = synthetic_log(ds, cmap, OFFSET, RATE, NOISE, seed=1)
    channels = {n: (UNITS.get(n, "mm"), v) for n, v in values.items()}
    channels["Steer"] = ("mm", np.zeros_like(t))
    write_motec_csv(d / "run.csv", t, channels, {"Venue": "synthetic", "Vehicle": "fsae2012"})
    return d, vehicle, cmap, p0


def test_calibration_recovers_offset_and_parameters(measurement):
    d, vehicle, cmap, p0 = measurement
    lg = read_log(d / "run.csv")
    assert lg.format == "motec"
    series = measured_series(lg, cmap, vehicle)
    speed = logged_speed(series, cmap)
    assert speed == pytest.approx(10.0, rel=1e-3)
    cal = calibrate(vehicle, series, cmap, NAMES, OPTIONS)
    truth = p0 * TRUTH
    assert abs(cal.after.lag - OFFSET) < 1.0 / RATE                  # within one sample
    assert np.all(np.abs(cal.fitted / truth - 1) < 0.02), cal.summary()
    assert np.all((cal.ci95[:, 0] <= truth) & (truth <= cal.ci95[:, 1])), cal.summary()
    before = {n: m["r2"] for n, m in cal.before.metrics.items()}
    after = {n: m["r2"] for n, m in cal.after.metrics.items()}
    assert after["Damper Pos FL"] > before["Damper Pos FL"]
    assert after["Damper Pos FL"] > 0.99
    assert "Steer" in cal.after.not_simulated
    # the strain gauge from the chassis's modal coordinates, compared but not fitted
    assert "SG Floor" not in cal.after.not_simulated
    assert after["SG Floor"] > 0.95, cal.after.metrics["SG Floor"]


def test_correlate_command(measurement, tmp_path):
    d, *_ = measurement
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["correlate", str(EXAMPLE), "--log", str(d / "run.csv"),
                                   "--map", str(d / "channels.yaml"), "--out", str(out)])
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "summary.json").read_text())
    model = summary["comparisons"]["model"]
    assert abs(model["lag_s"] - OFFSET) < 1.0 / RATE
    assert model["metrics"]["Damper Pos RL"]["r2"] > 0.9
    assert (out / "metrics.csv").is_file() and (out / "overlay_Damper_Pos_FL.png").is_file()
    assert (out / "history.nc").is_file()
