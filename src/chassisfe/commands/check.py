"""``chassisfe check``: validate a vehicle folder and show what was read (report/check.py)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..io.outdir import staged_output
from ._common import say, step, user_errors


def register(app: typer.Typer) -> None:
    @app.command()
    def check(
        example: Path = typer.Argument(..., help="vehicle folder (vehicle.yaml)"),
        out: Path = typer.Option(Path("out/check"), "--out", help="output folder"),
    ):
        """Read and validate a vehicle folder; write a 3D picture of frame, suspension, named
        pickups, springs, rack, rocker axes, wishbone brackets, anti-roll bars, drop links,
        heave springs and occupants (picture.png, picture.vtk), the table of every pickup
        with its role, the body it moves with and how it is attached (pickups.csv,
        pickups.md), and each axle's roll stiffness, closed form and FE on a rigid chassis
        (roll_stiffness.csv, roll_stiffness.md)."""
        from ..analyses.statics import roll_stiffness
        from ..io.plausible import size_line
        from ..io.vehicle_folder import load_vehicle
        from ..report.check import write_check, write_roll_stiffness

        with user_errors():
            with step("reading the vehicle"):
                vehicle = load_vehicle(example)
                for name in vehicle.variant_names():
                    vehicle.with_variant(name)
            with step(f"writing {out}"), staged_output(out) as stage:
                summary = write_check(stage, vehicle)
                s = vehicle.suspension       # the FE needs the members' sections
                rolls = (write_roll_stiffness(stage, roll_stiffness.run(
                    vehicle, fe=s.members is not None)) if s is not None else [])
            say(f"  {vehicle.name}: {size_line(vehicle)}; {summary['nodes']} nodes, "
                f"{summary['members']} members, "
                f"{summary['pickups']} pickups ({summary['off_frame_nodes']} off the frame's "
                f"nodes); variants {', '.join(vehicle.variant_names())}; results in {out}")
            for r in rolls:
                bar = (f", bar {r['bar_nm_per_deg']:.0f} (FE without it "
                       f"{r['fe_without_bar_nm_per_deg']:.0f})" if r["bar_nm_per_deg"] else "")
                say(f"  {r['axle']} roll stiffness: springs {r['springs_nm_per_deg']:.0f}{bar}, "
                    f"closed form {r['closed_nm_per_deg']:.0f}, FE on a rigid chassis "
                    f"{r['fe_nm_per_deg']:.0f} N m/deg")   # nan without member sections
