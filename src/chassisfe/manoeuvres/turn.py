"""The constant-radius turn on the flexible multibody vehicle, on any tyre of the registry
(``manoeuvres/tyres/models.py``): the connector tyre (thesis 6.2.1,
``manoeuvres/connector_turn.py``), the rolling tyre (6.2.2)
or the Magic Formula slip tyre (7.2.1; ``manoeuvres/wheel_turn.py``).

``run(vehicle, TurnOptions(tyre=..., speed=..., radius=...))``: the steering input for
delta = l / R (Eq. 6.4) from the steering calibration (an InputError when the rack cannot reach
it), the tyre's turn manoeuvre, and a
:class:`~chassisfe.manoeuvres.simulate.ManoeuvreResult` with the histories and the summary.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np

from ..errors import InputError
from .connector_turn import KINEMATICS, ConnectorTurn, Kinematics
from .tyres.models import TYRES
from .wheel_turn import STEERING, SteerTable, Steering, WheelTurn
from .tyres.wheels import MAX_YAW
from ..model.vehicle import Vehicle
from .simulate import ManoeuvreOptions, ManoeuvreResult, simulate
from ..kinematics.steering import front_track, mean_steer, rack_range, rack_travel_for_radius

Direction = Literal["right", "left"]
DIRECTIONS = ("right", "left")


@dataclass(frozen=True)
class TurnOptions(ManoeuvreOptions):
    """SI. ``radius`` > 0 (m); ``direction`` "right" or "left"; ``tyre`` a name of the tyre
    registry (``manoeuvres/tyres/models.py``: connector, rolling, slip); ``angle`` of the turn
    (rad),
    ``steer_time``, ``turn_step`` and ``ramp_step`` (s): None takes the tyre's defaults;
    (:meth:`resolved`); ``kinematics`` the prescribed front wheel speeds
    (``manoeuvres/connector_turn.py``:
    "rigid", one yaw rate, the default of every tyre; "thesis", Eq. 6.7 as written);
    ``steering`` on a force-driven tyre (slip): "yaw-rate", the driver holding the line (the
    default), or "fixed" at the Eq. 6.4 input (None: the tyre's default; kinematic tyres
    are "fixed", their wheel speeds prescribe the path); ``mu`` and
    ``slip_zone`` (m/s) the rolling tyre's friction; ``blend`` (s) the connector turn's speed
    blend onto the wheel circles."""

    radius: float = 30.0
    direction: Direction = "right"
    tyre: str = "connector"
    angle: float | None = None
    steer_time: float | None = None
    turn_step: float | None = None
    ramp_step: float | None = None
    blend: float = 0.1
    kinematics: Kinematics = "rigid"
    steering: Steering | None = None
    mu: float = 1.0
    slip_zone: float = 0.05

    def __post_init__(self):
        super().__post_init__()
        if self.tyre not in TYRES:
            raise InputError(f"unknown tyre {self.tyre!r} (one of {', '.join(TYRES)})",
                             field="tyre")
        if self.direction not in DIRECTIONS:
            raise InputError(f"must be right or left, got {self.direction!r}",
                             field="direction")
        if self.kinematics not in KINEMATICS:
            raise InputError(f"must be thesis or rigid, got {self.kinematics!r}",
                             field="kinematics")
        if self.steering is not None and self.steering not in STEERING:
            raise InputError(f"must be {' or '.join(STEERING)}, got {self.steering!r}",
                             field="steering")
        if self.steering == "yaw-rate" and TYRES[self.tyre].kinematic:
            raise InputError(f"yaw-rate steering needs a force-driven tyre (slip); the "
                             f"{self.tyre} tyre's path is prescribed", field="steering")
        o = self.resolved()
        for name in ("radius", "angle", "turn_step", "ramp_step", "mu", "slip_zone"):
            value = getattr(o, name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
                raise InputError(f"must be a number > 0, got {value!r}", field=name)
        for name in ("steer_time", "blend"):
            value = getattr(o, name)
            if not (math.isfinite(value) and value >= 0):
                raise InputError(f"must be >= 0, got {value!r}", field=name)
        if TYRES[self.tyre].on_wheels and o.angle > MAX_YAW:
            raise InputError(f"a turn on wheels is limited to {math.degrees(MAX_YAW):.0f} deg "
                             f"of yaw, got {math.degrees(o.angle):.0f} (the wheels' "
                             "rotation coordinates are singular at 90 deg; docs/multibody.md)",
                             field="angle")

    def resolved(self) -> "TurnOptions":
        """These options with the tyre's defaults (``manoeuvres/tyres/models.TurnDefaults``) where
        a field
        is None; the fields themselves stay as given, so ``replace(options, tyre=...)`` takes
        the new tyre's defaults."""
        d = TYRES[self.tyre].defaults
        given = {"angle": math.radians(d.angle_deg), "steer_time": d.steer_time,
                 "turn_step": d.turn_step, "ramp_step": d.ramp_step,
                 "steering": "fixed" if TYRES[self.tyre].kinematic else "yaw-rate"}
        out = {k: v for k, v in given.items() if getattr(self, k) is None}
        return replace(self, **out) if out else self

    @property
    def signed_radius(self) -> float:
        return self.radius if self.direction == "right" else -self.radius

    def resolve(self, vehicle: Vehicle):
        """The turn manoeuvre of the tyre on ``vehicle`` (:func:`manoeuvre`)."""
        return manoeuvre(vehicle, self)


def steering_input(vehicle: Vehicle, options: TurnOptions) -> float:
    """Rack travel (m) for the mean steer l / R (Eq. 6.4), within the rack's travel and the
    range the front linkages reach; a one-line InputError otherwise."""
    s = vehicle.require_suspension()
    steered = [c for c in s.corners if c.steered]
    left = [c for c in steered if c.side < 0]
    right = [c for c in steered if c.side > 0]
    if not left or not right or s.rack is None:
        raise InputError("the turn needs a steered left and right front corner on a rack",
                         field="rack")
    lo, hi = rack_range(left[0], right[0], s.rack.travel)
    limit = 0.99 * min(-lo, hi)
    return rack_travel_for_radius(left[0], right[0], s.wheelbase(), options.signed_radius,
                                  limit)


def steer_table(vehicle: Vehicle, rack: float, points: int = 11) -> SteerTable:
    """Mean front steer against rack travel from 0 to ``rack`` (the calibration, Fig. 6.13)."""
    s = vehicle.require_suspension()
    left = next(c for c in s.corners if c.steered and c.side < 0)
    right = next(c for c in s.corners if c.steered and c.side > 0)
    racks = np.linspace(min(0.0, rack), max(0.0, rack), points)
    return SteerTable(racks, np.array([mean_steer(left, right, x) for x in racks]),
                      s.wheelbase(), front_track(left, right))


def manoeuvre(vehicle: Vehicle, options: TurnOptions):
    """The turn manoeuvre of the tyre: prescribed ground paths on connector tyres, spinning
    wheels on the others."""
    options = options.resolved()
    rack = steering_input(vehicle, options)
    tyre = TYRES[options.tyre].from_options(options, vehicle)
    common = dict(speed=options.speed, radius=options.signed_radius, rack_travel=rack,
                  angle=options.angle, ramp_time=options.ramp_time,
                  hold_time=options.hold_time, steer_time=options.steer_time,
                  turn_step=options.turn_step, ramp_step=options.ramp_step,
                  kinematics=options.kinematics)
    if not tyre.on_wheels:
        return ConnectorTurn(**common, blend=options.blend)
    return WheelTurn(**common, steer=steer_table(vehicle, rack), tyre=tyre,
                     steering=options.steering)


def run(vehicle: Vehicle, options: TurnOptions = TurnOptions(), progress=None
        ) -> ManoeuvreResult:
    """Steering input, then the turn (module docstring); bad input fails before the build."""
    return simulate(vehicle, options, progress)
