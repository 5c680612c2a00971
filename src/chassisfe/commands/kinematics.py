"""``chassisfe kinematics``: rigid-link suspension kinematics of every corner (thesis 4.1) and
the steering calibration (6.2.1, Fig. 6.13); CSV tables and PNG plots (report/kinematics.py).

Everything is computed and checked before the output folder is touched (staged output).
"""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer
from rich.markup import escape

from ..errors import InputError
from ..io.outdir import staged_output
from ._common import bounded, console, say, step, user_errors

if TYPE_CHECKING:
    from ..model.suspension import Corner, Suspension


def _front_pair(suspension: Suspension) -> tuple[Corner, Corner] | None:
    steered = [c for c in suspension.corners if c.steered]
    left = [c for c in steered if c.side < 0]
    right = [c for c in steered if c.side > 0]
    return (left[0], right[0]) if left and right else None


def _steering(suspension: Suspension, rack_mm: float | None, points: int):
    """Calibration over +-rack travel; with the default range a linkage that locks first is
    swept up to 99 % of its reachable range instead (the thesis's rack limit, Table 3.4, is
    'not important for models', 3.4.4)."""
    import numpy as np

    from ..kinematics.corner import LinkageLockError
    from ..kinematics.steering import rack_range, steering_calibration

    pair = _front_pair(suspension)
    if pair is None or suspension.rack is None:
        return None, None
    limit = suspension.rack.travel if rack_mm is None else rack_mm * 1e-3
    wheelbase = suspension.wheelbase() if suspension.axle_corners("rear") else np.nan
    racks = np.linspace(-limit, limit, points)
    try:
        return steering_calibration(*pair, racks, wheelbase), None
    except LinkageLockError as exc:
        if rack_mm is not None:
            raise
        lo, hi = rack_range(*pair, limit)
        racks = np.linspace(0.99 * lo, 0.99 * hi, points)
        note = (f"the links lock beyond rack travel {lo * 1e3:+.2f}..{hi * 1e3:+.2f} mm "
                f"({exc.detail}); swept 99 % of that")
        return steering_calibration(*pair, racks, wheelbase), note


def register(app: typer.Typer) -> None:
    @app.command()
    def kinematics(
        example: Path = typer.Argument(..., help="vehicle folder whose vehicle.yaml names "
                                       "suspension: suspension.yaml"),
        out: Path = typer.Option(Path("out/kinematics"), "--out", help="output folder"),
        travel_mm: float = typer.Option(25.4, help="wheel travel either side of ride height "
                                        "(mm; the thesis's 25.4, 4.1)"),
        points: int = typer.Option(21, help="points of each sweep"),
        rack_mm: Optional[float] = typer.Option(None, help="rack travel either side for the "
                                                "steering calibration (mm; default: the rack's)"),
    ):
        """Wheel-travel sweep of every corner (spring travel, motion ratio, camber, toe,
        caster) and the front steering calibration with Ackermann: CSV and PNG."""
        import numpy as np

        from ..kinematics.corner import sweep_corner
        from ..io.vehicle_folder import load_vehicle
        from ..report.kinematics import write_kinematics

        with user_errors():
            bounded(points, "--points", 2, 1001)
            for option, value in (("--travel-mm", travel_mm), ("--rack-mm", rack_mm)):
                if value is not None and not 0 < value <= 1000:
                    raise InputError(f"must lie in (0, 1000] mm, got {value:g}", field=option)
            with step("reading the vehicle and its suspension"):
                vehicle = load_vehicle(example)
                name, suspension = vehicle.name, vehicle.require_suspension()
            travels = np.linspace(-travel_mm, travel_mm, points) * 1e-3
            with step(f"sweeping {len(suspension.corners)} corners over +-{travel_mm:g} mm"):
                tables = [sweep_corner(c, travels) for c in suspension.corners]
            with step("steering calibration"):
                steering, note = _steering(suspension, rack_mm, points)
            with step(f"writing {out}"), staged_output(out) as stage:
                summary = write_kinematics(stage, name, tables, steering, note)
            for t in tables:
                mr = summary["corners"][t.corner]
                console.print(f"  {t.corner}: motion ratio {mr['motion_ratio_design']:.3f} at "
                              f"ride height, {mr['motion_ratio_secant']:.3f} over the sweep")
            if note:
                console.print(f"  [yellow]note:[/] steering: {escape(note)}", highlight=False,
                              soft_wrap=True)
            say(f"  results in {out}")
