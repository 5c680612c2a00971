"""The command line's vocabulary (docs/cli.md, "CLI vocabulary"): one option name per meaning,
one unit per quantity (accelerations in g), and the old spellings kept as hidden deprecated
aliases that still work and warn once.

A renamed option is declared twice: the new name, shown, and the old one, ``hidden=True``,
with the old meaning and unit (``--accel`` stays in m/s^2, so a script that gave it keeps
driving the same turn). The command passes both to :func:`renamed`, which returns the value to
use and warns on stderr, once per process, that the old spelling is deprecated. Light: no
import beyond typer and the errors (tests/test_startup.py).
"""

from __future__ import annotations

import typer

from ..errors import InputError
from ._common import console

#: old spelling -> new spelling, every command (docs/cli.md's table of renamed options;
#: tests/test_cli_vocabulary.py checks each old one is hidden and the new one exists)
RENAMED = {
    "--loads": "--loads-file (strength, optimise) or --twist-force (twist)",
    "--accel": "--lateral-g",
    "--maxiter": "--max-iterations",
    "--time": "--launch-time",
    "--ply-thickness-mm": "--ply-thickness",
}

_warned: set[str] = set()


def deprecated(old: str, new: str, help_: str = ""):
    """The hidden option ``old`` (the deprecated spelling of ``new``); default None."""
    return typer.Option(None, old, hidden=True, help=f"deprecated: use {new}" + (
        f" ({help_})" if help_ else ""))


def renamed(new_value, old_value, new: str, old: str, default=None, convert=None):
    """The value of an option given as ``new`` or under its deprecated spelling ``old``:
    ``new_value`` unless ``old_value`` was given (then ``convert(old_value)``, or it as it
    is), with a warning once per process; both given (``new_value`` not its ``default``): the
    one-line InputError at ``new``."""
    if old_value is None:
        return new_value
    if new_value != default:
        raise InputError(f"given also as the deprecated {old}: give {new} only", field=new)
    if old not in _warned:
        _warned.add(old)
        console.print(f"[bold yellow]warning:[/] {old} is deprecated, use {new} "
                      "(docs/cli.md)", highlight=False, soft_wrap=True)
    return convert(old_value) if convert is not None else old_value
