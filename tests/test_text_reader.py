"""Every reader of a user's text file goes through the one shared reader
(io/yaml_doc.read_input, issue 27): a Latin-1 byte, a binary file and a missing file are
one-line InputErrors naming the file and the line; a UTF-8 BOM is accepted."""

import numpy as np
import pytest

from chassisfe.errors import InputError
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.coupon_file import load_coupons, read_record
from chassisfe.io.design_file import load_design
from chassisfe.io.loadcases_file import load_loadcases
from chassisfe.io.logger_csv import read_log
from chassisfe.io.material_card import load_material_card
from chassisfe.io.yaml_doc import read_input

# (reader, the file's name, how the reader is called on the file's path)
READERS = {
    "material card": ("card.yaml", load_material_card),
    "channel map": ("map.yaml", load_channel_map),
    "coupons.yaml": ("coupons.yaml", lambda p: load_coupons(p.parent)),
    "loadcases.yaml": ("loadcases.yaml", load_loadcases),
    "design.yaml": ("design.yaml", load_design),
    "logger CSV": ("log.csv", read_log),
    "specimen CSV": ("s1.csv", read_record),
}


def _error(tmp_path, name, reader, content: bytes) -> InputError:
    path = tmp_path / name
    path.write_bytes(content)
    with pytest.raises(InputError) as e:
        reader(path)
    assert "\n" not in str(e.value)
    assert str(path) in str(e.value)
    return e.value


@pytest.mark.parametrize("what", READERS)
def test_latin1_byte_names_its_line(tmp_path, what):
    name, reader = READERS[what]
    err = _error(tmp_path, name, reader, b"# measured at 20 \xb0C\n# caf\xe9\n")
    assert err.field == "encoding" and err.line == 1
    assert "0xb0" in str(err) and "column 18" in str(err)


@pytest.mark.parametrize("what", READERS)
def test_binary_file_refused(tmp_path, what):
    name, reader = READERS[what]
    err = _error(tmp_path, name, reader, b"PK\x03\x04\x00\x00binary")
    assert "binary" in str(err) and err.line == 1


def test_missing_file_names_what_was_expected(tmp_path):
    with pytest.raises(InputError, match="file not found, expected a hardpoint table"):
        read_input(tmp_path / "missing.csv", "hardpoint table")
    with pytest.raises(InputError, match="file not found, expected an Abaqus input deck"):
        read_input(tmp_path / "missing.inp", "Abaqus input deck")


def test_bom_is_accepted_in_a_specimen_record(tmp_path):
    rows = "\n".join(f"{f},{f / 1e7}" for f in (0.0, 1000.0, 2000.0))
    path = tmp_path / "s1.csv"
    path.write_bytes("\ufeffload_n,axial_strain\n".encode() + rows.encode())
    load, axial, transverse = read_record(path)
    assert np.allclose(load, [0, 1000, 2000]) and np.allclose(axial, [0, 1e-4, 2e-4])
    assert transverse is None


def test_new_with_a_missing_table_is_one_line(tmp_path):
    from cli_runner import run_cli
    result = run_cli(["new", str(tmp_path / "car"), "--nodes", "examples/fsae2012/nodes.inp",
                      "--lines", "examples/fsae2012/lines.inp", "--hardpoints",
                      str(tmp_path / "missing.csv")], code=2)
    assert "missing.csv" in result.output and "Traceback" not in result.output
    assert not (tmp_path / "car").exists()


def test_a_file_too_big_is_refused_before_it_is_read(tmp_path):
    """A 30 MB loadcases.yaml took 195 s and 1.9 GB to report a bad node on its line 6: past
    its limit (20 MB, ~6000 cases) it is one line at once, whatever it holds."""
    import time

    path = tmp_path / "loadcases.yaml"
    with open(path, "wb") as fh:          # sparse: 30 MB on paper, nothing on the disk
        fh.truncate(30_000_000)
    t0 = time.perf_counter()
    with pytest.raises(InputError, match="too big for a loadcases file: 30.0 MB, the limit "
                                         "is 20 MB"):
        load_loadcases(path)
    assert time.perf_counter() - t0 < 1.0
    with pytest.raises(InputError, match="the limit is 100 MB"):
        (tmp_path / "big.yaml").write_bytes(b"")
        with open(tmp_path / "big.yaml", "wb") as fh:
            fh.truncate(101_000_000)
        load_material_card(tmp_path / "big.yaml")
