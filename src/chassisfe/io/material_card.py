"""A material card (docs/testdata.md): one orthotropic ply material in a YAML file, as
``chassisfe coupons`` writes it; read into an
:class:`~chassisfe.model.materials.OrthotropicMaterial`.

Fields: ``name``, ``E1_gpa``, ``E2_gpa``, ``E3_gpa``, ``nu12``, ``nu13``, ``nu23``,
``G12_gpa``, ``G13_gpa``, ``G23_gpa``, optional ``rho_kg_m3``, strengths ``xt_mpa``,
``xc_mpa``, ``yt_mpa``, ``yc_mpa``, ``s12_mpa``, ``s_interlaminar_mpa``, and the text fields
``source`` and ``allowables_source``; ``measured`` and ``assumed`` (the scatter and what was
not measured) are kept for the reader and not checked.
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.materials import OrthotropicMaterial
from .yaml_doc import YamlDoc, mapping, number, read_input

MODULI = ("E1", "E2", "E3", "G12", "G13", "G23")
POISSON = ("nu12", "nu13", "nu23")
STRENGTHS = ("xt", "xc", "yt", "yc", "s12", "s_interlaminar")
FIELDS = (("name", "kind") + tuple(f"{m}_gpa" for m in MODULI) + POISSON
          + ("rho_kg_m3",) + tuple(f"{s}_mpa" for s in STRENGTHS)
          + ("source", "allowables_source", "measured", "assumed"))


def load_material_card(path: str | Path) -> OrthotropicMaterial:
    """The card's material (one-line errors naming file, line and field)."""
    path = Path(path)
    if not path.is_file():
        raise InputError("material card not found", file=str(path))
    doc = YamlDoc(read_input(path, "material card"), str(path))
    required = ("name",) + tuple(f"{m}_gpa" for m in MODULI) + POISSON
    d = mapping(doc, doc.data, (), FIELDS, required)
    if d.get("kind", "orthotropic") != "orthotropic":
        raise doc.error(("kind",), f"must be orthotropic, got {d['kind']!r}")
    if not isinstance(d["name"], str) or not d["name"].strip():
        raise doc.error(("name",), f"must be a name, got {d['name']!r}")
    values = {m: number(doc, d[f"{m}_gpa"], (f"{m}_gpa",), 0.0, True) * 1e9 for m in MODULI}
    for nu in POISSON:
        values[nu] = number(doc, d[nu], (nu,), None)
        if not -1.0 < values[nu] < 1.0:
            raise doc.error((nu,), f"must lie in (-1, 1), got {values[nu]:g}")
    strengths: dict[str, float | None] = {}     # None: not on the card
    for s in STRENGTHS:
        key = f"{s}_mpa"
        strengths[s] = number(doc, d[key], (key,), 0.0, True) * 1e6 if d.get(key) is not None \
            else None
    rho = (number(doc, d["rho_kg_m3"], ("rho_kg_m3",), 0.0, True)
           if d.get("rho_kg_m3") is not None else None)
    mat = OrthotropicMaterial(d["name"].strip(), rho=rho, source=str(d.get("source", path)),
                              allowables_source=str(d.get("allowables_source", "")), **values,
                              xt=strengths["xt"], xc=strengths["xc"], yt=strengths["yt"],
                              yc=strengths["yc"], s12=strengths["s12"],
                              s_interlaminar=strengths["s_interlaminar"])
    mat.check(str(path))
    return mat
