"""Turns that hold their line at the defaults (issue 25, item 1): at the thesis's conditions
(11.176 m/s on R = 30 m, 6.2.1/6.2.2) the chassis's steady lateral acceleration is v^2 / R and
its path's radius R within 2 %, on the connector tyre, the rolling tyre at mu = 1 and at the
thesis's mu = 4.5, and the slip tyre; the settle's pinned-ground preload never reaches the
rolling contacts; a tyre that truly saturates (the thesis's Eq. 6.7 on the rolling tyre) is
reported with when and how much. Short runs: a coarse chassis mesh, a 4 s speed ramp (a
front-driven car at mu = 1 slides in a 2 s ramp to 11 m/s), 0.5 s hold and 25-30 deg of turn,
just past the steer ramp into the steady part."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.manoeuvres.turn import TurnOptions, run
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
V, R = 11.176, 30.0                        # the thesis's turn (6.2.1, 6.2.2)
A = V ** 2 / R                              # Eq. 6.5: 4.163 m/s^2
THESIS = TurnOptions(speed=V, radius=R, ramp_time=4.0, hold_time=0.5, angle=math.radians(25),
                     mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def vehicle():
    pytest.importorskip("exudyn")
    return load_vehicle(EXAMPLE)


def assert_holds_its_line(result):
    assert result.completed, result.events
    s = result.summary()
    m = s["steady_chassis"]
    assert m["lateral_acceleration_m_per_s2"] == pytest.approx(A, rel=0.02)
    assert m["radius_m"] == pytest.approx(R, rel=0.02)
    assert m["speed_m_per_s"] == pytest.approx(V, rel=0.01)
    assert not [e for e in result.events if e.kind in ("diverged", "track_change")]
    return s


def test_every_turn_defaults_to_one_yaw_rate():
    for tyre in ("connector", "rolling", "slip"):
        assert TurnOptions(tyre=tyre).kinematics == "rigid"
    assert TurnOptions(tyre="slip").resolved().steering == "yaw-rate"
    assert TurnOptions(tyre="rolling").resolved().steering == "fixed"
    with pytest.raises(InputError) as info:
        TurnOptions(tyre="rolling", steering="yaw-rate")
    assert info.value.field == "steering"


@pytest.mark.slow
def test_connector_turn_holds_its_line(vehicle):
    assert_holds_its_line(run(vehicle, replace(THESIS, tyre="connector")))


@pytest.fixture(scope="module")
def rolling_mu1(vehicle):
    return run(vehicle, replace(THESIS, tyre="rolling", mu=1.0))


def _no_sliding_in_the_turn(result, s):
    turn = result.dataset.attrs["turn_start_s"]
    assert not [e for e in result.events if e.kind == "sliding" and e.time >= turn]
    assert s["saturation"] == []
    assert max(s["peak_friction_use_turn"].values()) < 0.99


@pytest.mark.slow
def test_rolling_turn_holds_its_line_at_mu_1(rolling_mu1):
    s = assert_holds_its_line(rolling_mu1)
    _no_sliding_in_the_turn(rolling_mu1, s)


@pytest.mark.slow
def test_rolling_turn_holds_its_line_at_the_thesis_mu(vehicle):
    r = run(vehicle, replace(THESIS, tyre="rolling", mu=4.5))
    _no_sliding_in_the_turn(r, assert_holds_its_line(r))


@pytest.mark.slow
def test_slip_turn_holds_its_line(vehicle):
    r = run(vehicle, replace(THESIS, tyre="slip", angle=math.radians(30)))
    s = assert_holds_its_line(r)
    assert s["steering"] == "yaw-rate" and s["saturation"] == []
    # the driver's correction is small against the Eq. 6.4 input (the car is near neutral)
    assert abs(s["rack_correction_mm"]) < 0.1 * abs(s["rack_travel_mm"])
    # Magic Formula: no tyre beyond 0.9 of its peak at its load in this 0.42 g turn
    assert max(s["peak_limit_use_turn"].values()) < 0.9
    assert max(v["peak_lateral_use_straight"] for v in s["switch_contact"].values()) < 0.1


@pytest.mark.slow
def test_settle_preload_is_gone_when_the_rolling_contacts_take_over(rolling_mu1):
    """The settle pins the contact patches (Table 6.1), and the suspension's track changes
    with travel: the ground holds each patch with a lateral force beyond mu N (the rear's
    ~4.4 kN against ~0.6 kN of load). The release step (ground nodes free in plane, those
    reactions ramped off) lets the suspension relax before the discs take over, so at the
    switch and in the straight after it no tyre carries a lateral force near mu N."""
    r = rolling_mu1
    mu = 1.0
    settle = r.record.settle
    load = settle.vertical_load()
    preload = {c: abs(f[1]) / (mu * load[c]) for c, f in settle.reactions.items()}
    assert max(preload.values()) > 1.0          # the pinned settle held more than mu N
    ds = r.dataset
    t = ds["time"].values
    t_on = ds.attrs["switch_to_wheels_s"]
    k = np.flatnonzero(np.isclose(t, t_on))[-1]            # the first sample on the discs
    first = (np.arange(len(t)) >= k) & (t <= t_on + 0.2)
    fy, fz = ds["tyre_fy"].values[first], ds["tyre_fz"].values[first]
    assert np.all(fz > 0.5 * min(load.values()))                 # the discs carry the car
    assert np.all(np.abs(fy) <= 0.1 * mu * fz)                    # and no stored side force
    for c, v in r.summary()["switch_contact"].items():
        assert v["fz_n"] == pytest.approx(load[c], rel=0.06), c   # Eqs. 6.2/6.3's loads
        assert abs(v["fy_n"]) <= 0.1 * mu * v["fz_n"], c
        assert v["peak_lateral_use_straight"] < 0.25, c           # toe only, far from mu N


@pytest.mark.slow
def test_thesis_kinematics_saturate_the_front_tyres_and_say_so(tmp_path):
    """Eq. 6.7 as written gives the front wheels speeds no rigid car rolls at: the no-slip
    front discs fight and use up mu = 1 (the issue's finding); the summary names the tyres,
    when and how much, the console prints it, and the car runs wide of R."""
    pytest.importorskip("exudyn")
    out = tmp_path / "turn"
    res = CliRunner().invoke(app, [
        "turn", str(EXAMPLE), "--tyre", "rolling", "--kinematics", "thesis", "--mu", "1",
        "--speed", str(V), "--radius", str(R), "--angle", "25", "--ramp", "4", "--hold", "0.5",
        "--order", "1", "--elements", "2", "--out", str(out)])
    assert res.exit_code == 0, res.output
    s = json.loads((out / "summary.json").read_text())
    sat = {row["tyre"]: row for row in s["saturation"]}
    assert {"LF", "RF"} <= set(sat)
    for c in ("LF", "RF"):
        assert sat[c]["phase"] == "turn"
        assert sat[c]["friction_use_peak"] >= 0.99
        assert f"saturated: {c} from t = {sat[c]['first_s']:.3f} s (turn)" in res.output
    assert s["steady_chassis"]["lateral_acceleration_m_per_s2"] < 0.98 * A
    assert s["steady_chassis"]["radius_m"] > 1.02 * R
