"""The critical manoeuvres on the slip tyre (issue 14): straight-line braking, the launch at
the rear tyres' traction limit, the skidpad and braking in a turn. Every number is checked
against a closed form or an independent computation: the target deceleration, Newton's law
(sum of the tyre forces = m a), the load transfer (m a h + sum J a / r) / l with h from the
settle's centre of mass, the Magic Formula's peak force at the transferred load, v^2 / R.
Short manoeuvres on a coarse chassis mesh."""

from __future__ import annotations

import json
import math
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.manoeuvres.braking import BrakingOptions
from chassisfe.manoeuvres.launch import LaunchOptions
from chassisfe.manoeuvres.skidpad import BrakingInTurnOptions, SkidpadOptions
from chassisfe.manoeuvres.simulate import simulate
from chassisfe.analyses.loads import quasi_static
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.model.loadcases import AccelerationState
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres.drivers import peak_slip_ratio
from chassisfe.manoeuvres.launch import traction_limit
from chassisfe.model.tyre import magic_formula

pytest.importorskip("exudyn")

pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
G = 9.80665
COARSE = dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def _window(ds, mask):
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]
    return mask & keep


# --- straight-line braking ----------------------------------------------------------------
@pytest.fixture(scope="module")
def braking(vehicle):
    return simulate(vehicle, BrakingOptions(speed=10.0, decel=G, bias=0.6,
                                                         **COARSE))


def test_braking_reaches_the_target_deceleration(braking):
    assert braking.completed, braking.events
    s = braking.summary()
    assert s["speed_at_brake_start_m_per_s"] == pytest.approx(10.0, rel=0.01)
    assert s["steady_deceleration_m_per_s2"] == pytest.approx(G, rel=0.03)
    ds = braking.dataset
    m = braking.record.manoeuvre
    w = _window(ds, m.steady_window(ds["time"].values))
    assert -ds["accel_long"].values[w].mean() == pytest.approx(G, rel=0.03)
    # Newton's law along the car: the tyres' longitudinal forces = -M a (measured a)
    fx = ds["tyre_fx"].values[w].sum(axis=1).mean()
    assert fx == pytest.approx(-ds.attrs["vehicle_mass_kg"] * s["steady_deceleration_m_per_s2"],
                               rel=0.02)
    assert not [e for e in braking.events if e.kind in ("wheel_lock", "wheel_lift",
                                                        "friction_limit")]
    # every wheel brakes: negative slip, far from locking at 1 g
    k = np.array(list(s["steady_slip_ratio"].values()))
    assert np.all(k < -0.01) and np.all(k > -0.3)


def test_braking_moves_the_wheel_loads_to_the_front(braking):
    s = braking.summary()
    rec = braking.record
    steady, hold = s["wheel_load_steady_n"], s["wheel_load_hold_n"]
    for c in ("LF", "RF"):
        assert steady[c] > hold[c] + 100
    for c in ("LR", "RR"):
        assert steady[c] < hold[c] - 100
    # the transfer against the closed form (m a h + sum J a / r) / l (h from the settle's
    # centre of mass); what is left is the pitched car's centre of mass moving forward
    axles = rec.extra["axles"]
    a = s["steady_deceleration_m_per_s2"]
    spin = sum(w.spin_inertia / w.radius for w in rec.extra["wheels"].values())
    expected = (axles["mass"] * axles["h"] + spin) * a / axles["l"]
    assert s["front_load_transfer_n"] == pytest.approx(expected, rel=0.04)
    # the total load stays the weight
    assert sum(steady.values()) == pytest.approx(sum(hold.values()), rel=0.005)


def test_braking_torque_split_and_friction_limit(braking):
    ds = braking.dataset
    tq = ds["brake_torque"].values.max(axis=0)
    corners = list(ds["corner"].values)
    front = tq[corners.index("LF")] + tq[corners.index("RF")]
    assert front / tq.sum() == pytest.approx(0.6, abs=1e-9)          # the bias input
    # 1.5 g with this bias asks more of the front tyres than their Magic Formula peak at the
    # transferred load: a friction-limit event (the limits computed independently here)
    m = replace(braking.record.manoeuvre, decel=1.5 * G)
    axles = braking.record.extra["axles"]
    dz = axles["mass"] * 1.5 * G * axles["h"] / axles["l"]
    fz_front = (axles["load"]["front"] + dz) / 2
    _, peak = peak_slip_ratio(m.tyre.tyre, fz_front)
    assert 0.6 * axles["mass"] * 1.5 * G > 2 * peak
    events = m.events(None, braking.record)
    assert any(e.kind == "friction_limit" and e.where == "front" for e in events)


# --- launch ---------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def launch(vehicle):
    return simulate(vehicle, LaunchOptions(speed=3.0, launch_time=1.2, **COARSE))


def test_launch_at_the_rear_traction_limit(launch):
    assert launch.completed, launch.events
    s = launch.summary()
    rec = launch.record
    axles = rec.extra["axles"]
    tyre = rec.manoeuvre.tyre.tyre
    # the peak slip ratio of the Magic Formula at the static rear wheel load
    fz0 = axles["load"]["rear"] / 2
    k = np.linspace(0.0, 0.5, 50001)
    assert s["kappa_peak"] == pytest.approx(k[np.argmax(magic_formula(tyre, fz0, k, 0.0).fx)],
                                            abs=2e-5)
    assert s["steady_rear_slip_ratio"] == pytest.approx(s["kappa_peak"], rel=0.05)
    # acceleration: the rear tyres' force at their transferred load over the mass (+ the
    # front wheels' spin inertia), a fixed point; more than mu_x g x the static rear share
    expected = traction_limit(tyre, axles, rec.extra["wheels"], s["kappa_peak"])
    a = s["steady_acceleration_m_per_s2"]
    assert a == pytest.approx(expected["acceleration_m_per_s2"], rel=0.03)
    mu = float(magic_formula(tyre, fz0, 0.0, 0.0).mu_x)
    assert a > mu * G * axles["load"]["rear"] / (axles["mass"] * G)
    ds = launch.dataset
    w = _window(ds, rec.manoeuvre.steady_window(ds["time"].values))
    fx = ds["tyre_fx"].values[w].sum(axis=1).mean()
    assert fx == pytest.approx(ds.attrs["vehicle_mass_kg"] * a, rel=0.02)     # Newton
    assert not [e for e in launch.events if e.kind in ("wheel_lift", "torque_limit")]


# --- skidpad --------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def skidpad(vehicle):
    return simulate(vehicle, SkidpadOptions(**COARSE))


def test_skidpad_holds_the_radius_near_the_tyres_limit(skidpad):
    assert skidpad.completed, skidpad.events
    s = skidpad.summary()
    st = s["steady"]
    loads = np.array(list(skidpad.record.settle.vertical_load().values()))
    mu = float(magic_formula(skidpad.record.manoeuvre.tyre.tyre, loads.mean(), 0.0, 0.0).mu_y)
    v = np.sqrt(0.9 * mu * G * 9.125)
    assert s["speed_m_per_s"] == pytest.approx(v, rel=1e-9)
    assert st["speed_m_per_s"] == pytest.approx(v, rel=0.02)
    assert st["radius_m"] == pytest.approx(9.125, rel=0.03)            # the path held
    assert st["lateral_acceleration_m_per_s2"] == pytest.approx(v * v / 9.125, rel=0.05)
    assert st["yaw_rate_rad_per_s"] == pytest.approx(v / 9.125, rel=0.05)
    assert not [e for e in skidpad.events if e.kind in ("wheel_lift", "radius_lost")]
    ds = skidpad.dataset
    w = _window(ds, skidpad.record.manoeuvre.steady_window(ds["time"].values))
    d = ds["steer"].values[w]
    lateral = ds["tyre_fx"].values[w] * np.sin(d) + ds["tyre_fy"].values[w] * np.cos(d)
    assert lateral.sum(axis=1).mean() == pytest.approx(
        ds.attrs["vehicle_mass_kg"] * st["lateral_acceleration_m_per_s2"], rel=0.03)


# --- options and the command line -----------------------------------------------------------
def test_bad_options_name_the_field():
    with pytest.raises(InputError) as exc:
        BrakingOptions(bias=1.5)
    assert exc.value.field == "bias"
    with pytest.raises(InputError) as exc:
        BrakingOptions(speed=10.0, end_speed=0.5)
    assert exc.value.field == "end_speed"
    with pytest.raises(InputError) as exc:
        SkidpadOptions(angle=math.radians(85.0))
    assert exc.value.field == "angle"
    with pytest.raises(InputError) as exc:      # a share of the tyres' peak
        SkidpadOptions(margin=7.0)
    assert exc.value.field == "margin"
    r = CliRunner().invoke(app, ["braking", str(EXAMPLE), "--bias", "2", "--out",
                                 "/tmp/never-written"])
    assert r.exit_code == 2 and "--bias" in r.output


def test_cli_braking_writes_history_summary_and_plots(tmp_path):
    out = tmp_path / "braking"
    r = CliRunner().invoke(app, ["braking", str(EXAMPLE), "--speed", "6", "--decel-g", "0.8",
                                 "--ramp", "1.5", "--hold", "0.2", "--order", "1",
                                 "--elements", "2", "--modes", "10", "--out", str(out)])
    assert r.exit_code == 0, r.output
    s = json.loads((out / "summary.json").read_text())
    assert s["completed"] and s["steady_deceleration_m_per_s2"] == pytest.approx(0.8 * G,
                                                                                 rel=0.03)
    for f in ("history.nc", "braking_motion.png", "braking_tyres.png"):
        assert (out / f).exists(), f


# --- braking in a turn ----------------------------------------------------------------------
def test_braking_in_a_turn_reports_combined_slip(vehicle):
    r = simulate(vehicle, BrakingInTurnOptions(**COARSE))
    assert r.completed, r.events
    s = r.summary()
    assert s["braking_deceleration_m_per_s2"] == pytest.approx(0.5 * G, rel=0.05)
    assert s["steady"]["radius_m"] == pytest.approx(9.125, rel=0.05)
    ds = r.dataset
    # the friction-ellipse use, recomputed here from the forces and the Magic Formula peaks
    fz = ds["tyre_fz"].values
    f = magic_formula(r.record.manoeuvre.tyre.tyre, np.maximum(fz, 1e-9), 0.0, 0.0)
    fzp = np.maximum(fz, 1e-9)
    use = np.hypot(ds["tyre_fx"].values / (f.mu_x * fzp), ds["tyre_fy"].values / (f.mu_y * fzp))
    on = fz > 0
    assert np.allclose(ds["combined_slip_use"].values[on], use[on], rtol=1e-9)
    peak = max(s["peak_combined_slip_use"].values())
    assert 0.5 < peak < 1.05
    m = replace(r.record.manoeuvre, combined_limit=0.5 * peak)
    events = m.events(None, r.record)
    assert any(e.kind == "combined_slip" and e.time >= m.brake_start for e in events)
    # a run that stopped (diverged) before the brakes came on: its summary says so, no
    # traceback (the deck car's short turn-braking diverged in the turn and crashed here)
    early = replace(r.record, dataset=ds.isel(time=np.flatnonzero(
        ds["time"].values < m.brake_start - 0.05)), completed=False)
    cut = m.summary(early)
    assert cut["peak_combined_slip_use"] == {} and cut["peak_pickup_loads_braking"] == {}
    assert np.isnan(cut["braking_deceleration_m_per_s2"])


def _steady(ds):
    """The last 0.5 s of a skidpad: the window, the quasi-static state at its mean
    accelerations, the mean wheel loads and the force along the rack on the chassis."""
    t = ds["time"].values
    w = t > t[-1] - 0.5
    state = AccelerationState("skidpad", ax=float(ds["accel_long"].values[w].mean()),
                              ay=float(ds["accel_lat"].values[w].mean()))
    fz = {str(c): float(ds["tyre_fz"].sel(corner=c).values[w].mean())
          for c in ds["corner"].values}
    return w, state, fz


def _front_share(fz):
    """The front axle's share of the lateral load transfer."""
    front, rear = abs(fz["LF"] - fz["RF"]), abs(fz["LR"] - fz["RR"])
    return front / (front + rear)


@pytest.fixture(scope="module")
def wide_skidpad(vehicle):
    """The skidpad on R = 20 m: the same lateral acceleration, under half the steer."""
    return simulate(vehicle, SkidpadOptions(radius=20.0, **COARSE))


def test_skidpad_against_quasi_static_differs_by_the_steer_angle(vehicle, skidpad,
                                                                wide_skidpad):
    """The quasi-static car is not steered, the skidpad's is (L / R plus the slip angles):
    the rack force and the front/rear split of the lateral load transfer differ between the
    two by a part proportional to 1 / R. Extrapolated to straight ahead (1 / R -> 0) from
    R = 9.125 and 20 m, the rack force gap falls to under 15 % of the skidpad's and the front
    share to within 2 points of the quasi-static one (measured 16 of 177 N; 43.0 against
    44.0 %). The total lateral transfer sum y_i F_z,i needs no extrapolation: it agrees
    within 3 % at each radius, the spinning wheels' gyroscopic moment included
    (analyses/loads/quasi_static.py; without it 7 %). docs/loadcases.md."""
    vm = quasi_static.state_model(vehicle, COARSE["mesh"], "held")
    y = {c.name: float(c.point("WHEEL_CENTRE")[1]) for c in vm.suspension.corners}
    gaps, shares, inverse = [], [], []
    for run in (skidpad, wide_skidpad):
        ds = run.dataset
        w, state, fz = _steady(ds)
        qs = quasi_static.solve_state(vm, state)
        transfer = sum(y[c] * f for c, f in fz.items())
        assert sum(y[c] * f for c, f in qs.wheel_load.items()) == pytest.approx(transfer,
                                                                              rel=0.03)
        R = ds["chassis_rot"].values[w].reshape(-1, 3, 3)
        f = np.einsum("nji,npj->npi", R, ds["pickup_force"].values[w]).mean(axis=0)
        pick = [str(p) for p in ds["pickup"].values]
        rack = sum(f[pick.index(p)][1] for p in ("RACK1", "RACK2"))
        gaps.append(rack - qs.rack_force)
        shares.append(_front_share(fz) - _front_share(qs.wheel_load))
        inverse.append(1.0 / abs(run.record.manoeuvre.radius))
    gap0 = np.polyval(np.polyfit(inverse, gaps, 1), 0.0)
    share0 = np.polyval(np.polyfit(inverse, shares, 1), 0.0)
    assert abs(gaps[1]) < 0.7 * abs(gaps[0])          # it falls with the steer
    assert abs(gap0) < 0.15 * abs(gaps[0])
    assert abs(share0) < 0.02


def test_steady_skidpad_agrees_with_the_quasi_static_case(vehicle, wide_skidpad):
    """On R = 20 m (the skidpad's lateral acceleration under half its steer: at 9.125 m the
    steered front takes less of the lateral transfer, moving the outer front spring pickup
    by 5.3 % of the largest pickup load, the test above), the quasi-static state at the
    skidpad's measured steady accelerations (through the FE
    suspension, analyses/loads/quasi_static.py) against the multibody car's steady pickup loads in
    chassis axes (last 0.5 s): the axle loads within 5 % (measured front +3.4 %, rear -2.2 %:
    not isolated, docs/loadcases.md), the spring and push/pull-rod
    pickups within 5 % of the largest pickup load. (The front/rear split of the lateral
    transfer and the rack force differ by the steer angle: the test above. The two legs of a
    rigid wishbone share their fore-aft load in a way the elastic FE splits differently, and
    the rack mounts carry a self-balancing couple in the multibody model: those differ by
    more; docs/loadcases.md.)"""
    ds = wide_skidpad.dataset
    w, state, fz = _steady(ds)
    qs = quasi_static.run(vehicle, (state,), COARSE["mesh"]).cases[0]
    for axle in (("LF", "RF"), ("LR", "RR")):
        assert sum(qs.wheel_load[c] for c in axle) == pytest.approx(sum(fz[c] for c in axle),
                                                                    rel=0.05), axle
    R = ds["chassis_rot"].values[w].reshape(-1, 3, 3)
    f = np.einsum("nji,npj->npi", R, ds["pickup_force"].values[w]).mean(axis=0)
    pick = [str(p) for p in ds["pickup"].values]
    fq = np.array([qs.load_case.loads.get(p, (0.0,) * 6)[:3] for p in pick])
    largest = np.abs(fq).max()
    for k, p in enumerate(pick):
        if p[1:4] == "SPR" or p.startswith(("FSPR", "RSPR")):
            assert np.linalg.norm(f[k] - fq[k]) < 0.05 * largest, p
    # the rack: its two mounts' self-balancing set aside, the net load on the chassis across the
    # rack (x, z) and its moment about the mounts' midpoint, the mounts' moments included, is
    # the FE rack's (measured 1.2 % and 1.4 %; along the rack, the steering force, differs:
    # docs/loadcases.md)
    m = np.einsum("nji,npj->npi", R, ds["pickup_moment"].values[w]).mean(axis=0)
    fe = wide_skidpad.vehicle_mbd.fe.bare_chassis.model
    ks = [pick.index(p) for p in ("RACK1", "RACK2")]
    x = np.array([fe.xyz[fe.node(p)] for p in ("RACK1", "RACK2")])
    mid, span = x.mean(axis=0), float(np.linalg.norm(x[1] - x[0]))
    lq = [np.array(qs.load_case.loads[p], float) for p in ("RACK1", "RACK2")]
    net_q = sum(np.cross(xi - mid, li[:3]) + li[3:] for xi, li in zip(x, lq))
    net = sum(np.cross(xi - mid, f[k]) + m[k] for xi, k in zip(x, ks))
    across = (f[ks].sum(0) - fq[ks].sum(0))[[0, 2]]
    assert np.linalg.norm(across) < 0.05 * largest
    assert np.linalg.norm(net - net_q) < 0.05 * largest * span
