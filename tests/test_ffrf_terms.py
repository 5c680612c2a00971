"""The chassis's floating-frame inertia terms (mbd/ffrf_terms.py) against exudyn's own
(``computeFFRFterms=True``), and the Newton-matrix renewal rule (manoeuvres/newton_matrix.py)."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pytest

from frames import box_frame

from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.mbd import GRAVITY_SAE, add_flexible_chassis, reduce_chassis
from chassisfe.manoeuvres.newton_matrix import MAX_DOUBLINGS, NewtonMatrixRenewal

BOX_CORNERS = ["S00", "S01", "S20", "S21"]


def _mass_and_residual(exudyn_inertia: bool, stiffness_damping: float):
    """System mass matrix and ODE2 right-hand side of a box chassis, Craig-Bampton basis on
    its corners, at a state with a finite rotation, an angular velocity and elastic
    coordinates and velocities of a realistic size."""
    exu = pytest.importorskip("exudyn")
    red = reduce_chassis(frame_model(box_frame(), MeshOptions(order=1, elements_per_member=4)),
                         [[n] for n in BOX_CORNERS], n_modes=12)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    chassis = add_flexible_chassis(mbs, red, gravity=GRAVITY_SAE,
                                   stiffness_damping=stiffness_damping,
                                   exudyn_inertia=exudyn_inertia)
    mbs.Assemble()
    rng = np.random.default_rng(7)
    n = mbs.systemData.ODE2Size()
    q, q_t = rng.normal(size=n), rng.normal(size=n)
    q[:3] *= 0.1
    p = np.array([np.cos(0.35), 0.6, -0.3, 0.74])            # a 40 deg rotation ...
    p[1:] *= np.sin(0.35) / np.linalg.norm(p[1:])
    q[3:7] = p - [1.0, 0.0, 0.0, 0.0]                        # ... about a skew axis
    q_t[3:7] -= p * (p @ q_t[3:7])                           # |p| stays 1: p . p_t = 0
    q[7:] *= 1e-3
    q_t[7:] *= 0.1
    solver = exu.MainSolverImplicitSecondOrder()
    solver.InitializeSolver(mbs, exu.SimulationSettings())
    mbs.systemData.SetODE2Coordinates(list(q))
    mbs.systemData.SetODE2Coordinates_t(list(q_t))
    solver.ComputeMassMatrix(mbs)
    solver.ComputeODE2RHS(mbs)
    out = np.array(solver.GetSystemMassMatrix()), np.array(solver.GetSystemResidual())[:n]
    assert (chassis.inertia is None) == exudyn_inertia
    return out


@pytest.mark.slow
@pytest.mark.parametrize("damping", [0.0, 2e-3])
def test_inertia_terms_equal_exudyns_own(damping):
    M_exu, f_exu = _mass_and_residual(True, damping)
    M, f = _mass_and_residual(False, damping)
    # the frame-elastic coupling is present (the translational one, Phi_t^T M Psi, vanishes:
    # the Craig-Bampton columns are mass-orthogonal to the rigid-body motion)
    assert np.abs(f_exu).max() > 1.0 and np.abs(M_exu[3:7, 7:]).max() > 1e-3
    assert np.abs(M - M_exu).max() < 1e-12 * np.abs(M_exu).max()            # measured 1e-16
    assert np.abs(f - f_exu).max() < 1e-12 * np.abs(f_exu).max()            # measured 1e-17


class _FakeSolver:
    """What NewtonMatrixRenewal reads and writes of exudyn's solver, driven by a script of
    Newton iterations per step; a requested matrix is 'computed' at the next step."""

    def __init__(self):
        self.it = SimpleNamespace(newtonJacobiCount=1, newtonStepsCount=0)
        self.conv = SimpleNamespace(jacobianUpdateRequested=False)

    def run(self, rule, iterations_per_step):
        renewed_at = []
        for k, n in enumerate(iterations_per_step):
            rule()                                              # before the step
            if self.conv.jacobianUpdateRequested:
                self.it.newtonJacobiCount += 1
                self.conv.jacobianUpdateRequested = False
                renewed_at.append(k)
            self.it.newtonStepsCount += n
        return renewed_at


def test_renewal_never_renews_a_matrix_that_converges_at_once():
    s = _FakeSolver()
    assert s.run(NewtonMatrixRenewal(s, 25), [1] * 500) == []


def test_renewal_pays_the_rent_then_buys():
    s = _FakeSolver()
    # an aged matrix: 3 iterations a step, i.e. 2 of rent; after a renewal 1 a step
    script = [3] * 13 + [1] * 200
    renewed = s.run(NewtonMatrixRenewal(s, 25), script)
    assert renewed == [13]      # rent 26 > 25 after 13 steps: the 14th (index 13) renews


def test_renewal_price_doubles_where_renewing_does_not_pay():
    s = _FakeSolver()
    rule = NewtonMatrixRenewal(s, 10)
    renewed = s.run(rule, [2] * 2000)     # a fresh matrix converges no faster
    gaps = np.diff(renewed)
    assert rule.price == 10 * 2 ** MAX_DOUBLINGS
    # rent from the step after the renewing one: price + 1 steps, + 1 for the renewing step
    assert list(gaps[:4]) == [22, 42, 82, 162] and set(gaps[4:]) == {162}


def test_renewal_pays_when_it_brings_the_iterations_down_to_two():
    """A fresh matrix takes two iterations a step and an aged one creeps up (spinning wheels,
    the connector-tyre turn): renewals bring the iterations down, so they pay and the price
    stays; judged against one iteration (the rule before) they looked unpaid and the price
    doubled to its cap: renewals ever rarer."""
    s = _FakeSolver()
    rule = NewtonMatrixRenewal(s, 25)
    renewed, since = [], 0
    for k in range(600):
        rule()
        if s.conv.jacobianUpdateRequested:
            s.it.newtonJacobiCount += 1
            s.conv.jacobianUpdateRequested = False
            renewed.append(k)
            since = 0
        s.it.newtonStepsCount += 2 + since // 3          # +1 every 3 steps on the matrix
        since += 1
    assert rule.price == 25 and len(renewed) > 40
    # rent from the step after the renewing one (k = 1, 2, ...): sum (1 + k // 3) passes 25
    # after 11 of them, + 1 for the renewing step
    assert set(np.diff(renewed).tolist()) == {12}


def test_renewal_starts_afresh_when_a_phase_restarts_the_counts():
    """exudyn resets its iteration and matrix counts with each phase's SolveSteps (which
    begins with a new matrix): the rent must not carry over, nor go negative."""
    s = _FakeSolver()
    rule = NewtonMatrixRenewal(s, 25)
    assert s.run(rule, [3] * 10) == []          # rent 18 of 25
    s.it.newtonJacobiCount, s.it.newtonStepsCount = 1, 0    # the next phase: counts reset
    assert s.run(rule, [3] * 12) == []          # rent from the new phase's steps only: 20
    assert s.run(rule, [3] * 3) == [1]          # 26 > 25 after 13 steps of the new phase


def test_renewal_refuses_a_price_that_is_not_positive():
    with pytest.raises(ValueError, match="> 0 iterations"):
        NewtonMatrixRenewal(_FakeSolver(), 0)


def test_inertia_terms_after_one_modal_coordinate_moved_equal_a_fresh_evaluation():
    """FFRFInertia updates its quadratic-invariant product by one row when a single modal
    coordinate differs from its last full state (exudyn's differenced Newton matrix): mass
    matrix and forces equal those of a fresh evaluation at the perturbed state."""
    from chassisfe.mbd.ffrf_terms import FFRFInertia

    rng = np.random.default_rng(5)
    n = 9
    sym = rng.normal(size=(3 * n, 3 * n))
    cms = SimpleNamespace(
        nModes=n, totalMass=40.0, chiUtilde=rng.normal(size=(3, 3)),
        inertiaLocal=np.diag([3.0, 5.0, 6.0]), mPhitTPsi=rng.normal(size=(3, n)),
        mPhitTPsiTilde=rng.normal(size=(3, 3 * n)), mXRefTildePsi=rng.normal(size=(3, n)),
        mXRefTildePsiTilde=rng.normal(size=(3, 3 * n)), mPsiTildePsi=rng.normal(size=(3 * n, n)),
        mPsiTildePsiTilde=sym + sym.T, stiffnessMatrixReduced=np.diag(rng.uniform(1, 2, n)),
        massMatrixReduced=np.eye(n))
    q, q_t = rng.normal(size=7 + n), rng.normal(size=7 + n)
    q[3:7] = 0.1 * rng.normal(size=4)
    running = FFRFInertia(cms)
    running.mass_matrix(None, 0.0, 0, q, q_t)            # the full state
    for j in (7, 7 + n // 2, 6 + n):
        dq = q.copy()
        dq[j] += 1e-7 * (1 + abs(q[j]))
        fresh = FFRFInertia(cms)
        for f in ("mass_matrix", "force"):
            a = np.array(getattr(running, f)(None, 0.0, 0, dq, q_t))
            b = np.array(getattr(fresh, f)(None, 0.0, 0, dq, q_t))
            np.testing.assert_allclose(a, b, rtol=0, atol=1e-13 * np.abs(b).max())
        assert running._last[0] is not None and np.array_equal(running._last[0], q[7:])
    moved = q.copy()
    moved[7:9] += 0.01                                    # two coordinates: a new full state
    running.force(None, 0.0, 0, moved, q_t)
    assert np.array_equal(running._last[0], moved[7:])
