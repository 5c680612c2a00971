"""The report page of a ``chassisfe correlate`` folder (docs/testdata.md, docs/report.md): per
channel the measured curve against the simulated ones (before and after a calibration),
overlaid on the compared window after the common processing and alignment, in the channel's
display unit under the map's name; the metrics table with the pass/fail of each channel; the
lag found, the window, the processing; the fit's parameters with their 95 % intervals. Built
from the folder's ``overlays.json`` and ``summary.json`` (``chassisfe report DIR`` rebuilds
it). A page of its own (``report/page.py``), not a section of the other commands' report."""

from __future__ import annotations

import html
import json
from pathlib import Path

import plotly.graph_objects as go

from .page import figure, fmt, table, write_page

COLOURS = {"model": "#1f77b4", "before": "#ff7f0e", "after": "#1f77b4"}


def _metric_rows(comparisons: dict) -> tuple[list[list], list[list[str]]]:
    rows, classes = [], []
    for tag, c in comparisons.items():
        for n, d in c["metrics"].items():
            verdict = {True: "pass", False: "FAIL", None: "-"}[d.get("pass")]
            rows.append([tag, n, d["quantity"], d["units"], fmt(d["rms"], ".4g"),
                         fmt(d["mean_error"], ".4g"),
                         fmt(d["nrmse"], ".3f") if d["varies"] else "constant",
                         fmt(d["r2"], ".3f") if d["varies"] else "-",
                         f"{fmt(d['peak_measured'], '.4g')} / {fmt(d['peak_simulated'], '.4g')}"
                         f" ({d['peak_kind']})", fmt(d["peak_error"], ".4g"),
                         fmt(d["lag_ms"], ".2f"), verdict])
            classes.append([""] * 11 + [{"pass": "diff-pos", "FAIL": "diff-neg"}.get(verdict,
                                                                                      "")])
    return rows, classes


def _calibration(cal: dict) -> str:
    rows = []
    for n, p in cal["parameters"].items():
        rows.append([n, p["units"], f"{p['nominal']:.6g}", f"{p['fitted']:.6g}",
                     fmt(p.get("change_percent"), "+.2f"), f"{p['std_error']:.3g}",
                     f"{p['ci95'][0]:.6g} .. {p['ci95'][1]:.6g}"])
    body = table(["parameter", "units", "nominal", "fitted", "change %", "std error",
                  "95 % interval"], rows)
    return body + (f'<p class="note">{cal["evaluations"]} evaluations; residual sigma '
                   f'{cal["residual_sigma"]:.4g} (in measured standard deviations); '
                   f'{cal["effective_dof"]:.0f} effective degrees of freedom; lag before '
                   f'{cal["lag_before_s"]:.4f} s, after {cal["lag_after_s"]:.4f} s. '
                   f'{html.escape(str(cal.get("message", "")))}</p>')


def build_correlation_page(folder: Path) -> Path:
    """``folder/report.html`` of a correlate folder (module docstring)."""
    folder = Path(folder)
    curves = json.loads((folder / "overlays.json").read_text())
    summary = json.loads((folder / "summary.json").read_text())
    comparisons = summary.get("comparisons", {})
    first = next(iter(curves.values()))
    sections = []
    lags = "; ".join(f"{tag}: lag {c['lag_s']:.4f} s (log time = model time + lag), window "
                     f"{c['window_s'][0]:.3f}-{c['window_s'][1]:.3f} s of model time"
                     for tag, c in curves.items())
    intro = (f"<p>Log <code>{html.escape(str(summary.get('log', '')))}</code> "
             f"({html.escape(str(summary.get('format', '')))}), test "
             f"{html.escape(str(summary.get('test', '')))}; {html.escape(lags)}.</p>")
    ignored = summary.get("ignored_channels") or {}
    if ignored:
        intro += (f'<p class="note">Not in the channel map, not read: '
                  f'{html.escape(", ".join(ignored))}.</p>')
    if summary.get("processing"):
        p = summary["processing"]
        intro += (f'<p class="note">Both sides resampled to {p["rate_hz"]:g} Hz and low-passed '
                  f'at {p["cutoff_hz"]:g} Hz (Butterworth order {p["order"]}, zero phase). '
                  "NRMSE and R² only where the measured signal varies; the peak error compares "
                  "extremes of the same sign.</p>")
    rows, classes = _metric_rows(comparisons)
    sections.append(("Metrics", intro + table(
        ["comparison", "channel", "quantity", "units", "RMS", "mean error", "NRMSE", "R²",
         "peak measured / simulated", "peak error", "lag (ms)", "tolerance"], rows,
        classes)))
    if summary.get("calibration"):
        sections.append(("Calibration", _calibration(summary["calibration"])))
    for k, (n, ch) in enumerate(first["channels"].items()):
        fig = go.Figure()
        fig.add_trace(go.Scatter(x=first["time"], y=ch["measured"], name="measured",
                                 line=dict(color="black", width=1.5)))
        for tag, c in curves.items():
            if n in c["channels"]:
                d = comparisons.get(tag, {}).get("metrics", {}).get(n, {})
                r2 = f", R² {d['r2']:.3f}" if d.get("r2") is not None else ""
                fig.add_trace(go.Scatter(x=c["time"], y=c["channels"][n]["simulated"],
                                         name=f"simulated, {tag}{r2}",
                                         line=dict(color=COLOURS.get(tag), width=1.2,
                                                   dash="dot" if tag == "before" else None)))
        fig.update_layout(xaxis_title="model time (s)", yaxis_title=f"{n} ({ch['units']})",
                          margin=dict(l=60, r=20, t=30, b=40),
                          legend=dict(orientation="h", y=1.12))
        sections.append((f"{n} ({ch['quantity']})",
                         figure(fig, f"overlay{k}", height=360)))
    title = f"chassisfe correlate: {summary.get('vehicle', folder.name)}"
    note = ("Measured against simulated, built from overlays.json and summary.json of this "
            "folder; <code>chassisfe report DIR</code> rebuilds it.")
    return write_page(folder / "report.html", title, sections, note)
