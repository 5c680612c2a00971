"""``chassisfe strength``: reserve factors of the chassis tubes and composite panels under
design load cases (the files of report/strength.py)."""

from __future__ import annotations

from pathlib import Path
from typing import Optional

import typer

from ..errors import InputError
from ..io.outdir import check_target, staged_output
from ._common import (
    abaqus_option, command_line, console, hardpoints_option, lines_option, load_any,
    material_option, nodes_option, select, stations_option, step, units_option, user_errors)
from ._vocabulary import deprecated, renamed


def register(app: typer.Typer) -> None:
    @app.command(name="strength")
    def strength_command(
        example: Optional[Path] = typer.Argument(None, help="vehicle folder (vehicle.yaml)"),
        loads_file: Path = typer.Option(None, "--loads-file", help="loadcases.yaml "
                                        "(chassisfe loads or by hand); default: the "
                                        "quasi-static standard states"),
        loads: Optional[Path] = deprecated("--loads", "--loads-file"),
        out: Path = typer.Option(Path("out/strength"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant"),
        twist_force: float = typer.Option(600.0, "--twist-force", help="the Table 4.1 twist "
                                          "case's wheel-centre force (N), always checked"),
        effective_length: float = typer.Option(1.0, "--effective-length",
                                               help="buckling effective-length factor K"),
        order: int = typer.Option(2, help="chassis beam order: 1 or 2"),
        elements: int = typer.Option(4, help="chassis elements per member"),
        criterion: str = typer.Option("tsai-wu", "--criterion", help="ply failure criterion: "
                                      "tsai-wu, hashin or max-stress"),
        panel_buckling: bool = typer.Option(False, "--panel-buckling", help="also each "
                                            "panel's buckling as a simply supported plate"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        material: str = material_option(),
        stations: Optional[Path] = stations_option(),
        hardpoints: Optional[Path] = hardpoints_option(),
    ):
        """Tube stresses (axial, bending, torsion, shear; von Mises against yield, welded at
        the joints) and Euler/Johnson buckling, and for composite panels first-ply failure
        (CLT ply stresses, --criterion), core shear, face wrinkling, intracell dimpling,
        interlaminar shear, core flatwise compression and (--panel-buckling) plate
        buckling, under every load case solved by inertia relief; reserve factors per
        member and panel, the worst first."""
        from ..analyses.loads import chassis_loads, quasi_static
        from ..analyses.strength import study as strength
        from ..analyses.statics import twist
        from ..fe.failure import CRITERIA
        from ..fe.mesh import MeshOptions
        from ..io.loadcases_file import load_loadcases
        from ..report.interactive import build_report
        from ..report.strength import by_hand, write_strength

        with user_errors():
            loads = renamed(loads_file, loads, "--loads-file", "--loads")
            if criterion not in CRITERIA:
                raise InputError(f"unknown criterion {criterion!r} (one of "
                                 f"{', '.join(CRITERIA)})", field="--criterion")
            check_target(out)
            mesh = MeshOptions(order=order, elements_per_member=elements)
            with step("reading the vehicle and the load cases"):
                vehicle = select(load_any(example, nodes, lines, units, material, abaqus,
                                          stations, hardpoints), variant)
                if loads is not None:
                    cases = load_loadcases(loads, vehicle.chassis_node_names())
                elif vehicle.suspension is not None:
                    cases = [c.load_case for c in quasi_static.run(vehicle, mesh=mesh).cases]
                else:     # a bare frame: no suspension for the standard states
                    cases = []
                    console.print("  no suspension: only the twist case (give --loads-file for "
                                  "more)", highlight=False, markup=False)
                cases = cases + [twist.twist_load_case(vehicle, twist_force)]
            with step(f"{len(cases)} load cases on the chassis by inertia relief"):
                result = strength.run(vehicle, cases, mesh, effective_length,
                                      criterion=criterion, panel_buckling=panel_buckling)
            if loads is not None:
                for note in chassis_loads.unbalance_notes(result.response):
                    console.print(f"  warning: {loads}: {note}", highlight=False,
                                  markup=False)
            with step(f"writing {out}"), staged_output(out) as stage:
                summary = write_strength(stage, result, vehicle, command_line())
                build_report(stage, vehicle)
        def say(text: str) -> None:
            console.print(text, highlight=False, markup=False)

        if summary["minimum_reserve_factor"] is None:
            say("  no strength (design) load cases: give --loads-file for them")
        else:
            say(f"  minimum reserve factor {summary['minimum_reserve_factor']:.3f} (strength "
                f"cases): {summary['critical_kind']} {summary['critical_member']} "
                f"({summary['critical_mode']}) in {summary['critical_case']!r}")
            say(f"  {by_hand(summary['worst'][0])}")
        panel = summary["minimum_by_kind"].get("panel")
        if panel and summary["critical_kind"] != "panel":
            say(f"  panels: minimum {panel['reserve_factor']:.3f}, {panel['member']} "
                f"element {panel['element']} ({panel['mode']}) in {panel['case']!r}")
        below = summary["members_below_1"]
        if below:
            say(f"  below 1 in the strength cases: {len(below)} members "
                f"({', '.join(below[:8])}{', ...' if len(below) > 8 else ''})")
        if summary["stiffness_note"]:
            say(f"  {summary['stiffness_note']}")
        if summary["not_checked"]:
            say(f"  not checked: {', '.join(summary['not_checked'])}")
        say(f"  results in {out}")
