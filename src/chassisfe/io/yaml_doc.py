"""The one input-checking mechanism of chassisfe: every reader of io/ uses it.

Why home-made and not a schema library (pydantic, cerberus): an error must name the file, the
*line* and the field in one line (``file:line: field: message``, :class:`~chassisfe.errors.
InputError`). A schema library validates plain Python data, which has lost the lines; here
:class:`YamlDoc` keeps the line of every YAML field, and the line-oriented readers (the
Appendix B node and line files, the sections table) know their line numbers. The checks are
small functions of (document, value, path):

- :func:`read_input`: a file as UTF-8 text (a BOM tolerated), the one reader of every text
  file; a missing file, a folder in its place, a binary file or a non-UTF-8 byte (with its
  line and column) is a one-line error;
- :func:`mapping`: a mapping whose keys are all known, with the required ones present;
- :func:`number`: a finite number (bounds ``minimum``/``maximum``), :func:`count`: an integer
  in a range, :func:`coordinate`: a point ``[x, y, z]`` within :data:`COORDINATE_LIMIT_M`
  after unit conversion, :func:`pair`, :func:`text`, :func:`sequence`;
- :func:`check_number`: the same number rule for values that have no YamlDoc (CSV cells, the
  rows of the Appendix B files), with file, line and field given directly.

YAML 1.1 (PyYAML) reads ``1.0e9`` and ``1e9`` as strings; the loader here resolves them as
floats (YAML 1.2 core schema). Duplicate keys are errors (PyYAML would silently keep the last
one); ``<<:`` merges work.
"""

from __future__ import annotations

import csv
import math
import re
from pathlib import Path

import yaml

from ..errors import InputError
from ..units import LENGTH

_MERGE = "tag:yaml.org,2002:merge"
COORDINATE_LIMIT_M = 1e3
"""Largest |x|, |y|, |z| of any point (m, after unit conversion): a vehicle is a few metres,
so anything beyond a kilometre is a typo or a unit mix-up (``1e300`` is refused here)."""


class _Loader(yaml.SafeLoader):
    """SafeLoader that reads ``1e9``, ``1.0e9`` and ``-2E-3`` as floats (YAML 1.2)."""


_Loader.add_implicit_resolver(
    "tag:yaml.org,2002:float",
    re.compile(r"^[-+]?(?:[0-9][0-9_]*(?:\.[0-9_]*)?|\.[0-9_]+)[eE][-+]?[0-9]+$"),
    list("-+0123456789."))


#: MB: the largest input file read (a chassis's deck, tables and YAML are kB to a few MB); a
#: reader whose files grow with the work (load cases, logs) sets its own
MAX_INPUT_MB = 100.0


def _a(what: str) -> str:
    """``what`` with its article: an Abaqus input deck, a YAML file."""
    return ("an " if what[:1].lower() in "aeiou" else "a ") + what


def read_input(path: str | Path, what: str = "file", max_mb: float = MAX_INPUT_MB) -> str:
    """The text of an input file, read as UTF-8 (a leading BOM is dropped): the one reader of
    every text file a user gives (YAML, CSV, decks, node and line files). A missing file, a
    folder in its place, a binary file (a NUL byte) and an undecodable byte are one-line
    errors naming the file, the line and the column."""
    path = Path(path)
    if path.is_dir():
        raise InputError(f"is a folder, expected {_a(what)}", file=str(path))
    try:
        size = path.stat().st_size
    except FileNotFoundError:
        raise InputError(f"file not found, expected {_a(what)}", file=str(path)) from None
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", file=str(path)) from None
    if size > max_mb * 1e6:         # refused before it is read: no minutes, no gigabytes
        raise InputError(f"too big for {_a(what)}: {size / 1e6:.1f} MB, the limit is "
                         f"{max_mb:g} MB", file=str(path))
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise InputError(f"file not found, expected {_a(what)}", file=str(path)) from None
    except OSError as e:
        raise InputError(f"cannot read: {e.strerror or e}", file=str(path)) from None
    nul = data.find(b"\0")
    if nul >= 0:
        line, column = _line_column(data, nul)
        raise InputError(f"a binary file, not text: byte 0x00 at line {line}, column "
                         f"{column} (expected {_a(what)})", file=str(path), line=line,
                         field="encoding")
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as e:
        line, column = _line_column(data, e.start)
        raise InputError(f"not UTF-8 text: byte 0x{data[e.start]:02x} at line {line}, column "
                         f"{column} (save it as UTF-8)", file=str(path), line=line,
                         field="encoding") from None


def csv_rows(text: str, file: str) -> list[tuple[int, list[str]]]:
    """The rows of a CSV table read by :func:`read_input`: ``#`` starts a comment, blank lines
    are skipped, cells stripped; (line number, cells) each. A row CSV cannot parse is the
    one-line InputError naming the file's line."""
    rows = []
    for number_, line in enumerate(text.splitlines(), start=1):
        body = line.split("#")[0]
        if not body.strip():
            continue
        try:
            cells = next(csv.reader([body]))
        except csv.Error as e:
            raise InputError(f"not a CSV row: {e}", file=file, line=number_, field="row") from None
        rows.append((number_, [c.strip() for c in cells]))
    return rows


def _line_column(data: bytes, offset: int) -> tuple[int, int]:
    """1-based line and column (in characters, the line's valid UTF-8 before it) of a byte."""
    start = data.rfind(b"\n", 0, offset) + 1
    before = data[start:offset].decode("utf-8", "replace")
    if data.startswith(b"\xef\xbb\xbf") and start == 0:
        before = before[1:]
    return data.count(b"\n", 0, offset) + 1, len(before) + 1


def check_number(text_or_value, file: str | None, line: int | None, field: str,
                 minimum: float | None = None, maximum: float | None = None,
                 strict: bool = False) -> float:
    """A finite number from a cell of a line-oriented file (a string) or a value."""
    value = text_or_value
    if isinstance(value, str):
        try:
            value = float(value.strip())
        except ValueError:
            raise InputError(f"not a number: {text_or_value!r}", file=file, line=line,
                             field=field) from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise InputError(f"not a number: {text_or_value!r}", file=file, line=line, field=field)
    if not math.isfinite(value):
        raise InputError(f"must be a finite number, got {text_or_value!r}", file=file,
                         line=line, field=field)
    problem = _out_of_range(value, minimum, maximum, strict)
    if problem:
        raise InputError(problem, file=file, line=line, field=field)
    return float(value)


class YamlDoc:
    """A YAML document as plain Python plus the line of every field; duplicate keys are errors
    (PyYAML would silently keep the last one)."""

    def __init__(self, text: str, file: str):
        self.file = file
        self.lines: dict[tuple, int] = {}
        self._constructor = _Loader("")
        try:
            root = yaml.compose(text, Loader=_Loader)
            self.data = self._build(root, ()) if root is not None else {}
            self.lines.setdefault((), 1)
        except yaml.YAMLError as e:
            mark = getattr(e, "problem_mark", None) or getattr(e, "context_mark", None)
            problem = getattr(e, "problem", None) or str(e).splitlines()[0]
            raise InputError(f"not valid YAML: {problem}", file=file,
                             line=mark.line + 1 if mark else None) from None
        except RecursionError:
            raise InputError("not valid YAML: nested too deeply", file=file) from None

    @classmethod
    def load(cls, path: str | Path) -> "YamlDoc":
        """Read a YAML file with :func:`read_input`."""
        return cls(read_input(path, "YAML file"), str(path))

    def _build(self, node, path: tuple):
        self.lines.setdefault(path, node.start_mark.line + 1)
        if isinstance(node, yaml.MappingNode):
            out: dict = {}
            seen: dict = {}
            for k, v in node.value:
                if k.tag == _MERGE:  # "<<: *anchor": explicit keys win, no duplicate error
                    for src in (v.value if isinstance(v, yaml.SequenceNode) else [v]):
                        merged = self._build(src, path)
                        if not isinstance(merged, dict):
                            raise self.error(path, "<<: must merge a mapping",
                                             line=src.start_mark.line + 1)
                        for mk, mv in merged.items():
                            out.setdefault(mk, mv)
                    continue
                if not isinstance(k, yaml.ScalarNode):
                    raise self.error(path, "a key must be a plain name, not a list or mapping",
                                     line=k.start_mark.line + 1)
                key = str(self._constructor.construct_object(k))
                line = k.start_mark.line + 1
                if key in seen:
                    raise self.error(path + (key,), f"{key} given twice (lines {seen[key]} and "
                                     f"{line})", line=line)
                seen[key] = line
                self.lines[path + (key,)] = line
                out[key] = self._build(v, path + (key,))
            return out
        if isinstance(node, yaml.SequenceNode):
            return [self._build(v, path + (i,)) for i, v in enumerate(node.value)]
        try:
            return self._constructor.construct_object(node)
        except (ValueError, TypeError, OverflowError) as e:   # e.g. a bad !!timestamp
            raise self.error(path, f"cannot read the value: {e}") from None

    def line(self, path: tuple) -> int | None:
        while path not in self.lines and path:
            path = path[:-1]
        return self.lines.get(path)

    def error(self, path: tuple, message: str, line: int | None = None) -> InputError:
        """The one-line error at ``path``; list items read ``stations[1].left``."""
        field = "".join(f"[{p}]" if isinstance(p, int) else f".{p}" for p in path)
        field = field[1:] if field.startswith(".") else field
        return InputError(message, file=self.file, line=line or self.line(path),
                          field=field or None)

    def path_of(self, field: str | None) -> tuple:
        return tuple(field.split(".")) if field else ()


def mapping(doc: YamlDoc, value, path: tuple, allowed: tuple[str, ...] | None = None,
            required: tuple[str, ...] = ()) -> dict:
    if not isinstance(value, dict):
        raise doc.error(path, f"must be a mapping of fields, got {_shown(value)}")
    for key in value:
        if allowed is not None and key not in allowed:
            raise doc.error(path + (key,), f"unknown field {key} (expected: {', '.join(allowed)})")
    for key in required:
        if key not in value:
            raise doc.error(path, f"missing field {key}")
    return value


def number(doc: YamlDoc, value, path: tuple, minimum: float | None = 0.0, strict=False,
           maximum: float | None = None) -> float:
    """A finite number (not a string, not a boolean) in [minimum, maximum]; ``strict``:
    > minimum."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise doc.error(path, f"not a number: {_shown(value)} (must be a finite number)")
    if not math.isfinite(value):
        raise doc.error(path, f"must be a finite number, got {_shown(value)}")
    problem = _out_of_range(value, minimum, maximum, strict)
    if problem:
        raise doc.error(path, problem)
    return float(value)


def _out_of_range(value: float, minimum, maximum, strict: bool) -> str | None:
    if minimum is not None and (value <= minimum if strict else value < minimum):
        if minimum == 0:
            return f"must be {'positive' if strict else 'zero or positive'}, got {value:g}"
        return f"must be {'>' if strict else '>='} {minimum:g}, got {value:g}"
    if maximum is not None and value > maximum:
        return f"must be <= {maximum:g}, got {value:g}"
    return None


def count(doc: YamlDoc, value, path: tuple, minimum: int = 1, maximum: int = 1000) -> int:
    """An integer in [minimum, maximum]."""
    if isinstance(value, bool) or not isinstance(value, int):
        raise doc.error(path, f"must be a whole number, got {_shown(value)}")
    if not minimum <= value <= maximum:
        raise doc.error(path, f"must lie in {minimum}..{maximum}, got {value}")
    return value


def text(doc: YamlDoc, value, path: tuple, empty: bool = False) -> str:
    """A string (names and descriptions: not a number or a list)."""
    if not isinstance(value, str) or (not empty and not value.strip()):
        raise doc.error(path, f"must be {'a' if empty else 'a non-empty'} text, "
                        f"got {_shown(value)}")
    return value


def sequence(doc: YamlDoc, value, path: tuple, length: int | None = None) -> list:
    """A list (of ``length`` items if given)."""
    if not isinstance(value, list) or (length is not None and len(value) != length):
        what = f"a list of {length}" if length is not None else "a list"
        raise doc.error(path, f"must be {what}, got {_shown(value)}")
    return value


def coordinate(doc: YamlDoc, value, path: tuple, factor: float) -> tuple[float, float, float]:
    """A point ``[x, y, z]`` in the file's units, returned in m, within the coordinate limit."""
    sequence(doc, value, path, 3)
    limit = COORDINATE_LIMIT_M / factor
    x, y, z = (number(doc, v, path + (i,), -limit, maximum=limit) * factor
               for i, v in enumerate(value))
    return x, y, z


def units(doc: YamlDoc, value, path: tuple = ("units",)) -> float:
    """Metres per unit of a ``units:`` field (in, mm or m); required where it is asked for."""

    if not isinstance(value, str) or value.strip().lower() not in LENGTH:
        raise doc.error(path, f"must be one of {', '.join(LENGTH)}, got {_shown(value)}")
    return LENGTH[value.strip().lower()]


def pair(doc: YamlDoc, value, path: tuple) -> tuple[float, float]:
    if not isinstance(value, list) or len(value) != 2:
        raise doc.error(path, f"must be a pair [lo, hi], got {_shown(value)}")
    lo, hi = (number(doc, v, path + (i,), None) for i, v in enumerate(value))
    if not lo < hi:
        raise doc.error(path, f"needs lo < hi, got [{lo:g}, {hi:g}]")
    return lo, hi


def _shown(value, limit: int = 60) -> str:
    """A value as the error shows it: repr, shortened to one short piece of a line."""
    shown = repr(value).replace("\n", " ")
    return shown if len(shown) <= limit else shown[:limit - 3] + "..."
