"""Twist stations and rigid-spider corners of a bare frame, derived by a documented rule
(docs/own-car.md, "Stations and corners of a bare frame").

- The frame's nodes are grouped by x (nodes within ``X_TOL`` of each other in x). A group is
  a *candidate* when it has a left/right mirror pair: a node at y < 0 and a node at
  (x, -y, z) within ``MIRROR_TOL``.
- Candidates closer in x than a bay ``BAY_FRACTION`` of the frame's length (133 mm on a
  2.13 m frame) are one *cross-section*: front to rear, a candidate starts a new
  cross-section when its gap to the previous one is larger than that. A cross-section whose
  candidates still span more than ``MAX_SPAN_BAYS`` bays is split at its largest gaps. So an
  inclined hoop (nodes every few cm of x, a mirror pair at each) is one cross-section, and so
  are rings a few cm apart (a rack tube beside an axle ring).
- A cross-section's *station* is its lowest left/right mirror pair (largest SAE z, the bottom
  rail; the widest if several are as low); the frontmost and rearmost cross-sections (the axle
  bulkheads) take the pair of their end group, which must hold one, else the rule fails with a
  message asking for ``--stations FILE``.
- Names: the node set both nodes share (``FB1``/``FB2``: ``FB``) when no other station has
  it, else by position: ``front bulkhead``, ``rear bulkhead``, ``main hoop`` (the interior
  cross-section reaching highest, above both bulkheads), ``front hoop`` (the highest ahead of
  it, above the front bulkhead), the others ``S<k> x<mm>`` (k front to rear, x of the pair).
- A front corner's pickups are the nodes on its side (left y < 0, right y > 0) of the two
  frontmost cross-sections; the rear corners' of the two rearmost. Its wheel centre is at the
  pickups' mean x and z and at y = -+ ``DERIVED_HALF_TRACK``. A hardpoint table's wheel
  centres replace this guess (io/bare_frame.py).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from .frame import Frame
from .vehicle import Corner, Station

X_TOL = 1e-3               # m: nodes this close in x are one group
MIRROR_TOL = 1e-3          # m: a right node this close to the left node's mirror image pairs
BAY_FRACTION = 1.0 / 16.0  # of the frame's length: candidates closer than this are one section
MAX_SPAN_BAYS = 3.0        # a cross-section spans at most this many bays (else it is split)
DERIVED_HALF_TRACK = 0.6   # m: half the track of a derived wheel centre (FSAE: 1.1-1.3 m)
RULE = ("cross-sections: left/right mirror pairs of nodes closer in x than 1/16 of the "
        "frame's length are one; each one's lowest pair (the end ones' end pair); corners on "
        "the two frontmost and two rearmost cross-sections, wheel centres at y = -+0.6 m")


@dataclass(frozen=True)
class CrossSection:
    """A derived station and the frame's node indices of its cross-section."""

    station: Station
    nodes: np.ndarray        # indices into frame.names
    x: float                 # m: the station pair's x
    x_range: tuple[float, float]


def _groups_by_x(frame: Frame) -> list[np.ndarray]:
    """Node indices grouped by equal x (within X_TOL), front first."""
    order = np.argsort(-frame.xyz[:, 0], kind="stable")
    groups, current = [], [order[0]]
    for i in order[1:]:
        if frame.xyz[current[0], 0] - frame.xyz[i, 0] <= X_TOL:
            current.append(i)
        else:
            groups.append(np.array(current))
            current = [i]
    groups.append(np.array(current))
    return groups


def _lowest_pair(frame: Frame, group: np.ndarray) -> tuple[int, int] | None:
    xyz = frame.xyz
    best, key = None, None
    for i in group:
        if xyz[i, 1] >= -MIRROR_TOL:
            continue
        mirror = xyz[i] * np.array([1.0, -1.0, 1.0])
        for j in group:
            if np.linalg.norm(xyz[j] - mirror) <= MIRROR_TOL:
                k = (round(xyz[i, 2] / MIRROR_TOL), -xyz[i, 1])
                if key is None or k > key:
                    best, key = (int(i), int(j)), k
    return best


def _split(xs: list[float], limit: float) -> list[list[int]]:
    """Indices of consecutive candidates (x falling), split at the largest gaps until no run
    spans more than ``limit``."""
    runs, out = [list(range(len(xs)))], []
    while runs:
        run = runs.pop()
        if len(run) < 2 or xs[run[0]] - xs[run[-1]] <= limit:
            out.append(run)
            continue
        k = int(np.argmax([xs[a] - xs[b] for a, b in zip(run, run[1:])]))
        runs += [run[k + 1:], run[:k + 1]]
    return sorted(out)


def _clusters(frame: Frame, groups: list[np.ndarray], pairs: list) -> list[list[int]]:
    """Candidate group indices per cross-section, front to rear (module doc)."""
    bay = BAY_FRACTION * float(np.ptp(frame.xyz[:, 0]))
    cand = [k for k, p in enumerate(pairs) if p is not None]
    runs, current = [], [cand[0]]
    for k in cand[1:]:
        if frame.xyz[groups[current[-1]][0], 0] - frame.xyz[groups[k][0], 0] > bay:
            runs.append(current)
            current = [k]
        else:
            current.append(k)
    runs.append(current)
    out = []
    for run in runs:
        xs = [float(frame.xyz[groups[k][0], 0]) for k in run]
        out += [[run[i] for i in part] for part in _split(xs, MAX_SPAN_BAYS * bay)]
    return out


def _names(frame: Frame, sections: list[tuple[tuple[int, int], np.ndarray]]) -> list[str]:
    """Each station's name (module doc): its node set where unique, else by position."""
    sets = []
    for (i, j), _ in sections:
        prefix = [re.sub(r"\d+$", "", frame.names[n]) for n in (i, j)]
        sets.append(prefix[0] if prefix[0] == prefix[1] and prefix[0] else None)
    top = [float(frame.xyz[nodes, 2].min()) for _, nodes in sections]   # SAE z: up is -z
    n = len(sections)
    names = [f"S{k + 1} x{frame.xyz[p[0], 0] * 1e3:.0f}" for k, (p, _) in enumerate(sections)]
    names[0], names[-1] = "front bulkhead", "rear bulkhead"
    inner = range(1, n - 1)
    main = min(inner, key=lambda k: top[k], default=None)
    if main is not None and top[main] < min(top[0], top[-1]):
        names[main] = "main hoop"
        front = min(range(1, main), key=lambda k: top[k], default=None)
        if front is not None and top[front] < top[0]:
            names[front] = "front hoop"
    return [s if s is not None and sets.count(s) == 1 else names[k]
            for k, s in enumerate(sets)]


def cross_sections(frame: Frame) -> list[CrossSection]:
    """The stations of the rule (module doc), each with its cross-section, front first."""
    groups = _groups_by_x(frame)
    pairs = [_lowest_pair(frame, g) for g in groups]
    for k, end in ((0, "frontmost"), (len(groups) - 1, "rearmost")):
        if pairs[k] is None:
            x = frame.xyz[groups[k][0], 0]
            raise InputError(f"the {end} nodes (x = {x:.4g} m, the axle bulkhead) hold no "
                             "left/right mirror pair of nodes: the twist stations cannot be "
                             "derived; give them with --stations FILE (docs/own-car.md)",
                             field="stations")
    clusters = _clusters(frame, groups, pairs)
    if len(clusters) < 2:
        raise InputError("the frame has fewer than two cross-sections with a left/right "
                         "mirror pair: give the stations with --stations FILE",
                         field="stations")
    sections = []
    for c, run in enumerate(clusters):
        if c in (0, len(clusters) - 1):
            pair = pairs[run[0] if c == 0 else run[-1]]
        else:
            xyz = frame.xyz
            pair = max((pairs[k] for k in run),
                       key=lambda p: (round(xyz[p[0], 2] / MIRROR_TOL), -xyz[p[0], 1]))
        lo, hi = (float(frame.xyz[groups[k][0], 0]) for k in (run[-1], run[0]))
        inside = [g for g in groups if lo - X_TOL <= frame.xyz[g[0], 0] <= hi + X_TOL]
        sections.append((pair, np.concatenate(inside), (lo, hi)))
    names = _names(frame, [(p, nodes) for p, nodes, _ in sections])
    return [CrossSection(Station(name, frame.names[p[0]], frame.names[p[1]]), nodes,
                         float(frame.xyz[p[0], 0]), span)
            for name, (p, nodes, span) in zip(names, sections)]


def derive_stations(frame: Frame) -> tuple[Station, ...]:
    """The twist stations of the rule (module doc), front to rear."""
    return tuple(s.station for s in cross_sections(frame))


def derive_corners(frame: Frame) -> dict[str, Corner]:
    """LF, RF, LR, RR of the rule (module doc): pickups and wheel centres (m)."""
    sections = cross_sections(frame)
    front = np.concatenate([s.nodes for s in sections[:2]])
    rear = np.concatenate([s.nodes for s in sections[-2:]])
    corners = {}
    for name, group, side in (("LF", front, -1), ("RF", front, 1), ("LR", rear, -1),
                              ("RR", rear, 1)):
        ids = [int(i) for i in group if side * frame.xyz[i, 1] > MIRROR_TOL]
        if not ids:
            raise InputError(f"corner {name}: no frame node on its side of the end "
                             "cross-sections; give the corners with --stations FILE",
                             field="corners")
        xyz = frame.xyz[ids]
        centre = (float(xyz[:, 0].mean()), side * DERIVED_HALF_TRACK, float(xyz[:, 2].mean()))
        corners[name] = Corner(name, centre, tuple(frame.names[i] for i in ids))
    return corners
