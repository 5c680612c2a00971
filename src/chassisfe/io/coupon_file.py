"""Coupon test records (docs/testdata.md): ``coupons.yaml`` naming one CSV per specimen.

``coupons.yaml``::

    material: T700-lab            # the name of the material card it becomes
    source: "lab report 24-031"   # optional, carried into the card
    assumed: {nu23: 0.45, rho_kg_m3: 1550}   # what coupons cannot measure (see below)
    specimens:
      - {file: t0-1.csv, test: tension_0, width_mm: 15.0, thickness_mm: 1.02}
      - {file: s45-1.csv, test: shear_pm45, width_mm: 25.0, thickness_mm: 2.0}

A specimen CSV (comma-, tab- or ``;``-separated with decimal commas, ``io/delimited.py``):
any ``#`` comment lines and metadata rows (an Instron Bluehill export's ``"Specimen label",
...``), the names row, optionally a units row (Bluehill's ``"(s)","(mm)","(N)","(%)"``), then
one row per sample. Units are in the units row, in the names (``Load (kN)``, ``load [kN]``)
or in the short names ``load_N``, ``load_kN``, ``load_lbf``, ``axial_strain`` (m/m),
``axial_microstrain``, ``transverse_strain``, ``transverse_microstrain``, ``extension_mm``;
pint reads them (``chassisfe.units``). The columns are found by name (case-insensitive; others,
such as the time or Bluehill's crosshead ``Extension``, are ignored), or named in
``coupons.yaml`` (``columns:`` at the top or per specimen):

- ``load``: a name with ``load`` or ``force`` in it, in a force unit;
- ``axial`` strain: a name with ``strain`` in it that is not the transverse one (``Axial
  strain``, ``Tensile strain (Strain 1)``, ``Strain 1``), a strain (%, mm/mm, ue); or
  ``extension``: an extensometer's extension (``extension_mm``, a name with ``extensometer``
  in it, a length; the specimen then needs ``gauge_length_mm``);
- ``transverse`` strain (needed by ``tension_0`` for nu12 and by ``shear_pm45``): a strain name
  with ``transverse``, ``lateral`` or ``strain 2`` in it.

Every error names the file, the line and the field.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

import re

from ..errors import InputError
from ..model.coupons import TESTS, CouponSet, CouponSpecimen
from ..units import UnitError, parse_unit, to_unit
from .delimited import read_table
from .yaml_doc import YamlDoc, mapping, number, read_input

MM = 1e-3
#: the short names of the first coupon format: name -> (role, unit)
SHORT_NAMES = {"load_n": ("load", "N"), "load_kn": ("load", "kN"), "load_lbf": ("load", "lbf"),
               "axial_strain": ("axial", "1"), "axial_microstrain": ("axial", "ue"),
               "transverse_strain": ("transverse", "1"),
               "transverse_microstrain": ("transverse", "ue"),
               "extension_mm": ("extension", "mm")}
ROLES = ("load", "axial", "transverse", "extension")
#: role -> (pint unit of its SI value, what it is)
ROLE_UNITS = {"load": ("N", "force"), "axial": ("dimensionless", "strain"),
              "transverse": ("dimensionless", "strain"), "extension": ("m", "length")}
ASSUMED = ("nu23", "rho_kg_m3", "E3_gpa", "nu13", "G13_gpa", "G23_gpa")
SPECIMEN = ("file", "test", "width_mm", "thickness_mm", "gauge_length_mm", "name", "columns")
_BRACKET = re.compile(r"^(.*?)\s*[\[(]([^\])]*)[\])]\s*$")


def load_coupons(folder: str | Path) -> CouponSet:
    """Read ``folder/coupons.yaml`` and every specimen file it names."""
    folder = Path(folder)
    path = folder / "coupons.yaml"
    if not path.is_file():
        raise InputError("missing coupons.yaml in the coupon folder", file=str(path))
    doc = YamlDoc(read_input(path, "coupons.yaml"), str(path))
    top = mapping(doc, doc.data, (), ("material", "source", "assumed", "specimens", "columns"),
                  ("material", "specimens"))
    columns = _columns(doc, top.get("columns"), ("columns",))
    name = top["material"]
    if not isinstance(name, str) or not name.strip():
        raise doc.error(("material",), f"must be a name, got {name!r}")
    assumed_in = mapping(doc, top.get("assumed") or {}, ("assumed",), ASSUMED)
    assumed = {}
    for key, value in assumed_in.items():
        lo = -1.0 if key.startswith("nu") else 0.0
        assumed[key] = number(doc, value, ("assumed", key), lo, strict=True)
    if not isinstance(top["specimens"], list) or not top["specimens"]:
        raise doc.error(("specimens",), "must be a list of specimens")
    specimens = []
    for k, spec in enumerate(top["specimens"]):
        p = ("specimens", k)
        spec = mapping(doc, spec, p, SPECIMEN, ("file", "test", "width_mm", "thickness_mm"))
        if spec["test"] not in TESTS:
            raise doc.error(p + ("test",), f"unknown test {spec['test']!r} (one of "
                            f"{', '.join(TESTS)})")
        file = folder / str(spec["file"])
        if not file.is_file():
            raise doc.error(p + ("file",), f"file {spec['file']!r} not found in {folder}")
        gauge = (number(doc, spec["gauge_length_mm"], p + ("gauge_length_mm",), 0.0, True) * MM
                 if "gauge_length_mm" in spec else None)
        load, axial, transverse = read_record(
            file, gauge, {**columns, **_columns(doc, spec.get("columns"), p + ("columns",))})
        specimens.append(CouponSpecimen(
            str(spec.get("name", Path(str(spec["file"])).stem)), spec["test"],
            number(doc, spec["width_mm"], p + ("width_mm",), 0.0, True) * MM,
            number(doc, spec["thickness_mm"], p + ("thickness_mm",), 0.0, True) * MM,
            load, axial, transverse, str(file)))
    names = [s.name for s in specimens]
    for k, n in enumerate(names):
        if names.index(n) != k:
            raise doc.error(("specimens", k, "name"), f"specimen name {n!r} given twice")
    return CouponSet(name.strip(), tuple(specimens), assumed, str(top.get("source", "")),
                     str(path))


def _columns(doc: YamlDoc, value, path: tuple) -> dict[str, str]:
    if value is None:
        return {}
    c = mapping(doc, value, path, ROLES)
    for key, v in c.items():
        if not isinstance(v, str) or not v.strip():
            raise doc.error(path + (key,), f"must be a column name, got {v!r}")
    return {k: v.strip() for k, v in c.items()}


def _is_unit_row(cells: list[str]) -> bool:
    """Every non-empty cell a unit (Bluehill writes them in parentheses), at least one."""
    filled = [c for c in cells if c]
    if not filled:
        return False
    for c in filled:
        try:
            parse_unit(c)
        except UnitError:
            return False
    return True


def _role(name: str) -> str | None:
    n = name.lower()
    if n in SHORT_NAMES:
        return SHORT_NAMES[n][0]
    if "strain" in n or n in ("exx", "eyy"):
        if any(w in n for w in ("transverse", "lateral", "strain 2", "strain2", "eyy")):
            return "transverse"
        return "axial"
    if "extensometer" in n:
        return "extension"
    if "load" in n or "force" in n:
        return "load"
    return None


def read_record(file: Path, gauge_length: float | None = None,
                columns: dict[str, str] | None = None):
    """(load N, axial strain, transverse strain or None) of one specimen CSV (module
    docstring); ``columns``: role -> column name, where the names do not say."""
    table = read_table(read_input(file, "specimen record (CSV)"), str(file))
    rows = table.rows
    first = next((j for j, r in enumerate(rows) if any(r) and not r[0].startswith("#")
                  and table.numeric_row(r)), None)
    if first is None:
        raise InputError("no samples (rows of numbers)", file=str(file))
    head = [j for j in range(first) if any(rows[j]) and not rows[j][0].startswith("#")]
    if not head:
        raise InputError("no header row", file=str(file))
    if len(head) >= 2 and _is_unit_row(rows[head[-1]]):
        names_j, units_j = head[-2], head[-1]
        names, units = list(rows[names_j]), list(rows[units_j])
    else:
        names_j = units_j = head[-1]
        names, units = list(rows[names_j]), [None] * len(rows[names_j])
    for i, n in enumerate(names):
        m = _BRACKET.match(n)
        if m and units[i] is None:
            names[i], units[i] = m.group(1).strip(), m.group(2).strip()
        elif n.lower() in SHORT_NAMES and not (i < len(units) and units[i]):
            units[i] = SHORT_NAMES[n.lower()][1]
    units = [u or "" for u in units] + [""] * (len(names) - len(units))
    data = []
    for j in range(first, len(rows)):
        cells = rows[j]
        if not any(cells) or cells[0].startswith("#"):
            continue
        if len(cells) > len(names) and not any(cells[len(names):]):
            cells = cells[:len(names)]
        if len(cells) != len(names):
            raise InputError(f"{len(cells)} values, the header has {len(names)}",
                             file=str(file), line=j + 1)
        try:
            data.append([table.number(c) for c in cells])
        except ValueError:
            raise InputError(f"not a number in {table.delimiter.join(cells)[:60]!r}",
                             file=str(file), line=j + 1) from None
    if len(data) < 2:
        raise InputError("needs at least two samples", file=str(file))
    data = np.array(data)
    lower = [n.lower() for n in names]
    chosen: dict[str, int] = {}
    for role, name in (columns or {}).items():
        if name.lower() not in lower:
            raise InputError(f"no column {name!r} (columns.{role} in coupons.yaml; the file "
                             f"has {', '.join(names)})", file=str(file), line=names_j + 1)
        chosen[role] = lower.index(name.lower())
    for role in ROLES:
        if role in chosen:
            continue
        found = [i for i, n in enumerate(names) if _role(n) == role
                 and i not in chosen.values()]
        if len(found) > 1:
            raise InputError(f"{role} given twice ({', '.join(names[i] for i in found)}): "
                             f"name the one to use as columns.{role} in coupons.yaml",
                             file=str(file), line=names_j + 1)
        if found:
            chosen[role] = found[0]
    if not np.all(np.isfinite(data[:, sorted(chosen.values())])):
        raise InputError("values must be finite", file=str(file))

    def column(role: str):
        i = chosen[role]
        target, kind = ROLE_UNITS[role]
        try:
            return to_unit(data[:, i], units[i], target, kind)
        except UnitError as exc:
            raise InputError(f"{exc}, which the {role} column needs"
                             + (" (give a units row or the unit in the name, e.g. Load (kN))"
                                if not units[i] else ""), file=str(file),
                             line=units_j + 1, field=names[i]) from None

    if "load" not in chosen:
        raise InputError("no load column (a name with load or force in it, or load_N, "
                         "load_kN, load_lbf; or columns.load in coupons.yaml)", file=str(file),
                         line=names_j + 1)
    load = column("load")
    if "extension" in chosen and "axial" in chosen:
        raise InputError(f"axial strain given twice ({names[chosen['extension']]} and "
                         f"{names[chosen['axial']]})", file=str(file), line=names_j + 1)
    if "extension" in chosen:
        if gauge_length is None:
            raise InputError(f"an extensometer's extension ({names[chosen['extension']]}) "
                             "needs gauge_length_mm in coupons.yaml", file=str(file),
                             line=names_j + 1)
        axial = column("extension") / gauge_length
    elif "axial" in chosen:
        axial = column("axial")
    else:
        raise InputError("no axial strain column (a name with strain in it, axial_strain, "
                         "axial_microstrain, extension_mm; or columns.axial in coupons.yaml)",
                         file=str(file), line=names_j + 1)
    return load, axial, column("transverse") if "transverse" in chosen else None
