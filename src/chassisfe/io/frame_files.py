"""The frame's own files: the Appendix B node and line files into a :class:`Frame`
(:func:`load_frame`, for a vehicle folder and a bare frame) and the sections table
(:func:`read_sections_table`); every error names the file's line."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.frame import Frame, PointMass
from ..model.materials import IsotropicMaterial, material
from ..model.sections import BeamSection, decode_tube_key
from ..units import length_factor
from .appendix_b import read_lines, read_nodes
from .yaml_doc import check_number, csv_rows, read_input


SECTION_LIMIT_M, SECTION_MIN_M = 1.0, 1e-5
"""Largest and smallest tube or bar dimension of the sections table (m, after unit
conversion: 1 m and 0.01 mm)."""


def read_sections_table(path: Path) -> dict[str, BeamSection]:
    """``key,shape,dim1,dim2,units`` rows: tube (OD, wall) or rectangle (width, height).
    ``#`` starts a comment; blank lines are skipped; every error names the file's line."""
    sections: dict[str, BeamSection] = {}
    file = str(path)
    rows = csv_rows(read_input(path, "sections table"), file)
    if not rows or rows[0][1] != ["key", "shape", "dim1", "dim2", "units"]:
        raise InputError("header must be key,shape,dim1,dim2,units", file=file,
                         line=rows[0][0] if rows else 1, field="header")
    seen: dict[str, int] = {}
    for number_, cells in rows[1:]:
        if cells and cells[-1] == "":
            cells = cells[:-1]
        if len(cells) != 5:
            raise InputError(f"expected 5 fields key,shape,dim1,dim2,units, got {len(cells)}",
                             file=file, line=number_, field="row")
        key, shape, d1, d2, units = cells
        if not key or not all(c.isalnum() or c in "_-." for c in key):
            raise InputError(f"a key is a name of letters, digits, _ - ., got {key!r}",
                             file=file, line=number_, field="key")
        if key in seen:
            raise InputError(f"section {key} given twice (lines {seen[key]} and {number_})",
                             file=file, line=number_, field="key")
        seen[key] = number_
        if shape not in ("tube", "rectangle"):
            raise InputError(f"shape must be tube or rectangle, got {shape!r}", file=file,
                             line=number_, field="shape")
        try:
            scale = length_factor(units, file=file, field="units")
        except InputError as exc:
            raise InputError(exc.detail, file=file, line=number_, field="units") from None
        a, b = (check_number(d, file, number_, f, SECTION_MIN_M / scale,
                             SECTION_LIMIT_M / scale) * scale
                for d, f in ((d1, "dim1"), (d2, "dim2")))
        try:
            sections[key] = (BeamSection.tube if shape == "tube" else BeamSection.rectangle)(
                key, a, b)
        except InputError as exc:
            raise InputError(exc.detail, file=file, line=number_, field="dim1/dim2") from None
    return sections


def load_frame(nodes_path: Path, lines_path: Path, units: str, default_material: str = "steel",
               sections: dict[str, BeamSection] | None = None,
               masses: tuple[PointMass, ...] = ()) -> Frame:
    """Read the two Appendix B files into a Frame; section keys decode as in the thesis
    unless ``sections`` defines them."""
    names, xyz, sources = read_nodes(nodes_path, units)
    table = dict(sections or {})

    def known_section(key, file, line):
        if key not in table:
            table[key] = decode_tube_key(key, file=file, line=line)

    members = read_lines(lines_path, dict(zip(names, xyz)), known_section)
    mat = material(default_material, field="material")
    if not isinstance(mat, IsotropicMaterial):
        raise InputError(f"tube material {default_material!r} must be isotropic", field="material")
    mat.check()
    used = {m.section for m in members}
    return Frame(tuple(names), xyz, tuple(members), {k: table[k] for k in used},
                 {mat.name: mat}, mat.name, masses, sources)
