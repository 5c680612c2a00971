"""Writers of the coupon reduction (docs/testdata.md): the material card (YAML), a table of
every specimen's values (CSV) and the summary; and coupon records in the input format
(``io/coupon_file.py``), for simulated coupons."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import yaml

from ..model.coupons import CouponSet
from ..model.materials import OrthotropicMaterial

HEADER = ("# chassisfe material card (docs/testdata.md); name it in a layup's materials or "
          "read it with chassisfe.io.material_card.load_material_card\n")


def card_dict(mat: OrthotropicMaterial, measured: dict | None = None,
              assumed: dict | None = None) -> dict:
    out = {"name": mat.name, "kind": "orthotropic"}
    for m in ("E1", "E2", "E3"):
        out[f"{m}_gpa"] = float(getattr(mat, m)) / 1e9
    for nu in ("nu12", "nu13", "nu23"):
        out[nu] = float(getattr(mat, nu))
    for m in ("G12", "G13", "G23"):
        out[f"{m}_gpa"] = float(getattr(mat, m)) / 1e9
    if mat.rho is not None:
        out["rho_kg_m3"] = float(mat.rho)
    for s in ("xt", "xc", "yt", "yc", "s12", "s_interlaminar"):
        v = getattr(mat, s)
        if v is not None:
            out[f"{s}_mpa"] = float(v) / 1e6
    out["source"] = mat.source
    out["allowables_source"] = mat.allowables_source
    if measured:
        out["measured"] = measured
    if assumed:
        out["assumed"] = assumed
    return out


def write_card(mat: OrthotropicMaterial, path: Path, measured=None, assumed=None) -> Path:
    """The card; floats at full precision (a read card equals the written material)."""
    path = Path(path)
    path.write_text(HEADER + yaml.safe_dump(card_dict(mat, measured, assumed),
                                            sort_keys=False, width=100))
    return path


def write_specimen_table(statistics: dict, path: Path) -> Path:
    """One row per specimen and property (SI values), then the mean, std and CV rows (no std
    and CV rows for a property of one specimen: it has no spread)."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["property", "units", "specimen", "value"])
        for prop, s in statistics.items():
            for name, v in zip(s.specimens, s.values):
                w.writerow([prop, s.units, name, repr(float(v))])
            w.writerow([prop, s.units, "mean", repr(s.mean)])
            if s.std is not None:
                w.writerow([prop, s.units, "std", repr(s.std)])
                w.writerow([prop, "%", "cv", repr(s.cv_percent)])
    return path


def write_coupon_records(coupons: CouponSet, folder: Path) -> Path:
    """``coupons.yaml`` and one CSV per specimen (``load_N``, ``axial_strain``,
    ``transverse_strain`` at full precision): the input format of ``chassisfe coupons``."""
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    specimens = []
    for s in coupons.specimens:
        name = f"{s.name}.csv"
        cols = [s.load, s.axial] + ([s.transverse] if s.transverse is not None else [])
        head = "load_N,axial_strain" + (",transverse_strain" if s.transverse is not None
                                        else "")
        with open(folder / name, "w") as fh:
            fh.write(f"# {s.test} coupon {s.name}\n{head}\n")
            for row in np.column_stack(cols):
                fh.write(",".join(repr(float(v)) for v in row) + "\n")
        specimens.append({"file": name, "test": s.test, "width_mm": s.width * 1e3,
                          "thickness_mm": s.thickness * 1e3})
    doc = {"material": coupons.material, "source": coupons.source,
           "assumed": dict(coupons.assumed), "specimens": specimens}
    (folder / "coupons.yaml").write_text(yaml.safe_dump(doc, sort_keys=False))
    return folder
