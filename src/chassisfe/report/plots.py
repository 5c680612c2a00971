"""Plots (matplotlib, Agg backend: no display needed).

Fixed margins instead of ``tight_layout`` (which draws the figure once more to measure it: a
third of a plot's time), and the mode shapes as a 2D projection of the frame (one figure
reused for every mode of a model) instead of mplot3d axes: 0.05 s instead of 0.34 s a picture.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .mpl import plt
from .thesis import support

# zlib level 1: line plots compress nearly as well as at the default 6, in a third of the time
PNG = {"pil_kwargs": {"compress_level": 1}}


def twist_distribution(results, load: float, path: Path) -> None:
    """Twist angle along the chassis for several models at one load (Figs. 4.5, 4.6, 4.8)."""
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for r in results:
        k = int(np.argmin(np.abs(r.loads_n - load)))
        label = f"{r.variant} ({support(r.suspension, short=True)})"
        ax.plot(r.station_x * 1e3, r.angle_deg[:, k], "o-", label=label)
    first = results[0]
    top = ax.secondary_xaxis("top")
    top.set_xticks(first.station_x * 1e3, first.stations, fontsize=8)
    ax.set_xlabel("x along the chassis (mm, rear to front)")
    ax.set_ylabel("twist angle (deg, Eq. 4.1)")
    ax.set_title(f"{first.name}: twist distribution at Fz = {load:g} N")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.subplots_adjust(left=0.09, right=0.98, bottom=0.12, top=0.84)
    fig.savefig(path, dpi=120, **PNG)
    plt.close(fig)


def twist_against_load(result, path: Path) -> None:
    """Twist angle at each station against the applied load (Fig. 4.4)."""
    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, angles in zip(result.stations, result.angle_deg):
        ax.plot(result.loads_n, angles, "o-", ms=3, label=name)
    ax.set_xlabel("applied load Fz (N)")
    ax.set_ylabel("twist angle (deg)")
    ax.set_title(f"{result.name} ({result.variant}): twist against load")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.subplots_adjust(left=0.11, right=0.98, bottom=0.12, top=0.92)
    fig.savefig(path, dpi=120, **PNG)
    plt.close(fig)


VIEW_AZIMUTH_DEG, VIEW_ELEVATION_DEG = -130.0, 25.0


def _view(azimuth_deg: float = VIEW_AZIMUTH_DEG, elevation_deg: float = VIEW_ELEVATION_DEG):
    """(3, 2) orthographic projection onto the screen (right, up) of a camera at ``azimuth``
    about the vertical and ``elevation`` above the road, in SAE axes (z down, up is -z)."""
    a, e = np.radians(azimuth_deg), np.radians(elevation_deg)
    to_camera = np.array([np.cos(e) * np.cos(a), np.cos(e) * np.sin(a), -np.sin(e)])
    up = np.array([0.0, 0.0, -1.0])
    up = up - (up @ to_camera) * to_camera
    up /= np.linalg.norm(up)
    right = np.cross(up, to_camera)
    return np.stack([right, up], axis=1)


def mode_shape(xyz: np.ndarray, lines: np.ndarray, u: np.ndarray, title: str, path: Path,
               scale: float | None = None) -> None:
    """Undeformed (grey) and deformed (colour) frame in an iso view, z down as in SAE axes."""
    mode_shapes(xyz, lines, [(u, title, path)], scale)


def mode_shapes(xyz: np.ndarray, lines: np.ndarray, shapes, scale: float | None = None) -> None:
    """:func:`mode_shape` for each ``(u, title, path)`` of ``shapes``, on one figure: the
    frame projected in an iso view (``_view``), undeformed grey, deformed in colour, each
    mode scaled to a largest displacement of 12 % of the frame's size (or by ``scale``), with
    an x, y, z axis triad."""
    shapes = list(shapes)
    if not shapes:
        return
    P = _view()
    size = np.ptp(xyz, axis=0).max()
    fig = plt.figure(figsize=(7, 5))
    ax = fig.add_axes([0.02, 0.02, 0.96, 0.88])
    ax.set_aspect("equal")
    ax.set_axis_off()
    base = xyz @ P
    ax.plot(*_polyline(base, lines), color="0.75", lw=0.6)
    (moved_lines,) = ax.plot(*_polyline(base, lines), color="C0", lw=1.0)
    triad = [ax.annotate("", xy=(0, 0), xytext=(0, 0), arrowprops=dict(arrowstyle="->", lw=0.8),
                         annotation_clip=False)
             for _ in range(3)]
    labels = [ax.text(0, 0, f"{k}", fontsize=8, ha="center", va="center")
              for k in ("x", "y", "z (down)")]
    title_text = fig.suptitle("", fontsize=10, y=0.97)
    for u, title, path in shapes:
        k = scale if scale is not None else 0.12 * size / max(np.abs(u).max(), 1e-30)
        moved = (xyz + k * u) @ P
        moved_lines.set_data(*_polyline(moved, lines))
        both = np.vstack([base, moved])
        lo, hi = both.min(axis=0), both.max(axis=0)
        pad = 0.04 * max(hi - lo)
        ax.set_xlim(lo[0] - pad, hi[0] + pad)
        ax.set_ylim(lo[1] - pad, hi[1] + pad)
        length = 0.08 * max(hi - lo)
        origin = lo + 1.3 * length
        for axis, arrow, label in zip(np.eye(3), triad, labels):
            tip = origin + length * (axis @ P)
            arrow.xy = tuple(tip)
            arrow.set_position(tuple(origin))
            label.set_position(tuple(origin + 1.25 * length * (axis @ P)))
        title_text.set_text(title)
        fig.savefig(path, dpi=110, **PNG)
    plt.close(fig)


def _polyline(points: np.ndarray, lines: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """x and y of every segment ``lines`` (pairs of point indices) as one line broken by NaN:
    one path to draw instead of one per segment."""
    seg = np.full((len(lines), 3, 2), np.nan)
    seg[:, :2] = points[lines]
    seg = seg.reshape(-1, 2)
    return seg[:, 0], seg[:, 1]
