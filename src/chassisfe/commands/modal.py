"""``chassisfe modal``: free-free modes of a chassis (thesis 5.1.2, Table 5.2), or the modes
of the chassis on its suspension (Tables 5.1, 5.4); the files of report/modal.py."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer

from ..io.outdir import staged_output
from ._common import (
    abaqus_option, bounded, console, hardpoints_option, lines_option, load_any, load_source,
    material_option, nodes_option, option_errors, say, select, stations_option, step,
    units_option, user_errors)

if TYPE_CHECKING:
    from ..fe.mesh import MeshOptions


def _suspension_modal(vehicle, modes: int, mesh: MeshOptions, out: Path,
                      occupants: bool = True) -> None:
    from ..analyses.modal import on_suspension as suspension_modal
    from ..report.interactive import build_report
    from ..report.modal import write_suspension_modal

    aboard = vehicle.occupants.names if occupants else ()
    with step(f"modes of the chassis on its suspension ({modes}), occupants: "
              f"{', '.join(aboard) or 'none'}"):
        study = suspension_modal.run(vehicle, modes, mesh, occupants=occupants)
    bare = None
    if aboard:      # the thesis's model (Table 5.7: no driver, no engine), for the comparison
        with step(f"the same without {', '.join(aboard)} (the thesis's model)"):
            bare = suspension_modal.run(vehicle, modes, mesh, occupants=False)
    with step(f"writing {out}"), staged_output(out) as stage:
        write_suspension_modal(stage, study, aboard, bare)
        build_report(stage, vehicle)
    for kind, (number, freq) in study.first.items():
        also = (f"   ({bare.first[kind][1]:.2f} Hz without {', '.join(aboard)})"
                if bare is not None and kind in bare.first else "")
        console.print(f"  first {kind.replace('_', ' '):16s} mode {number:2d}  {freq:8.2f} Hz"
                      + also)
    say(f"  results in {out}")


def register(app: typer.Typer) -> None:
    @app.command()
    def modal(
        example: Optional[Path] = typer.Argument(None, help="vehicle folder (vehicle.yaml)"),
        out: Path = typer.Option(Path("out/modal"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant (base, rigid, ...)"),
        modes: int = typer.Option(20, help="number of elastic modes"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        material: str = material_option(),
        stations: Optional[Path] = stations_option(),
        hardpoints: Optional[Path] = hardpoints_option(),
        order: int = typer.Option(2, help="beam order: 1 (2-node) or 2 (3-node)"),
        elements: int = typer.Option(4, help="elements per member"),
        with_suspension: bool = typer.Option(False, "--with-suspension",
                                             help="the chassis on its suspension, ground "
                                                  "nodes pinned (Table 5.1)"),
        no_occupants: bool = typer.Option(False, "--no-occupants",
                                          help="with --with-suspension: leave the driver and "
                                               "the engine out (the thesis's model)"),
    ):
        """Free-free modes of a chassis (torsion, lateral bending, bending), or with
        --with-suspension the modes of the chassis on its suspension (heave, pitch, roll and
        the interaction modes) with the vehicle's driver and engine unless --no-occupants;
        CSV, Markdown, NetCDF, VTK and PNG."""
        from ..analyses.modal.free_free import run_free_free
        from ..fe.mesh import MeshOptions
        from ..report.interactive import build_report
        from ..report.modal import write_modal

        with user_errors():
            bounded(modes, "--modes")
            with option_errors():
                mesh = MeshOptions(order=order, elements_per_member=elements)
            if with_suspension:
                if example is None:
                    raise typer.BadParameter("--with-suspension needs a vehicle folder")
                _suspension_modal(select(load_any(example), variant), modes, mesh, out,
                                  occupants=not no_occupants)
                return
            with step("reading the model"):
                vehicle, source, name = load_source(example, nodes, lines, units, material, variant,
                                          abaqus, stations, hardpoints)
            with step(f"free-free modes ({modes})"):
                study = run_free_free(source, modes, mesh, name=name)
            with step(f"writing {out}"), staged_output(out) as stage:
                write_modal(stage, study)
                build_report(stage, vehicle)
            for kind, (number, freq) in study.first.items():
                label = kind.replace("_", " ")
                console.print(f"  first {label:16s} mode {number:2d}  {freq:8.2f} Hz")
            say(f"  mass {study.mass_kg:.2f} kg; results in {out}")
