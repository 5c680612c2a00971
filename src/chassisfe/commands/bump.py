"""``chassisfe bump``: the thesis's bump manoeuvre (6.1) on the flexible multibody vehicle."""

from __future__ import annotations

from pathlib import Path

import typer

from ..io.outdir import check_target, staged_output
from ._common import (command_line, console, exit_code, option_errors, say, select, step,
                      user_errors)


def register(app: typer.Typer) -> None:
    @app.command()
    def bump(
        example: Path = typer.Argument(..., help="vehicle folder (vehicle.yaml, suspension.yaml)"),
        out: Path = typer.Option(Path("out/bump"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant (base, rigid, ...)"),
        speed: float = typer.Option(11.176, help="speed (m/s; Table 6.2: 11.176)"),
        height: float = typer.Option(25.4, help="bump height (mm)"),
        length: float = typer.Option(101.6, help="bump length (mm)"),
        ramp: float = typer.Option(5.0, help="time to reach the speed (s)"),
        hold: float = typer.Option(4.5, help="time at speed before the bump step (s)"),
        after: float = typer.Option(0.5, help="time after the rear wheels land (s)"),
        corner: list[str] = typer.Option(None, "--corner", help="bump only this corner (LF, "
                                         "RF, LR, RR; repeat for more): the single-wheel bump "
                                         "(kerb strike); all four by default"),
        modes: int | None = typer.Option(
            None, help="fixed-interface chassis modes (Craig-Bampton; the basis adds its "
            "static-correction columns); default: those below 1 / (25 h) for the smallest "
            "time step h (docs/multibody.md)"),
        order: int = typer.Option(2, help="chassis beam order: 1 (2-node) or 2 (3-node)"),
        elements: int = typer.Option(4, help="chassis elements per member"),
        no_occupants: bool = typer.Option(False, "--no-occupants",
                                          help="leave the driver and the engine out (the "
                                               "thesis's model, 6.1)"),
    ):
        """Gravity settle, speed ramp and bump on the multibody vehicle (FFRF chassis with
        Craig-Bampton modes, connector tyres; the vehicle's driver and engine aboard unless
        --no-occupants). Writes history.nc, plots like Figs. 6.4-6.11, pickup loads and
        summary.json; warns about spring stops, wheel lift, divergence."""
        from ..manoeuvres.bump import BumpOptions
        from ..fe.mesh import MeshOptions
        from ..io.vehicle_folder import load_vehicle
        from ..report.datasets import save
        from ..report.interactive import build_report
        from ..report.manoeuvre_plots import pickup_axles, plot_all
        from ..report.summary import write_json

        with user_errors():
            check_target(out)
            with option_errors({"ramp_time": "--ramp", "hold_time": "--hold",
                                "n_modes": "--modes", "corners": "--corner"}):
                options = BumpOptions(speed=speed, height=height * 1e-3, length=length * 1e-3,
                                      ramp_time=ramp, hold_time=hold, after=after,
                                      corners=tuple(corner) if corner else None,
                                      n_modes=modes, mesh=MeshOptions(
                                          order=order, elements_per_member=elements))
            with step("reading the vehicle"):
                vehicle = select(load_vehicle(example), variant)
                if no_occupants:
                    vehicle = vehicle.without_occupants()
            with option_errors({"corners": "--corner"}):
                options.resolve(vehicle)
            say(f"  occupants: {', '.join(vehicle.occupants.names) or 'none'}")
            result = _run_with_progress(vehicle, options)
            with step(f"writing {out}"), staged_output(out) as stage:
                save(result.dataset, stage / "history.nc")
                plot_all(result.dataset, stage, f"{vehicle.name} ({vehicle.variant})",
                         pickup_axles(vehicle))
                summary = result.summary()
                summary["command"] = command_line()
                summary["occupants"] = list(vehicle.occupants.names)
                write_json(stage / "summary.json", summary)
                build_report(stage, vehicle)
            _report(result, summary, out)


def _run_with_progress(vehicle, options):
    """The spec run on the vehicle with the build's stages and a bar in simulated time
    (``commands/_progress.py``)."""
    from ._progress import run_manoeuvre

    return run_manoeuvre(vehicle, options)


def basis_line(columns: int, n_modes: int | None) -> str:
    """The chassis basis as ``--modes`` counts it: ``n_modes`` fixed-interface modes (None:
    the rule's) and the static-correction columns, ``columns`` in all (summary.json's
    ``chassis_modes``: every column of the basis)."""
    if n_modes is None:
        return (f"chassis basis {columns} columns (the fixed-interface modes of the rule and "
                "the static-correction columns)")
    fixed = min(n_modes, columns)
    return (f"chassis basis {columns} columns ({fixed} fixed-interface modes, --modes, and "
            f"{columns - fixed} static-correction columns)")


def _report(result, summary, out) -> None:
    s = summary
    wall = s["wall_s"]
    gravity = s.get("gravity_step_s") or 0.0
    console.print(f"  {s['steps']} steps, {s['simulated_s']:.3f} s simulated after the "
                  f"{gravity:.3f} s gravity step (to t = {s['simulated_s'] + gravity:.3f} s) in "
                  f"{wall.get('dynamic_s', float('nan')):.1f} s "
                  f"(real-time factor {s['real_time_factor'] or float('nan'):.2f}; build "
                  f"{wall.get('build_s', 0):.1f} s, settle {wall.get('settle_s', 0):.1f} s); "
                  + basis_line(s['chassis_modes'], result.options.n_modes), highlight=False)
    loads = s["settle"]["wheel_load_n"]
    err = max(abs(e) for e in s["settle"]["relative_error"].values())
    console.print("  gravity settle: wheel loads " + ", ".join(f"{c} {f:.1f} N"
                                                             for c, f in loads.items())
                  + f" (Eqs. 6.2/6.3 within {100 * err:.2f} %)", highlight=False)
    for e in result.events:
        colour = "red" if e.kind == "diverged" else "yellow"
        console.print(f"  [{colour}]{e.kind}[/] at t = {e.time:.4f} s ({e.where}): {e.detail}",
                      highlight=False)
    peaks = sorted(s["peak_pickup_loads"].items(), key=lambda kv: -kv[1]["peak_n"])[:3]
    console.print("  largest pickup loads: " + ", ".join(f"{p} {v['peak_n']:.0f} N"
                                                         for p, v in peaks), highlight=False)
    say(f"  results in {out}")
    if exit_code(result):
        raise typer.Exit(code=exit_code(result))
