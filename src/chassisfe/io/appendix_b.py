"""Reader of the thesis's Appendix B geometry files (Figs. B.1 and B.2).

Node file: a header ``** <comment>, name=SET`` opens a set; each following ``x, y, z`` row is
node ``SET1``, ``SET2``, ... Line file: rows ``SET,i,SET,j,SECTIONKEY`` under
``** <comment>, name=GROUP`` headers. Lines starting ``**`` without ``name=`` are comments.
"""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.frame import Member
from ..units import length_factor
from .yaml_doc import COORDINATE_LIMIT_M, check_number, read_input

_HEADER = re.compile(r"^\*\*.*\bname\s*=\s*([A-Za-z_][\w\-]*)", re.IGNORECASE)
_SET = re.compile(r"^[A-Za-z_][\w\-]*$")
MAX_NODES = 100_000
MAX_MEMBERS = 200_000


def _rows(path: Path):
    """Yield (line number, stripped text, header set name or None), skipping blanks."""
    text = read_input(path, "node or line file")
    for number, raw in enumerate(text.splitlines(), start=1):
        line = raw.strip()
        if not line:
            continue
        if line.startswith("**"):
            match = _HEADER.match(line)
            yield number, line, (match.group(1) if match else "")
            continue
        yield number, line, None


def read_nodes(path: str | Path, units: str) -> tuple[list[str], np.ndarray, dict[str, str]]:
    """Read a node file; returns names (``SETi``), coordinates in m (n, 3) and ``file:line``
    sources. Raises InputError on malformed rows and coincident duplicate nodes."""
    path = Path(path)
    scale = length_factor(units, file=str(path))
    names: list[str] = []
    coords: list[tuple[float, float, float]] = []
    sources: dict[str, str] = {}
    current, count = None, 0
    seen_sets: set[str] = set()
    for number, line, header in _rows(path):
        if header is not None:
            if header:
                current, count = header, 0
                if current in seen_sets:
                    raise InputError(f"set {current!r} defined twice", file=str(path),
                                     line=number, field="name")
                seen_sets.add(current)
            continue
        if current is None:
            raise InputError("coordinate row before any '** ..., name=SET' header",
                             file=str(path), line=number, field="name")
        parts = [p.strip() for p in line.split(",")]
        if parts and parts[-1] == "":
            parts = parts[:-1]
        if len(parts) != 3:
            raise InputError(f"expected 'x, y, z', got {len(parts)} fields", file=str(path),
                             line=number, field="x, y, z")
        limit = COORDINATE_LIMIT_M / scale      # |x| <= 1 km after unit conversion
        x, y, z = [check_number(text, str(path), number, axis, -limit, limit) * scale
                   for axis, text in zip("xyz", parts)]
        count += 1
        name = f"{current}{count}"
        if name in sources:        # set A1's node 1 and set A's node 11 are both "A11"
            raise InputError(f"node name {name} (node {count} of set {current}) collides with "
                             f"the node of {sources[name]}", file=str(path), line=number,
                             field="name")
        if len(names) >= MAX_NODES:
            raise InputError(f"more than {MAX_NODES} nodes", file=str(path), line=number,
                             field="x, y, z")
        names.append(name)
        coords.append((x, y, z))
        sources[name] = f"{path}:{number}"
    if not names:
        raise InputError("no nodes", file=str(path))
    xyz = np.array(coords)
    _check_duplicates(names, xyz, sources, path)
    return names, xyz, sources


def _check_duplicates(names, xyz, sources, path, tol=1e-6):
    """Coincident nodes (closer than ``tol`` m) would leave tubes unjoined: refuse them."""
    from scipy.spatial import cKDTree

    pairs = sorted(cKDTree(xyz).query_pairs(tol))
    if pairs:
        i, j = pairs[0]
        line = int(sources[names[j]].rsplit(":", 1)[1])
        raise InputError(f"node {names[j]} coincides with {names[i]} ({sources[names[i]]})",
                         file=str(path), line=line, field="x, y, z")


def read_lines(path: str | Path, nodes: dict[str, np.ndarray] | None = None,
               known_section=None) -> list[Member]:
    """Read a line file into members. ``nodes`` (name -> xyz) checks that both ends exist and
    differ; ``known_section(key, file, line)`` validates the section key."""
    path = Path(path)
    members: list[Member] = []
    group = ""
    seen: dict[frozenset, int] = {}
    for number, line, header in _rows(path):
        if header is not None:
            if header:
                group = header
            continue
        parts = [p.strip() for p in line.split(",")]
        if parts and parts[-1] == "":
            parts = parts[:-1]
        if len(parts) != 5:
            raise InputError(f"expected 'SET,i,SET,j,SECTIONKEY', got {len(parts)} fields",
                             file=str(path), line=number, field="line")
        ends = []
        for set_field, index_field, (set_name, index) in (
                ("set 1", "index 1", parts[0:2]), ("set 2", "index 2", parts[2:4])):
            if not _SET.match(set_name):
                raise InputError(f"bad set name {set_name!r}", file=str(path), line=number,
                                 field=set_field)
            if not (index.isascii() and index.isdigit() and len(index) < 10
                    and 1 <= int(index) <= MAX_NODES):
                raise InputError(f"index must be a positive integer, got {index!r}",
                                 file=str(path), line=number, field=index_field)
            name = f"{set_name}{int(index)}"
            if nodes is not None and name not in nodes:
                if not any(n.startswith(set_name) and n[len(set_name):].isdigit() for n in nodes):
                    raise InputError(f"unknown set {set_name!r}", file=str(path), line=number,
                                     field=set_field)
                raise InputError(f"set {set_name!r} has no node {index}", file=str(path),
                                 line=number, field=index_field)
            ends.append(name)
        key = parts[4]
        if known_section is not None:
            known_section(key, str(path), number)
        if nodes is not None:
            length = float(np.linalg.norm(np.asarray(nodes[ends[1]]) - np.asarray(nodes[ends[0]])))
            if length < 1e-9:
                raise InputError(f"zero-length member {ends[0]}-{ends[1]}", file=str(path),
                                 line=number, field="line")
        pair = frozenset(ends)
        if pair in seen:
            raise InputError(f"member {ends[0]}-{ends[1]} given twice (lines {seen[pair]} and "
                             f"{number})", file=str(path), line=number, field="line")
        seen[pair] = number
        if len(members) >= MAX_MEMBERS:
            raise InputError(f"more than {MAX_MEMBERS} members", file=str(path), line=number,
                             field="line")
        members.append(Member(ends[0], ends[1], key, group, None, f"{path}:{number}"))
    if not members:
        raise InputError("no members", file=str(path))
    return members


def write_nodes(path: str | Path, sets: dict[str, list[tuple[float, float, float]]],
                comments: dict[str, str] | None = None) -> None:
    """Write a node file in the Appendix B format (coordinates in the caller's units)."""
    comments = comments or {}
    out = []
    for name, rows in sets.items():
        out.append(f"** {comments.get(name, name)}, name={name}")
        out.extend(f"{x:.4f}, {y:.4f}, {z:.4f}" for x, y, z in rows)
        out.append("**-----")
    Path(path).write_text("\n".join(out) + "\n")
