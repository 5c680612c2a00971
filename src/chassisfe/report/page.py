"""The one self-contained HTML page of an output folder: plotly.js inline, once (no CDN, no
server: the file opens from disk offline), the page's own player script (``player.js``: the
figures, the mode animations and the manoeuvre playback, built in the browser from compact
data), tables and figures in sections.

Fast to open: the text and tables come first and paint before any script runs; plotly.js and
the player come last in the body, and the player draws the figures (each a JSON island, not
an inline script): those in view and the 2D ones at once, one at a time, a 3D (WebGL) view
when the reader scrolls near it (player.js ``start``). Large arrays
travel as base64 of little-endian float32, int16 or int8 (a mode shape, int8 scaled to its
largest component): one shape per mode, whose phases the player computes.
"""

from __future__ import annotations

import base64
import html
import json
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
from plotly.offline import get_plotlyjs

PLAYER_JS = Path(__file__).with_name("player.js")

STYLE = """
body{font-family:system-ui,sans-serif;max-width:1200px;margin:1.5em auto;padding:0 1em;
color:#222}
h1{font-size:1.6em}h2{border-bottom:1px solid #ccc;padding-bottom:.2em;margin-top:1.8em}
table{border-collapse:collapse;margin:.8em 0;font-size:.9em}
td,th{border:1px solid #bbb;padding:3px 8px;text-align:right}th{background:#eee}
td:first-child,th:first-child{text-align:left}
.diff-pos{color:#1a7f37}.diff-neg{color:#b42318}.not-comparable{color:#777;font-style:italic}.note{color:#555;font-size:.9em}
.controls{margin:.4em 0}.controls button{margin-right:.3em}.controls select{max-width:100%}
.info{font-size:.9em;color:#333;margin:.3em 0}
button.active{font-weight:bold}
.player{margin:.2em 0 1.2em;padding:0 1.5em}
.player .buttons{display:flex;gap:.4em;align-items:center;margin-bottom:.2em}
.player .now{font-variant-numeric:tabular-nums;margin-left:.8em;font-size:.95em}
.player .track{position:relative;padding-bottom:1.5em}
.player input[type=range]{width:100%;margin:0;display:block}
.player .ticks{position:absolute;left:8px;right:8px;top:1.4em;height:1.2em;font-size:.8em;
color:#555}
.player .ticks span{position:absolute;transform:translateX(-50%);white-space:nowrap}
.cf-plot{width:100%}
"""


def f32(a) -> str:
    return base64.b64encode(np.ascontiguousarray(a, dtype="<f4").tobytes()).decode()


def i8(a) -> tuple[str, float]:
    """``a`` scaled to int8 by its largest magnitude: (base64, that magnitude). For a shape
    drawn to a set size (a mode): the step is 1/254 of its largest component, below a pixel
    at the page's 3D views (0.8 mm at a 2.5 m frame's 0.2 m amplitude; a pixel is ~2 mm)."""
    a = np.asarray(a, dtype=float)
    peak = float(np.max(np.abs(a))) if a.size else 0.0
    q = np.round(a / peak * 127) if peak > 0 else np.zeros_like(a)
    return base64.b64encode(q.astype("i1").tobytes()).decode(), peak


def data_block(key: str, data: dict) -> str:
    """A JSON island the player reads (``</`` escaped so it cannot close the script)."""
    text = json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")
    return f'<script type="application/json" id="{html.escape(key)}">{text}</script>'


#: trace types drawn with WebGL: the player draws such a figure when it comes near the view
GL_TRACES = {"scatter3d", "mesh3d", "surface", "cone", "streamtube", "volume", "isosurface",
             "scattergl"}


def figure(fig: go.Figure, div_id: str, height: int | None = None,
           aspect: float | None = None) -> str:
    """A plotly figure as a <div> the player draws (player.js ``drawFigure``) from its JSON
    island (plotly.js comes once, at the end of the page). ``aspect`` (width / height): the
    plot keeps that shape at any page width (a 3D view then frames its model the same way),
    instead of a fixed ``height`` (px)."""
    if height:
        fig.update_layout(height=height)
    if aspect:
        fig.update_layout(height=None, autosize=True)
        style = f"aspect-ratio:{aspect:g}"
    else:
        style = f"height:{int(fig.layout.height or 450)}px"
    spec = json.loads(fig.to_json())
    spec["config"] = {"displaylogo": False, "responsive": True}
    text = json.dumps(spec, separators=(",", ":")).replace("</", "<\\/")
    gl = any(t.get("type") in GL_TRACES for t in spec["data"])
    return (f'<div id="{html.escape(div_id)}" class="cf-plot" data-kind="figure" '
            f'data-gl="{int(gl)}" style="{style}"></div>'
            f'<script type="application/json" id="{html.escape(div_id)}-fig">{text}</script>')


#: the shape (width / height) of the 3D views
VIEW_ASPECT = 1.9


def table(header: list[str], rows: list[list], classes: list[list[str]] | None = None) -> str:
    head = "".join(f"<th>{html.escape(str(h))}</th>" for h in header)
    body = []
    for r, row in enumerate(rows):
        cells = []
        for c, v in enumerate(row):
            cls = classes[r][c] if classes and classes[r][c] else ""
            attr = f' class="{cls}"' if cls else ""
            cells.append(f"<td{attr}>{html.escape(str(v))}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    return f"<table><thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"


def write_page(path: Path, title: str, sections: list[tuple[str, str]],
               note: str = "") -> Path:
    """``sections``: (heading, html body). plotly.js and player.js inline: one file."""
    parts = [f"<h1>{html.escape(title)}</h1>"]
    if note:
        parts.append(f'<p class="note">{note}</p>')
    toc = "".join(f'<li><a href="#s{k}">{html.escape(h)}</a></li>'
                  for k, (h, _) in enumerate(sections))
    parts.append(f"<ul>{toc}</ul>")
    for k, (heading, body) in enumerate(sections):
        parts.append(f'<h2 id="s{k}">{html.escape(heading)}</h2>{body}')
    page = ("<!doctype html><html><head><meta charset='utf-8'><title>"
            f"{html.escape(title)}</title><style>{STYLE}</style></head><body>"
            + "\n".join(parts)
            + f"\n<script>{get_plotlyjs()}</script><script>{PLAYER_JS.read_text()}</script>"
            "<script>chassisfe.start();</script></body></html>\n")
    Path(path).write_text(page)
    return Path(path)


def compare_cell(ours: float | None, ref: float | None) -> tuple[str, str]:
    """The difference of ours to the thesis in percent, and its colour class."""
    if ours is None or ref is None or not np.isfinite(ours):
        return "-", ""
    d = 100.0 * (ours - ref) / ref
    return f"{d:+.1f} %", "diff-pos" if abs(d) <= 10 else "diff-neg"


def fmt(v, spec: str = ".1f") -> str:
    return "N/A" if v is None or (isinstance(v, float) and not np.isfinite(v)) else \
        format(v, spec)
