"""The bump manoeuvre (thesis 6.1) on the multibody vehicle: profile, time steps, trends,
bad input and the command line. Short manoeuvres on a coarse chassis mesh keep it fast; the
full 11.5 s manoeuvre runs in benchmarks/bump_speed.py. The example car carries its driver
and engine (docs/tyres-and-masses.md), as every manoeuvre does by default."""

from __future__ import annotations

import json
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from chassisfe.manoeuvres.bump import BumpOptions, run
from chassisfe.assembly.vehicle import build_vehicle_model
from chassisfe.cli import app
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres import bump as bump_module
from chassisfe.manoeuvres.bump import cam_bump
from chassisfe.manoeuvres.runner import run_manoeuvre
from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd
from chassisfe.model.connectors import ConnectorBehaviour

pytest.importorskip("exudyn")

# multibody (exudyn): the slow lane (python -m pytest -m "not slow" leaves it out)
pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
COARSE = MeshOptions(order=1, elements_per_member=2)
SHORT = dict(ramp_time=0.5, hold_time=0.3, pad=0.02, after=0.15, mesh=COARSE)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def test_cam_profile_is_eq_6_1():
    h, T = 0.0254, 0.1016 / 11.176
    t = np.linspace(-0.1 * T, 1.1 * T, 2401)
    b, v = cam_bump(t, h, T)
    assert b.max() == pytest.approx(h, rel=1e-12)
    assert t[np.argmax(b)] == pytest.approx(T / 2, abs=T / 1000)
    assert np.all(b >= 0) and b[0] == 0 and b[-1] == 0
    assert np.allclose(v, np.gradient(b, t), atol=1e-3 * np.abs(v).max())
    a = np.gradient(v, t)
    # zero velocity and acceleration where the bump starts, peaks and ends (cam design)
    for tt in (0.0, T):
        i = np.argmin(np.abs(t - tt))
        assert abs(v[i]) < 1e-3 * np.abs(v).max()
        assert abs(a[i]) < 2e-2 * np.abs(a).max()
    assert np.abs(v).max() == pytest.approx(2 * h / (T / 2), rel=1e-4)   # cycloid: 2 h / T_h


def test_time_steps_follow_the_physics():
    m = BumpOptions()
    p = m.steps
    phases = m.schedule(wheelbase=1.6002)
    by = {ph.name: ph for ph in phases}
    T = m.length / m.speed
    assert by["front bump"].step == pytest.approx(T / 100)        # 100 points across a bump
    assert by["rear bump"].t0 - by["front bump"].t0 == pytest.approx(1.6002 / m.speed)
    assert by["ramp"].step == pytest.approx(1 / (p.ramp_points * p.ramp_hz))
    assert by["ramp"].step > 100 * by["front bump"].step            # coarse in the ramp
    assert by["front ring-down"].step == pytest.approx(1 / (p.points_per_period * p.free_hz))
    assert by["ramp"].t1 == pytest.approx(m.gravity_time + 5.0)
    assert phases[-1].t1 == pytest.approx(by["rear bump"].t1 + 0.5)
    assert phases[-1].t1 == pytest.approx(11.402, abs=1e-3)        # the thesis's ~11.5 s
    total = sum(ph.n_steps for ph in phases)
    assert total < 1200
    # at a speed where the rear bump falls into the front ring-down the finer step wins
    fast = BumpOptions(speed=25.0).schedule(1.6002)
    rear = next(ph for ph in fast if ph.name == "rear bump")
    assert rear.step == pytest.approx(0.1016 / 25.0 / 100)


@pytest.fixture(scope="module")
def bump(vehicle):
    return run(vehicle, BumpOptions(**SHORT))


def _peak_time(t, x):
    return t[np.argmax(np.abs(x))]


def test_left_and_right_are_identical(bump):
    ds = bump.dataset
    assert bump.completed
    s = ds["spring_dl"]
    for left, right in (("LF", "RF"), ("LR", "RR")):
        a, b = s.sel(corner=left).values, s.sel(corner=right).values
        peak = np.abs(a - a[0]).max()
        assert np.abs(a - b).max() < 1e-6 * peak
        ga, gb = ds["ground_u"].sel(corner=left).values, ds["ground_u"].sel(corner=right).values
        assert np.abs(ga[:, 2] - gb[:, 2]).max() < 1e-6 * np.abs(ga[:, 2]).max()


def test_rear_bump_one_wheelbase_later(bump):
    ds = bump.dataset
    t = ds["time"].values
    z = ds["ground_u"].sel(axis="z").values
    front = _peak_time(t, z[:, list(ds["corner"].values).index("LF")])
    rear = _peak_time(t, z[:, list(ds["corner"].values).index("LR")])
    step = np.diff(t[(t > front - 1e-3) & (t < front + 1e-3)]).max()
    delay = ds.attrs["wheelbase_m"] / ds.attrs["speed_m_per_s"]
    assert abs((rear - front) - delay) <= step * 1.001
    # the ground nodes follow the prescribed profile (Table 6.3: U3 = -bump)
    assert np.allclose(-z, ds["bump_input"].values, atol=1e-9)
    assert -z.min() == pytest.approx(0.0254, rel=1e-6)


def test_springs_peak_after_the_ground(bump):
    ds = bump.dataset
    t = ds["time"].values
    for corner in ds["corner"].values:
        ground = -ds["ground_u"].sel(corner=corner, axis="z").values
        axle_t = ds.attrs["front_bump_start_s" if corner.endswith("F") else "rear_bump_start_s"]
        w = (t >= axle_t) & (t <= axle_t + 0.12)
        spring = ds["spring_dl"].sel(corner=corner).values
        t_ground = t[w][np.argmax(ground[w])]
        t_spring = t[w][np.argmin(spring[w])]            # largest compression
        assert t_spring > t_ground, corner


def test_chassis_moves_less_than_the_bump(bump):
    ds = bump.dataset
    t = ds["time"].values
    before = np.searchsorted(t, ds.attrs["front_bump_start_s"]) - 1
    for node in ds.attrs["bulkhead_nodes"].split():
        z = ds["node_u"].sel(node=node, axis="z").values
        moved = np.abs(z[before:] - z[before]).max()
        assert 0 < moved < ds.attrs["bump_height_m"]
    # the elastic pickup displacements stay well under a millimetre (thesis: < 1 mm)
    assert np.abs(ds["node_e"].values).max() < 1e-3


def test_wheel_lift_is_reported_with_its_time(bump):
    lifts = [e for e in bump.events if e.kind == "wheel_lift"]
    assert {e.where for e in lifts} == {"LF", "RF", "LR", "RR"}
    ds = bump.dataset
    for e in lifts:
        start = ds.attrs["front_bump_start_s" if e.where.endswith("F") else "rear_bump_start_s"]
        assert start < e.time < start + 0.1
        f = ds["tyre_force"].sel(corner=e.where).values
        i = np.searchsorted(ds["time"].values, e.time)
        assert f[i] > 0 and np.all(f[:i] <= 0)


def test_histories_and_summary(bump, tmp_path):
    ds = bump.dataset
    for name in ("spring_dl", "tyre_dl", "ground_u", "chassis_v", "wheel_v", "node_u", "node_e",
                 "pickup_force", "pitch"):
        assert name in ds and np.all(np.isfinite(ds[name].values))
    assert set(ds["pickup"].values) >= {"FUCAF1", "RLCAA2", "FBC1", "RACK1", "FSPR1"}
    path = tmp_path / "h.nc"
    ds.to_netcdf(path, engine="netcdf4")
    back = xr.open_dataset(path)
    assert np.allclose(back["spring_dl"].values, ds["spring_dl"].values)
    s = bump.summary()
    assert s["completed"] and s["steps"] > 0 and s["simulated_s"] > 0
    assert set(s["peak_pickup_loads"]) == set(ds["pickup"].values)
    assert all(v["peak_n"] > 0 for v in s["peak_pickup_loads"].values())
    assert max(abs(e) for e in s["settle"]["relative_error"].values()) < 0.005
    json.dumps(s)


def test_frame_mode_shapes_give_the_recorded_elastic_field(bump, vehicle):
    """history.nc's mode basis at the frame's nodes (every frame node and each member's
    middle mesh node), times modal_q, is the recorded nodes' elastic displacement (the
    report draws the whole frame from it)."""
    ds = bump.dataset
    drawn = [str(n) for n in ds["frame_node"].values]
    assert set(vehicle.frame.names) <= set(drawn)
    assert ds["frame_mode_shape"].shape == (ds.sizes["mode"], len(drawn), 3)
    e = np.einsum("tm,mni->tni", ds["modal_q"].values, ds["frame_mode_shape"].values)
    for node in ds["node"].values:
        if str(node) in drawn:
            k = drawn.index(str(node))
            recorded = ds["node_e"].sel(node=node).values
            assert np.allclose(e[:, k], recorded, atol=1e-9 * np.abs(recorded).max()), node
    mid = [n for n in drawn if ":" in n]
    assert mid and np.abs(e[:, [drawn.index(n) for n in mid]]).max() > 0
    xyz = dict(zip(vehicle.frame.names, np.asarray(vehicle.frame.xyz)))
    for n in mid:                                    # on its member, between its ends
        a, b = n.split(":")[0].split("-")
        x = ds["frame_node_xyz"].values[drawn.index(n)]
        assert np.isclose(np.linalg.norm(x - xyz[a]) + np.linalg.norm(x - xyz[b]),
                          np.linalg.norm(xyz[b] - xyz[a]))


def test_no_pitch_from_the_slow_ramp(vehicle):
    """Table 6.2's ramp (2.24 m/s^2) hardly pitches the car: the difference between
    accelerating and cruising is a hundredth of a degree (thesis Fig. 6.6: no apparent change
    in spring displacement)."""
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE))
    man = BumpOptions(speed=2.2352, ramp_time=1.0, hold_time=0.8, bump=False)
    r = run_manoeuvre(vm, man)
    ds = r.dataset
    t = ds["time"].values
    accelerating = np.searchsorted(t, 1.95)           # steady under the ramp
    cruising = len(t) - 1
    pitch = ds["pitch"].values
    # measured 0.0022 deg with driver and engine aboard (the example's default), 0.011 bare
    assert abs(pitch[accelerating] - pitch[cruising]) < np.radians(0.02)
    springs = ds["spring_dl"].values
    assert np.abs(springs[accelerating] - springs[cruising]).max() < 0.2e-3  # 0.05 (0.15) mm
    assert ds["chassis_v"].values[-1, 0] == pytest.approx(2.2352, rel=1e-4)
    assert not r.events


def test_a_manoeuvre_past_the_spring_stops_is_reported(vehicle):
    susp = vehicle.require_suspension()
    tight = {name: replace(axle, spring=ConnectorBehaviour.symmetric(
        axle.spring.stiffness, axle.spring.damping, 0.008)) for name, axle in susp.axles.items()}
    susp = replace(susp, axles=tight)
    fe = build_vehicle_model(vehicle, susp, mesh=COARSE)
    vm = build_vehicle_mbd(fe, MBDOptions(mesh=COARSE))
    man = BumpOptions(ramp_time=1.0, hold_time=0.1, pad=0.02, after=0.0)
    r = run_manoeuvre(vm, man)
    stops = [e for e in r.events if e.kind == "spring_stop"]
    assert stops, [e.as_dict() for e in r.events]
    first = min(e.time for e in stops)            # the front springs, in the front bump
    assert man.bump_start() < first < man.bump_start() + 0.1
    assert {e.where for e in stops} >= {"LF", "RF"}
    # the stop holds: past 8 mm the travel grows by a fraction of a millimetre only
    dl = r.recorder.array("spring_len", ("LF",))[:, 0] - vm.spring("LF").connector.initial_length
    assert 0.008 < np.abs(dl).max() < 0.0083     # measured 8.16 mm (bare car 8.21 mm)


def test_a_diverging_solve_stops_with_time_and_step(vehicle, monkeypatch):
    real = bump_module.cam_bump
    man = BumpOptions(ramp_time=0.3, hold_time=0.1, pad=0.02, after=0.05)
    t_bad = man.bump_start() + 0.3 * man.bump_duration

    def broken(t, h, d):                      # bad input: the ground profile turns into NaN
        b, v = real(t, h, d)
        return np.where(np.asarray(t) + man.bump_start() > t_bad, np.nan, b), v
    monkeypatch.setattr(bump_module, "cam_bump", broken)
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE))
    r = run_manoeuvre(vm, man)
    assert not r.completed
    (e,) = [e for e in r.events if e.kind == "diverged"]
    assert e.where == "front bump"
    assert "step" in e.detail and abs(e.time - t_bad) < 5 * man.bump_duration / 100
    t = r.recorder.times()
    assert len(t) and t[-1] <= t_bad + 1e-9 and t[-1] > man.bump_start()   # kept so far


def test_cli_bump_writes_history_plots_and_summary(tmp_path):
    out = tmp_path / "b"
    result = CliRunner().invoke(app, [
        "bump", str(EXAMPLE), "--ramp", "0.3", "--hold", "0.1", "--after", "0.05",
        "--order", "1", "--elements", "2", "--modes", "10", "--out", str(out)])
    assert result.exit_code == 0, result.output
    assert (out / "history.nc").exists()
    assert len(list(out.glob("fig_6_*.png"))) >= 8
    s = json.loads((out / "summary.json").read_text())
    for key in ("wall_s", "simulated_s", "steps", "peak_pickup_loads", "real_time_factor",
                "events", "settle", "chassis_modes"):
        assert key in s
    assert s["chassis_modes"] >= 20
    assert "wheel_lift" in result.output
    bad = CliRunner().invoke(app, ["bump", str(EXAMPLE), "--speed", "-1", "--out",
                                   str(tmp_path / "x")])
    assert bad.exit_code != 0
