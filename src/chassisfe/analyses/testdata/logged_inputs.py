"""The manoeuvre inputs a log implies (docs/testdata.md): speed, steering and yaw read off the
logged channels (after the map's processing, ``analyses/testdata/signals.process``), for the
recreated turn, skidpad, launch, braking and braking in a turn of
``analyses/testdata/recreations.py``.

- **Speed**: the speed channels' mean, else the mean of the front wheel speeds (free rolling
  on this rear-driven model; the driven rear wheels slip in a launch).
- **Steering** (turn): the rack's plateau x_r, the median where |rack| >= 98 % of its
  largest; the ramp's start and length from its 5 % and 95 % crossings (a linear ramp
  crosses them 0.9 of its length apart): t_on = t_5 - 0.05 T, T = (t_95 - t_5) / 0.9. The
  turn radius from the steering calibration, R = l / delta(x_r) (Eq. 6.4,
  ``turn.steer_table``), its sign the direction (+ right).
- **Path** (skidpad, whose steering is a yaw-rate controller's output): R = v / r with r the
  steady yaw rate, the median over the later half of the samples where |r| >= half its
  largest (past the entry's overshoot), + right (SAE z down).
- **Angle**: of a turn, the arc the car has gone round its circle from the end of the
  steering ramp to the end of the log, v (t_end - t_on - T) / R (the turn's ``angle``, which
  ``recreations.py`` corrects for the connector turn's speed blend); of a skidpad, the yaw the
  log shows from the steering's start, the integral of the yaw rate (the skidpad's
  ``angle``). Either less 2 % so that the recreated run ends inside the log, and at most 70 deg
  (a turn on wheels stops short of 80, ``manoeuvres/tyres/wheels.py``).
- **Launch**: a = dv/dt of the processed speed; the launch is the longest run of samples with
  a > a_max / 2, started back to where a last fell below a_max / 4; its speed there v_0 and its
  length ``launch_time``.
- **Braking**: the same on -a: the braking is the longest run of samples with a < a_min / 2,
  started back to where a last rose above a_min / 4; its speed there v_0, its deceleration
  the mean of -a over the run (``decel``) and the speed at its end (``end_speed``, at least
  the 1 m/s the slip tyre's regularised slips allow), its length t_1 - t_0 (``duration``).
- **Braking in a turn**: the braking as above on the whole log; the turn as the skidpad's
  (speed, R = v / r, steer ramp) on the log before the braking's start t_b (in the braking r =
  v / R falls with the speed); the steady turn before the braking t_b - t_on - T. The yaw from
  the steering's start to the braking's end, the integral of r, at most 80 deg (the wheels'
  limit, ``manoeuvres/tyres/wheels.MAX_YAW``: the recreated run goes through it all).

The speed in a turn or skidpad is the mean from the steering's start to the end of the log (of
a braking in a turn, to the braking's start).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from ...errors import InputError
from ...model.testlog import ChannelMap
from ...model.vehicle import Vehicle
from .signals import Series, process
from ...manoeuvres.turn import steer_table
from ...manoeuvres.tyres.wheels import MAX_YAW

MAX_ANGLE = math.radians(70.0)
ANGLE_MARGIN = 0.98


@dataclass(frozen=True)
class LoggedInputs:
    """What the log says the driver did (module docstring), SI; ``start`` the log time the
    manoeuvre proper starts (the steering's or the launch's start)."""

    speed: float
    start: float
    radius: float | None = None          # signed, + right
    angle: float | None = None           # of a skidpad; a turn's follows from ``duration``
    duration: float | None = None        # of a turn: from the end of the steering ramp;
    #                                      of a braking: its length
    steer_time: float | None = None
    rack: float | None = None
    launch_time: float | None = None
    decel: float | None = None           # of a braking (m/s^2, > 0)
    end_speed: float | None = None       # of a braking

    @property
    def direction(self) -> str:
        return "right" if (self.radius or 0.0) > 0 else "left"


def _series(series, cmap: ChannelMap, quantity: str, axis: str | None = None,
            needed: bool = True):
    specs = [c for c in cmap.of(quantity) if axis is None or c.axis == axis]
    if not specs:
        if needed:
            what = f"{quantity} {axis}" if axis else quantity
            raise InputError(f"a {cmap.test.kind} test needs a {what} channel",
                             file=cmap.file, field="channels")
        return None
    return [process(series[c.channel], cmap) for c in specs]


def speed_history(series: dict[str, Series], cmap: ChannelMap) -> Series:
    """The logged speed (module docstring), processed."""
    got = _series(series, cmap, "speed", needed=False)
    if got is None:
        got = [s for s, c in zip(_series(series, cmap, "wheel_speed"), cmap.of("wheel_speed"))
               if c.corner in ("LF", "RF")]
        if not got:
            raise InputError("the channel map names no speed channel and no front wheel "
                             "speed", file=cmap.file, field="channels")
    n = min(len(s.values) for s in got)
    return Series("speed", "speed", "m/s", got[0].time[:n],
                  np.mean([s.values[:n] for s in got], axis=0))


def _on_speed(v: Series, t: np.ndarray) -> np.ndarray:
    return np.interp(t, v.time, v.values)


def _steer_ramp(rack: Series) -> tuple[float, float, float]:
    """(plateau, start, length) of the steering ramp (module docstring)."""
    x = rack.values
    big = np.abs(x).max()
    if not big > 0:
        raise InputError("the logged rack travel is zero: no turn to recreate")
    plateau = float(np.median(x[np.abs(x) >= 0.98 * big]))
    t5 = rack.time[np.argmax(np.abs(x) >= 0.05 * abs(plateau))]
    t95 = rack.time[np.argmax(np.abs(x) >= 0.95 * abs(plateau))]
    length = max((t95 - t5) / 0.9, 0.0)
    return plateau, float(t5 - 0.05 * length), float(length)


def _yawed(r: Series, t0: float, t1: float = math.inf) -> float:
    """|integral of the yaw rate from t0 to t1| (rad)."""
    keep = (r.time >= t0) & (r.time <= t1)
    return abs(float(np.trapezoid(r.values[keep], r.time[keep])))


def _yaw_angle(r: Series, t_on: float) -> float:
    return min(ANGLE_MARGIN * _yawed(r, t_on), MAX_ANGLE)


def turn_inputs(series: dict[str, Series], cmap: ChannelMap, vehicle: Vehicle) -> LoggedInputs:
    """Speed, radius from the steering, steer ramp and angle of a logged turn."""
    rack_s = _series(series, cmap, "rack_travel")[0]
    plateau, t_on, ramp = _steer_ramp(rack_s)
    radius = steer_table(vehicle, plateau).radius(plateau)
    if not math.isfinite(radius):
        raise InputError("the logged rack travel steers straight ahead")
    v = speed_history(series, cmap)
    speed = float(np.mean(v.values[v.time >= t_on]))
    return LoggedInputs(speed, t_on, radius, None, float(v.time[-1] - t_on - ramp), ramp,
                        plateau)


def turn_angle(got: LoggedInputs, blend: float = 0.0) -> float:
    """A logged turn's angle (module docstring): the arc over the radius, less ``blend`` / 2
    of it (a connector turn runs angle R / v + blend / 2 s after the steering)."""
    if got.duration is None or got.radius is None:
        raise ValueError("turn_angle: the logged inputs are not a turn's (no duration, radius)")
    arc = got.speed * max(got.duration - 0.5 * blend, 0.0)
    return min(ANGLE_MARGIN * arc / abs(got.radius), MAX_ANGLE)


def skidpad_inputs(series: dict[str, Series], cmap: ChannelMap) -> LoggedInputs:
    """Speed and path radius from speed and yaw rate; the steer ramp from the rack if logged."""
    r = _series(series, cmap, "angular_rate", "z")[0]
    big = np.abs(r.values).max()
    if not big > 0:
        raise InputError(f"the logged yaw rate is zero: no {cmap.test.kind} to recreate",
                         file=cmap.file, field="channels")
    turning = np.flatnonzero(np.abs(r.values) >= 0.5 * big)
    rate = float(np.median(r.values[turning[len(turning) // 2:]]))   # past any overshoot
    v = speed_history(series, cmap)
    rack = _series(series, cmap, "rack_travel", needed=False)
    if rack is not None:
        _, t_on, ramp = _steer_ramp(rack[0])
    else:
        t_on, ramp = float(r.time[np.argmax(np.abs(r.values) >= 0.05 * big)]), None
    speed = float(np.mean(v.values[v.time >= t_on]))
    return LoggedInputs(speed, t_on, speed / rate, _yaw_angle(r, t_on), steer_time=ramp)


def launch_inputs(series: dict[str, Series], cmap: ChannelMap) -> LoggedInputs:
    """Start speed, start and length of the launch (module docstring)."""
    v = speed_history(series, cmap)
    a = np.gradient(v.values, v.time)
    a_max = a.max()
    if not a_max > 0:
        raise InputError("the logged speed never rises: no launch to recreate")
    above = np.r_[False, a > 0.5 * a_max, False]
    edges = np.flatnonzero(np.diff(above.astype(int)))
    starts, ends = edges[::2], edges[1::2]                 # runs [start, end)
    k = int(np.argmax(ends - starts))
    i0, i1 = starts[k], ends[k] - 1
    below = np.flatnonzero(a[:i0] < 0.25 * a_max)
    if len(below):
        i0 = int(below[-1]) + 1
    return LoggedInputs(float(v.values[i0]), float(v.time[i0]),
                        launch_time=float(v.time[i1] - v.time[i0]))


def braking_inputs(series: dict[str, Series], cmap: ChannelMap) -> LoggedInputs:
    """Start speed, start, deceleration and end speed of the braking (module docstring)."""
    v = speed_history(series, cmap)
    a = np.gradient(v.values, v.time)
    a_min = a.min()
    if not a_min < 0:
        raise InputError("the logged speed never falls: no braking to recreate",
                         file=cmap.file, field="channels")
    below = np.r_[False, a < 0.5 * a_min, False]
    edges = np.flatnonzero(np.diff(below.astype(int)))
    starts, ends = edges[::2], edges[1::2]                 # runs [start, end)
    k = int(np.argmax(ends - starts))
    i0, i1 = starts[k], ends[k] - 1
    core = -float(np.mean(a[i0:i1 + 1]))
    above = np.flatnonzero(a[:i0] > 0.25 * a_min)
    if len(above):
        i0 = int(above[-1]) + 1
    return LoggedInputs(float(v.values[i0]), float(v.time[i0]),
                        duration=float(v.time[i1] - v.time[i0]), decel=core,
                        end_speed=max(float(v.values[i1]), 1.0))


def _before(s: Series, t: float) -> Series:
    keep = s.time < t
    return replace(s, time=s.time[keep], values=s.values[keep])


def turn_braking_inputs(series: dict[str, Series],
                        cmap: ChannelMap) -> tuple[LoggedInputs, LoggedInputs]:
    """(turn, braking) of a braking in a turn (module docstring): the braking of
    :func:`braking_inputs` on the whole log, the turn of :func:`skidpad_inputs` on the log
    before the braking's start."""
    brake = braking_inputs(series, cmap)
    r = _series(series, cmap, "angular_rate", "z")[0]
    if np.count_nonzero(r.time < brake.start) < 2:
        raise InputError(f"the braking starts at the log's start ({brake.start:.3f} s): no "
                         "turn before it to recreate", file=cmap.file, field="channels")
    turn = skidpad_inputs({n: _before(s, brake.start) for n, s in series.items()}, cmap)
    assert brake.duration is not None            # braking_inputs gives the braking's length
    yawed = _yawed(r, turn.start, brake.start + brake.duration)
    if yawed > MAX_YAW:
        raise InputError(f"the log yaws {math.degrees(yawed):.0f} deg from the steering's "
                         f"start to the braking's end: a turn on wheels is limited to "
                         f"{math.degrees(MAX_YAW):.0f} deg", file=cmap.file, field="channels")
    return turn, brake


def corner_time(turn: LoggedInputs, brake: LoggedInputs, steer_time: float,
                cmap: ChannelMap) -> float:
    """The steady turn before the braking (s): t_b - t_on - T, from the end of the steer
    ramp (``steer_time`` T after the steering's start t_on) to the braking's start t_b."""
    steady = brake.start - turn.start - steer_time
    if not steady > 0:
        raise InputError(f"the braking starts {brake.start - turn.start:.3f} s after the "
                         f"steering, before its {steer_time:.3f} s ramp ends: no steady turn "
                         "to brake in", file=cmap.file, field="channels")
    return steady
