"""A corner's rigid spider (the twist's load spreader, fe/coupling.py): its chassis pickups must
not lie on one line, or the distributing coupling cannot carry the wheel's moment.

:func:`collinear` is the test (a stricter form of the coupling's own: every pickup within
``COLLINEAR_TOL`` of the span of the line through the two farthest apart); :func:`spread`
adds, to a corner whose pickups are collinear, the frame node nearest to them that lies off
their line (on the corner's side of the car), as ``chassisfe new`` does.
"""

from __future__ import annotations

import numpy as np

COLLINEAR_TOL = 1e-4     # relative to the pickups' span: within it, a pickup is on the line
OFF_LINE = 0.1           # a node added by spread() lies this share of the span off the line


def _off_line(xyz: np.ndarray, points: np.ndarray) -> tuple[np.ndarray, float]:
    """Distances of ``points`` from the line through the two farthest apart of ``xyz``, and
    that span."""
    d = np.linalg.norm(xyz[:, None] - xyz[None], axis=-1)
    i, j = np.unravel_index(int(np.argmax(d)), d.shape)
    span = float(d[i, j])
    if span == 0.0:
        return np.zeros(len(points)), 0.0
    e = (xyz[j] - xyz[i]) / span
    r = points - xyz[i]
    return np.linalg.norm(r - np.outer(r @ e, e), axis=1), span


def collinear(xyz) -> bool:
    """Whether points (n, 3) lie on one line (fewer than three, or all within
    ``COLLINEAR_TOL`` x span of it)."""
    xyz = np.asarray(xyz, float).reshape(-1, 3)
    if len(xyz) < 3:
        return True
    off, span = _off_line(xyz, xyz)
    return span == 0.0 or float(off.max()) <= COLLINEAR_TOL * span


def spread(pickups: tuple[str, ...], names, xyz, side: int) -> tuple[str, ...]:
    """``pickups`` as they are if not collinear, else with the frame node nearest to their
    centroid that lies at least ``OFF_LINE`` x span off their line, on the corner's ``side``
    (y sign; centreline nodes count for both) added. ``names``/``xyz`` are the frame's
    nodes. Unchanged if there is no such node (the reader then names the corner)."""
    names = list(names)
    xyz = np.asarray(xyz, float)
    own = xyz[[names.index(p) for p in pickups]]
    if not collinear(own):
        return tuple(pickups)
    if len(own) < 2 or _off_line(own, own)[1] == 0.0:
        return tuple(pickups)
    off, span = _off_line(own, xyz)
    centre = own.mean(axis=0)
    ok = (off >= OFF_LINE * span) & (side * xyz[:, 1] >= 0.0)
    if not ok.any():
        return tuple(pickups)
    far = np.where(ok, np.linalg.norm(xyz - centre, axis=1), np.inf)
    return tuple(pickups) + (names[int(np.argmin(far))],)
