"""``chassisfe turn``: the constant-radius turn on the flexible multibody vehicle, on connector
tyres (thesis 6.2.1), rolling tyres (6.2.2) or Magic Formula slip tyres (7.2.1)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any, cast

import typer

from ..errors import InputError
from ..io.outdir import check_target, staged_output
from ..units import STANDARD_GRAVITY as G
from ._common import (command_line, console, exit_code, option_errors, say, select, step,
                      user_errors)
from ._vocabulary import deprecated, renamed
from .bump import _run_with_progress

#: TurnOptions fields and the options that set them
OPTION_NAMES = {"ramp_time": "--ramp", "hold_time": "--hold", "n_modes": "--modes"}


def steady_lines(s: dict) -> list[str]:
    """The console lines of the steady turn against Eq. 6.5 and of the saturated tyres."""
    m, a = s.get("steady_chassis") or {}, s["lateral_acceleration_eq_6_5_m_per_s2"]
    out = []
    if m and math.isfinite(m.get("lateral_acceleration_m_per_s2", math.nan)):
        lat, r = m["lateral_acceleration_m_per_s2"], m["radius_m"]
        dr = 100 * (r / s["radius_m"] - 1)
        out.append(f"  steady: lateral acceleration {lat:.3f} m/s^2 (v^2/R = {a:.3f}, "
                   f"{100 * (lat / a - 1):+.1f} %), radius {r:.2f} m ({dr:+.1f} %), speed "
                   f"{m['speed_m_per_s']:.3f} m/s")
    front = s.get("steady_lateral_acceleration_front_m_per_s2")
    if front:
        out.append("  front ground nodes' lateral acceleration: " + ", ".join(
            f"{k} {v:.3f}" for k, v in front.items()) + " m/s^2")
    if s.get("rack_correction_mm") is not None:
        out.append(f"  the driver holds the line: rack {s['rack_steady_mm']:+.3f} mm "
                   f"({s['rack_correction_mm']:+.3f} mm beyond Eq. 6.4)")
    for row in s.get("saturation") or []:
        share = row.get("share_of_turn")
        out.append(f"  saturated: {row['tyre']} from t = {row['first_s']:.3f} s "
                   f"({row['phase']}), friction use up to {row['friction_use_peak']:.3f}, "
                   f"{row['time_at_limit_s']:.2f} s at the limit"
                   + (f" ({100 * share:.0f} % of the turn)" if share is not None else ""))
    return out


def register(app: typer.Typer) -> None:
    @app.command()
    def turn(
        example: Path = typer.Argument(..., help="vehicle folder (vehicle.yaml, suspension.yaml)"),
        # the tyre registry's names (manoeuvres/tyres/models.py TYRES; tests/test_startup.py checks
        # them)
        tyre: str = typer.Option("connector", help="tyre model: connector (6.2.1), rolling "
                                 "(rigid disc with friction, 6.2.2) or slip (Magic Formula, "
                                 "force-driven, 7.2.1)"),
        mu: float = typer.Option(1.0, help="friction coefficient of the rolling tyre"),
        speed: float = typer.Option(11.176, help="speed (m/s)"),
        radius: float = typer.Option(None, help="turn radius (m); or give --lateral-g"),
        lateral_g: float = typer.Option(None, "--lateral-g", help="lateral acceleration (g): "
                                        "R = v^2 / (a g)"),
        accel: float = deprecated("--accel", "--lateral-g", "in m/s^2"),
        angle: float = typer.Option(None, help="turn angle (deg); 90 on connector tyres, 60 "
                                    "on wheels (at most 80 there)"),
        direction: str = typer.Option("right", help="right or left"),
        kinematics: str = typer.Option("rigid", help="front wheel speeds: rigid (v R_wc / R, "
                                       "one yaw rate; the default) or thesis (Eq. 6.7 as "
                                       "written, v_wc = sqrt(R_wc a): the front wheels fight)"),
        steering: str = typer.Option(None, help="slip tyre: yaw-rate (the driver holds the "
                                     "line; the default) or fixed (the Eq. 6.4 rack input)"),
        out: Path = typer.Option(Path("out/turn"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant"),
        ramp: float = typer.Option(5.0, help="time to reach the speed (s)"),
        hold: float = typer.Option(4.5, help="time at speed before steering (s)"),
        steer_time: float = typer.Option(None, "--steer-time", help="rack ramp time (s); "
                                         "0.5 on connector tyres, 1.0 on wheels"),
        turn_step: float = typer.Option(None, "--turn-step", help="time step in the turn (s); "
                                        "0.005 on connector tyres, 0.01 on wheels"),
        modes: int | None = typer.Option(
            None, help="fixed-interface chassis modes; default: those below 1 / (25 h) for the "
            "smallest time step h (docs/multibody.md)"),
        order: int = typer.Option(2, help="chassis beam order: 1 or 2"),
        elements: int = typer.Option(4, help="chassis elements per member"),
        no_occupants: bool = typer.Option(False, "--no-occupants",
                                          help="leave the driver and engine out"),
    ):
        """Gravity, speed, steering input (Eq. 6.4) and a constant-radius turn: on connector
        tyres the front ground nodes follow Eqs. 6.5-6.9; on rolling tyres the front wheels
        spin at omega = v / r (Eq. 6.10) through the same equations; on slip tyres a rear-wheel
        speed controller drives and the tyre forces steer. Writes history.nc, turn_*.png and
        summary.json."""
        from ..manoeuvres import turn as analysis
        from ..fe.mesh import MeshOptions
        from ..io.vehicle_folder import load_vehicle
        from ..report.datasets import save
        from ..report.interactive import build_report
        from ..report.summary import write_json
        from ..report.turn_plots import plot_tyres, plot_turn

        with user_errors():
            check_target(out)
            lateral = renamed(lateral_g, accel, "--lateral-g", "--accel",
                              convert=lambda a: a / G)
            if (radius is None) == (lateral is None):
                raise InputError("give one of --radius or --lateral-g", field="--radius")
            if lateral is not None:
                if not lateral > 0:
                    raise InputError(f"must be > 0, got {lateral:g}",
                                     field="--lateral-g" if accel is None else "--accel")
                radius = speed ** 2 / (accel if accel is not None else lateral * G)
            # checked (and the tyre's defaults filled in) before anything is read or built;
            # TurnOptions checks the words against its Literal fields (the casts say so)
            with option_errors(OPTION_NAMES):
                options = analysis.TurnOptions(
                    speed=speed, radius=radius, direction=cast(Any, direction),
                    angle=None if angle is None else math.radians(angle), ramp_time=ramp,
                    hold_time=hold, steer_time=steer_time, turn_step=turn_step,
                    kinematics=cast(Any, kinematics), steering=cast(Any, steering),
                    n_modes=modes, tyre=tyre,
                    mu=mu,
                    mesh=MeshOptions(order=order, elements_per_member=elements))
            with step("reading the vehicle"):
                vehicle = select(load_vehicle(example), variant)
                if no_occupants:
                    vehicle = vehicle.without_occupants()
            with step("steering input (Eq. 6.4)"):
                rack = analysis.steering_input(vehicle, options)
            console.print(f"  R = {radius:.3f} m, a = {speed ** 2 / radius / G:.3f} g "
                          f"({speed ** 2 / radius:.3f} m/s^2), rack "
                          f"{rack * 1e3:+.3f} mm", highlight=False)
            result = _run_with_progress(vehicle, options)
            with step(f"writing {out}"), staged_output(out) as stage:
                save(result.dataset, stage / "history.nc")
                title = f"{vehicle.name} ({vehicle.variant})"
                plot_turn(result.dataset, stage, title)
                if "tyre_fz" in result.dataset:
                    plot_tyres(result.dataset, stage, title)
                summary = result.summary()
                summary["command"] = command_line()
                summary["occupants"] = list(vehicle.occupants.names)
                write_json(stage / "summary.json", summary)
                build_report(stage, vehicle)
        s = summary
        console.print(f"  {s['steps']} steps, {s['simulated_s']:.3f} s simulated, wall "
                      f"{s['wall_s']['total_s'] + s['wall_s']['build_s']:.1f} s; roll "
                      f"{s['roll_deg']['change']:+.3f} deg, pitch {s['pitch_deg']['change']:+.3f}"
                      " deg over the turn", highlight=False)
        for line in steady_lines(s):
            console.print(line, highlight=False)
        for e in result.events:
            console.print(f"  {e.kind} at t = {e.time:.4f} s ({e.where}): {e.detail}",
                          highlight=False)
        say(f"  results in {out}")
        if exit_code(result):
            raise typer.Exit(code=exit_code(result))
