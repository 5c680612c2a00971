"""What ``chassisfe report`` reads of an output folder, checked before the page is built: a
damaged or foreign file is a one-line InputError naming it (a truncated summary.json, one
holding a list, a history.nc that is not a chassisfe history), never a traceback from deep in
a writer (issue 27 item 5)."""

from __future__ import annotations

import csv
import io
import json
from pathlib import Path

from ..errors import InputError
from ..io.yaml_doc import read_input

#: NetCDF files the page reads (relative glob) -> the dimension each must have
DATASETS = {"history.nc": "time", "modal.nc": None, "*/twist.nc": None, "twist.nc": None,
            "*/modal.nc": None}
JSON_FILES = ("summary.json", "geometry.json", "overlays.json")


def check_json(path: Path) -> None:
    """A JSON object, or a one-line error with the line and column of the fault."""
    text = read_input(path, "JSON file")
    try:
        data = json.loads(text)
    except json.JSONDecodeError as e:
        raise InputError(f"not valid JSON ({e.msg} at line {e.lineno}, column {e.colno}): "
                         f"damaged or cut short", file=str(path), line=e.lineno) from None
    if not isinstance(data, dict):
        raise InputError(f"expected a JSON object, found a {type(data).__name__}",
                         file=str(path))


def check_dataset(path: Path, dimension: str | None) -> None:
    """A NetCDF file xarray opens, with ``dimension`` if given."""
    import xarray as xr

    try:
        with xr.open_dataset(path) as ds:
            dims = set(ds.sizes)
    except Exception as e:      # netCDF4/h5py raise many kinds on a damaged file
        raise InputError(f"not a readable NetCDF file ({type(e).__name__}: "
                         f"{str(e).splitlines()[0] if str(e) else 'damaged'})",
                         file=str(path)) from None
    if dimension is not None and dimension not in dims:
        raise InputError(f"not a chassisfe history: no {dimension!r} dimension "
                         f"(has {', '.join(sorted(map(str, dims))) or 'none'})", file=str(path))


def check_csv(path: Path) -> None:
    """A CSV file whose rows all have the header's number of cells."""
    text = read_input(path, "CSV file")
    try:
        rows = list(csv.reader(io.StringIO(text)))
    except csv.Error as e:
        raise InputError(f"not a CSV file: {e}", file=str(path)) from None
    if not rows:
        raise InputError("empty CSV file", file=str(path))
    for k, row in enumerate(rows[1:], start=2):
        if row and len(row) != len(rows[0]):
            raise InputError(f"{len(row)} cells, the header has {len(rows[0])}: damaged",
                             file=str(path), line=k)


def check_folder(folder: Path) -> None:
    """Every file of ``folder`` the report reads, checked (module docstring)."""
    for name in JSON_FILES:
        if (folder / name).exists():
            check_json(folder / name)
    for pattern, dimension in DATASETS.items():
        for path in sorted(folder.glob(pattern)):
            check_dataset(path, dimension)
    for path in sorted(folder.glob("*.csv")):
        check_csv(path)
