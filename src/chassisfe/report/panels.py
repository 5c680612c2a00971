"""Writers of ``chassisfe panel-study`` (thesis 2.2, Figs. 2.2 and 2.3;
analyses/modal/panel_study.py).

``panel_layups.csv`` / ``.png``: each layup's thickness (mm), areal mass (kg/m^2) and
natural frequencies (Hz), grouped horizontal bars (Fig. 2.2); ``panel_cores.csv`` / ``.png``:
the same for each layup around each core thickness (mm), modes 1 and 2 against the core
(Fig. 2.3).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure

from ..analyses.modal.panel_study import CoreStudy, LayupStudy, PlateOptions
from .tables import write_csv

MM = 1e-3


def _title(options: PlateOptions) -> str:
    return (f"{options.length / MM:g} x {options.width / MM:g} mm panel, "
            f"{options.edges} edges (Quad4 FSDT)")


def write_layups(stage: Path, s: LayupStudy) -> None:
    """panel_layups.csv and panel_layups.png into ``stage``."""
    rows = [[t, h / MM, m, k + 1, f] for t, h, m, fs in
            zip(s.layups, s.thickness_m, s.areal_mass, s.frequencies_hz)
            for k, f in enumerate(fs)]
    write_csv(stage / "panel_layups.csv", ["layup", "thickness_mm", "areal_mass_kg_m2",
                                           "mode", "frequency_hz"], rows)
    fig = Figure(figsize=(7, 1.2 + 0.55 * len(s.layups)))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    n_modes = s.frequencies_hz.shape[1]
    height = 0.8 / n_modes
    y = np.arange(len(s.layups))
    for k in range(n_modes):  # grouped horizontal bars, layups on the y-axis (Fig. 2.2)
        ax.barh(y + (k - (n_modes - 1) / 2) * height, s.frequencies_hz[:, k], height,
                label=f"mode {k + 1}")
    ax.set_yticks(y, s.layups)
    ax.invert_yaxis()
    ax.set_xlabel("natural frequency (Hz)")
    ax.set_title(_title(s.options), fontsize="medium")
    ax.legend(fontsize="small")
    fig.tight_layout()
    fig.savefig(stage / "panel_layups.png", dpi=120)


def write_cores(stage: Path, s: CoreStudy) -> None:
    """panel_cores.csv and panel_cores.png into ``stage``."""
    rows = [[t, c, stack, h / MM, m, k + 1, f]
            for t, stacks, hs, ms, fss in zip(s.layups, s.stacks, s.thickness_m, s.areal_mass,
                                              s.frequencies_hz)
            for c, stack, h, m, fs in zip(s.cores_mm, stacks, hs, ms, fss)
            for k, f in enumerate(fs)]
    write_csv(stage / "panel_cores.csv", ["layup", "core_mm", "stack", "thickness_mm",
                                          "areal_mass_kg_m2", "mode", "frequency_hz"], rows)
    fig = Figure(figsize=(7, 4.5))
    FigureCanvasAgg(fig)
    ax = fig.add_subplot()
    for i, layup in enumerate(s.layups):  # mode 1 solid, mode 2 dashed, one colour a layup
        ax.plot(s.cores_mm, s.frequencies_hz[i, :, 0], "o-", color=f"C{i % 10}", label=layup)
        if s.frequencies_hz.shape[2] > 1:
            ax.plot(s.cores_mm, s.frequencies_hz[i, :, 1], "s--", color=f"C{i % 10}", ms=4)
    ax.set_xlabel("core thickness (mm)")
    ax.set_ylabel("natural frequency (Hz): mode 1 solid, mode 2 dashed")
    ax.set_title(_title(s.options), fontsize="medium")
    ax.legend(fontsize="small", title="plies around the core")
    fig.tight_layout()
    fig.savefig(stage / "panel_cores.png", dpi=120)
