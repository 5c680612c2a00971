"""A manoeuvre on a team's own car: the thesis's bump on examples/pushrod_arb (an Abaqus deck in
mm, push rods on the lower wishbones, rockers given by an axis with their pivots off the frame's
nodes, a front U-bar; docs/own-car.md). Off-frame pickups are anchored to a frame node
(mbd/offframe.py); the records name the pickup itself, which the FE ties to its tube."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from chassis_balance import force_imbalance

from chassisfe.manoeuvres.bump import BumpOptions, run
from chassisfe.io.vehicle_folder import load_vehicle

pytest.importorskip("exudyn")
pytestmark = pytest.mark.slow

CAR = Path(__file__).resolve().parents[1] / "examples" / "pushrod_arb"


@pytest.fixture(scope="module")
def bump():
    return run(load_vehicle(CAR), BumpOptions(ramp_time=1.0, hold_time=0.5))


def test_bump_on_the_own_car_runs_and_settles_on_eqs_6_2_6_3(bump):
    s = bump.summary()
    assert s["completed"], s["events"]
    errors = s["settle"]["relative_error"].values()
    assert max(abs(e) for e in errors) < 0.01                       # measured 0.13 %
    # the ground rises under both axles: the springs' peak compression beyond the settle
    ds = bump.dataset
    travel = ds["spring_dl"].values - ds["spring_dl"].values[0]
    assert np.abs(travel).max() > 1e-3


def test_off_frame_pickups_are_recorded_under_their_own_names(bump):
    """Each off-frame pickup's marker sits on its anchor (a frame node of the condensed
    chassis), but its load is recorded under the pickup's own node, where the FE chassis ties
    it to its tube or bracket, so a load case carries it there. Before, the records named the
    anchor and lost the lever from it to the pickup (4.6e-3 of the largest load times the
    chassis's size in moment; now below 1e-4, tests/test_load_balance.py)."""
    ds = bump.dataset
    vehicle = load_vehicle(CAR)
    off = {name for c in vehicle.suspension.corners for name in c.off_frame_points()}
    anchored = dict(item.split(" -> ") for item in ds.attrs["anchored_pickups"].split("; "))
    assert set(anchored) == off                                     # all eight of them
    pickups, nodes = list(map(str, ds["pickup"].values)), set(map(str, ds["node"].values))
    assert off <= set(pickups) and not off & nodes                  # histories at anchors
    f0 = ds["pickup_force"].values[0]                              # settled
    for name, anchor in anchored.items():
        assert anchor in nodes
        least = 1.0 if "ARB" in name else 10.0     # a bar bearing: its share of the bar's weight
        assert np.linalg.norm(f0[pickups.index(name)]) > least      # rockers, springs, bar


def test_recorded_loads_balance_the_own_cars_chassis(bump):
    """Pickups (off-frame ones under their own names), occupants, the drive and gravity give the
    chassis its m a at every sample (as tests/test_distill.py on the main example); without
    the anchored pickups' loads the rockers' share would be missing."""
    ds, vm = bump.dataset, bump.vehicle_mbd
    total = force_imbalance(ds, vm)
    largest = np.abs(ds["pickup_force"].values).max()
    # the bump's Newton tolerance of 1e-5 leaves 3e-5 on the main example
    assert np.abs(total).max() < 1e-4 * largest
