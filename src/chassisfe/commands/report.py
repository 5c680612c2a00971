"""``chassisfe report DIR``: (re)build the one-page interactive report of an output folder
from the files in it (report/interactive.py)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ._common import console, select, user_errors


def register(app: typer.Typer) -> None:
    @app.command()
    def report(
        folder: Path = typer.Argument(..., help="an output folder of study, modal, twist, "
                                      "bump, turn, loads, strength or correlate"),
        vehicle: Optional[Path] = typer.Option(None, "--vehicle", help="vehicle folder whose "
                                               "geometry the folder's results are drawn on "
                                               "(writes geometry.json; needed once for a "
                                               "manoeuvre or loads folder written without "
                                               "it)"),
        variant: str = typer.Option(None, help="with --vehicle: the chassis variant (default: "
                                    "the folder's, from summary.json)"),
    ):
        """Build FOLDER/report.html: one self-contained page (plotly inline, opens offline)
        with the folder's tables beside the thesis's, animated mode shapes, the manoeuvre
        playback and the load and utilisation maps."""
        from ..io.vehicle_folder import load_vehicle
        from ..report.correlation_page import build_correlation_page
        from ..report.folder_check import check_folder
        from ..report.interactive import build_report

        with user_errors():
            if not folder.is_dir():
                raise InputError(f"{folder}: not a folder", field="FOLDER")
            check_folder(folder)                 # a damaged file: one line naming it
            model = None
            if vehicle is not None:
                summary = folder / "summary.json"
                chosen = variant or (_variant(summary) if summary.exists() else "base")
                model = select(load_vehicle(vehicle), chosen)
            t0 = time.perf_counter()
            if (folder / "overlays.json").exists():       # a correlate folder
                page = build_correlation_page(folder)
            else:
                page = build_report(folder, model)
            console.print(f"  {page} ({page.stat().st_size / 1e6:.1f} MB, "
                          f"{time.perf_counter() - t0:.2f} s)", highlight=False)


def _variant(summary: Path) -> str:
    return json.loads(summary.read_text()).get("variant") or "base"
