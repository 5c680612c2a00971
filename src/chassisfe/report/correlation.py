"""Writers of a correlation (docs/testdata.md): the metrics in engineering units under the
channel names of the map (strains in microstrain, travel in mm, rates in deg/s, accelerations
in g, speeds in km/h: ``model/testlog.DISPLAY``), overlay plots of measured against simulated
per channel, the overlays' data for the report page (``overlays.json``), and logs in MoTeC
i2's CSV export layout (for synthetic measurements; the layout ``io/logger_csv.py`` reads)."""

from __future__ import annotations

import csv
import json
import math
from pathlib import Path

import numpy as np

from ..io.logger_csv import si
from ..model.testlog import DISPLAY
from .mpl import plt

#: the columns of metrics.csv (values in the channel's display unit; NRMSE and R^2 blank
#: where the signal does not vary)
COLUMNS = ("rms", "mean_error", "nrmse", "r2", "peak_measured", "peak_simulated",
           "peak_error", "peak_kind", "lag_ms", "varies", "pass")


def _num(v):
    return None if v is None or (isinstance(v, float) and not math.isfinite(v)) else v


def display_metrics(cmp, n: str) -> dict:
    """One channel's metrics in its display unit (module docstring); ``pass``: True, False or
    None (no tolerance, or none of its checks applies)."""
    m = cmp.metrics[n]
    unit, f = DISPLAY.get(cmp.quantities.get(n, ""), (cmp.units[n], 1.0))
    v = cmp.verdicts.get(n)
    out = {"quantity": cmp.labels[n], "units": unit,
           "rms": m["rms_error"] * f, "mean_error": m["mean_error"] * f,
           "nrmse": _num(m["nrms"]), "r2": _num(m["r2"]),
           "peak_measured": m["peak_measured"] * f, "peak_simulated": m["peak_simulated"] * f,
           "peak_error": m["peak_error"] * f, "peak_kind": m["peak_kind"],
           "lag_ms": m["lag_s"] * 1e3, "varies": m["varies"],
           "pass": None if v is None else v["pass"]}
    if v is not None:
        out["checks"] = v["checks"]
    return out


def summary_of(comparisons: dict) -> dict:
    """summary.json's ``comparisons``: per comparison the lag found, the compared window
    (model time) and every channel's display metrics."""
    return {tag: {"lag_s": c.lag, "window_s": list(c.window),
                  "metrics": {n: display_metrics(c, n) for n in c.metrics},
                  "not_simulated": c.not_simulated}
            for tag, c in comparisons.items()}


def write_overlay_data(comparisons: dict, path: Path) -> Path:
    """The processed, aligned curves in display units (model time), for the report page."""
    data = {}
    for tag, c in comparisons.items():
        chans = {}
        for n in c.metrics:
            unit, f = DISPLAY.get(c.quantities.get(n, ""), (c.units[n], 1.0))
            chans[n] = {"units": unit, "quantity": c.labels[n],
                        "measured": [float(f"{x * f:.6g}") for x in c.measured[n]],
                        "simulated": [float(f"{x * f:.6g}") for x in c.simulated[n]]}
        data[tag] = {"lag_s": c.lag, "window_s": list(c.window),
                     "time": [float(f"{t:.6g}") for t in c.time], "channels": chans}
    Path(path).write_text(json.dumps(data, separators=(",", ":")))
    return Path(path)


def write_motec_csv(path: Path, time: np.ndarray, channels: dict[str, tuple[str, np.ndarray]],
                    meta: dict | None = None, precision: int | None = None,
                    written: dict[str, tuple[str, np.ndarray]] | None = None) -> Path:
    """``channels``: name -> (unit as the file spells it, values in SI); written in that unit,
    every cell quoted, with MoTeC's metadata rows, the names row, the units row. ``written``:
    more channels whose values are already in their unit (a temperature in C, a count);
    ``precision``: significant digits of the samples (None: full precision)."""
    meta = {"Venue": "", "Vehicle": "", "Driver": "", "Device": "", "Comment": "",
            "Log Date": "", "Log Time": "", **(meta or {})}
    rate = 1.0 / float(np.median(np.diff(time)))
    rows = [["Format", "MoTeC CSV File", "", "", "Workbook", ""],
            ["Venue", meta["Venue"], "", "", "Worksheet", ""],
            ["Vehicle", meta["Vehicle"], "", "", "Vehicle Desc", ""],
            ["Driver", meta["Driver"], "", "", "Engine ID", ""],
            ["Device", meta["Device"]],
            ["Comment", meta["Comment"], "", "", "Session", ""],
            ["Log Date", meta["Log Date"], "", "", "Origin Time", "0.000", "s"],
            ["Log Time", meta["Log Time"], "", "", "Start Time", f"{time[0]:.3f}", "s"],
            ["Sample Rate", f"{rate:.3f}", "Hz", "", "End Time", f"{time[-1]:.3f}", "s"],
            ["Duration", f"{time[-1] - time[0]:.3f}", "s", "", "Start Distance", "0", "m"],
            ["Range", "entire outing"], ["Beacon Markers", ""], ["Segment Times", ""], [], []]
    written = written or {}
    names = ["Time"] + list(channels) + list(written)
    units = ["s"] + [u for u, _ in channels.values()] + [u for u, _ in written.values()]
    rows += [names, units, [], []]
    cols = ([time] + [v / si(u)[0] for u, v in channels.values()]
            + [np.asarray(v, float) for _, v in written.values()])

    def cell(v: float, k: int) -> str:
        if precision is None:
            return repr(float(v))
        if k == 0:
            return f"{v:.6f}"
        return f"{v:.{precision}g}"

    for row in np.column_stack(cols):
        rows.append([cell(v, k) for k, v in enumerate(row)])
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh, quoting=csv.QUOTE_ALL)
        for r in rows:
            w.writerow(r)
    return Path(path)


def write_metrics(comparisons: dict, path: Path) -> Path:
    """One row per channel and comparison (before, after calibration), in display units."""
    with open(path, "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["comparison", "channel", "quantity", "units", *COLUMNS])
        for tag, cmp in comparisons.items():
            for n in cmp.metrics:
                d = display_metrics(cmp, n)
                w.writerow([tag, n, d["quantity"], d["units"], *(
                    "" if d[k] is None else (f"{d[k]:.6g}" if isinstance(d[k], float) else
                                             d[k]) for k in COLUMNS)])
    return Path(path)


def _verdict_text(d: dict) -> str:
    return {True: ", PASS", False: ", FAIL", None: ""}[d["pass"]]


def metric_text(d: dict) -> str:
    """The short line of a channel's metrics (plots, console)."""
    u = d["units"]
    if d["varies"]:
        head = f"R² {d['r2']:.3f}, NRMSE {d['nrmse']:.3f}"
    else:
        head = f"constant: mean error {d['mean_error']:.4g} {u}"
    return (f"{head}, RMS {d['rms']:.4g} {u}, peak error ({d['peak_kind']}) "
            f"{d['peak_error']:.4g} {u}" + _verdict_text(d))


def plot_overlays(comparisons: dict, folder: Path, title: str = "") -> list[Path]:
    """One figure per channel: the measured channel and every comparison's simulation, on
    model time, after the common processing and alignment, in the channel's display unit."""
    folder = Path(folder)
    first = next(iter(comparisons.values()))
    out = []
    for n in first.metrics:
        d0 = display_metrics(first, n)
        f = DISPLAY.get(first.quantities.get(n, ""), (first.units[n], 1.0))[1]
        fig, ax = plt.subplots(figsize=(8, 3.8))
        ax.plot(first.time, first.measured[n] * f, "k-", lw=1.2, label="measured")
        for tag, cmp in comparisons.items():
            d = display_metrics(cmp, n)
            ax.plot(cmp.time, cmp.simulated[n] * f, lw=1.0,
                    label=f"simulated, {tag} (lag {cmp.lag:.4f} s): {metric_text(d)}")
        ax.set_xlabel("model time (s); log time = model time + lag")
        ax.set_ylabel(f"{n} ({d0['units']})")
        ax.set_title(f"{title}{': ' if title else ''}{n} ({d0['quantity']})", fontsize=10)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=7)
        fig.tight_layout()
        name = "".join(ch if ch.isalnum() else "_" for ch in n).strip("_")
        path = folder / f"overlay_{name}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        out.append(path)
    return out
