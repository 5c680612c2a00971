"""What every manoeuvre on spinning wheels shares (``manoeuvres/wheel_turn.py`` and the critical
manoeuvres ``manoeuvres/braking.py``, ``manoeuvres/launch.py``, ``manoeuvres/skidpad.py``):

- :func:`prepare_wheels`: the rack as the steering hold's offset and the uprights' coordinates
  recorded (``manoeuvres/connector_turn.prepare_turn``), a wheel at every corner with its sensors
  (``manoeuvres/tyres/wheels.py``), and the tyre's items (``manoeuvres/tyres/models.py``: for the
  slip tyre the Magic
  Formula loads and the rear-wheel speed controller, ``manoeuvres/tyres/force.py``);
- :func:`straight_phases`: after the gravity settle, **release** (the ground nodes slide, the
  settle's in-plane reactions let go, ``manoeuvres/settle.py``), then the **switch** to the wheels'
  tyres and the **ramp** of the target speed, and the **hold** at speed;
- :func:`contact_variables`: per wheel the tyre forces (SAE contact axes, road on tyre), slips,
  friction use, rolling speed and the contact points as ``ground_path``;
- :func:`chassis_acceleration`: the chassis centre of mass's velocity and acceleration along
  its heading and across it, from the recorded velocities.

The manoeuvre passes itself: a :class:`SpeedRamp` (``ramp_start``, and ``speed_at(t)`` and
``target_accel(t)`` for the speed controller) with ``hold_time``, ``ramp_step`` and ``tyre``.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

from .contract import SolverSettings
from .runner import Phase, RunRecord, Variable
from .connector_turn import prepare_turn
from ..mbd.vehicle import DOF_NAMES, TABLE_6_2, VehicleMBD
from .tyres.wheels import add_wheels, attach_wheel_sensors

#: modified Newton on wheels: how slowly it may contract (and for how many iterations) before
#: it builds a new Jacobian, the costly part with a flexible chassis; Newton's relative
#: tolerance 1e-5 as the bump's and the turns' (issue 28 item 3, the skidpad at the CLI's
#: defaults against a reference at 1e-7: 1263 iterations and 29 Jacobians instead of 1477
#: and 37 at 1e-6, the turn's peak pickup loads within 0.09 % (FLCAF1 0.4 N; 1e-6: 0.002 %),
#: below the 0.30 % the 10 ms steps themselves leave against 5 ms; the steady lateral
#: acceleration within 2e-6; braking and launch: docs/multibody.md)
WHEEL_NEWTON = SolverSettings(newton_contractivity=0.5, newton_iterations=8,
                              newton_tolerance=1e-5)
ROLLING = DOF_NAMES               # ground nodes after the switch: all pinned (they carry nothing)


def prepare_wheels(vm: VehicleMBD, record: RunRecord, tyre) -> dict:
    """Rack, wheels, sensors and the tyre's items (module docstring); returns the wheels."""
    prepare_turn(vm, record)
    wheels = add_wheels(vm, tyre.wheel_options)
    attach_wheel_sensors(record.recorder, wheels)
    record.extra.update(wheels=wheels, mass=vm.total_mass)
    tyre.add(vm, wheels, record)
    return wheels


class SpeedRamp:
    """The approach's schedule every manoeuvre on wheels shares (module docstring): the
    release from ``gravity_time`` for ``release_time``, then the speed controller's target
    ramped linearly to ``cruise()`` (m/s; ``speed`` unless the manoeuvre says otherwise)
    over ``ramp_time`` and held. A mixin of the manoeuvres' frozen dataclasses, which give
    the three times as fields."""

    speed: float
    gravity_time: float
    release_time: float
    ramp_time: float

    def cruise(self) -> float:
        """The speed ramped to and held (m/s)."""
        return self.speed

    @property
    def ramp_start(self) -> float:
        """End of the release: the wheels take over and the speed ramp starts."""
        return self.gravity_time + self.release_time

    def speed_at(self, t: float) -> float:
        return self.cruise() * min(1.0, max(0.0, (t - self.ramp_start) / self.ramp_time))

    def target_accel(self, t: float) -> float:
        inside = self.ramp_start < t < self.ramp_start + self.ramp_time
        return self.cruise() / self.ramp_time if inside else 0.0


def straight_phases(m, vm: VehicleMBD, record: RunRecord, rack_at) -> list[Phase]:
    """Release, switch and ramp, hold (module docstring), the rack following ``rack_at``."""
    vm.user["drive"] = None
    vm.user["bump"] = None
    vm.user["rack"] = rack_at
    vm.set_drive(False)
    vm.set_steering_held(True)
    t0, t1 = m.gravity_time, m.ramp_start
    t2, t3 = t1 + m.ramp_time, t1 + m.ramp_time + m.hold_time
    wheels = record.extra["wheels"]
    out = [Phase("release", t0, t1, m.ramp_step, TABLE_6_2),
           Phase("ramp", t1, t2, m.ramp_step, ROLLING,
                 start=lambda vm, record: m.tyre.switch_on(vm, wheels, record)),
           Phase("hold", t2, t3, m.ramp_step, ROLLING)]
    return [p for p in out if p.t1 - p.t0 > 1e-12]


def contact_variables(vm: VehicleMBD, record: RunRecord, tyre, t_on: float
                      ) -> dict[str, Variable]:
    """The contact points as ``ground_path`` and per wheel the tyre forces, slips, friction
    use and rolling speed (module docstring); zero before the tyre acts at ``t_on``."""
    wheels = record.extra["wheels"]
    ch = tyre.contact(record, wheels, t_on)
    order = [list(ch.corners).index(c) for c in vm.corners]
    tc = ("time", "corner")
    radius = np.array([wheels[c].radius for c in vm.corners])
    mu = tyre.friction or 1.0
    use = np.hypot(ch.fx, ch.fy) / np.maximum(mu * ch.fz, 1e-9)
    return {
        "ground_path": Variable(("time", "corner", "axis"), ch.point[:, order], "m",
                                "contact point, global axes"),
        "tyre_fx": Variable(tc, ch.fx[:, order], "N", "longitudinal tyre force (SAE "
                            "contact axes: x heading; road on tyre)"),
        "tyre_fy": Variable(tc, ch.fy[:, order], "N", "lateral tyre force (y right)"),
        "tyre_fz": Variable(tc, ch.fz[:, order], "N", "tyre load (>= 0)"),
        "slip_ratio": Variable(tc, ch.kappa[:, order], "1", "(Omega r - V_cx) / |V_cx|"),
        "slip_angle": Variable(tc, ch.alpha[:, order], "rad", "arctan(V_cy / |V_cx|)"),
        "rolling_speed": Variable(tc, ch.omega[:, order] * radius[None], "m/s",
                                  "spin rate times the tyre radius (Eq. 6.10)"),
        "friction_use": Variable(tc, np.where(ch.fz > 0, use, 0.0)[:, order], "1",
                                 "|F_xy| / (mu F_z) (rolling tyre); |F_xy| / F_z (slip)"),
    }


def acceleration_variables(record: RunRecord) -> dict[str, Variable]:
    """``accel_long`` and ``accel_lat``: the chassis centre of mass's acceleration along its
    velocity and across it (:func:`chassis_acceleration`), on every sample."""
    rec = record.recorder
    t = rec.times()
    v = rec.array("chassis_v") if len(t) else np.zeros((0, 3))
    ds = xr.Dataset({"chassis_v": (("time", "axis"), v)}, coords={"time": t})
    m = chassis_acceleration(ds)
    idx = np.cumsum(m["keep"]) - 1                 # a repeated sample takes its twin's value
    return {"accel_long": Variable(("time",), m["ax"][idx] if len(t) else t, "m/s^2",
                                   "chassis acceleration along its velocity (+ speeding up)"),
            "accel_lat": Variable(("time",), m["ay"][idx] if len(t) else t, "m/s^2",
                                  "chassis acceleration across its velocity (+ to the right)")}


def chassis_acceleration(ds: xr.Dataset) -> dict[str, np.ndarray]:
    """From the recorded chassis velocity (the repeated sample at each phase end dropped):
    ``time``, ``speed`` (m/s), ``ax`` along the velocity (m/s^2, + speeding up) and ``ay``
    across it (+ to the right of the velocity: a right turn), and ``keep`` the samples used."""
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]
    t = ds["time"].values[keep]
    v = ds["chassis_v"].values[keep, :2]
    a = np.gradient(v, t, axis=0) if len(t) > 2 else np.zeros_like(v)
    speed = np.linalg.norm(v, axis=1)
    s = np.maximum(speed, 1e-9)
    ax = (v[:, 0] * a[:, 0] + v[:, 1] * a[:, 1]) / s
    ay = (v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / s
    return {"time": t, "speed": speed, "ax": ax, "ay": ay, "keep": keep}


def static_axles(vm: VehicleMBD, record: RunRecord) -> dict:
    """The settled car's numbers the critical manoeuvres' limits need: mass (kg), the centre
    of mass's height over the ground ``h`` (m), the wheelbase ``l`` (m), and per axle its
    static load (N, from the settle's ground reactions) and its corners."""
    s = record.settle
    if s is None:
        raise ValueError("static_axles: the run has no settled state")
    load = s.vertical_load()
    axle_of = {c.name: c.axle for c in vm.fe.suspension.corners}
    z_ground = float(np.mean([vm.ground[c].xyz[2] for c in vm.corners]))
    corners = {a: tuple(c for c in vm.corners if axle_of[c] == a) for a in ("front", "rear")}
    return {"mass": float(s.total_mass), "h": z_ground - float(s.centre_of_mass[2]),
            "l": float(vm.fe.suspension.wheelbase()), "axle_of": axle_of, "corners": corners,
            "load": {a: float(sum(load[c] for c in cs)) for a, cs in corners.items()}}


def axle_loads(axles: dict, ax: float) -> dict[str, float]:
    """Quasi-static axle loads (N) at a longitudinal acceleration ``ax`` (m/s^2, + forward):
    the static loads with the transfer m a_x h / l to the rear (Newton and the moment about a
    contact line; no aero, no pitch acceleration)."""
    dz = axles["mass"] * ax * axles["h"] / axles["l"]
    return {"front": axles["load"]["front"] - dz, "rear": axles["load"]["rear"] + dz}
