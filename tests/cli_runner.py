"""The CLI run in-process, shared by the command tests."""

from __future__ import annotations

from typer.testing import CliRunner

from chassisfe.cli import app

runner = CliRunner()


def run_cli(args, code=0):
    """``chassisfe ARGS`` in this process; asserts its exit code and returns the result."""
    result = runner.invoke(app, args)
    assert result.exit_code == code, result.output
    return result
