"""Errors a user can act on: each names the file, the line and the field."""

from __future__ import annotations


class InputError(ValueError):
    """Bad input, reported in one line: ``file:line: field: message``."""

    def __init__(self, message: str, file: str | None = None, line: int | None = None,
                 field: str | None = None):
        self.file, self.line, self.field, self.detail = file, line, field, message
        where = ""
        if file is not None:
            where = f"{file}"
            if line is not None:
                where += f":{line}"
            where += ": "
        what = f"{field}: " if field else ""
        super().__init__(f"{where}{what}{message}")


class MechanismError(RuntimeError):
    """The structure can move without strain beyond what its supports allow."""

    def __init__(self, message: str, nodes: list[str]):
        self.nodes = nodes
        super().__init__(message)


class SolverError(RuntimeError):
    """A solve failed or produced non-finite numbers."""


class UserFunctionError(RuntimeError):
    """An exception inside a Python function called by the multibody solver (a load, an
    offset, a drive): a bug or a bad input, not a divergence."""


class LoadBalanceError(SolverError):
    """A load case whose loads do not balance the chassis's own inertia (a lost or doubled
    load): sum F + int b dm = 0 and the moments about the centre of mass fail to their
    tolerance. Names the case and the nodes."""
