"""The history plots under a manoeuvre's playback (report/playback.py), from ``history.nc``:
springs, tyre loads, roll and pitch, the front and the rear pickups' forces over one shared
time axis, each subplot with its own legend; and the manoeuvre's event window they open on
(the whole run a click away on the page)."""

from __future__ import annotations

import numpy as np
import plotly.graph_objects as go
from plotly.subplots import make_subplots

POINTS = 3000           # samples of the plots (history.nc keeps every step)


def decimate(n: int, most: int) -> np.ndarray:
    return np.unique(np.round(np.linspace(0, n - 1, min(n, most))).astype(int))


def event_window(ds, summary: dict) -> tuple[float, float, str] | None:
    """The manoeuvre's interesting window (s) and its name: the bump's strike (the first axle's
    bump 0.05 s ahead to 0.25 s after the last's), a turn's or braking's steady part
    (``summary``'s steady window), else from the start of the manoeuvre's own action (turn,
    brake, launch, steer) to the end; None if nothing says (the whole run then)."""
    t = ds["time"].values
    end = float(t[-1])
    a = ds.attrs
    if "front_bump_start_s" in a:
        starts = [float(a[k]) for k in ("front_bump_start_s", "rear_bump_start_s") if k in a]
        length = float(a.get("bump_length_m", 0.0)) / max(float(a.get("speed_m_per_s", 1.0)),
                                                          1e-9)
        t0, t1 = min(starts) - 0.05, min(end, max(starts) + length + 0.25)
        name = "the bump strike"
    else:
        steady = summary.get("steady_window_s") or (summary.get("steady_chassis") or {}).get(
            "window_s")
        start = next((float(a[k]) for k in ("turn_start_s", "brake_start_s", "launch_start_s",
                                            "steer_start_s") if k in a), None)
        if steady:
            w0, w1 = float(steady[0]), float(steady[1])
            pad = 0.05 * (w1 - w0)
            t0, t1, name = w0 - pad, min(end, w1 + pad), "the steady part"
        elif start is not None:
            t0, t1, name = start - 0.1, end, "the manoeuvre"
        else:
            return None
    t0 = max(t0, float(t[0]))
    if not t1 > t0 or (t1 - t0) > 0.9 * (end - float(t[0])):
        return None
    return t0, t1, name


def _pickup_axles(pickups: list[str], geo: dict | None) -> dict[str, str]:
    """front or rear per pickup: by its frame node's x against the middle of the wheelbase
    (geometry.json), else by the first letter of its name (F..., R...)."""
    out = {}
    names, xyz, mid = [], None, None
    if geo and geo.get("corners"):
        names = geo["frame"]["names"]
        xyz = np.array(geo["frame"]["xyz"])
        mid = float(np.mean([c["wheel_centre"][0] for c in geo["corners"].values()]))
    index = {n: i for i, n in enumerate(names)}
    for p in pickups:
        if p in index and xyz is not None and mid is not None:   # xyz and mid: set together
            out[p] = "front" if xyz[index[p], 0] > mid else "rear"
        else:
            out[p] = "rear" if p.upper().startswith("R") else "front"
    return out


#: one legend per subplot, beside it; the right margin they sit in (px)
LEGEND_MARGIN = 170
#: the pickups' colours: one per pickup of an axle (plotly's Dark24)
PALETTE = ("#2E91E5", "#E15F99", "#1CA71C", "#FB0D0D", "#DA16FF", "#222A2A", "#B68100",
           "#750D86", "#EB663B", "#511CFB", "#00A08B", "#FB00D1", "#FC0080", "#B2828D",
           "#6C7C32", "#778AAE", "#862A16", "#A777F1", "#620042", "#1616A7", "#DA60CA",
           "#6C4516", "#0D2A63", "#AF0038")


def history_figure(ds, geo: dict | None = None, window=None) -> go.Figure:
    """Springs, tyre loads, roll and pitch, and the front and rear pickups' forces over time
    (one shared time axis), each subplot with its own legend beside it; the time axis opens
    on ``window`` ((t0, t1, name): the event), the whole run a click away (the page's
    buttons, or double-click)."""
    t = ds["time"].values
    k = decimate(len(t), POINTS)
    corners = [str(c) for c in ds["corner"].values]
    wheels = "tyre_fz" in ds
    pickups = [str(p) for p in ds["pickup"].values]
    axle = _pickup_axles(pickups, geo)
    rows = ["spring length change (mm, extension +)",
            "tyre load (N" + (", F_z road on tyre)" if wheels else ", connector compression +)"),
            "roll, pitch (deg)", "|pickup force|, front (N)", "|pickup force|, rear (N)"]
    fig = make_subplots(rows=5, cols=1, shared_xaxes=True, vertical_spacing=0.035,
                        subplot_titles=rows, row_heights=[0.17, 0.17, 0.14, 0.26, 0.26])
    colours = ["#1f77b4", "#ff7f0e", "#2ca02c", "#d62728"]
    for j, c in enumerate(corners):
        fig.add_trace(go.Scatter(x=t[k], y=1e3 * ds["spring_dl"].values[k, j], name=c,
                                 legend="legend", line={"color": colours[j % 4]}), 1, 1)
        load = (-ds["tyre_fz"].values[k, j] if wheels else -ds["tyre_force"].values[k, j])
        fig.add_trace(go.Scatter(x=t[k], y=load, name=c, legend="legend2",
                                 line={"color": colours[j % 4]}), 2, 1)
    fig.add_trace(go.Scatter(x=t[k], y=np.degrees(ds["roll"].values[k]), legend="legend3",
                             name="roll (+ right side down)", line={"color": "#9467bd"}), 3, 1)
    fig.add_trace(go.Scatter(x=t[k], y=np.degrees(ds["pitch"].values[k]), legend="legend3",
                             name="pitch (+ nose up)", line={"color": "#8c564b"}), 3, 1)
    mag = np.linalg.norm(ds["pickup_force"].values[k], axis=2)
    count = {"front": 0, "rear": 0}
    for j, p in enumerate(pickups):
        row = 4 if axle[p] == "front" else 5
        colour = PALETTE[count[axle[p]] % len(PALETTE)]
        count[axle[p]] += 1
        fig.add_trace(go.Scatter(x=t[k], y=mag[:, j], name=p, legend=f"legend{row}",
                                 line={"width": 1.2, "color": colour}), row, 1)
    at = window[0] if window else t[0]
    for r in range(1, 6):
        axis = "x" if r == 1 else f"x{r}"
        fig.add_shape(type="line", xref=axis, yref=f"y{'' if r == 1 else r} domain",
                      x0=at, x1=at, y0=0, y1=1, line={"color": "black", "width": 1.5})
    fig.update_xaxes(title_text="time (s)", row=5, col=1)
    if window:
        fig.update_xaxes(range=[window[0], window[1]], autorange=False)
    legends = {}
    for r in range(1, 6):
        domain = fig.get_subplot(r, 1).yaxis.domain
        legends["legend" if r == 1 else f"legend{r}"] = {
            "x": 1.01, "xanchor": "left", "y": domain[1], "yanchor": "top",
            "font": {"size": 10}, "tracegroupgap": 0}
    fig.update_layout(height=1250, margin={"t": 40, "l": 60, "r": LEGEND_MARGIN, "b": 40},
                      hovermode="x", **legends)
    return fig


