"""The connector-tyre constant-radius turn (thesis 6.2.1): roll towards the outside, the front
ground nodes' lateral acceleration, left/right mirror symmetry, bad input and the command line.
Short manoeuvres (10 deg of turn) on a coarse chassis mesh."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.manoeuvres.turn import TurnOptions, run, steering_input
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

pytest.importorskip("exudyn")

# multibody (exudyn): the slow lane (python -m pytest -m "not slow" leaves it out)
pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
# the thesis's Eq. 6.7 as written (the default is the rigid kinematics, tests/test_turn_line.py)
SHORT = TurnOptions(speed=8.0, radius=15.0, angle=math.radians(10), ramp_time=0.5,
                    hold_time=0.3, steer_time=0.3, kinematics="thesis",
                    mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def right(vehicle):
    return run(vehicle, SHORT)


@pytest.fixture(scope="module")
def left(vehicle):
    return run(vehicle, replace(SHORT, direction="left"))


def test_steering_input_gives_eq_6_4(right):
    s = right.summary()
    steer = np.mean(list(s["steer_deg_at_turn_start"].values()))
    assert steer == pytest.approx(math.degrees(1.6002 / 15.0), rel=0.02)   # delta = l / R
    assert s["rack_travel_mm"] < 0          # this rack moves left for a right turn


def test_right_turn_rolls_to_the_outside(right):
    s = right.summary()
    assert right.completed
    dl = s["spring_dl_change_mm"]
    assert dl["LF"] < 0 and dl["LR"] < 0            # outside (left) springs compress
    assert dl["RR"] > 0 and dl["LF"] < dl["RF"]     # inside extends / compresses less
    assert s["roll_deg"]["change"] < -0.1           # roll towards the left (SAE: - )


def test_front_lateral_acceleration_is_v2_over_r(right):
    a = SHORT.speed ** 2 / SHORT.radius
    for c, got in right.summary()["steady_lateral_acceleration_front_m_per_s2"].items():
        assert got == pytest.approx(a, rel=0.02), c


def _front_spread(ds):
    p = ds["ground_path"].sel(corner=["LF", "RF"]).values
    d = np.linalg.norm(p[:, 0, :2] - p[:, 1, :2], axis=1)
    return d[-1] - d[0]


def test_thesis_kinematics_spread_the_front_and_pitch_the_nose_up(right):
    # Eq. 6.7 (v_wc = sqrt(R_wc a)) gives the front wheels different yaw rates: the prescribed
    # front ground nodes move apart, the front tyre connectors extend, the nose pitches up
    s = right.summary()
    assert _front_spread(right.dataset) > 2e-3
    assert s["pitch_deg"]["change"] > 0.2
    front = right.dataset["tyre_dl"].sel(corner=["LF", "RF"]).values
    i0 = int(np.searchsorted(right.dataset["time"].values, right.dataset.attrs["turn_start_s"]))
    assert np.all(front[-1] - front[i0] > 1e-3)


def test_rigid_kinematics_keeps_the_track_and_v2_over_r(vehicle):
    r = run(vehicle, replace(SHORT, kinematics="rigid"))
    assert abs(_front_spread(r.dataset)) < 1e-3
    assert abs(r.summary()["pitch_deg"]["change"]) < 0.05      # no pitch-up
    assert r.summary()["roll_deg"]["change"] < -0.1            # still rolls to the outside
    lat = r.summary()["steady_lateral_acceleration_front_m_per_s2"]
    assert np.mean(list(lat.values())) == pytest.approx(SHORT.speed ** 2 / SHORT.radius,
                                                        rel=0.02)
    p = r.dataset["ground_path"].sel(corner=["LF", "RF"]).values
    d = np.linalg.norm(p[:, 0] - p[:, 1], axis=1)
    assert abs(d[-1] - d[0]) < 1e-3                 # thesis's Eq. 6.7 spreads them instead


def test_left_turn_mirrors_right_turn(right, left):
    a, b = right.dataset, left.dataset
    for c, m in (("LF", "RF"), ("RF", "LF"), ("LR", "RR"), ("RR", "LR")):
        x, y = a["spring_dl"].sel(corner=c).values, b["spring_dl"].sel(corner=m).values
        assert np.allclose(x, y, atol=1e-3 * np.abs(x - x[0]).max() + 1e-7), c
    assert np.allclose(a["roll"].values, -b["roll"].values,
                       atol=1e-3 * np.abs(a["roll"].values).max())
    pa = a["ground_path"].sel(corner="LF").values
    pb = b["ground_path"].sel(corner="RF").values
    assert np.allclose(pa[:, 0], pb[:, 0], atol=1e-5)
    assert np.allclose(pa[:, 1], -pb[:, 1], atol=1e-5)


def test_unreachable_radius_is_one_line_error(vehicle, tmp_path):
    with pytest.raises(InputError) as exc:
        steering_input(vehicle, replace(SHORT, radius=1.0))
    assert "\n" not in str(exc.value) and "rack" in str(exc.value)
    res = CliRunner().invoke(app, ["turn", str(EXAMPLE), "--radius", "1", "--out",
                                   str(tmp_path / "never")])
    assert res.exit_code == 2
    res = CliRunner().invoke(app, ["turn", str(EXAMPLE), "--tyre", "rolling", "--mu", "0",
                                   "--radius", "15"])
    assert res.exit_code == 2 and "--mu: must be a number > 0" in res.output


def test_command_line_writes_outputs(tmp_path):
    out = tmp_path / "turn"
    res = CliRunner().invoke(app, ["turn", str(EXAMPLE), "--tyre", "connector", "--speed", "8",
                                   "--radius", "15", "--angle", "5", "--ramp", "0.5", "--hold",
                                   "0.2", "--steer-time", "0.2", "--order", "1", "--elements",
                                   "2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    s = json.loads((out / "summary.json").read_text())
    assert s["radius_m"] == 15 and s["peak_pickup_loads_turn"]
    for f in ("history.nc", "turn_path.png", "turn_roll_pitch.png", "turn_springs.png",
              "turn_pickup_loads.png"):
        assert (out / f).exists(), f


def test_thesis_kinematics_changing_the_front_track_is_reported(right):
    """Eq. 6.7 gives the two front wheels yaw rates sqrt(a / R_wc) that differ by ~ T / (2R):
    after a turn of theta the outer node trails by an arc T theta / 2, so the prescribed front
    track grows to sqrt(T^2 + (T theta / 2)^2) ~ T + T theta^2 / 8 (4.6 mm for the short
    turn's 10 deg; 325 mm for 90 deg, where the car is torn apart); the run reports it, and
    the measured change is within a factor 2 of that estimate."""
    (e,) = [e for e in right.events if e.kind == "track_change"]
    mm = float(e.detail.split("by ")[1].split(" mm")[0])
    s = right.summary()
    theta, track = np.radians(s["angle_deg"]), 1.2192          # the example's front track
    estimate = 1e3 * (np.hypot(track, track * theta / 2) - track)
    assert 0.5 * estimate < mm < 2.0 * estimate
