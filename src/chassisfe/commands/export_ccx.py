"""``chassisfe export-ccx``: the CalculiX decks of a frame (free-free modes; for a vehicle also
the Table 4.1 static twist on rigid spiders)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..io.outdir import staged_output
from ._common import (
    abaqus_option, bounded, hardpoints_option, lines_option, load_source, material_option,
    nodes_option, say, stations_option, units_option, user_errors)


def register(app: typer.Typer) -> None:
    @app.command("export-ccx")
    def export_ccx(
        example: Optional[Path] = typer.Argument(None, help="vehicle folder (vehicle.yaml)"),
        out: Path = typer.Option(Path("out/ccx"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        material: str = material_option(),
        stations: Optional[Path] = stations_option(),
        hardpoints: Optional[Path] = hardpoints_option(),
        modes: int = typer.Option(20, help="elastic modes to request (6 rigid are added)"),
        elements: int = typer.Option(16, help="B32R elements per member"),
    ):
        """Write CalculiX decks (B32R, SECTION=PIPE): modal.inp, and twist.inp for a vehicle."""
        from ..analyses.statics.twist import DEFAULT_LOADS
        from ..assembly.chassis import check_connected
        from ..fe.mesh import MeshOptions, frame_model
        from ..io.calculix import LoadCase, RigidBody, write_deck

        with user_errors():
            bounded(modes, "--modes")
            bounded(elements, "--elements", 1, 64)
            vehicle, _, _ = load_source(example, nodes, lines, units, material, variant,
                                          abaqus, stations, hardpoints)
            frame = vehicle.frame
            check_connected(frame_model(frame, MeshOptions(order=1, elements_per_member=1)),
                            frame.names)      # a frame of disconnected parts is refused
            with staged_output(out) as stage:
                write_deck(stage / "modal.inp", frame, elements_per_member=elements,
                           modes=modes + 6, heading="chassisfe free-free modes")
                corners = ("LF", "RF", "LR", "RR")
                if all(c in vehicle.corners for c in corners):
                    refs = {c: vehicle.corners[c].wheel_centre for c in ("LF", "RF", "LR", "RR")}
                    write_deck(stage / "twist.inp", frame, elements_per_member=elements,
                               reference_nodes=refs,
                               rigid_bodies=[RigidBody(c, vehicle.corners[c].pickups)
                                             for c in refs],
                               clamps={"LR": range(1, 7), "RR": range(1, 7), "LF": [6], "RF": [6]},
                               load_cases=[LoadCase(f"Fz={p:g}", (("LF", 3, p), ("RF", 3, -p)))
                                           for p in DEFAULT_LOADS],
                               heading="chassisfe static twist (Table 4.1)")
            say(f"  CalculiX decks in {out}: run with 'ccx -i modal' in that folder")
