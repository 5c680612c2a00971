"""Any manoeuvre of the contract (``manoeuvres/runner.py``) on a vehicle: the model built once, the
run, and a :class:`ManoeuvreResult` whose summary is the same for every manoeuvre plus the
manoeuvre's own.

Options are typed dataclasses on shared fields: :class:`ModelOptions` (the multibody model),
:class:`ManoeuvreOptions` (a speed reached over a ramp and held) and, in the manoeuvres'
modules, one subclass each (``BumpOptions``, ``TurnOptions``, ``SpeedStepOptions``).
"""

from __future__ import annotations

import logging
import sys
import time
from dataclasses import dataclass, field, fields

import numpy as np
import xarray as xr

from ..errors import InputError
from ..fe.mesh import MeshOptions
from .runner import Manoeuvre, RunRecord, run_manoeuvre
from ..mbd.options import MBDOptions, mode_cutoff_hz
from ..mbd.vehicle import build_vehicle_mbd
from ..model.vehicle import Vehicle

log = logging.getLogger(__name__)
MAX_MODES = 500


def check_positive(options, names) -> None:
    for name in names:
        value = getattr(options, name)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(
                value) or not value > 0:
            raise InputError(f"must be a number > 0, got {value!r}", field=name)


@dataclass(frozen=True)
class ModelOptions:
    """The multibody model: ``n_modes`` fixed-interface chassis modes (Craig-Bampton; ``None``:
    the rule of ``mbd/vehicle.py``, those below 1 / (k h) for the manoeuvre's smallest time
    step h, :func:`smallest_step`), the chassis ``mesh``, stiffness-proportional
    ``chassis_damping`` (s), and ``fast_module``: exudyn's ``exudynCPPfast`` (no range
    checks, AVX2; 1.2-1.6x faster, benchmarks/bump_speed.py) if exudyn is not imported yet;
    ``all_pickups``: the statically complete chassis basis (``MBDOptions.all_pickups``)."""

    n_modes: int | None = None
    mesh: MeshOptions = MeshOptions()
    chassis_damping: float = 2e-4
    fast_module: bool = True
    all_pickups: bool = False

    def __post_init__(self):
        if self.n_modes is not None and (
                isinstance(self.n_modes, bool) or not isinstance(self.n_modes, int)
                or not 0 < self.n_modes <= MAX_MODES):
            raise InputError(f"must be a whole number in 1..{MAX_MODES}, got {self.n_modes!r}",
                             field="n_modes")
        if not (np.isfinite(self.chassis_damping) and self.chassis_damping >= 0):
            raise InputError(f"must be >= 0, got {self.chassis_damping!r}",
                             field="chassis_damping")

    def mbd(self, smallest_step: float | None = None) -> MBDOptions:
        """The multibody options; without ``n_modes`` the cut-off frequency follows from the
        manoeuvre's ``smallest_step`` (s), if given."""
        cutoff = (mode_cutoff_hz(smallest_step) if self.n_modes is None and smallest_step
                  else None)
        return MBDOptions(n_modes=self.n_modes, mode_cutoff_hz=cutoff, mesh=self.mesh,
                          chassis_damping=self.chassis_damping,
                          all_pickups=bool(self.all_pickups))


@dataclass(frozen=True)
class ManoeuvreOptions(ModelOptions):
    """Shared by every manoeuvre that drives the car up to ``speed`` (m/s) over ``ramp_time``
    and holds it ``hold_time`` (s; Table 6.2)."""

    speed: float = 11.176
    ramp_time: float = 5.0
    hold_time: float = 4.5

    def __post_init__(self):
        super().__post_init__()
        check_positive(self, ("speed", "ramp_time"))
        if not (np.isfinite(self.hold_time) and self.hold_time >= 0):
            raise InputError(f"must be >= 0, got {self.hold_time!r}", field="hold_time")

    def resolve(self, vehicle: Vehicle):
        """The manoeuvre this spec runs on ``vehicle`` (the contract's object, what the runner
        runs), with what depends on the vehicle filled in and checked (a one-line
        InputError naming the field, before anything is built): here the spec itself; a
        manoeuvre that needs the vehicle (a tyre set, a steering input) overrides it."""
        return self

    def model(self) -> ModelOptions:
        return ModelOptions(**{f.name: getattr(self, f.name) for f in fields(ModelOptions)})


@dataclass
class ManoeuvreResult:
    """A manoeuvre run on a vehicle: the record (histories, events, phases) and the summary."""

    name: str
    variant: str
    options: object
    record: RunRecord
    n_chassis_modes: int
    timings: dict[str, float] = field(default_factory=dict)

    @property
    def run(self) -> RunRecord:
        return self.record

    @property
    def vehicle_mbd(self):
        """The multibody vehicle the run was made on (``mbd.vehicle.VehicleMBD``; not
        picklable: distil the result in the process that ran it, ``analyses/loads/distill.py``)."""
        return self.record.recorder.vm if self.record.recorder is not None else None

    @property
    def dataset(self) -> xr.Dataset:
        return self.record.dataset

    @property
    def events(self):
        return self.record.events

    @property
    def completed(self) -> bool:
        return self.record.completed

    def summary(self) -> dict:
        """Wall and simulated time, steps, real-time factor, the settle check, the phases and
        events, and the manoeuvre's own numbers (the contents of summary.json)."""
        r = self.record
        dyn = r.wall_s.get("dynamic_s", float("nan"))
        s = r.settle
        if s is None:                     # the runner settles before anything else
            raise RuntimeError("a run record without its gravity settle")
        out = {
            "vehicle": self.name, "variant": self.variant, "manoeuvre": r.manoeuvre.name,
            "completed": r.completed, "stop": r.stop or None,
            "wheelbase_m": float(r.dataset.attrs["wheelbase_m"]),
            "simulated_s": r.simulated_s, "gravity_step_s": r.manoeuvre.gravity_time,
            "steps": r.steps, "chassis_modes": self.n_chassis_modes,
            "wall_s": {**self.timings, **r.wall_s},
            "real_time_factor": r.simulated_s / dyn if dyn > 0 else None,
            "settle": {"total_mass_kg": s.total_mass,
                       "centre_of_mass_m": s.centre_of_mass.tolist(),
                       "wheel_load_n": s.vertical_load(), "eq_6_2_6_3_n": s.expected_z,
                       "relative_error": s.relative_error(),
                       "ground_reaction_xyz_n": {c: v.tolist()
                                                 for c, v in s.reactions.items()}},
            "phases": r.phase_table(),
        }
        bare = settle_without_occupants(self.vehicle_mbd)
        if bare is not None:
            out["settle_without_occupants"] = bare
        out.update(r.manoeuvre.summary(r))
        out["events"] = [e.as_dict() for e in r.events]
        return out


def settle_without_occupants(vm) -> dict | None:
    """Eqs. 6.2/6.3 for the same car without its occupants, the configuration of the thesis's
    gravity check (Table 6.4: no driver or engine, 6.1), from the run's own model: mass and
    centre of mass of the chassis and the suspension bodies, the wheel loads F_z1 = m g a_2 /
    (2 l) at each front ground node and F_z2 = m g a_1 / (2 l) at each rear one (N, a_1, a_2
    the centre of mass's distances to the front and rear ground nodes' mean x, l = a_1 + a_2).
    None for a car without occupants (its own settle is that configuration), without a model,
    or without gravity."""
    if vm is None or not getattr(vm, "occupants", None):
        return None
    gravity = float(np.linalg.norm(vm.options.gravity))
    if gravity <= 0:
        return None
    parts = list(vm.layout.bodies.values())
    m = np.array([vm.chassis_mass] + [b.mass for b in parts])
    com = np.average(np.array([vm.origin] + [b.com for b in parts]), axis=0, weights=m)
    s = vm.fe.suspension
    x = {a: float(np.mean([vm.ground[c.name].xyz[0] for c in s.axle_corners(a)]))
         for a in ("front", "rear")}
    a1, a2 = x["front"] - com[0], com[0] - x["rear"]
    w = float(m.sum()) * gravity
    return {"total_mass_kg": float(m.sum()), "centre_of_mass_m": com.tolist(),
            "eq_6_2_6_3_n": {c.name: w * (a2 if c.axle == "front" else a1) / (2 * (a1 + a2))
                             for c in s.corners},
            "without": sorted(vm.occupants)}


def bulkhead_nodes(vehicle: Vehicle) -> tuple[str, ...]:
    """Lower nodes of the front and rear bulkheads: the first and last twist stations."""
    st = vehicle.stations
    if not st:
        return ()
    return (st[0].left, st[0].right, st[-1].left, st[-1].right)


def smallest_step(manoeuvre) -> float | None:
    """The smallest fixed time step (s) ``manoeuvre`` will take, known before the model is
    built: across the bump for the bump (``steps.bump_step``), else the least of its fields
    named ``step`` or ``*_step`` (ramp, steer, turn steps); ``None`` if it has none."""
    steps = getattr(manoeuvre, "steps", None)
    if steps is not None and hasattr(steps, "bump_step") and hasattr(manoeuvre,
                                                                      "bump_duration"):
        return float(steps.bump_step(manoeuvre.bump_duration))
    found = [float(getattr(manoeuvre, f.name)) for f in fields(manoeuvre)
             if (f.name == "step" or f.name.endswith("_step"))
             and isinstance(getattr(manoeuvre, f.name), (int, float))
             and not isinstance(getattr(manoeuvre, f.name), bool)
             and getattr(manoeuvre, f.name) > 0]
    return min(found) if found else None


def choose_exudyn_module(fast: bool) -> str:
    """Ask for exudyn's fast module before its first import (``sys.exudynFast``, exudyn's own
    switch); returns the module that is or will be loaded."""
    if "exudyn" not in sys.modules:
        sys.exudynFast = bool(fast)  # type: ignore[attr-defined]
    loaded = [m for m in sys.modules if m.endswith("exudynCPPfast")]
    return "exudynCPPfast" if loaded or ("exudyn" not in sys.modules and fast) else "exudynCPP"


def simulate(vehicle: Vehicle, options, progress=None, build_progress=None) -> ManoeuvreResult:
    """Any manoeuvre's spec (its options) on ``vehicle``: resolved on the vehicle
    (``options.resolve(vehicle)``: a one-line InputError before anything is built), the
    multibody vehicle built once (``mbd/vehicle.py``; ``build_progress(stage, done, total)``
    told of its stages), the manoeuvre run on it with the bulkheads' and pickups' histories
    (``progress(t, total, phase)``), and the result (the spec kept with it)."""
    manoeuvre: Manoeuvre = options.resolve(vehicle)
    model = options.model()
    choose_exudyn_module(model.fast_module)
    t0 = time.perf_counter()
    vm = build_vehicle_mbd(vehicle, model.mbd(smallest_step(manoeuvre)), build_progress)
    t_build = time.perf_counter() - t0
    log.info("multibody model of %s (%s) built in %.1f s", vehicle.name, vehicle.variant,
             t_build)
    bulk = bulkhead_nodes(vehicle)
    nodes = tuple(dict.fromkeys(bulk + vm.layout.anchors()))
    record = run_manoeuvre(vm, manoeuvre, nodes=nodes, progress=progress)
    record.dataset.attrs.update(vehicle=vehicle.name, variant=vehicle.variant,
                                bulkhead_nodes=" ".join(bulk))
    modes = vm.reduction.basis.n_modes if vm.reduction is not None else 0
    return ManoeuvreResult(vehicle.name, vehicle.variant, options, record, modes,
                           {"build_s": t_build})
