"""Coupon test records (docs/testdata.md): ``coupons.yaml`` naming one CSV per specimen.

``coupons.yaml``::

    material: T700-lab            # the name of the material card it becomes
    source: "lab report 24-031"   # optional, carried into the card
    assumed: {nu23: 0.45, rho_kg_m3: 1550}   # what coupons cannot measure (see below)
    specimens:
      - {file: t0-1.csv, test: tension_0, width_mm: 15.0, thickness_mm: 1.02}
      - {file: s45-1.csv, test: shear_pm45, width_mm: 25.0, thickness_mm: 2.0}

A specimen CSV: any ``#`` comment lines, one header row, then one row per sample. The columns
are found by name (case-insensitive; others, such as ``time_s``, are ignored):

- load: ``load_N``, ``load_kN`` or ``load_lbf``;
- axial strain: ``axial_strain`` (m/m), ``axial_microstrain``, or ``extension_mm`` from an
  extensometer (the specimen then needs ``gauge_length_mm``);
- transverse strain (needed by ``tension_0`` for nu12 and by ``shear_pm45``):
  ``transverse_strain`` or ``transverse_microstrain``.

Every error names the file, the line and the field.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.coupons import TESTS, CouponSet, CouponSpecimen
from .yaml_doc import YamlDoc, mapping, number, read_input

MM = 1e-3
LOAD = {"load_n": 1.0, "load_kn": 1e3, "load_lbf": 4.4482216152605}
AXIAL = {"axial_strain": 1.0, "axial_microstrain": 1e-6}
TRANSVERSE = {"transverse_strain": 1.0, "transverse_microstrain": 1e-6}
EXTENSION = "extension_mm"
ASSUMED = ("nu23", "rho_kg_m3", "E3_gpa", "nu13", "G13_gpa", "G23_gpa")
SPECIMEN = ("file", "test", "width_mm", "thickness_mm", "gauge_length_mm", "name")


def load_coupons(folder: str | Path) -> CouponSet:
    """Read ``folder/coupons.yaml`` and every specimen file it names."""
    folder = Path(folder)
    path = folder / "coupons.yaml"
    if not path.is_file():
        raise InputError("missing coupons.yaml in the coupon folder", file=str(path))
    doc = YamlDoc(read_input(path, "coupons.yaml"), str(path))
    top = mapping(doc, doc.data, (), ("material", "source", "assumed", "specimens"),
                  ("material", "specimens"))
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
        load, axial, transverse = read_record(file, gauge)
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


def read_record(file: Path, gauge_length: float | None = None):
    """(load N, axial strain, transverse strain or None) of one specimen CSV."""
    lines = read_input(file, "specimen record (CSV)").splitlines()
    k = 0
    while k < len(lines) and (not lines[k].strip() or lines[k].lstrip().startswith("#")):
        k += 1
    if k == len(lines):
        raise InputError("no header row", file=str(file))
    header = [h.strip().lower() for h in lines[k].split(",")]
    rows, first = [], k + 2
    for j, line in enumerate(lines[k + 1:], start=first):
        if not line.strip() or line.lstrip().startswith("#"):
            continue
        cells = line.split(",")
        if len(cells) != len(header):
            raise InputError(f"{len(cells)} values, the header has {len(header)}",
                             file=str(file), line=j)
        try:
            rows.append([float(c) for c in cells])
        except ValueError:
            raise InputError(f"not a number in {line.strip()!r}", file=str(file),
                             line=j) from None
    if len(rows) < 2:
        raise InputError("needs at least two samples", file=str(file))
    data = np.array(rows)
    if not np.all(np.isfinite(data)):
        raise InputError("values must be finite", file=str(file))

    def column(options: dict, what: str, required=True):
        found = [h for h in header if h in options]
        if len(found) > 1:
            raise InputError(f"{what} given twice ({', '.join(found)})", file=str(file),
                             line=k + 1)
        if not found:
            if required:
                raise InputError(f"no {what} column (one of {', '.join(options)})",
                                 file=str(file), line=k + 1)
            return None
        return data[:, header.index(found[0])] * options[found[0]]

    load = column({h: f for h, f in LOAD.items()}, "load")
    if EXTENSION in header:
        if gauge_length is None:
            raise InputError("an extension_mm column needs gauge_length_mm in coupons.yaml",
                             file=str(file), line=k + 1)
        if any(h in AXIAL for h in header):
            raise InputError("axial strain given twice (extension_mm and a strain column)",
                             file=str(file), line=k + 1)
        axial = data[:, header.index(EXTENSION)] * MM / gauge_length
    else:
        axial = column(AXIAL, "axial strain")
    return load, axial, column(TRANSVERSE, "transverse strain", required=False)
