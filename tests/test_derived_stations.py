"""Derived twist stations and corners of a bare frame (model/layout.py, io/bare_frame.py),
checked against the examples' hand-written vehicle.yaml and the hardpoint table's own rows."""

import csv
import re
from dataclasses import replace

import numpy as np
import pytest

from chassisfe.analyses.statics import twist
from chassisfe.io.bare_frame import bare_vehicle, read_frame
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.layout import cross_sections, derive_stations
from paths import EXAMPLE, ROOT

PUSHROD = ROOT / "examples" / "pushrod_arb"
DECK, TABLE = PUSHROD / "frame.inp", PUSHROD / "hardpoints.csv"


@pytest.fixture(scope="module")
def fsae2012():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def pushrod():
    return load_vehicle(PUSHROD)


def _pairs(stations):
    return [(s.left, s.right) for s in stations]


def test_fsae2012_derived_stations_are_the_hand_written_ones(fsae2012):
    """The rule finds vehicle.yaml's eight stations (the thesis's), not one per x: the axle
    rings, the rack tube and the aft pickups' ring sit within a bay of a station."""
    derived = derive_stations(fsae2012.frame)
    assert _pairs(derived) == _pairs(fsae2012.stations)
    x = [fsae2012.frame.position(s.left)[0] for s in derived]
    assert x == pytest.approx(list(fsae2012.station_x()), abs=1e-3)
    # the node sets' names, COCKPIT being CK in the node file
    assert [s.name for s in derived] == ["FB", "FLCAF", "FLCAA", "FH", "CK", "MH", "RLCAF",
                                         "RB"]


def test_deck_stations_are_the_folders_with_readable_names(pushrod):
    frame, _ = read_frame(None, None, DECK, "mm")
    sections = cross_sections(frame)
    assert _pairs(s.station for s in sections) == _pairs(pushrod.stations)
    names = [s.station.name for s in sections]
    assert not any("'" in n for n in names)
    assert len(set(names)) == len(names)
    assert (names[0], names[3], names[5], names[-1]) == ("front bulkhead", "front hoop",
                                                          "main hoop", "rear bulkhead")
    for s in sections[1:-1]:
        if "hoop" not in s.station.name:   # S<k> x<mm>: k front to rear, the pair's x in mm
            k, x_mm = re.fullmatch(r"S(\d+) x(\d+)", s.station.name).groups()
            assert names.index(s.station.name) == int(k) - 1
            assert int(x_mm) == round(frame.position(s.station.left)[0] * 1e3)


def _inclined_main_hoop(frame, degrees=10.0):
    """The frame with its main hoop (node sets MH, FW) leaning back by ``degrees`` about its
    foot: each node moves rearward by its height above the foot x tan(angle)."""
    xyz = frame.xyz.copy()
    foot = frame.position("MH1")[2]
    for k, name in enumerate(frame.names):
        if re.fullmatch(r"(MH|FW)\d+", name):
            xyz[k, 0] -= (foot - xyz[k, 2]) * np.tan(np.radians(degrees))
    return frame.replace(xyz=xyz)


def test_inclined_main_hoop_is_one_station(fsae2012):
    frame = _inclined_main_hoop(fsae2012.frame)
    hoop = [k for k, n in enumerate(frame.names) if re.fullmatch(r"(MH|FW)\d+", n)]
    span = np.ptp(frame.xyz[hoop, 0])
    assert span > 0.1                                  # its nodes span 100+ mm of x
    groups = len({round(x, 3) for x in frame.xyz[hoop, 0]})
    assert groups >= 6                                 # in as many x planes
    sections = cross_sections(frame)
    assert _pairs(s.station for s in sections) == _pairs(fsae2012.stations)
    mh = [s for s in sections if s.station.name == "MH"][0]
    assert set(hoop) <= set(mh.nodes.tolist())        # the whole hoop is its cross-section
    # the twist distribution on the hand-written corners: no bay artefact
    vehicle = replace(fsae2012, frame=frame, stations=tuple(s.station for s in sections),
                      suspension=None)
    r = twist.run(vehicle, loads=np.array([300.0]), suspension="spider")
    _plausible_distribution(r)


def _plausible_distribution(r):
    """Bays that carry the whole torque have a positive, finite stiffness below 1e5 N m/deg,
    and the twist grows monotonically from the rear axle to the front."""
    bays = r.bay_stiffness_nm_per_deg[np.isfinite(r.bay_stiffness_nm_per_deg)]
    assert len(bays) >= 3
    assert np.all(bays > 0) and np.all(bays < 1e5)
    carried = ~np.isnan(r.bay_stiffness_nm_per_deg)
    steps = np.diff(r.angle_deg[:, 0])[carried]        # front to rear: the angle falls
    assert np.all(steps < 0)


def _table_rows():
    with open(TABLE) as handle:
        rows = [r for r in csv.reader(handle) if r and not r[0].startswith("#")]
    return {r[0]: np.array([float(v) for v in r[1:4]]) * 1e-3 for r in rows
            if r[0] in ("front wheel centre", "rear wheel centre")}


def test_table_corners_at_the_wheel_centres_and_on_their_side():
    frame, source = read_frame(None, None, DECK, "mm")
    vehicle = bare_vehicle(frame, source, "mm", hardpoints=TABLE)
    rows = _table_rows()
    for name, row, side in (("LF", "front", -1), ("RF", "front", 1), ("LR", "rear", -1),
                            ("RR", "rear", 1)):
        wc = rows[f"{row} wheel centre"] * np.array([1.0, -side, 1.0])   # rows are left
        assert vehicle.corners[name].wheel_centre == pytest.approx(wc, abs=1e-9)
        ys = [frame.position(p)[1] for p in vehicle.corners[name].pickups]
        assert all(side * y > 0 for y in ys)        # no centreline node in both spiders
    # the twist supports (Table 4.1) sit at those wheel centres
    model, _, centres = twist.supported_model(vehicle, "spider")
    for name in ("LF", "RF", "LR", "RR"):
        assert model.xyz[centres[name]] == pytest.approx(vehicle.corners[name].wheel_centre)


def test_deck_twist_with_derived_stations_and_table_corners(pushrod):
    frame, source = read_frame(None, None, DECK, "mm")
    derived = bare_vehicle(frame, source, "mm", hardpoints=TABLE)
    loads = np.array([300.0])
    r = twist.run(derived, loads=loads, suspension="spider")
    _plausible_distribution(r)
    given = twist.run(replace(derived, stations=pushrod.stations), loads=loads,
                      suspension="spider")
    assert r.stiffness_nm_per_deg == pytest.approx(given.stiffness_nm_per_deg, rel=1e-12)
    # the hand-written corners (the rack's node where the table has the rocker pivot's):
    # the same wheel centres, a stiffness within 10 % (a centreline node shared by LF's and
    # RF's spiders made it 46 % stiffer)
    hand = twist.run(replace(derived, stations=pushrod.stations, corners=pushrod.corners),
                     loads=loads, suspension="spider")
    assert r.stiffness_nm_per_deg == pytest.approx(hand.stiffness_nm_per_deg, rel=0.10)
