"""The launch (acceleration at the rear tyres' traction limit) on the slip tyre (issue 14, a
critical manoeuvre).

Phases after the gravity settle as every manoeuvre on the slip tyre (``manoeuvres/on_wheels.py``):
release, switch, a ramp to a low ``speed`` by the rear-wheel speed controller and a hold, then
the **launch** for ``launch_time`` s: the speed controller hands over to the traction
controller (``drivers.SlipRatioDrive``), whose rear drive torque (reacted on the chassis: the
engine and differential) holds the rear tyres' mean slip ratio at the tyre law's peak at
their static load (``drivers.peak_slip_ratio``). The drive force arises at the rear contact
patches and reaches the chassis through uprights, arms and pickups.

Events: ``wheel_lift`` (the front wheels lift: the car would wheelie), ``torque_limit`` (the
drive torque saturates at ``max_torque``: the engine, not the tyres, limits).

Expected (a closed form, :func:`traction_limit`): the rear tyres' peak force at the rear axle's
quasi-static load with the transfer m a h / l, over the mass plus the front wheels' spin
inertia (2 J / r^2, their spin-up takes front tyre force): a fixed point in a.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from ..mbd.vehicle import VehicleMBD
from ..units import STANDARD_GRAVITY as G
from .connector_turn import turn_variables
from .drivers import SlipRatioDrive, peak_slip_ratio
from .on_wheels import (ROLLING, acceleration_variables, axle_loads, chassis_acceleration,
                        contact_variables, prepare_wheels, static_axles, straight_phases)
from .runner import Event, Phase, RunRecord, Variable, peak_pickup_loads
from .simulate import check_positive
from .straight_line import StraightLine
from .tyres.force import add_rear_drive
from .wheel_turn import wheel_events


def traction_limit(tyre, axles: dict, wheels: dict, kappa: float) -> dict:
    """The launch's acceleration (m/s^2) at slip ``kappa`` on the rear tyres, by fixed-point
    iteration on the rear load (module docstring), and the simpler mu_x g times the rear
    load share (the static load, no transfer)."""
    rear, front = axles["corners"]["rear"], axles["corners"]["front"]
    m = axles["mass"]
    spin = sum(wheels[c].spin_inertia / wheels[c].radius ** 2 for c in front)
    a = 0.0
    for _ in range(50):
        fz = axle_loads(axles, a)["rear"] / len(rear)
        fx = len(rear) * float(tyre.forces(fz, kappa, 0.0).fx)
        a_new = fx / (m + spin)
        if abs(a_new - a) < 1e-9:
            break
        a = a_new
    fz0 = axles["load"]["rear"] / len(rear)
    mu = float(tyre.forces(fz0, 0.0, 0.0).mu_x)
    return {"acceleration_m_per_s2": a, "rear_load_n": axle_loads(axles, a)["rear"],
            "mu_x_static": mu, "rear_share": axles["load"]["rear"] / (m * G),
            "mu_x_g_rear_share_m_per_s2": mu * axles["load"]["rear"] / m}


@dataclass(frozen=True)
class LaunchOptions(StraightLine):
    """The launch from ``speed`` (m/s, low) at the rear tyres' peak slip ratio (module
    docstring), the approach of :class:`StraightLine`. SI: ``launch_time`` (s),
    ``max_torque`` (N m at the wheels), ``launch_step`` (s); ``slip_tau`` (s) the traction
    loop's time constant; ``steady_delay`` (s) after the launch's start before the steady
    window."""

    speed: float = 3.0
    ramp_time: float = 1.0
    launch_time: float = 1.5
    max_torque: float = 1500.0
    launch_step: float = 0.005
    slip_tau: float = 0.05
    steady_delay: float = 0.3
    name: ClassVar[str] = "launch"

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("launch_time", "max_torque", "launch_step"))

    @property
    def launch_start(self) -> float:
        return self.hold_end

    @property
    def launch_end(self) -> float:
        return self.launch_start + self.launch_time

    def steady_window(self, t):
        return (t >= self.launch_start + self.steady_delay) & (t <= self.launch_end - 0.02)

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        tyre = self.resolved_tyre()
        wheels = prepare_wheels(vm, record, tyre)
        rear = tuple(c.name for c in vm.fe.suspension.corners if c.axle == "rear")
        drive = SlipRatioDrive(vm, wheels, rear, tyre.tyre, 0.1, tyre.v_low, self.max_torque,
                               tau=self.slip_tau)
        add_rear_drive(vm, wheels, drive, rear)
        record.extra.update(traction=drive, driven=rear)

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        axles = static_axles(vm, record)
        rear = axles["corners"]["rear"]
        kappa, _ = peak_slip_ratio(self.resolved_tyre().tyre, axles["load"]["rear"] / len(rear))
        record.extra.update(axles=axles, kappa_peak=kappa)
        record.extra["traction"].kappa = kappa

        def launch(vm, record):
            record.extra["drive"].active = False
            record.extra["traction"].active = True
        return [*straight_phases(self, vm, record, lambda t: 0.0),
                Phase("launch", self.launch_start, self.launch_end, self.launch_step, ROLLING,
                      start=launch)]

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        out = turn_variables(vm, record, lambda t: 0.0)
        out.update(contact_variables(vm, record, self.resolved_tyre(), self.ramp_start))
        out.update(acceleration_variables(record))
        return out

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        ds = record.dataset
        out = wheel_events(ds, self.ramp_start, None, 0.0, self.launch_start)
        out.extend(self.approach_events(record))
        sat = record.extra["traction"].saturated
        if sat:
            out.append(Event("torque_limit", sat[0], "rear",
                             f"the drive torque reached its limit {self.max_torque:g} N m: "
                             "the engine, not the tyres, limits the launch"))
        return out

    def attributes(self, record: RunRecord) -> dict:
        return {"speed_m_per_s": self.speed, "launch_start_s": self.launch_start,
                "launch_end_s": self.launch_end, "switch_to_wheels_s": self.ramp_start,
                "hold_end_s": self.hold_end, "max_torque_n_m": self.max_torque,
                "kappa_peak": float(record.extra.get("kappa_peak", np.nan)),
                "vehicle_mass_kg": float(record.extra.get("mass", np.nan)),
                "tyre": self.resolved_tyre().name,
                "tyre_forces": "SAE contact axes: x heading, y right, z down; road on tyre"}

    def summary(self, record: RunRecord) -> dict:
        ds = record.dataset
        kappa = record.extra["kappa_peak"]
        limit = traction_limit(self.resolved_tyre().tyre, record.extra["axles"],
                               record.extra["wheels"], kappa)
        out = {"start_speed_m_per_s": self.speed, "kappa_peak": kappa, "expected": limit}
        if not ds.sizes["time"]:
            return out
        m = chassis_acceleration(ds)
        w = self.steady_window(m["time"])
        t = ds["time"].values
        wf = self.steady_window(t)
        rear = list(record.extra["driven"])
        a = float(m["ax"][w].mean()) if w.any() else math.nan
        out.update({
            "steady_acceleration_m_per_s2": a, "steady_acceleration_g": a / G,
            "acceleration_vs_expected": a / limit["acceleration_m_per_s2"] - 1,
            "acceleration_vs_mu_x_g_rear_share": a / limit["mu_x_g_rear_share_m_per_s2"] - 1,
            "steady_rear_slip_ratio": float(ds["slip_ratio"].sel(corner=rear).values[wf]
                                            .mean()) if wf.any() else math.nan,
            "steady_wheel_load_n": {str(c): float(ds["tyre_fz"].sel(corner=c).values[wf]
                                                  .mean()) for c in ds["corner"].values}
            if wf.any() else {},
            "end_speed_m_per_s": float(m["speed"][-1]),
            "peak_pickup_loads_launch": peak_pickup_loads(ds, t >= self.launch_start - 1e-9),
        })
        return out
