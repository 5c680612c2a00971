"""Frames from Abaqus decks: the project's own CalculiX deck of the example frame read back."""

import numpy as np
import pytest

from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.errors import InputError
from chassisfe.io.abaqus_input import read_abaqus
from chassisfe.io.calculix_deck import write_deck
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.sections import BeamSection
from paths import EXAMPLE


@pytest.fixture(scope="module")
def round_trip(tmp_path_factory):
    frame = load_vehicle(EXAMPLE).frame
    deck = tmp_path_factory.mktemp("abq") / "frame.inp"
    write_deck(deck, frame, elements_per_member=1, modes=26)
    return frame, read_abaqus(deck, "m")


def test_round_trip_nodes_members_sections(round_trip):
    frame, read = round_trip
    back = read.frame
    assert np.array_equal(back.xyz, frame.xyz)                       # same nodes, same order
    assert len(back.members) == len(frame.members)
    for m, n in zip(frame.members, back.members):
        assert (frame.index(m.a), frame.index(m.b)) == (back.index(n.a), back.index(n.b))
        s, t = frame.sections[m.section], back.sections[n.section]
        assert (s.shape, s.dims) == (t.shape, t.dims)
    e = frame.materials[frame.default_material]
    f = back.materials[back.default_material]
    assert (e.E, e.nu, e.rho) == (f.E, f.nu, f.rho)
    assert len(read.skipped) == 1 and "*STEP" in read.skipped[0]     # named, not silent


def test_round_trip_free_free_frequencies(round_trip):
    frame, read = round_trip
    a, b = run_free_free(frame, 8), run_free_free(read.frame, 8)
    assert np.max(np.abs(b.frequencies_hz / a.frequencies_hz - 1)) < 1e-9


def _deck(tmp_path, body):
    path = tmp_path / "d.inp"
    path.write_text("*NODE\n1, 0, 0, 0\n2, 1000, 0, 0\n3, 500, 0, 0\n"
                    "*ELEMENT, TYPE=B32, ELSET=TUBE\n1, 1, 3, 2\n" + body)
    return path


MAT = "*MATERIAL, NAME=STEEL\n*ELASTIC\n205000, 0.29\n*DENSITY\n7.85e-9\n"


def test_mm_units_and_box(tmp_path):
    path = _deck(tmp_path, "*BEAM SECTION, ELSET=TUBE, MATERIAL=STEEL, SECTION=BOX\n"
                 "25, 40, 2, 2, 2, 2\n0, 0, 1\n" + MAT)
    frame = read_abaqus(path, "mm").frame
    assert frame.names == ("N1", "N2") and frame.members[0].name == "N1-N2"
    mat = frame.materials["STEEL"]
    assert mat.E == pytest.approx(205e9) and mat.rho == pytest.approx(7850.0)
    box = next(iter(frame.sections.values()))
    assert box.area == pytest.approx(BeamSection.box("b", 0.025, 0.040, 0.002).area)
    assert box.area == pytest.approx(25e-3 * 40e-3 - 21e-3 * 36e-3)


@pytest.mark.parametrize("body, line, keyword", [
    ("*BOUNDARY\n1, 1, 6\n", 7, "*BOUNDARY"),
    ("*BEAM SECTION, ELSET=TUBE, MATERIAL=STEEL, SECTION=I\n1, 2\n", 7, "*BEAM SECTION"),
    ("*SHELL SECTION, ELSET=TUBE\n1\n", 7, "*SHELL SECTION"),
])
def test_unsupported_keywords_are_named(tmp_path, body, line, keyword):
    with pytest.raises(InputError) as err:
        read_abaqus(_deck(tmp_path, body), "mm")
    assert str(err.value).startswith(f"{tmp_path / 'd.inp'}:{line}: {keyword}")
    assert "\n" not in str(err.value)


def test_unsupported_element_type(tmp_path):
    path = tmp_path / "d.inp"
    path.write_text("*NODE\n1, 0, 0, 0\n2, 1, 0, 0\n*ELEMENT, TYPE=T3D2\n1, 1, 2\n")
    with pytest.raises(InputError, match=r"d.inp:4: \*ELEMENT: element type T3D2"):
        read_abaqus(path, "m")
