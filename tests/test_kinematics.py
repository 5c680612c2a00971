"""Rigid-link corner kinematics and steering against closed forms (thesis 4.1, 6.2.1)."""

import json
import re

import numpy as np
import pytest
from scipy.optimize import brentq, minimize_scalar
from typer.testing import CliRunner

from chassisfe.kinematics.corner import (LinkageLockError, motion_ratio, solve_corner,
                                         sweep_corner, sweep_rack)
from chassisfe.kinematics.steering import (ackermann_percent, rack_range, rack_travel_for_radius,
                                           steering_calibration)
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.io.suspension_file import parse_suspension
from chassisfe.model.suspension import Corner
from test_suspension_file import chassis_nodes, suspension_yaml, write_vehicle

X0 = 1.6
TRAVELS = np.linspace(-0.0254, 0.0254, 11)


def rot_x(angle):
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1, 0, 0], [0, c, -s], [0, s, c]])


def mirror(points):
    return {k: v * np.array([1, -1, 1]) for k, v in points.items()}


def make(points, name="LF", axle="front", **kw):
    return Corner(name, axle, {(("F" if axle == "front" else "R") + k if k[:3] in
                                ("UCA", "LCA") else k): np.asarray(v, float)
                               for k, v in points.items()}, **kw)


def double_wishbone(upper_in, upper_out, lower_in, lower_out, a=0.05, b=0.04, rod=0.2,
                    spring=0.15, steer_arm=0.07):
    """A left corner from front-view (y, z) points: A-arms with inboard axes along x
    (pickups at X0 +- 0.15), ball joints at X0. The tie rod is the lower arm moved forward by
    ``steer_arm`` (same length, inner end on the lower arm's axis), so in heave the upright
    moves in the y-z plane. Pull rod vertical from UBJ + (0, 0.03, 0.02) down to a bell crank
    whose pull-rod lever (length a, along y) and spring lever (b, along z) are perpendicular
    to the rod and to the spring (along y): the motion ratio at design is b / a."""
    def p(yz, dx=0.0):
        return np.array([X0 + dx, *yz])

    pull_up = p(upper_out) + [0, 0.03, 0.02]
    pull_in = pull_up + [0, 0, rod]
    pivot = pull_in + [0, a, 0]
    spring_end = pivot - [0, 0, b]
    return {
        "UCAF": p(upper_in, 0.15), "UCAA": p(upper_in, -0.15),
        "LCAF": p(lower_in, 0.15), "LCAA": p(lower_in, -0.15),
        "UBJ": p(upper_out), "LBJ": p(lower_out),
        "TIE_ROD_UPRIGHT": p(lower_out, steer_arm), "TIE_ROD_INNER": p(lower_in, steer_arm),
        "PULLROD_UPRIGHT": pull_up, "PULLROD_ROCKER": pull_in,
        "ROCKER_PIVOT": pivot, "ROCKER_MOUNT": pivot + [0.05, 0, 0],
        "SPRING_ROCKER": spring_end, "SPRING_CHASSIS": spring_end + [0, spring, 0],
        "WHEEL_CENTRE": np.array([X0, (upper_out[0] + lower_out[0]) / 2 - 0.04,
                                  (upper_out[1] + lower_out[1]) / 2]),
    }


ARM = 0.3
PARALLEL = dict(upper_in=(-0.25, -0.34), upper_out=(-0.25 - ARM, -0.34),
                lower_in=(-0.25, -0.14), lower_out=(-0.25 - ARM, -0.14))
SLA = dict(upper_in=(-0.25, -0.30), upper_out=(-0.54, -0.36),
           lower_in=(-0.20, -0.12), lower_out=(-0.56, -0.13))


def parallelogram_reference(points, s):
    """Spring travel of the parallelogram corner at bump s: the upright translates by
    (0, L - sqrt(L^2 - s^2), -s); the bell-crank angle solves the pull-rod length (1-D root)."""
    shift = np.array([0.0, ARM - np.sqrt(ARM**2 - s**2), -s])
    pull_up = points["PULLROD_UPRIGHT"] + shift
    pivot, q0 = points["ROCKER_PIVOT"], points["PULLROD_ROCKER"]
    rod = np.linalg.norm(points["PULLROD_UPRIGHT"] - q0)
    def f(th):
        return np.linalg.norm(pull_up - pivot - rot_x(th) @ (q0 - pivot)) - rod

    theta = brentq(f, -1.0, 1.0, xtol=1e-15)
    spring0 = np.linalg.norm(points["SPRING_ROCKER"] - points["SPRING_CHASSIS"])
    end = pivot + rot_x(theta) @ (points["SPRING_ROCKER"] - pivot)
    return spring0 - np.linalg.norm(end - points["SPRING_CHASSIS"])


def test_bell_crank_arm_ratio_gives_the_motion_ratio():
    for a, b in ((0.05, 0.04), (0.04, 0.06)):
        pts = double_wishbone(**PARALLEL, a=a, b=b)
        assert np.isclose(motion_ratio(make(pts)), b / a, rtol=1e-10)
        assert np.isclose(motion_ratio(make(mirror(pts), "RF")), b / a, rtol=1e-10)


def test_parallelogram_over_travel_matches_the_reference():
    pts = double_wishbone(**PARALLEL)
    table = sweep_corner(make(pts), TRAVELS)
    ref = [parallelogram_reference(pts, s) for s in TRAVELS]
    assert np.allclose(table.spring_travel, ref, atol=1e-11)
    # the analytic motion ratio is the derivative of the spring travel
    h = 1e-6
    for s, mr in zip(TRAVELS[1:-1:3], table.motion_ratio[1:-1:3]):
        fd = (parallelogram_reference(pts, s + h) - parallelogram_reference(pts, s - h)) / (2 * h)
        assert np.isclose(mr, fd, rtol=1e-6)
    # parallel equal-length arms: the upright translates, camber, toe and caster stay 0
    assert np.allclose(table.camber, 0, atol=1e-12)
    assert np.allclose(table.toe, 0, atol=1e-12)
    assert np.allclose(table.caster, 0, atol=1e-12)
    assert abs(table.secant_motion_ratio() - 0.8) < 0.005     # nearly constant, like 4.1


def _ic_y(points):
    """Front-view instant centre of the upright: where the two arm lines meet (y)."""
    (y1, z1), (y2, z2) = points["UCAF"][1:], points["UBJ"][1:]
    (y3, z3), (y4, z4) = points["LCAF"][1:], points["LBJ"][1:]
    m1, m2 = (z2 - z1) / (y2 - y1), (z4 - z3) / (y4 - y3)
    return (z3 - z1 + m1 * y1 - m2 * y3) / (m1 - m2)


def four_bar_camber(points, s):
    """Independent planar reference: turn the upper arm by psi, place LBJ by circle
    intersection, find psi for the wheel-centre height, camber = -(coupler rotation)."""
    ui, li = points["UCAF"][1:], points["LCAF"][1:]
    u0, l0, w0 = points["UBJ"][1:], points["LBJ"][1:], points["WHEEL_CENTRE"][1:]
    r_low, r_king = np.linalg.norm(l0 - li), np.linalg.norm(u0 - l0)
    def r2(a):
        return np.array([[np.cos(a), -np.sin(a)], [np.sin(a), np.cos(a)]])

    def place(psi):
        u = ui + r2(psi) @ (u0 - ui)
        d = np.linalg.norm(u - li)
        along = (d**2 + r_low**2 - r_king**2) / (2 * d)
        e = (u - li) / d
        n = np.array([-e[1], e[0]])
        cands = [li + along * e + sgn * np.sqrt(r_low**2 - along**2) * n for sgn in (1, -1)]
        low = min(cands, key=lambda c: np.linalg.norm(c - l0))
        v0, v = u0 - l0, u - low
        alpha = np.arctan2(v0[0] * v[1] - v0[1] * v[0], v0 @ v)
        return alpha, low + r2(alpha) @ (w0 - l0)

    psi = brentq(lambda p: place(p)[1][1] - (w0[1] - s), -0.6, 0.6, xtol=1e-15)
    return -place(psi)[0]


def test_short_long_arm_camber_gain_is_one_over_the_swing_arm():
    pts = double_wishbone(**SLA)
    for points, name in ((pts, "LF"), (mirror(pts), "RF")):
        c = make(points, name)
        h = 1e-6
        gain = (solve_corner(c, h).camber - solve_corner(c, -h).camber) / (2 * h)
        fvsa = abs(points["WHEEL_CENTRE"][1] - _ic_y(points))
        assert np.isclose(gain, -1 / fvsa, rtol=1e-6)     # negative camber in bump
    table = sweep_corner(make(pts), TRAVELS)
    ref = [four_bar_camber(pts, s) for s in TRAVELS]
    assert np.allclose(table.camber, ref, atol=1e-10)
    assert np.allclose(table.toe, 0, atol=1e-12)       # tie rod on the lower arm's axis
    assert table.camber[-1] < 0 < table.camber[0]


def test_caster_and_kpi_of_an_inclined_kingpin():
    pts = double_wishbone(**SLA)
    pts["UBJ"] = pts["UBJ"] - [0.02, 0, 0]            # top of the kingpin 20 mm rearward
    st = solve_corner(make(pts))
    kp = pts["UBJ"] - pts["LBJ"]
    assert np.isclose(st.caster, np.arctan2(0.02, -kp[2]))
    assert np.isclose(st.kpi, np.arctan2(kp[1], -kp[2]))   # left: top inboard is +y
    assert st.kpi > 0 and st.caster > 0


def test_static_camber_and_toe_are_reported_and_steer_is_relative():
    st = solve_corner(make(double_wishbone(**PARALLEL), camber=np.radians(-1.5),
                           toe=np.radians(0.2)), 0.01)
    assert np.isclose(np.degrees(st.camber), -1.5) and np.isclose(np.degrees(st.toe), 0.2)
    assert abs(st.steer) < 1e-12


def realistic():
    """The 4-corner pull-rod car of test_suspension_file (a generic 3D geometry)."""
    return parse_suspension(suspension_yaml(), chassis_nodes())


def test_solution_keeps_every_link_length_and_the_upright_rigid():
    c = realistic().corner("LF")
    st = solve_corner(c, 0.02, 0.015)
    p = st.points
    fixed = {k: c.point(k) for k in ("UCAF", "UCAA", "LCAF", "LCAA", "SPRING_CHASSIS")}
    for a, b in (("UBJ", "UCAF"), ("UBJ", "UCAA"), ("LBJ", "LCAF"), ("LBJ", "LCAA")):
        assert np.isclose(np.linalg.norm(p[a] - fixed[b]),
                          np.linalg.norm(c.point(a) - c.point(b)), atol=1e-12)
    rack_end = c.point("TIE_ROD_INNER") + [0, 0.015, 0]
    assert np.isclose(np.linalg.norm(p["TIE_ROD_UPRIGHT"] - rack_end),
                      np.linalg.norm(c.point("TIE_ROD_UPRIGHT") - c.point("TIE_ROD_INNER")))
    assert np.isclose(np.linalg.norm(p["PULLROD_UPRIGHT"] - p["PULLROD_ROCKER"]),
                      np.linalg.norm(c.point("PULLROD_UPRIGHT") - c.point("PULLROD_ROCKER")))
    names = ["UBJ", "LBJ", "TIE_ROD_UPRIGHT", "PULLROD_UPRIGHT", "WHEEL_CENTRE"]
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            assert np.isclose(np.linalg.norm(p[a] - p[b]),
                              np.linalg.norm(c.point(a) - c.point(b)), atol=1e-12)
    for a in ("PULLROD_ROCKER", "SPRING_ROCKER"):   # bell crank turns about its axis
        assert np.isclose(np.linalg.norm(p[a] - c.point("ROCKER_PIVOT")),
                          np.linalg.norm(c.point(a) - c.point("ROCKER_PIVOT")))
    assert np.isclose(p["WHEEL_CENTRE"][2], c.point("WHEEL_CENTRE")[2] - 0.02)
    assert np.isclose(st.spring_length, np.linalg.norm(p["SPRING_ROCKER"] - fixed["SPRING_CHASSIS"]))  # noqa: E501


def test_realistic_corner_motion_ratio_is_the_derivative_and_mirrors():
    s = realistic()
    lf, rf = s.corner("LF"), s.corner("RF")
    tl, tr = sweep_corner(lf, TRAVELS), sweep_corner(rf, TRAVELS)
    h = 1e-6
    for x, mr in zip(TRAVELS, tl.motion_ratio):
        fd = (solve_corner(lf, x + h).spring_travel
              - solve_corner(lf, x - h).spring_travel) / (2 * h)
        assert np.isclose(mr, fd, rtol=1e-6)
    for f in ("spring_travel", "motion_ratio", "camber", "toe", "caster", "kpi"):
        assert np.allclose(getattr(tl, f), getattr(tr, f), atol=1e-12), f
    # unsorted travels give the same as single solves
    odd = [0.02, -0.01, 0.0, -0.025]
    tab = sweep_corner(lf, odd)
    assert np.allclose(tab.camber, [solve_corner(lf, x).camber for x in odd], atol=1e-12)
    assert all(np.isfinite(sweep_corner(s.corner(n), TRAVELS).motion_ratio).all()
               for n in ("LR", "RR"))


def test_locking_linkage_names_the_corner_and_the_travel():
    """The pull rod locks when it lines up with its bell-crank lever:
    (dy(s) - a)^2 + (rod + s)^2 = (rod + a)^2 with dy = L - sqrt(L^2 - s^2)."""
    a, rod = 0.05, 0.2
    c = make(double_wishbone(**PARALLEL, a=a, rod=rod))
    def dy(s):
        return ARM - np.sqrt(ARM**2 - s**2)

    lock = brentq(lambda s: (dy(s) - a)**2 + (rod + s)**2 - (rod + a)**2, 0.0, 0.2)
    solve_corner(c, lock - 1e-4)
    with pytest.raises(LinkageLockError) as info:
        solve_corner(c, lock + 5e-3)
    message = str(info.value)
    assert "\n" not in message and message.startswith("corners.LF: corner LF: the linkage locks")
    at = float(re.search(r"wheel travel ([+-][\d.]+) mm", message).group(1))
    assert abs(at - lock * 1e3) < 0.02
    with pytest.raises(InputError, match="corner LR is not steered"):
        solve_corner(make(double_wishbone(**PARALLEL), "LR", "rear"), 0.0, 0.01)


def steer_pair(steer_arm=0.07):
    pts = double_wishbone(**PARALLEL, steer_arm=steer_arm)
    return make(pts, "LF"), make(mirror(pts), "RF")


def rack_for(delta, e=0.07, tie=ARM, side=-1):
    """Closed form, vertical kingpin and a tie rod along y (length tie, arm e): the rack
    travel that turns the wheel by delta (left: -tie + sqrt, right: +tie - sqrt)."""
    root = np.sqrt(tie**2 - e**2 * (1 - np.cos(delta))**2)
    return e * np.sin(delta) + (root - tie if side < 0 else tie - root)


def test_steer_against_rack_travel_closed_form():
    left, right = steer_pair()
    racks = np.linspace(-0.03, 0.03, 13)
    tl, tr = sweep_rack(left, racks), sweep_rack(right, racks)
    assert np.allclose([rack_for(d, side=-1) for d in tl.steer], racks, atol=1e-12)
    assert np.allclose([rack_for(d, side=1) for d in tr.steer], racks, atol=1e-12)
    assert tl.steer[-1] > 0 and tr.steer[-1] > 0          # rack to +y: right turn
    assert np.allclose(tl.camber, 0, atol=1e-12)            # vertical kingpin


def test_ackermann_definition():
    wheelbase, track = 1.55, 1.2
    outer = np.radians(10.0)
    ideal = np.arctan(1 / (1 / np.tan(outer) - track / wheelbase))
    assert np.isclose(ackermann_percent(outer, ideal, wheelbase, track), 100.0)   # right turn
    assert np.isclose(ackermann_percent(-ideal, -outer, wheelbase, track), 100.0)  # left turn
    assert np.isclose(ackermann_percent(outer, outer, wheelbase, track), 0.0)     # parallel
    assert np.isnan(ackermann_percent(0.0, 0.0, wheelbase, track))


def test_steering_calibration_and_eq_6_4():
    left, right = steer_pair()
    wheelbase = 1.55
    table = steering_calibration(left, right, [-0.02, 0.0, 0.01, 0.02], wheelbase)
    assert np.isclose(table.track, 1.1 + 2 * 0.04)
    d_l = brentq(lambda d: rack_for(d, side=-1) - 0.02, -1, 1, xtol=1e-15)
    d_r = brentq(lambda d: rack_for(d, side=1) - 0.02, -1, 1, xtol=1e-15)
    assert np.isclose(table.steer_left[-1], d_l) and np.isclose(table.steer_right[-1], d_r)
    expected = ackermann_percent(d_l, d_r, wheelbase, table.track)
    assert np.isclose(table.ackermann[-1], expected) and np.isnan(table.ackermann[1])
    assert np.isclose(table.turn_radius[-1], wheelbase / ((d_l + d_r) / 2))
    radius = 8.0                                         # Eq. 6.4: delta = l / R
    s = rack_travel_for_radius(left, right, wheelbase, radius, 0.05)
    mean = (brentq(lambda d: rack_for(d, side=-1) - s, -1, 1, xtol=1e-15)
            + brentq(lambda d: rack_for(d, side=1) - s, -1, 1, xtol=1e-15)) / 2
    assert np.isclose(mean, wheelbase / radius, atol=1e-9)
    with pytest.raises(InputError, match="outside what"):
        rack_travel_for_radius(left, right, wheelbase, 1.0, 0.01)
    with pytest.raises(InputError, match="expected the left front corner"):
        steering_calibration(right, left, [0.0], wheelbase)


def test_rack_range_stops_where_the_tie_rod_toggles():
    left, right = steer_pair()
    top = -minimize_scalar(lambda d: -rack_for(d, side=-1), bounds=(0, np.pi),
                           method="bounded", options={"xatol": 1e-12}).fun
    lo, hi = rack_range(left, right, 0.1)
    assert np.isclose(hi, top, atol=1e-4) and np.isclose(lo, -top, atol=1e-4)


@pytest.mark.slow
def test_cli_writes_tables_and_plots(tmp_path):
    car = write_vehicle(tmp_path / "car")
    out = tmp_path / "out"
    runner = CliRunner()
    result = runner.invoke(app, ["kinematics", str(car), "--out", str(out), "--points", "5",
                                 "--rack-mm", "20"])
    assert result.exit_code == 0, result.output
    lines = (out / "kinematics.csv").read_text().splitlines()
    assert lines[0] == "corner,wheel_travel_mm,spring_travel_mm,motion_ratio,camber_deg,toe_deg,caster_deg"  # noqa: E501
    assert len(lines) == 1 + 4 * 5 and lines[1].startswith("LF,-25.4000,")
    steer = (out / "steering.csv").read_text().splitlines()
    assert steer[0].startswith("rack_travel_mm,steer_left_deg,steer_right_deg") and len(steer) == 6
    for png in ("kinematics.png", "steering.png"):
        assert (out / png).read_bytes()[:4] == b"\x89PNG"
    summary = json.loads((out / "summary.json").read_text())
    assert summary["corners"]["LF"]["motion_ratio_design"] > 0
    # the default rack range (76.2 mm) is beyond the tie rod's toggle: cut, with a note
    result = runner.invoke(app, ["kinematics", str(car), "--out", str(out), "--points", "5"])
    assert result.exit_code == 0 and "note" in result.output


def test_cli_bad_input_writes_nothing(tmp_path):
    car = write_vehicle(tmp_path / "car")
    runner = CliRunner()
    out = tmp_path / "out"
    result = runner.invoke(app, ["kinematics", str(car), "--out", str(out), "--travel-mm", "300"])
    assert result.exit_code == 2 and "the linkage locks" in result.output
    assert not out.exists()
    (car / "vehicle.yaml").write_text((car / "vehicle.yaml").read_text().replace(
        "suspension: suspension.yaml\n", ""))
    result = runner.invoke(app, ["kinematics", str(car), "--out", str(out)])
    assert result.exit_code == 2 and "names no suspension file" in result.output
    assert not out.exists()
