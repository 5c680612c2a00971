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

Units are converted to SI (:data:`UNITS`); an unknown unit is an error naming the file, the
line and the channel. Empty cells are NaN.
"""

from __future__ import annotations

import csv
import io
import math
import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.testlog import Log, LoggedChannel
from .yaml_doc import read_input

G = 9.80665
#: unit (lower case, as the file spells it) -> (factor to SI, SI unit); "" is dimensionless
UNITS = {
    "": (1.0, "1"), "1": (1.0, "1"), "-": (1.0, "1"), "%": (0.01, "1"),
    "s": (1.0, "s"), "sec": (1.0, "s"), "ms": (1e-3, "s"), "min": (60.0, "s"),
    "m": (1.0, "m"), "mm": (1e-3, "m"), "cm": (1e-2, "m"), "km": (1e3, "m"),
    "in": (0.0254, "m"), "ft": (0.3048, "m"),
    "m/s": (1.0, "m/s"), "km/h": (1 / 3.6, "m/s"), "kph": (1 / 3.6, "m/s"),
    "mph": (0.44704, "m/s"), "ft/s": (0.3048, "m/s"), "mm/s": (1e-3, "m/s"),
    "m/s^2": (1.0, "m/s^2"), "m/s2": (1.0, "m/s^2"), "m/s/s": (1.0, "m/s^2"),
    "m/s²": (1.0, "m/s^2"), "g": (G, "m/s^2"),
    "rad": (1.0, "rad"), "deg": (math.pi / 180, "rad"), "°": (math.pi / 180, "rad"),
    "rad/s": (1.0, "rad/s"), "deg/s": (math.pi / 180, "rad/s"),
    "°/s": (math.pi / 180, "rad/s"), "rpm": (2 * math.pi / 60, "rad/s"),
    "n": (1.0, "N"), "kn": (1e3, "N"), "lbf": (4.4482216152605, "N"),
    "pa": (1.0, "Pa"), "kpa": (1e3, "Pa"), "bar": (1e5, "Pa"), "psi": (6894.757293168, "Pa"),
    "ue": (1e-6, "1"), "µε": (1e-6, "1"), "με": (1e-6, "1"), "microstrain": (1e-6, "1"),
    "strain": (1.0, "1"), "mv/v": (1e-3, "V/V"), "v": (1.0, "V"), "mv": (1e-3, "V"),
    "hz": (1.0, "Hz"),
}
TIME_NAMES = ("time", "t", "time_s", "elapsed time")
_CLOCK = re.compile(r"^\d{1,2}:\d{2}")
_BRACKET = re.compile(r"^(.*?)\s*[\[(]([^\])]*)[\])]\s*$")


def si(unit: str, file: str = "", line: int | None = None, field: str | None = None):
    """(factor, SI unit) of a unit spelled as a logger spells it."""
    key = unit.strip().lower().replace(" ", "")
    if key in UNITS:
        return UNITS[key]
    raise InputError(f"unknown unit {unit!r} (known: {', '.join(sorted(set(UNITS) - {''}))})",
                     file=file, line=line, field=field)


def _is_number(cell: str) -> bool:
    try:
        float(cell)
        return True
    except ValueError:
        return False


def _numeric_row(row: list[str]) -> bool:
    cells = [c.strip() for c in row]
    return bool(cells) and bool(cells[0]) and all(_is_number(c) or c == "" for c in cells)


def read_log(path: str | Path, units: dict[str, str] | None = None) -> Log:
    """The log of a MoTeC, AiM or plain CSV (the format from its first row); ``units``
    (channel -> unit) fill or override the file's."""
    path = Path(path)
    if not path.is_file():
        raise InputError("log file not found", file=str(path))
    try:
        rows = list(csv.reader(io.StringIO(read_input(path, "log file"), newline="")))
    except csv.Error as e:
        raise InputError(f"not a CSV file: {e}", file=str(path)) from None
    if not rows:
        raise InputError("empty log file", file=str(path))
    first = " ".join(rows[0]).lower()
    if "motec csv file" in first:
        return _read_exported(rows, str(path), "motec", units or {})
    if "aim csv file" in first:
        return _read_exported(rows, str(path), "aim", units or {})
    return _read_plain(rows, str(path), units or {})


def _read_exported(rows, file: str, fmt: str, override: dict) -> Log:
    meta, k = {}, 0
    while k < len(rows):
        cells = [c.strip() for c in rows[k]]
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
    names, name_line = [c.strip() for c in rows[k]], k + 1
    j, units_row = k + 1, None
    while j < len(rows) and not _numeric_row(rows[j]):
        cells = [c.strip() for c in rows[j]]
        if any(cells) and cells[0].lower() in ("s", "sec", "ms") and units_row is None:
            units_row = (cells, j + 1)
        j += 1
    if units_row is None and fmt == "aim" and not override:
        raise InputError("no units row (first cell s or sec) between the channel names and "
                         "the samples", file=file, line=name_line)
    units = units_row[0] if units_row else [""] * len(names)
    return _build(names, units, rows, j, file, fmt, meta, override,
                  units_row[1] if units_row else name_line)


def _read_plain(rows, file: str, override: dict) -> Log:
    names = [c.strip() for c in rows[0]]
    units = [""] * len(names)
    for i, n in enumerate(names):
        m = _BRACKET.match(n)
        if m:
            names[i], units[i] = m.group(1).strip(), m.group(2).strip()
    start, unit_line = 1, 1
    if len(rows) > 1 and not _numeric_row(rows[1]):
        units, start, unit_line = [c.strip() for c in rows[1]], 2, 2
    if not names or names[0].lower() not in TIME_NAMES and not any(
            n.lower() in TIME_NAMES for n in names):
        raise InputError(f"no time column (one of {', '.join(TIME_NAMES)}) in the header",
                         file=file, line=1)
    return _build(names, units, rows, start, file, "plain", {}, override, unit_line)


def _build(names, units, rows, start, file, fmt, meta, override, unit_line) -> Log:
    lower = [n.lower() for n in names]
    it = next(i for i, n in enumerate(lower) if n in TIME_NAMES)
    data, lines = [], []
    for j in range(start, len(rows)):
        cells = [c.strip() for c in rows[j]]
        if not any(cells):
            continue
        if len(cells) > len(names) and not any(cells[len(names):]):
            cells = cells[:len(names)]
        if len(cells) != len(names):
            raise InputError(f"{len(cells)} values, the names row has {len(names)}",
                             file=file, line=j + 1)
        try:
            data.append([float(c) if c else math.nan for c in cells])
        except ValueError:
            raise InputError(f"not a number in {','.join(cells)[:60]!r}", file=file,
                             line=j + 1) from None
        lines.append(j + 1)
    if len(data) < 2:
        raise InputError("needs at least two samples", file=file)
    arr = np.array(data)
    t_unit = override.get(names[it], units[it] if it < len(units) else "") or "s"
    f_t, si_t = si(t_unit, file, unit_line, names[it])
    if si_t != "s":
        raise InputError(f"time column in {t_unit!r}, not a time unit", file=file,
                         line=unit_line, field=names[it])
    t = arr[:, it] * f_t
    bad = np.flatnonzero(~(np.diff(t) > 0))
    if len(bad) or not np.all(np.isfinite(t)):
        line = lines[int(bad[0]) + 1] if len(bad) else None
        raise InputError("time must increase from sample to sample", file=file, line=line,
                         field=names[it])
    channels, seen = {}, {names[it]: 1}
    for i, n in enumerate(names):
        if i == it or not n:
            continue
        if n in seen:                     # MoTeC exports may repeat a name (Time in min)
            seen[n] += 1
            n = f"{n} ({seen[n]})"
        else:
            seen[n] = 1
        unit = override.get(n, units[i] if i < len(units) else "")
        factor, si_unit = si(unit, file, unit_line, n)
        channels[n] = LoggedChannel(n, unit, si_unit, arr[:, i] * factor)
    return Log(t, channels, fmt, meta, file)
