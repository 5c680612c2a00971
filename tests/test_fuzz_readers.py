"""Fuzz the readers of the newer input files (issue 27 item 1): material cards, channel maps,
coupon folders and records, loadcases.yaml, design.yaml, logger CSVs and hardpoint tables.
Whatever the bytes (random, a good file cut short anywhere, a good file in another encoding),
a reader returns or raises a one-line InputError naming the file: never another exception."""

from __future__ import annotations

import shutil
import tempfile
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from chassisfe.errors import InputError
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.coupon_file import load_coupons, read_record
from chassisfe.io.design_file import load_design
from chassisfe.io.hardpoint_table import read_hardpoint_table
from chassisfe.io.loadcases_file import load_loadcases, loadcases_text
from chassisfe.io.logger_csv import read_log
from chassisfe.io.material_card import load_material_card
from chassisfe.model.loadcases import LoadCase
from paths import EXAMPLE

ROOT = Path(__file__).parents[1]
CARD = """name: T700/epoxy
E1_gpa: 135
E2_gpa: 9
E3_gpa: 9
G12_gpa: 5
G13_gpa: 5
G23_gpa: 3.2
nu12: 0.3
nu13: 0.3
nu23: 0.4
rho_kg_m3: 1600
source: "coupon tests (\u00b0C-conditioned)"
"""


def _loadcases() -> str:
    return loadcases_text([LoadCase("bump", {"FB1": (0.0, 0.0, -100.0, 0.0, 0.0, 0.0)},
                                    (0.0, 0.0, -9.80665))])


# reader name -> (file name, good text, how the reader is called on the file's path)
READERS = {
    "material card": ("card.yaml", lambda: CARD, load_material_card),
    "channel map": ("map.yaml",
                    lambda: (EXAMPLE / "logs" / "twist_rig_channels.yaml").read_text("utf-8"),
                    load_channel_map),
    "coupons.yaml": ("coupons.yaml",
                     lambda: (ROOT / "tests/data/coupons_lab/coupons.yaml").read_text("utf-8"),
                     lambda p: load_coupons(p.parent)),
    "specimen record": ("s1.csv",
                        lambda: (ROOT / "tests/data/coupons_lab/t90-1_lab.csv").read_text(
                            "utf-8"), read_record),
    "loadcases.yaml": ("loadcases.yaml", _loadcases, load_loadcases),
    "design.yaml": ("design.yaml", lambda: (EXAMPLE / "design.yaml").read_text("utf-8"),
                    load_design),
    "logger CSV": ("log.csv", lambda: (ROOT / "tests/data/logs/motec_i2.csv").read_text(
        "utf-8"), read_log),
    "hardpoint table": ("hardpoints.csv",
                        lambda: (ROOT / "examples/pushrod_arb/hardpoints.csv").read_text(
                            "utf-8"), read_hardpoint_table),
}
FUZZ = settings(max_examples=25, deadline=None,
                suppress_health_check=[HealthCheck.function_scoped_fixture])


def _check(name, reader, data: bytes) -> None:
    folder = Path(tempfile.mkdtemp())
    try:
        path = folder / name
        path.write_bytes(data)
        try:
            reader(path)
        except InputError as e:
            assert "\n" not in str(e), str(e)
            assert str(folder) in str(e) or e.file is None or name in str(e), str(e)
    finally:
        shutil.rmtree(folder)


@pytest.mark.parametrize("what", READERS)
@FUZZ
@given(data=st.binary(max_size=400))
def test_random_bytes(what, data):
    name, _, reader = READERS[what]
    _check(name, reader, data)


@pytest.mark.parametrize("what", READERS)
@FUZZ
@given(cut=st.floats(0.0, 1.0))
def test_good_file_cut_short(what, cut):
    name, good, reader = READERS[what]
    data = good().encode("utf-8")
    _check(name, reader, data[:int(cut * len(data))])


@pytest.mark.parametrize("what", READERS)
@pytest.mark.parametrize("encoding", ["latin-1", "utf-16", "cp1252"])
def test_good_file_in_another_encoding(what, encoding):
    name, good, reader = READERS[what]
    text = good() + "# 20 \u00b0C\n"
    _check(name, reader, text.encode(encoding, "replace"))
