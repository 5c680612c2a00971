"""Calibration of chosen model parameters against a log (docs/testdata.md).

**Parameters** (:func:`parameter_value`, :func:`with_parameters`): the suspension file's
``front_``/``rear_`` + ``damper_rate``, ``spring_rate``, ``tyre_stiffness``,
``tyre_damping``; and ``tube_stiffness:NAME``, the effective Young's modulus E (Pa) of the
tubes of line group NAME (``name=`` in the line file) or of the one member NAME = ``A-B``: the
tubes get a copy of their material with that E (nu kept, so G = E / (2 (1 + nu)) follows),
which scales their axial, bending and torsional stiffness alike; its nominal value is their
material's E (they must share one material). ``front_spring_preload``, ``rear_spring_preload``:
the springs' preload beyond the occupants' (N, compression +), a property of the settle test
(``recreations.recreate_settle``; the multibody build sets the occupants' own), nominally 0,
fitted as an added value in steps of 100 N rather than as a ratio.

**The fit** (:func:`calibrate`): ``scipy.optimize.least_squares`` on the ratios p / p0 of
the chosen parameters to their nominal values (finite-difference steps ``diff_step`` of those
ratios: 1 % by default, well above the multibody solver's noise), residuals the weighted
differences of the fit channels over the compared window, each divided by the measured
channel's standard deviation there; the lag is fixed during a fit and re-estimated after it
(with one more fit if it moved by more than a tenth of a sample). Covariance sigma^2
(J^T J)^-1 with sigma^2 = sum(r^2) / (m - n) from the Jacobian at the solution; the low-pass
makes neighbouring samples dependent, so the covariance is scaled by rate / (2 cutoff), the
samples per independent one. 95 % intervals from Student's t on the effective degrees of
freedom.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass, replace

import numpy as np
from scipy import optimize, stats
import xarray as xr

from ...errors import InputError
from ...model.testlog import ChannelMap
from ...model.vehicle import Vehicle
from .calibration_parameters import PARAMETERS, PRELOAD, TUBE, check_name, parameter_units
from .correlation import Comparison, compare
from .recreations import CorrelateOptions, run_test
from .signals import Series

log = logging.getLogger(__name__)

PRELOAD_SCALE = 100.0          # N: the fit's unit step of an added parameter
STATIC = ("twist", "settle")   # tests recreated by linear statics


def tube_members(vehicle: Vehicle, name: str) -> list[int]:
    """The frame members a ``tube_stiffness:`` parameter acts on (a line group or A-B)."""
    target = name[len(TUBE):]
    members = vehicle.frame.members
    hit = [i for i, m in enumerate(members) if m.group == target]
    if not hit and target.count("-") == 1:
        a, b = target.split("-")
        hit = [i for i, m in enumerate(members) if {m.a, m.b} == {a, b}]
    if not hit:
        raise InputError(f"{name}: no line group or member {target!r} in the frame",
                         file=vehicle.file, field="parameters")
    mats = {members[i].material or vehicle.frame.default_material for i in hit}
    if len(mats) != 1:
        raise InputError(f"{name}: the tubes have {len(mats)} materials ({', '.join(mats)}); "
                         "fit one material's tubes at a time", field="parameters")
    return hit


def parameter_value(vehicle: Vehicle, name: str,
                    options: CorrelateOptions = CorrelateOptions()) -> float:
    check_name(name)
    if name in PRELOAD:
        return float(options.spring_preload.get(PRELOAD[name], 0.0))
    if name.startswith(TUBE):
        frame = vehicle.frame
        return float(frame.member_material(frame.members[tube_members(vehicle, name)[0]]).E)
    axle_name, what = PARAMETERS[name]
    axle = vehicle.require_suspension().axles[axle_name]
    return float({"damper_rate": axle.spring.damping, "spring_rate": axle.spring.stiffness,
                  "tyre_stiffness": axle.tyre.stiffness,
                  "tyre_damping": axle.tyre.damping}[what])


def _with_tube_modulus(vehicle: Vehicle, name: str, E: float) -> Vehicle:
    frame = vehicle.frame
    hit = tube_members(vehicle, name)
    base = frame.member_material(frame.members[hit[0]])
    mat = replace(base, name=f"{base.name}@{name[len(TUBE):]}", E=float(E))
    members = list(frame.members)
    for i in hit:
        members[i] = replace(members[i], material=mat.name)
    return replace(vehicle, frame=frame.replace(
        members=tuple(members), materials={**frame.materials, mat.name: mat}))


def with_preload(options: CorrelateOptions, values: dict[str, float]) -> CorrelateOptions:
    """The options with the named preloads set (the other names are the vehicle's)."""
    preload = {**options.spring_preload, **{PRELOAD[n]: float(v) for n, v in values.items()
                                            if n in PRELOAD}}
    return replace(options, spring_preload=preload)


def with_parameters(vehicle: Vehicle, values: dict[str, float]) -> Vehicle:
    """The vehicle with the named parameters changed (a new Vehicle; a preload is the test's,
    :func:`with_preload`)."""
    for name, v in values.items():
        if name in PRELOAD:
            continue
        parameter_value(vehicle, name)
        if name.startswith(TUBE):
            vehicle = _with_tube_modulus(vehicle, name, v)
            continue
        susp = vehicle.require_suspension()
        axles = dict(susp.axles)
        axle_name, what = PARAMETERS[name]
        a = axles[axle_name]
        if what == "damper_rate":
            a = replace(a, spring=replace(a.spring, damping=float(v)))
        elif what == "spring_rate":
            a = replace(a, spring=replace(a.spring, stiffness=float(v)))
        elif what == "tyre_stiffness":
            a = replace(a, tyre=replace(a.tyre, stiffness=float(v)))
        else:
            a = replace(a, tyre=replace(a.tyre, damping=float(v)))
        axles[axle_name] = a
        vehicle = replace(vehicle, suspension=replace(susp, axles=axles))
    return vehicle


@dataclass
class Calibration:
    """The fit: parameter names, nominal and fitted values, standard errors and 95 %
    intervals (SI), the correlation before and after, the lag, the evaluations run."""

    names: tuple[str, ...]
    nominal: np.ndarray
    fitted: np.ndarray
    std_error: np.ndarray
    ci95: np.ndarray                 # (n, 2)
    covariance: np.ndarray           # of the fitted values, SI
    before: Comparison
    after: Comparison
    evaluations: int
    cost: float
    message: str
    sigma: float
    dof: float
    run: xr.Dataset | None = None    # the recreated run with the fitted values

    def summary(self) -> dict:
        return {"parameters": {n: {"nominal": float(p0), "fitted": float(p),
                                   "change": float(p - p0),
                                   "change_percent": 100 * (p / p0 - 1) if p0 else None,
                                   "std_error": float(se), "ci95": [float(lo), float(hi)],
                                   "units": parameter_units(n)}
                               for n, p0, p, se, (lo, hi) in zip(
                                   self.names, self.nominal, self.fitted, self.std_error,
                                   self.ci95)},
                "correlation_matrix": _corr(self.covariance).tolist(),
                "evaluations": self.evaluations, "cost": self.cost, "message": self.message,
                "residual_sigma": self.sigma, "effective_dof": self.dof,
                "lag_before_s": self.before.lag, "lag_after_s": self.after.lag}


def _corr(cov):
    d = np.sqrt(np.diag(cov))
    with np.errstate(invalid="ignore", divide="ignore"):
        return cov / np.outer(d, d)


def _residuals(cmp: Comparison, cmap: ChannelMap, scales: dict[str, float]) -> np.ndarray:
    parts = [c.weight * (cmp.simulated[c.channel] - cmp.measured[c.channel]) / scales[c.channel]
             for c in cmap.channels if c.fit and c.channel in cmp.simulated]
    return np.concatenate(parts)


def evaluation_limit(n_parameters: int, max_nfev: int) -> int:
    """The most runs one least-squares fit takes: ``max_nfev`` steps, each with its forward
    differences (scipy does not count those in ``max_nfev``), one per parameter."""
    return int(max_nfev) * (1 + int(n_parameters))


def calibrate(vehicle: Vehicle, lg_series: dict[str, Series], cmap: ChannelMap,
              names: tuple[str, ...], options: CorrelateOptions, max_nfev: int = 12,
              diff_step: float = 1e-2, xtol: float | None = None, progress=None,
              on_evaluation=None) -> Calibration:
    """Fit ``names`` (module docstring); each evaluation is one recreated run (a multibody
    run, or a static solve for the twist and the settle). ``xtol``: stop when a step changes
    the ratios by less than that; None: 0.1 % for a manoeuvre (the multibody solver's own
    accuracy), 1e-8 for the static tests (exact solves). ``progress``: the manoeuvre's
    (``run_test``); ``on_evaluation(n, limit, values, objective)`` told of each new run the
    fit scores: its number, the most runs the fit may take (:func:`evaluation_limit`; more if
    a moved lag asks for another fit), the parameters (SI) and the objective, half the sum of
    the squared residuals."""
    if xtol is None:
        xtol = 1e-8 if cmap.test.kind in STATIC else 1e-3
    if not names or len(set(names)) != len(names):
        raise InputError("give distinct parameters to fit", field="parameters")
    p0 = np.array([parameter_value(vehicle, n, options) for n in names])
    added = np.array([n in PRELOAD for n in names])
    if np.any(~added & (p0 <= 0)):
        bad = names[int(np.argmax(~added & (p0 <= 0)))]
        raise InputError(f"{bad} is 0 in the model: a relative fit needs a nominal value > 0",
                         field="parameters")
    step = np.where(added, PRELOAD_SCALE, p0)         # p = p0 + (x - 1) step
    cache: dict[tuple, object] = {}
    runs = [0]

    def dataset(x):
        key = tuple(np.round(x, 12))
        if key not in cache:
            values = dict(zip(names, p0 + (np.asarray(x) - 1.0) * step))
            v = with_parameters(vehicle, values)
            runs[0] += 1
            log.info("calibration run %d: %s", runs[0], ", ".join(
                f"{n} {p:.6g}" for n, p in values.items()))
            cache[key] = run_test(v, lg_series, cmap, with_preload(options, values), progress)
            numbers[key] = (runs[0], values)
        return cache[key]

    numbers: dict[tuple, tuple[int, dict]] = {}
    limit = [1 + evaluation_limit(len(names), max_nfev)]      # the nominal run, then a fit

    def told(xx, r):
        key = tuple(np.round(xx, 12))
        if on_evaluation is not None and key in numbers:
            n, values = numbers.pop(key)                      # each run told once
            limit[0] = max(limit[0], n)
            on_evaluation(n, limit[0], values, 0.5 * float(r @ r))
        return r

    x = np.ones(len(names))    # p / p0 (an added one: 1 + (p - p0) / step): steps act on 1
    bounds = (np.where(added, -np.inf, 0.1), np.where(added, np.inf, 10.0))
    before = compare(lg_series, dataset(x), cmap)
    scales = {n: float(np.std(m)) or 1.0 for n, m in before.measured.items()}
    lag = before.lag
    for fits in range(3):
        if fits:
            limit[0] = runs[0] + evaluation_limit(len(names), max_nfev)

        def fun(xx, lag=lag):
            return told(xx, _residuals(compare(lg_series, dataset(xx), cmap, lag=lag), cmap,
                                       scales))
        res = optimize.least_squares(fun, x, diff_step=diff_step, max_nfev=max_nfev,
                                     xtol=xtol, bounds=bounds)
        x = res.x
        new_lag = compare(lg_series, dataset(x), cmap).lag
        moved = abs(new_lag - lag) * cmap.rate
        lag = new_lag
        if moved < 0.1:
            break
    after = compare(lg_series, dataset(x), cmap, lag=lag)
    r = _residuals(after, cmap, scales)
    J = res.jac * (1.0 / step)[None, :]       # d r / d p (SI)
    m, n = len(r), len(names)
    per_independent = cmap.rate / (2.0 * cmap.cutoff)
    dof = max(m / per_independent - n, 1.0)
    sigma2 = float(np.sum(r ** 2)) / (m - n)
    cov = sigma2 * np.linalg.pinv(J.T @ J) * max(per_independent, 1.0)
    se = np.sqrt(np.diag(cov))
    p = p0 + (x - 1.0) * step
    tq = float(stats.t.ppf(0.975, dof))
    return Calibration(tuple(names), p0, p, se, np.stack([p - tq * se, p + tq * se], axis=1),
                       cov, before, after, runs[0], float(res.cost), str(res.message),
                       float(np.sqrt(sigma2)), dof, dataset(x))


