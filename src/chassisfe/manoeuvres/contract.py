"""The manoeuvre contract's types: phases, events, history variables, the run record and the
``Manoeuvre`` protocol (``manoeuvres/runner.py`` runs them)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Protocol

import numpy as np
import xarray as xr

from .history import Recorder
from .newton_matrix import RENEWAL_COST
from .settle import SettleResult, simulation_settings
from ..mbd.vehicle import VehicleMBD


@dataclass(frozen=True)
class SolverSettings:
    """Newton and integrator settings of a manoeuvre: generalized-alpha spectral radius
    ``rho_inf``; modified Newton's contractivity and iterations before a new Jacobian (None:
    exudyn's defaults); ``loads_jacobian``: differentiate the user loads (the slip tyre);
    ``newton_tolerance``: Newton's relative residual tolerance; ``renewal_cost``: a new
    Newton matrix's price in iterations for the rent-or-buy renewal
    (manoeuvres/newton_matrix.py)."""

    rho_inf: float = 0.8
    newton_contractivity: float | None = None
    newton_iterations: int | None = None
    loads_jacobian: bool = False
    newton_tolerance: float | None = None        # relative; None: settle.simulation_settings's
    renewal_cost: float | None = RENEWAL_COST    # iterations; None: exudyn's triggers only

    def exudyn_settings(self):
        ss = simulation_settings(rho_inf=self.rho_inf)
        newton = ss.timeIntegration.newton
        if self.newton_contractivity is not None:
            newton.modifiedNewtonContractivity = self.newton_contractivity
        if self.newton_iterations is not None:
            newton.maxModifiedNewtonIterations = self.newton_iterations
        if self.loads_jacobian:
            ss.timeIntegration.computeLoadsJacobian = 2
        if self.newton_tolerance is not None:
            newton.relativeTolerance = self.newton_tolerance
        return ss


@dataclass(frozen=True)
class Phase:
    """A stretch of a manoeuvre with one fixed step: ``pinned`` the ground DOFs held (Tables
    6.1-6.3; None keeps the previous phase's), ``start(vm, record)`` switches drivers,
    connectors and boundary conditions at ``t0`` in the current state."""

    name: str
    t0: float
    t1: float
    step: float
    pinned: tuple[str, ...] | None = None
    start: Callable[[VehicleMBD, "RunRecord"], None] | None = None

    @property
    def n_steps(self) -> int:
        return max(1, int(math.ceil((self.t1 - self.t0) / self.step - 1e-9)))


@dataclass
class Event:
    """Something a user must know about a run: ``kind`` such as ``spring_stop``,
    ``wheel_lift``, ``sliding``, ``diverged`` or ``interrupted``; ``time`` in s (simulated);
    ``where`` a corner or phase."""

    kind: str
    time: float
    where: str
    detail: str

    def as_dict(self):
        return {"kind": self.kind, "time_s": self.time, "where": self.where,
                "detail": self.detail}


@dataclass(frozen=True)
class Variable:
    """One history variable: dimensions, values, units and what it is."""

    dims: tuple[str, ...]
    values: np.ndarray
    units: str
    description: str


@dataclass
class RunRecord:
    """What a manoeuvre run produced. ``dataset`` the histories; ``completed`` False when a
    phase diverged or the run was interrupted (``stop`` says which), the histories up to
    there kept; ``extra``: what the manoeuvre noted while running (wheel radii, bodies)."""

    manoeuvre: "Manoeuvre"
    settle: SettleResult | None
    recorder: Recorder
    phases: list[Phase]
    dataset: xr.Dataset = field(default_factory=xr.Dataset)    # empty until the run ends
    events: list[Event] = field(default_factory=list)
    wall_s: dict[str, float] = field(default_factory=dict)
    steps: int = 0
    simulated_s: float = 0.0
    completed: bool = True
    stop: str = ""
    phase_wall: list = field(default_factory=list)   # (phase, steps, wall s, Newton, Jacobians)
    extra: dict = field(default_factory=dict)

    def phase_table(self) -> list[dict]:
        """Per phase: steps, wall time, Newton iterations and Jacobians (the solver's counts
        are cumulative; differences here)."""
        out, prev = [], (0, 0)
        for name, n, wall, newton, jac in self.phase_wall:
            out.append({"phase": name, "steps": n, "wall_s": wall,
                        "newton_iterations": newton - prev[0], "jacobians": jac - prev[1]})
            prev = (newton, jac)
        return out


class Manoeuvre(Protocol):
    """What a manoeuvre defines (module docstring); the runner does everything else. Its
    four values are read-only here: a frozen spec's fields, class variables or properties
    all satisfy them (mypy checks each spec against this, tests/typing_contracts.py)."""

    @property
    def name(self) -> str: ...

    @property
    def gravity_time(self) -> float: ...

    @property
    def load_steps(self) -> int: ...

    @property
    def solver(self) -> SolverSettings: ...

    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        """Add the manoeuvre's items and sensors (before the one ``Assemble``)."""

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        """The dynamic phases after the settle, drivers set up from the settled state."""

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        """History variables beyond the standard ones."""

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        """Events beyond spring stops and connector-tyre lift."""

    def attributes(self, record: RunRecord) -> dict:
        """Dataset attributes: the manoeuvre's inputs and its phase times."""

    def summary(self, record: RunRecord) -> dict:
        """The manoeuvre's own numbers for summary.json."""
