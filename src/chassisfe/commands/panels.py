"""``chassisfe panel-study``: natural frequencies of a floor-like sandwich panel against its
layup and its core thickness (thesis 2.2, Figs. 2.2 and 2.3; analyses/modal/panel_study.py).

Writes ``panel_layups.csv`` / ``.png`` (Fig. 2.2), ``panel_cores.csv`` / ``.png``
(Fig. 2.3) and ``summary.json`` (report/panels.py). Reported units: mm, kg/m^2, Hz.
"""

from __future__ import annotations

from pathlib import Path

import typer

from ..analyses.modal.panel_options import DEFAULT_CORES_MM, DEFAULT_LAYUPS, EDGES, PlateOptions
from ..errors import InputError
from ..io.outdir import staged_output
from ..model.layup import DEFAULT_CORE_MATERIAL, DEFAULT_PLY_MATERIAL, DEFAULT_PLY_THICKNESS
from ._common import bounded, command_line, option_errors, say, step, user_errors
from ._vocabulary import deprecated, renamed

MM = 1e-3


def register(app: typer.Typer) -> None:
    app.command("panel-study")(panel_study)


_DEFAULT_CORES = ",".join(f"{c:g}" for c in DEFAULT_CORES_MM)


def _numbers(text: str, field: str) -> list[float]:
    try:
        return [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        raise InputError(f"expected comma-separated numbers, got {text!r}", field=field) from None


def panel_study(
    length_mm: float = typer.Option(600.0, "--length-mm",
                                    help="panel length (mm; along the 0 deg fibres)"),
    width_mm: float = typer.Option(400.0, "--width-mm", help="panel width (mm)"),
    layups: str = typer.Option(",".join(DEFAULT_LAYUPS), "--layups",
                               help="comma-separated symmetric layups, e.g. '[45/-45/0]_S'"),
    cores_mm: str = typer.Option(_DEFAULT_CORES, "--cores-mm",
                                 help="core thicknesses (mm) put at each layup's mid-plane"),
    edges: str = typer.Option("simply-supported", "--edges",
                              help=f"edge support: {' or '.join(EDGES)}"),
    modes: int = typer.Option(4, "--modes", help="number of modes"),
    element_size_mm: float = typer.Option(25.0, "--element-size-mm", help="shell size (mm)"),
    ply: str = typer.Option(DEFAULT_PLY_MATERIAL, "--ply", help="ply material"),
    ply_thickness: float = typer.Option(DEFAULT_PLY_THICKNESS / MM, "--ply-thickness",
                                        help="ply thickness (mm)"),
    ply_thickness_mm: float = deprecated("--ply-thickness-mm", "--ply-thickness"),
    core: str = typer.Option(DEFAULT_CORE_MATERIAL, "--core", help="core material"),
    out: Path = typer.Option(..., "--out", help="output folder"),
) -> None:
    """Thesis Figs. 2.2-2.3: panel frequencies for several layups and core thicknesses."""
    import numpy as np

    from ..analyses.modal.panel_study import run_cores, run_layups
    from ..report.panels import write_cores, write_layups
    from ..report.summary import write_json

    with user_errors():
        ply_thickness_mm = renamed(ply_thickness, ply_thickness_mm, "--ply-thickness",
                                   "--ply-thickness-mm", DEFAULT_PLY_THICKNESS / MM)
        bounded(modes, "--modes", 1, 100)
        for name, value in (("--length-mm", length_mm), ("--width-mm", width_mm),
                            ("--element-size-mm", element_size_mm),
                            ("--ply-thickness", ply_thickness_mm)):
            if not value > 0:                  # in the unit given, before the SI options
                raise InputError(f"must be > 0, got {value:g}", field=name)
        options = PlateOptions(length_mm * MM, width_mm * MM, element_size_mm * MM, edges,
                               modes, ply, ply_thickness_mm * MM, core)
        with option_errors({"length": "--length-mm", "width": "--width-mm",
                            "element_size": "--element-size-mm", "n_modes": "--modes",
                            "ply_thickness": "--ply-thickness"}):
            options.check()
        texts = [t.strip() for t in layups.split(",") if t.strip()]
        cores = _numbers(cores_mm, "--cores-mm")
        with step(f"{len(texts)} layups ({options.edges})"):
            by_layup = run_layups(texts, options)
        with step(f"{len(texts)} layups x {len(cores)} cores"):
            by_core = run_cores(texts, cores, options)
        with step(f"writing {out}"), staged_output(out) as stage:
            write_layups(stage, by_layup)
            write_cores(stage, by_core)
            write_json(stage / "summary.json", {
                "command": command_line(), "length_mm": length_mm, "width_mm": width_mm,
                "edges": options.edges, "elements": list(options.divisions),
                "ply": ply, "ply_thickness_mm": ply_thickness_mm, "core": core,
                "first_frequency_hz": dict(zip(texts, by_layup.frequencies_hz[:, 0]))})
    best = int(np.argmax(by_layup.frequencies_hz[:, 0]))
    say(f"  highest first mode: {texts[best]} "
        f"{by_layup.frequencies_hz[best, 0]:.1f} Hz; results in {out}")
