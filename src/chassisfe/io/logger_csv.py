"""Data-logger exports (docs/testdata.md): MoTeC i2's CSV export, AiM Race Studio's CSV and a
plain CSV with a time column, into a :class:`~chassisfe.model.testlog.Log` in SI units.

The layouts, as documented publicly and as the exports seen in public code look:

- **MoTeC i2** ("File > Export > CSV"): quoted metadata rows ``"Format","MoTeC CSV File",,,
  "Workbook",...``, ``"Venue"``, ``"Vehicle"``, ``"Driver"``, ``"Device"``, ``"Comment"``,
  ``"Log Date"``, ``"Log Time"``, ``"Sample Rate","100","Hz"``, ``"Duration"``, ``"Range"``,
  ``"Beacon Markers"``, ``"Segment Times"`` (a row may hold a second key/value pair after two
  empty cells), blank lines, then the channel names row (``"Time",...``), the units row, blank
  lines and the samples, every cell quoted.
- **AiM** (Race Studio 2/3 "CSV export"): ``"Format","AiM CSV File"`` (also spelled
  ``AIM``), metadata rows (``Venue``, ``Vehicle``, ``User``, ``Data Source``, ``Comment``,
  ``Date``, ``Time``, ``Sample Rate``, ``Duration``, ``Segment``, ``Beacon Markers``,
  ``Segment Times``), a blank line, the channel names row, and before the samples the units
  row; some exports add a second names row and a row of channel numbers. Not sure of every
  Race Studio version: this reader takes as units the row between the names and the samples
  whose first cell is a time unit (s, sec, ms), skips the other non-numeric rows there, and
  refuses a file where it finds none. A time column left empty (some exports) is not
  supported.
- **plain**: one header row with a time column (``time``, ``Time``, ``t``), units either in a
  second row or in the names (``speed [km/h]``, ``speed (km/h)``), or given in the channel map.

Any of the three may be comma-, tab- or ``;``-separated, the last two with decimal commas
(``io/delimited.py``).

Units are read by pint (``chassisfe.units.parse_unit``: every unit a logger writes, ``C``,
``degC``, ``#``, ``lambda``, ``Nm``, ``us``, ``G``...). Given the channel map's quantities
(``read_log(..., quantities=)``), only the mapped channels are converted, each to its
quantity's SI unit; a mapped channel whose unit is not of its quantity's kind (or no unit at
all) is the one error, naming the file, the units row's line and the channel; the other
channels are left out and listed in ``Log.ignored``. Without quantities every channel whose
unit pint knows is converted to SI (the others listed in ``Log.ignored``). Empty cells are NaN.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.testlog import Log, LoggedChannel
from ..units import STANDARD_GRAVITY, UnitError, is_voltage_ratio, parse_unit, to_si, to_unit
from .delimited import Table, read_table
from .yaml_doc import read_input

G = STANDARD_GRAVITY
LOG_MAX_MB = 1000.0        # MB: a long logger export (1 kHz, 100 channels, 20 min: ~1 GB)
TIME_NAMES = ("time", "t", "time_s", "elapsed time", "zeit", "temps", "tiempo")
_CLOCK = re.compile(r"^\d{1,2}:\d{2}")
_BRACKET = re.compile(r"^(.*?)\s*[\[(]([^\])]*)[\])]\s*$")
#: quantity (model/testlog.QUANTITIES) -> the units its channel may be in: (pint target, the
#: SI unit's name) in order of preference
QUANTITY_UNITS = {
    "spring_dl": (("m", "m"),), "rack_travel": (("m", "m"),),
    "wheel_speed": (("m/s", "m/s"), ("radian/s", "rad/s")),
    "speed": (("m/s", "m/s"),), "acceleration": (("m/s**2", "m/s^2"),),
    "angular_rate": (("radian/s", "rad/s"),), "strain": (("dimensionless", "1"),),
    "twist_load": (("N", "N"),),
}
KIND = {"spring_dl": "length", "rack_travel": "length", "wheel_speed": "speed or rotation rate",
        "speed": "speed", "acceleration": "acceleration", "angular_rate": "angular rate",
        "strain": "strain (or mV/V)", "twist_load": "force"}


def si(unit: str, file: str = "", line: int | None = None, field: str | None = None):
    """(factor, SI unit) of a multiplicative unit as a logger spells it (not a temperature)."""
    try:
        values, name = to_si([0.0, 1.0], unit)
    except UnitError as exc:
        raise InputError(str(exc), file=file, line=line, field=field) from None
    return float(values[1] - values[0]), name


def convert(values, unit: str, quantity: str, file: str = "", line: int | None = None,
            field: str | None = None):
    """(values in SI, SI unit) of a channel of ``quantity`` logged in ``unit``: a length to m,
    a wheel speed to m/s or rad/s, a strain to 1 (mV/V kept as V/V)...; a unit of another
    kind is an InputError naming file, line and channel."""
    if quantity == "strain" and is_voltage_ratio(unit):
        return to_unit(values, unit, "dimensionless"), "V/V"
    options = QUANTITY_UNITS[quantity]
    try:
        parse_unit(unit)
    except UnitError as exc:
        raise InputError(f"{exc} (a {quantity} channel needs a unit of {KIND[quantity]})",
                         file=file, line=line, field=field) from None
    for target, name in options:
        try:
            return to_unit(values, unit, target), name
        except UnitError:
            continue
    hint = " (give it as units: in the channel map)" if not unit.strip() else ""
    raise InputError(f"unit {unit or '(none)'!r} is not a unit of {KIND[quantity]}, which a "
                     f"{quantity} channel needs{hint}", file=file, line=line, field=field)


def read_log(path: str | Path, units: dict[str, str] | None = None,
             quantities: dict[str, str] | None = None) -> Log:
    """The log of a MoTeC, AiM or plain CSV (the format from its first row); ``units``
    (channel -> unit) fill or override the file's; ``quantities`` (channel -> quantity, the
    channel map's): convert those channels only (module docstring)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("log file not found", file=str(path))
    table = read_table(read_input(path, "log file", max_mb=LOG_MAX_MB), str(path))
    rows = table.rows
    if not rows:
        raise InputError("empty log file", file=str(path))
    first = " ".join(rows[0]).lower()
    if "motec csv file" in first:
        fmt = "motec"
    elif "aim csv file" in first:
        fmt = "aim"
    else:
        fmt = "plain"
    reader = _read_plain if fmt == "plain" else _read_exported
    names, unit_cells, start, meta, unit_line = reader(table, str(path), fmt, units or {})
    return _build(table, names, unit_cells, start, str(path), fmt, meta, units or {},
                  unit_line, quantities)


def _is_time_unit(cell: str) -> bool:
    try:
        return bool(cell) and parse_unit(cell).dimensionality == parse_unit("s").dimensionality
    except UnitError:
        return False


def _read_exported(table: Table, file: str, fmt: str, override: dict):
    rows = table.rows
    meta, k = {}, 0
    while k < len(rows):
        cells = rows[k]
        if not any(cells):
            k += 1
            continue
        if cells[0].lower() in TIME_NAMES and not (len(cells) > 1 and _CLOCK.match(cells[1])):
            break                                    # the channel names row (AiM's metadata
                                                     # has a "Time","10:15 AM" row)
        # key/value pairs: "Key","Value"[,"unit"],, "Key2","Value2"[,"unit"]
        j = 0
        while j < len(cells):
            if cells[j] and j + 1 < len(cells):
                meta[cells[j]] = cells[j + 1]
                j += 2
                while j < len(cells) and cells[j] and j + 1 < len(cells) and not cells[j + 1]:
                    j += 1                           # a unit cell after the value
            else:
                j += 1
        k += 1
    if k == len(rows):
        raise InputError(f"no channel names row (a row starting with \"Time\") in this {fmt} "
                         "export", file=file)
    names, name_line = list(rows[k]), k + 1
    j, units_row = k + 1, None
    while j < len(rows) and not table.numeric_row(rows[j]):
        cells = rows[j]
        if any(cells) and _is_time_unit(cells[0]) and units_row is None:
            units_row = (cells, j + 1)
        j += 1
    if units_row is None and fmt == "aim" and not override:
        raise InputError("no units row (first cell s or sec) between the channel names and "
                         "the samples", file=file, line=name_line)
    unit_cells = units_row[0] if units_row else [""] * len(names)
    return names, unit_cells, j, meta, units_row[1] if units_row else name_line


def _read_plain(table: Table, file: str, fmt: str, override: dict):
    rows = table.rows
    k = 0
    while k < len(rows) and (not any(rows[k]) or rows[k][0].startswith("#")):
        k += 1                                       # blank and # comment lines first
    if k == len(rows):
        raise InputError("no header row", file=file)
    names = list(rows[k])
    units = [""] * len(names)
    for i, n in enumerate(names):
        m = _BRACKET.match(n)
        if m:
            names[i], units[i] = m.group(1).strip(), m.group(2).strip()
    start, unit_line = k + 1, k + 1
    if len(rows) > k + 1 and not table.numeric_row(rows[k + 1]):
        units, start, unit_line = list(rows[k + 1]), k + 2, k + 2
    if not names or names[0].lower() not in TIME_NAMES and not any(
            n.lower() in TIME_NAMES for n in names):
        sep = {"\t": "tab", ";": "';'", ",": "','"}[table.delimiter]
        raise InputError(f"no time column (one of {', '.join(TIME_NAMES)}) in the header "
                         f"(read as {sep}-separated: {', '.join(names[:6])})", file=file,
                         line=k + 1)
    return names, units, start, {}, unit_line


def _build(table: Table, names, units, start, file, fmt, meta, override, unit_line,
           quantities) -> Log:
    rows = table.rows
    lower = [n.lower() for n in names]
    it = next(i for i, n in enumerate(lower) if n in TIME_NAMES)
    data, lines = [], []
    for j in range(start, len(rows)):
        cells = rows[j]
        if not any(cells):
            continue
        if len(cells) > len(names) and not any(cells[len(names):]):
            cells = cells[:len(names)]
        if len(cells) != len(names):
            raise InputError(f"{len(cells)} values, the names row has {len(names)}",
                             file=file, line=j + 1)
        try:
            data.append([table.number(c) for c in cells])
        except ValueError:
            raise InputError(f"not a number in {table.delimiter.join(cells)[:60]!r}",
                             file=file, line=j + 1) from None
        lines.append(j + 1)
    if len(data) < 2:
        raise InputError("needs at least two samples", file=file)
    arr = np.array(data)
    t_unit = override.get(names[it], units[it] if it < len(units) else "") or "s"
    try:
        t = to_unit(arr[:, it], t_unit, "s", "time")
    except UnitError as exc:
        raise InputError(f"time column: {exc}", file=file, line=unit_line,
                         field=names[it]) from None
    bad = np.flatnonzero(~(np.diff(t) > 0))
    if len(bad) or not np.all(np.isfinite(t)):
        line = lines[int(bad[0]) + 1] if len(bad) else None
        raise InputError("time must increase from sample to sample", file=file, line=line,
                         field=names[it])
    channels, ignored, seen = {}, {}, {names[it]: 1}
    for i, n in enumerate(names):
        if i == it or not n:
            continue
        if n in seen:                     # MoTeC exports may repeat a name (Time in min)
            seen[n] += 1
            n = f"{n} ({seen[n]})"
        else:
            seen[n] = 1
        unit = override.get(n, units[i] if i < len(units) else "")
        if quantities is not None:
            if n not in quantities:
                ignored[n] = unit
                continue
            values, si_unit = convert(arr[:, i], unit, quantities[n], file, unit_line, n)
        else:
            try:
                values, si_unit = to_si(arr[:, i], unit)
            except UnitError:
                ignored[n] = unit
                continue
        channels[n] = LoggedChannel(n, unit, si_unit, values)
    return Log(t, channels, fmt, meta, file, ignored)
