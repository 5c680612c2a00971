"""``chassisfe report`` on a damaged folder (issue 27 item 5): a truncated summary.json, one
holding a list, a history.nc that is not a history, a CSV cut mid-row: one line naming the file,
exit code 2, no page written."""

import numpy as np
import pytest
import xarray as xr

from cli_runner import run_cli

CASES = {
    "truncated summary": ("summary.json", b'{"vehicle": "fsae', "not valid JSON"),
    "summary holds a list": ("summary.json", b"[]", "expected a JSON object"),
    "binary summary": ("summary.json", b"\x00\x01\x02", "binary"),
    "garbage history": ("history.nc", b"CDF\x01garbage", "history.nc"),
    "csv cut mid-row": ("ranking.csv", b"case,strain_energy_j\nbump,1.0\nturn", "cells"),
}


@pytest.mark.parametrize("what", CASES)
def test_damaged_file_is_one_line(tmp_path, what):
    name, data, message = CASES[what]
    (tmp_path / "summary.json").write_text("{}")
    (tmp_path / name).write_bytes(data)
    result = run_cli(["report", str(tmp_path)], code=2)
    assert message in result.output and name in result.output, result.output
    assert "Traceback" not in result.output
    assert not (tmp_path / "report.html").exists()


def test_a_dataset_without_time_is_not_a_history(tmp_path):
    xr.Dataset({"x": ("mode", np.arange(3.0))}).to_netcdf(tmp_path / "history.nc")
    result = run_cli(["report", str(tmp_path)], code=2)
    assert "no 'time' dimension" in result.output and "mode" in result.output
