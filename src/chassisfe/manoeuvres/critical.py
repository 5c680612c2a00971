"""The critical manoeuvres of issue 14 on the flexible car with driver and engine, on the slip
tyre (the vehicle's Magic Formula set, ``tyres:`` in vehicle.yaml): straight-line braking
(``manoeuvres/braking.py``), the launch at the rear tyres' traction limit
(``manoeuvres/launch.py``), the
skidpad and braking in a turn (``manoeuvres/skidpad.py``). The single-wheel bump is the bump's
``corners`` option (``manoeuvres/bump.py``).

Each has its options (a dataclass on :class:`~chassisfe.manoeuvres.simulate.ManoeuvreOptions`,
checked in ``__post_init__``) and ``run_*(vehicle, options)`` through
:func:`~chassisfe.manoeuvres.simulate.simulate`. The approach is the same for all: gravity
settle, release, the switch to the slip tyres and a speed ramp to ``speed`` over ``ramp_time``
by the rear-wheel speed controller, ``hold_time`` at speed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

from ..errors import InputError
from .braking import Braking
from .launch import Launch
from .skidpad import SKIDPAD_RADIUS, Skidpad, TurnBraking
from .tyres.force import SpeedController
from .tyres.models import SlipTyre
from .tyres.wheels import MAX_YAW
from ..model.vehicle import Vehicle
from ..units import STANDARD_GRAVITY
from .simulate import ManoeuvreOptions, ManoeuvreResult, _check_positive, simulate
from .turn import TurnOptions, steer_table, steering_input

G = STANDARD_GRAVITY
#: the speed controller in a turn near the limit: the slip angles' drag (m a_y sin alpha, a
#: third of the weight's worth at 0.9 g) needs a quicker integral than the straight ramp
TURN_SPEED = SpeedController(tau=0.2, integral_time=0.3)


@dataclass(frozen=True)
class SlipOptions(ManoeuvreOptions):
    """Shared: the approach (``speed``, ``ramp_time``, ``hold_time``; ``ramp_step`` s) and the
    slip tyre's low-speed regularisation ``v_low`` (m/s)."""

    speed: float = 10.0
    ramp_time: float = 2.0
    hold_time: float = 0.3
    ramp_step: float = 0.01
    v_low: float = 1.0

    def __post_init__(self):
        super().__post_init__()
        _check_positive(self, ("ramp_step", "v_low"))

    def slip_tyre(self, vehicle: Vehicle) -> SlipTyre:
        tyre = SlipTyre.from_options(self, vehicle)
        return replace(tyre, v_low=self.v_low)

    def approach(self, vehicle: Vehicle) -> dict:
        return dict(speed=self.speed, tyre=self.slip_tyre(vehicle), ramp_time=self.ramp_time,
                    hold_time=self.hold_time, ramp_step=self.ramp_step)


def _check_fraction(options, name: str) -> None:
    value = getattr(options, name)
    if not (isinstance(value, (int, float)) and 0 <= value <= 1):
        raise InputError(f"must be in 0..1, got {value!r}", field=name)


@dataclass(frozen=True)
class BrakingOptions(SlipOptions):
    """Straight-line braking from ``speed`` at ``decel`` (m/s^2) to ``end_speed`` (m/s, at
    least 1: below, the regularised slips stiffen), front share ``bias`` of the brake torque,
    the deceleration rising over ``onset`` s; ``brake_step`` (s)."""

    decel: float = G
    bias: float = 0.6
    end_speed: float = 2.0
    onset: float = 0.1
    brake_step: float = 0.005

    def __post_init__(self):
        super().__post_init__()
        _check_positive(self, ("decel", "brake_step", "onset"))
        _check_fraction(self, "bias")
        if not (1.0 <= self.end_speed < self.speed):
            raise InputError(f"must be at least 1 m/s and below the speed {self.speed:g}, got "
                             f"{self.end_speed!r}", field="end_speed")

    def manoeuvre(self, vehicle: Vehicle) -> Braking:
        return Braking(**self.approach(vehicle), decel=self.decel, bias=self.bias,
                       end_speed=self.end_speed, onset=self.onset, brake_step=self.brake_step)


@dataclass(frozen=True)
class LaunchOptions(SlipOptions):
    """The launch from ``speed`` (m/s, low) for ``launch_time`` s at the rear tyres' peak slip
    ratio (the Magic Formula's at their static load), the drive torque at most
    ``max_torque`` (N m at the wheels); ``launch_step`` (s)."""

    speed: float = 3.0
    ramp_time: float = 1.0
    launch_time: float = 1.5
    max_torque: float = 1500.0
    launch_step: float = 0.005

    def __post_init__(self):
        super().__post_init__()
        _check_positive(self, ("launch_time", "max_torque", "launch_step"))

    def manoeuvre(self, vehicle: Vehicle) -> Launch:
        return Launch(**self.approach(vehicle), launch_time=self.launch_time,
                      max_torque=self.max_torque, launch_step=self.launch_step)


@dataclass(frozen=True)
class SkidpadOptions(SlipOptions):
    """The skidpad: ``radius`` (m, the FSAE centre line by default), ``direction``; with
    ``auto_speed`` the speed is v = sqrt(margin mu_y g R) (mu_y the tyres' peak at the static
    load, found after the settle), else ``speed``; ``angle`` (rad, as every angle inside; the
    CLI's ``--angle`` is in degrees) of yaw in the turn (at most 80 deg on wheels),
    ``steer_time`` and ``turn_step`` (s)."""

    radius: float = SKIDPAD_RADIUS
    direction: str = "right"
    auto_speed: bool = True
    margin: float = 0.9
    angle: float = math.radians(70.0)
    steer_time: float = 0.5
    turn_step: float = 0.01

    def __post_init__(self):
        super().__post_init__()
        _check_positive(self, ("radius", "margin", "angle", "steer_time", "turn_step"))
        _check_fraction(self, "margin")     # of the tyres' peak: above 1 they cannot hold it
        if self.direction not in ("right", "left"):
            raise InputError(f"must be right or left, got {self.direction!r}",
                             field="direction")
        if self.angle > MAX_YAW:
            raise InputError(f"at most {math.degrees(MAX_YAW):.0f} deg on wheels, got "
                             f"{math.degrees(self.angle):g} deg", field="angle")

    @property
    def signed_radius(self) -> float:
        return self.radius if self.direction == "right" else -self.radius

    def slip_tyre(self, vehicle: Vehicle) -> SlipTyre:
        """The slip tyre with a speed controller quick enough for the turn's drag."""
        return replace(super().slip_tyre(vehicle), controller=TURN_SPEED)

    def steering(self, vehicle: Vehicle) -> dict:
        rack = steering_input(vehicle, TurnOptions(radius=self.radius,
                                                   direction=self.direction, tyre="slip"))
        return dict(radius=self.signed_radius, rack_travel=rack,
                    steer=steer_table(vehicle, rack), margin=self.margin,
                    angle=self.angle, steer_time=self.steer_time,
                    turn_step=self.turn_step)

    def approach(self, vehicle: Vehicle) -> dict:
        out = super().approach(vehicle)
        if self.auto_speed:
            out["speed"] = 0.0
        return out

    def manoeuvre(self, vehicle: Vehicle) -> Skidpad:
        return Skidpad(**self.approach(vehicle), **self.steering(vehicle))


@dataclass(frozen=True)
class BrakingInTurnOptions(SkidpadOptions):
    """The skidpad state for ``corner_time`` s, then braking at ``decel`` (m/s^2, front share
    ``bias``) for ``brake_time`` s while the steering controller holds the radius."""

    margin: float = 0.8
    angle: float = math.radians(75.0)
    decel: float = 0.5 * G
    bias: float = 0.6
    corner_time: float = 0.5
    brake_time: float = 0.4
    brake_step: float = 0.005

    def __post_init__(self):
        super().__post_init__()
        _check_positive(self, ("decel", "corner_time", "brake_time", "brake_step"))
        _check_fraction(self, "bias")

    def manoeuvre(self, vehicle: Vehicle) -> TurnBraking:
        st = self.steering(vehicle)
        st.pop("angle")
        return TurnBraking(**self.approach(vehicle), **st, decel=self.decel, bias=self.bias,
                           corner_time=self.corner_time, brake_time=self.brake_time,
                           brake_step=self.brake_step, angle=self.angle)


def run(vehicle: Vehicle, options, progress=None) -> ManoeuvreResult:
    """Any of the critical manoeuvres by its options (module docstring)."""
    return simulate(vehicle, options.manoeuvre(vehicle), options.model(), options, progress)
