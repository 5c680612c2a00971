"""Logged channels in (docs/testdata.md): the MoTeC, AiM and plain CSV readers with their
units, the channel map and its errors, and the processing both sides share: resampling,
the zero-phase low-pass, the alignment and the metrics, on signals whose answers are known."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy import signal

from chassisfe.analyses.testdata.correlation import measured_series
from chassisfe.analyses.testdata.recreations import logged_speed
from chassisfe.analyses.testdata.signals import (Series, estimate_lag, lowpass, metrics, process,
                                                 resample)
from chassisfe.errors import InputError
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.report.correlation import write_motec_csv

from paths import EXAMPLE

MOTEC = '''"Format","MoTeC CSV File",,,"Workbook","Book1"
"Venue","Test Track",,,"Worksheet","Suspension"
"Vehicle","FSAE",,,"Vehicle Desc",""
"Driver","A Driver",,,"Engine ID",""
"Device","ADL3"
"Comment","",,,"Session","1"
"Log Date","12/05/2024",,,"Origin Time","0","s"
"Log Time","10:15:01",,,"Start Time","0","s"
"Sample Rate","100","Hz",,"End Time","0.03","s"
"Duration","0.03","s",,"Start Distance","0","m"
"Range","entire outing"
"Beacon Markers",""
"Segment Times",""


"Time","Ground Speed","Damper Pos FL","Wheel Speed FL","G Force Vert","Time"
"s","km/h","mm","rpm","G","min"


"0.000","36.0","1.0","300","-1.0","0"
"0.010","36.0","2.0","300","-1.1","0.000167"
"0.020","37.8","","300","-0.9","0.000333"
"0.030","36.0","4.0","300","-1.0","0.0005"
'''

AIM = '''"Format","AiM CSV File"
"Venue","Test Track"
"Vehicle","FSAE"
"User","A Driver"
"Data Source","AiM EVO4"
"Comment",""
"Date","Sunday, May 12, 2024"
"Time","10:15 AM"
"Sample Rate","50"
"Duration","0.06"
"Segment","Session"
"Beacon Markers",""
"Segment Times",""

"Time","GPS Speed","Damper FL","InlineAcc"
"Time","GPS Speed","Damper FL","InlineAcc"
"sec","km/h","mm","g"
"","1","2","3"

"0.00","72.0","10.0","0.10"
"0.02","72.0","10.5","0.20"
"0.04","72.0","11.0","0.30"
'''


def test_motec_export_is_read_with_its_units(tmp_path):
    p = tmp_path / "run.csv"
    p.write_text(MOTEC)
    lg = read_log(p)
    assert lg.format == "motec"
    assert lg.metadata["Venue"] == "Test Track" and lg.metadata["Sample Rate"] == "100"
    assert lg.metadata["Worksheet"] == "Suspension" and lg.metadata["End Time"] == "0.03"
    assert np.allclose(lg.time, [0, 0.01, 0.02, 0.03]) and lg.sample_rate == pytest.approx(100)
    assert np.allclose(lg.channels["Ground Speed"].values, [10, 10, 10.5, 10])
    d = lg.channels["Damper Pos FL"].values
    assert d[0] == pytest.approx(1e-3) and math.isnan(d[2])           # empty cell: NaN
    assert lg.channels["Wheel Speed FL"].values[0] == pytest.approx(10 * math.pi)
    assert lg.channels["G Force Vert"].values[0] == pytest.approx(-9.80665)
    assert lg.channels["Time (2)"].values[-1] == pytest.approx(0.03)   # a repeated name


def test_aim_export_is_read_with_its_units(tmp_path):
    p = tmp_path / "aim.csv"
    p.write_text(AIM)
    lg = read_log(p)
    assert lg.format == "aim" and lg.metadata["Data Source"] == "AiM EVO4"
    assert np.allclose(lg.time, [0, 0.02, 0.04])
    assert np.allclose(lg.channels["GPS Speed"].values, 20.0)
    assert np.allclose(lg.channels["Damper FL"].values, [0.010, 0.0105, 0.011])
    assert lg.channels["InlineAcc"].values[2] == pytest.approx(0.3 * 9.80665)


def test_plain_csv_units_in_names_a_row_or_the_map(tmp_path):
    p = tmp_path / "a.csv"
    p.write_text("time [ms],speed (km/h),damper [in]\n0,36,1\n10,36,2\n")
    lg = read_log(p)
    assert lg.format == "plain" and np.allclose(lg.time, [0, 0.01])
    assert np.allclose(lg.channels["damper"].values, [0.0254, 0.0508])
    p.write_text("t,speed,damper\ns,m/s,mm\n0,1,1\n1,1,2\n")
    assert read_log(p).channels["damper"].values[1] == pytest.approx(2e-3)
    p.write_text("time,damper\n0,1\n1,2\n")
    assert read_log(p, {"damper": "mm"}).channels["damper"].values[1] == pytest.approx(2e-3)


@pytest.mark.parametrize("text, message", [
    ("time,damper [bananas]\n0,1\n1,2\n", r"a.csv:1: damper: unknown unit 'bananas'"),
    ("time,damper [degC]\n0,1\n1,2\n", r"a.csv:1: damper: unit 'degC' is not a unit of "
                                         "length"),
    ("time,damper\n0,1\n1,2\n", r"a.csv:1: damper: unit '\(none\)' is not a unit of length, "
                                 r"which a spring_dl channel needs \(give it as units:"),
    ("time,damper\n0,1\n0,2\n", r"a.csv:3: time: time must increase"),
    ("time,damper\n0,1\n1,x\n", r"a.csv:3: not a number"),
    ("speed,damper\n0,1\n1,2\n", "no time column"),
    ("time,damper\n0,1\n1,2,3\n", r"a.csv:3: 3 values"),
])
def test_bad_logs_name_file_and_line(tmp_path, text, message):
    p = tmp_path / "a.csv"
    p.write_text(text)
    with pytest.raises(InputError, match=message):
        read_log(p, quantities={"damper": "spring_dl"})


MAP = """\
test: {kind: bump, height_mm: 20, length_mm: 100, after_s: 0.2}
processing: {rate_hz: 200, cutoff_hz: 30}
channels:
  Damper Pos FL: {quantity: spring_dl, corner: LF, sign: -1}
  Ground Speed: {quantity: speed}
  Wheel Speed FL: {quantity: wheel_speed, corner: LF}
  G Force Vert: {quantity: acceleration, axis: z, node: FB1}
  Time (2): {quantity: strain, member: [FB1, FB2], position: 0.5, gauge_factor: 2.1,
             angle_deg: 90}
"""


def test_channel_map_and_measured_quantities(tmp_path):
    (tmp_path / "run.csv").write_text(MOTEC)
    (tmp_path / "map.yaml").write_text(MAP)
    cmap = load_channel_map(tmp_path / "map.yaml")
    assert cmap.rate == 200 and cmap.test.height == pytest.approx(0.02)
    fl = next(c for c in cmap.channels if c.channel == "Damper Pos FL")
    assert fl.sign == -1 and fl.fit and not cmap.of("speed")[0].fit
    s = measured_series(read_log(tmp_path / "run.csv"), cmap, load_vehicle(EXAMPLE))
    assert s["Damper Pos FL"].values[0] == pytest.approx(-1e-3)
    r = load_vehicle(EXAMPLE).suspension.axles["front"].tyre.radius
    assert s["Wheel Speed FL"].values[0] == pytest.approx(10 * math.pi * r)   # rpm x radius
    # the logger's strain (gauge factor 2.0) corrected to the gauge's 2.1
    assert s["Time (2)"].values[-1] == pytest.approx(0.03 * 2.0 / 2.1)
    assert logged_speed(s, cmap) == pytest.approx(10.125)


@pytest.mark.parametrize("edit, message", [
    (("quantity: speed", "quantity: velocity"), r"map.yaml:5: channels.Ground Speed.quantity: "
                                                "unknown quantity"),
    (("corner: LF, sign: -1", "sign: -1"), "a spring_dl channel needs corner"),
    (("cutoff_hz: 30", "cutoff_hz: 120"), "below the Nyquist frequency"),
    (("sign: -1", "sign: 2"), "must be 1 or -1"),
    (("kind: bump", "kind: drift"), r"map.yaml:1: test.kind: must be one of bump"),
    (("angle_deg: 90", "angle_deg: 90, direction: hoop"), "direction: must be one of axial"),
    (("angle_deg: 90", "facing: [0, 0]"), "facing: must be a direction"),
    (("angle_deg: 90", "facing: [0, 0, 0]"), "facing: must not be zero"),
])
def test_bad_channel_map_names_the_field(tmp_path, edit, message):
    (tmp_path / "map.yaml").write_text(MAP.replace(*edit))
    with pytest.raises(InputError, match=message):
        load_channel_map(tmp_path / "map.yaml")


def test_lowpass_is_zero_phase_and_resampling_linear():
    rate = 500.0
    t = np.arange(0, 2, 1 / rate)
    slow = np.sin(2 * np.pi * 2 * t)
    y = slow + 0.5 * np.sin(2 * np.pi * 150 * t)
    f = lowpass(y, rate, 30.0)
    inner = slice(100, -100)
    assert np.max(np.abs(f[inner] - slow[inner])) < 5e-3     # no phase lag at 2 Hz
    tt, yy = resample(np.array([0.0, 1.0, 3.0]), np.array([0.0, 2.0, 6.0]), 2.0)
    assert np.allclose(tt, np.arange(7) / 2) and np.allclose(yy, 2 * tt)


def test_alignment_recovers_a_fractional_offset():
    """A pulse on the log's clock 1.2345 s later than the model's: found to a small fraction
    of a 2 ms sample after the same processing on both sides."""
    rate = 500.0
    class Map:
        pass
    cm = Map()
    cm.rate, cm.cutoff, cm.order = rate, 40.0, 4

    def pulse(t):
        return np.exp(-((t - 0.5) / 0.03) ** 2) - 0.5 * np.exp(-((t - 0.6) / 0.02) ** 2)
    ts = np.sort(np.r_[np.linspace(0, 1, 300), np.linspace(0.45, 0.65, 900)])   # uneven
    sim = process(Series("a", "a", "m", ts, pulse(ts)), cm, 0.2, 0.9)
    tl = np.arange(0, 3, 1 / rate)
    meas = process(Series("a", "a", "m", tl, pulse(tl - 1.2345)), cm)
    lag = estimate_lag({"a": meas}, {"a": sim}, ["a"], rate)
    assert lag == pytest.approx(1.2345, abs=0.05 / rate)


def test_metrics_by_hand():
    m = np.array([0.0, 1.0, 2.0, 3.0, 2.0])
    s = np.array([0.0, 1.5, 2.0, 2.5, 2.0])
    k = metrics(m, s, 100.0)
    assert k["rms_error"] == pytest.approx(math.sqrt(0.5 / 5))
    assert k["nrms"] == pytest.approx(math.sqrt(0.1) / 3)
    ss_tot = np.sum((m - 1.6) ** 2)
    assert k["r2"] == pytest.approx(1 - 0.5 / ss_tot)
    assert k["peak_error"] == pytest.approx(2.5 - 3.0)
    c = signal.correlate(m - m.mean(), m - m.mean())
    assert metrics(m, m, 100.0)["lag_s"] == 0.0 and np.argmax(c) == len(m) - 1


def test_motec_writer_round_trip(tmp_path):
    t = 2.0 + np.arange(50) / 200.0
    x = np.sin(t)
    p = write_motec_csv(tmp_path / "w.csv", t, {"Damper Pos FL": ("mm", 1e-3 * x),
                                                "Ground Speed": ("km/h", 10 + 0 * t)})
    lg = read_log(p)
    assert lg.format == "motec" and np.allclose(lg.time, t, rtol=0, atol=1e-12)
    assert np.allclose(lg.channels["Damper Pos FL"].values, 1e-3 * x, rtol=1e-12)
    assert np.allclose(lg.channels["Ground Speed"].values, 10.0, rtol=1e-12)


def test_metrics_mean_something():
    """R^2 and NRMSE only where the signal varies (a constant speed with its noise: none); the
    peak error between extremes of the same sign (a gauge swinging +-178 ue either way)."""
    rate, rng = 500.0, np.random.default_rng(0)
    t = np.arange(0, 1, 1 / rate)
    speed = 10.0 + rng.normal(0, 0.05, len(t))            # raw, its own noise
    class Map:
        pass
    cm = Map()
    cm.rate, cm.cutoff, cm.order = rate, 40.0, 4
    m = process(Series("v", "v", "m/s", t, speed), cm).values
    noise = 0.05 * math.sqrt(2 * 40.0 / rate)
    k = metrics(m, np.full_like(m, 10.0), rate, noise)
    assert not k["varies"] and math.isnan(k["r2"]) and math.isnan(k["nrms"])
    assert abs(k["mean_error"]) < 0.01 and k["rms_error"] < 0.05
    g = 178e-6 * np.sin(2 * np.pi * 2 * t)
    k = metrics(g, -g[::-1] * 1.02, rate, 1e-6)               # the same swing, in antiphase
    assert k["varies"] and k["peak_kind"] == "max"
    assert k["peak_error"] == pytest.approx(0.02 * g.max(), rel=1e-9)   # not -356 ue
