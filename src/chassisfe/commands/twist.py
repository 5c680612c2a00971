"""``chassisfe twist``: the static twist distribution (thesis 4.2-4.4, Table 4.1); the files
of report/twist.py."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional, cast, get_args

import typer

from ..errors import InputError
from ..io.outdir import staged_output
from ..report.thesis import support
from ._common import (
    abaqus_option, hardpoints_option, lines_option, load_any, material_option, nodes_option,
    option_errors, say, select, stations_option, step, units_option, user_errors)
from ._vocabulary import deprecated, renamed

if TYPE_CHECKING:
    import numpy as np


def parse_loads(text: str, option: str = "--twist-force") -> np.ndarray:
    """``50:600:50`` (start:stop:step, inclusive) or ``50,100,600`` (N); errors name
    ``option`` (the spelling given)."""
    import numpy as np

    try:
        if ":" in text:
            a, b, c = (float(v) for v in text.split(":"))
            loads = np.arange(a, b + 0.5 * c, c)
        else:
            loads = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise InputError(f"use start:stop:step or a,b,c, got {text!r}",
                         field=option) from None
    if len(loads) == 0 or len(loads) > 1000 or not np.all(np.isfinite(loads)) or np.any(
            loads <= 0):
        raise InputError(f"1 to 1000 finite positive forces, got {text!r}", field=option)
    return loads


def register(app: typer.Typer) -> None:
    @app.command()
    def twist(
        example: Optional[Path] = typer.Argument(None, help="vehicle folder (vehicle.yaml)"),
        out: Path = typer.Option(Path("out/twist"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant (base, rigid, ...)"),
        twist_force: str = typer.Option("50:600:50", "--twist-force", help="the Table 4.1 "
                                        "wheel-centre forces Fz of the twist cases (N): "
                                        "start:stop:step or a,b,c"),
        loads: Optional[str] = deprecated("--loads", "--twist-force"),
        compare: str = typer.Option("base,rigid", help="variants drawn beside it in the plots"),
        suspension: str = typer.Option("auto", help="corner model: connectors (the suspension, "
                                       "Table 4.1 exactly), spider (Riley's rigid suspension), "
                                       "auto = connectors if the vehicle has a suspension"),
        order: int = typer.Option(2, help="beam order: 1 (2-node) or 2 (3-node)"),
        elements: int = typer.Option(4, help="elements per member"),
        nodes: Optional[Path] = nodes_option(),
        lines: Optional[Path] = lines_option(),
        abaqus: Optional[Path] = abaqus_option(),
        units: str = units_option(),
        material: str = material_option(),
        stations: Optional[Path] = stations_option(),
        hardpoints: Optional[Path] = hardpoints_option(),
    ):
        """Static twist distribution along the chassis (Table 4.1 loads and supports), of a
        vehicle folder or a bare frame (--nodes/--lines or --abaqus)."""
        from ..analyses.statics import twist as twist_analysis
        from ..fe.mesh import MeshOptions
        from ..report.interactive import build_report
        from ..report.twist import write_twist

        with user_errors():
            load_values = parse_loads(renamed(twist_force, loads, "--twist-force", "--loads",
                                              "50:600:50"),
                                      "--twist-force" if loads is None else "--loads")
            with option_errors():
                mesh = MeshOptions(order=order, elements_per_member=elements)
            if suspension not in ("auto", *get_args(twist_analysis.TwistSupport)):
                raise InputError(f"must be auto, connectors or spider, got {suspension!r}",
                                 field="--suspension")
            with step("reading the vehicle"):
                vehicle = load_any(example, nodes, lines, units, material, abaqus, stations,
                                   hardpoints)
                chosen = select(vehicle, variant)
                others = [select(vehicle, v.strip()) for v in compare.split(",")
                          if v.strip() and v.strip().lower() != chosen.variant]
            corner = cast("twist_analysis.TwistSupport", suspension if suspension != "auto"
                          else "connectors" if vehicle.suspension is not None else "spider")
            corner_models: list[twist_analysis.TwistSupport] = [corner] + (
                ["spider"] if corner == "connectors" else [])
            with step(f"static twist, {len(load_values)} load cases, "
                      f"{len(corner_models) * (1 + len(others))} models"):
                result = twist_analysis.run(chosen, load_values, corner, mesh)
                references = [twist_analysis.run(v, load_values, corner, mesh)
                              for v in others]
                references += [twist_analysis.run(v, load_values, cm, mesh)
                               for cm in corner_models[1:] for v in [chosen, *others]]
            with step(f"writing {out}"), staged_output(out) as stage:
                write_twist(stage, result, references)
                build_report(stage, chosen)
            say(f"  {result.variant}: {result.stiffness_nm_per_deg:.0f} N m/deg "
                f"{support(result.suspension)} (chassis between the axles), chassis mass "
                f"{result.mass_kg:.2f} kg; results in {out}")
            for r in references:
                say(f"  {r.variant}: {r.stiffness_nm_per_deg:.0f} N m/deg "
                    f"{support(r.suspension)}")
