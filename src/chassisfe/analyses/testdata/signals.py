"""The processing a measurement and a simulation get alike (issue: test data): a channel as a
time series, resampling to a common rate, zero-phase low-pass filtering (Butterworth through
``scipy.signal.filtfilt``), alignment by cross-correlation, and the metrics of one channel
against the other (RMS error, normalised RMS, R^2, peak error, lag)."""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
from scipy import signal

from ...errors import InputError
from ...model.testlog import ChannelMap


@dataclass(frozen=True)
class Series:
    """A channel's values against time (s), SI."""

    name: str
    label: str
    units: str
    time: np.ndarray
    values: np.ndarray


# --- the same processing on both sides ------------------------------------------------------

def resample(t: np.ndarray, y: np.ndarray, rate: float, t0: float | None = None,
             t1: float | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Linear interpolation onto a uniform grid of ``rate`` Hz over [t0, t1] (NaNs left out)."""
    ok = np.isfinite(y)
    t, y = t[ok], y[ok]
    t0 = t[0] if t0 is None else max(t0, t[0])
    t1 = t[-1] if t1 is None else min(t1, t[-1])
    n = int(np.floor((t1 - t0) * rate + 1e-9)) + 1
    tt = t0 + np.arange(n) / rate
    return tt, np.interp(tt, t, y)


def lowpass(y: np.ndarray, rate: float, cutoff: float, order: int = 4) -> np.ndarray:
    """Zero-phase Butterworth low-pass (filtfilt: the filter run forwards and backwards)."""
    b, a = signal.butter(order, cutoff / (0.5 * rate))
    if len(y) <= 3 * max(len(a), len(b)):
        raise InputError(f"{len(y)} samples are too few for the order-{order} filter")
    return signal.filtfilt(b, a, y)


def process(s: Series, cmap: ChannelMap, t0=None, t1=None) -> Series:
    """Resample to the map's rate over [t0, t1], then low-pass: the same for both sides."""
    tt, yy = resample(s.time, s.values, cmap.rate, t0, t1)
    return replace(s, time=tt, values=lowpass(yy, cmap.rate, cmap.cutoff, cmap.order))


def _parabolic(c: np.ndarray, k: int) -> float:
    if 0 < k < len(c) - 1:
        den = c[k - 1] - 2 * c[k] + c[k + 1]
        if den < 0:
            return k + 0.5 * (c[k - 1] - c[k + 1]) / den
    return float(k)


def estimate_lag(measured: dict[str, Series], simulated: dict[str, Series], names, rate: float,
                 max_lag: float | None = None, weights: dict | None = None) -> float:
    """Log time minus model time (s) that best lines the channels up (module docstring);
    the processed series of both sides on the same rate."""
    total, lags0 = None, None
    for n in names:
        m, s = measured[n], simulated[n]
        mv, sv = m.values - m.values.mean(), s.values - s.values.mean()
        scale = np.linalg.norm(sv) * np.linalg.norm(mv)
        if scale == 0:
            continue
        mode = "valid" if len(mv) >= len(sv) else "full"
        c = signal.correlate(mv, sv, mode=mode) / scale * (weights or {}).get(n, 1.0)
        lags = signal.correlation_lags(len(mv), len(sv), mode=mode)
        base = m.time[0] - s.time[0]
        if total is None:
            total, lags0, base0 = c, lags, base
        else:
            if len(c) != len(total) or abs(base - base0) > 0.5 / rate:
                raise InputError("the aligned channels must share the log's time grid")
            total = total + c
    if total is None:
        raise InputError("no channel to align on (every fit channel is constant)")
    lag_s = base0 + lags0 / rate
    if max_lag is not None:
        total = np.where(np.abs(lag_s) <= max_lag, total, -np.inf)
    k = int(np.argmax(total))
    return float(base0 + (lags0[0] + _parabolic(total, k)) / rate)


#: a channel varies over the compared window when its standard deviation there is above this
#: many times its noise in the filter's band, and its range above VARIES_RELATIVE of its level
VARIES_NOISE = 3.0
VARIES_RELATIVE = 0.02


def noise_level(values: np.ndarray) -> float:
    """The white noise of a raw channel (its own samples): the median absolute deviation of the
    sample-to-sample differences, / sqrt(2) (a smooth signal changes little per sample, so the
    differences are the noise's; a few steps do not move the median)."""
    d = np.diff(values[np.isfinite(values)])
    if len(d) < 2:
        return 0.0
    return float(1.4826 * np.median(np.abs(d - np.median(d))) / np.sqrt(2.0))


def varies(m: np.ndarray, noise_in_band: float = 0.0) -> bool:
    """Does the measured signal vary over the window (so that R^2 and the NRMSE mean
    something)? Its standard deviation above VARIES_NOISE times the noise left in the filter's
    band, and its range above VARIES_RELATIVE of its largest magnitude (a constant speed of
    10 m/s with 0.05 m/s of noise does not)."""
    span = float(m.max() - m.min()) if len(m) else 0.0
    level = float(np.max(np.abs(m))) if len(m) else 0.0
    return (span > 0 and float(np.std(m)) > VARIES_NOISE * noise_in_band
            and span > VARIES_RELATIVE * level)


def metrics(m: np.ndarray, s: np.ndarray, rate: float, noise_in_band: float = 0.0) -> dict:
    """One channel's measured ``m`` against simulated ``s`` on the same samples: RMS error, the
    mean error (simulated minus measured), NRMSE (RMS over the measured range) and R^2 = 1 -
    SS_res / SS_tot where the signal varies (:func:`varies`, else NaN), the peak error (the
    simulated extreme of the same sign as the measured one, minus it: the measured's
    largest-magnitude sample decides max or min), and the channel's residual lag (s)."""
    e = s - m
    rms = float(np.sqrt(np.mean(e ** 2)))
    span = float(m.max() - m.min())
    ss_tot = float(np.sum((m - m.mean()) ** 2))
    moving = varies(m, noise_in_band)
    k_m = int(np.argmax(np.abs(m)))
    peak_m = float(m[k_m])
    high = peak_m >= 0                     # the measured's extreme is a maximum
    peak_s = float(s.max() if high else s.min())
    mv, sv = m - m.mean(), s - s.mean()
    c = signal.correlate(mv, sv, mode="full")
    lags = signal.correlation_lags(len(mv), len(sv), mode="full")
    k = int(np.argmax(c))
    nan = float("nan")
    return {"rms_error": rms, "mean_error": float(np.mean(e)),
            "nrms": rms / span if moving and span > 0 else nan,
            "r2": 1.0 - float(np.sum(e ** 2)) / ss_tot if moving and ss_tot > 0 else nan,
            "varies": bool(moving),
            "peak_error": peak_s - peak_m, "peak_measured": peak_m,
            "peak_simulated": peak_s, "peak_kind": "max" if high else "min",
            "lag_s": float((lags[0] + _parabolic(c, k)) / rate)}
