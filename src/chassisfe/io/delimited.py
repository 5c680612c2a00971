"""Rows of a delimited text export as the tools write them: comma-separated, tab-separated, or
``;``-separated with decimal commas (a European Excel's or logger's CSV, ``0,125``), every
cell possibly quoted. Shared by the data-logger reader (``io/logger_csv.py``) and the coupon
records (``io/coupon_file.py``); the text comes from :func:`~chassisfe.io.yaml_doc.read_input`.

The separator is the one of tab, ``;`` and ``,`` that splits the most of the file's first
lines (outside quotes) into more than one cell; with ``;`` or a tab, a number whose only
separator is one comma (``-0,125``, ``1,5e-3``) has a decimal comma.
"""

from __future__ import annotations

import csv
import io
import math
import re
from dataclasses import dataclass

from ..errors import InputError

_DECIMAL_COMMA = re.compile(r"^[-+]?\d*,\d*(?:[eE][-+]?\d+)?$")


@dataclass(frozen=True)
class Table:
    """The rows (cells stripped), the separator found and whether numbers use a decimal
    comma (only with ``;`` or a tab)."""

    rows: list[list[str]]
    delimiter: str
    decimal_comma: bool

    def number(self, cell: str) -> float:
        """A cell as a float (an empty cell NaN); ValueError if it is not a number."""
        c = cell.strip()
        if not c:
            return math.nan
        if self.decimal_comma and _DECIMAL_COMMA.match(c):
            c = c.replace(",", ".")
        return float(c)

    def is_number(self, cell: str) -> bool:
        try:
            self.number(cell)
            return True
        except ValueError:
            return False

    def numeric_row(self, row: list[str]) -> bool:
        """A sample row: a number in the first cell, numbers or nothing in the others."""
        return bool(row) and bool(row[0].strip()) and all(
            not c.strip() or self.is_number(c) for c in row)


def _cells(line: str, delimiter: str) -> int:
    try:
        return len(next(csv.reader([line], delimiter=delimiter)))
    except (csv.Error, StopIteration):
        return 0


def sniff(lines: list[str]) -> str:
    """The separator of these lines (module docstring)."""
    sample = [ln for ln in lines[:60] if ln.strip() and not ln.lstrip().startswith("#")]
    best, score = ",", 0
    for d in ("\t", ";", ","):
        s = sum(1 for ln in sample if _cells(ln, d) > 1)
        if s > score:
            best, score = d, s
    return best


def read_table(text: str, file: str) -> Table:
    """The rows of ``text`` (module docstring)."""
    lines = text.splitlines()
    delimiter = sniff(lines)
    try:
        rows = [[c.strip() for c in r] for r in
                csv.reader(io.StringIO(text, newline=""), delimiter=delimiter)]
    except csv.Error as e:
        raise InputError(f"not a CSV file: {e}", file=file) from None
    decimal_comma = delimiter != "," and any(
        _DECIMAL_COMMA.match(c) and "," in c for r in rows[:400] for c in r)
    return Table(rows, delimiter, decimal_comma)
