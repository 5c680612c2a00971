"""One registry of the manoeuvres by name, read by ``chassisfe loads --manoeuvres``,
``--set``/``--sweep`` and ``chassisfe optimise --refresh-manoeuvres``.

Each :class:`ManoeuvreSpec` is a manoeuvre's options dataclass (SI inside: m, s, rad, m/s^2;
checked in its ``__post_init__`` with one-line ``InputError``s naming the field), the
registry's defaults over the dataclass's (the turn the load cases use: connector tyres, a
2 s ramp), the run function ``run(vehicle, options) -> ManoeuvreResult`` and the steady
instants distilled besides the critical ones. :meth:`ManoeuvreSpec.make` builds the options
from overrides with every value checked against the field's type first (a text where a number
belongs, a number that is not finite, a field the manoeuvre does not have), so a bad
``--set``/``--sweep`` fails in the command before any model is built or any Dask worker
starts; :meth:`ManoeuvreSpec.prepare` makes the vehicle-dependent checks (the steering input
a radius needs, the tyre set, the corners of a single-wheel bump), still before the build.

Names: ``bump`` (thesis 6.1; ``corners`` makes it the single-wheel bump), ``turn`` (6.2),
``braking``, ``launch``, ``skidpad``, ``turn-braking`` (the critical manoeuvres on the slip
tyre, ``manoeuvres/braking.py``, ``launch.py``, ``skidpad.py``). A new manoeuvre plugs in
with :func:`register`.
"""

from __future__ import annotations

import dataclasses
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Callable, Literal, Mapping

from ..errors import InputError
from ..model.vehicle import Vehicle
from . import braking, bump, launch, skidpad, turn
from .simulate import simulate


@dataclass(frozen=True)
class ManoeuvreSpec:
    """A manoeuvre of the registry (module docstring). ``steady(manoeuvre)``: instants (s,
    absolute simulated time) of the built manoeuvre (``record.manoeuvre``) to distil besides
    the critical ones: the end of its steady speed hold and, where it has one, its steady
    phase. ``implies``: a field given sets others unless they are given too (the skidpad's
    ``speed`` turns its ``auto_speed`` off)."""

    name: str
    options: type
    run: Callable = simulate
    defaults: Mapping[str, object] = field(default_factory=dict)
    steady: Callable[[object], tuple[float, ...]] = lambda manoeuvre: ()
    summary: str = ""
    implies: Mapping[str, Mapping[str, object]] = field(default_factory=dict)

    def fields(self) -> dict[str, object]:
        """Field name -> its type (resolved annotations of the options dataclass); not the
        fields ``resolve(vehicle)`` fills in (``metadata={"resolved": True}``: a rack travel
        set by hand would be overwritten), nor those not given at construction."""
        hints = typing.get_type_hints(self.options)
        return {f.name: hints[f.name] for f in dataclasses.fields(self.options)
                if f.init and not f.metadata.get("resolved")}

    def value(self, name: str, value):
        """``value`` checked (and converted: an int where a float belongs, "none" for an
        optional field, "LF+RF" for a tuple of names) against the type of field ``name``; a
        one-line InputError naming the field otherwise."""
        hints = self.fields()
        if name not in hints:
            raise InputError(f"{self.name} has no field {name!r} (its fields: "
                             f"{', '.join(settable(hints))})", field=name)
        return _convert(hints[name], value, name)

    def make(self, **overrides):
        """The options: the dataclass's defaults, the registry's, then ``overrides`` (each
        checked by :meth:`value`); the dataclass's own checks (ranges, combinations) raise
        their one-line InputError naming the field."""
        given = {k: self.value(k, v) for k, v in overrides.items()}
        implied = {k: v for name in given for k, v in self.implies.get(name, {}).items()
                   if k not in given}
        return self.options(**{**self.defaults, **implied, **given})

    def prepare(self, vehicle: Vehicle, options) -> None:
        """The checks that need the vehicle, before anything is built: the spec resolved on
        it (``options.resolve(vehicle)``: the steering input for the radius, the tyre set,
        the bumped corners)."""
        options.resolve(vehicle)


def settable(hints: Mapping[str, object]) -> list[str]:
    """The fields a command line can set (numbers, flags, names; not nested settings)."""
    return [k for k, t in hints.items() if _kind(t) is not None]


def _kind(tp):
    """The scalar kind of a field type: float, int, bool, str, a Literal's values, a tuple
    of names, or None (a nested dataclass: not settable from text); with Optional."""
    args = typing.get_args(tp)
    origin = typing.get_origin(tp)
    if origin in (typing.Union, types.UnionType):
        inner = [a for a in args if a is not type(None)]
        return _kind(inner[0]) if len(inner) == 1 else None
    if origin is Literal:
        return ("literal", args)
    if origin is tuple and args and args[0] is str:
        return "names"
    return tp if tp in (float, int, bool, str) else None


def _optional(tp) -> bool:
    return type(None) in typing.get_args(tp)


def _convert(tp, value, name: str):
    kind = _kind(tp)
    if _optional(tp) and (value is None or (isinstance(value, str)
                                            and value.strip().lower() == "none")):
        return None
    if kind is None:                      # a nested setting: only its own type from Python
        origin = typing.get_origin(tp)
        allowed = tuple(a for a in typing.get_args(tp) if isinstance(a, type)) if origin \
            else (tp,)
        if isinstance(value, allowed):
            return value
        raise InputError(f"is not a number or a name, it cannot be set from the command "
                         f"line (got {value!r})", field=name)
    if kind is float:
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise InputError(f"must be a number, got {value!r}", field=name)
        if not math.isfinite(value):
            raise InputError(f"must be a finite number, got {value!r}", field=name)
        return float(value)
    if kind is int:
        if isinstance(value, bool) or not isinstance(value, int):
            raise InputError(f"must be a whole number, got {value!r}", field=name)
        return value
    if kind is bool:
        if not isinstance(value, bool):
            raise InputError(f"must be true or false, got {value!r}", field=name)
        return value
    if isinstance(kind, tuple):           # a Literal
        if value not in kind[1]:
            raise InputError(f"must be one of {', '.join(map(str, kind[1]))}, got "
                             f"{value!r}", field=name)
        return value
    if kind == "names":
        if isinstance(value, str):
            value = tuple(v.strip() for v in value.split("+"))
        if not (isinstance(value, (tuple, list)) and all(isinstance(v, str) and v
                                                         for v in value)):
            raise InputError(f"must be names joined by '+' (e.g. LF+RF), got {value!r}",
                             field=name)
        return tuple(value)
    if not isinstance(value, str):        # str
        raise InputError(f"must be a name, got {value!r}", field=name)
    return value


# --- the steady instants -----------------------------------------------------------------

def _hold_end(m) -> tuple[float, ...]:
    """Just before the end of the steady speed hold (0.9 of it), after the ramp."""
    start = getattr(m, "ramp_start", m.gravity_time)
    return (start + m.ramp_time + 0.9 * m.hold_time,)


def _middle(a: float, b: float) -> tuple[float, ...]:
    return (0.5 * (a + b),) if b > a else ()


def _braking(m) -> tuple[float, ...]:
    return _hold_end(m) + _middle(m.brake_start + m.onset + m.steady_delay, m.brake_end - 0.02)


def _launch(m) -> tuple[float, ...]:
    return _hold_end(m) + _middle(m.launch_start + m.steady_delay, m.launch_end - 0.02)


def _skidpad(m) -> tuple[float, ...]:
    return _hold_end(m) + _middle(m.turn_start + m.steer_time + m.steady_delay,
                                  m.turn_end - 0.02)


def _turn_braking(m) -> tuple[float, ...]:
    return _skidpad(m) + _middle(m.brake_start + m.onset + 0.1, m.brake_end - 0.02)


# --- the registry ------------------------------------------------------------------------

MANOEUVRES: dict[str, ManoeuvreSpec] = {}


def register(spec: ManoeuvreSpec) -> None:
    """Make a manoeuvre available by its name (module docstring)."""
    MANOEUVRES[spec.name] = spec


def lookup(name: str, option: str = "--manoeuvres") -> ManoeuvreSpec:
    """The spec of ``name`` (``turn_braking`` and ``turn-braking`` alike); a one-line
    InputError at ``option`` naming the known ones otherwise."""
    key = name.strip().lower()
    for candidate in (key, key.replace("_", "-")):
        if candidate in MANOEUVRES:
            return MANOEUVRES[candidate]
    raise InputError(f"unknown manoeuvre {name.strip()!r} (one of {', '.join(MANOEUVRES)})",
                     field=option)


register(ManoeuvreSpec("bump", bump.BumpOptions, steady=_hold_end,
                       summary="the thesis's two-wheel bump (corners=LF: a kerb strike)"))
# A short connector turn: 30 m radius at 11.2 m/s (thesis 6.2.1), a 2 s ramp, the rigid
# kinematics (one yaw rate: the thesis's Eq. 6.7 pulls the front track apart over a turn,
# 21 mm in 20 deg on examples/pushrod_arb, whose springs then sit on their stops at up to
# 53 kN: loads of the kinematics, not of the car; docs/own-car.md).
register(ManoeuvreSpec("turn", turn.TurnOptions, simulate,
                       dict(tyre="connector", ramp_time=2.0, hold_time=0.5,
                            kinematics="rigid"), _hold_end,
                       "constant-radius turn (tyre=connector, rolling or slip)"))
register(ManoeuvreSpec("braking", braking.BrakingOptions, steady=_braking,
                       summary="straight-line braking on the slip tyre"))
register(ManoeuvreSpec("launch", launch.LaunchOptions, steady=_launch,
                       summary="launch at the rear tyres' traction limit"))
GIVEN_SPEED = {"speed": {"auto_speed": False}}     # a speed given is the speed driven
register(ManoeuvreSpec("skidpad", skidpad.SkidpadOptions, steady=_skidpad,
                       summary="the FSAE skidpad near the tyres' limit",
                       implies=GIVEN_SPEED))
register(ManoeuvreSpec("turn-braking", skidpad.BrakingInTurnOptions,
                       steady=_turn_braking, summary="braking in the skidpad turn",
                       implies=GIVEN_SPEED))


__all__ = ["MANOEUVRES", "ManoeuvreSpec", "lookup", "register", "settable"]
