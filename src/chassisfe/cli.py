"""The ``chassisfe`` command line: a thin layer over analyses/.

Each module in ``chassisfe.commands`` registers its commands on the one Typer app. Start-up
is light (``chassisfe --help`` and ``chassisfe laminate`` in well under 0.5 s of CPU,
benchmarks/startup.py): the command modules import only the light modules their options
need (errors, model, io) at module level and the analyses and writers inside the command
that runs them, so no command pays for the multibody engine, xarray, matplotlib, scipy or
plotly of another (tests/test_startup.py). matplotlib's backend is chosen where pyplot is
imported (report/mpl.py).
"""

from __future__ import annotations

import importlib
import logging
import pkgutil
import sys

import typer
from rich.logging import RichHandler
from typer._click import exceptions as click  # Typer >= 0.24 raises its own copy of Click's
from typer.core import TyperGroup

from . import __version__, commands
from .commands._common import console, print_error
from .errors import InputError


def _option_name(param) -> str:
    """``--modes`` for an option (its long name), ``EXAMPLE`` for an argument."""
    if getattr(param, "param_type_name", "") == "option" and param.opts:
        return max(param.opts, key=len)
    return str(getattr(param, "name", None) or "argument").upper()


def usage_line(error: click.ClickException) -> str:
    """A Click usage error as the one line ``--option: message`` (no usage box)."""
    message = error.message
    field = None
    if isinstance(error, click.MissingParameter):
        field = _option_name(error.param) if error.param is not None else None
        kind = getattr(error.param, "param_type_name", None) or error.param_type or "value"
        message = f"missing {kind}"
    elif isinstance(error, click.BadParameter) and error.param is not None:
        field = _option_name(error.param)
    elif isinstance(error, click.NoSuchOption):
        field, message = error.option_name, "no such option"
        if error.possibilities:
            message += f" (did you mean {', '.join(sorted(error.possibilities))}?)"
    elif isinstance(error, click.BadOptionUsage):
        field = error.option_name
    return str(InputError(" ".join(str(message).split()), field=field))


class OneLineGroup(TyperGroup):
    """The app's group: a bad option or argument is one line ``error: --modes: ...`` on
    stderr with exit code 2, as every other bad input, instead of Click's usage box."""

    def main(self, args=None, prog_name=None, complete_var=None, standalone_mode=True,
             **extra):
        if not standalone_mode:
            return super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        try:
            rv = super().main(args, prog_name, complete_var, standalone_mode=False, **extra)
        except click.NoArgsIsHelpError as e:
            e.show()
            sys.exit(e.exit_code)
        except click.UsageError as e:
            print_error(usage_line(e))
            sys.exit(2)
        except click.ClickException as e:
            print_error(" ".join(e.format_message().split()))
            sys.exit(e.exit_code)
        except typer.Abort:
            print_error("aborted")
            sys.exit(1)
        sys.exit(rv if isinstance(rv, int) else 0)


app = typer.Typer(cls=OneLineGroup, add_completion=False, no_args_is_help=True,
                  help="Elastic FSAE chassis on its suspension: twist, modes, manoeuvres.")



def _version(value: bool) -> None:
    if value:
        typer.echo(f"chassisfe {__version__}")
        raise typer.Exit()


@app.callback()
def _root(verbose: int = typer.Option(0, "--verbose", "-v", count=True,
                                      help="more log messages (-v info, -vv debug)"),
          quiet: bool = typer.Option(False, "--quiet", "-q", help="errors only"),
          version: bool = typer.Option(False, "--version", callback=_version, is_eager=True,
                                       help="print the version and exit")) -> None:
    """Elastic FSAE chassis on its suspension: twist, modes, manoeuvres."""
    configure_logging(verbose, quiet)


def configure_logging(verbose: int = 0, quiet: bool = False) -> None:
    """``-q``: errors only (the progress lines too); ``-v``: chassisfe's info, ``-vv`` its
    debug; the libraries (Dask, matplotlib, numba ...) at warnings whatever the verbosity,
    so ``-vv`` is chassisfe's debug, not theirs."""
    own = logging.ERROR if quiet else (logging.WARNING, logging.INFO,
                                       logging.DEBUG)[min(verbose, 2)]
    logging.basicConfig(level=logging.ERROR if quiet else logging.WARNING,
                        format="%(name)s: %(message)s", force=True,
                        handlers=[RichHandler(console=console, show_time=False,
                                              show_path=False, markup=False)])
    logging.getLogger("chassisfe").setLevel(own)
    # the libraries follow the root: distributed's import set it to INFO, and a cluster
    # abandoned on Ctrl-C (analyses/cluster.abandon_cluster) silences asyncio and distributed
    for library in ("distributed", "asyncio"):
        logging.getLogger(library).setLevel(logging.NOTSET)
    console.quiet = quiet


for _info in sorted(pkgutil.iter_modules(commands.__path__), key=lambda m: m.name):
    if _info.name.startswith("_"):
        continue
    importlib.import_module(f"{commands.__name__}.{_info.name}").register(app)


def main() -> None:  # pragma: no cover - console entry
    app()


if __name__ == "__main__":  # pragma: no cover
    main()
