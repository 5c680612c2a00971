"""When modified Newton renews its matrix.

exudyn's modified Newton keeps the Newton matrix of a phase's first step until a step fails to
contract (``modifiedNewtonContractivity``) or needs more than ``maxModifiedNewtonIterations``.
A matrix that has merely aged still contracts well (0.01-0.02 per iteration), so neither of
exudyn's triggers fires, but every step then takes two or three iterations where a fresh
matrix takes one. Measured on the bump (example car, 129 chassis columns): with the matrix of
the settled car (t = 1 s) the first update left 4e-4 of the step's initial residual and each
further one 0.016 of the last, 2.9 iterations a step over the 9.75 s ramp and hold to the
relative tolerance of 1e-5; with one renewed at 3.5 s the first update met it (1.0 a step).

The rule here is rent-or-buy: a new matrix costs about ``cost`` iterations (the chassis's
FFRF block is differenced over its ~130 coordinates, then factorised); every iteration a step
takes beyond one is the rent of the aged matrix. Once the rent since the last matrix exceeds
the price, the next step renews it: a schedule within about twice the clairvoyant one, and a
matrix that converges in one iteration a step is never renewed. Where a fresh matrix does
not converge faster (across a bump even one renewed every step needed 1.9 iterations a step)
renewing cannot pay: when the ``WINDOW`` steps after a renewal need more than one iteration
each and no fewer than the step before the renewal, the price doubles (up to
``MAX_DOUBLINGS`` times); a renewal that pays resets it.

A renewal pays if it brings the iterations down, not only down to one: on spinning wheels
(the slip tyre's stiff loads and their differenced Jacobian) and in the connector-tyre turn a
fresh matrix takes two iterations a step and an aged one creeps up to five or more (the car
yaws and the tyres' Jacobian turns with it; on the slip tyre the slip stiffness over the
speed changes along the ramp). Judged against one, every renewal there looked unpaid, the
price doubled to its cap and the matrix aged until exudyn's own trigger
(``maxModifiedNewtonIterations``) fired: 4.2 iterations a step over the connector turn, 4.3
over the skidpad's ramp. (Counting the rent beyond the fresh matrix's two instead kept a
matrix at two iterations a step in the slip turn's hold, where a fresh one takes one.)"""

from __future__ import annotations

RENEWAL_COST = 25.0   # iterations: a renewal measured 47 ms on the bump, an iteration 1.8 ms
WINDOW = 2            # steps after a new matrix that tell whether renewing paid
MAX_DOUBLINGS = 4


class NewtonMatrixRenewal:
    """Call before every step (exudyn's pre-step user function) with the running solver;
    requests a new Newton matrix when the iterations beyond one a step, summed since the
    last matrix, exceed the price (``cost`` iterations, doubled after renewals that did not
    pay)."""

    def __init__(self, solver, cost: float):
        if not cost > 0:
            raise ValueError(f"the Newton matrix's cost must be > 0 iterations, got {cost!r}")
        self.solver = solver
        self.cost = float(cost)
        self.price = float(cost)
        self.renewals = 0
        self._jacobians = -1
        self._iterations = 0
        self._requested = False          # a renewal asked for and not yet seen
        self._ours = False               # the current matrix is one this rule asked for
        self._after: list[int] = []      # iterations of the first steps on the matrix
        self._rent = 0
        self._before = 0                 # iterations of the step before the last request

    def __call__(self) -> None:
        it = self.solver.it
        jacobians, iterations = int(it.newtonJacobiCount), int(it.newtonStepsCount)
        last_step = iterations - self._iterations        # the step just finished
        self._iterations = iterations
        # a new matrix (ours or exudyn's); exudyn restarts both counts with every phase's
        # SolveSteps, which always begins with a new matrix
        if jacobians != self._jacobians or last_step < 0:
            self._jacobians, self._after, self._rent = jacobians, [], 0
            self._ours, self._requested = self._requested, False
            return
        self._rent += last_step - 1
        if len(self._after) < WINDOW:
            self._after.append(last_step)
            if len(self._after) == WINDOW and self._ours:
                fresh = min(self._after)
                paid = fresh <= 1 or fresh < self._before
                self.price = self.cost if paid else min(
                    2 * self.price, self.cost * 2 ** MAX_DOUBLINGS)
        if self._rent > self.price and not self._requested:
            self.solver.conv.jacobianUpdateRequested = True
            self._requested = True
            self._before = last_step
            self.renewals += 1
