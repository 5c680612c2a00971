"""Discrete repair of a continuous design: catalogue tubes, whole plies and catalogue cores
that obey the layup rules (docs/optimisation.md).

A discrete design is, per tube group, the index of its size in the group's admitted
catalogue (lightest first), and per panel group the plies of one face per family and the
index of its core. Its layup is ``model/stacking.face_sequence`` of those counts, so every
design the search visits is symmetric, balanced, has at most ``max_run`` equal plies in a
row; the counts keep at least ``min_fraction`` of the plies in each family (``layup_ok``).
It is evaluated with the layup's exact CLT coefficients (``sizing.panel_c_of_layups``).

1. Round up: each tube group to the lightest admitted size with at least the continuous area
   and second moment; each family's plies up to the next whole ply (the +-45 to the next
   pair) and the core up to the next catalogue thickness, then plies added to the families
   under their fraction.
2. Repair: while the design is infeasible (exact minimum reserve factor, not KS), the move
   (a tube one size up, a face one ply or pair more, the core one size up) that removes the
   most violation per kilogram.
3. Descent: moves that lighten (a tube to any lighter size, a face one ply or pair less, the
   core one size down, a tube swap one lighter and another one heavier) kept when the design
   stays feasible and gets lighter, until no move helps or ``max_evaluations`` / ``max_seconds``
   run out.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from ...model.design import TubeSize
from ...model.layup import parse_layup
from ...model.stacking import PlyCounts, face_sequence, layup_text, possible
from .sizing import Evaluation
from .sizing_tubes import tube_area, tube_inertia, x_of

FAMILY_INDEX = {"0": 0, "45": 1, "90": 2}


@dataclass
class DiscreteResult:
    sizes: list[TubeSize]
    x: np.ndarray
    evaluation: Evaluation
    feasible: bool
    evaluations: int
    moves: list[str] = field(default_factory=list)
    seconds: float = 0.0
    layups: list[str] = field(default_factory=list)     # per panel group, thesis notation
    plies: list[PlyCounts] = field(default_factory=list)
    cores_mm: list[float] = field(default_factory=list)


def layup_ok(counts: PlyCounts, grp) -> bool:
    """The counts' rules (module docstring) and the group's bounds."""
    n = counts.total
    d = counts.as_dict()
    return (counts.n45 % 2 == 0 and possible(counts, grp.max_run)
            and all(grp.min_plies[f] <= d[f] <= grp.max_plies[f] for f in d)
            and all(d[f] >= grp.min_fraction * n - 1e-9 for f in d))


class DiscreteDesigns:
    """Evaluations of discrete designs on a ChassisProblem, cached."""

    def __init__(self, problem, evaluated=None):
        self.problem, self.model = problem, problem.model
        self.groups = self.model.design.groups
        self.pgroups = self.model.design.panel_groups
        self.cache: dict = {}
        self.evaluated = evaluated            # called after each new evaluation

    def layup(self, g: int, counts: PlyCounts, core: int):
        grp = self.pgroups[g]
        mats = self.model.group_materials[g]
        text = layup_text(face_sequence(counts, grp.max_run), grp.cores[core] * 1e3)
        return parse_layup(text, mats.ply, mats.ply_thickness, mats.core,
                           materials=self.model.materials)

    def x_and_c(self, key):
        tubes, layups = key
        x = [x_of([g.sizes[k] for g, k in zip(self.groups, tubes)])]
        lay = []
        for g, (n0, n45, n90, core) in enumerate(layups):
            tp = self.model.group_materials[g].ply_thickness
            x.append([n0 * tp, n45 * tp, n90 * tp, self.pgroups[g].cores[core]])
            lay.append(self.layup(g, PlyCounts(n0, n45, n90), core))
        x = np.concatenate([np.ravel(v) for v in x])
        return x, (self.model.panel_c_of_layups(lay) if lay else None)

    def mass(self, key) -> float:
        x, c = self.x_and_c(key)
        return self.model.mass(x, c)

    def __call__(self, key):
        if key not in self.cache:
            x, c = self.x_and_c(key)
            ev = self.model.evaluate(x, gradients=False, panel_c=c)
            self.cache[key] = (ev, *self.problem.feasible(ev))
            if self.evaluated is not None:
                self.evaluated()
        return self.cache[key]


def round_up(problem, x: np.ndarray) -> tuple:
    """The rounded-up discrete design of the continuous x (module docstring, step 1)."""
    model = problem.model
    tubes = []
    for g, grp in enumerate(model.design.groups):
        a, i = tube_area(x[2 * g], x[2 * g + 1]), tube_inertia(x[2 * g], x[2 * g + 1])
        ok = [k for k, s in enumerate(grp.sizes) if s.area >= a * (1 - 1e-9)
              and s.inertia >= i * (1 - 1e-9)]
        tubes.append(ok[0] if ok else len(grp.sizes) - 1)
    layups = []
    nt = model.n_tube_x
    for g, grp in enumerate(model.design.panel_groups):
        t = x[nt + 4 * g: nt + 4 * g + 4]
        tp = model.group_materials[g].ply_thickness
        n = [math.ceil(t[0] / tp - 1e-6), 2 * math.ceil(t[1] / tp / 2 - 1e-6),
             math.ceil(t[2] / tp - 1e-6)]
        n = [min(max(v, grp.min_plies[f]), grp.max_plies[f]) for v, f in zip(n, ("0", "45",
                                                                                "90"))]
        core = next((k for k, c in enumerate(grp.cores) if c >= t[3] * (1 - 1e-9)),
                    len(grp.cores) - 1)
        for _ in range(100):                    # add plies to families under their share
            counts = PlyCounts(*n)
            if layup_ok(counts, grp):
                break
            d = counts.as_dict()
            low = min(d, key=lambda f: d[f] / max(counts.total, 1))
            n[FAMILY_INDEX[low]] += 2 if low == "45" else 1
        layups.append((*n, core))
    return tuple(tubes), tuple(layups)


def _neighbours(designs: DiscreteDesigns, key, lighter: bool):
    """Moves from ``key``: (label, new key). ``lighter`` the descent's, else the repair's."""
    tubes, layups = key
    out = []
    for g, grp in enumerate(designs.groups):
        steps = range(tubes[g] - 1, -1, -1) if lighter else [tubes[g] + 1]
        for k in steps:
            if 0 <= k < len(grp.sizes):
                t = list(tubes)
                t[g] = k
                out.append((f"{grp.name} {grp.sizes[k].label}", (tuple(t), layups)))
    step = -1 if lighter else 1
    for g, grp in enumerate(designs.pgroups):
        n0, n45, n90, core = layups[g]
        trials = [((n0 + step, n45, n90, core), "0"), ((n0, n45 + 2 * step, n90, core), "45"),
                  ((n0, n45, n90 + step, core), "90"), ((n0, n45, n90, core + step), "core")]
        for new, what in trials:
            if not 0 <= new[3] < len(grp.cores) or not layup_ok(PlyCounts(*new[:3]), grp):
                continue
            lay = list(layups)
            lay[g] = new
            label = (f"{grp.name} core {grp.cores[new[3]] * 1e3:g} mm" if what == "core"
                     else f"{grp.name} {what}: {new[FAMILY_INDEX[what]]} plies per face")
            out.append((label, (tubes, tuple(lay))))
    if lighter:                                  # swaps: one tube lighter, another heavier
        for g in range(len(tubes)):
            for h in range(len(tubes)):
                if h != g and tubes[g] > 0 and tubes[h] + 1 < len(designs.groups[h].sizes):
                    t = list(tubes)
                    t[g] -= 1
                    t[h] += 1
                    out.append((f"swap {designs.groups[g].name}/{designs.groups[h].name}",
                                (tuple(t), layups)))
    return out


def discrete_repair(problem, x_cont: np.ndarray, max_evaluations: int = 2000,
                    max_seconds: float | None = None, progress=None,
                    every_s: float = 2.0) -> DiscreteResult:
    """Round up, repair, descend (module docstring). ``progress(row)`` is told of each move
    kept and, between moves, every ``every_s`` seconds of evaluations: ``row`` has the
    ``evaluations`` so far and ``max_evaluations``, ``elapsed_s`` and ``max_seconds``, the
    current design's ``mass_kg``, ``feasible`` and ``violation``, and the last ``move``."""
    t0 = time.perf_counter()
    state: dict = {"told": t0}

    def tell(move: str | None = None) -> None:
        now = time.perf_counter()
        if progress is None or "ev" not in state or (move is None
                                                     and now - state["told"] < every_s):
            return
        state["told"] = now
        progress({"evaluations": len(designs.cache), "max_evaluations": max_evaluations,
                  "elapsed_s": now - t0, "max_seconds": max_seconds,
                  "mass_kg": state["ev"].mass, "feasible": state["ok"],
                  "violation": state["viol"], "move": move or state.get("move")})

    designs = DiscreteDesigns(problem, evaluated=tell)

    def out_of_budget():
        return len(designs.cache) >= max_evaluations or (
            max_seconds is not None and time.perf_counter() - t0 > max_seconds)

    def kept(move: str, ev, ok, viol) -> None:
        moves.append(move)
        state.update(ev=ev, ok=ok, viol=viol, move=move)
        tell(move)

    key = round_up(problem, x_cont)
    ev, ok, viol = designs(key)
    moves: list[str] = []
    kept(f"rounded up: {ev.mass:.3f} kg, violation {viol:.3g}", ev, ok, viol)
    while not ok and not out_of_budget():
        best = None
        for label, trial in _neighbours(designs, key, lighter=False):
            e2, _, v2 = designs(trial)
            gain = (viol - v2) / max(e2.mass - ev.mass, 1e-9)
            if v2 < viol and (best is None or gain > best[0]):
                best = (gain, trial, label)
            if out_of_budget():
                break
        if best is None:
            break
        key = best[1]
        ev, ok, viol = designs(key)
        kept(f"up {best[2]}: violation {viol:.3g}", ev, ok, viol)
    improved = ok
    while improved and not out_of_budget():
        improved = False
        for label, trial in _neighbours(designs, key, lighter=True):
            if designs.mass(trial) >= ev.mass - 1e-9:
                continue
            e2, ok2, v2 = designs(trial)
            if ok2 and e2.mass < ev.mass - 1e-9:
                key, ev = trial, e2
                kept(f"{label}: {e2.mass:.3f} kg", ev, ok2, v2)
                improved = True
                break
            if out_of_budget():
                break
    tubes, layups = key
    sizes = [g.sizes[k] for g, k in zip(designs.groups, tubes)]
    texts = [layup_text(face_sequence(PlyCounts(*lay[:3]), grp.max_run), grp.cores[lay[3]] * 1e3)
             for grp, lay in zip(designs.pgroups, layups)]
    return DiscreteResult(sizes, ev.x, ev, bool(problem.feasible(ev)[0]), len(designs.cache),
                          moves, time.perf_counter() - t0, texts,
                          [PlyCounts(*lay[:3]) for lay in layups],
                          [grp.cores[lay[3]] * 1e3 for grp, lay in zip(designs.pgroups, layups)])
