"""The layout a hardpoint table states per axle (docs/hardpoints.md, "Layouts in the table"):
key,value rows before the header, ``front.rod_on,lower_wishbone``, ``rear.rocker_axis,-1,0,0``
(CSV) or ``axles: {front: {rod_on: lower_wishbone}}`` (YAML).

The statements are checked where they are read (one-line errors naming the table's line) and
fill suspension.yaml's axle blocks where it leaves them out (:func:`fill`); a value given in
both that differs is an error naming both, so the table and suspension.yaml never disagree
without a word. ``chassisfe new`` infers what the table leaves out (io/starter_layout.py).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

import numpy as np

from ..errors import InputError
from ..model.layouts import ROD_BODIES, SPRING_BODIES
from .yaml_doc import check_number

AXLE_NAMES = {"FRONT": "front", "F": "front", "REAR": "rear", "R": "rear"}
WORDS = {"rod": ("push", "pull"), "rod_on": ROD_BODIES, "spring_on": SPRING_BODIES,
         "arb_links_to": SPRING_BODIES, "heave_on": SPRING_BODIES}
VECTORS = ("rocker_axis", "arb_pivot_axis")
NUMBERS = {"tyre_radius_mm": (1.0, 2000.0)}
SETTINGS = tuple(WORDS) + VECTORS + tuple(NUMBERS)
# setting -> (the suspension.yaml axle block, its key)
TARGET = {"rod": ("layout", "rod"), "rod_on": ("layout", "rod_on"),
          "spring_on": ("layout", "spring_on"), "rocker_axis": ("layout", "rocker_axis"),
          "arb_links_to": ("anti_roll_bar", "links_to"),
          "arb_pivot_axis": ("anti_roll_bar", "pivot_axis"), "heave_on": ("heave_spring", "on"),
          "tyre_radius_mm": ("tyre", "radius_mm")}


@dataclass(frozen=True)
class Stated:
    """One statement of the table: its value (a word, a list of three floats or a float), the
    line and the key as written."""

    value: object
    line: int | None
    key: str


def setting_key(key: str) -> tuple[str, str] | None:
    """(axle, setting) of a ``front.rod_on``-style key, None if it is not one."""
    where, sep, what = key.strip().replace(" ", "_").partition(".")
    if not sep or where.upper() not in AXLE_NAMES:
        return None
    return AXLE_NAMES[where.upper()], what.strip().lower()


def parse_setting(key: str, values: list, file: str, line: int | None,
                  stated: dict) -> None:
    """Check one statement (``values``: its cells, or a YAML value as a list) and add it to
    ``stated`` {axle: {setting: Stated}}; the errors name the file, the line and the key."""
    parsed = setting_key(key)
    if parsed is None:                  # the callers pass setting keys only
        raise InputError("not an axle setting (front.<setting> or rear.<setting>)", file=file,
                         line=line, field=key)
    axle, what = parsed
    if what not in SETTINGS:
        raise InputError(f"unknown layout setting {what!r} (known: {', '.join(SETTINGS)}; "
                         "docs/hardpoints.md)", file=file, line=line, field=key)
    values = [v for v in values if str(v).strip() != ""]
    value: object                       # a word, three floats or a float (Stated)
    if what in WORDS:
        word = str(values[0]).strip().lower() if len(values) == 1 else None
        if word not in WORDS[what]:
            raise InputError(f"must be one of {', '.join(WORDS[what])}, got "
                             f"{', '.join(map(str, values)) or 'nothing'}", file=file,
                             line=line, field=key)
        value = word
    elif what in VECTORS:
        if len(values) != 3:
            raise InputError(f"a direction needs three numbers x, y, z, got {len(values)}",
                             file=file, line=line, field=key)
        value = [check_number(str(v), file, line, key) for v in values]
        if not np.linalg.norm(value) > 0:
            raise InputError("a direction [x, y, z] must not be zero", file=file, line=line,
                             field=key)
    else:
        lo, hi = NUMBERS[what]
        if len(values) != 1:
            raise InputError(f"expected one number, got {len(values)}", file=file, line=line,
                             field=key)
        value = check_number(str(values[0]), file, line, key, lo, hi)
    axle_stated = stated.setdefault(axle, {})
    if what in axle_stated:
        raise InputError(f"{axle}.{what} given twice (line {axle_stated[what].line})",
                         file=file, line=line, field=key)
    axle_stated[what] = Stated(value, line, key)
    spring = axle_stated.get("spring_on")
    if "rod_on" in axle_stated and spring is not None and spring.value != "rocker":
        raise InputError(f"{axle}: a direct-acting spring (spring_on {spring.value}) has no rod "
                         "for rod_on", file=file, line=line, field=key)


def _same(a, b) -> bool:
    if isinstance(a, str) or isinstance(b, str):
        return str(a).strip().lower() == str(b).strip().lower()
    try:
        return bool(np.allclose(np.asarray(a, float), np.asarray(b, float), rtol=1e-9,
                                atol=0.0))
    except (TypeError, ValueError):
        return False


def fill(doc, spec: dict, path: tuple, stated: Mapping[str, Stated], table: str) -> dict:
    """suspension.yaml's axle block ``spec`` with what the table states filled in where it is
    left out; a value given in both that differs is an error naming both places."""
    spec = dict(spec)
    for what, s in stated.items():
        block, key = TARGET[what]
        where = f"{table}:{s.line}" if s.line else table
        if block in ("anti_roll_bar", "heave_spring") and spec.get(block) is None:
            raise InputError(f"the table states {s.key} ({where}) but the axle has no {block}: "
                             f"add {'/'.join(path)}.{block} to suspension.yaml or drop the row",
                             file=table, line=s.line, field=s.key)
        given = spec.get(block) or {}
        if not isinstance(given, dict):
            continue                       # the block's own reader names what is wrong
        given = dict(given)
        if key in given and not _same(given[key], s.value):
            raise doc.error(path + (block, key), f"is {given[key]!r} but the hardpoint table "
                            f"states {s.key} = {s.value!r} ({where}): state it in one place")
        given.setdefault(key, s.value)
        spec[block] = given
    return spec
