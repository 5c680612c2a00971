"""The tyre contract: connector, rolling and Magic Formula tyres behind one protocol.

A :class:`TyreModel` declares its name, whether it rides on spinning wheels, whether the turn
prescribes its wheel speeds, its turn's defaults and its friction, and builds itself from the
options and the vehicle. A tyre on wheels (:class:`WheelTyre`) also says what it adds to the
multibody vehicle (:meth:`~WheelTyre.add`, before the one ``Assemble``; everything off), what
happens when it takes over from the connector tyres the car settled on
(:meth:`~WheelTyre.switch_on`), and what it outputs per wheel (:meth:`~WheelTyre.contact`: a
:class:`~chassisfe.manoeuvres.tyres.wheels.ContactHistory` of forces in SAE contact axes,
slips, rolling speed and contact point). ``TYRES`` is the registry: a name on the command line
or in :class:`~chassisfe.manoeuvres.turn.TurnOptions` picks the class, which gives its turn's
defaults.

- ``connector`` (thesis 3.4.6, 6.2.1): the suspension's own tyre connector to a ground node;
  the turn prescribes the front ground nodes' paths (``manoeuvres/connector_turn.py``); no
  wheels.
- ``rolling`` (6.2.2): spinning wheels on exudyn's penalty rolling discs with Coulomb friction
  ``mu``; the front wheels' spin is driven (``manoeuvres/wheel_turn.py``).
- ``slip`` (7.2.1): spinning wheels carrying a slip-based tyre law
  (``manoeuvres/tyres/force.py``; the law a vehicle input, ``tyres:`` in vehicle.yaml: the
  Pacejka Magic Formula, or any law of ``model/tyre_law.TYRE_LAWS``); a rear-wheel speed
  controller drives, the path follows from the tyre forces.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import ClassVar, Protocol, Self

import numpy as np

from ...errors import InputError
from ...model.tyre import rolling_speed
from ...model.tyre_law import TyreLaw
from ..runner import RunRecord, SolverSettings
from .force import (SpeedController, SpeedDrive, add_rear_drive, add_slip_tyres, contact_forces,
                    couple_drive_to_chassis)
from ...mbd.vehicle import VehicleMBD
from .wheels import ContactHistory, Wheel, WheelOptions, contact_history, switch_to_wheels


@dataclass(frozen=True)
class TurnDefaults:
    """A tyre's turn settings where the user gives none: rack ramp (s), turn angle (deg,
    at most 80 on wheels, ``manoeuvres/tyres/wheels.MAX_YAW``), turn step and ramp step (s)."""

    steer_time: float
    angle_deg: float
    turn_step: float
    ramp_step: float = 0.02


class TyreModel(Protocol):
    """What every tyre model declares (module docstring); mypy checks each model against it
    (tests/typing_contracts.py)."""

    name: ClassVar[str]
    on_wheels: ClassVar[bool]
    kinematic: ClassVar[bool]        # the turn prescribes wheel speeds (Eqs. 6.5-6.9)
    defaults: ClassVar[TurnDefaults]

    @property
    def friction(self) -> float | None:
        """mu of the sliding check; None: the tyre's own law."""

    @classmethod
    def from_options(cls, options, vehicle) -> Self:
        """The tyre with its parameters from the turn's options and the vehicle."""

    def solver(self, base: SolverSettings) -> SolverSettings: ...


class WheelTyre(TyreModel, Protocol):
    """A tyre on spinning wheels (``on_wheels``): its items, its switch-on and its contact
    history, which every manoeuvre on wheels calls (``manoeuvres/on_wheels.py``)."""

    def add(self, vm: VehicleMBD, wheels: dict[str, Wheel], record: RunRecord) -> None: ...

    def switch_on(self, vm: VehicleMBD, wheels: dict[str, Wheel], record: RunRecord) -> None: ...

    def contact(self, record: RunRecord, wheels: dict[str, Wheel], t_on: float
                ) -> ContactHistory: ...


@dataclass(frozen=True)
class ConnectorTyre:
    """The thesis's connector tyre (3.4.6): a spring-damper along the kingpin axis to a ground
    node, part of every vehicle model; the turn drives the ground nodes
    (``manoeuvres/connector_turn.py``)."""

    name: ClassVar[str] = "connector"
    on_wheels: ClassVar[bool] = False
    kinematic: ClassVar[bool] = True
    defaults: ClassVar[TurnDefaults] = TurnDefaults(steer_time=0.5, angle_deg=90.0,
                                                    turn_step=0.005)
    friction: float | None = None

    @classmethod
    def from_options(cls, options, vehicle) -> "ConnectorTyre":
        return cls()

    def solver(self, base: SolverSettings) -> SolverSettings:
        return base


@dataclass(frozen=True)
class RollingTyre:
    """Rigid rolling disc with regularised Coulomb friction ``mu`` (full at the slip velocity
    ``slip_zone``, m/s) on the tyre's radial rate (``manoeuvres/tyres/wheels.py``)."""

    name: ClassVar[str] = "rolling"
    on_wheels: ClassVar[bool] = True
    kinematic: ClassVar[bool] = True
    # on wheels 0.01 s gives the 0.005 s turn to 3e-5
    defaults: ClassVar[TurnDefaults] = TurnDefaults(steer_time=1.0, angle_deg=60.0,
                                                    turn_step=0.01)
    mu: float = 1.0
    slip_zone: float = 0.05

    @classmethod
    def from_options(cls, options, vehicle) -> "RollingTyre":
        """``options.mu`` and ``options.slip_zone`` (``TurnOptions``)."""
        return cls(mu=options.mu, slip_zone=options.slip_zone)

    @property
    def friction(self) -> float:
        return self.mu

    @property
    def wheel_options(self) -> WheelOptions:
        return WheelOptions(mu=self.mu, slip_zone=self.slip_zone)

    def add(self, vm, wheels, record) -> None:
        """The front wheels' spin follows omega = v / r (Eq. 6.10) of the turn's wheel speeds."""
        m = record.manoeuvre
        sides = {c.name: c.side for c in vm.fe.suspension.corners}
        for c in record.extra["front"]:
            vm.user["wheel_omega"][c] = (lambda t, side=sides[c], r=wheels[c].radius:
                                         -m.wheel_speed(side, t) / r)

    def switch_on(self, vm, wheels, record) -> None:
        switch_to_wheels(vm, wheels, driven=record.extra["front"])

    def contact(self, record, wheels, t_on) -> ContactHistory:
        return contact_history(record.recorder, wheels)

    def solver(self, base: SolverSettings) -> SolverSettings:
        return base


@dataclass(frozen=True)
class SlipTyre:
    """The vehicle's tyre law ``tyre`` (``model/tyre_law.TyreLaw``, the Magic Formula unless its
    file names another) on every wheel (discs off, ``mu`` 0), driven by the rear
    wheels' speed ``controller``; ``v_low`` (m/s) regularises the slips near rest (0.5 did
    not converge from rest at 10 ms steps; at 11 m/s, 1.0 changes the slips by 0.4 %)."""

    name: ClassVar[str] = "slip"
    on_wheels: ClassVar[bool] = True
    kinematic: ClassVar[bool] = False
    # 10 ms at most in the speed ramp: below ~2 m/s the regularised slips (v_low) make the
    # tyre a stiff damper a 20 ms step cannot take
    defaults: ClassVar[TurnDefaults] = TurnDefaults(steer_time=1.0, angle_deg=60.0,
                                                    turn_step=0.01, ramp_step=0.01)
    tyre: TyreLaw
    controller: SpeedController = SpeedController()
    v_low: float = 1.0
    friction: float | None = None
    wheel_options: WheelOptions = field(default=WheelOptions(mu=0.0))

    @classmethod
    def from_options(cls, options, vehicle) -> "SlipTyre":
        """The vehicle's tyre law (``tyres:`` in vehicle.yaml)."""
        if vehicle.tyre is None:
            raise InputError("the slip tyre needs a tyre law, e.g. a Magic Formula set (tyres: "
                             "tyres.yaml; docs/tyres-and-masses.md)", file=vehicle.file,
                             field="tyres")
        return cls(vehicle.tyre)

    def add(self, vm, wheels, record) -> None:
        record.extra["slip_tyres"] = add_slip_tyres(vm, wheels, self.tyre, self.v_low)
        m = record.manoeuvre
        rear = tuple(c.name for c in vm.fe.suspension.corners if c.axle == "rear")
        r = float(np.mean([wheels[c].radius for c in rear]))
        drive = SpeedDrive(vm, self.controller, m.speed_at, m.target_accel, r, vm.total_mass)
        record.extra["drive_loads"] = add_rear_drive(vm, wheels, drive, rear)
        record.extra["drive"] = drive

    def switch_on(self, vm, wheels, record) -> None:
        switch_to_wheels(vm, wheels, driven=(), discs=False)
        record.extra["slip_tyres"].active = True
        record.extra["drive"].active = True
        couple_drive_to_chassis(vm, record.extra["drive_loads"])

    def contact(self, record, wheels, t_on) -> ContactHistory:
        """Re-evaluated from the recorded wheel states with the same function the loads use
        (loads are not sensors); zero before the tyres act at ``t_on``."""
        rec = record.recorder
        n, corners = len(rec.times()), tuple(wheels)
        keys = ("fx", "fy", "fz", "kappa", "alpha", "omega", "speed")
        out = {k: np.zeros((n, len(corners))) for k in keys}
        heading, point = np.zeros((n, len(corners), 3)), np.zeros((n, len(corners), 3))
        on = rec.times() > t_on + 1e-9
        for j, c in enumerate(corners):
            w = wheels[c]
            R = rec.array("wheel_rot", (c,)).reshape(n, 3, 3)
            v, om = rec.array("wheel_v_centre", (c,)), rec.array("wheel_omega", (c,))
            cs = contact_forces(self.tyre, w, rec.array("wheel_x", (c,)), v, R, om, self.v_low)
            for k in ("fx", "fy", "fz", "kappa", "alpha"):
                out[k][:, j] = np.where(on, getattr(cs, k), 0.0)
            out["omega"][:, j] = rolling_speed(om, R[:, :, 2])
            out["speed"][:, j] = np.abs(np.einsum("ni,ni->n", v, cs.heading))
            heading[:, j], point[:, j] = cs.heading, cs.point
        return ContactHistory(corners, heading=heading, point=point, **out)

    def solver(self, base: SolverSettings) -> SolverSettings:
        return replace(base, loads_jacobian=True)      # the tyre loads' stiffness


TYRES: dict[str, type] = {t.name: t for t in (ConnectorTyre, RollingTyre, SlipTyre)}
