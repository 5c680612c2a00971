"""Recreating the logged test (docs/testdata.md): the model run that sees the log's inputs,
as a history Dataset the correlation compares (``analyses/testdata/correlation.py``).

- ``bump``: the bump of ``manoeuvres/bump.py`` at the logged speed (mean of the speed channels,
  else of the wheel speeds), with the bump geometry of the channel map; a short ramp and hold
  bring the car to speed before it (what the comparison window leaves out).
- ``turn``: the turn of ``manoeuvres/turn.py`` (the connector tyre by default, the map's
  ``tyre``) at the logged speed, radius from the logged steering, steer ramp and angle
  (``analyses/testdata/logged_inputs.py``);
- ``skidpad``: the skidpad of ``manoeuvres/skidpad.py`` at the logged speed on the logged
  path's radius (speed over yaw rate), the logged angle and steer ramp;
- ``launch``: the launch of ``manoeuvres/launch.py`` from the logged speed at its start, for
  the logged launch's length;
- ``braking``: the braking of ``manoeuvres/braking.py`` from the logged speed at its start at
  the logged deceleration, to the logged end speed;
- ``turn-braking``: the braking in a turn of ``manoeuvres/skidpad.py`` at the logged cornering
  speed on the logged path's radius (as the skidpad, read off the log before the braking),
  the logged steer ramp and steady turn, then braking at the logged deceleration for the
  logged braking's length, to its end speed.

Each approaches as its manoeuvre does (a ramp to the speed and a hold; ``ramp_time`` and
``hold_time`` of :class:`CorrelateOptions`, or the manoeuvre's own when None); the compared
window starts at the end of the hold.

The static tests, solved once by linear statics (no multibody run):

- ``twist``: the static twist of Table 4.1 (``analyses/statics/twist.py``: LR and RR fixed, +Fz at
  LF and -Fz at RF, on the rigid ``spider`` or the suspension's ``connectors``) at every
  sample of the rig's load cell (``twist_load``). Linear statics: one solve for a unit load,
  then each model channel is the load history times its unit response, on the log's own
  clock (no lag to find).
- ``settle``: the car at rest on its wheels under gravity (linear statics on the FE vehicle
  model, ``assembly/vehicle.py``, with its occupants, ground nodes as in the settle of Table
  6.1), each spring preloaded by the occupants' share as the multibody build does
  (``mbd/occupants.occupant_spring_preload``) plus the options' ``spring_preload`` per axle
  (N, compression +): u = K^-1 (f_g - B t), the springs' length changes e = B^T u (B their
  length gradients). Constant in time, on the log's clock: what damper pots read, relative to
  the design length, while the car stands (the preload fit's test).

Every run's strain gauges (``analyses/testdata/strain_gauges.py``) are added to its history as
``gauge_strain`` (time, gauge): in a manoeuvre from the chassis's modal coordinates, relative
to the settled car at the end of the gravity settle (a gauge balanced with the car at rest on
its wheels); in the twist and the settle, relative to the unloaded structure.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace

import numpy as np
import xarray as xr

from ...assembly.ground import TABLE_6_1, pin_ground
from ...assembly.vehicle import build_vehicle_model
from ...errors import InputError
from ...fe.mesh import MeshOptions
from ...fe.solvers import solve_static
from ...mbd.occupants import occupant_spring_preload, spring_force_patterns
from ...manoeuvres.tyres.models import TYRES
from ...model.loadcases import GRAVITY_SAE
from ...model.testlog import ChannelMap
from ...model.vehicle import Vehicle
from ..statics import twist
from ...manoeuvres.braking import BrakingOptions
from ...manoeuvres.bump import BumpOptions, run as run_bump
from ...manoeuvres.launch import LaunchOptions
from ...manoeuvres.simulate import simulate
from ...manoeuvres.skidpad import BrakingInTurnOptions, SkidpadOptions
from .logged_inputs import (braking_inputs, corner_time, launch_inputs, skidpad_inputs,
                            turn_angle, turn_braking_inputs, turn_inputs)
from .signals import Series
from .strain_gauges import frame_block, gauge_strains, modal_strains, sites_for
from ...manoeuvres.turn import TurnOptions


@dataclass(frozen=True)
class CorrelateOptions:
    """The recreated run: ``ramp_time`` and ``hold_time`` to reach the logged speed before the
    bump, turn or launch (s; None: 0.3 and 0.1 for the bump, 0.5 and 0.3 for the turn, the
    critical manoeuvres' own for the skidpad and the launch), ``pad`` before the bump;
    ``model_kwargs`` the model's fields of the manoeuvre options (``n_modes``, ``mesh``; the
    twist and the settle use ``mesh``); ``spring_preload`` the settle's preload beyond the
    occupants' per axle (N, compression +)."""

    ramp_time: float | None = None
    hold_time: float | None = None
    pad: float = 0.02
    model_kwargs: dict = field(default_factory=dict)   # n_modes, mesh, ...
    spring_preload: dict = field(default_factory=dict)  # axle -> N, compression +, settle

    def approach(self, ramp: float, hold: float) -> dict:
        """ramp_time and hold_time: these options', else the given defaults."""
        return dict(ramp_time=ramp if self.ramp_time is None else self.ramp_time,
                    hold_time=hold if self.hold_time is None else self.hold_time,
                    **self.model_kwargs)


def logged_speed(series: dict[str, Series], cmap: ChannelMap) -> float:
    """Mean of the speed channels over the log (else of the wheel speeds), m/s."""
    for q in ("speed", "wheel_speed"):
        vals = [np.nanmean(series[c.channel].values) for c in cmap.of(q)]
        if vals:
            v = float(np.mean(vals))
            if not v > 0:
                raise InputError(f"the logged {q} is {v:.3g} m/s: the bump needs the car "
                                 "moving forward")
            return v
    raise InputError("the channel map names no speed or wheel_speed channel: the recreated "
                     "run needs the logged speed", file=cmap.file, field="channels")


def bump_options(speed: float, cmap: ChannelMap, options: CorrelateOptions) -> BumpOptions:
    t = cmap.test
    return BumpOptions(speed=speed, pad=options.pad, after=t.after, height=t.height,
                       length=t.length, corners=t.corners, **options.approach(0.3, 0.1))


def recreate(vehicle: Vehicle, speed: float, cmap: ChannelMap, options: CorrelateOptions,
             progress=None):
    """The bump run at the logged speed (module docstring); the ManoeuvreResult."""
    return _completed(run_bump(vehicle, bump_options(speed, cmap, options), progress))


def _completed(result):
    if not result.completed:
        raise InputError(f"the recreated run stopped: {result.record.stop}")
    return result


def manoeuvre_options(vehicle: Vehicle, series: dict[str, Series], cmap: ChannelMap,
                      options: CorrelateOptions):
    """The options of the turn, skidpad, launch, braking or braking in a turn the log implies
    (module docstring)."""
    kind = cmap.test.kind
    if kind == "turn":
        got = turn_inputs(series, cmap, vehicle)
        opts = TurnOptions(speed=got.speed, radius=abs(got.radius), direction=got.direction,
                           steer_time=got.steer_time, tyre=cmap.test.tyre,
                           **options.approach(0.5, 0.3))
        blend = opts.blend if not TYRES[opts.tyre].on_wheels else 0.0
        return replace(opts, angle=turn_angle(got, blend))
    if kind == "skidpad":
        got = skidpad_inputs(series, cmap)
        extra = {"steer_time": got.steer_time} if got.steer_time else {}
        return SkidpadOptions(speed=got.speed, auto_speed=False, radius=abs(got.radius),
                              direction=got.direction, angle=got.angle,
                              **extra, **options.approach(2.0, 0.3))
    if kind == "launch":
        got = launch_inputs(series, cmap)
        return LaunchOptions(speed=got.speed, launch_time=got.launch_time,
                             **options.approach(1.0, 0.3))
    if kind == "braking":
        got = braking_inputs(series, cmap)
        return BrakingOptions(speed=got.speed, decel=got.decel, end_speed=got.end_speed,
                              **options.approach(2.0, 0.3))
    if kind == "turn-braking":
        turn, brake = turn_braking_inputs(series, cmap)
        steer = turn.steer_time or BrakingInTurnOptions.steer_time
        return BrakingInTurnOptions(
            speed=turn.speed, auto_speed=False, radius=abs(turn.radius),
            direction=turn.direction, steer_time=steer,
            corner_time=corner_time(turn, brake, steer, cmap), decel=brake.decel,
            end_speed=brake.end_speed, brake_time=brake.duration,
            **options.approach(2.0, 0.3))
    raise InputError(f"test kind {kind!r} is not a manoeuvre from logged inputs",
                     file=cmap.file, field="test.kind")


def recreate_manoeuvre(vehicle: Vehicle, series: dict[str, Series], cmap: ChannelMap,
                       options: CorrelateOptions, progress=None):
    """The turn, skidpad, launch, braking or braking in a turn at the logged inputs; the
    ManoeuvreResult."""
    opts = manoeuvre_options(vehicle, series, cmap, options)
    return _completed(simulate(vehicle, opts, progress))


def with_gauges(result, cmap: ChannelMap) -> xr.Dataset:
    """The run's history with its strain gauges (module docstring)."""
    ds = result.dataset
    specs = cmap.of("strain")
    if not specs:
        return ds
    G = modal_strains(result.vehicle_mbd, specs)                    # (n_gauges, n_modes)
    eps = ds["modal_q"].values @ G.T
    t = ds["time"].values
    settled = int(np.argmin(np.abs(t - float(ds.attrs.get("gravity_step_s", t[0])))))
    eps = eps - eps[settled]
    return ds.assign(gauge_strain=(("time", "gauge"), eps)).assign_coords(
        gauge=[c.channel for c in specs])


def recreate_twist(vehicle: Vehicle, series: dict[str, Series], cmap: ChannelMap,
                   options: CorrelateOptions) -> xr.Dataset:
    """The static twist at the logged load (module docstring)."""
    loads = cmap.of("twist_load")
    if len(loads) != 1:
        raise InputError(f"a twist test needs one twist_load channel (the rig's load cell), "
                         f"the map names {len(loads)}", file=cmap.file, field="channels")
    load = series[loads[0].channel]
    mesh = options.model_kwargs.get("mesh", MeshOptions())
    model, _, _ = twist.supported_model(vehicle, cmap.test.support, mesh)
    f = np.zeros((model.n_dof, 1))
    f[model.dof("LF", 2)], f[model.dof("RF", 2)] = 1.0, -1.0        # as twist.run
    u = solve_static(model.stiffness(), f, model.reduction())
    specs = cmap.of("strain")
    unit = gauge_strains(frame_block(model, vehicle.frame),
                         sites_for(model, vehicle.frame, specs), u)[:, 0]
    return xr.Dataset(
        {"twist_load": (("time",), load.values),
         "gauge_strain": (("time", "gauge"), load.values[:, None] * unit[None, :])},
        coords={"time": load.time, "gauge": [c.channel for c in specs],
                "corner": list(vehicle.corners)},
        attrs={"test": "twist", "log_clock": 1, "support": cmap.test.support})


def recreate_settle(vehicle: Vehicle, series: dict[str, Series], cmap: ChannelMap,
                    options: CorrelateOptions) -> xr.Dataset:
    """The car settled on its wheels (module docstring), on the time of the log's springs."""
    pots = cmap.of("spring_dl")
    if not pots:
        raise InputError("a settle test needs spring_dl channels (damper pots)",
                         file=cmap.file, field="channels")
    vm = build_vehicle_model(vehicle, mesh=options.model_kwargs.get("mesh", MeshOptions()))
    preload = occupant_spring_preload(vm, GRAVITY_SAE)
    model = vm.model.copy()
    pin_ground(model, vm.corners, TABLE_6_1, "Table 6.1")
    f = model.mass() @ (model.rigid_body_fields()[:, :3] @ np.asarray(GRAVITY_SAE))
    B = spring_force_patterns(vm, model)
    axles = vehicle.require_suspension()
    tension = np.zeros(len(vm.corners))
    for k, corner in enumerate(vm.corners):
        axle = axles.corner(corner).axle
        tension[k] = preload[corner] - options.spring_preload.get(axle, 0.0)
    u = solve_static(model.stiffness(), f - B @ tension, model.reduction())
    e = B.T @ u
    t = series[pots[0].channel].time
    data = {"spring_dl": (("time", "corner"), np.tile(e, (len(t), 1)))}
    specs = cmap.of("strain")
    if specs:
        g = gauge_strains(frame_block(model, vehicle.frame),
                          sites_for(model, vehicle.frame, specs), u)[:, 0]
        data["gauge_strain"] = (("time", "gauge"), np.tile(g, (len(t), 1)))
    return xr.Dataset(data, coords={"time": t, "corner": list(vm.corners),
                                    "gauge": [c.channel for c in specs]},
                      attrs={"test": "settle", "log_clock": 1})


def run_test(vehicle: Vehicle, series: dict[str, Series], cmap: ChannelMap,
             options: CorrelateOptions, progress=None) -> xr.Dataset:
    """The recreated test of the channel map's kind, as a history Dataset with its gauges."""
    kind = cmap.test.kind
    if options.spring_preload and kind != "settle":
        raise InputError("a spring preload is fitted on a settle test (the multibody build "
                         "sets the occupants' preload)", field="parameters")
    if kind == "twist":
        return recreate_twist(vehicle, series, cmap, options)
    if kind == "settle":
        return recreate_settle(vehicle, series, cmap, options)
    if kind == "bump":
        speed = logged_speed(series, cmap)
        return with_gauges(recreate(vehicle, speed, cmap, options, progress), cmap)
    if kind in ("turn", "skidpad", "launch", "braking", "turn-braking"):
        return with_gauges(recreate_manoeuvre(vehicle, series, cmap, options, progress), cmap)
    raise InputError(f"test kind {kind!r} is not recreated", file=cmap.file,
                     field="test.kind")
