"""Magic Formula tyre: the formula's defining properties, the published coefficient set, SAE
sign conventions, combined slip, scaling and the kinematic slips (chassisfe.model.tyre)."""

import numpy as np
import pytest
from scipy.optimize import brentq

from chassisfe.errors import InputError
from chassisfe.model.tyre import (PACEJKA_205_60R15, MagicFormulaTyre, contact_axes,
                                  heading_axes, magic_curve, magic_formula, rolling_speed,
                                  slip_quantities)

T = PACEJKA_205_60R15
FZ0 = 4000.0
DEG = np.pi / 180
# shifts, offsets and asymmetry terms removed: the formula's own symmetric shape
SHIFTS = ("PHX1", "PHX2", "PVX1", "PVX2", "PHY1", "PHY2", "PVY1", "PVY2", "PEY3", "PEX4",
          "RHX1", "RHY1", "RBY3", "RVY1", "RVY2", "RVY3")
CLEAN = MagicFormulaTyre("no shifts", T.fz0, T.r0,
                         {k: v for k, v in T.coefficients.items() if k not in SHIFTS})


# the curve itself (Pacejka Eq. 4.49) -------------------------------------------------------
def test_magic_curve_peak_slope_symmetry_and_asymptote():
    B, C, D, E = 10.0, 1.4, 3000.0, -0.5
    x = np.linspace(-1, 1, 2001)
    y = magic_curve(x, B, C, D, E)
    np.testing.assert_allclose(magic_curve(-x, B, C, D, E), -y)            # odd
    h = 1e-7
    assert (magic_curve(h, B, C, D, E) - magic_curve(-h, B, C, D, E)) / (2 * h) == \
        pytest.approx(B * C * D, rel=1e-6)                                  # slope BCD
    # peak D where B x - E (B x - atan B x) = tan(pi / (2 C))
    xm = brentq(lambda s: B * s - E * (B * s - np.arctan(B * s)) - np.tan(np.pi / (2 * C)),
                1e-6, 10)
    assert magic_curve(xm, B, C, D, E) == pytest.approx(D, rel=1e-12)
    assert np.abs(y).max() <= D * (1 + 1e-12)
    assert magic_curve(1e6, B, C, D, E) == pytest.approx(D * np.sin(C * np.pi / 2), rel=1e-4)


# the published set at its nominal load (Pacejka Table A3.1) --------------------------------
def test_published_values_at_nominal_load():
    f = magic_formula(T, FZ0, 0.0, 0.0)
    assert f.mu_x == pytest.approx(1.210)                                   # p_Dx1
    assert f.mu_y == pytest.approx(0.990)                                   # -p_Dy1
    assert f.longitudinal_stiffness == pytest.approx(21.51 * FZ0)          # p_Kx1 Fz0
    # -p_Ky1 Fz0 sin(2 atan(1 / p_Ky2))
    assert f.cornering_stiffness == pytest.approx(
        14.95 * FZ0 * np.sin(2 * np.arctan(1 / 2.130)))
    assert 44e3 < f.cornering_stiffness < 48e3                              # ~ 800 N/deg


@pytest.mark.parametrize("fz", [700.0, 1500.0, 4000.0, 7000.0])
def test_peak_is_D_and_slope_is_BCD(fz):
    alpha = np.linspace(-30, 30, 60001) * DEG
    kappa = np.linspace(-1, 1, 40001)
    fy = magic_formula(CLEAN, fz, 0.0, alpha)
    fx = magic_formula(CLEAN, fz, kappa, 0.0)
    assert np.abs(fy.fy).max() == pytest.approx(fy.mu_y[0] * fz, rel=1e-6)
    assert np.abs(fx.fx).max() == pytest.approx(fx.mu_x[0] * fz, rel=1e-6)
    h = 1e-6
    slope_y = (magic_formula(CLEAN, fz, 0, h).fy - magic_formula(CLEAN, fz, 0, -h).fy) / (2 * h)
    slope_x = (magic_formula(CLEAN, fz, h, 0).fx - magic_formula(CLEAN, fz, -h, 0).fx) / (2 * h)
    assert -slope_y == pytest.approx(fy.cornering_stiffness[0], rel=1e-5)
    assert slope_x == pytest.approx(fx.longitudinal_stiffness[0], rel=1e-5)


def test_odd_symmetry_without_shifts():
    k, a = np.meshgrid(np.linspace(-0.6, 0.6, 25), np.linspace(-20, 20, 25) * DEG)
    f, g = magic_formula(CLEAN, 1200.0, k, a), magic_formula(CLEAN, 1200.0, -k, -a)
    np.testing.assert_allclose(g.fx, -f.fx, atol=1e-9)
    np.testing.assert_allclose(g.fy, -f.fy, atol=1e-9)
    h = magic_formula(CLEAN, 1200.0, k, -a)                     # Fy odd in alpha alone
    np.testing.assert_allclose(h.fy, -f.fy, atol=1e-9)
    np.testing.assert_allclose(h.fx, f.fx, atol=1e-9)           # Fx even in alpha


def test_saturation():
    fz = 1000.0
    f = magic_formula(CLEAN, fz, 0.0, np.array([89.99 * DEG]))
    cy = CLEAN.c("PCY1")
    assert -f.fy[0] == pytest.approx(f.mu_y[0] * fz * np.sin(cy * np.pi / 2), rel=2e-3)
    g = magic_formula(CLEAN, fz, np.array([1e4]), 0.0)
    assert g.fx[0] == pytest.approx(g.mu_x[0] * fz * np.sin(CLEAN.c("PCX1") * np.pi / 2),
                                    rel=2e-3)


def test_load_sensitivity():
    fz = np.linspace(200.0, 12000.0, 400)
    f = magic_formula(T, fz, 0.0, 0.0)
    assert np.all(np.diff(f.mu_y) < 0) and np.all(np.diff(f.mu_x) < 0)     # friction falls
    peak = f.mu_y * fz
    assert np.all(np.diff(peak) > 0)                                        # grip still rises
    # cornering stiffness: p_Ky1 Fz0 sin(2 atan(Fz / (p_Ky2 Fz0))), largest at p_Ky2 Fz0
    assert fz[np.argmax(f.cornering_stiffness)] == pytest.approx(2.130 * FZ0, rel=0.01)


def test_sae_sign_conventions():
    f = magic_formula(T, 1000.0, np.array([0.05, -0.05, 0, 0]), np.array([0, 0, 3, -3]) * DEG)
    assert f.fx[0] > 0 > f.fx[1]                 # driving forward, braking back
    assert f.fy[2] < 0 < f.fy[3]                 # moving right of the heading: force to the left
    assert f.mz[2] > 0 > f.mz[3]                 # aligning: the moment has the sign of alpha
    thrust = magic_formula(T, 1000.0, 0.0, 0.0, 2 * DEG).fy - magic_formula(T, 1000, 0, 0).fy
    assert thrust > 0                            # top leaning right: camber thrust to the right


def test_combined_slip_inside_the_friction_ellipse():
    k, a = np.meshgrid(np.linspace(-1, 1, 161), np.linspace(-30, 30, 161) * DEG)
    for fz in (500.0, 1000.0, 4000.0):
        for tyre, bound in ((CLEAN, 1.03), (T, 1.07)):   # T: the offsets S_Vy, S_Vy,kappa add
            f = magic_formula(tyre, fz, k, a)
            ratio = np.hypot(f.fx / (f.mu_x * fz), f.fy / (f.mu_y * fz))
            assert ratio.max() < bound
        f = magic_formula(CLEAN, fz, k, a)
        assert np.all(np.abs(f.fy) <= np.abs(f.fy0) + 1e-9)      # G_y,kappa <= 1
        assert np.all(np.abs(f.fx) <= np.abs(f.fx0) + 1e-9)      # G_x,alpha <= 1
    # braking near the peak slip ratio takes a third of the side force away
    f = magic_formula(CLEAN, 1000.0, np.array([0.0, -0.15]), 4 * DEG)
    assert abs(f.fy[1]) < 0.7 * abs(f.fy[0])


def test_scaling_factors():
    base = magic_formula(T, 1000.0, 0.0, 0.0)
    grip = magic_formula(T.scaled(LMUY=1.5, LMUX=1.3), 1000.0, 0.0, 0.0)
    assert grip.mu_y == pytest.approx(1.5 * base.mu_y)
    assert grip.mu_x == pytest.approx(1.3 * base.mu_x)
    assert grip.cornering_stiffness == pytest.approx(base.cornering_stiffness)
    stiff = magic_formula(T.scaled(LKY=2.0, LKX=0.5), 1000.0, 0.0, 0.0)
    assert stiff.cornering_stiffness == pytest.approx(2 * base.cornering_stiffness)
    assert stiff.longitudinal_stiffness == pytest.approx(0.5 * base.longitudinal_stiffness)
    assert stiff.mu_y == pytest.approx(base.mu_y)
    # LFZO: a similar tyre of a quarter the nominal load, at a quarter the load
    k, a = np.meshgrid(np.linspace(-0.5, 0.5, 11), np.linspace(-15, 15, 11) * DEG)
    small = magic_formula(T.scaled(LFZO=0.25), 1000.0, k, a, 0.02)
    big = magic_formula(T, 4000.0, k, a, 0.02)
    for name in ("fx", "fy", "mz"):
        np.testing.assert_allclose(4 * getattr(small, name), getattr(big, name), rtol=1e-9,
                                   atol=1e-9)


def test_vectorised_over_wheels_and_no_force_without_load():
    fz = np.array([900.0, 1100.0, 0.0, -50.0])
    kappa, alpha, gamma = np.array([0.02, -0.03, 0.1, 0.1]), np.array([2, -4, 3, 3]) * DEG, 0.01
    f = magic_formula(T, fz, kappa, alpha, gamma)
    for i in range(2):
        one = magic_formula(T, fz[i], kappa[i], alpha[i], gamma)
        assert (f.fx[i], f.fy[i], f.mz[i]) == pytest.approx((one.fx, one.fy, one.mz))
    assert np.all(f.fx[2:] == 0) and np.all(f.fy[2:] == 0) and np.all(f.mz[2:] == 0)


def test_coefficient_errors_name_the_field():
    with pytest.raises(InputError, match="PDY9"):
        MagicFormulaTyre("bad", 1000.0, 0.25, {"PDY9": 1.0})
    with pytest.raises(InputError, match="LMUY"):
        T.scaled(LMUY=0.0)
    with pytest.raises(InputError, match="FNOMIN: missing"):
        MagicFormulaTyre.from_mapping({"UNLOADED_RADIUS": 0.25})
    tir = {"fnomin": 1100, "unloaded_radius": 0.26, "pcy1": 1.5, "pdy1": -2.4, "pky1": -50,
           "pky2": 1.5, "lmuy": 0.6}
    t = MagicFormulaTyre.from_mapping(tir, "fsae fit")
    assert t.fz0 == 1100 and t.c("PDY1") == -2.4 and t.lam("LMUY") == 0.6
    assert magic_formula(t, 1100, 0, 0).mu_y == pytest.approx(2.4 * 0.6)


# kinematic slip ----------------------------------------------------------------------------
def test_slip_from_wheel_motion():
    x, y = heading_axes(np.zeros(4))
    v = np.array([[20.0, 0, 0], [20.0, 0, 0], [20.0, 0, 0],
                  [20 * np.cos(5 * DEG), 20 * np.sin(5 * DEG), 0]])
    re = 0.25
    omega = np.array([80.0, 0.0, 88.0, 80 * np.cos(5 * DEG)])
    s = slip_quantities(v, omega, re, x, y, v_low=0.01)
    assert s.kappa == pytest.approx([0.0, -1.0, 0.1, 0.0], abs=1e-6)       # free, locked, driven
    assert s.alpha == pytest.approx([0, 0, 0, 5 * DEG], abs=1e-6)          # sliding right: +alpha
    # heading yawed right by 5 deg, travelling straight ahead: the wheel moves to its left
    xh, yh = heading_axes(np.array([5 * DEG]))
    s = slip_quantities(np.array([[20.0, 0, 0]]), [80.0], re, xh, yh, v_low=0.01)
    assert s.alpha[0] == pytest.approx(-5 * DEG, abs=1e-6)


def test_low_speed_regularisation_is_finite_and_continuous():
    x, y = heading_axes(np.zeros(5))
    vx = np.array([-0.01, 0.0, 0.01, 1.0, 10.0])
    v = np.stack([vx, np.full(5, 0.05), np.zeros(5)], axis=1)
    s = slip_quantities(v, np.zeros(5), 0.25, x, y, v_low=0.5)
    assert np.all(np.isfinite(s.kappa)) and np.all(np.isfinite(s.alpha))
    assert s.kappa[1] == 0.0 and s.alpha[1] == pytest.approx(np.arctan(0.05 / 0.5))
    assert abs(s.kappa[0] - s.kappa[2]) < 0.05
    assert s.kappa[4] == pytest.approx(-10 / np.hypot(10, 0.5))
    with pytest.raises(InputError, match="v_low"):
        slip_quantities(v, np.zeros(5), 0.25, x, y, v_low=0.0)


def test_contact_axes_camber_and_rolling_speed():
    g = 3 * DEG
    axis = np.array([[0.0, np.cos(g), np.sin(g)],        # top leaning right
                     [np.sin(0.2), np.cos(0.2), 0.0]])   # steered left by 0.2 rad
    x, y, gamma = contact_axes(axis)
    assert gamma == pytest.approx([g, 0.0])
    np.testing.assert_allclose(x, [[1, 0, 0], [np.cos(0.2), -np.sin(0.2), 0]], atol=1e-12)
    np.testing.assert_allclose(np.einsum("ij,ij->i", x, y), 0, atol=1e-12)
    np.testing.assert_allclose(y[:, 2], 0, atol=1e-12)
    # rolling forward at 80 rad/s: the angular velocity points to the wheel's left (-y)
    assert rolling_speed(-80 * axis[0], axis[0]) == pytest.approx(80.0)


def test_symmetric_tyre_mirrors_left_and_right():
    """``symmetric()`` leaves the book tyre's shape but no pull: zero force at zero slip and
    camber, and (kappa, -alpha, -gamma) is the mirror of (kappa, alpha, gamma) with camber."""
    t = PACEJKA_205_60R15.scaled(LFZO=0.15).symmetric()
    zero = magic_formula(t, 600.0, 0.0, 0.0, 0.0)
    assert abs(zero.fx) < 1e-9 and abs(zero.fy) < 1e-9 and abs(zero.mz) < 1e-9
    assert abs(magic_formula(PACEJKA_205_60R15.scaled(LFZO=0.15), 600.0, 0, 0, 0).fy) > 1
    k, a = np.meshgrid(np.linspace(-0.3, 0.3, 13), np.linspace(-12, 12, 13) * DEG)
    for gamma in (0.0, 2 * DEG):
        f, g = magic_formula(t, 600.0, k, a, gamma), magic_formula(t, 600.0, k, -a, -gamma)
        np.testing.assert_allclose(g.fy, -f.fy, atol=1e-9)
        np.testing.assert_allclose(g.mz, -f.mz, atol=1e-9)
        np.testing.assert_allclose(g.fx, f.fx, atol=1e-9)
    plain = magic_formula(PACEJKA_205_60R15, 3000.0, 0.05, 4 * DEG)
    sym = magic_formula(PACEJKA_205_60R15.symmetric(), 3000.0, 0.05, 4 * DEG)
    assert sym.fy == pytest.approx(plain.fy, rel=0.05)        # the shape is kept


def test_one_wheel_on_floats_equals_the_arrays():
    """magic_formula_wheel (the multibody loads' evaluation, ``ScalarMath``) is the same
    formula as magic_formula on arrays: round-off apart over loads, slips and cambers,
    zero load and zero slips included."""
    from chassisfe.model.tyre import magic_formula_wheel

    rng = np.random.default_rng(11)
    n = 4000
    fz, k = rng.uniform(0, 3000, n), rng.uniform(-0.8, 0.8, n)
    a, g = rng.uniform(-0.5, 0.5, n), rng.uniform(-0.1, 0.1, n)
    fz[:50], k[50:100], a[100:150], g[150:200] = 0.0, 0.0, 0.0, 0.0
    for tyre in (PACEJKA_205_60R15, PACEJKA_205_60R15.scaled(LMUY=1.4, LKY=1.8).symmetric()):
        ref = magic_formula(tyre, fz, k, a, g)
        one = np.array([magic_formula_wheel(tyre, *x) for x in zip(fz, k, a, g)])
        for j, name in enumerate(("fx", "fy", "mz")):
            r = getattr(ref, name)
            np.testing.assert_allclose(one[:, j], r, rtol=0, atol=1e-13 * np.abs(r).max())
