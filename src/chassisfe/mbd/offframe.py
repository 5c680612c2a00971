"""Pickups off the frame's nodes (docs/hardpoints.md) in the multibody chassis.

The FE ties such a pickup to its tube by the beam's interpolation, or to a frame node by a
rigid bracket; its node is then a slave of that tie and is not a node of the condensed chassis
the multibody model reduces. Here the connector end is anchored instead to the frame node it
holds on to (the bracket's node, or the nearer end of its tube: the rule of
``io.bare_frame.table_corners``): its marker is a rigid marker on that node's neighbourhood,
offset to the pickup's own position (``Layout.anchor`` and ``FlexibleMount.rigid_marker``).
The records and load cases still name the pickup's own node (``Layout.pickup``): its force
acts at its position, and the FE chassis passes it on to the tube through the same tie.
That is a rigid offset from the nearer tube end rather than the tube's interpolation: the
local bending of the tube between its nodes under the pickup is left out.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from ..model.suspension import Suspension
from .bodies import Layout


def anchor_off_frame_pickups(layout: Layout, suspension: Suspension,
                             frame_xyz: Callable[[str], np.ndarray]) -> dict[str, str]:
    """Anchor each off-frame pickup a connector names to its frame node (module doc); the
    frame node joins the layout (owner and position, ``frame_xyz(name)``), since the
    connector's markers and records name it; returns pickup -> frame node."""
    out = {}
    for corner in suspension.corners:
        for name, (_, how) in corner.off_frame_points().items():
            if name not in layout.owner:
                continue
            node = how.node if how.kind == "bracket" else (how.a if how.xi <= 0.5 else how.b)
            layout.off_frame[name] = node
            layout.owner.setdefault(node, layout.owner[name])
            layout.xyz.setdefault(node, np.asarray(frame_xyz(node), dtype=float))
            out[name] = node
    return out
