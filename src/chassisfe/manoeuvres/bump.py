"""The thesis's bump manoeuvre (6.1) on the flexible multibody vehicle: histories and loads.

``run(vehicle, BumpOptions())`` builds the multibody vehicle (``mbd/vehicle.py``: FFRF chassis
with Craig-Bampton modes, rigid suspension parts, connector tyres), settles it under gravity
(Table 6.1), drives it up to speed (Table 6.2) and over the bump (Table 6.3, Eq. 6.1)
(``manoeuvres/bump.py``), and returns a :class:`~chassisfe.manoeuvres.simulate.ManoeuvreResult`: the
histories as an xarray Dataset (the quantities of Figs. 6.4-6.11 plus the joint reaction forces
at every chassis pickup, the design loads), the settle check against Eqs. 6.2/6.3, timings and
events (spring stops, wheel lift, divergence).

The steps of the thesis's bump manoeuvre (6.1) on the multibody vehicle.

1. **gravity** (Table 6.1, ``manoeuvres/settle.py``): a static solve with gravity raised over the
load
   steps of a
   1 s pseudo-time; ground nodes pinned in U1, U2, U3, UR3, steering held.
2. **velocity** (Table 6.2): the chassis is driven forward (its floating frame's x, whose origin
   is the chassis centre of mass: a mass-proportional drive, no pitching moment) with a speed
   rising linearly to ``speed`` over ``ramp_time`` and held for ``hold_time``; ground nodes
   free in U1, U2 (they slide with the car), pinned in U3, UR3.
3. **bump** (Table 6.3): after ``pad`` s of zeros the ground nodes rise by the cam profile of
   Eq. 6.1 (height ``height``, length ``length`` driven at ``speed``), both sides in phase, the
   rear delayed by wheelbase / speed; the step ends ``after`` s after the rear wheels land.
   ``corners`` picks the corners whose ground rises (default all four); one corner alone is the
   single-wheel bump (kerb strike), the classic dynamic twist of the chassis: the other ground
   nodes stay flat, and an axle without a bumped corner gets no fine time steps.

Time steps are chosen on physics (:class:`StepPolicy`): across a bump ``bump_points`` steps (the
thesis's amplitude table had 100 points); elsewhere in the bump step ``points_per_period``
steps per period of ``free_hz`` (the chassis interaction modes); in the slow velocity step the
same per period of ``ramp_hz`` (the wheel hop). Generalized-alpha (spectral radius
``rho_inf``) damps what a step cannot resolve.

The manoeuvre follows the contract of ``manoeuvres/runner.py``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, ClassVar

import numpy as np

from ..errors import InputError
from ..mbd.vehicle import TABLE_6_2, TABLE_6_3, VehicleMBD
from ..model.vehicle import Vehicle
from .contract import SolverSettings
from .runner import (Event, Phase, RunRecord, Variable, chassis_x0, peak_pickup_loads,
                     speed_ramp)
from .simulate import ManoeuvreOptions, ManoeuvreResult, simulate


def cam_bump(t, height: float, duration: float):
    """Eq. 6.1 (Mabie's cycloidal cam): ground rise b (m) and its rate (m/s) at time ``t``
    (s, from the bump's start) for a bump of ``height`` lasting ``duration``.

    With R = t / T_h (T_h = duration / 2, the time to the peak): rise b = h (R - sin(2 pi R) /
    2 pi) for 0 <= R <= 1, fall b = h (S - sin(2 pi S) / 2 pi) with S = 2 - R for 1 < R <= 2;
    zero outside. Velocity and acceleration vanish at both ends and at the peak."""
    t = np.asarray(t, dtype=float)
    th = 0.5 * duration
    r = np.clip(t / th, 0.0, 2.0)
    s = np.where(r <= 1.0, r, 2.0 - r)
    b = height * (s - np.sin(2 * np.pi * s) / (2 * np.pi))
    rate = height / th * (1 - np.cos(2 * np.pi * s)) * np.where(r <= 1.0, 1.0, -1.0)
    outside = (t < 0) | (t > duration)
    return np.where(outside, 0.0, b), np.where(outside, 0.0, rate)


@dataclass(frozen=True)
class StepPolicy:
    """Fixed time steps per phase, from what each phase must resolve:

    - across a bump, ``bump_points`` steps (the thesis's amplitude table had 100 points);
    - for ``ring_time`` after each bump, ``points_per_period`` steps per period of ``free_hz``
      (the first chassis interaction modes the bump excites, 30-50 Hz on the example; with the
      default chassis damping, zeta = pi f beta ~ 3 % at 50 Hz, 0.1 s is ~ three decay times);
    - for the rest of the bump step, the same per period of ``suspension_hz`` (the wheel hop);
    - in the velocity step and the zero padding, ``ramp_points`` steps per period of
      ``ramp_hz`` (heave, pitch and roll of the car: the slow ramp excites nothing faster).

    Measured on the example (short manoeuvre): halving every step changes the spring peaks by
    3 um and the peak pickup loads by 0.1 %; (100 Hz, 10 points in the ramp) took 35 % more
    steps for differences of 2 um and 0.01 %. 10 points per period instead of 20 take 28 %
    fewer steps and move the peak pickup loads by at most 0.19 % (``--quick`` of
    benchmarks/bump_speed.py); 50 bump points moved them 0.78 %, 3 or 4 ramp points 0.65 and
    1.6 %.
    """

    bump_points: int = 100
    free_hz: float = 50.0
    suspension_hz: float = 20.0
    ramp_hz: float = 10.0
    points_per_period: int = 10
    ramp_points: int = 5
    ring_time: float = 0.1

    def bump_step(self, duration: float) -> float:
        return duration / self.bump_points

    def free_step(self) -> float:
        return 1.0 / (self.points_per_period * self.free_hz)

    def suspension_step(self) -> float:
        return 1.0 / (self.points_per_period * self.suspension_hz)

    def ramp_step(self) -> float:
        return 1.0 / (self.ramp_points * self.ramp_hz)


@dataclass(frozen=True)
class BumpOptions(ManoeuvreOptions):
    """The bump (module docstring), Tables 6.2 and 6.3 with the thesis's values (SI): the
    cam's ``height`` and ``length``, ``pad`` s of zeros before it, ``after`` s after the rear
    wheels land; ``steps`` the time-step policy; ``corners`` the corners whose ground rises
    (None: all four; one corner: the single-wheel bump); ``solver`` the Newton settings;
    ``bump`` False runs the gravity and velocity steps only."""

    speed: float = 11.176
    ramp_time: float = 5.0
    hold_time: float = 4.5
    height: float = 0.0254
    length: float = 0.1016
    pad: float = 0.25
    after: float = 0.5
    gravity_time: float = 1.0
    load_steps: int = 2            # the settle converges from the reference in one (10 Newton
                                   # iterations on the example); two for margin
    steps: StepPolicy = StepPolicy()
    # 1e-5 instead of 1e-6: 19 % fewer Newton iterations, peak pickup loads within 0.04 %
    solver: SolverSettings = SolverSettings(newton_tolerance=1e-5)
    bump: bool = True
    corners: tuple[str, ...] | None = None
    name: ClassVar[str] = "bump"

    def __post_init__(self):
        super().__post_init__()
        if self.corners is not None:
            if isinstance(self.corners, str):
                object.__setattr__(self, "corners", (self.corners,))
            names = tuple(self.corners)
            if not names or not all(isinstance(c, str) and c for c in names) or len(
                    set(names)) != len(names):
                raise InputError(f"must be distinct corner names, got {self.corners!r}",
                                 field="corners")
            object.__setattr__(self, "corners", names)
        for name in ("height", "pad", "after"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value >= 0):
                raise InputError(f"must be >= 0, got {value!r}", field=name)
        if not (np.isfinite(self.length) and self.length > 0):
            raise InputError(f"must be > 0, got {self.length!r}", field="length")

    def check_corners(self, vehicle: Vehicle) -> None:
        """Every bumped corner is one of the vehicle's (a one-line InputError otherwise)."""
        if self.corners is None:
            return
        known = [c.name for c in vehicle.require_suspension().corners]
        bad = [c for c in self.corners if c not in known]
        if bad:
            raise InputError(f"unknown corner {bad[0]!r} (one of {', '.join(known)})",
                             field="corners")

    def resolve(self, vehicle: Vehicle) -> "BumpOptions":
        """Nothing of the bump depends on the vehicle but its corners' names (checked)."""
        self.check_corners(vehicle)
        return self

    def bumped(self, corner: str) -> bool:
        return self.corners is None or corner in self.corners

    @property
    def bump_duration(self) -> float:
        return self.length / self.speed

    def bump_start(self) -> float:
        """Time the front ground nodes start to rise."""
        return self.gravity_time + self.ramp_time + self.hold_time + self.pad

    def drive(self, t0: float, x0: float) -> Callable[[float], float]:
        return speed_ramp(t0, x0, self.speed, self.ramp_time)

    def speed_at(self, t):
        s = np.clip((np.asarray(t, float) - self.gravity_time) / self.ramp_time, 0.0, 1.0)
        return self.speed * s

    def axle_times(self, wheelbase: float) -> dict[str, float]:
        """When each axle's ground nodes start to rise (s)."""
        front = self.bump_start()
        return {"front": front, "rear": front + wheelbase / self.speed}

    def profile(self, corner_axle: dict[str, str], wheelbase: float):
        """The ground rise of each corner (m, SAE: -z is up) against time."""
        axle_t, h, dur = self.axle_times(wheelbase), self.height, self.bump_duration

        def bump(corner, t):
            tau = t - axle_t[corner_axle[corner]]
            if not 0.0 < tau < dur or not self.bumped(corner):   # flat ground: no cam
                return 0.0
            b, _ = cam_bump(tau, h, dur)
            return -float(b)                          # the ground rises: -z (SAE)
        return bump

    # --- the manoeuvre contract (manoeuvres/runner.py) --------------------------------------
    def prepare(self, vm: VehicleMBD, record: RunRecord) -> None:
        if self.corners is not None:
            unknown = [c for c in self.corners if c not in vm.corners]
            if unknown or not self.corners:
                raise ValueError(f"bump corners {list(self.corners)}: each one of "
                                 f"{', '.join(vm.corners)}")
        record.extra["axle_times"] = self.axle_times(vm.fe.suspension.wheelbase())
        record.extra["bumped_axles"] = tuple(sorted({c.axle for c in vm.fe.suspension.corners
                                                    if self.bumped(c.name)}))

    def phases(self, vm: VehicleMBD, record: RunRecord) -> list[Phase]:
        """Drive and bump from the settled state, on the :meth:`schedule`."""
        wheelbase = vm.fe.suspension.wheelbase()
        axle_of = {c.name: c.axle for c in vm.fe.suspension.corners}
        vm.user["drive"] = self.drive(self.gravity_time, chassis_x0(vm))
        vm.user["bump"] = self.profile(axle_of, wheelbase)
        vm.set_drive(True)
        return merged(self.schedule(wheelbase, record.extra.get("bumped_axles")))

    def variables(self, vm: VehicleMBD, record: RunRecord) -> dict[str, Variable]:
        t = record.recorder.times()
        axle_of = {c.name: c.axle for c in vm.fe.suspension.corners}
        axle_t = record.extra["axle_times"]
        rise = np.stack([cam_bump(t - axle_t[axle_of[c]], self.height, self.bump_duration)[0]
                         * self.bumped(c) for c in vm.corners], axis=1) if len(t) else \
            np.zeros((0, 4))
        return {"bump_input": Variable(("time", "corner"), rise, "m",
                                       "ground rise of Eq. 6.1 (up +)")}

    def events(self, vm: VehicleMBD, record: RunRecord) -> list[Event]:
        return []

    def attributes(self, record: RunRecord) -> dict:
        axle_t = record.extra["axle_times"]
        return {"speed_m_per_s": self.speed, "bump_height_m": self.height,
                "bump_length_m": self.length, "front_bump_start_s": axle_t["front"],
                "rear_bump_start_s": axle_t["rear"],
                "bumped_corners": " ".join(self.corners) if self.corners else "all",
                "ramp_end_s": self.gravity_time + self.ramp_time,
                "hold_end_s": self.gravity_time + self.ramp_time + self.hold_time}

    def summary(self, record: RunRecord) -> dict:
        """Bump geometry, when each axle meets it, and the peak pickup loads of the bump step
        (Table 6.3) with the cruising load just before it. The gravity step's loads are not
        design loads here: with the ground nodes pinned in x and y (Table 6.1) the settling
        car's contact patches cannot scrub, which puts lateral loads of ~1.5 kN into the
        lower-arm pickups that vanish when the velocity step frees them."""
        ds = record.dataset
        window = ds["time"].values >= ds.attrs["hold_end_s"] - 1e-9
        if not window.any():
            window = np.ones_like(ds["time"].values, dtype=bool)
        peaks = peak_pickup_loads(ds, window)
        for v in peaks.values():
            v["cruising_xyz_n"] = v.pop("at_start_xyz_n")
        return {"speed_m_per_s": self.speed, "bump_height_mm": self.height * 1e3,
                "bump_length_mm": self.length * 1e3,
                "bumped_corners": list(self.corners) if self.corners else "all",
                "axle_bump_start_s": record.extra["axle_times"],
                "peak_pickup_loads": peaks}

    def schedule(self, wheelbase: float, axles=None) -> list[Phase]:
        """The dynamic phases (after gravity) with their steps (:class:`StepPolicy`); only the
        ``axles`` with a bumped corner get fine steps (None: both)."""
        p = self.steps
        t1 = self.gravity_time
        t_ramp = t1 + self.ramp_time
        t_hold = t_ramp + self.hold_time
        front = self.bump_start()
        rear = front + wheelbase / self.speed
        dur = self.bump_duration
        axles = ("front", "rear") if axles is None else axles
        end = (rear if "rear" in axles else front) + dur + self.after
        h_ramp, h_bump = p.ramp_step(), p.bump_step(dur)
        out = [Phase("ramp", t1, t_ramp, h_ramp, TABLE_6_2),
               Phase("hold", t_ramp, t_hold, h_ramp, TABLE_6_2)]
        if not self.bump:
            return [ph for ph in out if ph.t1 - ph.t0 > 1e-12]
        out.append(Phase("pad", t_hold, front, h_ramp, TABLE_6_3))
        # fine windows over each bump, ring-down after it, the wheel-hop step elsewhere; where
        # windows overlap the finer step wins
        windows = []
        for name, a in (("front bump", front), ("rear bump", rear)):
            if name.split()[0] not in axles:
                continue
            windows.append((a, a + dur, name, h_bump))
            windows.append((a + dur, a + dur + p.ring_time,
                            name.replace("bump", "ring-down"), p.free_step()))
        cuts = sorted({front, end, *(w[0] for w in windows), *(w[1] for w in windows)})
        cuts = [c for c in cuts if front <= c <= end]
        for a, b in zip(cuts, cuts[1:]):
            if b - a <= 1e-12:
                continue
            cover = [w for w in windows if w[0] <= a + 1e-12 and w[1] >= b - 1e-12]
            name, h = min(((w[2], w[3]) for w in cover), key=lambda x: x[1],
                          default=("settling", p.suspension_step()))
            if out[-1].name == name and abs(out[-1].step - h) < 1e-15:
                out[-1] = Phase(name, out[-1].t0, b, h, TABLE_6_3)
            else:
                out.append(Phase(name, a, b, h, TABLE_6_3))
        return [ph for ph in out if ph.t1 - ph.t0 > 1e-12]


def merged(phases: list[Phase]) -> list[Phase]:
    """Neighbouring phases with the same step and boundary conditions run as one."""
    out = [phases[0]]
    for ph in phases[1:]:
        last = out[-1]
        if abs(ph.step - last.step) < 1e-15 and set(ph.pinned or ()) == set(last.pinned or ()):
            out[-1] = Phase(f"{last.name}+{ph.name}" if ph.name not in last.name else last.name,
                            last.t0, ph.t1, ph.step, last.pinned)
        else:
            out.append(ph)
    return out


def run(vehicle: Vehicle, options: BumpOptions = BumpOptions(), progress=None
        ) -> ManoeuvreResult:
    """Build, settle, drive and bump (module docstring)."""
    return simulate(vehicle, options, progress)
