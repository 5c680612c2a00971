"""``chassisfe laminate`` and ``laminate-strains``: CLT of a thesis layup (thesis 2.2, 3.3.1).

Reported units: A and the transverse shear in N/mm, B in N, D in N mm, moduli in MPa,
thickness in mm, areal mass in kg/m^2 (SI inside, fe/laminate.py). ``laminate`` prints
tables (or JSON); ``laminate-strains`` writes the files of report/laminate.py.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

import typer
from rich.console import Console
from rich.markup import escape
from rich.table import Table

from ..errors import InputError
from ..io.outdir import staged_output
from ..model.layup import (DEFAULT_CORE_MATERIAL, DEFAULT_PLY_MATERIAL,
                           DEFAULT_PLY_THICKNESS, parse_layup)
from ._common import say, user_errors

if TYPE_CHECKING:
    import numpy as np

    from ..fe.laminate import Laminate

MM = 1e-3
PLY_MM = round(DEFAULT_PLY_THICKNESS / MM, 9)
PLY_HELP = "ply material (library name)"
CORE_HELP = "core material for the c<mm> layers (library name)"
THICKNESS_HELP = "ply thickness in mm (the thesis gives none; 0.127 mm AS4 prepreg)"


def register(app: typer.Typer) -> None:
    app.command("laminate")(laminate)
    app.command("laminate-strains")(laminate_strains)


def laminate(
    layup: str = typer.Argument(..., help="layup string, e.g. '[45/-45/0/90/c12.7]_S'"),
    ply: str = typer.Option(DEFAULT_PLY_MATERIAL, "--ply", help=PLY_HELP),
    ply_thickness: float = typer.Option(PLY_MM, "--ply-thickness",
                                        help=THICKNESS_HELP),
    core: str = typer.Option(DEFAULT_CORE_MATERIAL, "--core", help=CORE_HELP),
    as_json: bool = typer.Option(False, "--json", help="print JSON instead of tables"),
) -> None:
    """ABD, transverse shear (Rohwer), areal mass and equivalent constants of a layup."""
    from ..fe.laminate import build_laminate

    with user_errors():
        lam = build_laminate(parse_layup(layup, ply, ply_thickness * MM, core))
    summary = laminate_summary(lam)
    if as_json:
        typer.echo(json.dumps(summary, indent=2))
    else:
        _print_tables(summary)


def laminate_summary(lam: Laminate) -> dict:
    """The laminate in report units, ready for JSON."""
    import numpy as np

    c = lam.constants
    a_scale, d_scale = np.abs(lam.A).max(), np.abs(lam.D).max()
    return {
        "layup": lam.layup.text,
        "plies": [{"angle_deg": p.angle_deg, "thickness_mm": p.thickness_m / MM,
                   "material": p.material_name} for p in lam.layup.plies],
        "thickness_mm": lam.thickness / MM,
        "A_N_per_mm": (_clean(lam.A, a_scale) * MM).tolist(),
        "B_N": _clean(lam.B, a_scale * lam.thickness).tolist(),
        "D_N_mm": (_clean(lam.D, d_scale) / MM).tolist(),
        "shear_N_per_mm": {"A44": lam.shear[0, 0] * MM, "A45": lam.shear[0, 1] * MM,
                           "A55": lam.shear[1, 1] * MM, "correction": lam.shear_correction},
        "areal_mass_kg_per_m2": lam.areal_mass,
        "equivalent": {"Ex_MPa": c.Ex / 1e6, "Ey_MPa": c.Ey / 1e6, "Gxy_MPa": c.Gxy / 1e6,
                       "nuxy": c.nuxy, "nuyx": c.nuyx},
        # from the inverse of ABD (zero moments, free curvature: Hyer 9.3); with B = 0 the
        # same as from A alone, with B != 0 they hold only for a free-to-curve laminate
        "equivalent_basis": "free curvature (B != 0: unsymmetric laminate)"
        if np.any(_clean(lam.B, a_scale * lam.thickness)) else "B = 0 (no coupling)",
    }


def _clean(block: np.ndarray, scale: float) -> np.ndarray:
    """Zero the round-off (below 1e-12 of the block's natural scale) so B = 0 reads 0."""
    import numpy as np

    return np.where(np.abs(block) < 1e-12 * scale, 0.0, block)


def _print_tables(s: dict) -> None:
    out = Console(width=max(Console().width, 110))
    plies = Table(title=escape(f"{s['layup']}: {len(s['plies'])} layers, "
                               f"{s['thickness_mm']:.4g} mm (ply 1 at the bottom, "
                               "negative-normal side)"))
    for name in ("ply", "angle (deg)", "thickness (mm)", "material"):
        plies.add_column(name, justify="right")
    for k, p in enumerate(s["plies"], 1):
        plies.add_row(str(k), f"{p['angle_deg']:g}", f"{p['thickness_mm']:.4g}",
                      escape(p["material"]))
    out.print(plies)
    abd = Table(title="ABD: A (N/mm) | B (N) ; B (N) | D (N mm)")
    for name in ("", "x", "y", "xy", "kx", "ky", "kxy"):
        abd.add_column(name, justify="right")
    a, b, d = s["A_N_per_mm"], s["B_N"], s["D_N_mm"]      # ABD = [[A, B], [B, D]]
    full = [a[i] + b[i] for i in range(3)] + [b[i] + d[i] for i in range(3)]
    for label, row in zip(("Nx", "Ny", "Nxy", "Mx", "My", "Mxy"), full):
        abd.add_row(label, *(f"{v:.6g}" for v in row))
    out.print(abd)
    other = Table(title=f"shear, mass, equivalent constants ({s['equivalent_basis']})")
    other.add_column("quantity")
    other.add_column("value", justify="right")
    sh, eq = s["shear_N_per_mm"], s["equivalent"]
    for key in ("A44", "A45", "A55"):
        other.add_row(f"{key} (N/mm, {sh['correction']})", f"{sh[key]:.6g}")
    mass = s["areal_mass_kg_per_m2"]
    other.add_row("areal mass (kg/m^2)", "no density" if mass is None else f"{mass:.6g}")
    for key, value in eq.items():
        other.add_row(key.replace("_MPa", " (MPa)"), f"{value:.6g}")
    out.print(other)


def laminate_strains(
    layup: str = typer.Argument("[theta]_8", help="layup template with 'theta', e.g. '[theta]_8'"),
    nx: float = typer.Option(100.0, "--nx", help="membrane load Nx in N/mm"),
    out: Path = typer.Option(..., "--out", help="output folder (CSV and PNG)"),
    step_deg: float = typer.Option(1.0, "--step", help="fibre-angle step (deg)"),
    max_deg: float = typer.Option(90.0, "--max-angle", help="largest fibre angle (deg)"),
    ply: str = typer.Option(DEFAULT_PLY_MATERIAL, "--ply", help=PLY_HELP),
    ply_thickness: float = typer.Option(PLY_MM, "--ply-thickness",
                                        help=THICKNESS_HELP),
    core: str = typer.Option(DEFAULT_CORE_MATERIAL, "--core", help=CORE_HELP),
) -> None:
    """Thesis Fig. 2.1: ply strains eps1, eps2, gamma12 against fibre angle under Nx."""
    import numpy as np

    from ..fe.laminate import angle_sweep
    from ..report.laminate import write_strains

    with user_errors():
        for option, value in (("--step", step_deg), ("--max-angle", max_deg)):
            if not 0 < value <= 360:
                raise InputError(f"must lie in (0, 360] deg, got {value:g}", field=option)
        if max_deg / step_deg > 10_000:
            raise InputError(f"more than 10000 angles up to {max_deg:g} deg", field="--step")
        if not math.isfinite(nx):
            raise InputError(f"must be a finite load in N/mm, got {nx:g}", field="--nx")
        theta = np.arange(0.0, max_deg + step_deg / 2, step_deg)
        sweep = angle_sweep(layup, theta, N=(nx / MM, 0.0, 0.0), ply_material=ply,
                            ply_thickness=ply_thickness * MM, core_material=core)
    with staged_output(out) as stage:
        written = write_strains(stage, sweep, layup, nx)
    say("wrote " + " and ".join(str(out / name) for name in written))
