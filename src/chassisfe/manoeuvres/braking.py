"""Straight-line braking on the slip tyre (issue 14, a critical manoeuvre): from ``speed`` to
near rest at a target deceleration, brake torque on all four wheels with a front share
``bias``.

Phases after the gravity settle (``manoeuvres/on_wheels.py``): **release**, the **switch** to the
slip tyres (the tyre law) and the **ramp** to ``speed`` driven by the rear-wheel speed controller
(``tyre_force.SpeedDrive``), the **hold** at speed, then **braking**: the engine is declutched
(the rear drive off) and the brakes (``drivers.add_brakes``: a torque about each wheel's spin
axis on the wheel, reacted on its upright) follow the target speed, whose deceleration rises
linearly to ``decel`` over ``onset`` s and holds until the target reaches ``end_speed`` (above
~1 m/s: lower, the regularised slips of the tyre make it a stiff damper). The braking force
arises at the contact patches and reaches the chassis through uprights, arms and pickups.

Events: ``wheel_lock`` (a wheel's slip ratio below ``lock_slip``), ``friction_limit`` (the
target deceleration beyond what an axle's tyres give at its quasi-static load with this bias),
``wheel_lift``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar

import numpy as np

from ..errors import InputError
from ..mbd.vehicle import VehicleMBD
from ..units import STANDARD_GRAVITY as G
from .connector_turn import turn_variables
from .drivers import add_brakes, peak_slip_ratio
from .on_wheels import (ROLLING, acceleration_variables, axle_loads, chassis_acceleration,
                        contact_variables, prepare_wheels, static_axles, straight_phases)
from .runner import Event, Phase, RunRecord, Variable, peak_pickup_loads
from .simulate import check_positive
from .straight_line import TARGET_SHARE, StraightLine, check_fraction
from .tyres.force import SpeedController, SpeedDrive
from .wheel_turn import wheel_events


def deceleration_profile(t0: float, v0, decel: float, onset: float):
    """Target speed (m/s) and acceleration (m/s^2, negative) against time of a braking from
    ``v0()`` (m/s, known when the braking starts) at ``t0`` whose deceleration rises linearly
    to ``decel`` over ``onset`` s."""
    def accel(t):
        s = t - t0
        if s <= 0:
            return 0.0
        return -decel * (min(1.0, s / onset) if onset > 0 else 1.0)

    def speed(t):
        s = t - t0
        if s <= 0:
            return v0()
        if s <= onset:
            return v0() - 0.5 * decel * s * s / onset
        return v0() - decel * (s - 0.5 * onset)
    return speed, accel


@dataclass(frozen=True)
class Brakes:
    """The brakes' fields of a manoeuvre that brakes (straight, or in a turn), declared once.
    SI: ``decel`` the target deceleration (m/s^2, > 0), ``bias`` the front share of the brake
    torque, ``end_speed`` where the braking ends, ``onset`` (s) the deceleration's rise,
    ``brake_step`` (s), ``brakes`` the brake controller's time constants, ``lock_slip`` the
    slip ratio of a locked wheel (event). A base before the approach's spec, whose checks run
    first."""

    decel: float = G
    bias: float = 0.6
    end_speed: float = 2.0
    onset: float = 0.1
    brake_step: float = 0.005
    brakes: SpeedController = field(default=SpeedController(tau=0.1, integral_time=0.5))
    lock_slip: float = -0.3

    def __post_init__(self):
        super().__post_init__()                       # the approach's spec (StraightLine's)
        check_positive(self, ("decel", "brake_step"))
        check_fraction(self, "bias")


@dataclass(frozen=True)
class BrakingOptions(Brakes, StraightLine):
    """Straight-line braking (module docstring): the approach of :class:`StraightLine`, the
    brakes of :class:`Brakes`; ``steady_delay`` (s) after the onset before the steady
    window."""

    steady_delay: float = 0.15
    name: ClassVar[str] = "braking"

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("onset",))
        if not (1.0 <= self.end_speed < self.speed):
            raise InputError(f"must be at least 1 m/s and below the speed {self.speed:g}, got "
                             f"{self.end_speed!r}", field="end_speed")

    @property
    def brake_start(self) -> float:
        return self.hold_end

    @property
    def brake_end(self) -> float:
        return self.brake_start + 0.5 * self.onset + (self.speed - self.end_speed) / self.decel

    def steady_window(self, t: np.ndarray) -> np.ndarray:
        return (t >= self.brake_start + self.onset + self.steady_delay) & (
            t <= self.brake_end - 0.02)

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        wheels = prepare_wheels(vm, record, self.resolved_tyre())
        add_braking(vm, wheels, record, self.brake_start, self.cruise, self.decel, self.onset,
                    self.brakes, self.bias)

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        record.extra["axles"] = static_axles(vm, record)

        def brake_on(vm, record):
            record.extra["drive"].active = False           # declutched: no engine torque
            record.extra["brake_drive"].active = True
        return [*straight_phases(self, vm, record, lambda t: 0.0),
                Phase("braking", self.brake_start, self.brake_end, self.brake_step, ROLLING,
                      start=brake_on)]

    def limits(self, record: RunRecord) -> dict:
        """Per axle at the quasi-static loads of the target deceleration: the brake force
        asked (bias share of m a), the tyres' peak force (the tyre law at the load, pure
        longitudinal slip) and its slip ratio."""
        axles = record.extra["axles"]
        loads = axle_loads(axles, -self.decel)
        out = {}
        for a, share in (("front", self.bias), ("rear", 1 - self.bias)):
            n = len(axles["corners"][a])
            k, f = peak_slip_ratio(self.resolved_tyre().tyre, loads[a] / n)
            out[a] = {"load_n": loads[a], "asked_n": share * axles["mass"] * self.decel,
                      "available_n": n * f, "peak_slip_ratio": -k}
        return out

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        t = record.recorder.times()
        out = turn_variables(vm, record, lambda t: 0.0)
        out.update(contact_variables(vm, record, self.resolved_tyre(), self.ramp_start))
        out.update(brake_variables(vm, record, self, t))
        out.update(acceleration_variables(record))
        return out

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        ds = record.dataset
        out = wheel_events(ds, self.ramp_start, None, 0.0, self.brake_start)
        out.extend(lock_events(ds, self.brake_start, self.lock_slip))
        out.extend(self.approach_events(record))
        decel = self.steady_deceleration(ds)
        if decel < TARGET_SHARE * self.decel:
            out.append(Event("deceleration_not_reached", self.brake_start, "car",
                             f"steady deceleration {decel / G:.3f} g, "
                             f"{1 - decel / self.decel:.0%} short of the target "
                             f"{self.decel / G:.3f} g"))
        for a, v in self.limits(record).items():
            if v["asked_n"] > v["available_n"]:
                out.append(Event("friction_limit", self.brake_start, a,
                                 f"the {a} brakes ask {v['asked_n']:.0f} N of the tyres at "
                                 f"{v['load_n']:.0f} N load (bias {self.bias:g}), beyond "
                                 f"their peak {v['available_n']:.0f} N"))
        return out

    def attributes(self, record: RunRecord) -> dict:
        return {"speed_m_per_s": self.speed, "deceleration_m_per_s2": self.decel,
                "brake_bias_front": self.bias, "end_speed_m_per_s": self.end_speed,
                "switch_to_wheels_s": self.ramp_start, "ramp_end_s": self.ramp_start +
                self.ramp_time, "hold_end_s": self.hold_end,
                "brake_start_s": self.brake_start, "brake_end_s": self.brake_end,
                "steady_start_s": self.brake_start + self.onset + self.steady_delay,
                "vehicle_mass_kg": float(record.extra.get("mass", np.nan)),
                "tyre": self.resolved_tyre().name,
                "tyre_forces": "SAE contact axes: x heading, y right, z down; road on tyre"}

    def steady_deceleration(self, ds) -> float:
        """The chassis's mean deceleration over the steady window (m/s^2; NaN before it)."""
        if not ds.sizes["time"]:
            return math.nan
        m = chassis_acceleration(ds)
        w = self.steady_window(m["time"])
        return float(-m["ax"][w].mean()) if w.any() else math.nan

    def summary(self, record: RunRecord) -> dict:
        """The measured steady deceleration against the target, the wheel loads (steady
        braking and at the end of the hold) with the load transfer against m a h / l, slip
        ratios, and the peak pickup loads of the braking step."""
        ds = record.dataset
        out = {"speed_m_per_s": self.speed, "target_deceleration_m_per_s2": self.decel,
               "target_deceleration_g": self.decel / G, "brake_bias_front": self.bias,
               "axle_limits": self.limits(record)}
        if not ds.sizes["time"]:
            return out
        t = ds["time"].values
        i_hold = max(int(np.searchsorted(t, self.hold_end - 1e-9)) - 1, 0)
        wf = self.steady_window(t)
        axles = record.extra["axles"]
        front = list(axles["corners"]["front"])
        fz = ds["tyre_fz"]
        decel = self.steady_deceleration(ds)
        steady_fz = {str(c): float(fz.sel(corner=c).values[wf].mean()) if wf.any() else
                     math.nan for c in ds["corner"].values}
        hold_fz = {str(c): float(fz.sel(corner=c).values[i_hold]) for c in ds["corner"].values}
        front_steady = sum(steady_fz[c] for c in front)
        front_hold = sum(hold_fz[c] for c in front)
        out.update({
            "speed_at_brake_start_m_per_s": self.straight_speed(ds),
            "steady_deceleration_m_per_s2": decel, "steady_deceleration_g": decel / G,
            "deceleration_error": decel / self.decel - 1,
            "steady_window_s": [self.brake_start + self.onset + self.steady_delay,
                                self.brake_end - 0.02],
            "wheel_load_steady_n": steady_fz, "wheel_load_hold_n": hold_fz,
            "front_load_transfer_n": front_steady - front_hold,
            "front_load_transfer_m_a_h_over_l_n": axles["mass"] * decel * axles["h"]
            / axles["l"],
            "front_load_transfer_with_wheel_spin_n": load_transfer(record, decel),
            "centre_of_mass_height_m": axles["h"],
            "steady_slip_ratio": {str(c): float(ds["slip_ratio"].sel(corner=c).values[wf]
                                                .mean()) if wf.any() else math.nan
                                  for c in ds["corner"].values},
            "peak_brake_torque_n_m": {str(c): float(ds["brake_torque"].sel(corner=c).max())
                                      for c in ds["corner"].values},
            "peak_pickup_loads_braking": peak_pickup_loads(ds, t >= self.brake_start - 1e-9),
        })
        return out


def add_braking(vm: VehicleMBD, wheels, record: RunRecord, start: float, v0, decel: float,
                onset: float, controller: SpeedController, bias: float) -> None:
    """The brakes (``drivers.add_brakes``) on a speed controller following the deceleration
    profile from ``v0()`` at ``start``, off until the braking phase switches it on
    (``record.extra['brake_drive'].active``); the brake torque logged per step."""
    speed, accel = deceleration_profile(start, v0, decel, onset)
    r = float(np.mean([w.radius for w in wheels.values()]))
    drive = SpeedDrive(vm, controller, speed, accel, r, vm.total_mass)
    axle_of = {c.name: c.axle for c in vm.fe.suspension.corners}
    log: list[tuple[float, float]] = []

    class Logged:                         # the brake torque at each step, for the histories
        def torque(self, mbs, t):
            value = drive.torque(mbs, t)
            if log and t <= log[-1][0] + 1e-12:
                log[-1] = (float(t), max(0.0, -value))
            else:
                log.append((float(t), max(0.0, -value)))
            return value
    share = add_brakes(vm, wheels, Logged(), bias, axle_of)
    record.extra.update(brake_drive=drive, brake_log=log, brake_share=share,
                        brake_speed=speed)


def brake_variables(vm: VehicleMBD, record: RunRecord, m, t) -> dict[str, Variable]:
    """``brake_torque`` (time, corner) and the speed controllers' ``target_speed``."""
    log = np.array(record.extra["brake_log"] or [(0.0, 0.0)])
    total = np.where(t >= m.brake_start - 1e-9,
                     np.interp(t, log[:, 0], log[:, 1], left=0.0), 0.0)
    share = record.extra["brake_share"]
    speed = record.extra["brake_speed"]
    return {
        "brake_torque": Variable(("time", "corner"), total[:, None] * np.array(
            [share[c] for c in vm.corners])[None], "N m", "brake torque asked of the wheel "
            "(about its spin axis, against its rolling; reacted on the upright; a friction "
            "torque: applied in full while the wheel turns, fading at a lock, "
            "drivers.friction_share)"),
        "target_speed": Variable(("time",), np.array(
            [speed(x) if x >= m.brake_start else m.speed_at(x) for x in t]), "m/s",
            "the speed controllers' target")}


def lock_events(ds, start: float, lock_slip: float) -> list[Event]:
    """``wheel_lock``: the first time after ``start`` a wheel's slip ratio is below
    ``lock_slip``."""
    t = ds["time"].values
    braking = t >= start - 1e-9
    out = []
    for c in ds["corner"].values:
        k = ds["slip_ratio"].sel(corner=c).values
        lock = np.flatnonzero(braking & (k < lock_slip))
        if len(lock):
            out.append(Event("wheel_lock", float(t[lock[0]]), str(c),
                             f"slip ratio {k[lock[0]]:.2f} below {lock_slip:g}: the wheel "
                             "locks"))
    return out


def load_transfer(record: RunRecord, decel: float) -> float:
    """The front axle's load gain (N) in steady braking at ``decel`` (m/s^2): m a h / l plus
    the wheels' spin deceleration, sum J a / (r l) (their angular momentum's change pitches
    the car too)."""
    axles, wheels = record.extra["axles"], record.extra["wheels"]
    spin = sum(w.spin_inertia / w.radius for w in wheels.values())
    return (axles["mass"] * axles["h"] + spin) * decel / axles["l"]
