"""``chassisfe coupons``: a material card from coupon test records (docs/testdata.md)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..io.outdir import check_target, staged_output
from ._common import command_line, console, step, user_errors


def register(app: typer.Typer) -> None:
    app.command("coupons")(coupons)


def coupons(
    folder: Path = typer.Argument(..., help="coupon folder: coupons.yaml and one CSV per "
                                            "specimen (docs/testdata.md)"),
    out: Path = typer.Option(Path("out/coupons"), "--out", help="output folder"),
) -> None:
    """E1, E2, nu12 (ASTM D3039 chord, 1000-3000 ue), G12 (ASTM D3518 +-45, 2000-6000 ue)
    and strengths from the peak loads, with mean, std and CV over the specimens (none for
    one specimen). Writes material.yaml (the card), specimens.csv, summary.json and the
    stress-strain curves with the fitted chord lines (coupons_<test>.png)."""
    from ..analyses.testdata.coupons import reduce_coupons
    from ..io.coupon_file import load_coupons
    from ..report.coupon_plots import plot_coupons
    from ..report.material_card import write_card, write_specimen_table
    from ..report.summary import write_json

    with user_errors():
        check_target(out)
        with step("reading the coupons"):
            data = load_coupons(folder)
        result = reduce_coupons(data)
        summary = result.summary()
        with step(f"writing {out}"), staged_output(out) as stage:
            write_card(result.material, stage / "material.yaml", summary["measured"],
                       result.assumed)
            write_specimen_table(result.statistics, stage / "specimens.csv")
            plot_coupons(result, stage)
            summary["command"] = command_line()
            write_json(stage / "summary.json", summary)
    for key, s in result.statistics.items():
        scale, unit = (1e9, "GPa") if key.startswith(("E", "G")) else (
            (1e6, "MPa") if s.units == "Pa" else (1.0, ""))
        spread = (f"std {s.std / scale:.3g} CV {s.cv_percent:.2f} % (n = {s.n})"
                  if s.std is not None else "(n = 1: one specimen, no spread)")
        console.print(f"  {key:5s} {s.mean / scale:10.4g} {unit:4s} {spread}", highlight=False)
    console.print(f"  card {out / 'material.yaml'}", highlight=False)
