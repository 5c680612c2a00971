"""Plausibility on read and in check (model/plausibility.py, io/plausible.py): overall size,
mass per class, a suspected unit mismatch, with the numbers; and check's station picture."""

import logging
import re
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml
from cli_runner import run_cli

from chassisfe.io.bare_frame import read_frame
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.plausibility import car_findings
from chassisfe.report.stations_view import station_planes
from paths import DATA, EXAMPLE, ROOT

DECK = ROOT / "examples" / "pushrod_arb" / "frame.inp"
LOGGER = "chassisfe.io.plausible"


def _deck_x_extent() -> float:
    """max - min of the deck's *NODE x, as written (no units)."""
    xs, on = [], False
    for line in DECK.read_text().splitlines():
        if line.startswith("*"):
            on = line.upper().startswith("*NODE")
            continue
        if on and line.strip():
            xs.append(float(line.split(",")[1]))
    return max(xs) - min(xs)


def _warnings(caplog):
    return [r.getMessage() for r in caplog.records if r.name == LOGGER]


def test_mm_deck_read_as_inches_warns_with_the_numbers(caplog):
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        mm, _ = read_frame(None, None, DECK, "mm")
    assert _warnings(caplog) == []
    caplog.clear()
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        read_frame(None, None, DECK, "in")
    (message,) = _warnings(caplog)
    length_in = _deck_x_extent() * 0.0254                    # 2133.6 "in" = 54.2 m
    # the deck's numbers in lbf s^2/in^4 and in, not t/mm^3 and mm: the mass scales as
    # density x length^3, (4.448 N s^2 / 0.0254^4 m^4 per 1e12 kg/m^3) x 25.4^3
    mass_in = mm.tube_mass() * 4.4482216152605 / 0.0254 ** 4 / 1e12 * 25.4 ** 3
    assert f"{length_in:.3g} m long" in message and f"{mass_in:.2g} kg" in message
    assert message.startswith(f"{DECK}: --units: ")
    assert "are the units mm, not in?" in message
    assert f"{_deck_x_extent() * 1e-3:.3g} m in mm" in message
    assert (length_in, round(mass_in, 1)) == (pytest.approx(54.19344), 4.9)


def test_cli_prints_the_warning(tmp_path):
    """A command shows it (logged, stderr); the run still completes (a warning, not an error)."""
    out = subprocess.run([sys.executable, "-m", "chassisfe", "twist", "--abaqus", str(DECK),
                          "--units", "in", "--loads", "300", "--compare", "base", "--out",
                          str(tmp_path / "t")],
                         capture_output=True, text=True, timeout=300)
    assert out.returncode == 0, out.stderr
    text = " ".join(out.stderr.split())
    assert "54.2 m long" in text and "are the units mm, not in?" in text


def test_vehicle_folder_in_wrong_units_warns_naming_the_field(tmp_path, caplog):
    folder = tmp_path / "box"
    shutil.copytree(DATA / "box_vehicle", folder)
    spec = yaml.safe_load((folder / "vehicle.yaml").read_text())
    spec["units"] = "mm"                                     # it is in inches
    (folder / "vehicle.yaml").write_text(yaml.safe_dump(spec))
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        load_vehicle(folder)
    messages = _warnings(caplog)
    frame = [m for m in messages if ": units: nodes.inp: " in m]
    assert len(frame) == 1 and "are the units in, not mm?" in frame[0]
    assert f"{48 * 25.4e-3:.3g} m in in" in frame[0]         # the box is 48 in long
    wheelbase = [m for m in messages if ": corners: " in m]
    assert len(wheelbase) == 1 and f"{36e-3:.3g} m" in wheelbase[0]   # 40 - 4 "mm"


def test_the_bundled_cars_are_plausible(caplog):
    with caplog.at_level(logging.WARNING, logger=LOGGER):
        load_vehicle(EXAMPLE)
        load_vehicle(ROOT / "examples" / "pushrod_arb")
        read_frame(EXAMPLE / "nodes.inp", EXAMPLE / "lines.inp", None, "in")
    assert _warnings(caplog) == []


def test_car_class_bounds():
    assert car_findings(1.6, 250.0) == []
    (heavy,) = car_findings(1.6, 2500.0)                     # beyond any car: a warning
    assert heavy.level == "warning"
    assert "weighs 2500 kg" in heavy.message and "120-450 kg" in heavy.message
    (light,) = car_findings(1.6, 100.0)                      # beyond an FSAE car: a note
    assert light.level == "note"
    (short,) = car_findings(0.06, None)
    assert short.level == "warning" and "is 0.06 m" in short.message


def test_a_small_frame_is_a_note_not_a_warning(caplog):
    """The thesis's box frame (48 in, 1.22 m): below an FSAE frame, not a unit mistake."""
    box = DATA / "box_vehicle"
    with caplog.at_level(logging.INFO, logger=LOGGER):
        read_frame(box / "nodes.inp", box / "lines.inp", None, "in")
    levels = [(r.levelno, r.getMessage()) for r in caplog.records if r.name == LOGGER]
    assert len(levels) == 1 and levels[0][0] == logging.INFO
    assert f"{48 * 0.0254:.3g} m long" in levels[0][1]


def test_check_draws_and_labels_every_station(tmp_path):
    vehicle = load_vehicle(EXAMPLE)
    planes = station_planes(vehicle)
    assert [p[0] for p in planes] == [s.name for s in vehicle.stations]
    for (name, pair, plane), x in zip(planes, vehicle.station_x()):
        assert np.allclose(plane[:, 0], x)                  # a plane transverse to x
        lo, hi = plane[:, 1].min(), plane[:, 1].max()
        assert lo <= pair[:, 1].min() and hi >= pair[:, 1].max()   # spans its pair
    result = run_cli(["check", str(EXAMPLE), "--out", str(tmp_path / "c")])
    line = re.search(r"fsae2012: ([\d.]+) x [\d.]+ x [\d.]+ m, ([\d.]+) kg of tubes",
                     " ".join(result.output.split()))
    assert line and float(line.group(1)) == pytest.approx(84 * 0.0254, rel=1e-2)
    assert (tmp_path / "c" / "picture.png").stat().st_size > 0
