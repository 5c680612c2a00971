"""The skidpad and braking in a turn on the slip tyre (issue 14, critical manoeuvres).

**Skidpad** (:class:`SkidpadOptions`): the steady turn on the FSAE skidpad's centre-line radius
(9.125 m) at a speed near the tyres' limit, v = sqrt(f mu_y g R) with mu_y the tyre law's
peak lateral friction at the settled car's mean static wheel load and f (``margin``) below 1,
or a given ``speed``. Phases after the gravity settle as every manoeuvre on the slip tyre
(``manoeuvres/on_wheels.py``: release, switch, speed ramp by the rear-wheel speed controller, hold),
then the **turn**: the rack ramps over ``steer_time`` to the Eq. 6.4 travel for the radius
(the feed-forward) while the steering controller (``drivers.YawRateSteering``) corrects the
steer on the yaw-rate error against v / R: the path's radius is held, whatever the slip
angles need. The speed controller keeps the speed. The turn lasts until the car has yawed by
``angle`` (at most 80 deg on wheels, ``manoeuvres/tyres/wheels.MAX_YAW``).

**Braking in a turn** (:class:`BrakingInTurnOptions`): the skidpad state, then the brakes
(``manoeuvres/braking.add_braking``) at a target deceleration while the steering controller holds
the radius; events for combined slip beyond the friction ellipse (``combined_slip``: the
tyres' (F_x / F_x,peak)^2 + (F_y / F_y,peak)^2 above 0.98 at their load), wheel lock and lift.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..mbd.vehicle import VehicleMBD
from ..model.vehicle import Vehicle
from ..units import STANDARD_GRAVITY as G
from .braking import Brakes, add_braking, brake_variables, lock_events
from .connector_turn import turn_variables
from .drivers import SteeringGains, YawRateSteering
from .on_wheels import (ROLLING, acceleration_variables, chassis_acceleration, contact_variables,
                        prepare_wheels, static_axles, straight_phases)
from .runner import Event, Phase, RunRecord, Variable, peak_pickup_loads
from .simulate import check_positive
from .straight_line import RESOLVED, StraightLine, check_fraction
from .tyres.force import SpeedController
from .turn import steer_table, steering_input
from .tyres.wheels import MAX_YAW
from .wheel_turn import SteerTable, wheel_events

SKIDPAD_RADIUS = 9.125           # m: FSAE skidpad, centre line (inner 15.25 m + 3 m) / 2


#: the speed controller in a turn near the limit: the slip angles' drag (m a_y sin alpha, a
#: third of the weight's worth at 0.9 g) needs a quicker integral than the straight ramp
TURN_SPEED = SpeedController(tau=0.2, integral_time=0.3)


@dataclass(frozen=True)
class SkidpadOptions(StraightLine):
    """The skidpad (module docstring), the approach of :class:`StraightLine`. SI: ``radius``
    (m, the FSAE centre line by default) and ``direction``; with ``auto_speed`` the speed is
    v = sqrt(margin mu_y g R) (mu_y the tyres' peak at the static load, found after the
    settle), else ``speed``; ``angle`` (rad, as every angle inside; the CLI's ``--angle`` is
    in degrees) of yaw in the turn (at most 80 deg on wheels), ``steer_time``,
    ``turn_step``, ``steady_delay`` (s after the rack ramp before the steady window);
    ``gains`` the steering controller's. Resolved on the vehicle (:meth:`resolve`):
    ``rack_travel`` the Eq. 6.4 travel for the radius and ``steer`` the calibration."""

    radius: float = SKIDPAD_RADIUS
    direction: str = "right"
    auto_speed: bool = True
    margin: float = 0.9
    angle: float = math.radians(70.0)
    steer_time: float = 0.5
    turn_step: float = 0.01
    steady_delay: float = 0.3
    gains: SteeringGains = SteeringGains()
    rack_travel: float = field(default=0.0, metadata=RESOLVED)
    steer: SteerTable | None = field(default=None, metadata=RESOLVED)
    state: dict = field(default_factory=dict, init=False, compare=False, repr=False)
    name: ClassVar[str] = "skidpad"

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("radius", "margin", "angle", "steer_time", "turn_step"))
        check_fraction(self, "margin")     # of the tyres' peak: above 1 they cannot hold it
        if self.direction not in ("right", "left"):
            raise InputError(f"must be right or left, got {self.direction!r}",
                             field="direction")
        if self.angle > MAX_YAW:
            raise InputError(f"at most {math.degrees(MAX_YAW):.0f} deg on wheels, got "
                             f"{math.degrees(self.angle):g} deg", field="angle")

    @property
    def signed_radius(self) -> float:
        """The path radius, + for a right turn (SAE y right)."""
        return self.radius if self.direction == "right" else -self.radius

    def slip_tyre(self, vehicle: Vehicle):
        """The slip tyre with a speed controller quick enough for the turn's drag."""
        return replace(super().slip_tyre(vehicle), controller=TURN_SPEED)

    def resolve(self, vehicle: Vehicle) -> "SkidpadOptions":
        """The tyre set, the rack travel for the radius and the steering calibration."""
        rack = steering_input(vehicle, self)
        return replace(super().resolve(vehicle), rack_travel=rack,
                       steer=steer_table(vehicle, rack))

    def cruise(self) -> float:
        return self.state.get("speed", 0.0) if self.auto_speed else self.speed

    @property
    def turn_start(self) -> float:
        return self.hold_end

    def steer_ramp(self, t: float) -> float:
        return min(1.0, max(0.0, (t - self.turn_start) / self.steer_time))

    def turn_time(self) -> float:
        """Steer ramp and steady turn up to ``angle`` of yaw (the ramp yaws by v/R T/2)."""
        return 0.5 * self.steer_time + self.angle * self.radius / self.cruise()

    @property
    def turn_end(self) -> float:
        return self.turn_start + self.turn_time()

    def steady_window(self, t):
        return (t >= self.turn_start + self.steer_time + self.steady_delay) & (
            t <= self.turn_end - 0.02)

    def limit_speed(self, record: RunRecord) -> dict:
        """mu_y at the mean static wheel load (the tyre law) and v = sqrt(f mu_y g R)."""
        loads = np.array(list(record.settle.vertical_load().values()))
        mu = float(self.resolved_tyre().tyre.forces(loads.mean(), 0.0, 0.0).mu_y)
        a = self.margin * mu * G
        return {"mu_y_static": mu, "mean_static_load_n": float(loads.mean()),
                "target_lateral_acceleration_m_per_s2": a,
                "speed_m_per_s": math.sqrt(a * self.radius)}

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        wheels = prepare_wheels(vm, record, self.resolved_tyre())
        slope = float(np.interp(self.rack_travel, self.steer.rack, self.steer.delta)
                      / self.rack_travel)
        ctl = YawRateSteering(vm, lambda t: self.rack_travel * self.steer_ramp(t),
                              lambda t: self.steer_ramp(t) / self.signed_radius, slope,
                              self.steer.wheelbase, self.gains, self.turn_start)
        record.extra.update(steering=ctl)
        self.prepare_more(vm, wheels, record)

    def prepare_more(self, vm, wheels, record) -> None:
        pass

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        record.extra["axles"] = static_axles(vm, record)
        record.extra["limit"] = self.limit_speed(record)
        self.state["speed"] = record.extra["limit"]["speed_m_per_s"]
        return [*straight_phases(self, vm, record, record.extra["steering"]),
                Phase("turn", self.turn_start, self.turn_end, self.turn_step, ROLLING)]

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        out = turn_variables(vm, record, record.extra["steering"].rack_at)
        out["rack_input"] = Variable(("time",), out["rack_input"].values, "m",
                                     "rack travel as steered (feed-forward Eq. 6.4 and the "
                                     "yaw-rate controller)")
        out.update(contact_variables(vm, record, self.resolved_tyre(), self.ramp_start))
        out.update(acceleration_variables(record))
        return out

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        ds = record.dataset
        out = wheel_events(ds, self.ramp_start, None, 0.0, self.turn_start)
        out.extend(self.approach_events(record))
        m = chassis_acceleration(ds)
        w = self.steady_window(m["time"])
        if w.any():
            radius = m["speed"][w] ** 2 / np.maximum(np.abs(m["ay"][w]), 1e-9)
            off = np.flatnonzero(np.abs(radius / self.radius - 1) > 0.05)
            if len(off):
                out.append(Event("radius_lost", float(m["time"][w][off[0]]), "car",
                                 f"path radius {radius[off[0]]:.2f} m, more than 5 % off "
                                 f"{self.radius:.3f} m: the tyres cannot hold it"))
        return out

    def attributes(self, record: RunRecord) -> dict:
        return {"speed_m_per_s": self.cruise(), "radius_m": self.signed_radius,
                "turn_start_s": self.turn_start, "steer_time_s": self.steer_time,
                "turn_end_s": self.turn_end, "switch_to_wheels_s": self.ramp_start,
                "hold_end_s": self.hold_end, "friction_margin": self.margin,
                "lateral_acceleration_m_per_s2": self.cruise() ** 2 / self.radius,
                "front_corners": " ".join(record.extra["front"]),
                "vehicle_mass_kg": float(record.extra.get("mass", np.nan)),
                "tyre": self.resolved_tyre().name,
                "tyre_forces": "SAE contact axes: x heading, y right, z down; road on tyre"}

    def steady(self, ds, window=None) -> dict:
        """Speed, lateral acceleration (chassis centre of mass), path radius v^2 / a, yaw
        rate and rack travel, averaged over the steady window."""
        m = chassis_acceleration(ds)
        w = self.steady_window(m["time"]) if window is None else window(m["time"])
        if not w.any():
            return {}
        yaw = np.gradient(ds["yaw"].values[m["keep"]], m["time"])
        v, a = float(m["speed"][w].mean()), float(np.abs(m["ay"][w]).mean())
        return {"speed_m_per_s": v, "lateral_acceleration_m_per_s2": a,
                "lateral_acceleration_g": a / G, "radius_m": v * v / a,
                "yaw_rate_rad_per_s": float(yaw[w].mean()),
                "longitudinal_acceleration_m_per_s2": float(m["ax"][w].mean()),
                "rack_travel_mm": float(ds["rack_input"].values[m["keep"]][w].mean() * 1e3)}

    def summary(self, record: RunRecord) -> dict:
        ds = record.dataset
        out = {"radius_m": self.radius, "direction": "right" if self.signed_radius > 0 else
               "left", "speed_m_per_s": self.cruise(), "limit": record.extra.get("limit"),
               "rack_feed_forward_mm": self.rack_travel * 1e3}
        if not ds.sizes["time"]:
            return out
        steady = self.steady(ds)
        t = ds["time"].values
        w = self.steady_window(t)
        out.update({
            "steady": steady,
            "steady_lateral_acceleration_m_per_s2": steady.get("lateral_acceleration_m_per_s2"),
            "steady_wheel_load_n": {str(c): float(ds["tyre_fz"].sel(corner=c).values[w].mean())
                                    for c in ds["corner"].values} if w.any() else {},
            "steady_slip_angle_deg": {str(c): float(np.degrees(
                ds["slip_angle"].sel(corner=c).values[w].mean())) for c in ds["corner"].values}
            if w.any() else {},
            "roll_deg_steady": float(np.degrees(ds["roll"].values[w].mean())) if w.any() else
            None,
            "peak_pickup_loads_turn": peak_pickup_loads(ds, t >= self.turn_start - 1e-9),
        })
        return out


@dataclass(frozen=True)
class BrakingInTurnOptions(Brakes, SkidpadOptions):
    """The skidpad state for ``corner_time`` s of steady turn, then braking (the brakes of
    :class:`~chassisfe.manoeuvres.braking.Brakes`, at half a g) for ``brake_time`` s (or to
    ``end_speed``), the steering controller holding the radius; ``combined_limit`` the
    friction-ellipse use counted as combined slip (event)."""

    margin: float = 0.8
    angle: float = math.radians(75.0)
    decel: float = 0.5 * G
    corner_time: float = 0.5
    brake_time: float = 0.4
    combined_limit: float = 0.98
    name: ClassVar[str] = "braking in a turn"

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("corner_time", "brake_time"))

    @property
    def brake_start(self) -> float:
        return self.turn_start + self.steer_time + self.corner_time

    @property
    def brake_end(self) -> float:
        to_end = 0.5 * self.onset + max(self.cruise() - self.end_speed, 0.0) / self.decel
        return self.brake_start + min(self.brake_time, to_end)

    @property
    def turn_end(self) -> float:
        return self.brake_start

    def steady_window(self, t):
        return (t >= self.turn_start + self.steer_time + self.steady_delay) & (
            t <= self.brake_start - 1e-9)

    def braking_window(self, t):
        return (t >= self.brake_start + self.onset + 0.1) & (t <= self.brake_end - 0.02)

    def prepare_more(self, vm, wheels, record) -> None:
        add_braking(vm, wheels, record, self.brake_start, self.cruise, self.decel, self.onset,
                    self.brakes, self.bias)

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        out = super().phases(vm, record)

        def brake_on(vm, record):
            record.extra["drive"].active = False
            record.extra["brake_drive"].active = True
        return [*out, Phase("braking", self.brake_start, self.brake_end, self.brake_step,
                            ROLLING, start=brake_on)]

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        out = super().variables(vm, record)
        out.update(brake_variables(vm, record, self, record.recorder.times()))
        fz = np.maximum(out["tyre_fz"].values, 1e-9)
        f = self.resolved_tyre().tyre.forces(fz, 0.0, 0.0)
        use = np.hypot(out["tyre_fx"].values / (f.mu_x * fz),
                       out["tyre_fy"].values / (f.mu_y * fz))
        out["combined_slip_use"] = Variable(("time", "corner"), np.where(
            out["tyre_fz"].values > 0, use, 0.0), "1", "sqrt((F_x / mu_x F_z)^2 + (F_y / "
            "mu_y F_z)^2), mu the tyre law's peaks at the load: 1 on the friction "
            "ellipse")
        return out

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        ds = record.dataset
        out = super().events(vm, record)
        out.extend(lock_events(ds, self.brake_start, self.lock_slip))
        t = ds["time"].values
        for c in ds["corner"].values:
            u = ds["combined_slip_use"].sel(corner=c).values
            hit = np.flatnonzero((t >= self.brake_start - 1e-9) & (u > self.combined_limit))
            if len(hit):
                out.append(Event("combined_slip", float(t[hit[0]]), str(c),
                                 f"combined friction use {u[hit[0]]:.3f} (braking "
                                 f"{self.decel:.2f} m/s^2 in the turn): the tyre is on its "
                                 "friction ellipse"))
        return out

    def attributes(self, record: RunRecord) -> dict:
        return {**super().attributes(record), "deceleration_m_per_s2": self.decel,
                "brake_bias_front": self.bias, "brake_start_s": self.brake_start,
                "brake_end_s": self.brake_end}

    def summary(self, record: RunRecord) -> dict:
        out = super().summary(record)
        ds = record.dataset
        out.update({"target_deceleration_m_per_s2": self.decel, "brake_bias_front": self.bias})
        if not ds.sizes["time"]:
            return out
        braking = self.steady(ds, self.braking_window)
        t = ds["time"].values
        w = self.braking_window(t)
        braked = t >= self.brake_start - 1e-9     # none when the run stopped before the brakes
        out.update({
            "braking": braking,
            "braking_deceleration_m_per_s2": -braking.get(
                "longitudinal_acceleration_m_per_s2", math.nan),
            "peak_combined_slip_use": {str(c): float(ds["combined_slip_use"].sel(
                corner=c).values[braked].max()) for c in ds["corner"].values}
            if braked.any() else {},
            "braking_wheel_load_n": {str(c): float(ds["tyre_fz"].sel(corner=c).values[w]
                                                   .mean()) for c in ds["corner"].values}
            if w.any() else {},
            "peak_pickup_loads_braking": peak_pickup_loads(ds, braked),
        })
        return out
