"""Steering calibration: wheel steer angle against rack travel (thesis 6.2.1, Fig. 6.13), the
Ackermann percentage, and the rack travel for a turn radius by Eq. 6.4, delta = l / R.

Signs as in :mod:`chassisfe.kinematics.corner`: steer is the wheel's rotation about SAE z
(down) from its design heading, positive nose-right (a right turn); rack travel is along +y.

Ackermann percentage (a common definition in FSAE practice)::

    ackermann % = (delta_inner - delta_outer) / (delta_inner_ideal - delta_outer) x 100
    cot(delta_inner_ideal) = cot(delta_outer) - track / wheelbase

with angle magnitudes, the inner wheel being the one on the side of the turn (the right wheel
in a right turn). 100 % is ideal (kinematic) Ackermann, 0 % parallel steer, < 0 anti-Ackermann.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import brentq

from ..errors import InputError
from ..model.suspension import Corner
from .corner import reach, solve_corner, sweep_rack


@dataclass(frozen=True)
class SteeringTable:
    """Steer angles (rad) of the left and right front wheels over rack travel (m)."""

    rack_travel: np.ndarray
    steer_left: np.ndarray
    steer_right: np.ndarray
    wheelbase: float
    track: float

    @property
    def steer_mean(self) -> np.ndarray:
        """The average steer angle, delta of Eq. 6.4."""
        return (self.steer_left + self.steer_right) / 2

    @property
    def turn_radius(self) -> np.ndarray:
        """R = l / delta (Eq. 6.4), m; signed like the steer (+ right turn), inf at delta = 0."""
        with np.errstate(divide="ignore"):
            return self.wheelbase / self.steer_mean

    @property
    def ackermann(self) -> np.ndarray:
        """Ackermann percentage at each rack travel (NaN where the steer is ~0)."""
        return ackermann_percent(self.steer_left, self.steer_right, self.wheelbase, self.track)


def ackermann_percent(steer_left, steer_right, wheelbase: float, track: float) -> np.ndarray:
    """Ackermann percentage (module doc) from the left and right steer angles (rad)."""
    left, right = np.broadcast_arrays(np.asarray(steer_left, float),
                                      np.asarray(steer_right, float))
    mean = (left + right) / 2
    right_turn = mean > 0
    inner = np.abs(np.where(right_turn, right, left))
    outer = np.abs(np.where(right_turn, left, right))
    out = np.full(left.shape, np.nan)
    ok = (np.abs(mean) > 1e-4) & (outer > 0)
    ideal = np.arctan2(1.0, 1.0 / np.tan(outer[ok]) - track / wheelbase)
    out[ok] = (inner[ok] - outer[ok]) / (ideal - outer[ok]) * 100.0
    return out[()] if out.ndim == 0 else out


def _pair(left: Corner, right: Corner) -> None:
    for c, side in ((left, -1), (right, 1)):
        if not c.steered:
            raise InputError(f"corner {c.name} is not steered (its tie rod does not end on the "
                             "rack)", field=f"corners.{c.name}")
        if c.side != side:
            raise InputError(f"corner {c.name} is on the {'left' if c.side < 0 else 'right'}, "
                             f"expected the {'left' if side < 0 else 'right'} front corner",
                             field=f"corners.{c.name}")


def front_track(left: Corner, right: Corner) -> float:
    """Front track: the lateral distance between the wheel centres (m)."""
    return float(right.point("WHEEL_CENTRE")[1] - left.point("WHEEL_CENTRE")[1])


def steering_calibration(left: Corner, right: Corner, rack_travels, wheelbase: float,
                         track: float | None = None) -> SteeringTable:
    """Fig. 6.13: steer angle of both front wheels at each rack travel (m), wheels at their
    design height. ``track`` defaults to :func:`front_track`."""
    _pair(left, right)
    racks = np.atleast_1d(np.asarray(rack_travels, dtype=float))
    tl, tr = sweep_rack(left, racks), sweep_rack(right, racks)
    return SteeringTable(racks, tl.steer, tr.steer, float(wheelbase),
                         front_track(left, right) if track is None else float(track))


def mean_steer(left: Corner, right: Corner, rack_travel: float) -> float:
    """Average steer angle (rad) of the two front wheels at a rack travel (m)."""
    return (solve_corner(left, 0.0, rack_travel).steer
            + solve_corner(right, 0.0, rack_travel).steer) / 2


def rack_travel_for_steer(left: Corner, right: Corner, delta: float, rack_limit: float) -> float:
    """Rack travel (m) whose average front steer is ``delta`` (rad, + right turn), searched
    within +-rack_limit; an InputError if the rack cannot reach it."""
    _pair(left, right)
    lo, hi = -abs(rack_limit), abs(rack_limit)

    def f(s):
        return mean_steer(left, right, s) - delta
    f_lo, f_hi = f(lo), f(hi)
    if f_lo * f_hi > 0:
        reach = sorted((f_lo + delta, f_hi + delta))
        raise InputError(f"a mean steer of {np.degrees(delta):.2f} deg is outside what "
                         f"+-{rack_limit * 1e3:.1f} mm of rack gives "
                         f"({np.degrees(reach[0]):.2f}..{np.degrees(reach[1]):.2f} deg)",
                         field="rack.travel_mm")
    return float(brentq(f, lo, hi, xtol=1e-10))


def rack_travel_for_radius(left: Corner, right: Corner, wheelbase: float, radius: float,
                           rack_limit: float) -> float:
    """Rack travel (m) for a turn of radius R (m, + right turn) by Eq. 6.4, delta = l / R."""
    if radius == 0:
        raise InputError("the turn radius must not be 0", field="radius")
    return rack_travel_for_steer(left, right, wheelbase / radius, rack_limit)


def rack_range(left: Corner, right: Corner, limit: float) -> tuple[float, float]:
    """The rack travels (lo <= 0 <= hi, m, within +-limit) that both front corners reach
    before their links lock (to the continuation's resolution, ~1e-7 m)."""
    ends = []
    for end in (-abs(limit), abs(limit)):
        got = [reach(c, 0.0, end).rack_travel for c in (left, right)]
        ends.append(min(got, key=abs))
    return ends[0], ends[1]
