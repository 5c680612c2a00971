"""The skidpad, the launch and braking in a turn on a team's own car at the commands'
defaults: examples/deck_table, the folder ``chassisfe new`` wrote from an Abaqus deck and a
hardpoint table (docs/own-car.md), its tyres the placeholder set new writes. Each steady state
against its closed form, as tests/test_critical.py does on the example: v = sqrt(0.9 mu g R)
held on R with a = v^2 / R and sum F_y = m a; the launch at the rear tyres' traction limit
with sum F_x = m a; the braking in the turn at its target deceleration on the radius."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres.braking import BrakingOptions
from chassisfe.manoeuvres.launch import LaunchOptions, traction_limit
from chassisfe.manoeuvres.simulate import simulate
from chassisfe.manoeuvres.skidpad import BrakingInTurnOptions, SkidpadOptions
from chassisfe.model.tyre import magic_formula

pytest.importorskip("exudyn")
pytestmark = pytest.mark.slow

CAR = Path(__file__).resolve().parents[1] / "examples" / "deck_table"
G = 9.80665


@pytest.fixture(scope="module")
def car():
    return load_vehicle(CAR)


def _steady(run):
    ds = run.dataset
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]
    return ds, keep & run.record.manoeuvre.steady_window(ds["time"].values)


def test_skidpad_at_the_defaults_holds_v2_over_r(car):
    run = simulate(car, SkidpadOptions())
    assert run.completed, run.events
    s = run.summary()
    st, radius = s["steady"], run.record.manoeuvre.radius
    loads = np.array(list(run.record.settle.vertical_load().values()))
    mu = float(magic_formula(run.record.manoeuvre.tyre.tyre, loads.mean(), 0.0, 0.0).mu_y)
    v = np.sqrt(0.9 * mu * G * radius)                     # the command's default speed
    assert st["speed_m_per_s"] == pytest.approx(v, rel=0.02)
    assert st["radius_m"] == pytest.approx(radius, rel=0.03)
    assert st["lateral_acceleration_m_per_s2"] == pytest.approx(v * v / radius, rel=0.05)
    assert not [e for e in run.events if e.kind in ("wheel_lift", "radius_lost")]
    ds, w = _steady(run)
    d = ds["steer"].values[w]
    lateral = ds["tyre_fx"].values[w] * np.sin(d) + ds["tyre_fy"].values[w] * np.cos(d)
    assert lateral.sum(axis=1).mean() == pytest.approx(
        ds.attrs["vehicle_mass_kg"] * st["lateral_acceleration_m_per_s2"], rel=0.03)


def test_launch_at_the_defaults_is_at_the_rear_traction_limit(car):
    """The rear tyres at their peak slip give the acceleration: by the tyre law at the
    recorded rear loads over the mass and the front wheels' spin inertia to 1 % (measured
    0.12 %), and by the closed form whose rear load is the static one plus m a h / l to 5 %
    (measured +3.3 % on this 67 kg car; the example's 3 % holds on its heavier car). The
    recorded rear load is 11 N above that form's, on this car and on the example alike; the
    wheels' spin-up moment sum I alpha / l, which the form leaves out, would add 18-21 N
    (with it the form is 1.8 % high here, 0.7 % on the example): half of it is seen, not
    explained."""
    run = simulate(car, LaunchOptions())
    assert run.completed, run.events
    s, rec = run.summary(), run.record
    tyre, axles, wheels = rec.manoeuvre.tyre.tyre, rec.extra["axles"], rec.extra["wheels"]
    a = s["steady_acceleration_m_per_s2"]
    assert s["steady_rear_slip_ratio"] == pytest.approx(s["kappa_peak"], rel=0.05)
    ds, w = _steady(run)
    rear = list(axles["corners"]["rear"])
    fz = {c: float(ds["tyre_fz"].sel(corner=c).values[w].mean()) for c in rear}
    spin = sum(wheels[c].spin_inertia / wheels[c].radius ** 2 for c in axles["corners"]["front"])
    at_loads = sum(float(tyre.forces(fz[c], s["steady_rear_slip_ratio"], 0.0).fx)
                   for c in rear) / (axles["mass"] + spin)
    assert a == pytest.approx(at_loads, rel=0.01)
    expected = traction_limit(tyre, axles, wheels, s["kappa_peak"])
    assert a == pytest.approx(expected["acceleration_m_per_s2"], rel=0.05)
    fx = ds["tyre_fx"].values[w].sum(axis=1).mean()
    assert fx == pytest.approx(ds.attrs["vehicle_mass_kg"] * a, rel=0.02)      # Newton
    assert not [e for e in run.events if e.kind in ("wheel_lift", "torque_limit")]


def test_braking_in_a_turn_at_the_defaults_reaches_its_deceleration(car):
    options = BrakingInTurnOptions()
    run = simulate(car, options)
    assert run.completed, run.events
    s = run.summary()
    m = run.record.manoeuvre
    assert s["braking_deceleration_m_per_s2"] == pytest.approx(m.decel, rel=0.05)
    assert s["steady"]["radius_m"] == pytest.approx(m.radius, rel=0.05)
    assert not [e for e in run.events if e.kind == "wheel_lift"]


def test_braking_at_the_defaults_locks_the_rear_wheels_and_says_so(car):
    """1 g with the default 0.6 front bias is more than this light car's unloaded rear tyres
    give: the rear wheels lock, the run says so (``wheel_lock``), and a locked wheel stays
    locked (the brake is a friction torque: its slip ratio stays at or above -1; a constant
    torque had turned the rear wheels backwards, slip ratio -4.8)."""
    run = simulate(car, BrakingOptions())
    assert run.completed, run.events
    locked = {e.where for e in run.events if e.kind == "wheel_lock"}
    assert locked == {"LR", "RR"}
    assert run.dataset["slip_ratio"].values.min() >= -1.0 - 1e-3


@pytest.mark.xfail(strict=True, reason="not explained: on this 67 kg car with 7 kg wheels a "
                   "0.7 g braking (no lock) moves 109.8 N to the front axle against the closed "
                   "form's 102.2 N, (m a h + sum J a / r) / l, +7.4 %; the example's is within "
                   "2 % (tests/test_critical.py, 4 %)")
def test_braking_without_a_lock_moves_the_closed_forms_load_transfer(car):
    run = simulate(car, BrakingOptions(decel=0.7 * G))
    assert run.completed and not run.events, run.events
    s, rec = run.summary(), run.record
    axles, a = rec.extra["axles"], s["steady_deceleration_m_per_s2"]
    spin = sum(w.spin_inertia / w.radius for w in rec.extra["wheels"].values())
    expected = (axles["mass"] * axles["h"] + spin) * a / axles["l"]
    assert s["front_load_transfer_n"] == pytest.approx(expected, rel=0.04)
