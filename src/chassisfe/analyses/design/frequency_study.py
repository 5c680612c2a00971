"""The most torsion frequency a design can reach at a given mass (docs/optimisation.md,
"Does a tailored layup raise the torsion frequency?").

``MaxFrequencyProblem`` turns the sizing problem round: maximise the first free-free torsion
frequency f subject to the mass m <= m_cap, the strength (KS) constraint, the rule sizes and
the layup rules of ``ChassisProblem``; the twist, bay and frequency targets are dropped. With
``tubes_fixed`` the tubes keep their hand-made gauges (lower = upper bound), so only the
panels' ply counts per family and cores move: what tailoring the composite alone gives.
``frequency_front`` sweeps m_cap (the epsilon-constraint method: each point of the
continuous mass-frequency front is one SLSQP run) and repairs each point to whole plies and
catalogue cores by rounding up (``discrete.round_up``; with ``tubes_fixed`` the hand-made
tubes), which is evaluated exactly but may exceed the mass cap slightly.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .discrete import DiscreteDesigns, round_up
from .optimise import ChassisProblem, TargetValues, minimise
from .sizing import Evaluation, SizingModel


class MaxFrequencyProblem(ChassisProblem):
    """Maximise the torsion frequency at mass <= ``mass_cap`` (module docstring)."""

    def __init__(self, model: SizingModel, safety_factor: float, mass_cap: float,
                 f0: float, tubes_fixed: bool = False):
        super().__init__(model, TargetValues(None, None, None, safety_factor))
        self.mass_cap, self.f0 = mass_cap, f0
        if tubes_fixed:
            nt = model.n_tube_x
            self.x0[:nt] = self.lower[:nt] = self.upper[:nt] = model.x0[:nt]

    def responses(self, x):
        ev = self.model.evaluate(x)
        self.last = ev
        g, dg = self.constraints(ev)
        g = np.concatenate([[1 - ev.mass / self.mass_cap], g])
        dg = np.vstack([-ev.dmass / self.mass_cap, dg])
        return -ev.frequency / self.f0, -ev.dfrequency / self.f0, g, dg


@dataclass
class FrontPoint:
    mass_cap: float
    tubes_fixed: bool
    continuous: Evaluation
    discrete: Evaluation
    iterations: int
    success: bool
    seconds: float


def frequency_front(model: SizingModel, initial: Evaluation, safety_factor: float,
                    mass_factors=(1.0, 1.1, 1.2), tubes_fixed: bool = False,
                    maxiter: int = 100) -> list[FrontPoint]:
    """One continuous SLSQP run per mass cap (a factor of the ``initial`` mass), each from
    the hand-made design, and its rounded-up discrete design (module docstring)."""
    out = []
    for factor in mass_factors:
        problem = MaxFrequencyProblem(model, safety_factor, factor * initial.mass,
                                      initial.frequency, tubes_fixed)
        res = minimise(problem, maxiter=maxiter)
        cont = model.evaluate(res.x, gradients=False)
        designs = DiscreteDesigns(problem)
        key = round_up(problem, res.x)
        x, c = designs.x_and_c(key)
        if tubes_fixed:                 # the hand-made tubes, not their rounded-up sizes
            x[:model.n_tube_x] = model.x0[:model.n_tube_x]
        disc = model.evaluate(x, gradients=False, panel_c=c)
        out.append(FrontPoint(factor * initial.mass, tubes_fixed, cont, disc, res.iterations,
                              res.success, res.seconds))
    return out

