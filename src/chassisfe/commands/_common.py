"""Shared pieces of the CLI: vehicle loading, one-line errors, progress, summaries.

A command module imports at module level only what its options need to be declared (typer,
errors, the light modules of defaults such as ``model.layup``), and what its command runs
(the readers, analyses and writers) inside the command: ``chassisfe --help`` and each
command start without numpy, scipy, xarray, matplotlib or the multibody engine
(tests/test_startup.py, benchmarks/startup.py).
"""

from __future__ import annotations

import contextlib
import sys
import time

import typer
from rich.console import Console
from rich.markup import escape

from ..errors import InputError, MechanismError, SolverError, UserFunctionError

console = Console(stderr=True)

# Exit codes (README, "Exit codes"): what a script can rely on.
EXIT_OK = 0
EXIT_BUG = 1                #: an exception in a solver's Python function: a bug or bad input
EXIT_INPUT = 2              #: bad input or options: one line, nothing written
EXIT_TASKS_FAILED = 3       #: written, but a manoeuvre diverged or a Dask task failed
EXIT_INFEASIBLE = 4         #: optimise: the design is infeasible (no ``optimised`` variant)
EXIT_INTERRUPTED = 130      #: Ctrl-C


def print_error(message: str) -> None:
    """``error: <message>`` on stderr, the message printed literally (no Rich markup); shown
    with ``-q`` too (only errors are)."""
    quiet, console.quiet = console.quiet, False
    try:
        console.print(f"[bold red]error:[/] {escape(message)}", highlight=False, soft_wrap=True)
    finally:
        console.quiet = quiet


def say(message: str) -> None:
    """A line of the command's report; user text in it (paths, names) printed literally."""
    console.print(escape(message), highlight=False, soft_wrap=True)


@contextlib.contextmanager
def user_errors():
    """Turn input and solver errors into one line on stderr and exit code 2."""
    try:
        yield
    except (InputError, MechanismError, SolverError) as exc:
        print_error(str(exc))
        raise typer.Exit(code=2) from None
    except UserFunctionError as exc:      # a bug or a bad profile inside the solve
        print_error(str(exc))
        raise typer.Exit(code=1) from None
    except KeyboardInterrupt:
        console.print("[bold red]interrupted[/]: nothing written", highlight=False)
        raise typer.Exit(code=130) from None


OPTION_NAMES = {"elements_per_member": "--elements", "n_modes": "--modes"}
"""Options whose name is not the field's (``MeshOptions.elements_per_member``: ``--elements``)."""


@contextlib.contextmanager
def option_errors(renames: dict[str, str] | None = None):
    """An InputError of an options dataclass (no file) names the command-line option:
    ``ramp_time`` -> ``--ramp`` through ``renames``, else ``--ramp-time``."""
    try:
        yield
    except InputError as exc:
        if exc.file is not None or not exc.field or (exc.field.startswith("-")
                                                      and exc.field not in (renames or {})):
            raise                                    # no field, or already an option's name
        renames = {**OPTION_NAMES, **(renames or {})}
        option = renames.get(exc.field, "--" + exc.field.replace("_", "-"))
        raise InputError(exc.detail, field=option) from None


@contextlib.contextmanager
def step(message: str):
    """A spinner while a step runs, then a line with its wall time."""
    t0 = time.perf_counter()
    with console.status(escape(message)):
        yield
    console.print(f"  {escape(message)} [dim]({time.perf_counter() - t0:.2f} s)[/]",
                  highlight=False)


def bounded(value: int, option: str, minimum: int = 1, maximum: int = 500) -> int:
    """A count option (``--modes``, ``--points``) in [minimum, maximum], else the one-line
    InputError naming the option."""
    if not minimum <= value <= maximum:
        raise InputError(f"must lie in {minimum}..{maximum}, got {value}", field=option)
    return value


def command_line() -> str:
    return " ".join(["chassisfe", *sys.argv[1:]])


def nodes_option():
    return typer.Option(None, "--nodes", help="Appendix B node file (instead of EXAMPLE)")


def lines_option():
    return typer.Option(None, "--lines", help="Appendix B line file (with --nodes)")


def abaqus_option():
    return typer.Option(None, "--abaqus", help="Abaqus input deck of the frame (instead of "
                        "EXAMPLE or --nodes/--lines; units from --units)")


def units_option():
    return typer.Option("in", "--units", help="units of --nodes or --abaqus: in, mm or m")


def material_option():
    return typer.Option("steel", "--material", help="tube material for --nodes/--lines")


def stations_option():
    return typer.Option(None, "--stations", help="bare frame: YAML of stations and corners "
                        "(default: derived, docs/own-car.md)")


def hardpoints_option():
    return typer.Option(None, "--hardpoints", help="bare frame: hardpoint table giving the "
                        "corners' wheel centres and pickups (docs/hardpoints.md)")


def load_any(example, nodes=None, lines=None, units: str = "in", material: str = "steel",
             abaqus=None, stations=None, hardpoints=None, need_layout: bool = True):
    """The base vehicle of a folder, or of a bare frame (``--nodes/--lines`` or ``--abaqus``,
    its stations and corners from ``--stations``, ``--hardpoints`` or derived)."""
    from ..io.bare_frame import bare_vehicle, read_frame
    from ..io.vehicle_folder import load_vehicle

    if nodes is not None or lines is not None or abaqus is not None:
        if example is not None:
            raise typer.BadParameter("give EXAMPLE, or --nodes and --lines (or --abaqus), "
                                     "not both")
        frame, source = read_frame(nodes, lines, abaqus, units, material)
        return bare_vehicle(frame, source, units, stations, hardpoints, need_layout)
    if example is None:
        raise InputError("missing: give a vehicle folder, or --nodes and --lines (or "
                         "--abaqus)", field="EXAMPLE")
    for given, option in ((stations, "--stations"), (hardpoints, "--hardpoints")):
        if given is not None:
            raise InputError("is for a bare frame: a vehicle folder gives it in vehicle.yaml "
                             "and suspension.yaml", field=option)
    return load_vehicle(example)


def select(vehicle, variant: str):
    """The vehicle as ``variant``; an unknown name is the one-line error at --variant."""
    key = (variant or "base").strip().lower()
    if key not in vehicle.variant_names():
        raise InputError(f"unknown variant {variant!r} (have: "
                         f"{', '.join(vehicle.variant_names())})", field="--variant")
    return vehicle.with_variant(key)


def load_source(example, nodes, lines, units: str, material: str, variant: str,
                abaqus=None, stations=None, hardpoints=None, need_layout: bool = False):
    """A vehicle folder or a bare frame with its variant: returns (vehicle, the source for
    the analyses: the same vehicle, a name)."""
    vehicle = select(load_any(example, nodes, lines, units, material, abaqus, stations,
                              hardpoints, need_layout), variant)
    return vehicle, vehicle, vehicle.name


def exit_code(result) -> int:
    """0 for a completed manoeuvre, 130 when Ctrl-C stopped it (the partial histories are
    written, marked ``completed: false``), 3 when it diverged."""
    if result.completed:
        return EXIT_OK
    return EXIT_INTERRUPTED if result.record.stop == "interrupted" else EXIT_TASKS_FAILED
