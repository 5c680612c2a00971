"""``chassisfe loads``: the chassis's design load cases (the files of report/loads.py)."""

from __future__ import annotations

import math
from pathlib import Path
from typing import TYPE_CHECKING, Optional

import typer

from ..analyses.cluster import check_scheduler, check_workers
from ..errors import InputError
from ..io.outdir import check_target, staged_output
from ._common import (EXIT_TASKS_FAILED, bounded, command_line, console, option_errors, select,
                      step, user_errors)

if TYPE_CHECKING:
    from ..model.loadcases import AccelerationState

#: the multibody chassis's options (``MeshOptions`` and ``ModelOptions`` fields)
MBD_OPTION_NAMES = {"order": "--mbd-order", "elements_per_member": "--mbd-elements",
                    "n_modes": "--modes"}
#: ``--manoeuvres``'s help: the names of the registry (manoeuvres/registry.py; not imported
#: for the help, the registry imports every manoeuvre; tests/test_startup.py checks the list)
MANOEUVRE_NAMES = "bump, turn, braking, launch, skidpad, turn-braking"


def parse_state(text: str) -> AccelerationState:
    """``name:ax,ay,nz`` with ax, ay in g (SAE: braking ax < 0, a right turn ay > 0) and nz
    the vertical load factor, e.g. ``kerb:0,0.5,2.5``."""
    from ..model.loadcases import G, AccelerationState

    name, _, values = text.rpartition(":")
    try:
        ax, ay, nz = (float(v) for v in values.split(","))
    except ValueError:
        raise InputError(f"{text!r}: use name:ax,ay,nz (g, g, load factor)",
                         field="--state") from None
    if not name.strip():
        raise InputError(f"{text!r}: the state needs a name before the colon", field="--state")
    if not all(math.isfinite(v) for v in (ax, ay, nz)):
        raise InputError(f"{text!r}: ax, ay and nz must be finite numbers", field="--state")
    return AccelerationState(name.strip(), ax * G, ay * G, nz)


def parse_states(texts) -> tuple[AccelerationState, ...]:
    """Every ``--state``, each name once (loadcases.yaml names each case once)."""
    states = tuple(parse_state(s) for s in texts)
    seen: set[str] = set()
    for s in states:
        if s.name in seen:
            raise InputError(f"the name {s.name!r} is given twice (each state names its "
                             "load case)", field="--state")
        seen.add(s.name)
    return states


def _once(pairs, option: str) -> dict:
    out: dict = {}
    for key, value in pairs:
        if key in out:
            raise InputError(f"{key!r} is given twice", field=option)
        out[key] = value
    return out


def parse_sweep(text: str) -> tuple[str, list]:
    """``field=v1,v2,...`` or ``manoeuvre.field=...`` (the options dataclass's field, SI:
    ``speed=8,11,14``, ``bump.height=0.02,0.03``; manoeuvres/registry.py)."""
    from ..analyses.loads.tasks import parse_value

    key, sep, values = text.partition("=")
    if not sep or not key.strip() or not values.strip():
        raise InputError(f"{text!r}: use field=v1,v2,...", field="--sweep")
    return key.strip(), [parse_value(v) for v in values.split(",")]


def parse_set(text: str) -> tuple[str, object]:
    from ..analyses.loads.tasks import parse_value

    key, sep, value = text.partition("=")
    if not sep or not key.strip() or not value.strip():
        raise InputError(f"{text!r}: use field=value", field="--set")
    return key.strip(), parse_value(value)


def event_note(events: list[dict]) -> str:
    """A task's events on its progress line (a braking that locked a wheel or never reached
    its speed gives other loads than the one asked for: it must not pass unseen)."""
    if not events:
        return ""
    return "; events: " + ", ".join(f"{e['kind']} at {e['time_s']:.3f} s ({e['where']})"
                                    for e in events)


def register(app: typer.Typer) -> None:
    @app.command()
    def loads(
        example: Path = typer.Argument(..., help="vehicle folder (vehicle.yaml, suspension.yaml)"),
        out: Path = typer.Option(Path("out/loads"), "--out", help="output folder"),
        variant: str = typer.Option("base", help="chassis variant"),
        state: list[str] = typer.Option(None, "--state", help="a quasi-static state "
                                        "name:ax,ay,nz (g, g, vertical load factor); repeat "
                                        "for several; default: the standard set"),
        steering: str = typer.Option("held", help="quasi-static states: held (the driver "
                                     "holds the wheel; the rack force is the force to hold "
                                     "it) or free (the rack on its mount springs, Table 3.4)"),
        order: int = typer.Option(2, help="chassis beam order: 1 or 2"),
        elements: int = typer.Option(4, help="chassis elements per member"),
        manoeuvres: str = typer.Option("", "--manoeuvres", help="comma-separated manoeuvres "
                                       "to run and distil (" + MANOEUVRE_NAMES + ")"),
        sweep: list[str] = typer.Option(None, "--sweep", help="field=v1,v2,...: one task per "
                                        "value (SI, an options field, e.g. speed=8,11,14, or "
                                        "one manoeuvre's: bump.height=0.02,0.03); repeat for "
                                        "a product"),
        set_: list[str] = typer.Option(None, "--set", help="field=value for every manoeuvre "
                                       "that has the field, or manoeuvre.field=value (SI, "
                                       "e.g. ramp_time=0.5, skidpad.angle=0.5)"),
        workers: int = typer.Option(2, help="Dask worker processes of the embedded cluster "
                                    "(1 to 4 per core)"),
        scheduler: str = typer.Option(None, help="address of an existing Dask scheduler, "
                                      "tcp://host:port (instead of the embedded "
                                      "LocalCluster)"),
        # the multibody commands' one mesh (bump, turn, braking ...: the spec's MeshOptions(),
        # 3-node x 4; docs/cli.md). 4, not 2: at 2 the multibody car's first torsion mode on
        # its suspension is 30 % above its FE twin's (42.4 against 32.6 Hz); at 4 within
        # 0.1 % (tests/test_layouts.py). 2-node beams saved 15 % of a short bump's CPU and
        # moved its peak pickup loads by 0.1 %: not worth a second default
        mbd_order: int = typer.Option(2, help="multibody chassis beam order: 1 or 2"),
        mbd_elements: int = typer.Option(4, help="multibody chassis elements per member"),
        modes: Optional[int] = typer.Option(None, help="fixed-interface chassis modes "
                                            "(multibody, every manoeuvre); default: each "
                                            "manoeuvre's, those below 1 / (25 h) for its "
                                            "smallest time step h (docs/multibody.md)"),
    ):
        """Design load cases of the chassis: quasi-static acceleration states through the FE
        suspension (weight transfer from its own static equilibrium), the loads on every
        chassis node, the envelope per pickup and the ranking by strain energy. Writes
        loadcases.yaml (the input of the strength and optimisation studies)."""
        from ..analyses.loads import study as loads_analysis
        from ..analyses.loads.tasks import check_tasks, make_tasks, model_overrides
        from ..manoeuvres.simulate import MAX_MODES
        from ..analyses.loads.quasi_static import STEERING
        from ..fe.mesh import MeshOptions
        from ..io.vehicle_folder import load_vehicle
        from ..model.loadcases import STANDARD_STATES
        from ..report.interactive import build_report
        from ..report.loads import write_loads

        with user_errors():
            check_target(out)
            states = parse_states(state) if state else STANDARD_STATES
            if steering not in STEERING:
                raise InputError(f"must be {' or '.join(STEERING)}, got {steering!r}",
                                 field="--steering")
            with option_errors():
                mesh = MeshOptions(order=order, elements_per_member=elements)
            # every manoeuvre option, --workers and --scheduler before anything is read or
            # built (manoeuvres/registry.py, analyses/cluster.py)
            with option_errors(MBD_OPTION_NAMES):
                mbd_mesh = MeshOptions(order=mbd_order, elements_per_member=mbd_elements)
            if modes is not None:
                bounded(modes, "--modes", 1, MAX_MODES)
            check_workers(workers)
            if scheduler is not None:
                check_scheduler(scheduler)
            names = [m.strip() for m in manoeuvres.split(",") if m.strip()]
            sweeps = _once((parse_sweep(x) for x in sweep or []), "--sweep")
            fixed = _once((parse_set(x) for x in set_ or []), "--set")
            if (sweeps or fixed) and not names:
                raise InputError("sets a manoeuvre's options: give --manoeuvres too",
                                 field="--sweep" if sweeps else "--set")
            with option_errors(MBD_OPTION_NAMES):
                tasks = make_tasks(names, sweeps, fixed,
                                   model_overrides(mbd_mesh, modes)) if names else []
            with step("reading the vehicle"):
                vehicle = select(load_vehicle(example), variant)
            check_tasks(vehicle, tasks)           # steering input, tyres, corners: no build

            def progress(res, done, total):
                if res.ok:
                    s = res.distilled.summary
                    check = res.distilled.check()
                    console.print(
                        f"  [{done}/{total}] {res.task.label}: "
                        f"{'completed' if s['completed'] else s['stop']}, "
                        f"{len(res.distilled.cases)} instants, FFRF vs static up to "
                        f"{check['max_ffrf_vs_static']:.1%} (dynamic part "
                        f"{check['max_dynamic_part']:.1%}, basis truncation "
                        f"{check['max_basis_truncation']:.1%}; {res.wall_s:.1f} s)"
                        + event_note(s.get("events", [])), highlight=False, markup=False)
                else:
                    console.print(f"  [{done}/{total}] {res.task.label}: FAILED {res.error}",
                                  highlight=False, markup=False)
            label = (f"{len(states)} quasi-static states, {len(tasks)} manoeuvre tasks on "
                     + (scheduler or f"{workers} local workers"))
            console.print(f"  {label}", highlight=False, markup=False)
            result = loads_analysis.run(vehicle, states, mesh, tasks, workers, scheduler,
                                        progress, steering)
            with step(f"writing {out}"), staged_output(out) as stage:
                summary = write_loads(stage, result, command_line())
                build_report(stage, vehicle)
        for row in summary["ranking"][:12]:
            console.print(f"  {row['case']:36s} strain energy {row['strain_energy_j']:8.4f} J, "
                          f"largest pickup load {row['largest_load_n']:7.0f} N",
                          highlight=False, markup=False)
        failed = result.failed
        for t in failed:
            why = (t.error if t.distilled is None  # not t.ok
                   else f"did not complete ({t.distilled.summary['stop']})")
            console.print(f"  failed: {t.task.label}: {why}", highlight=False, markup=False)
        console.print(f"  results in {out}", highlight=False, markup=False)
        if failed:
            console.print(f"  {len(failed)} of {len(result.tasks)} manoeuvre tasks failed or "
                          f"did not complete (summary.json: failed_tasks); exit code "
                          f"{EXIT_TASKS_FAILED}", highlight=False, markup=False)
            raise typer.Exit(code=EXIT_TASKS_FAILED)
