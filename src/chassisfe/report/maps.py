"""Load and utilisation maps for the page: the load envelope per pickup of a ``loads`` folder
(``envelope.csv``, drawn on the frame of ``geometry.json``) and the reserve factors of a
``strength`` folder as colours on the frame (``utilisation.vtk``, ``critical.csv``)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np
import plotly.graph_objects as go

from .page import VIEW_ASPECT, figure, table
from .vtk import read_vtk

ISO = np.array([1.0, -1.0, -1.0])       # SAE -> ISO display axes (x forward, y left, z up)
SCENE = {"aspectmode": "data", "xaxis": {"title": {"text": "x forward (m)"}, "nticks": 4},
         "yaxis": {"title": {"text": "y left (m)"}, "nticks": 4},
         "zaxis": {"title": {"text": "z up (m)"}, "nticks": 4},
         "domain": {"x": [0.0, 0.86], "y": [0.0, 1.0]},
         "camera": {"eye": {"x": -0.75, "y": -1.6, "z": 0.75},
                    "center": {"x": 0, "y": 0, "z": -0.08}}}
#: the 3D maps' layout: title top left, legend under it, the colour bar right of the scene
#: (its title turned along it), the modebar in the top margin: nothing on anything else
MAP_LAYOUT = {"margin": {"l": 0, "r": 10, "t": 40, "b": 0},
              "title": {"x": 0.01, "xanchor": "left"},
              "legend": {"x": 0.01, "y": 1.0, "yanchor": "top", "orientation": "h",
                         "bgcolor": "rgba(255,255,255,0.7)"}}


def colour_bar(title: str) -> dict:
    return {"title": {"text": title, "side": "right"}, "x": 0.88, "xanchor": "left",
            "len": 0.85, "y": 0.45, "yanchor": "middle", "thickness": 18}


def _rows(path: Path) -> list[dict]:
    with Path(path).open(newline="") as handle:
        return list(csv.DictReader(handle))


def _segments(xyz: np.ndarray, lines: np.ndarray, values=None):
    """x, y, z (and per-point values) of segments separated by gaps."""
    p = xyz[lines] * ISO                                  # (m, 2, 3)
    gap = np.full((len(lines), 1, 3), np.nan)
    pts = np.concatenate([p, gap], axis=1).reshape(-1, 3)
    xs = [None if np.isnan(v) else float(v) for v in pts[:, 0]]
    ys = [None if np.isnan(v) else float(v) for v in pts[:, 1]]
    zs = [None if np.isnan(v) else float(v) for v in pts[:, 2]]
    if values is None:
        return xs, ys, zs, None
    col = np.repeat(np.asarray(values, dtype=float), 3)
    return xs, ys, zs, col.tolist()


def frame_trace(geo: dict) -> go.Scatter3d:
    names = geo["frame"]["names"]
    index = {n: i for i, n in enumerate(names)}
    lines = np.array([[index[a], index[b]] for a, b in geo["frame"]["members"]])
    x, y, z, _ = _segments(np.array(geo["frame"]["xyz"]), lines)
    return go.Scatter3d(x=x, y=y, z=z, mode="lines", name="frame",
                        line={"color": "#9aa5b1", "width": 3}, hoverinfo="skip")


def loads_sections(folder: Path, geo: dict | None) -> list[tuple[str, str]]:
    env = _rows(Path(folder) / "envelope.csv")
    nodes = list(dict.fromkeys(r["node"] for r in env))
    fig = go.Figure()
    for comp, colour in (("fx", "#1f77b4"), ("fy", "#ff7f0e"), ("fz", "#2ca02c")):
        rows = [next(r for r in env if r["node"] == n and r["component"] == comp) for n in nodes]
        lo = np.array([float(r["min_n"]) for r in rows])
        hi = np.array([float(r["max_n"]) for r in rows])
        fig.add_trace(go.Bar(x=nodes, y=hi - lo, base=lo, name=comp, marker_color=colour,
                             customdata=[[r["max_case"], r["min_case"]] for r in rows],
                             hovertemplate="%{x} " + comp + ": %{base:.0f} to "
                             "%{y:.0f} N span<br>max: %{customdata[0]}<br>min: "
                             "%{customdata[1]}<extra></extra>"))
    fig.update_layout(barmode="group", yaxis_title="force on the chassis (N, SAE axes)",
                      title="load envelope over the design cases (bar: smallest to largest)",
                      height=480, margin={"t": 50},
                      xaxis={"automargin": True, "tickangle": -90})
    sections = [("Load envelope per pickup", figure(fig, "loads-envelope"))]
    if geo is not None:
        index = {n: i for i, n in enumerate(geo["frame"]["names"])}
        xyz = np.array(geo["frame"]["xyz"])
        shown = [n for n in nodes if n in index]
        peaks = [max(abs(float(r["max_n"])), abs(float(r["min_n"])))
                 for n in shown for r in env if r["node"] == n]
        peak = np.array(peaks).reshape(len(shown), -1).max(axis=1) if shown else np.zeros(0)
        p = xyz[[index[n] for n in shown]] * ISO if shown else np.zeros((0, 3))
        f3 = go.Figure([frame_trace(geo), go.Scatter3d(
            x=p[:, 0], y=p[:, 1], z=p[:, 2], mode="markers", text=shown, name="pickups",
            marker={"size": 4 + 10 * peak / max(peak.max(initial=0), 1e-9), "color": peak,
                    "colorscale": "Viridis", "colorbar": colour_bar("largest |F_i| (N)")},
            hovertemplate="%{text}: %{marker.color:.0f} N<extra></extra>")])
        f3.update_layout(scene=SCENE, **MAP_LAYOUT)
        f3.update_layout(title_text="largest force component per loaded node over the cases")
        sections.append(("Load map on the frame", figure(f3, "loads-map", aspect=VIEW_ASPECT)))
    rank = Path(folder) / "ranking.csv"
    if rank.exists():
        rows = _rows(rank)
        sections.append(("Load cases by chassis strain energy", table(
            ["case", "strain energy (J)", "largest pickup load (N)"],
            [[r["case"], f"{float(r['strain_energy_j']):.4f}",
              f"{float(r['largest_load_n']):.0f}"] for r in rows])))
    return sections


def strength_sections(folder: Path) -> list[tuple[str, str]]:
    vtk = read_vtk(Path(folder) / "utilisation.vtk")
    rf = vtk["cell_scalars"]["reserve_factor"]
    shown = np.clip(rf, 0, 3)
    x, y, z, col = _segments(vtk["xyz"], vtk["lines"], shown)
    fig = go.Figure(go.Scatter3d(
        x=x, y=y, z=z, mode="lines", name="reserve factor",
        line={"color": col, "width": 7, "cmin": 0.0, "cmax": 3.0,
              "colorscale": [[0, "#b42318"], [1 / 3, "#f79009"], [0.5, "#fedf89"],
                             [1, "#1a7f37"]],
              "colorbar": colour_bar("reserve factor (min over the strength cases, 3+ "
                                     "green)")},
        hoverinfo="skip"))
    fig.update_layout(scene=SCENE, **MAP_LAYOUT)
    fig.update_layout(title_text=f"reserve factor per tube (lowest {rf.min():.3f})")
    sections = [("Reserve factors on the frame",
                 figure(fig, "strength-map", aspect=VIEW_ASPECT))]
    crit = Path(folder) / "critical.csv"
    if crit.exists():
        rows = sorted(_rows(crit), key=lambda r: float(r["reserve_factor"]))[:20]
        sections.append(("The 20 lowest reserve factors (critical load case per member)", table(
            ["member", "group", "case", "mode", "reserve factor", "von Mises (MPa)"],
            [[r["member"], r["group"], r["case"], r["mode"], r["reserve_factor"],
              r["von_mises_mpa"]] for r in rows])))
    return sections
