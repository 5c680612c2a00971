"""``chassisfe correlate``: a logged run against the recreated test, with an optional
calibration (docs/testdata.md)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..analyses.testdata.calibration_parameters import PARAMETERS, PRELOAD, TUBE, check_name
from ..errors import InputError
from ..io.outdir import check_target, staged_output
from ._common import command_line, console, select, step, user_errors


def register(app: typer.Typer) -> None:
    app.command("correlate")(correlate)


def correlate(
    example: Path = typer.Argument(..., help="vehicle folder"),
    log: Path = typer.Option(..., "--log", help="logger export: MoTeC i2 CSV, AiM CSV or a "
                                                "plain CSV with a time column"),
    channel_map: Path = typer.Option(..., "--map", help="channel map (YAML)"),
    out: Path = typer.Option(Path("out/correlate"), "--out", help="output folder"),
    variant: str = typer.Option("base", help="chassis variant"),
    fit: list[str] = typer.Option(None, "--fit", help="parameter to calibrate (repeat; "
                                  f"{', '.join(PARAMETERS)}, {TUBE}GROUP or "
                                  f"{TUBE}A-B; {', '.join(PRELOAD)} on a settle)"),
    max_evaluations: int = typer.Option(12, "--max-evaluations",
                                        help="least-squares evaluations (each a run of the "
                                             "model)"),
    ramp: float = typer.Option(None, help="time to reach the logged speed (s; default "
                               "0.3 for a bump, 0.5 for a turn, the manoeuvre's own else)"),
    hold: float = typer.Option(None, help="time at speed before the test (s; default 0.1 "
                               "for a bump, 0.3 else)"),
    # the multibody commands' one mesh (docs/cli.md): at 2 elements per member (the old
    # default) the multibody car's first torsion mode is 30 % stiff (docs/loadcases.md)
    modes: int | None = typer.Option(None, help="fixed-interface chassis modes; default: "
                                     "those below 1 / (25 h) for the smallest time step h "
                                     "(docs/multibody.md)"),
    order: int = typer.Option(2, help="chassis beam order: 1 or 2"),
    elements: int = typer.Option(4, help="chassis elements per member"),
) -> None:
    """Recreate the logged test (test.kind of the map: a bump at the logged speed; a turn,
    skidpad, launch, braking or turn-braking at the logged speed, steering, yaw and
    deceleration; a static twist at the logged load; the car settled at rest), process both
    sides alike (resample, zero-phase low-pass), align by cross-correlation, and compare per
    channel (RMS, NRMS, R^2, peak error, lag); with --fit, calibrate those parameters by
    least squares with 95 % intervals. Writes metrics.csv (in
    microstrain, mm, deg/s, g, km/h under the map's channel names), overlay plots,
    history.nc, summary.json and report.html."""
    from ..analyses.testdata.calibration import calibrate, parameter_value
    from ..analyses.testdata.correlation import compare, measured_series
    from ..analyses.testdata.recreations import CorrelateOptions, logged_speed, run_test
    from ..fe.mesh import MeshOptions
    from ..io.channel_map import load_channel_map
    from ..io.logger_csv import read_log
    from ..io.vehicle_folder import load_vehicle
    from ..report.correlation import (display_metrics, metric_text, plot_overlays, summary_of,
                                      write_metrics, write_overlay_data)
    from ..report.correlation_page import build_correlation_page
    from ..report.datasets import save
    from ..report.summary import write_json
    from ._progress import EvaluationLines

    with user_errors():
        check_target(out)
        for name in fit or ():
            try:
                check_name(name)
            except InputError as exc:
                raise InputError(exc.detail, field="--fit") from None
        with step("reading the vehicle, the map and the log"):
            vehicle = select(load_vehicle(example), variant)
            cmap = load_channel_map(channel_map)
            lg = read_log(log, {c.channel: c.units for c in cmap.channels if c.units},
                          {c.channel: c.quantity for c in cmap.channels})
            series = measured_series(lg, cmap, vehicle)
            speed = logged_speed(series, cmap) if cmap.test.kind == "bump" else None
        options = CorrelateOptions(ramp_time=ramp, hold_time=hold, model_kwargs=dict(
            n_modes=modes, mesh=MeshOptions(order=order, elements_per_member=elements)))
        console.print(f"  {lg.format} log, {len(lg.channels)} mapped channels at "
                      f"{lg.sample_rate:.1f} Hz; test {cmap.test.kind}" + (
                          f", logged speed {speed:.3f} m/s" if speed else ""), highlight=False)
        if lg.ignored:
            console.print(f"  note: {len(lg.ignored)} channels not in the map, not read: "
                          + ", ".join(f"{n} ({u})" if u else n for n, u in lg.ignored.items()),
                          highlight=False)
        if fit:
            with step(f"calibrating {', '.join(fit)}"):
                for name in fit:
                    parameter_value(vehicle, name)
                cal = calibrate(vehicle, series, cmap, tuple(fit), options,
                                max_nfev=max_evaluations,
                                on_evaluation=EvaluationLines("    "))
            comparisons = {"before": cal.before, "after": cal.after}
            ds = cal.run
        else:
            with step("recreating the test"):
                ds = run_test(vehicle, series, cmap, options)
            comparisons = {"model": compare(series, ds, cmap)}
            cal = None
        with step(f"writing {out}"), staged_output(out) as stage:
            write_metrics(comparisons, stage / "metrics.csv")
            plot_overlays(comparisons, stage, vehicle.name)
            write_overlay_data(comparisons, stage / "overlays.json")
            if ds is not None:
                save(ds, stage / "history.nc")
            summary = {"command": command_line(), "vehicle": vehicle.name, "variant": variant,
                       "log": str(log), "format": lg.format, "test": cmap.test.kind,
                       "logged_speed_m_per_s": speed, "ignored_channels": lg.ignored,
                       "processing": {"rate_hz": cmap.rate, "cutoff_hz": cmap.cutoff,
                                      "order": cmap.order},
                       "comparisons": summary_of(comparisons)}
            if cal is not None:
                summary["calibration"] = cal.summary()
            write_json(stage / "summary.json", summary)
            build_correlation_page(stage)
    for tag, c in comparisons.items():
        console.print(f"  {tag}: lag {c.lag:.4f} s (log time = model time + lag), window "
                      f"{c.window[0]:.3f}-{c.window[1]:.3f} s", highlight=False)
        for n in c.metrics:
            console.print(f"    {n}: {metric_text(display_metrics(c, n))}", highlight=False)
    if cal is not None:
        for n, v in cal.summary()["parameters"].items():
            console.print(f"  {n}: {v['nominal']:.6g} -> {v['fitted']:.6g} {v['units']} "
                          f"(95 % {v['ci95'][0]:.6g}..{v['ci95'][1]:.6g})", highlight=False)
    console.print(f"  results in {out}")
