"""A strain-gauged static twist against the model (docs/testdata.md), synthetic: the example
frame with two tube groups' modulus perturbed (FRONT_FLOOR E x 0.90, REAR_SIDE E x 1.07) is
twisted by a load cycle on the rig; its gauges (axial, +45 and a torsion pair on four tubes),
with 2 microstrain of noise and 2 N on the load cell, are written as a MoTeC CSV whose clock
starts at 3.2173 s. From the nominal frame the correlation recovers both moduli within 2 %,
with 95 % intervals that contain the truth; the command line runs on the same log. Static
solves only (fast)."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.testdata.calibration import calibrate, parameter_value, with_parameters
from chassisfe.analyses.testdata.correlation import compare, measured_series, synthetic_log
from chassisfe.analyses.testdata.recreations import CorrelateOptions, run_test
from chassisfe.analyses.testdata.signals import Series
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.report.correlation import write_motec_csv

from paths import EXAMPLE

MAP = """\
test: {kind: twist, support: spider}
processing: {rate_hz: 100, cutoff_hz: 10, order: 4}
channels:
  Load Cell:  {quantity: twist_load}
  SG Floor 0:  {quantity: strain, member: [FLCAA1, FLOOR2], position: 0.5, angle_deg: 0,
                gauge_factor: 2.1}
  SG Floor 90: {quantity: strain, member: [FLOOR2, FLCAA1], position: 0.4, angle_deg: 90,
                gauge_factor: 2.1}
  SG Rear top: {quantity: strain, member: [MH1, RLCAF1], position: 0.5, facing: [0, 0, -1],
                gauge_factor: 2.1}
  SG Rear 45:  {quantity: strain, member: [MH1, RLCAF1], position: 0.3, angle_deg: 60,
                direction: "+45", gauge_factor: 2.1}
  SG Rack:     {quantity: strain, member: [RACKRING1, RACK1], position: 0.5,
                direction: torsion, gauge_factor: 2.1}
"""
NAMES = ("tube_stiffness:FRONT_FLOOR", "tube_stiffness:REAR_SIDE")
TRUTH = np.array([0.90, 1.07])
START, RATE = 3.2173, 100.0
NOISE = {"Load Cell": 2.0, **{n: 2e-6 for n in ("SG Floor 0", "SG Floor 90", "SG Rear top",
                                                "SG Rear 45", "SG Rack")}}


def _load_cycle(t):
    """0 -> 600 N -> -600 N -> 0 over 8 s, smoothly (the rig's load cell, N)."""
    return 600.0 * np.sin(2 * np.pi * t / 8.0) * np.sin(np.pi * t / 8.0) ** 2


@pytest.fixture(scope="module")
def measurement(tmp_path_factory):
    d = tmp_path_factory.mktemp("twist")
    vehicle = load_vehicle(EXAMPLE)
    (d / "channels.yaml").write_text(MAP)
    cmap = load_channel_map(d / "channels.yaml")
    p0 = np.array([parameter_value(vehicle, n) for n in NAMES])
    truth = with_parameters(vehicle, dict(zip(NAMES, p0 * TRUTH)))
    t = np.arange(0.0, 8.0 + 0.5 / RATE, 1.0 / RATE)
    load = {"Load Cell": Series("Load Cell", "", "N", t, _load_cycle(t))}
    ds = run_test(truth, load, cmap, CorrelateOptions())
    tl, values = synthetic_log(ds, cmap, START, RATE, NOISE, seed=3, t0=0.0)
    channels = {n: ("kN" if n == "Load Cell" else "ue", v) for n, v in values.items()}
    write_motec_csv(d / "twist.csv", tl, channels, {"Venue": "rig", "Vehicle": "fsae2012"})
    return d, vehicle, cmap, p0


def test_twist_gauges_recover_tube_moduli(measurement):
    d, vehicle, cmap, p0 = measurement
    lg = read_log(d / "twist.csv")
    series = measured_series(lg, cmap, vehicle)
    assert lg.time[0] == pytest.approx(START)
    cal = calibrate(vehicle, series, cmap, NAMES, CorrelateOptions())
    truth = p0 * TRUTH
    assert np.all(np.abs(cal.fitted / truth - 1) < 0.02), cal.summary()
    assert np.all((cal.ci95[:, 0] <= truth) & (truth <= cal.ci95[:, 1])), cal.summary()
    assert cal.after.lag == 0.0                         # driven by the log's own load cell
    assert "Load Cell" in cal.after.metrics
    for name in NOISE:
        if name != "Load Cell":
            assert cal.after.metrics[name]["r2"] > 0.99
    # every gauge is closer after (a redundant frame: the gauges move by ~1 % for 10 % of E)
    for name in NOISE:
        if name != "Load Cell":
            assert cal.after.metrics[name]["rms_error"] < cal.before.metrics[name]["rms_error"]


def test_twist_needs_its_load_cell(measurement, tmp_path):
    d, vehicle, _, _ = measurement
    (tmp_path / "m.yaml").write_text(MAP.replace("  Load Cell:  {quantity: twist_load}\n", ""))
    cmap = load_channel_map(tmp_path / "m.yaml")
    series = measured_series(read_log(d / "twist.csv"), cmap, vehicle)
    with pytest.raises(InputError, match="one twist_load channel"):
        compare(series, run_test(vehicle, series, cmap, CorrelateOptions()), cmap)


def test_correlate_command_on_the_twist(measurement, tmp_path):
    d, *_ = measurement
    out = tmp_path / "out"
    res = CliRunner().invoke(app, ["correlate", str(EXAMPLE), "--log", str(d / "twist.csv"),
                                   "--map", str(d / "channels.yaml"), "--out", str(out),
                                   "--fit", "tube_stiffness:FRONT_FLOOR",
                                   "--fit", "tube_stiffness:REAR_SIDE"])
    assert res.exit_code == 0, res.output
    summary = json.loads((out / "summary.json").read_text())
    # a line per run of the fit (issue 27 item 6): its objective and parameters, plain text
    runs = [line for line in res.stderr.splitlines() if "evaluation " in line]
    assert len(runs) == summary["calibration"]["evaluations"]
    assert runs[0].strip().startswith("evaluation 1 of at most 37: objective ")
    assert "tube_stiffness:REAR_SIDE " in runs[-1] and " Pa" in runs[-1] and "left" in runs[-1]
    assert "\x1b" not in res.stderr and "\r" not in res.stderr
    fitted = summary["calibration"]["parameters"]["tube_stiffness:FRONT_FLOOR"]
    assert fitted["units"] == "Pa"
    assert fitted["change_percent"] == pytest.approx(-10.0, abs=2.0)
    assert (out / "overlay_SG_Floor_0.png").is_file()
    bad = CliRunner().invoke(app, ["correlate", str(EXAMPLE), "--log", str(d / "twist.csv"),
                                   "--map", str(d / "channels.yaml"), "--out", str(tmp_path / "x"),
                                   "--fit", "tube_stiffness:NO_SUCH_GROUP"])
    assert bad.exit_code == 2 and "no line group or member 'NO_SUCH_GROUP'" in bad.output
