"""``chassisfe optimise``: least-mass tube gauges for the twist, frequency and strength targets
of design.yaml (the files of report/optimise.py)."""

from __future__ import annotations

from pathlib import Path

import typer

from ..analyses.cluster import check_scheduler, check_workers
from ..errors import InputError
from ..io.outdir import check_target, staged_output
from ._common import (EXIT_INFEASIBLE, EXIT_TASKS_FAILED, command_line, console,
                      option_errors, print_error, select, step, user_errors)
from ._vocabulary import deprecated, renamed


def register(app: typer.Typer) -> None:
    @app.command(name="optimise")
    def optimise_command(
        example: Path = typer.Argument(..., help="vehicle folder (vehicle.yaml)"),
        design: Path = typer.Option(None, "--design", help="design.yaml (default: the "
                                    "vehicle folder's)"),
        loads_file: Path = typer.Option(None, "--loads-file", help="loadcases.yaml; default: "
                                        "the quasi-static standard states"),
        loads: Path = deprecated("--loads", "--loads-file"),
        out: Path = typer.Option(Path("out/optimise"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant to start from"),
        generations: int = typer.Option(20, "--generations", help="NSGA-II generations "
                                        "(0: no Pareto front)"),
        pop_size: int = typer.Option(40, "--pop-size", help="NSGA-II population"),
        scheduler: str = typer.Option(None, "--scheduler", help="Dask scheduler ADDRESS "
                                      "(default: an embedded LocalCluster)"),
        workers: int = typer.Option(2, "--workers", help="LocalCluster workers (1 to 4 "
                                    "per core)"),
        max_iterations: int = typer.Option(200, "--max-iterations", help="SLSQP iterations"),
        maxiter: int = deprecated("--maxiter", "--max-iterations"),
        check: bool = typer.Option(True, "--check/--no-check", help="rerun twist, modal "
                                   "and strength on both cars at their default mesh"),
        discrete_seconds: float = typer.Option(None, "--discrete-seconds", help="cap on the "
                                               "discrete search's time (default: none)"),
        refresh_loads: bool = typer.Option(False, "--refresh-loads", help="equivalent static "
                                           "loads: recompute the quasi-static cases on the "
                                           "optimised car and optimise once more"),
        refresh_manoeuvres: str = typer.Option("", "--refresh-manoeuvres", help="with "
                                               "--refresh-loads: also these manoeuvres' "
                                               "critical instants (e.g. bump,skidpad), run "
                                               "on Dask on both cars (at chassisfe "
                                               "loads's defaults)"),
        accept_infeasible: bool = typer.Option(False, "--accept-infeasible", help="write "
                                               "the optimised variant even if the design "
                                               "misses a target (else none, exit code 4)"),
    ):
        """Tube gauges and panel layups of least mass: continuous SLSQP with analytic
        sensitivities, a discrete repair to the catalogue, whole plies and the layup rules,
        the NSGA-II front of mass against twist stiffness; writes the optimised car as the
        variant ``optimised`` of OUT/vehicle."""
        from ..analyses.loads import chassis_loads, quasi_static
        from ..analyses.design import esl, optimise
        from ..analyses.loads.tasks import check_tasks, make_tasks, model_overrides
        from ..io.design_file import load_design
        from ..io.loadcases_file import load_loadcases
        from ..io.vehicle_folder import load_vehicle
        from ..report.optimise import write_optimise, write_refresh
        from ._progress import IterationLines

        with user_errors():
            loads = renamed(loads_file, loads, "--loads-file", "--loads")
            maxiter = renamed(max_iterations, maxiter, "--max-iterations", "--maxiter", 200)
            check_target(out)
            with option_errors({"pop_size": "--pop-size", "maxiter": "--max-iterations"}):
                options = optimise.OptimiseOptions(maxiter=maxiter, pop_size=pop_size,
                                                   generations=generations,
                                                   scheduler=scheduler, workers=workers,
                                                   check=check,
                                                   discrete_seconds=discrete_seconds)
            check_workers(workers)
            if scheduler is not None:
                check_scheduler(scheduler)
            names = [m.strip() for m in refresh_manoeuvres.split(",") if m.strip()]
            if names and not refresh_loads:
                raise InputError("give --refresh-loads with it", field="--refresh-manoeuvres")
            with option_errors({"--manoeuvres": "--refresh-manoeuvres"}):
                # the multibody commands' one mesh and the mode rule (docs/cli.md)
                tasks = make_tasks(names, None, None, model_overrides(None, None)) if names \
                    else []
            if refresh_loads and loads is not None:
                raise InputError("--refresh-loads recomputes the quasi-static cases: give no "
                                 "--loads-file (refresh a manoeuvre file with chassisfe loads on "
                                 "the written variant)", field="--refresh-loads")
            with step("reading the vehicle, the design and the load cases"):
                vehicle = select(load_vehicle(example), variant)
                design_file = design if design is not None else Path(example) / "design.yaml"
                spec = load_design(design_file, vehicle.frame,
                                   [p.name for p in vehicle.panels])
                cases = (load_loadcases(loads, vehicle.chassis_node_names()) if loads is not None
                         else [c.load_case for c in quasi_static.run(vehicle).cases])
                if loads is not None and cases:
                    for note in chassis_loads.unbalance_notes(chassis_loads.run(vehicle, cases)):
                        console.print(f"  warning: {loads}: {note}", highlight=False,
                                      markup=False)
                check_tasks(vehicle, tasks)
            iterations = IterationLines("    ")
            with step(f"optimising {len(spec.groups)} gauges and {len(spec.panel_groups)} "
                      f"layups under {len(cases) + 1} load cases"):
                if refresh_loads:
                    try:
                        loop = esl.run(vehicle, spec, options, cases, tasks, iterations,
                                       iterations.phase)
                    except esl.TaskFailed as exc:         # nothing written, exit code 3
                        print_error(f"--refresh-manoeuvres: {exc}")
                        raise typer.Exit(code=EXIT_TASKS_FAILED) from None
                    result = loop.second
                else:
                    result = optimise.run(vehicle, spec, cases, options, iterations,
                                          iterations.phase)
            variant_written = result.feasible or accept_infeasible
            with step(f"writing {out}"), staged_output(out) as stage:
                summary = write_optimise(stage, result, command_line(), variant_written)
                if refresh_loads:
                    summary = write_refresh(stage, loop, summary)
        if refresh_loads:
            worst = loop.change["max"]
            console.print(f"  loads refreshed on the optimised car: the largest pickup load "
                          f"moved {worst['change_pct']:.2f} % ({worst['case']}, "
                          f"{worst['node']}); optimised again under them",
                          highlight=False, markup=False)
            moved = loop.change.get("manoeuvres")
            if moved:
                console.print(f"  the manoeuvres' envelope moved {moved['change_pct']:.2f} % "
                              f"at {moved['node']} ({moved['peak_old_n']:.0f} -> "
                              f"{moved['peak_new_n']:.0f} N)", highlight=False, markup=False)
        for label in ("initial", "continuous", "discrete"):
            s = summary[label]
            console.print(f"  {label:10s} {s['mass_kg']:.3f} kg, twist "
                          f"{s['twist_nm_per_deg']:.0f} N m/deg on rigid spiders, torsion "
                          f"{s['torsion_frequency_hz']:.2f} Hz, min RF "
                          f"{s['min_reserve_factor']:.3f}", highlight=False, markup=False)
        if not result.feasible:
            worst = "; ".join(f"{n} {v:+.3g}" for n, v in result.violations()[:3])
            console.print(f"  [bold red]infeasible[/]: the discrete design misses its targets "
                          f"(normalised constraints below 0: {worst})", highlight=False)
        if variant_written:
            console.print(f"  results in {out}; the variant: chassisfe twist {out}/vehicle "
                          "--variant optimised", highlight=False, markup=False)
        else:
            console.print(f"  results in {out}; no optimised variant written "
                          f"(--accept-infeasible writes it); exit code {EXIT_INFEASIBLE}",
                          highlight=False, markup=False)
            raise typer.Exit(code=EXIT_INFEASIBLE)
