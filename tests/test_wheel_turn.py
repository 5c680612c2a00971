"""The turn on spinning wheels. Rolling tyre (thesis 6.2.2): straight-line speed = omega r
(Eq. 6.10), the steady lateral acceleration = v^2 / R, Newton's law across the car, roll
towards the outside, left/right mirror symmetry, the friction events, the command line. Slip
tyre (7.2.1): the speed controller, Newton's law, slip signs, left/right mirror. Short
manoeuvres on a coarse chassis mesh."""

from __future__ import annotations

import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.manoeuvres.turn import TurnOptions, run
from chassisfe.manoeuvres.wheel_turn import wheel_events
from chassisfe.cli import app
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

pytest.importorskip("exudyn")

# multibody (exudyn): the slow lane (python -m pytest -m "not slow" leaves it out)
pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
# mu = 1.5: the front-wheel drive of the speed ramp (4 m/s^2 on the front axle's share of the
# weight) stays inside the friction circle, so the wheels roll without sliding
ROLLING = TurnOptions(speed=8.0, radius=15.0, angle=math.radians(40), ramp_time=2.0,
                      hold_time=0.5, steer_time=0.5, tyre="rolling", mu=1.5, turn_step=0.01,
                      kinematics="rigid", mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def right(vehicle):
    return run(vehicle, ROLLING)


@pytest.fixture(scope="module")
def left(vehicle):
    return run(vehicle, replace(ROLLING, direction="left"))


def test_straight_line_speed_is_omega_r(right):
    assert right.completed
    s = right.summary()["straight_line_speed"]
    v = s["chassis_m_per_s"]
    assert v == pytest.approx(8.0, rel=0.01)               # the car reached its speed
    for c in ("LF", "RF", "LR", "RR"):                      # driven and free wheels roll
        assert s[f"{c}_omega_r_m_per_s"] == pytest.approx(v, rel=0.005)


def test_steady_lateral_acceleration_is_v2_over_r(right):
    m = right.summary()["steady_chassis"]
    assert m["lateral_acceleration_m_per_s2"] == pytest.approx(8.0 ** 2 / 15.0, rel=0.03)
    assert m["radius_m"] == pytest.approx(15.0, rel=0.03)
    t_turn = right.dataset.attrs["turn_start_s"]
    assert not [e for e in right.events if e.kind == "diverged"]
    # in the turn nothing slides or lifts (the speed ramp may: a driven front axle at mu 1.5
    # is near its limit when the ramp's step in acceleration pitches the car; reported)
    turn = [e for e in right.events if e.time >= t_turn]
    assert not [e for e in turn if e.kind in ("sliding", "wheel_lift")]
    use = right.dataset["friction_use"].values[right.record.manoeuvre.steady_window(right.dataset)]
    assert use.max() < 0.9


def test_rolls_to_the_outside_and_the_tyres_hold_the_car_on_its_circle(right):
    s = right.summary()
    assert s["roll_deg"]["change"] < -0.1                    # right turn: left side down
    ds = right.dataset
    steady = right.record.manoeuvre.steady_window(right.dataset)
    # Newton's second law across the car: the tyres' forces across the chassis (each wheel's
    # heading turned by its steer) = M v^2 / R of the measured motion. The rigid tyres fight
    # each other (the steering is not exact Ackermann: the inside front wheel pushes out),
    # so only the sum is checked.
    d = ds["steer"].values[steady]
    lateral = ds["tyre_fx"].values[steady] * np.sin(d) + ds["tyre_fy"].values[steady] * np.cos(d)
    m = right.summary()["steady_chassis"]
    assert lateral.sum(axis=1).mean() == pytest.approx(
        ds.attrs["vehicle_mass_kg"] * m["lateral_acceleration_m_per_s2"], rel=0.03)
    fz = ds["tyre_fz"].values[steady].mean(axis=0)
    corners = list(ds["corner"].values)
    assert fz[corners.index("LF")] > fz[corners.index("RF")]   # load moves to the outside
    assert fz[corners.index("LR")] > fz[corners.index("RR")]


def test_left_turn_mirrors_the_right(right, left):
    a, b = right.summary()["steady_chassis"], left.summary()["steady_chassis"]
    assert b["lateral_acceleration_m_per_s2"] == pytest.approx(
        a["lateral_acceleration_m_per_s2"], rel=0.01)
    ra, rb = right.summary()["roll_deg"]["change"], left.summary()["roll_deg"]["change"]
    assert rb == pytest.approx(-ra, rel=0.02)


def test_discs_take_over_with_the_static_wheel_loads(right):
    """At the switch the rolling discs carry the settled car's wheel loads (Eqs. 6.2/6.3):
    exudyn's disc takes its contact state from the last step, and one switched on without
    it carried nothing in its first step, so the car dropped and spun its driven wheels
    (the quick turn of benchmarks/turn_speed.py diverged from that kick)."""
    ds = right.dataset
    t = ds["time"].values
    k = np.flatnonzero(np.isclose(t, ds.attrs["switch_to_wheels_s"]))[-1]   # switched
    expected = right.record.settle.expected_z
    # measured 2-5 % below (the discs' penetration at the wheel's lowest point is not the
    # connector tyres' deflection); without the seed: zero
    for c in ds["corner"].values:
        assert float(ds["tyre_fz"].sel(corner=c)[k]) == pytest.approx(expected[c], rel=0.06)


def test_friction_limit_and_sliding_are_reported(right):
    ds = right.dataset
    events = wheel_events(ds, ds.attrs["switch_to_wheels_s"], 0.2, 8.0 ** 2 / 15.0,
                           ds.attrs["turn_start_s"])
    kinds = {e.kind for e in events}
    assert "friction_limit" in kinds            # 4.3 m/s^2 is beyond 0.2 g
    # the same forces at mu = 0.2 would slide the outside wheels, first in the turn (the
    # steady outside front tyre uses more than 0.2 of its load)
    slides = {e.where: e.time for e in events if e.kind == "sliding"}
    assert "LF" in slides and "LR" in slides
    turn = ds.attrs["turn_start_s"]
    assert not [e for e in right.events if e.kind == "sliding" and e.time > turn]


def test_cli_rejects_an_unknown_tyre():
    r = CliRunner().invoke(app, ["turn", str(EXAMPLE), "--tyre", "bogus", "--radius", "15"])
    assert r.exit_code == 2
    assert "connector, rolling, slip" in r.output


# --- the slip tyre (7.2.1): a force-driven turn -------------------------------------------
SLIP = replace(ROLLING, tyre="slip", angle=math.radians(30), ramp_time=2.0, hold_time=0.5)


@pytest.fixture(scope="module")
def slip(vehicle):
    return run(vehicle, SLIP)


def test_slip_tyre_turn_holds_speed_and_newtons_law(slip):
    assert slip.completed, slip.events
    m = slip.summary()["steady_chassis"]
    assert m["speed_m_per_s"] == pytest.approx(8.0, rel=0.01)   # the speed controller
    # the path follows from the tyre forces: a measured radius near the geometric l / delta
    # (tyre slip angles move it) and the tyres' forces across the car = M v^2 / R_measured
    assert 0.8 * 15.0 < m["radius_m"] < 1.2 * 15.0
    ds = slip.dataset
    steady = slip.record.manoeuvre.steady_window(slip.dataset)
    d = ds["steer"].values[steady]
    lateral = ds["tyre_fx"].values[steady] * np.sin(d) + ds["tyre_fy"].values[steady] * np.cos(d)
    assert lateral.sum(axis=1).mean() == pytest.approx(
        ds.attrs["vehicle_mass_kg"] * m["lateral_acceleration_m_per_s2"], rel=0.03)
    alpha = ds["slip_angle"].values[steady].mean(axis=0)
    assert np.all(alpha < 0)               # SAE: a right turn's side force needs alpha < 0
    assert slip.summary()["roll_deg"]["change"] < -0.1
    # the rear wheels drive: positive slip ratio; the free front wheels roll
    corners = list(ds["corner"].values)
    kappa = ds["slip_ratio"].values[steady].mean(axis=0)
    assert kappa[corners.index("LR")] > 0 and kappa[corners.index("RR")] > 0
    assert abs(kappa[corners.index("LF")]) < 0.01


@pytest.fixture(scope="module")
def slip_left(vehicle):
    return run(vehicle, replace(SLIP, direction="left"))


def test_slip_left_turn_mirrors_the_right(slip, slip_left):
    a, b = slip.summary()["steady_chassis"], slip_left.summary()["steady_chassis"]
    for k in ("lateral_acceleration_m_per_s2", "radius_m", "speed_m_per_s"):
        assert b[k] == pytest.approx(a[k], rel=0.01)
    ra, rb = slip.summary()["roll_deg"]["change"], slip_left.summary()["roll_deg"]["change"]
    assert rb == pytest.approx(-ra, rel=0.02)
