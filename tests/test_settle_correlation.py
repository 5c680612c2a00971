"""Spring preload from the car standing on its wheels (docs/testdata.md): the settle
(``recreations.recreate_settle``, linear statics on the FE vehicle) with the front springs
preloaded 150 N beyond the occupants' share and the rear 80 N less; its four damper pots
with 20 um of noise over 3 s in a MoTeC CSV; from no extra preload the fit recovers both
within 2 %, with 95 % intervals that contain the truth. Beside it the closed form of a
preload's effect on an isolated corner, and the errors of a preload on another test."""

from __future__ import annotations

import numpy as np
import pytest

from chassisfe.analyses.testdata.calibration import calibrate
from chassisfe.analyses.testdata.correlation import measured_series, synthetic_log
from chassisfe.analyses.testdata.recreations import CorrelateOptions, run_test
from chassisfe.analyses.testdata.signals import Series
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.report.correlation import write_motec_csv

from paths import EXAMPLE

CORNERS = ("LF", "RF", "LR", "RR")
MAP = "test: {kind: settle}\nprocessing: {rate_hz: 100, cutoff_hz: 10}\nchannels:\n" + "".join(
    f"  Damper {c}: {{quantity: spring_dl, corner: {c}, sign: -1}}\n" for c in CORNERS)
NAMES = ("front_spring_preload", "rear_spring_preload")
TRUTH = np.array([150.0, -80.0])
MESH = dict(mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def setup(tmp_path_factory):
    d = tmp_path_factory.mktemp("settle")
    (d / "map.yaml").write_text(MAP)
    cmap = load_channel_map(d / "map.yaml")
    vehicle = load_vehicle(EXAMPLE)
    t = np.arange(0.0, 3.0, 0.01)
    clock = {f"Damper {c}": Series("", "", "m", t, np.zeros_like(t)) for c in CORNERS}
    truth = CorrelateOptions(model_kwargs=MESH, spring_preload=dict(zip(("front", "rear"),
                                                                        TRUTH)))
    ds = run_test(vehicle, clock, cmap, truth)
    tl, values = synthetic_log(ds, cmap, 100.0, 100.0, {n: 2e-5 for n in clock}, seed=0,
                               t0=0.0)
    write_motec_csv(d / "settle.csv", tl, {n: ("mm", v) for n, v in values.items()})
    return d, vehicle, cmap, ds


def test_settle_recovers_the_spring_preloads(setup):
    d, vehicle, cmap, _ = setup
    series = measured_series(read_log(d / "settle.csv"), cmap, vehicle)
    cal = calibrate(vehicle, series, cmap, NAMES, CorrelateOptions(model_kwargs=MESH))
    assert np.all(np.abs(cal.fitted / TRUTH - 1) < 0.02), cal.summary()
    assert np.all((cal.ci95[:, 0] <= TRUTH) & (TRUTH <= cal.ci95[:, 1])), cal.summary()
    assert cal.summary()["parameters"]["front_spring_preload"]["units"] == "N"
    assert cal.after.lag == 0.0


def test_preload_lifts_its_axle(setup):
    """More compression preload extends the springs of its axle: de/dP > 0, and by less than
    an isolated spring would (1 / k: the tyre and the rest of the car share the load)."""
    d, vehicle, cmap, ds = setup
    clock = {f"Damper {c}": Series("", "", "m", ds.time.values, ds.time.values * 0)
             for c in CORNERS}
    more = run_test(vehicle, clock, cmap, CorrelateOptions(model_kwargs=MESH, spring_preload={
        "front": 250.0, "rear": -80.0}))
    de = (more["spring_dl"] - ds["spring_dl"]).isel(time=0).sel(corner=["LF", "RF"]).values
    k = vehicle.require_suspension().axles["front"].spring.stiffness
    assert np.all(de > 0) and np.all(de < 100.0 / k)


def test_a_preload_needs_a_settle(setup):
    d, vehicle, _, _ = setup
    (d / "twist.yaml").write_text("test: {kind: twist}\nchannels:\n  L: {quantity: twist_load}\n")
    cmap = load_channel_map(d / "twist.yaml")
    with pytest.raises(InputError, match="fitted on a settle test"):
        run_test(vehicle, {}, cmap, CorrelateOptions(spring_preload={"front": 1.0}))
