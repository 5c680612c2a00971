"""VTK files ParaView reads: legacy-format POLYDATA of a line/quad mesh with mode shapes or
cell values, their reader (the report rebuilds its pages from them), and the XML UnstructuredGrid
(``.vtu``) time series of a manoeuvre with its ``.pvd`` collection.

Written by hand: the legacy ASCII format is a few lines of text, not worth a dependency. Whole
arrays are formatted in one ``%`` operation (the same ``%.9g`` / integer text as one f-string
per value, 3-4x faster), and the geometry of a mesh is formatted once for all its modes
(:func:`vtk_geometry`). The report reads them back (:func:`read_vtk`).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any
from xml.sax.saxutils import quoteattr

import numpy as np


def _rows(fmt: str, a: np.ndarray) -> str:
    """``fmt`` (one row, with its newline) applied to every row of ``a``."""
    a = np.asarray(a)
    if a.size == 0:
        return ""
    return (fmt * len(a)) % tuple(a.ravel().tolist())


def vtk_geometry(xyz: np.ndarray, lines: np.ndarray, quads: np.ndarray | None = None) -> str:
    """POINTS, LINES (and POLYGONS) sections of a mesh, to pass to :func:`write_mode_vtk`."""
    xyz = np.asarray(xyz, dtype=float).reshape(-1, 3)
    lines = np.asarray(lines).reshape(-1, 2)
    text = (f"POINTS {len(xyz)} double\n" + _rows("%.9g %.9g %.9g\n", xyz)
            + f"LINES {len(lines)} {3 * len(lines)}\n"
            + _rows("2 %d %d\n", lines.astype(np.int64)))
    if quads is not None and len(quads):
        quads = np.asarray(quads).reshape(-1, 4).astype(np.int64)
        text += f"POLYGONS {len(quads)} {5 * len(quads)}\n" + _rows("4 %d %d %d %d\n", quads)
    return text + f"POINT_DATA {len(xyz)}\n"


def write_mode_vtk(path: Path, xyz: np.ndarray, lines: np.ndarray, vectors: dict[str, np.ndarray],
                   quads: np.ndarray | None = None, title: str = "chassisfe mode",
                   geometry: str | None = None) -> None:
    """POLYDATA with the beam elements as lines (and shell quads as polygons) and one
    POINT_DATA vector field per entry of ``vectors`` ((n, 3) each); ``geometry``: the text of
    :func:`vtk_geometry` for the same mesh, formatted once for many files."""
    if geometry is None:
        geometry = vtk_geometry(xyz, lines, quads)
    parts = ["# vtk DataFile Version 3.0\n", title[:250], "\nASCII\nDATASET POLYDATA\n", geometry]
    for name, vec in vectors.items():
        parts.append(f"VECTORS {name} double\n")
        parts.append(_rows("%.9g %.9g %.9g\n", np.asarray(vec, dtype=float).reshape(-1, 3)))
    Path(path).write_text("".join(parts))


def write_frame_vtk(path: Path, xyz: np.ndarray, lines: np.ndarray,
                    cell_scalars: dict[str, np.ndarray], title: str = "chassisfe frame") -> None:
    """POLYDATA of the members as lines with one CELL_DATA scalar field per entry of
    ``cell_scalars`` ((n_lines,) each), e.g. a utilisation ParaView colours the frame by."""
    out = ["# vtk DataFile Version 3.0", title[:250], "ASCII", "DATASET POLYDATA",
           f"POINTS {len(xyz)} double"]
    out += [f"{x:.9g} {y:.9g} {z:.9g}" for x, y, z in xyz]
    out.append(f"LINES {len(lines)} {3 * len(lines)}")
    out += [f"2 {a} {b}" for a, b in lines]
    out.append(f"CELL_DATA {len(lines)}")
    for name, values in cell_scalars.items():
        out += [f"SCALARS {name} double 1", "LOOKUP_TABLE default"]
        out += [f"{v:.9g}" for v in values]
    Path(path).write_text("\n".join(out) + "\n")


def write_shell_vtk(path: Path, xyz: np.ndarray, quads: np.ndarray,
                    cell_scalars: dict[str, np.ndarray], title: str = "chassisfe shells") -> None:
    """POLYDATA of shell quads (indices into ``xyz``) with one CELL_DATA scalar field per
    entry of ``cell_scalars`` ((n_quads,) each); only the nodes the quads use are written."""
    used, local = np.unique(np.asarray(quads), return_inverse=True)
    local = local.reshape(np.shape(quads))
    out = ["# vtk DataFile Version 3.0", title[:250], "ASCII", "DATASET POLYDATA",
           f"POINTS {len(used)} double"]
    out += [f"{x:.9g} {y:.9g} {z:.9g}" for x, y, z in xyz[used]]
    out.append(f"POLYGONS {len(local)} {5 * len(local)}")
    out += ["4 " + " ".join(str(int(i)) for i in q) for q in local]
    out.append(f"CELL_DATA {len(local)}")
    for name, values in cell_scalars.items():
        out += [f"SCALARS {name} double 1", "LOOKUP_TABLE default"]
        out += [f"{v:.9g}" for v in values]
    Path(path).write_text("\n".join(out) + "\n")
def read_vtk(path: Path) -> dict:
    """A legacy ASCII POLYDATA file as written above: ``xyz`` (n, 3), ``lines`` (m, 2),
    ``quads`` (k, 4), ``title``, ``point_vectors`` and ``cell_scalars`` (name -> array)."""
    rows = Path(path).read_text().splitlines()
    out: dict[str, Any] = {"title": rows[1], "xyz": np.zeros((0, 3)),
                           "lines": np.zeros((0, 2), int), "quads": np.zeros((0, 4), int),
                           "point_vectors": {}, "cell_scalars": {}}
    i = 4
    while i < len(rows):
        head = rows[i].split()
        i += 1
        if not head:
            continue
        if head[0] == "POINTS":
            n = int(head[1])
            out["xyz"] = _numbers(rows[i:i + n], float).reshape(n, 3)
            i += n
        elif head[0] in ("LINES", "POLYGONS"):
            n = int(head[1])
            cells = _numbers(rows[i:i + n], int).reshape(n, -1)[:, 1:]
            out["lines" if head[0] == "LINES" else "quads"] = cells
            i += n
        elif head[0] in ("POINT_DATA", "CELL_DATA"):
            where, count = head[0], int(head[1])
        elif head[0] == "VECTORS":
            out["point_vectors"][head[1]] = _numbers(rows[i:i + count], float).reshape(count, 3)
            i += count
        elif head[0] == "SCALARS":
            i += 1                                        # LOOKUP_TABLE default
            target = "cell_scalars" if where == "CELL_DATA" else "point_scalars"
            out.setdefault(target, {})[head[1]] = _numbers(rows[i:i + count], float)
            i += count
    return out


def read_vtk_vectors(path: Path, name: str) -> np.ndarray:
    """Only the point-data vectors ``name`` of a file written above (faster than
    :func:`read_vtk` for the mode files of one mesh)."""
    text = Path(path).read_text()
    at = text.index(f"VECTORS {name} ")
    count = int(text[text.rindex("POINT_DATA", 0, at):at].split()[1])
    body = text[text.index("\n", at) + 1:]
    return np.array(body.split(maxsplit=3 * count)[:3 * count], dtype=float).reshape(count, 3)


def _numbers(rows: list[str], dtype) -> np.ndarray:
    return np.array(" ".join(rows).split(), dtype=float).astype(dtype)


def write_vtu(path: Path, xyz: np.ndarray, lines: np.ndarray,
              point_vectors: dict[str, np.ndarray]) -> None:
    """XML UnstructuredGrid (ASCII) of points joined by ``lines`` (VTK_LINE cells) with
    point-data vectors, one file of a ``.pvd`` time series."""
    def block(values, fmt="{:.7g}"):
        return " ".join(fmt.format(v) for v in np.asarray(values).ravel())

    lines = np.asarray(lines, dtype=int).reshape(-1, 2)
    data = "".join(f'<DataArray type="Float64" Name={quoteattr(k)} NumberOfComponents="3" '
                   f'format="ascii">{block(v)}</DataArray>\n' for k, v in point_vectors.items())
    first = next(iter(point_vectors), "")
    Path(path).write_text(
        '<?xml version="1.0"?>\n<VTKFile type="UnstructuredGrid" version="0.1" '
        'byte_order="LittleEndian">\n<UnstructuredGrid>\n'
        f'<Piece NumberOfPoints="{len(xyz)}" NumberOfCells="{len(lines)}">\n'
        f'<PointData Vectors={quoteattr(first)}>\n{data}</PointData>\n'
        '<Points><DataArray type="Float64" NumberOfComponents="3" format="ascii">'
        f'{block(xyz)}</DataArray></Points>\n'
        '<Cells><DataArray type="Int64" Name="connectivity" format="ascii">'
        f'{block(lines, "{:d}")}</DataArray>\n'
        '<DataArray type="Int64" Name="offsets" format="ascii">'
        f'{block(2 * np.arange(1, len(lines) + 1), "{:d}")}</DataArray>\n'
        '<DataArray type="UInt8" Name="types" format="ascii">'
        f'{block(np.full(len(lines), 3), "{:d}")}</DataArray></Cells>\n'
        "</Piece>\n</UnstructuredGrid>\n</VTKFile>\n")


def write_pvd(path: Path, entries: list[tuple[float, str]]) -> None:
    """A ParaView collection: (time in s, file relative to ``path``) per step."""
    body = "".join(f'<DataSet timestep="{t:.9g}" part="0" file={quoteattr(f)}/>\n'
                   for t, f in entries)
    Path(path).write_text('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                          f"<Collection>\n{body}</Collection>\n</VTKFile>\n")
