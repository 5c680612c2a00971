"""Recreating a logged turn (analyses/testdata/logged_inputs.py, analyses/testdata/recreations.py):
a log made
by the model's connector turn (8 m/s, R = 15 m right, a 0.3 s steer ramp, 10 deg) with
noise and a clock offset, written as a MoTeC CSV; the inputs read back from it are the run's:
the speed, the radius and direction from the logged rack through the steering calibration
(so the recreated run steers the logged rack travel), the steer ramp's start and length, and
the angle of the arc the car has gone round its circle. One short multibody run (slow); the
launch and skidpad read-offs on logs of known shape (fast)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from chassisfe.analyses.testdata.correlation import measured_series, synthetic_log
from chassisfe.analyses.testdata.logged_inputs import (ANGLE_MARGIN, braking_inputs, launch_inputs,
                                                       skidpad_inputs, turn_braking_inputs,
                                                       turn_inputs)
from chassisfe.analyses.testdata.recreations import CorrelateOptions, manoeuvre_options
from chassisfe.analyses.testdata.signals import Series
from chassisfe.errors import InputError
from chassisfe.manoeuvres.braking import BrakingOptions
from chassisfe.manoeuvres.registry import lookup
from chassisfe.manoeuvres.turn import TurnOptions, run as run_turn, steering_input
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.report.correlation import write_motec_csv

from paths import EXAMPLE

COARSE = dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2))
TRUE = TurnOptions(speed=8.0, radius=15.0, angle=math.radians(10), ramp_time=0.5,
                   hold_time=0.3, steer_time=0.3, **COARSE)
OFFSET, RATE = 12.345, 200.0
MAP = """\
test: {kind: turn}
processing: {rate_hz: 200, cutoff_hz: 30, order: 4}
channels:
  Ground Speed: {quantity: speed}
  Yaw Rate: {quantity: angular_rate, axis: z}
  Steer: {quantity: rack_travel}
  Damper Pos FL: {quantity: spring_dl, corner: LF}
"""
UNITS = {"Ground Speed": "km/h", "Yaw Rate": "deg/s", "Steer": "mm", "Damper Pos FL": "mm"}
NOISE = {"Ground Speed": 0.02, "Yaw Rate": 0.002, "Steer": 2e-5, "Damper Pos FL": 2e-5}


@pytest.mark.slow
def test_turn_inputs_from_a_logged_turn(tmp_path):
    pytest.importorskip("exudyn")
    vehicle = load_vehicle(EXAMPLE)
    (tmp_path / "map.yaml").write_text(MAP)
    cmap = load_channel_map(tmp_path / "map.yaml")
    ds = run_turn(vehicle, TRUE).dataset
    t, values = synthetic_log(ds, cmap, OFFSET, RATE, NOISE, seed=5)
    write_motec_csv(tmp_path / "turn.csv", t, {n: (UNITS[n], v) for n, v in values.items()})
    series = measured_series(read_log(tmp_path / "turn.csv"), cmap, vehicle)
    got = manoeuvre_options(vehicle, series, cmap, CorrelateOptions(model_kwargs=COARSE))
    assert (got.direction, got.tyre) == ("right", "connector")
    assert got.speed == pytest.approx(TRUE.speed, rel=2e-3)
    assert got.radius == pytest.approx(TRUE.radius, rel=5e-3)
    assert got.steer_time == pytest.approx(TRUE.steer_time, abs=2 / RATE)
    assert got.angle == pytest.approx(ANGLE_MARGIN * TRUE.angle, rel=0.02)
    # the recreated run steers the logged rack travel
    logged_rack = float(np.median(ds["rack_input"].values[-20:]))
    assert steering_input(vehicle, got) == pytest.approx(logged_rack, rel=5e-3)
    # and starts steering where the log does (log time = model time + offset)
    start = turn_inputs(series, cmap, vehicle).start
    assert start - OFFSET == pytest.approx(ds.attrs["hold_end_s"], abs=2 / RATE)


def _map(tmp_path, kind, channels):
    (tmp_path / "m.yaml").write_text(f"test: {{kind: {kind}}}\nprocessing: {{rate_hz: 100, "
                                     f"cutoff_hz: 20}}\nchannels:\n{channels}")
    return load_channel_map(tmp_path / "m.yaml")


def test_launch_read_off_a_speed_trace(tmp_path):
    """Ramp to 3 m/s at 3 m/s^2 (from 1 s), hold, launch at 12 m/s^2 from 2.5 s for 1.2 s."""
    cmap = _map(tmp_path, "launch", "  Speed: {quantity: speed}\n")
    t = np.arange(0.0, 4.5, 0.01)
    v = np.clip(3.0 * (t - 1.0), 0.0, 3.0) + 12.0 * np.clip(t - 2.5, 0.0, 1.2)
    got = launch_inputs({"Speed": Series("Speed", "", "m/s", t, v)}, cmap)
    assert got.speed == pytest.approx(3.0, abs=0.05)
    assert got.start == pytest.approx(2.5, abs=0.05)
    assert got.launch_time == pytest.approx(1.2, abs=0.06)


def test_skidpad_read_off_speed_and_yaw_rate(tmp_path):
    """10 m/s on R = 9.125 m to the left: yaw rate -v / R (SAE), from 1 s, over 0.5 s."""
    cmap = _map(tmp_path, "skidpad", "  Speed: {quantity: speed}\n"
                "  Yaw: {quantity: angular_rate, axis: z}\n")
    t = np.arange(0.0, 4.0, 0.01)
    r = -10.0 / 9.125 * np.clip((t - 1.0) / 0.5, 0.0, 1.0)
    got = skidpad_inputs({"Speed": Series("Speed", "", "m/s", t, np.full_like(t, 10.0)),
                          "Yaw": Series("Yaw", "", "rad/s", t, r)}, cmap)
    assert got.direction == "left"
    assert abs(got.radius) == pytest.approx(9.125, rel=1e-3)
    turned = 10.0 / 9.125 * (4.0 - 0.01 - 1.25)         # the yaw from 1 s to the end
    assert got.angle == pytest.approx(min(ANGLE_MARGIN * turned, math.radians(70)), rel=0.01)


def test_braking_read_off_a_speed_trace_and_recreated_as_the_braking(tmp_path):
    """Ramp to 10 m/s at 5 m/s^2 (from 1 s), hold, brake at 9 m/s^2 from 3.5 s to 2 m/s, roll
    on: the braking's start, speed, deceleration and end speed, and the recreated run is the
    braking of the registry at those values."""
    cmap = _map(tmp_path, "braking", "  Speed: {quantity: speed}\n")
    t = np.arange(0.0, 5.5, 0.01)
    v = np.clip(5.0 * (t - 1.0), 0.0, 10.0) - 9.0 * np.clip(t - 3.5, 0.0, 8.0 / 9.0)
    series = {"Speed": Series("Speed", "", "m/s", t, v)}
    got = braking_inputs(series, cmap)
    assert got.speed == pytest.approx(10.0, abs=0.05)
    assert got.start == pytest.approx(3.5, abs=0.05)
    assert got.decel == pytest.approx(9.0, rel=0.03)
    assert got.end_speed == pytest.approx(2.0, abs=0.1)
    opts = manoeuvre_options(None, series, cmap, CorrelateOptions(model_kwargs=COARSE))
    assert isinstance(opts, BrakingOptions)
    assert (opts.speed, opts.decel, opts.end_speed) == (got.speed, got.decel, got.end_speed)


def _turn_braking_log(t_brake: float) -> dict[str, Series]:
    """10 m/s on R = 12 m to the right: the rack and the yaw rate ramp over 0.3 s from 1 s,
    then braking at 8 m/s^2 from ``t_brake`` to 4 m/s and rolling on; yaw rate v / R (SAE)
    throughout."""
    t = np.arange(0.0, t_brake + 1.6, 0.01)
    v = 10.0 - 8.0 * np.clip(t - t_brake, 0.0, 0.75)
    ramp = np.clip((t - 1.0) / 0.3, 0.0, 1.0)
    return {"Speed": Series("Speed", "", "m/s", t, v),
            "Yaw": Series("Yaw", "", "rad/s", t, v / 12.0 * ramp),
            "Steer": Series("Steer", "", "m", t, 0.02 * ramp)}


def test_turn_braking_read_off_and_recreated_as_the_braking_in_a_turn(tmp_path):
    """The log of ``_turn_braking_log`` braking at 1.9 s: the turn before the braking read as
    the skidpad's (speed 10 m/s, R = v / r = 12 m right, the 0.3 s steer ramp from 1 s), the
    braking as the braking's (from 1.9 s at 8 m/s^2 for 0.75 s to 4 m/s), the steady turn
    1.9 - 1.0 - 0.3 = 0.6 s; the recreated run is the registry's turn-braking at those values,
    resolved on the example (1.5 s: the steering calibration), no multibody run.
    Braking at 3 s instead the log yaws 0.125 + 1.7 x 10 / 12 + 0.75 x 7 / 12 = 1.979 rad
    (113 deg) to the braking's end: refused (80 at most)."""
    cmap = _map(tmp_path, "turn-braking", "  Speed: {quantity: speed}\n"
                "  Yaw: {quantity: angular_rate, axis: z}\n  Steer: {quantity: rack_travel}\n")
    series = _turn_braking_log(1.9)
    turn, brake = turn_braking_inputs(series, cmap)
    assert turn.direction == "right"
    assert turn.speed == pytest.approx(10.0, abs=0.01)
    assert turn.radius == pytest.approx(12.0, rel=1e-3)
    assert turn.start == pytest.approx(1.0, abs=0.02)
    assert turn.steer_time == pytest.approx(0.3, abs=0.02)
    assert brake.start == pytest.approx(1.9, abs=0.05)
    assert brake.decel == pytest.approx(8.0, rel=0.03)
    assert brake.end_speed == pytest.approx(4.0, abs=0.1)
    assert brake.duration == pytest.approx(0.75, abs=0.05)
    opts = manoeuvre_options(None, series, cmap, CorrelateOptions(model_kwargs=COARSE))
    assert type(opts) is lookup("turn-braking").options
    assert (opts.speed, opts.auto_speed, opts.radius, opts.direction, opts.steer_time) == (
        turn.speed, False, turn.radius, "right", turn.steer_time)
    assert (opts.decel, opts.end_speed, opts.brake_time) == (brake.decel, brake.end_speed,
                                                             brake.duration)
    assert opts.corner_time == pytest.approx(0.6, abs=0.05)
    assert opts.corner_time == brake.start - turn.start - turn.steer_time
    # resolved on the example, it brakes where the log does after the steering's start, as long
    resolved = opts.resolve(load_vehicle(EXAMPLE))
    assert resolved.brake_start - resolved.turn_start == pytest.approx(brake.start - turn.start)
    assert resolved.brake_end - resolved.brake_start == pytest.approx(brake.duration)
    with pytest.raises(InputError, match=r"m\.yaml: channels: the log yaws 113 deg"):
        turn_braking_inputs(_turn_braking_log(3.0), cmap)
