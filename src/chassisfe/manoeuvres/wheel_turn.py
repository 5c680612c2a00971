"""Constant-radius turns on spinning wheels (``manoeuvres/tyres/wheels.py``).

**Rolling tyre** (thesis 6.2.2, Tables 6.6-6.8), ``manoeuvres/tyres/models.RollingTyre``:

1. **gravity**: the static settle on the connector tyres, as in the bump (a rolling disc cannot
   be settled statically in exudyn); the wheels' spin locked; then **release**
   (``release_time``, at rest): the ground nodes slide (Table 6.2) and the settle's in-plane
   reactions are let go gradually (``manoeuvres/settle.py``), so the suspension relaxes its scrub
   before the discs take over (switched at once, the discs took 1.7 kN of stored in-plane force
   and slid);
2. the connector tyres are switched off and the rigid rolling discs on (friction mu, penetration
   on the tyre's radial rate); **velocity**: the front wheels' spin rate relative to their
   uprights ramps linearly to omega = v / r (Eq. 6.10) over ``ramp_time`` and holds; the rear
   wheels roll freely; the rack held (STEER NODE U1 = 0); nothing else drives the car;
3. **turn**: over ``steer_time`` the rack moves linearly to the steering input of Eq. 6.4 and
   the front wheel speeds follow: at each intermediate rack travel the mean steer delta (the
   steering calibration) gives the radius R = l / delta and Eqs. 6.5-6.9 the inside and outside
   wheel speeds (``kinematics`` as in ``manoeuvres/connector_turn.py``: "rigid", the default, v_wc
   = v R_wc / R,
   one yaw rate; "thesis", Eq. 6.7 as written, v_wc = sqrt(R_wc a), which gives the two front
   wheels speeds no rigid car rolls at: the no-slip discs fight and slide), each turned into
   omega = v_wc / r; then both are held until the car has gone ``angle`` round the circle.

**Slip tyre** (7.2.1), ``manoeuvres/tyres/models.SlipTyre``: the same settle, release and switch,
but the discs
stay off: the slip tyre of ``manoeuvres/tyres/force.py`` (vertical load from the penetration, Magic
Formula forces at the contact point) acts on each wheel; the rear wheels are driven by a torque
from a speed controller
(``SpeedController``: a PI law on the chassis's forward speed, the stand-in for engine and
differential; open differential: equal torque left and right, reacted by the chassis), the front
wheels roll freely; the rack ramps to the Eq. 6.4 input and (``steering="yaw-rate"``, the
default of ``manoeuvres/turn.py`` for this tyre) the driver holds the line: the yaw-rate
controller of ``manoeuvres/drivers.py`` corrects the steer on the yaw-rate error against v / R, as
on
the skidpad, so the path's radius is R whatever slip angles the tyres need (with
``steering="fixed"`` the rack stays at the Eq. 6.4 input and the radius follows from the tyre
forces: 2-3 % tighter on the example, which oversteers slightly).

One manoeuvre, :class:`WheelTurn`, for both: what differs is the tyre
(``manoeuvres/tyres/models.py``), which
adds its items, takes over at the switch and reports its contact per wheel.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import xarray as xr

from typing import Literal

from ..units import STANDARD_GRAVITY
from .drivers import SteeringGains, YawRateSteering
from .runner import Event, Phase, RunRecord, SolverSettings, Variable
from .on_wheels import (WHEEL_NEWTON, ROLLING, SpeedRamp, contact_variables, prepare_wheels,
                        straight_phases)
from .settle import check_release_time
from .connector_turn import Kinematics, turn_attributes, turn_summary, turn_variables
from .turn_steady import SteadyMotion, saturation, steady_motion, switch_contact
from .tyres.models import TyreModel
from ..mbd.vehicle import VehicleMBD

G = STANDARD_GRAVITY
Steering = Literal["fixed", "yaw-rate"]
STEERING = ("fixed", "yaw-rate")
#: friction use of the slip tyre counted as its limit (of its peaks at the load)
MF_LIMIT = 0.98
#: the turn's: a new Jacobian when an iteration contracts by less than 4x or after 4, and a
#: Newton tolerance of 1e-5 instead of 1e-6: the quick slip turn of benchmarks/turn_speed.py
#: took 1596 iterations and 13 Jacobians instead of 2392 and 11, lateral acceleration, roll
#: and peak pickup loads within 1e-4 (the yawing car and the tyres' speed-dependent slip
#: stiffness age a Jacobian quickly)
TURN_NEWTON = replace(WHEEL_NEWTON, newton_contractivity=0.25, newton_iterations=4,
                      newton_tolerance=1e-5)


@dataclass(frozen=True)
class SteerTable:
    """Mean front steer (rad) against rack travel (m) from the steering calibration, and the
    geometry Eqs. 6.4-6.9 need (m)."""

    rack: np.ndarray
    delta: np.ndarray
    wheelbase: float
    track: float

    def radius(self, rack: float) -> float:
        """Signed turn radius l / delta (Eq. 6.4) at a rack travel; inf when straight."""
        d = float(np.interp(rack, self.rack, self.delta))
        return math.inf if abs(d) < 1e-9 else self.wheelbase / d


@dataclass(frozen=True)
class WheelTurn(SpeedRamp):
    """Inputs (SI): ``radius`` signed (+ right turn), ``rack_travel`` the Eq. 6.4 input,
    ``steer`` the steering table, ``tyre`` a wheel tyre of ``manoeuvres/tyres/models.py``;
    ``kinematics``
    the front wheel speeds of a kinematic tyre (``manoeuvres/connector_turn.py``)."""

    # what the turn's spec gives (manoeuvres/turn.TurnOptions, the defaults there)
    speed: float
    radius: float
    rack_travel: float
    steer: SteerTable
    tyre: TyreModel
    angle: float
    ramp_time: float
    hold_time: float
    steer_time: float
    ramp_step: float
    turn_step: float
    kinematics: Kinematics
    steering: Steering
    gravity_time: float = 1.0
    load_steps: int = 2
    release_time: float = 0.8
    gains: SteeringGains = SteeringGains()
    newton: SolverSettings = TURN_NEWTON

    def __post_init__(self):
        check_release_time(self.release_time)
        if self.steering not in STEERING:
            raise ValueError(f"unknown steering {self.steering!r}")
        if self.steering == "yaw-rate" and self.tyre.kinematic:
            raise ValueError("steering='yaw-rate' needs a force-driven tyre: the "
                             f"{self.tyre.name} tyre's path is prescribed by its wheel speeds")

    @property
    def name(self) -> str:
        return f"{self.tyre.name}-tyre turn"

    @property
    def solver(self) -> SolverSettings:
        return self.tyre.solver(self.newton)

    @property
    def lateral_acceleration(self) -> float:
        return self.speed ** 2 / abs(self.radius)          # Eq. 6.5

    @property
    def turn_start(self) -> float:
        return self.ramp_start + self.ramp_time + self.hold_time

    @property
    def turn_duration(self) -> float:
        """Long enough for ``angle`` of yaw: the steer ramp's curvature grows linearly, so it
        turns the car by (v / R) steer_time / 2."""
        return 0.5 * self.steer_time + self.angle * abs(self.radius) / self.speed

    def rack_at(self, t: float) -> float:
        s = (t - self.turn_start) / self.steer_time if self.steer_time > 0 else float(
            t >= self.turn_start)
        return self.rack_travel * min(1.0, max(0.0, s))

    def wheel_speed(self, side: int, t: float) -> float:
        """Prescribed ground speed (m/s) of a front wheel (``side`` -1 left, +1 right):
        the ramp, then Eqs. 6.5-6.9 at the radius of the current rack travel."""
        v = self.speed_at(t)
        R = self.steer.radius(self.rack_at(t))
        if not math.isfinite(R) or t < self.turn_start:
            return v
        r_wc = abs(R) - math.copysign(1.0, R) * side * self.steer.track / 2   # Eq. 6.6
        if self.kinematics == "thesis":
            return math.sqrt(max(r_wc, 0.0) * v * v / abs(R))                  # Eq. 6.7
        if self.kinematics == "rigid":
            return v * r_wc / abs(R)
        raise ValueError(f"unknown kinematics {self.kinematics!r}")

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def steer_ramp(self, t: float) -> float:
        return self.rack_at(t) / self.rack_travel if self.rack_travel else 0.0

    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        prepare_wheels(vm, record, self.tyre)
        if self.steering == "yaw-rate":
            slope = float(np.interp(self.rack_travel, self.steer.rack, self.steer.delta)
                          / self.rack_travel)
            record.extra["steering"] = YawRateSteering(
                vm, self.rack_at, lambda t: self.steer_ramp(t) / self.radius, slope,
                self.steer.wheelbase, self.gains, self.turn_start + self.steer_time)

    def rack(self, record: RunRecord):
        """The rack travel against time: the Eq. 6.4 ramp, or the driver holding the line."""
        return record.extra.get("steering") or self.rack_at

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        t3 = self.turn_start
        return [*straight_phases(self, vm, record, self.rack(record)),
                Phase("turn", t3, t3 + self.turn_duration, self.turn_step, ROLLING)]

    def phase_spans(self) -> list[tuple[str, float, float]]:
        t1, t2, t3 = self.ramp_start, self.ramp_start + self.ramp_time, self.turn_start
        return [("release", self.gravity_time, t1), ("ramp", t1, t2), ("hold", t2, t3),
                ("turn", t3, t3 + self.turn_duration)]

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        """The turn's variables with the contact points as ``ground_path`` and per wheel the
        tyre forces (SAE contact axes, road on tyre), slips, friction use and rolling speed;
        ``limit_use`` the friction use against the tyre's limit."""
        ctl = record.extra.get("steering")
        out = turn_variables(vm, record, ctl.rack_at if ctl else self.rack_at)
        if ctl:
            out["rack_input"] = Variable(("time",), out["rack_input"].values, "m",
                                         "rack travel as steered (feed-forward Eq. 6.4 and the "
                                         "yaw-rate controller holding the line)")
        out.update(contact_variables(vm, record, self.tyre, self.ramp_start))
        out["limit_use"] = Variable(("time", "corner"), self.limit_use(
            out["tyre_fx"].values, out["tyre_fy"].values, out["tyre_fz"].values), "1",
            "friction use against the limit: |F_xy| / (mu F_z) (rolling tyre); sqrt((F_x / "
            "mu_x F_z)^2 + (F_y / mu_y F_z)^2) with the tyre law's peaks (slip tyre)")
        return out

    def limit_use(self, fx, fy, fz) -> np.ndarray:
        """Friction use against the tyre's limit (``limit_use`` above); 0 without load."""
        on = fz > 0
        z = np.maximum(fz, 1e-9)
        law = None if self.tyre.friction is not None else getattr(self.tyre, "tyre", None)
        if law is None:
            return np.where(on, np.hypot(fx, fy) / ((self.tyre.friction or 1.0) * z), 0.0)
        f = law.forces(z, 0.0, 0.0)
        return np.where(on, np.hypot(fx / (f.mu_x * z), fy / (f.mu_y * z)), 0.0)

    @property
    def limit(self) -> float:
        return 0.99 if self.tyre.friction is not None else MF_LIMIT

    def attributes(self, record: RunRecord) -> dict:
        return {**turn_attributes(self, record), "tyre": self.tyre.name,
                "kinematics": self.kinematics if self.tyre.kinematic else "force-driven",
                "vehicle_mass_kg": float(record.extra.get("mass", np.nan)),
                "ramp_end_s": self.ramp_start + self.ramp_time, "hold_end_s": self.turn_start,
                "steer_start_s": self.turn_start, "steer_time_s": self.steer_time,
                "switch_to_wheels_s": self.ramp_start,
                "tyre_forces": "SAE contact axes: x heading, y right, z down; road on tyre"}

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        ds = record.dataset
        out = wheel_events(ds, self.ramp_start, self.tyre.friction, self.lateral_acceleration,
                           self.turn_start)
        if self.tyre.friction is None and "limit_use" in ds:       # the tyre law's peak
            for row in saturation(ds, ds["limit_use"].values, self.ramp_start,
                                  self.phase_spans(), self.limit):
                out.append(Event("sliding", row["first_s"], row["tyre"],
                                 f"friction use {row['friction_use_at_first']:.3f} of the "
                                 "tyre law's peak at its load: the tyre is at its limit"))
        return out

    def steady_window(self, ds: xr.Dataset) -> np.ndarray:
        return ds["time"].values >= self.turn_start + self.steer_time + 0.2

    def chassis_motion(self, ds: xr.Dataset) -> SteadyMotion:
        """Speed, lateral acceleration and radius of the chassis centre of mass, averaged
        over the steady window (``turn_steady.steady_motion``)."""
        return steady_motion(ds, self.steady_window(ds))

    def straight_line_speed(self, ds: xr.Dataset) -> dict[str, float]:
        """At the end of the hold (straight, at speed): chassis speed and each wheel's rolling
        speed omega r (Eq. 6.10)."""
        t = ds["time"].values
        i = max(int(np.searchsorted(t, self.turn_start - 1e-9)) - 1, 0)
        out = {"chassis_m_per_s": float(np.linalg.norm(ds["chassis_v"].values[i, :2]))}
        for c in ds["corner"].values:
            out[f"{c}_omega_r_m_per_s"] = float(ds["rolling_speed"].sel(corner=c).values[i])
        return out

    def summary(self, record: RunRecord) -> dict:
        """The turn summary with the chassis's steady motion (measured on the car), the
        straight-line rolling speeds, and the peak slips and friction use in the turn."""
        ds = record.dataset
        if not ds.sizes["time"]:
            return {"tyre": self.tyre.name}
        turn = ds["time"].values >= self.turn_start - 1e-9
        motion = self.chassis_motion(ds)

        def peak(key, scale=1.0):
            return {str(c): float(scale * np.abs(ds[key].sel(corner=c).values[turn]).max())
                    for c in ds["corner"].values} if turn.any() else {}
        a = self.lateral_acceleration
        out = {**turn_summary(self, record), "tyre": self.tyre.name,
               "kinematics": ds.attrs["kinematics"], "steering": self.steering,
               "steady_chassis": motion,
               "steady_lateral_acceleration_m_per_s2": motion["lateral_acceleration_m_per_s2"],
               "steady_vs_eq_6_5": {
                   "lateral_acceleration": motion["lateral_acceleration_m_per_s2"] / a - 1,
                   "radius": motion["radius_m"] / abs(self.radius) - 1},
               "straight_line_speed": self.straight_line_speed(ds), "mu": self.tyre.friction,
               "peak_slip_ratio_turn": peak("slip_ratio"),
               "peak_slip_angle_deg_turn": peak("slip_angle", 180 / np.pi),
               "peak_friction_use_turn": peak("friction_use"),
               "peak_limit_use_turn": peak("limit_use") if "limit_use" in ds else {},
               "saturation": saturation(ds, ds["limit_use"].values, self.ramp_start,
                                        self.phase_spans(), self.limit)
               if "limit_use" in ds else [],
               "switch_contact": switch_contact(ds, self.ramp_start, self.turn_start,
                                                self.tyre.friction)}
        if self.steering == "yaw-rate":
            w = self.steady_window(ds)
            rack = float(ds["rack_input"].values[w].mean()) if w.any() else float("nan")
            out["rack_steady_mm"] = rack * 1e3
            out["rack_correction_mm"] = (rack - self.rack_travel) * 1e3
        return out


def wheel_events(ds: xr.Dataset, switch_time: float, mu: float | None,
                  target_accel: float, turn_start: float) -> list[Event]:
    """Wheel lift (no contact load after the switch), sliding (friction used up) and a
    target lateral acceleration beyond mu g, each with its first time."""
    t = ds["time"].values
    after = t > switch_time + 1e-9
    use = np.hypot(ds["tyre_fx"].values, ds["tyre_fy"].values) / np.maximum(
        (mu or 1.0) * ds["tyre_fz"].values, 1e-9)
    corners = list(ds["corner"].values)
    events = []
    if mu is not None and target_accel > mu * G:
        events.append(Event("friction_limit", turn_start, "car",
                            f"the target lateral acceleration {target_accel:.2f} m/s^2 is "
                            f"beyond mu g = {mu * G:.2f} m/s^2: the car cannot hold the radius"))
    for c in ds["corner"].values:
        fz = ds["tyre_fz"].sel(corner=c).values
        lift = np.flatnonzero(after & (fz <= 0))
        if len(lift):
            events.append(Event("wheel_lift", float(t[lift[0]]), str(c),
                                "no contact load: the wheel has left the ground"))
        if mu is not None:
            u = np.where(fz > 0, use[:, corners.index(c)], 0.0)
            slide = np.flatnonzero(after & (u > 0.99))
            if len(slide):
                events.append(Event("sliding", float(t[slide[0]]), str(c),
                                    f"friction use {u[slide[0]]:.3f}: the tyre slides "
                                    f"(mu = {mu:g})"))
    return events
