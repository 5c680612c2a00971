"""Logged channels against the simulation (docs/testdata.md): the model's value of every
mapped channel, the same processing on both sides, alignment and metrics. The recreated test
is ``analyses/testdata/recreations.py``, the calibration ``analyses/testdata/calibration.py``.

**Model channels** (:func:`simulated_series`) from a recreated run's history Dataset
(``manoeuvres/runner.py``, or the static twist's of ``recreations.py``): ``spring_dl`` the spring
length change at the corner; ``speed`` the chassis's horizontal speed (``chassis_v`` x and
y: a GPS speed, also in a turn); ``wheel_speed`` the wheel centre's horizontal speed;
``acceleration`` the specific force a - g (what an accelerometer reads; SAE axes, z down,
so -9.81 m/s^2 in z at rest), at a recorded chassis ``node`` from its displacement history,
or at the centre of mass from ``chassis_v`` (a ``position`` adds the rigid-body terms of the
recorded roll and pitch rates);
``angular_rate`` x, y the roll and pitch rates, z the yaw rate (``chassis_omega`` z);
``rack_travel`` the recreated run's steering input where it has one (``rack_input``);
``strain`` the history's ``gauge_strain`` (``analyses/testdata/strain_gauges.py``: from the beam
section forces of the chassis's elastic field, relative to the settled car at rest, as a
gauge balanced with the car on its wheels reads).

**Processing** (:func:`process`), identical for measured and simulated: linear resampling to
a common rate, then a zero-phase Butterworth low-pass (``scipy.signal.butter`` +
``filtfilt``, so no phase lag is added). **Alignment** (:func:`estimate_lag`): the lag that
maximises the summed normalised cross-correlation of the fit channels, refined to a fraction
of a sample by a parabola through the peak; log time = model time + lag (a run driven by the
log's own channels, the static twist or settle, is on the log's clock: lag 0, compared
``EDGE_PERIODS`` / cutoff in from the log's ends, clear of the filter's end effects).
**Metrics** per channel over the compared window (``signals.metrics``): RMS and mean error,
the RMS normalised by the measured range (NRMSE) and the coefficient of determination R^2 = 1 -
SS_res / SS_tot where the measured signal varies (``signals.varies``: above three times its
noise in the filter's band, the noise from the raw log's own sample-to-sample differences),
the peak error (the simulated extreme of the same sign as the measured one, minus it) and the
channel's own residual time lag after the common alignment; a channel the map gives a
``tolerance`` passes or fails (:func:`verdict`).
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, field, replace

import numpy as np

from ...errors import InputError
from ...model.testlog import DISPLAY, ChannelMap, ChannelSpec, Log
from ...model.vehicle import Vehicle
from ...units import GRAVITY_SAE
from .signals import Series, estimate_lag, metrics, noise_level, process

log = logging.getLogger(__name__)
G_SAE = np.array(GRAVITY_SAE)                 # gravity in SAE global axes (z down)
AXIS = {"x": 0, "y": 1, "z": 2}
#: a run on the log's own clock is compared this many 1 / cutoff in from the log's ends, where
#: filtfilt's odd-extension padding pins the filtered signal to the end samples (measured on
#: the settle: intervals 20 % too narrow with the edges in, 20 seeds)
EDGE_PERIODS = 3.0


# --- the two sides -------------------------------------------------------------------------

def tyre_radius(vehicle: Vehicle, corner: str) -> float:
    susp = vehicle.require_suspension()
    return float(susp.axles[susp.corner(corner).axle].tyre.radius)


def measured_series(lg: Log, cmap: ChannelMap, vehicle: Vehicle) -> dict[str, Series]:
    """The mapped channels of the log in the model's quantities (ChannelSpec: sign, scale,
    offset; wheel speeds in rad/s times the tyre radius; a strain gauge corrected from the
    logger's gauge factor to the gauge's, or from a quarter bridge's mV/V)."""
    out = {}
    for c in cmap.channels:
        if c.channel not in lg.channels:
            raise InputError(f"channel {c.channel!r} is not in the log (it has: "
                             f"{', '.join(list(lg.channels)[:20])})", file=cmap.file,
                             field=f"channels.{c.channel}")
        ch = lg.channels[c.channel]
        x = ch.values
        if c.quantity == "wheel_speed" and ch.si_units == "rad/s":
            x = x * tyre_radius(vehicle, c.corner)
        elif c.quantity == "strain":
            if ch.si_units == "V/V":          # quarter bridge: Vo / Vex = GF eps / 4
                x = 4.0 * x / c.gauge_factor
            else:
                x = x * c.logger_gauge_factor / c.gauge_factor
        out[c.channel] = Series(c.channel, c.label, _si_unit(c), lg.time,
                                c.sign * (c.scale * x + c.offset))
    return out


def _si_unit(c: ChannelSpec) -> str:
    from_quantity = {"spring_dl": "m", "rack_travel": "m", "wheel_speed": "m/s", "speed": "m/s",
                     "acceleration": "m/s^2", "angular_rate": "rad/s", "strain": "1",
                     "twist_load": "N"}
    return from_quantity[c.quantity]


def simulated_series(ds, cmap: ChannelMap) -> tuple[dict[str, Series], dict[str, str]]:
    """The model's value of every mapped channel (module docstring), and why the others are
    not simulated."""
    t = ds["time"].values
    keep = np.r_[np.diff(t) > 0, True]        # a phase boundary can repeat a time: keep one
    ds, t = ds.isel(time=np.flatnonzero(keep)), t[keep]
    out, missing = {}, {}
    for c in cmap.channels:
        y, why = _model_value(ds, c, t)
        if y is None:
            missing[c.channel] = why
        else:
            out[c.channel] = Series(c.channel, c.label, _si_unit(c), t, np.asarray(y, float))
    return out, missing


#: what each quantity reads from the history (the first that the run lacks: not simulated)
NEEDS = {"spring_dl": "spring_dl", "speed": "chassis_v", "wheel_speed": "wheel_v",
         "acceleration": "chassis_v", "angular_rate": "chassis_rot", "strain": "gauge_strain",
         "twist_load": "twist_load"}


def _model_value(ds, c: ChannelSpec, t):
    q = c.quantity
    need = NEEDS.get(q)
    if need is not None and need not in ds:
        return None, f"the recreated {ds.attrs.get('test', 'run')} has no {need}"
    corners = list(ds["corner"].values) if "corner" in ds.coords else []
    if c.corner is not None and c.corner not in corners:
        raise InputError(f"unknown corner {c.corner!r} (one of {', '.join(corners)})",
                         field=f"channels.{c.channel}.corner")
    if q == "spring_dl":
        return ds["spring_dl"].sel(corner=c.corner).values, ""
    if q == "speed":              # a GPS speed: the horizontal speed, also in a turn
        v = ds["chassis_v"].values
        return np.hypot(v[:, 0], v[:, 1]), ""
    if q == "wheel_speed":
        v = ds["wheel_v"].sel(corner=c.corner).values
        return np.hypot(v[:, 0], v[:, 1]), ""
    if q == "acceleration":
        k = AXIS[c.axis]
        if c.node is not None:
            nodes = list(ds["node"].values)
            if c.node not in nodes:
                raise InputError(f"node {c.node!r} is not recorded (recorded: "
                                 f"{', '.join(nodes)})", field=f"channels.{c.channel}.node")
            u = ds["node_u"].sel(node=c.node).values[:, k]
            a = np.gradient(np.gradient(u, t), t)
        else:
            a = np.gradient(ds["chassis_v"].values[:, k], t)
            if isinstance(c.position, tuple):
                r = np.asarray(c.position)
                w = np.stack([np.gradient(ds["roll"].values, t),
                              np.gradient(ds["pitch"].values, t), np.zeros_like(t)], axis=1)
                dw = np.gradient(w, t, axis=0)
                extra = np.cross(dw, r) + np.cross(w, np.cross(w, r))
                a = a + extra[:, k]
        return a - G_SAE[k], ""
    if q == "angular_rate":
        if c.axis == "z":
            if "chassis_omega" not in ds:
                return None, "the recreated run has no yaw rate"
            return ds["chassis_omega"].sel(axis="z").values, ""
        return np.gradient(ds["roll" if c.axis == "x" else "pitch"].values, t), ""
    if q == "rack_travel":
        if "rack_input" not in ds:
            return None, "the recreated run does not steer (no rack travel in its history)"
        return ds["rack_input"].values, ""
    if q == "strain":
        return ds["gauge_strain"].sel(gauge=c.channel).values, ""
    if q == "twist_load":
        return ds["twist_load"].values, ""
    return None, f"quantity {q} is not simulated"


@dataclass
class Comparison:
    """Measured and simulated channels processed alike, aligned (``lag``: log time = model
    time + lag), on the compared window of model time; metrics per channel."""

    time: np.ndarray
    measured: dict[str, np.ndarray]
    simulated: dict[str, np.ndarray]
    lag: float
    metrics: dict[str, dict]
    labels: dict[str, str]
    units: dict[str, str]
    not_simulated: dict[str, str] = field(default_factory=dict)
    quantities: dict[str, str] = field(default_factory=dict)
    verdicts: dict[str, dict | None] = field(default_factory=dict)
    window: tuple[float, float] = (0.0, 0.0)


def in_band_noise(s: Series, cutoff: float) -> float:
    """The raw channel's white noise (``signals.noise_level``) left after the low-pass: times
    sqrt(2 cutoff / its sample rate)."""
    if len(s.time) < 3:
        return 0.0
    fs = 1.0 / float(np.median(np.diff(s.time)))
    return noise_level(s.values) * float(np.sqrt(min(1.0, 2.0 * cutoff / fs)))


def verdict(met: dict, spec: ChannelSpec) -> dict | None:
    """Pass or fail against the channel's ``tolerance`` (None without one): nrmse at most,
    r2 at least (both only where the signal varies), rms at most (in the display unit,
    ``model/testlog.DISPLAY``), peak_percent: the same-sign peak error at most this % of the
    measured peak. ``pass`` None when no check applies."""
    tol = dict(spec.tolerance)
    if not tol:
        return None
    factor = DISPLAY[spec.quantity][1]
    checks = {}
    if "nrmse" in tol and met["varies"]:
        checks["nrmse"] = (met["nrms"], tol["nrmse"], met["nrms"] <= tol["nrmse"])
    if "r2" in tol and met["varies"]:
        checks["r2"] = (met["r2"], tol["r2"], met["r2"] >= tol["r2"])
    if "rms" in tol:
        v = met["rms_error"] * factor
        checks["rms"] = (v, tol["rms"], v <= tol["rms"])
    if "peak_percent" in tol and met["peak_measured"] != 0:
        v = 100.0 * abs(met["peak_error"] / met["peak_measured"])
        checks["peak_percent"] = (v, tol["peak_percent"], v <= tol["peak_percent"])
    return {"pass": all(c[2] for c in checks.values()) if checks else None,
            "checks": {k: {"value": float(v), "limit": float(lim), "pass": bool(ok)}
                       for k, (v, lim, ok) in checks.items()}}


def compare(lg_series: dict[str, Series], ds, cmap: ChannelMap, lag: float | None = None,
            window: tuple[float, float] | None = None) -> Comparison:
    """Process both sides, align (unless ``lag`` is given) and compute the metrics over
    ``window`` (model time; default the Dataset's compare window)."""
    sim, missing = simulated_series(ds, cmap)
    w0, w1 = window or compare_window(ds)
    if ds.attrs.get("log_clock"):      # both sides span the log: leave the filter's edges out
        edge = EDGE_PERIODS / cmap.cutoff
        sim_p = {n: _within(process(s, cmap), w0 + edge, w1 - edge) for n, s in sim.items()}
    else:
        sim_p = {n: process(s, cmap, w0, w1) for n, s in sim.items()}
    meas_p = {n: process(lg_series[n], cmap) for n in sim}
    fit = [c.channel for c in cmap.channels if c.fit and c.channel in sim]
    if lag is None and ds.attrs.get("log_clock"):
        lag = 0.0                     # the run was driven by the log's own channels
    if lag is None:
        lag = estimate_lag(meas_p, sim_p, fit, cmap.rate, cmap.max_lag,
                           {c.channel: c.weight for c in cmap.channels})
    tt = next(iter(sim_p.values())).time if sim_p else np.zeros(0)
    measured, simulated, mets = {}, {}, {}
    for n, s in sim_p.items():
        mp = meas_p[n]
        if tt[0] + lag < mp.time[0] - 1e-9 or tt[-1] + lag > mp.time[-1] + 1e-9:
            raise InputError(f"the log does not cover the compared window of {n!r} "
                             f"(model {tt[0]:.3f}-{tt[-1]:.3f} s + lag {lag:.3f} s)")
        measured[n] = np.interp(tt + lag, mp.time, mp.values)
        simulated[n] = s.values
        mets[n] = metrics(measured[n], s.values, cmap.rate,
                          in_band_noise(lg_series[n], cmap.cutoff))
    specs = {c.channel: c for c in cmap.channels}
    return Comparison(tt, measured, simulated, lag, mets,
                      {n: s.label for n, s in sim.items()},
                      {n: s.units for n, s in sim.items()}, missing,
                      {n: specs[n].quantity for n in sim},
                      {n: verdict(mets[n], specs[n]) for n in sim},
                      (float(tt[0]), float(tt[-1])) if len(tt) else (w0, w1))


def _within(s: Series, t0: float, t1: float) -> Series:
    keep = (s.time >= t0 - 1e-9) & (s.time <= t1 + 1e-9)
    if keep.sum() < 2:
        raise InputError(f"the log of {s.name!r} is too short for the low-pass's edges "
                         f"({EDGE_PERIODS:g} / cutoff_hz at each end)")
    return replace(s, time=s.time[keep], values=s.values[keep])


def compare_window(ds) -> tuple[float, float]:
    """From the end of the recreated run's hold (the bump step, the turn, the launch) to its
    end (model time); the whole of a static test."""
    t = ds["time"].values
    return float(ds.attrs.get("hold_end_s", t[0])), float(t[-1])


def synthetic_log(ds, cmap: ChannelMap, offset: float, rate: float, noise: dict[str, float],
                  seed: int = 0, t0: float | None = None) -> tuple[np.ndarray, dict]:
    """A measurement made from a model run (the synthetic test): every simulated channel of
    the map, undone from the map's sign, scale and offset (and a strain from the gauge's
    gauge factor to the logger's), sampled at ``rate`` Hz from model
    time ``t0`` (default the end of the ramp) to the end, on the log's clock (log time = model
    time + ``offset``), plus Gaussian noise of ``noise[channel]`` (SI). Returns (time, values
    by channel, SI)."""
    sim, _ = simulated_series(ds, cmap)
    t = ds["time"].values
    start = float(ds.attrs.get("ramp_end_s", t[0])) if t0 is None else t0
    tt = start + np.arange(int(np.floor((t[-1] - start) * rate)) + 1) / rate
    rng = np.random.default_rng(seed)
    out = {}
    for c in cmap.channels:
        if c.channel not in sim:
            continue
        y = np.interp(tt, sim[c.channel].time, sim[c.channel].values)
        y = y + rng.normal(0.0, noise.get(c.channel, 0.0), len(tt))
        x = (c.sign * y - c.offset) / c.scale
        if c.quantity == "strain":        # what a logger set to logger_gauge_factor shows
            x = x * c.gauge_factor / c.logger_gauge_factor
        out[c.channel] = x
    return tt + offset, out
