"""``chassisfe new FOLDER``: a starting vehicle folder from a frame and a hardpoint table
(io/starter_folder.py), written whole or not at all, read back before it is swapped in."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ..io.outdir import staged_output
from ._common import abaqus_option, lines_option, nodes_option, say, step, units_option, \
    user_errors


def register(app: typer.Typer) -> None:
    @app.command()
    def new(
        folder: Path = typer.Argument(..., help="the vehicle folder to write"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        hardpoints: Path = typer.Option(..., "--hardpoints",
                                        help="hardpoint table (.csv or .yaml)"),
        force: bool = typer.Option(False, "--force", help="replace a folder that is not "
                                   "empty"),
    ):
        """Write a starting vehicle folder to edit: the frame's files and the hardpoint table
        copied in, vehicle.yaml (stations derived, corners from the table) and
        suspension.yaml (the table's layout; springs, tyres and sections to edit), the
        allowables of a steel deck material and design.yaml (the optimiser's groups)."""
        from ..io.bare_frame import read_frame
        from ..io.starter_folder import write_starter
        from ..io.vehicle_folder import load_vehicle
        from ..io.yaml_doc import read_input

        with user_errors():
            if folder.is_dir() and any(folder.iterdir()) and not force:
                raise InputError("exists and is not empty: give --force to replace it",
                                 file=str(folder), field="FOLDER")
            read_input(hardpoints, "hardpoint table")   # missing, binary, not UTF-8: one line
            frame, _ = read_frame(nodes, lines, abaqus, units)
            if abaqus is not None:
                files = {"abaqus": abaqus}
            elif nodes is not None and lines is not None:
                files = {"nodes": nodes, "lines": lines}
            else:                                       # read_frame has refused it already
                raise InputError("give both --nodes and --lines (or --abaqus)",
                                 field="--lines" if lines is None else "--nodes")
            with step(f"writing {folder}"), staged_output(folder) as stage:
                made = write_starter(stage, folder.name, frame, files, units.strip().lower(),
                                     hardpoints)
                vehicle = load_vehicle(stage)       # it must load before it is swapped in
            say(f"  {vehicle.name}: {made['stations']} stations, corners "
                f"{', '.join(made['corners'])}, rack on {', '.join(made['rack']) or '-'}; "
                f"edit {folder / 'suspension.yaml'} (its placeholders: the list at its "
                f"top), then chassisfe check {folder}")
            for line in made["layout"] + made["notes"]:
                say(f"  {line}")
