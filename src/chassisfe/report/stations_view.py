"""The twist stations in ``chassisfe check``'s 3D picture: at each station a translucent plane
over the frame's cross-section there, the line between its left/right pair, and its name."""

from __future__ import annotations

import numpy as np
from mpl_toolkits.mplot3d.art3d import Poly3DCollection

from ..model.vehicle import Vehicle

SECTION_TOL = 0.01     # m: frame nodes this close to the station's x outline its plane
COLOUR = "goldenrod"       # not one of report/check.py's link colours


def station_planes(vehicle: Vehicle) -> list[tuple[str, np.ndarray, np.ndarray]]:
    """(name, the pair's two points, the plane's four corners) of each station, front to
    rear: the plane at the pair's mean x, over the y and z extent of the frame's nodes
    within ``SECTION_TOL`` of it (and the pair)."""
    frame = vehicle.frame
    out = []
    for s in vehicle.stations:
        pair = np.array([frame.position(s.left), frame.position(s.right)])
        x = float(pair[:, 0].mean())
        near = frame.xyz[np.abs(frame.xyz[:, 0] - x) <= SECTION_TOL]
        pts = np.vstack([near, pair])
        half = float(np.abs(pts[:, 1]).max())
        z0, z1 = float(pts[:, 2].min()), float(pts[:, 2].max())
        plane = np.array([[x, -half, z0], [x, half, z0], [x, half, z1], [x, -half, z1]])
        out.append((s.name, pair, plane))
    return out


def draw_stations(ax, vehicle: Vehicle) -> None:
    """Draw :func:`station_planes` on a 3D axes (one legend entry, ``twist station``)."""
    for k, (name, pair, plane) in enumerate(station_planes(vehicle)):
        ax.add_collection3d(Poly3DCollection([plane], facecolor=COLOUR, alpha=0.08,
                                             edgecolor=COLOUR, linewidth=0.3))
        ax.plot(*pair.T, color=COLOUR, lw=2.2, label="twist station" if k == 0 else None)
        top = plane[2]                                   # z1 is the lowest: SAE z down
        ax.text(top[0], 0.0, plane[:, 2].min(), name, fontsize=6, color="darkgoldenrod",
                ha="center")
