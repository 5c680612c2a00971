"""Start-up (issues 26 item 6, 28 item 1): ``import chassisfe`` imports none of the heavy
libraries; the public API is resolved on first use. The command line starts light too: its
command modules import what their options need at module level and what a command runs
inside it (commands/_common.py), so ``chassisfe --help`` and every command's ``--help``
import no numpy, scipy, xarray, pandas, matplotlib, plotly, dask or exudyn (the times:
benchmarks/startup.py); pyplot is imported in one place, after the Agg backend is chosen
(report/mpl.py)."""

import ast
import subprocess
import sys
from pathlib import Path

import chassisfe

HEAVY = ("exudyn", "xarray", "matplotlib", "scipy", "dask", "plotly")
#: what the command line must not import to start: numpy and scipy are a third of the
#: 0.5 s budget by themselves
CLI_HEAVY = HEAVY + ("pandas", "numpy", "distributed")
SRC = Path(chassisfe.__file__).parent


def _imported(code: str) -> set[str]:
    out = subprocess.run([sys.executable, "-c", code + "\nimport sys\nprint(' '.join(sorted("
                          "{m.split('.')[0] for m in sys.modules})))"],
                         capture_output=True, text=True, check=True)
    return set(out.stdout.split())


def test_import_chassisfe_is_light():
    assert not _imported("import chassisfe") & set(HEAVY)


def test_public_api_resolves_on_use():
    assert chassisfe.load_vehicle.__module__ == "chassisfe.io.vehicle_folder"
    assert set(chassisfe.__all__) <= set(dir(chassisfe))
    try:
        chassisfe.no_such_thing
    except AttributeError as e:
        assert "no_such_thing" in str(e)
    else:
        raise AssertionError("an unknown attribute must raise AttributeError")


def test_import_cli_is_light():
    assert not _imported("import chassisfe.cli") & set(CLI_HEAVY)


def test_every_command_help_is_light():
    """``chassisfe COMMAND --help`` for every command, in one fresh interpreter."""
    code = """
import contextlib, io
import typer
from chassisfe.cli import app
names = sorted(typer.main.get_command(app).commands)
assert len(names) > 15, names
for name in names:
    with contextlib.redirect_stdout(io.StringIO()):
        try:
            app([name, "--help"], prog_name="chassisfe")
        except SystemExit as e:
            assert e.code == 0, (name, e.code)
"""
    assert not _imported(code) & set(CLI_HEAVY)


def test_version():
    run = subprocess.run([sys.executable, "-m", "chassisfe", "--version"],
                         capture_output=True, text=True, timeout=120)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip() == f"chassisfe {chassisfe.__version__}"


def test_pyplot_is_imported_only_by_report_mpl():
    """Everything draws with report/mpl.py's pyplot, so Agg is chosen before pyplot is
    imported, whichever writer comes first."""
    found = []
    for path in SRC.rglob("*.py"):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            names = ([a.name for a in node.names] if isinstance(node, ast.Import) else
                     [f"{node.module}.{a.name}" for a in node.names] + [node.module or ""]
                     if isinstance(node, ast.ImportFrom) and not node.level else [])
            if any(n == "matplotlib.pyplot" or n.startswith("matplotlib.pyplot.")
                   or n == "matplotlib.use" for n in names):
                found.append(path.relative_to(SRC).as_posix())
    assert sorted(set(found)) == ["report/mpl.py"]
    assert "Agg" in _imported_backend()


def _imported_backend() -> str:
    out = subprocess.run([sys.executable, "-c", "import chassisfe.report.plots, matplotlib; "
                          "print(matplotlib.get_backend())"], capture_output=True, text=True,
                         check=True)
    return out.stdout


def _option_help(command: str, option: str) -> str:
    import typer

    from chassisfe.cli import app

    params = typer.main.get_command(app).commands[command].params
    return next(p.help for p in params if option in p.opts)


def test_help_names_every_registered_manoeuvre_and_tyre():
    """The names the help texts list without importing the registries (commands/loads.py,
    commands/turn.py) are the registries' names."""
    from chassisfe.manoeuvres.registry import MANOEUVRES
    from chassisfe.commands.loads import MANOEUVRE_NAMES
    from chassisfe.manoeuvres.tyres.models import TYRES

    assert MANOEUVRE_NAMES.split(", ") == list(MANOEUVRES)
    assert MANOEUVRE_NAMES in _option_help("loads", "--manoeuvres")
    tyre_help = _option_help("turn", "--tyre")
    assert all(f"{name} (" in tyre_help for name in TYRES), tyre_help
