"""Least-mass tube gauges: continuous relaxation by SLSQP, then a discrete repair to the
catalogue (docs/optimisation.md).

``minimise`` is the generic driver (any problem with ``x0``, ``lower``, ``upper`` and
``responses(x) -> (f, df, g, dg)`` with constraints g >= 0): scipy's SLSQP on variables scaled
by their start values, every evaluation cached so SLSQP's separate calls for the objective,
the constraints and their gradients cost one analysis. The chassis (``ChassisProblem``) and
the 10-bar truss (``analyses/design/ten_bar.py``) both run through it.

Chassis constraints, each normalised to be >= 0:
twist k / k_t - 1, torsion frequency f / f_t - 1, each bay k_i / k_i,t - 1, strength
1 - SF KS(utilisation) (KS >= the largest utilisation, so the minimum reserve factor is at least
SF once it holds), and the rule sizes' area and second-moment minimums A / A_min - 1,
I / I_min - 1 (their outer diameter and wall minimums are bounds).

Panel groups add, per group, the layup rules on one face's family thicknesses t_f (t the
ply thickness): at least the fraction r of each family, (t_f - r t_face) / t >= 0, and runs
of 0 or 90 plies that other plies can break into runs of at most n_r,
(n_r (t_face - t_f + t) - t_f) / t >= 0; symmetry and balance hold by construction.

Discrete repair: ``analyses/design/discrete.py`` (catalogue tubes, whole plies, catalogue cores).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, replace

import numpy as np
from scipy.optimize import minimize

from ...errors import InputError
from ...model.design import Design
from ...model.layup import parse_layup
from ...model.sections import BeamSection
from ...model.vehicle import Vehicle, resized
from ..modal import free_free as modal, on_suspension as suspension_modal
from . import pareto
from ..strength import study as strength
from ..statics import twist
from .discrete import DiscreteResult, discrete_repair, round_up
from .sizing import Evaluation, SizingModel
from .sizing_tubes import tube_area, tube_inertia

__all__ = ["DiscreteResult", "discrete_repair", "minimise", "round_up", "run"]


@dataclass
class ContinuousResult:
    x: np.ndarray
    success: bool
    message: str
    iterations: int
    evaluations: int
    history: list[dict]
    seconds: float


def minimise(problem, maxiter: int = 200, ftol: float = 1e-6, record=None, progress=None
             ) -> ContinuousResult:
    """SLSQP on ``problem`` (module docstring); ``record(x)`` -> dict adds a history row per
    iteration; ``progress(iteration, maxiter, row)`` is called with each row (iteration 0 the
    start) and, in it, ``worst_constraint`` (the problem's ``constraint_names()``, else
    ``g[k]``) and ``worst_value``, the least normalised constraint (< 0: violated)."""
    names = problem.constraint_names() if hasattr(problem, "constraint_names") else None
    scale = np.abs(np.asarray(problem.x0, float))
    scale[scale == 0] = 1.0
    cache: dict = {}
    count = [0]

    def get(z):
        key = z.tobytes()
        if key not in cache:
            cache.clear()
            count[0] += 1
            f, df, g, dg = problem.responses(z * scale)
            cache[key] = (f, df * scale, np.atleast_1d(g), np.atleast_2d(dg) * scale[None])
        return cache[key]

    history = []

    def callback(z):
        row = {"iteration": len(history), "evaluations": count[0]}   # 0: the start
        f, _, g, _ = get(z)
        row.update({"objective": float(f), "max_violation": float(max(0.0, -g.min()))})
        if record is not None:
            row.update(record(z * scale))
        history.append(row)
        if progress is not None:
            k = int(np.argmin(g))
            name = names[k] if names is not None and k < len(names) else f"g[{k}]"
            progress(row["iteration"], maxiter,
                     {**row, "worst_constraint": name, "worst_value": float(g[k])})

    t0 = time.perf_counter()
    z0 = np.asarray(problem.x0, float) / scale
    callback(z0)
    res = minimize(lambda z: get(z)[0], z0, jac=lambda z: get(z)[1], method="SLSQP",
                   bounds=list(zip(problem.lower / scale, problem.upper / scale)),
                   constraints=[{"type": "ineq", "fun": lambda z: get(z)[2],
                                 "jac": lambda z: get(z)[3]}],
                   options={"maxiter": maxiter, "ftol": ftol}, callback=callback)
    return ContinuousResult(res.x * scale, bool(res.success), str(res.message), int(res.nit),
                            count[0], history, time.perf_counter() - t0)


@dataclass
class TargetValues:
    twist: float | None
    frequency: float | None
    bays: np.ndarray | None
    safety_factor: float


def target_values(design: Design, initial: Evaluation, rigid: Evaluation | None,
                  suspension_hz: float | None = None) -> TargetValues:
    """The constraints' values; ``suspension_hz`` the highest on-suspension rigid-chassis
    mode (``suspension_bound``) for the separation target."""
    t = design.targets
    twist = t.twist_nm_per_deg or (t.twist_fraction * initial.twist if t.twist_fraction
                                   else None)
    freq = t.frequency_hz or (t.frequency_fraction * initial.frequency
                              if t.frequency_fraction else None)
    if t.frequency_above_suspension_hz is not None:
        if suspension_hz is None:
            raise InputError("torsion_separation needs the on-suspension modes (a vehicle "
                             "with a suspension)", file=design.file,
                             field="targets.torsion_separation")
        freq = max(freq or 0.0, suspension_hz + t.frequency_above_suspension_hz)
    bays = None
    if t.bay_fraction_of_rigid:
        if rigid is None:
            raise InputError("bay_twist fraction_of_rigid needs a rigid variant in the "
                             "vehicle", file=design.file, field="targets.bay_twist")
        bays = t.bay_fraction_of_rigid * rigid.bays
    return TargetValues(twist, freq, bays, t.safety_factor)


SUSPENSION_MODES = ("heave", "pitch", "roll")


def suspension_bound(vehicle: Vehicle) -> float:
    """The highest of the first heave, pitch and roll modes of the car on its suspension
    (``analyses/modal/on_suspension.py``), computed once on the starting car: a constant bound,
    as these rigid-chassis modes move little with the chassis's stiffness."""
    study = suspension_modal.run(vehicle)
    found = [study.first[k][1] for k in SUSPENSION_MODES if k in study.first]
    if not found:
        raise InputError("no heave, pitch or roll mode found on the suspension",
                         field="targets.torsion_separation")
    return float(max(found))


class ChassisProblem:
    """The chassis sizing problem on a SizingModel (module docstring)."""

    def __init__(self, model: SizingModel, targets: TargetValues):
        self.model, self.targets = model, targets
        design = model.design
        lo, hi = [], []
        self.rule_rows = []
        for g, grp in enumerate(design.groups):
            sizes = grp.sizes
            rule = design.rules.get(grp.rule) if grp.rule else None
            od_lo, w_lo = min(s.od for s in sizes), min(s.wall for s in sizes)
            if rule is not None:
                od_lo, w_lo = max(od_lo, rule.od), max(w_lo, rule.wall)
                self.rule_rows.append((g, rule))
            lo += [od_lo, w_lo]
            hi += [max(s.od for s in sizes), max(s.wall for s in sizes)]
        for g, grp in enumerate(design.panel_groups):
            tp = model.group_materials[g].ply_thickness
            lo += [grp.min_plies[f] * tp for f in ("0", "45", "90")] + [grp.cores[0]]
            hi += [grp.max_plies[f] * tp for f in ("0", "45", "90")] + [grp.cores[-1]]
        self.lower, self.upper = np.array(lo), np.array(hi)
        self.x0 = np.clip(model.x0, self.lower, self.upper)
        self.mass0 = model.mass(self.x0)
        self.last: Evaluation | None = None

    def constraint_names(self) -> list[str]:
        names = []
        if self.targets.twist is not None:
            names.append("twist")
        if self.targets.frequency is not None:
            names.append("torsion frequency")
        if self.targets.bays is not None:
            names += [f"bay {b}" for b in self.model.bay_names]
        names.append("strength (KS)")
        for g, rule in self.rule_rows:
            name = self.model.design.groups[g].name
            names += [f"{name} area (rule {rule.name})", f"{name} inertia (rule {rule.name})"]
        for grp in self.model.design.panel_groups:
            names += [f"{grp.name} {f} plies >= {grp.min_fraction:.0%}" for f in ("0", "45",
                                                                                "90")]
            names += [f"{grp.name} {f} runs <= {grp.max_run}" for f in ("0", "90")]
        return names

    def constraints(self, ev: Evaluation, gradients: bool = True):
        t = self.targets
        g, dg = [], []
        if t.twist is not None:
            g.append(ev.twist / t.twist - 1)
            dg.append(ev.dtwist / t.twist if gradients else None)
        if t.frequency is not None:
            g.append(ev.frequency / t.frequency - 1)
            dg.append(ev.dfrequency / t.frequency if gradients else None)
        if t.bays is not None:
            g += list(ev.bays / t.bays - 1)
            dg += list(ev.dbays / t.bays[:, None]) if gradients else [None] * len(t.bays)
        g.append(1 - t.safety_factor * ev.ks)
        dg.append(-t.safety_factor * ev.dks if gradients else None)
        x = ev.x
        for grp, rule in self.rule_rows:
            od, w = x[2 * grp], x[2 * grp + 1]
            g += [tube_area(od, w) / rule.area - 1, tube_inertia(od, w) / rule.inertia - 1]
            if gradients:
                rows = np.zeros((2, len(x)))
                rows[0, 2 * grp:2 * grp + 2] = [np.pi * w, np.pi * (od - 2 * w)]
                ri = od - 2 * w
                rows[1, 2 * grp:2 * grp + 2] = [np.pi / 16 * (od ** 3 - ri ** 3),
                                                np.pi / 8 * ri ** 3]
                dg += [rows[0] / rule.area, rows[1] / rule.inertia]
        nt = self.model.n_tube_x
        for k, grp in enumerate(self.model.design.panel_groups):
            tp = self.model.group_materials[k].ply_thickness
            j = nt + 4 * k
            t = x[j:j + 3]
            face = t.sum()
            r, n_r = grp.min_fraction, grp.max_run
            for f in range(3):                  # (t_f - r t_face) / tp >= 0
                g.append((t[f] - r * face) / tp)
                row = np.zeros(len(x))
                row[j:j + 3] = -r / tp
                row[j + f] += 1 / tp
                dg.append(row)
            for f in (0, 2):                    # (n_r (t_face - t_f + tp) - t_f) / tp >= 0
                g.append((n_r * (face - t[f] + tp) - t[f]) / tp)
                row = np.zeros(len(x))
                row[j:j + 3] = n_r / tp
                row[j + f] -= (n_r + 1) / tp
                dg.append(row)
        return np.array(g), (np.array(dg) if gradients else None)

    def responses(self, x):
        ev = self.model.evaluate(x)
        self.last = ev
        g, dg = self.constraints(ev)
        return ev.mass / self.mass0, ev.dmass / self.mass0, g, dg

    def feasible(self, ev: Evaluation, tol: float = 1e-6) -> tuple[bool, float]:
        """Exact feasibility (the minimum reserve factor, not KS) and the total violation."""
        g, _ = self.constraints(ev, gradients=False)
        names = self.constraint_names()
        k = names.index("strength (KS)")
        g[k] = 1 - self.targets.safety_factor * ev.max_utilisation
        violation = float(np.sum(np.maximum(0.0, -g)))
        return violation <= tol, violation

    def record(self, x) -> dict:
        ev = self.last if self.last is not None and np.array_equal(self.last.x, x) else \
            self.model.evaluate(x, gradients=False)
        return {"mass_kg": ev.mass, "twist_nm_per_deg": ev.twist,
                "torsion_frequency_hz": ev.frequency, "min_reserve_factor": ev.min_rf,
                "ks_utilisation": ev.ks}


@dataclass(frozen=True)
class OptimiseOptions:
    """``generations`` 0 skips the Pareto front; ``scheduler`` a Dask address (else an
    embedded LocalCluster of ``workers``); ``check`` reruns the twist, modal and strength
    studies on the hand-made and the optimised car at their own (finer) mesh;
    ``discrete_seconds`` caps the discrete search's time (None: its evaluation count)."""

    maxiter: int = 200
    ftol: float = 1e-6
    pop_size: int = 40
    generations: int = 20
    scheduler: str | None = None
    workers: int = 2
    seed: int = 1
    check: bool = True
    discrete_seconds: float | None = None

    def __post_init__(self):
        for name in ("maxiter", "pop_size", "workers"):
            if int(getattr(self, name)) < 1:
                raise InputError(f"must be >= 1, got {getattr(self, name)!r}", field=name)
        if int(self.generations) < 0:
            raise InputError(f"must be >= 0, got {self.generations!r}", field="generations")


@dataclass
class OptimisationResult:
    vehicle: Vehicle
    design: Design
    model: SizingModel
    problem: ChassisProblem
    targets: TargetValues
    initial: Evaluation
    rigid: Evaluation | None
    continuous: ContinuousResult
    continuous_eval: Evaluation
    discrete: DiscreteResult
    pareto: object | None
    checks: dict
    timings: dict

    @property
    def feasible(self) -> bool:
        """The discrete design meets every target (the exact minimum reserve factor)."""
        return bool(self.discrete.feasible)

    def violations(self, tol: float = 1e-6) -> list[tuple[str, float]]:
        """The discrete design's violated constraints: (name, normalised value < 0), the
        worst first (the exact minimum reserve factor for the strength, as ``feasible``)."""
        ev = self.discrete.evaluation
        g, _ = self.problem.constraints(ev, gradients=False)
        names = self.problem.constraint_names()
        k = names.index("strength (KS)")
        g[k] = 1 - self.targets.safety_factor * ev.max_utilisation
        bad = [(n, float(v)) for n, v in zip(names, g) if v < -tol]
        return sorted(bad, key=lambda item: item[1])

    def optimised_vehicle(self) -> Vehicle:
        return resized_vehicle(self.vehicle, self.design, self.discrete.sizes,
                               layups=self.discrete.layups)


def resize_entries(design: Design, sizes) -> list[tuple[str, str | None, BeamSection]]:
    """(line group, from key or None, BeamSection) of every design group's new size."""
    out = []
    for grp, size in zip(design.groups, sizes):
        section = BeamSection.tube(size.key, size.od, size.wall)
        out += [(line, grp.section, section) for line in grp.lines]
    return out


def panel_layups(vehicle: Vehicle, design: Design, layups) -> dict[str, str]:
    """Panel name -> layup string of every design panel (one per panel group)."""
    return {name: text for grp, text in zip(design.panel_groups, layups or ())
            for name in grp.panels}


def resized_vehicle(vehicle: Vehicle, design: Design, sizes, name: str = "optimised",
                    layups=None) -> Vehicle:
    """The vehicle (its variant applied: geometry, panels, suspension kept) with these
    gauges and (``layups``, one string per panel group) layups, named ``name``."""
    new = panel_layups(vehicle, design, layups)
    panels = []
    for spec in vehicle.panels:
        if spec.name in new:
            old = spec.layup.plies
            ply = next(p for p in old if p.thickness_m == min(q.thickness_m for q in old))
            core = max(old, key=lambda p: p.thickness_m)
            spec = replace(spec, layup=parse_layup(new[spec.name], ply.material_name,
                                                   ply.thickness_m, core.material_name,
                                                   materials=vehicle.frame.materials))
        panels.append(spec)
    return replace(vehicle, frame=resized(vehicle.frame, resize_entries(design, sizes)),
                   variant=name, panels=tuple(panels))


def _checks(vehicle: Vehicle, optimised: Vehicle, cases, design: Design,
            progress=None) -> dict:
    """The standard studies (their default meshes) on both cars: spider twist stiffness,
    first free-free torsion frequency, minimum reserve factor over the cases + twist (the
    optimiser's strength target covers the twist case too, so its stiffness case is counted
    here, ``minimum(stiffness=True)``; ``chassisfe strength`` leaves it out of its minimum)
    and over the strength cases alone; ``progress({"car": label})`` as each car's begin."""
    out = {}
    all_cases = list(cases) + [twist.twist_load_case(vehicle, design.twist_force_n)]
    for label, v in (("initial", vehicle), ("optimised", optimised)):
        if progress is not None:
            progress({"car": label})
        tw = twist.run(v)
        mo = modal.run_free_free(v, 10)
        st = strength.run(v, all_cases, effective_length=design.effective_length)
        low, panel = st.minimum("tube", stiffness=True), st.minimum("panel", stiffness=True)
        strength_only = st.minimum("tube")
        out[label] = {"mass_kg": tw.mass_kg, "twist_nm_per_deg": tw.stiffness_nm_per_deg,
                      "torsion_frequency_hz": mo.first.get("torsion", (0, float("nan")))[1],
                      "min_reserve_factor": low.get("reserve_factor"),
                      "critical_member": low.get("member"), "critical_case": low.get("case"),
                      "min_reserve_factor_strength_cases": strength_only.get("reserve_factor"),
                      "min_panel_reserve_factor": panel.get("reserve_factor"),
                      "critical_panel": panel.get("member"),
                      "critical_panel_mode": panel.get("mode")}
    return out


def run(vehicle: Vehicle, design: Design, cases, options: OptimiseOptions = OptimiseOptions(),
        progress=None, phases=None) -> OptimisationResult:
    """Continuous SLSQP, discrete repair, and (``generations`` > 0) the NSGA-II front;
    ``progress(iteration, maxiter, row)`` told of each SLSQP iteration (:func:`minimise`);
    ``phases(phase, row)`` of the later ones: ``"discrete"`` (``discrete_repair``'s rows),
    ``"pareto_start"`` (the Dask client starting, row ``{"workers"}``), ``"generation"``
    (``pareto.nsga2``'s rows) and ``"checks"`` (row ``{"car"}``, each car's studies)."""
    def told(phase: str):
        return None if phases is None else (lambda row: phases(phase, row))

    timings = {}
    t0 = time.perf_counter()
    model = SizingModel(vehicle, design, cases)
    rigid = None
    if "rigid" in vehicle.variants and design.targets.bay_fraction_of_rigid:
        rigid = SizingModel(vehicle.with_variant("rigid"), replace(design, panel_groups=()),
                            cases).evaluate(model.x0[:model.n_tube_x], gradients=False)
    initial = model.evaluate(model.x0, gradients=False, panel_c=model.panel_c0)
    suspension_hz = None
    if design.targets.frequency_above_suspension_hz is not None:
        suspension_hz = suspension_bound(vehicle)
        timings["suspension_hz"] = suspension_hz
    targets = target_values(design, initial, rigid, suspension_hz)
    problem = ChassisProblem(model, targets)
    timings["setup_s"] = time.perf_counter() - t0
    cont = minimise(problem, options.maxiter, options.ftol, record=problem.record,
                    progress=progress)
    timings["continuous_s"] = cont.seconds
    cont_eval = model.evaluate(cont.x, gradients=False)
    disc = discrete_repair(problem, cont.x, max_seconds=options.discrete_seconds,
                           progress=told("discrete"))
    timings["discrete_s"] = disc.seconds
    front = None
    if options.generations > 0:
        t1 = time.perf_counter()
        seeds = np.array([round_up(problem, model.x0)[0], [
            [s for s in g.sizes].index(z) for g, z in zip(design.groups, disc.sizes)]])
        nt = model.n_tube_x
        panels = (disc.x[nt:], model.panel_c_of_layups(
            [parse_layup(t, m.ply, m.ply_thickness, m.core, materials=model.materials)
             for t, m in zip(disc.layups, model.group_materials)])) if disc.layups else None
        if phases is not None:
            phases("pareto_start", {"workers": options.workers, "scheduler": options.scheduler})
        with pareto.dask_client(options.scheduler, options.workers) as client:
            evaluator = pareto.DaskEvaluator(client, model, panels)
            front = pareto.nsga2(model, evaluator, targets.safety_factor, options.pop_size,
                                 options.generations, options.seed, seeds,
                                 progress=told("generation"))
        timings["pareto_s"] = time.perf_counter() - t1
    checks = {}
    if options.check:
        t1 = time.perf_counter()
        checks = _checks(vehicle, resized_vehicle(vehicle, design, disc.sizes,
                                                  layups=disc.layups), cases, design,
                         told("checks"))
        timings["checks_s"] = time.perf_counter() - t1
    return OptimisationResult(vehicle, design, model, problem, targets, initial, rigid, cont,
                              cont_eval, disc, front, checks, timings)
