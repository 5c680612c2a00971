"""``chassisfe braking``, ``launch``, ``skidpad`` and ``turn-braking``: the critical manoeuvres
on the slip tyre (``manoeuvres/braking.py``, ``launch.py``, ``skidpad.py``). Each writes
history.nc, summary.json and the plots of ``report/critical_plots.py``; the single-wheel bump
is ``chassisfe bump --corner``."""

from __future__ import annotations

import math
from pathlib import Path
from types import SimpleNamespace
from typing import TYPE_CHECKING, Optional

import typer

from ..io.outdir import check_target, staged_output
from ..units import STANDARD_GRAVITY
from ._common import (command_line, console, exit_code, option_errors, say, select, step,
                      user_errors)
from ._vocabulary import deprecated, renamed
from .bump import _run_with_progress

if TYPE_CHECKING:
    from ..fe.mesh import MeshOptions

G = STANDARD_GRAVITY
#: option fields and the options that set them
OPTION_NAMES = {"ramp_time": "--ramp", "hold_time": "--hold", "n_modes": "--modes",
                "decel": "--decel-g", "max_torque": "--max-torque"}
VEHICLE = typer.Argument(..., help="vehicle folder (vehicle.yaml, suspension.yaml, tyres)")
# the options every critical manoeuvre shares (one declaration each, used as defaults)
VARIANT = typer.Option("base", help="chassis variant")
MODES = typer.Option(None, help="fixed-interface chassis modes (Craig-Bampton; the basis "
                     "adds its static-correction columns); default: the manoeuvre's, 20 on "
                     "the slip tyre (docs/multibody.md)")
ORDER = typer.Option(2, help="chassis beam order: 1 or 2")
ELEMENTS = typer.Option(4, help="chassis elements per member")
NO_OCCUPANTS = typer.Option(False, "--no-occupants", help="leave the driver and engine out")
DIRECTION = typer.Option("right", help="right or left")


def _modes(modes: int | None) -> dict:
    """``n_modes`` if given, else nothing: the spec's own default."""
    return {} if modes is None else {"n_modes": modes}


def _mesh(order: int, elements: int) -> MeshOptions:
    from ..fe.mesh import MeshOptions

    return MeshOptions(order=order, elements_per_member=elements)


def _execute(example: Path, variant: str, no_occupants: bool, out: Path, make_options,
             prefix: str, headline) -> None:
    """Check the folder, the options (``make_options(specs)``, the four specs), read the
    vehicle, run, write, report (exit codes of ``_common.exit_code``)."""
    from ..manoeuvres import braking, launch, skidpad
    from ..io.vehicle_folder import load_vehicle
    from ..report.critical_plots import plot_critical
    from ..report.datasets import save
    from ..report.summary import write_json

    with user_errors():
        check_target(out)
        with option_errors(OPTION_NAMES):
            options = make_options(SimpleNamespace(
                BrakingOptions=braking.BrakingOptions, LaunchOptions=launch.LaunchOptions,
                SkidpadOptions=skidpad.SkidpadOptions,
                BrakingInTurnOptions=skidpad.BrakingInTurnOptions))
        with step("reading the vehicle"):
            vehicle = select(load_vehicle(example), variant)
            if no_occupants:
                vehicle = vehicle.without_occupants()
        with option_errors(OPTION_NAMES):
            options.resolve(vehicle)                # steering input, tyre set: before the build
        result = _run_with_progress(vehicle, options)
        with step(f"writing {out}"), staged_output(out) as stage:
            save(result.dataset, stage / "history.nc")
            plot_critical(result.dataset, stage, f"{vehicle.name} ({vehicle.variant})", prefix)
            summary = result.summary()
            summary["command"] = command_line()
            summary["occupants"] = list(vehicle.occupants.names)
            write_json(stage / "summary.json", summary)
    console.print(f"  {summary['steps']} steps, {summary['simulated_s']:.3f} s simulated, wall "
                  f"{summary['wall_s']['total_s'] + summary['wall_s']['build_s']:.1f} s; "
                  + headline(summary), highlight=False)
    for e in result.events:
        colour = "red" if e.kind == "diverged" else "yellow"
        console.print(f"  [{colour}]{e.kind}[/] at t = {e.time:.4f} s ({e.where}): {e.detail}",
                      highlight=False)
    say(f"  results in {out}")
    if exit_code(result):
        raise typer.Exit(code=exit_code(result))


def _fmt(x, unit="", scale=1.0) -> str:
    return "n/a" if x is None else f"{x * scale:.3f}{unit}"


def register(app: typer.Typer) -> None:
    @app.command()
    def braking(
        example: Path = VEHICLE,
        out: Path = typer.Option(Path("out/braking"), "--out", help="output folder"),
        variant: str = VARIANT,
        speed: float = typer.Option(10.0, help="speed before braking (m/s)"),
        decel_g: float = typer.Option(1.0, "--decel-g", help="target deceleration (g)"),
        bias: float = typer.Option(0.6, help="front share of the brake torque"),
        end_speed: float = typer.Option(2.0, "--end-speed", help="speed where braking ends "
                                        "(m/s, >= 1)"),
        ramp: float = typer.Option(2.0, help="time to reach the speed (s)"),
        hold: float = typer.Option(0.3, help="time at speed before braking (s)"),
        modes: Optional[int] = MODES,
        order: int = ORDER,
        elements: int = ELEMENTS,
        no_occupants: bool = NO_OCCUPANTS,
    ):
        """Straight-line braking on the slip tyre: speed ramp by the rear drive, then brake
        torque on all four wheels (reacted on the uprights) at a target deceleration with a
        front/rear bias. Events: wheel lock, friction limit, wheel lift."""
        _execute(example, variant, no_occupants, out, lambda analysis: analysis.BrakingOptions(
            speed=speed, decel=decel_g * G, bias=bias, end_speed=end_speed, ramp_time=ramp,
            hold_time=hold, **_modes(modes), mesh=_mesh(order, elements)), "braking",
            lambda s: f"steady deceleration {_fmt(s.get('steady_deceleration_g'), ' g')} "
                      f"(target {s['target_deceleration_g']:.3f} g)")

    @app.command()
    def launch(
        example: Path = VEHICLE,
        out: Path = typer.Option(Path("out/launch"), "--out", help="output folder"),
        variant: str = VARIANT,
        speed: float = typer.Option(3.0, help="speed where the launch starts (m/s)"),
        launch_time: float = typer.Option(1.5, "--launch-time", help="launch time (s)"),
        time: Optional[float] = deprecated("--time", "--launch-time"),
        max_torque: float = typer.Option(1500.0, "--max-torque", help="drive torque limit "
                                         "at the rear wheels (N m)"),
        ramp: float = typer.Option(1.0, help="time to reach the start speed (s)"),
        hold: float = typer.Option(0.3, help="time at the start speed (s)"),
        modes: Optional[int] = MODES,
        order: int = ORDER,
        elements: int = ELEMENTS,
        no_occupants: bool = NO_OCCUPANTS,
    ):
        """The launch at the rear tyres' traction limit: a slip-ratio controller holds the
        rear slip at the Magic Formula's peak. Events: front wheel lift, torque limit."""
        launch_time = renamed(launch_time, time, "--launch-time", "--time", 1.5)
        _execute(example, variant, no_occupants, out, lambda analysis: analysis.LaunchOptions(
            speed=speed, launch_time=launch_time, max_torque=max_torque, ramp_time=ramp,
            hold_time=hold, **_modes(modes), mesh=_mesh(order, elements)), "launch",
            lambda s: f"steady acceleration {_fmt(s.get('steady_acceleration_g'), ' g')} "
                      f"(expected {s['expected']['acceleration_m_per_s2'] / G:.3f} g), rear "
                      f"slip {_fmt(s.get('steady_rear_slip_ratio'))} (peak "
                      f"{s['kappa_peak']:.3f})")

    def skidpad_options(cls, radius, direction, speed, margin, angle, ramp, hold, modes, order,
                        elements, **more):
        if angle is not None:                  # degrees on the command line; None: the spec's
            more["angle"] = math.radians(angle)
        if speed is not None:                  # None: sqrt(margin mu_y g R), the spec's default
            more.update(speed=speed, auto_speed=False)
        return cls(radius=radius, direction=direction, margin=margin, ramp_time=ramp,
                   hold_time=hold, **_modes(modes), mesh=_mesh(order, elements), **more)

    def lateral(s) -> str:
        st = s.get("steady") or {}
        return (f"speed {s['speed_m_per_s']:.3f} m/s, steady lateral acceleration "
                f"{_fmt(st.get('lateral_acceleration_g'), ' g')}, radius "
                f"{_fmt(st.get('radius_m'), ' m')} (target {s['radius_m']:.3f} m)")

    @app.command()
    def skidpad(
        example: Path = VEHICLE,
        out: Path = typer.Option(Path("out/skidpad"), "--out", help="output folder"),
        variant: str = VARIANT,
        radius: float = typer.Option(9.125, help="path radius (m; FSAE centre line 9.125)"),
        direction: str = DIRECTION,
        speed: float = typer.Option(None, help="speed (m/s); default sqrt(margin mu_y g R)"),
        margin: float = typer.Option(0.9, help="fraction of the tyres' mu_y g"),
        angle: float = typer.Option(70.0, help="yaw in the turn (deg, at most 80)"),
        ramp: float = typer.Option(2.0, help="time to reach the speed (s)"),
        hold: float = typer.Option(0.3, help="time at speed before steering (s)"),
        modes: Optional[int] = MODES,
        order: int = ORDER,
        elements: int = ELEMENTS,
        no_occupants: bool = NO_OCCUPANTS,
    ):
        """The skidpad: steady turn at the radius near the tyres' limit, the rack steered by a
        yaw-rate controller (path radius held), the speed by the rear drive."""
        _execute(example, variant, no_occupants, out, lambda analysis: skidpad_options(
            analysis.SkidpadOptions, radius, direction, speed, margin, angle, ramp, hold,
            modes, order, elements), "skidpad", lateral)

    @app.command("turn-braking")
    def turn_braking(
        example: Path = VEHICLE,
        out: Path = typer.Option(Path("out/turn-braking"), "--out", help="output folder"),
        variant: str = VARIANT,
        radius: float = typer.Option(9.125, help="path radius (m)"),
        direction: str = DIRECTION,
        speed: float = typer.Option(None, help="speed (m/s); default sqrt(margin mu_y g R)"),
        margin: float = typer.Option(0.8, help="fraction of the tyres' mu_y g"),
        decel_g: float = typer.Option(0.5, "--decel-g", help="target deceleration (g)"),
        bias: float = typer.Option(0.6, help="front share of the brake torque"),
        corner_time: float = typer.Option(0.5, "--corner-time", help="steady turn before "
                                          "braking (s)"),
        brake_time: float = typer.Option(0.4, "--brake-time", help="braking time (s)"),
        ramp: float = typer.Option(2.0, help="time to reach the speed (s)"),
        hold: float = typer.Option(0.3, help="time at speed before steering (s)"),
        modes: Optional[int] = MODES,
        order: int = ORDER,
        elements: int = ELEMENTS,
        no_occupants: bool = NO_OCCUPANTS,
    ):
        """Braking in a turn: the skidpad state, then braking at a target deceleration while
        the steering controller holds the radius. Events: combined slip, wheel lock, lift."""
        _execute(example, variant, no_occupants, out, lambda analysis: skidpad_options(
            analysis.BrakingInTurnOptions, radius, direction, speed, margin, None, ramp, hold,
            modes, order, elements, decel=decel_g * G, bias=bias,
            corner_time=corner_time, brake_time=brake_time), "turn_braking",
            lambda s: lateral(s) + f"; braking "
                      f"{_fmt(s.get('braking_deceleration_m_per_s2'), ' g', 1 / G)}")
