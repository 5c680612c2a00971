"""What every turn measures on the car for its summary (``manoeuvres/connector_turn.py``,
``manoeuvres/wheel_turn.py``):

- :func:`steady_motion`: speed, lateral acceleration and path radius v^2 / a of the chassis
  centre of mass over a steady window, from its recorded velocity: the numbers to hold
  against Eq. 6.5's v^2 / R and R;
- :func:`saturation`: the tyres that use up their friction (which, from when, in which phase,
  the peak use and how long they stay at the limit);
- :func:`switch_contact`: each tyre's in-plane force at the switch to the wheels against
  mu F_z (the settle's pinned-ground preload must not reach the rolling contacts).
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np
import xarray as xr

SATURATED = 0.99          # friction use counted as the limit (the ``sliding`` event's)


class SteadyMotion(TypedDict, total=False):
    """:func:`steady_motion`'s numbers (NaN without a steady window, and no ``window_s``)."""

    speed_m_per_s: float
    lateral_acceleration_m_per_s2: float
    radius_m: float
    window_s: list[float]                 # its first and last sample (s)


def steady_motion(ds: xr.Dataset, window: np.ndarray) -> SteadyMotion:
    """Speed (m/s), lateral acceleration |v x a| / |v| (m/s^2) and radius v^2 / a (m) of the
    chassis centre of mass, averaged over ``window`` (a mask over ``ds.time``); the repeated
    sample at each phase end dropped, the last two samples left out (one-sided gradient)."""
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]
    t = ds["time"].values[keep]
    v = ds["chassis_v"].values[keep, :2]
    a = np.gradient(v, t, axis=0) if len(t) > 2 else np.zeros_like(v)
    speed = np.linalg.norm(v, axis=1)
    lat = np.abs(v[:, 0] * a[:, 1] - v[:, 1] * a[:, 0]) / np.maximum(speed, 1e-9)
    w = np.asarray(window)[keep].copy()
    w[-2:] = False
    if not w.any() or not np.all(np.isfinite(lat[w])):
        return {"speed_m_per_s": float("nan"), "lateral_acceleration_m_per_s2": float("nan"),
                "radius_m": float("nan")}
    s, al = float(speed[w].mean()), float(lat[w].mean())
    return {"speed_m_per_s": s, "lateral_acceleration_m_per_s2": al,
            "radius_m": s * s / al if al > 0 else float("inf"),
            "window_s": [float(t[w][0]), float(t[w][-1])]}


def saturation(ds: xr.Dataset, use: np.ndarray, t_on: float, phases,
               limit: float = SATURATED) -> list[dict]:
    """The tyres whose friction use (``use``, (time, corner)) reaches ``limit`` after the
    wheels take over at ``t_on``: corner, first time and its phase (``phases``: (name, t0,
    t1) rows), the peak use, the time spent at the limit and, in the turn, its share of it."""
    t = ds["time"].values
    after = t > t_on + 1e-9
    dt = np.r_[np.diff(t), 0.0]
    turn = next(((a, b) for name, a, b in phases if name == "turn"), None)
    out = []
    for j, c in enumerate(ds["corner"].values):
        u = np.where(np.isfinite(use[:, j]), use[:, j], 0.0)
        at = after & (u >= limit)
        if not at.any():
            continue
        i = int(np.flatnonzero(at)[0])
        phase = next((name for name, a, b in phases if a - 1e-9 <= t[i] <= b + 1e-9), None)
        row = {"tyre": str(c), "first_s": float(t[i]), "phase": phase,
               "friction_use_peak": float(u[after].max()),
               "friction_use_at_first": float(u[i]),
               "time_at_limit_s": float(dt[at].sum())}
        if turn is not None and turn[1] > turn[0]:
            in_turn = at & (t >= turn[0] - 1e-9)
            row["share_of_turn"] = float(dt[in_turn].sum() / (turn[1] - turn[0]))
        out.append(row)
    return out


def switch_contact(ds: xr.Dataset, t_switch: float, t_end: float, mu: float | None
                   ) -> dict[str, dict]:
    """Per tyre: at the first sample after the switch to the wheels the in-plane forces (SAE
    contact axes, N), the load and |F_xy| / (mu F_z) (``mu`` None: 1), and the peak lateral
    use |F_y| / (mu F_z) from the switch to ``t_end`` (the straight before the turn)."""
    t = ds["time"].values
    hits = np.flatnonzero(np.isclose(t, t_switch))
    if not len(hits):
        return {}
    k = int(hits[-1])
    straight = (t >= t_switch - 1e-9) & (t < t_end - 1e-9)
    straight[:k] = False
    m = mu or 1.0
    out = {}
    for c in ds["corner"].values:
        fx, fy, fz = (ds[n].sel(corner=c).values for n in ("tyre_fx", "tyre_fy", "tyre_fz"))
        lat = np.abs(fy) / np.maximum(m * fz, 1e-9)
        out[str(c)] = {"fx_n": float(fx[k]), "fy_n": float(fy[k]), "fz_n": float(fz[k]),
                       "friction_use": float(np.hypot(fx[k], fy[k]) / max(float(m * fz[k]), 1e-9)),
                       "peak_lateral_use_straight": float(lat[straight].max())
                       if straight.any() else float("nan")}
    return out
