"""What no suspension does, checked on every manoeuvre (``manoeuvres/records.plausibility_events``)
and
refused where it would become a load case (docs/multibody.md, "Checks on the loads"):

- a pickup moment beyond the largest pickup force of its instant times the frame's size (the
  rack's two mounts on a 1-element-per-member chassis took +-7.8e11 N m on
  examples/pushrod_arb, which balanced, and strength gave RF 7e-11): an event, ``loads``
  refuses to distil it, and the mesh that makes it is refused when the car is built;
- a pickup load beyond ``PEAK_WEIGHTS`` times the car's weight, and a corner that fights on
  its links instead of moving on its spring (a rear toe change per travel against the
  ground's yaw pin: 11.6 kN on the deck car, with no word before).
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path
from types import SimpleNamespace

import numpy as np
import pytest
import xarray as xr

from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions

pytest.importorskip("exudyn")

ROOT = Path(__file__).resolve().parents[1]
MESH = MeshOptions(order=1, elements_per_member=2)


def _dataset(moment_nm: float) -> xr.Dataset:
    t = np.array([1.0, 1.1, 1.2])
    f = np.zeros((3, 2, 3))
    f[:, 0, 2], f[:, 1, 1] = 1500.0, 800.0                  # 1.5 kN at most
    m = np.zeros((3, 2, 3))
    m[1, 1, 2] = moment_nm
    return xr.Dataset({"pickup_force": (("time", "pickup", "axis"), f),
                       "pickup_moment": (("time", "pickup", "axis"), m)},
                      coords={"time": t, "pickup": ["N5", "N18"], "axis": ["x", "y", "z"]},
                      attrs={"gravity_step_s": 1.0})


def _vm(size_m: float = 2.0):
    xyz = np.array([[0.0, 0.0, 0.0], [size_m, 0.3, 0.4]])
    return SimpleNamespace(fe=SimpleNamespace(bare_chassis=SimpleNamespace(
        model=SimpleNamespace(xyz=xyz))), chassis=object())


def test_a_moment_beyond_the_largest_force_across_the_frame_is_named():
    from chassisfe.manoeuvres.records import implausible_moments, moment_message

    assert implausible_moments(_vm(), _dataset(2999.0)) == []      # 1.5 kN x 2 m = 3 kN m
    (bad,) = implausible_moments(_vm(), _dataset(7.8e11))
    assert bad["pickup"] == "N18" and bad["time_s"] == 1.1
    line = moment_message([bad])
    assert "N18" in line and "7.8e+11 N m" in line and "--mbd-elements" in line
    assert "\n" not in line


def test_loads_refuses_to_distil_an_implausible_moment():
    from chassisfe.analyses.loads.distill import distill

    result = SimpleNamespace(vehicle_mbd=_vm(), dataset=_dataset(7.8e11),
                             record=SimpleNamespace(manoeuvre=SimpleNamespace(name="bump")))
    with pytest.raises(InputError, match="N18.*--mbd-elements"):
        distill(result)


@pytest.mark.slow
def test_a_rack_whose_two_mounts_reach_each_other_is_refused_at_the_build():
    """2-node beams, 1 element per member: each rack mount's rigid marker spans the tube to
    the other mount (measured before: +-5e11 N m at rest, 367 N m on the complete basis);
    2 elements per member build (3.5 N m)."""
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd.options import MBDOptions
    from chassisfe.mbd.vehicle import build_vehicle_mbd

    car = load_vehicle(ROOT / "examples" / "pushrod_arb")
    coarse = MeshOptions(order=1, elements_per_member=1)
    with pytest.raises(InputError, match=r"mounts N18 and N19 .*--mbd-elements"):
        build_vehicle_mbd(car, MBDOptions(mesh=coarse, n_modes=6, occupants=False))
    build_vehicle_mbd(car, MBDOptions(mesh=MESH, n_modes=6, occupants=False))


@pytest.fixture(scope="module")
def toe_steering_deck(tmp_path_factory):
    """examples/deck_table with the rear toe link's inner end 38 mm below the upper
    wishbone's pivot axis: a large toe change per travel."""
    from typer.testing import CliRunner

    from chassisfe.cli import app
    from chassisfe.io.vehicle_folder import load_vehicle

    out = tmp_path_factory.mktemp("toe")
    subprocess.run([sys.executable, str(ROOT / "examples" / "deck_table" / "make_inputs.py"),
                    str(out)], check=True)
    table = out / "hardpoints.csv"
    text = table.read_text()
    row = "rear toe link inboard,-1690.0,-208.9,-338.3,"
    assert row in text
    table.write_text(text.replace(row, "rear toe link inboard,-1690.0,-208.9,-300.0,"))
    res = CliRunner().invoke(app, ["new", str(out / "car"), "--abaqus", str(out / "frame.inp"),
                                   "--units", "mm", "--hardpoints", str(table)])
    assert res.exit_code == 0, res.output
    return load_vehicle(out / "car")


def _bump(vehicle):
    from chassisfe.manoeuvres.bump import BumpOptions, run

    return run(vehicle, BumpOptions(ramp_time=1.0, hold_time=0.3, after=0.3, n_modes=6,
                                    mesh=MESH))


@pytest.mark.slow
def test_a_corner_fighting_on_its_links_is_reported(toe_steering_deck, monkeypatch):
    """With the ground's yaw pin on the rear (as before ``ground_dofs_held``) the rear springs
    move 2.5 mm of their 6.6 and the toe links take 11.6 kN: ``pickup_peak`` and
    ``suspension_locked`` for LR and RR, each one line, in the events and the summary."""
    import chassisfe.mbd.vehicle as vehicle_module

    monkeypatch.setattr(vehicle_module, "ground_dofs_held", lambda layout, corner: ())
    r = _bump(toe_steering_deck)
    kinds = {(e.kind, e.where) for e in r.events}
    assert {("suspension_locked", "LR"), ("suspension_locked", "RR")} <= kinds
    peak = [e for e in r.events if e.kind == "pickup_peak"]
    assert len(peak) == 1 and "TIE_ROD_INNER" in peak[0].where
    assert all("\n" not in e.detail for e in r.events)
    summary = [e["kind"] for e in r.summary()["events"]]
    assert "suspension_locked" in summary and "pickup_peak" in summary


@pytest.mark.slow
def test_the_same_car_on_its_toe_links_alone_moves_on_its_springs(toe_steering_deck):
    """The fix: the toe link alone holds the rear upright's yaw; nothing fights (largest
    pickup load 1.44 kN, the rear rockers), and the recorded spring force is the spring's
    tension (it was the force vector's global x component: 1.6 N for the front springs'
    ~100 N)."""
    r = _bump(toe_steering_deck)
    assert not [e for e in r.events if e.kind in ("suspension_locked", "pickup_peak",
                                                  "implausible_moment")]
    ds = r.dataset
    hold = int(np.searchsorted(ds["time"].values, ds.attrs["hold_end_s"])) - 1
    vm = r.vehicle_mbd
    for c in ds["corner"].values:
        k = vm.spring(str(c)).connector.behaviour.stiffness
        dl = ds["spring_dl"].sel(corner=c).values
        force = ds["spring_force"].sel(corner=c).values
        # settled (at rest: no damper force): the spring's own law; the x component of the
        # front springs' force was 0.08 N of their 4.35 N there
        assert force[0] == pytest.approx(k * dl[0], rel=1e-6, abs=1e-6), (c, force[0])
        assert force[hold] < -50.0                   # rolling, the springs carry the car
