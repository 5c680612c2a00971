"""What the manoeuvres on the slip tyre that start straight share (braking, launch, the
skidpad and braking in a turn): the spec's common fields and their one set of defaults.

The approach is the same for all: the gravity settle, the release (``release_time``), the
switch to the slip tyres (the vehicle's tyre law, ``tyres:`` in vehicle.yaml; its
low-speed regularisation ``v_low``, m/s) and a speed ramp to ``speed`` (m/s) over
``ramp_time`` (s, steps of ``ramp_step``) by the rear-wheel speed controller, then
``hold_time`` (s) at speed (``manoeuvres/on_wheels.py``). SI inside. A spec is resolved on
its vehicle (:meth:`StraightLine.resolve`: the tyre set, for the skidpad the steering input)
before anything is built.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np

from ..errors import InputError
from ..model.vehicle import Vehicle
from ..units import STANDARD_GRAVITY as G
from .contract import Event, SolverSettings
from .on_wheels import WHEEL_NEWTON, SpeedRamp
from .settle import RELEASE_TIME
from .simulate import ManoeuvreOptions, check_positive
from .tyres.models import SlipTyre

#: the metadata of a field :meth:`StraightLine.resolve` fills in from the vehicle: not settable
#: from the command line (``manoeuvres/registry.ManoeuvreSpec.fields``)
RESOLVED = {"resolved": True}
#: a target reached below this share is an event (the approach's speed at the end of the
#: hold: ``speed_not_reached``; braking's deceleration: ``deceleration_not_reached``): what
#: follows is another manoeuvre than the one asked for
TARGET_SHARE = 0.95


@dataclass(frozen=True)
class StraightLine(SpeedRamp, ManoeuvreOptions):
    """The shared fields (module docstring); ``tyre`` is resolved from the vehicle
    (:meth:`resolve`), None before; ``newton`` the modified-Newton settings the tyre's
    solver starts from; ``speed_at(t)`` and ``target_accel(t)`` the speed controller's
    target."""

    # 20 fixed-interface chassis modes, not the rule's count: at these 5-10 ms steps the rule
    # (f < 1 / (25 h)) keeps none, and the basis of static-correction columns alone grows a
    # response at the end of braking in a turn that 20 modes do not show (examples/fsae2012
    # at the defaults: the largest pickup load at t = 5.495 s 1437 N against 1019 N, the FFRF
    # field's dynamic part 0.58 against 0.19; earlier instants within 1 %)
    n_modes: int | None = 20
    speed: float = 10.0
    ramp_time: float = 2.0
    hold_time: float = 0.3
    ramp_step: float = 0.01
    v_low: float = 1.0
    gravity_time: float = 1.0
    load_steps: int = 2
    release_time: float = 0.8
    newton: SolverSettings = WHEEL_NEWTON
    tyre: SlipTyre | None = field(default=None, metadata=RESOLVED)

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("ramp_step", "v_low"))
        if not self.release_time >= RELEASE_TIME:
            # shorter, the wheels take over with the settle's in-plane reactions still stored
            raise InputError(f"must be at least the settle's release of its reactions "
                             f"({RELEASE_TIME} s), got {self.release_time!r}",
                             field="release_time")

    def slip_tyre(self, vehicle: Vehicle) -> SlipTyre:
        return replace(SlipTyre.from_options(self, vehicle), v_low=self.v_low)

    def resolve(self, vehicle: Vehicle):
        """The spec with what depends on the vehicle filled in (a one-line InputError if the
        vehicle cannot run it), before anything is built."""
        return replace(self, tyre=self.slip_tyre(vehicle))

    def resolved_tyre(self) -> SlipTyre:
        if self.tyre is None:
            raise RuntimeError(f"{type(self).__name__} not resolved on a vehicle: call "
                               "resolve(vehicle) first")
        return self.tyre

    @property
    def solver(self) -> SolverSettings:
        return self.resolved_tyre().solver(self.newton)

    @property
    def hold_end(self) -> float:
        return self.ramp_start + self.ramp_time + self.hold_time

    def approach_events(self, record) -> list[Event]:
        """``speed_not_reached``: the chassis below :data:`TARGET_SHARE` of the cruise speed
        at the end of the hold, with the driven (rear) wheels' slip ratio there; nothing if
        the run ended before (its own event says why)."""
        ds = record.dataset
        t = ds["time"].values
        if not len(t) or t[-1] < self.hold_end - 1e-9:
            return []
        v, target = self.straight_speed(ds), self.cruise()
        if v >= TARGET_SHARE * target:
            return []
        i = max(int(np.searchsorted(t, self.hold_end - 1e-9)) - 1, 0)
        rear = record.extra.get("axles", {}).get("corners", {}).get("rear", ())
        slip = (max(float(ds["slip_ratio"].sel(corner=c).values[i]) for c in rear)
                if rear and "slip_ratio" in ds else float("nan"))
        return [Event("speed_not_reached", self.hold_end, "car",
                      f"{v:.2f} m/s at the end of the hold, {1 - v / target:.0%} short of "
                      f"{target:.2f} m/s (rear slip ratio {slip:.2f}): the ramp asks "
                      f"{target / self.ramp_time / G:.2f} g of the rear tyres; give a longer "
                      "--ramp (ramp_time)")]

    def straight_speed(self, ds) -> float:
        """Chassis speed at the end of the hold (m/s)."""
        i = max(int(np.searchsorted(ds["time"].values, self.hold_end - 1e-9)) - 1, 0)
        return float(np.linalg.norm(ds["chassis_v"].values[i, :2]))


def check_fraction(options, name: str) -> None:
    value = getattr(options, name)
    if not (isinstance(value, (int, float)) and 0 <= value <= 1):
        raise InputError(f"must be in 0..1, got {value!r}", field=name)
