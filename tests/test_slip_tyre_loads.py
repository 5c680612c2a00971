"""The slip tyre's loads on the multibody wheels (chassisfe.manoeuvres.tyres.force): the contact's
closed forms (vertical load k pen + c pen', the force at the contact point), one evaluation
of all four wheels equal to four of one, and the loads evaluated once per system state."""

from dataclasses import replace

import numpy as np
import pytest

from chassisfe.manoeuvres.tyres.force import SlipTyres, WheelSet, contact_forces
from chassisfe.manoeuvres.tyres.wheels import Wheel
from chassisfe.model.tyre import PACEJKA_205_60R15, magic_formula

pytest.importorskip("exudyn")

T = PACEJKA_205_60R15
R0, K, C = 0.3, 2.0e5, 500.0


def wheel(corner="LF", node=0, ground_z=0.0):
    return Wheel(corner, 0, node, R0, np.array([0, 1.0, 0]), np.zeros(3), 10.0, 0.5, 0, 0, 0,
                 0, 0, ground_z, K, C)


def upright(yaw=0.0, camber=0.0):
    """Wheel axes (columns: heading, its normal, the spin axis) of a wheel yawed and
    cambered about its heading."""
    c, s = np.cos(yaw), np.sin(yaw)
    Rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1.0]])
    cg, sg = np.cos(camber), np.sin(camber)
    Rx = np.array([[1, 0, 0], [0, cg, -sg], [0, sg, cg]])
    return Rz @ Rx @ np.array([[1, 0, 0], [0, 0, 1.0], [0, -1.0, 0]])


def test_vertical_load_is_rate_times_penetration_at_the_contact_point():
    pen, rate = 0.012, -0.05                          # 12 mm into the ground, rising
    v = np.array([10.0, 0.0, rate])
    om = np.array([0.0, -10.0 / R0, 0.0])             # free rolling: kappa = 0
    cs = contact_forces(T, wheel(), [0, 0, -(R0 - pen)], v, upright(), om)
    assert cs.fz[0] == pytest.approx(K * pen + C * rate, rel=1e-12)
    np.testing.assert_allclose(cs.point[0], [0, 0, pen], atol=1e-15)
    assert cs.kappa[0] == pytest.approx(0.0, abs=1e-12)
    # M = (p - c) x F + M_z z about the centre: a force at the contact point, r below it
    F = cs.force[0]
    mz = magic_formula(T, cs.fz, cs.kappa, cs.alpha).mz[0]
    np.testing.assert_allclose(cs.moment[0], np.cross([0, 0, R0], F) + [0, 0, mz],
                               rtol=1e-12, atol=1e-9)


def test_no_force_off_the_ground():
    cs = contact_forces(T, wheel(), [0, 0, -R0 - 0.001], [10.0, 0, 0], upright(),
                        [0, -10.0 / R0, 0])
    assert cs.fz[0] == 0 and not np.any(cs.force) and not np.any(cs.moment)


def test_four_wheels_at_once_equal_four_of_one():
    rng = np.random.default_rng(3)
    wheels = [wheel(c, j, ground_z=0.01 * j) for j, c in enumerate(("LF", "RF", "LR", "RR"))]
    wheels[1] = replace(wheels[1], radius=0.25, ground_z=0.01, stiffness=1.5e5, damping=300.0)
    c = np.array([[0, 0, -w.radius + w.ground_z + 0.01] for w in wheels]) + \
        0.001 * rng.standard_normal((4, 3))
    v = np.array([10.0, 0.3, 0.02]) + 0.1 * rng.standard_normal((4, 3))
    R = np.array([upright(0.05 * j, 0.02 * (j - 1.5)) for j in range(4)])
    om = np.array([0.0, -10.0 / 0.29, 0.0]) + rng.standard_normal((4, 3))
    together = contact_forces(T, WheelSet.of(wheels), c, v, R, om)
    for j, w in enumerate(wheels):
        one = contact_forces(T, w, c[j], v[j], R[j], om[j])
        for k in ("force", "moment", "fz", "fx", "fy", "kappa", "alpha", "point"):
            np.testing.assert_allclose(getattr(together, k)[j], getattr(one, k)[0],
                                       rtol=1e-13, atol=1e-10)
    assert np.all(together.fz > 0)


class FakeSystem:
    """The little of exudyn's MainSystem the loads read: the coordinates and each node's
    position, velocity, rotation and angular velocity."""

    def __init__(self, states):
        self.states = states
        self.q = np.zeros(5)
        self.systemData = self

    def GetODE2Coordinates(self):
        return self.q

    def GetODE2Coordinates_t(self):
        return -self.q

    def GetNodeOutput(self, node, var):
        import exudyn as exu

        out = exu.OutputVariableType
        k = {out.Position: 0, out.Velocity: 1, out.RotationMatrix: 2,
             out.AngularVelocity: 3}[var]
        return self.states[node][k]


def test_loads_evaluate_all_wheels_once_per_state():
    wheels = {c: wheel(c, j) for j, c in enumerate(("LF", "RF"))}
    states = [([0, 0, -R0 + 0.01], [10.0, 0.1 * j, 0], upright().ravel(), [0, -30.0, 0])
              for j in range(2)]
    mbs = FakeSystem(states)
    tyres = SlipTyres(T, wheels)
    assert not np.any(tyres.forces(mbs, 0)[0])                       # off until active
    tyres.active = True
    f = [tyres.forces(mbs, j) for j in (0, 1, 0, 1)]
    assert tyres.evaluations == 1
    one = contact_forces(T, wheels["RF"], *[np.asarray(a, float) for a in states[1]])
    np.testing.assert_allclose(f[1][0], one.force[0], rtol=1e-13)
    mbs.q = mbs.q + 1.0                                              # a new state
    tyres.forces(mbs, 1)
    assert tyres.evaluations == 2
    mbs.q = mbs.q - 1.0                      # back (a Jacobian's next load): still known
    np.testing.assert_array_equal(tyres.forces(mbs, 1)[0], f[1][0])
    assert tyres.evaluations == 2


def test_one_wheel_on_floats_equals_the_arrays():
    """The loads' evaluation (``wheel_contact``: one wheel's floats, ``magic_formula_wheel``)
    against ``contact_forces`` (numpy, the histories' evaluation) over random states: in and
    out of contact, driving, braking, sliding, cambered and yawed."""
    from chassisfe.manoeuvres.tyres.force import wheel_contact

    rng = np.random.default_rng(7)
    lifted = 0
    for i in range(300):
        w = replace(wheel(), radius=0.25 + 0.05 * rng.random(), ground_z=0.02 * rng.random(),
                    stiffness=1e5 + 1e5 * rng.random(), damping=800.0 * rng.random())
        c = np.array([0.0, 0.0, w.ground_z - w.radius + 0.02 * rng.standard_normal()])
        v = np.array([12.0 * rng.random(), rng.standard_normal(), 0.3 * rng.standard_normal()])
        R = upright(rng.uniform(-1, 1), 0.1 * rng.standard_normal())
        om = np.array([0.0, -v[0] / w.radius * (1 + 0.3 * rng.standard_normal()), 0.0]) + \
            rng.standard_normal(3)
        ref = contact_forces(T, w, c, v, R, om, v_low=1.0)
        F, M = wheel_contact(T, w.radius, w.ground_z, w.stiffness, w.damping, c.tolist(),
                             v.tolist(), R.ravel().tolist(), om.tolist(), 1.0)
        scale = max(1.0, float(np.abs(ref.force).max()))
        np.testing.assert_allclose(F, ref.force[0], rtol=0, atol=1e-12 * scale)
        np.testing.assert_allclose(M, ref.moment[0], rtol=0, atol=1e-12 * scale)
        lifted += ref.fz[0] == 0
    assert 30 < lifted < 270                  # both branches, in and out of contact
