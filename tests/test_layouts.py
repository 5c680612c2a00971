"""The suspension layouts teams build (docs/own-car.md, "Layouts"), on the pushrod_arb example:
push rod on the lower wishbone with the rocker given by two points, pull rod on the upper
wishbone with the rocker given by a direction, a front U-bar to the rockers; variants of it with
a T-bar, a heave spring and a direct-acting spring. Kinematics against an independent rigid-link
solution, roll and heave stiffness of the FE on a rigid chassis against the closed forms."""

import csv
import shutil

import numpy as np
import pytest
import yaml
from scipy.optimize import fsolve, least_squares, minimize_scalar
from scipy.spatial.transform import Rotation
from typer.testing import CliRunner

from chassisfe.analyses.statics import actuation
from chassisfe.analyses.statics import roll_stiffness as rs
from chassisfe.kinematics.corner import solve_corner
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from paths import ROOT

CAR = ROOT / "examples" / "pushrod_arb"
STIFF = {"control_arm": "1500120", "pull_rod": "1500120", "tie_rod": "1500120"}


@pytest.fixture(scope="module")
def car():
    return load_vehicle(CAR)


def _variant(tmp_path, rows_out=(), rows_in=(), axles=None, members=None):
    """A copy of the example with table rows dropped (by name) or added, and suspension.yaml's
    axles and members updated."""
    folder = tmp_path / "car"
    shutil.copytree(CAR, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    lines = [r for r in (folder / "hardpoints.csv").read_text().splitlines()
             if r.split(",")[0] not in rows_out]
    (folder / "hardpoints.csv").write_text("\n".join(lines + list(rows_in)) + "\n")
    spec = yaml.safe_load((folder / "suspension.yaml").read_text())
    for axle, changes in (axles or {}).items():
        for key, value in changes.items():
            if value is None:
                spec["axles"][axle].pop(key, None)
            else:
                spec["axles"][axle][key] = value
    spec["members"].update(members or {})
    (folder / "suspension.yaml").write_text(yaml.safe_dump(spec))
    return folder


# --- kinematics against a hand-built rigid-link solution -------------------------------------

def _rotate(axis, angle, v, about):
    return Rotation.from_rotvec(np.asarray(axis) * angle).as_matrix() @ (v - about) + about


def _hand_spring_length(c, travel, rocker_axis):
    """The spring's length at a bump travel by an independent rigid-link solution: the upright
    a rigid body (rotation vector, scipy's least squares) on its five links and the wheel-centre
    height; the wishbone's angle by least squares on its ball joint; the rocker's angle by the
    rod's length."""
    p, lay = c.point, c.layout
    wc = p("WHEEL_CENTRE")
    names = [n for n in ("UBJ", "LBJ", "TIE_ROD_UPRIGHT", "WHEEL_CENTRE", "PULLROD_UPRIGHT")
             if c.has(n)]
    links = [("UBJ", "UCAF"), ("UBJ", "UCAA"), ("LBJ", "LCAF"), ("LBJ", "LCAA"),
             ("TIE_ROD_UPRIGHT", "TIE_ROD_INNER")]
    length = {k: np.linalg.norm(p(a) - p(b)) for k, (a, b) in enumerate(links)}

    def pose(q):
        R = Rotation.from_rotvec(q[3:]).as_matrix()
        return {n: R @ (p(n) - wc) + wc + q[:3] for n in names}

    def equations(q):
        u = pose(q)
        return [np.linalg.norm(u[a] - p(b)) - length[k] for k, (a, b) in enumerate(links)] \
            + [u["WHEEL_CENTRE"][2] - (wc[2] - travel)]

    u = pose(least_squares(equations, np.zeros(6), xtol=1e-15, ftol=1e-15, gtol=1e-15).x)

    def on_arm(arm, point):
        fore, aft, ball = {"upper_wishbone": ("UCAF", "UCAA", "UBJ"),
                           "lower_wishbone": ("LCAF", "LCAA", "LBJ")}[arm]
        a = (p(aft) - p(fore)) / np.linalg.norm(p(aft) - p(fore))
        miss = minimize_scalar(lambda f: np.sum((_rotate(a, f, p(ball), p(fore)) - u[ball])**2),
                               bounds=(-0.3, 0.3), method="bounded",
                               options={"xatol": 1e-13})
        return _rotate(a, miss.x, p(point), p(fore))

    if not lay.has_rocker:
        end = on_arm(lay.spring_on, "SPRING_ROCKER")
    else:
        rod_out = u["PULLROD_UPRIGHT"] if lay.rod_on == "upright" else on_arm(
            lay.rod_on, "PULLROD_UPRIGHT")
        rod = np.linalg.norm(p("PULLROD_UPRIGHT") - p("PULLROD_ROCKER"))
        pivot = p("ROCKER_PIVOT")
        theta = fsolve(lambda t: [np.linalg.norm(
            _rotate(rocker_axis, t[0], p("PULLROD_ROCKER"), pivot) - rod_out) - rod], [0.0],
            xtol=1e-12)[0]
        end = _rotate(rocker_axis, theta, p("SPRING_ROCKER"), pivot)
    return float(np.linalg.norm(end - p("SPRING_CHASSIS")))


def _hand_motion_ratio(c, rocker_axis, h=1e-4):
    return (_hand_spring_length(c, -h, rocker_axis) - _hand_spring_length(c, h, rocker_axis)) \
        / (2 * h)


def test_motion_ratio_matches_hand_built_rigid_links(car):
    """Front: push rod on the lower wishbone, rocker axis through two points of the table;
    rear: pull rod on the upper wishbone, rocker axis a direction (-1, 0, 0), mirrored."""
    lf, lr, rr = (car.suspension.corner(n) for n in ("LF", "LR", "RR"))
    axis = lf.point("ROCKER_AXIS") - lf.point("ROCKER_PIVOT")
    for c, a in ((lf, axis / np.linalg.norm(axis)), (lr, np.array([-1.0, 0.0, 0.0])),
                 (rr, np.array([-1.0, 0.0, 0.0]))):
        hand = _hand_motion_ratio(c, a)
        assert solve_corner(c).motion_ratio == pytest.approx(hand, rel=5e-3), c.name
        assert 0.3 < hand < 1.2


def test_fe_motion_ratio_equals_the_kinematic_one(tmp_path):
    """Linear FE actuation (4.1) of the same geometry: d spring / d wheel at ride height, with
    the rod's bracket on the wishbone and the rocker on its axis; stiff arms and rods, so the
    FE's links are near the kinematics' rigid ones. Measured +0.75 % front (as built too:
    the ground node held in x and y by the thesis's tyre connector fights the corner's
    scrub), -0.60 % rear (as built -1.33 %: the upper wishbone bends under the pull rod's
    bracket)."""
    car = load_vehicle(_variant(tmp_path, members=STIFF))
    result = actuation.run(car.without_occupants(), mesh=MeshOptions(order=1,
                                                                     elements_per_member=1))
    for c in car.suspension.corners:
        assert result.motion_ratio[c.name] == pytest.approx(solve_corner(c).motion_ratio,
                                                            rel=0.01), c.name


# --- anti-roll bars and the heave spring --------------------------------------------------

def test_roll_stiffness_with_and_without_the_bar_against_the_closed_form(car):
    """Rigid chassis rolled, wheel centres held: the FE roll stiffness of the front axle with
    its U-bar and without it against k_s MR^2 t^2 / 2 (+ k_bar IR^2 t^2 / 2), within 2 %."""
    front = rs.run(car)["front"]
    assert front.bar == pytest.approx(front.textbook_bar, rel=1e-12)   # a mirrored axle
    assert front.fe == pytest.approx(front.springs + front.bar, rel=0.02)
    assert front.fe_without_bar == pytest.approx(front.springs, rel=0.02)
    assert front.bar > 0.3 * front.springs        # the bar is worth testing


def _bar_share(folder, axle="front"):
    v = load_vehicle(folder)
    closed = rs.closed_form(v.suspension, axle)
    k = rs.fe_roll_stiffness(v, axle)
    k0 = rs.fe_roll_stiffness(v, axle, rs.without_bar(v.suspension, axle))
    return (k - k0) / closed.textbook_bar


def test_u_bar_contribution_on_stiff_links(tmp_path):
    """The bar's own contribution, FE with minus without, against k_bar IR^2 t^2 / 2 with the
    arms, rods and drop links stiff tubes (the closed form's rigid links)."""
    folder = _variant(tmp_path, axles={"front": {"anti_roll_bar": {
        "type": "U", "rate_nm_per_deg": 3.0, "links_to": "rocker", "drop_link": "1500120"}}},
        members=STIFF)
    assert _bar_share(folder) == pytest.approx(1.0, rel=0.02)


@pytest.mark.xfail(strict=True, reason="the example's elastic arms, push rods and drop links "
                   "in series with the bar: its FE contribution is 0.977 of the rigid-link "
                   "closed form (0.994 with stiff links)")
def test_u_bar_contribution_as_built_within_2_percent():
    assert _bar_share(CAR) == pytest.approx(1.0, rel=0.02)


def test_t_bar_contribution_and_no_heave_stiffness(tmp_path):
    """A T-bar: shaft from a centreline pivot (turning about y) to the lever's junction, the
    lever's ends on the drop links to the rockers."""
    folder = _variant(tmp_path, rows_out=("front ARB bearing",),
                      rows_in=("front ARB pivot,1955.8,0.0,-340.0,",
                               "front ARB junction,1854.2,0.0,-311.0,"),
                      axles={"front": {"anti_roll_bar": {
                          "type": "T", "rate_nm_per_deg": 3.0, "drop_link": "1500120"}}},
                      members=STIFF)
    assert _bar_share(folder) == pytest.approx(1.0, rel=0.02)
    v = load_vehicle(folder)
    with_bar = rs.fe_roll_stiffness(v, "front", motion="heave")
    without = rs.fe_roll_stiffness(v, "front", rs.without_bar(v.suspension, "front"),
                                   motion="heave")
    assert with_bar == pytest.approx(without, rel=1e-3)      # the T turns whole in heave


def test_heave_spring_heave_not_roll(tmp_path):
    """A third spring between the two front rockers: heave stiffness against
    sum k_s MR^2 + k_h (sum dl/dz)^2 within 2 %; in roll it adds nothing."""
    base = load_vehicle(_variant(tmp_path / "a", members=STIFF))
    folder = _variant(tmp_path / "b", rows_in=("front heave spring,1854.2,-168.0,-409.1,",),
                      axles={"front": {"heave_spring": {"stiffness_n_per_mm": 50}}},
                      members=STIFF)
    v = load_vehicle(folder)
    closed = rs.heave_closed_form(v.suspension, "front")
    assert closed > 1.2 * rs.heave_closed_form(base.suspension, "front")
    assert rs.fe_roll_stiffness(v, "front", motion="heave") == pytest.approx(closed, rel=0.02)
    assert rs.fe_roll_stiffness(v, "front") == pytest.approx(
        rs.fe_roll_stiffness(base, "front"), rel=1e-3)
    assert abs(rs.closed_form(v.suspension, "front").heave) < 1e-6


def test_direct_acting_spring_on_the_lower_wishbone(tmp_path):
    """The rear as a direct-acting coil-over from the lower wishbone to the frame: no rod, no
    rocker; the motion ratio against the hand-built solution and the FE (stiff arms: as
    built, the arm's bending under the spring's bracket takes 4 % off the FE's)."""
    drop = ("rear pull rod outboard", "rear pull rod inboard", "rear rocker pivot",
            "rear damper rocker")
    folder = _variant(tmp_path, rows_out=drop,
                      rows_in=("rear damper wishbone,216.0,-400.0,-150.0,",),
                      axles={"rear": {"layout": {"spring_on": "lower_wishbone"}}},
                      members=STIFF)
    v = load_vehicle(folder)
    lr = v.suspension.corner("LR")
    hand = _hand_motion_ratio(lr, None)
    assert solve_corner(lr).motion_ratio == pytest.approx(hand, rel=5e-3)
    fe = actuation.run(v.without_occupants(), mesh=MeshOptions(order=1, elements_per_member=1))
    assert fe.motion_ratio["LR"] == pytest.approx(hand, rel=0.01)


# --- bad layouts: one line naming file, line and field ------------------------------------

def test_bad_layout_inputs(tmp_path):
    folder = _variant(tmp_path / "a", rows_in=("rear ARB arm,200,-200,-300,",))
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    line = len((folder / "hardpoints.csv").read_text().splitlines())
    assert str(err.value).startswith(f"{folder / 'hardpoints.csv'}:{line}: rear ARB arm: ")
    assert "no anti-roll bar" in str(err.value)
    folder = _variant(tmp_path / "b", rows_out=("front ARB link",))
    with pytest.raises(InputError, match=r"hardpoints.csv: LF.ARB_LINK: corner LF lacks ARB_LINK"):
        load_vehicle(folder)
    folder = _variant(tmp_path / "c", axles={"rear": {"layout": {
        "spring_on": "upper_wishbone", "rod_on": "upper_wishbone"}}})
    with pytest.raises(InputError, match=r"suspension.yaml:\d+: axles.rear.layout.rod_on: "
                       "a direct-acting spring"):
        load_vehicle(folder)
    folder = _variant(tmp_path / "d", axles={"front": {"layout": {"rocker_axis": [1, 0, 0]}}})
    with pytest.raises(InputError, match="give the rocker's axis once"):
        load_vehicle(folder)


def test_check_shows_the_bar_the_brackets_and_the_rocker_axes(tmp_path):
    out = tmp_path / "check"
    result = CliRunner().invoke(app, ["check", str(CAR), "--out", str(out)])
    assert result.exit_code == 0, result.output
    rows = {(r.split(",")[0], r.split(",")[1]): r for r in
            (out / "pickups.csv").read_text().splitlines()}
    assert "tied to tube" in rows[("LF", "ARB_PIVOT")]
    assert "tied to tube" in rows[("LF", "ROCKER_PIVOT")]
    assert "on the lower wishbone" in rows[("LF", "PULLROD_UPRIGHT")]
    assert "on the upper wishbone" in rows[("LR", "PULLROD_UPRIGHT")]
    assert "on the rocker" in rows[("RF", "ARB_LINK")]
    vtk = (out / "picture.vtk").read_text()
    for kind in ("anti-roll bar", "drop link", "bracket", "rocker axis"):
        assert kind in vtk
    roll = {r["axle"]: r for r in csv.DictReader((out / "roll_stiffness.csv").open())}
    closed = rs.closed_form(load_vehicle(CAR).suspension, "front")
    assert float(roll["front"]["bar_nm_per_deg"]) == pytest.approx(closed.bar * np.pi / 180)
    assert float(roll["front"]["fe_nm_per_deg"]) < float(roll["front"]["closed_nm_per_deg"])


@pytest.mark.slow
def test_study_runs_on_the_example(tmp_path):
    result = CliRunner().invoke(app, ["study", str(CAR), "--out", str(tmp_path / "s")])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "s" / "summary.json").exists()


def _bracketed_twin(vm):
    """mbd/linear.py's FE twin makes rigid the bodies with no FE rigid part; a wishbone with
    its brackets has one (the bracket), so its tubes stay elastic there: here they are tied
    to the bracket's master as the multibody model's one rigid body."""
    from chassisfe.mbd.bodies import suspension_layout, vehicle_parts

    model = vm.model
    masters = {}
    for part in vehicle_parts(vm):
        for nodes in part.rigid_bodies.values():
            lead = part.name if part.name in nodes else nodes[0]
            masters.update({n: lead for n in nodes})
    for body in suspension_layout(vm).bodies.values():
        rigid = [n for n in body.nodes if n in masters]
        rest = [model.node(n) for n in body.nodes if n not in masters]
        if rigid and rest:
            lead = model.node(masters[rigid[0]])
            model.constraints.rigid_body(lead, rest, model.xyz, why=f"rigid {body.name}")
    return vm


@pytest.mark.slow
def test_multibody_model_with_the_bar_agrees_with_its_fe_twin(tmp_path, car):
    """The multibody vehicle (exudyn) built from the same parts: the U-bar's halves and drop
    links, the rods on their wishbone brackets become bodies and joints, the pickups off the
    frame's nodes anchored to their frame nodes (mbd/offframe.py). The example builds; a
    variant's linearised frequencies on pinned ground against the FE model with the same rigid
    bodies (mbd/linear.py), mode by mode. The variant's rockers turn about frame nodes
    (ROCKER_MOUNT) and the bar's bearings are frame nodes: the FE twin's constraint
    elimination cannot hold a rocker made rigid on a REVOLUTE to a pickup tied to its tube
    (a DOF "constrained twice"); its front spring mounts stay tied to their tube. With 2-node
    beams x 4 per member the first ten modes agree within 0.3 % (measured; 34.33 against
    34.37 Hz in torsion). At 2 per member the multibody model's first torsion mode is 28 %
    above the twin's, and so is the main example's (42.35 against 32.57 Hz) with the code of
    the previous stop too: a property of the 2-element multibody chassis, not of the layouts
    (the same with the rods on the uprights and no bar)."""
    pytest.importorskip("exudyn")
    from chassisfe.mbd.linear import fe_twin, mbd_frequencies, twin_modes
    from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd

    mesh = MeshOptions(order=1, elements_per_member=4)
    options = MBDOptions(mesh=mesh, gravity=(0.0, 0.0, 0.0), occupants=False)
    vm = build_vehicle_mbd(car, options)
    for body in ("ARB.front.L", "ARB.front.R", "LF.DROPLINK", "RF.DROPLINK", "LF.LCA",
                 "LR.UCA", "LF.ROCKER"):
        assert body in vm.layout.bodies
    assert vm.connectors["ARB.front.TWIST"].spring is not None     # the bar's rate
    assert vm.layout.anchor("LF.CHASSIS.ROCKER_PIVOT") in ("N8", "N12")
    folder = _variant(tmp_path, rows_out=("front rocker axis", "front ARB bearing"),
                      rows_in=("front rocker mount,1803.4,-203.2,-349.2,",
                               "rear rocker mount,203.2,-194.1,-119.7,",
                               "front ARB bearing,1955.8,-173.9,-358.0,"),
                      axles={"rear": {"layout": {"rod_on": "upper_wishbone"}}})
    variant = load_vehicle(folder)
    twin = twin_modes(_bracketed_twin(fe_twin(variant, mesh, occupants=False)), 10)
    f = mbd_frequencies(build_vehicle_mbd(variant, options))
    rel = f[:10] / twin.frequencies_hz - 1
    assert twin.kinds[:6] == ["pitch", "roll", "roll", "heave", "other", "roll"]
    # the suspension modes, where the bar acts, and the chassis's torsion and bending on them
    assert np.abs(rel).max() < 0.01, (twin.kinds, rel)

def _table_error(folder):
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    return str(err.value)


def test_each_bad_table_names_file_line_and_field(tmp_path):
    """The issue's bad tables, each a one-line file:line: field: message (a missing point has
    no line: it is not in the file)."""
    table = lambda name: str(tmp_path / name / "car" / "hardpoints.csv")  # noqa: E731
    lines = (CAR / "hardpoints.csv").read_text().splitlines()
    n = len(lines) + 1                          # the first added row
    unknown = _table_error(_variant(tmp_path / "u", rows_in=("front wishbone middle,1,2,3,",)))
    assert unknown.startswith(f"{table('u')}:{n}: front wishbone middle: unknown hardpoint")
    missing = _table_error(_variant(tmp_path / "m", rows_out=("rear LBJ",)))
    assert missing.startswith(f"{table('m')}: LR.LBJ: corner LR lacks LBJ")
    twice = _table_error(_variant(tmp_path / "d", rows_in=("LF.UBJ,1794.5,-533.4,-374.6,",)))
    assert twice.startswith(f"{table('d')}:{n}: LF.UBJ: LF UBJ given twice")
    folder = _variant(tmp_path / "n")
    text = (folder / "hardpoints.csv").read_text().replace("units,mm\n", "")
    (folder / "hardpoints.csv").write_text(text)
    no_unit = _table_error(folder)
    assert no_unit.startswith(f"{table('n')}:4: units: the unit is not given")
    k = next(i for i, r in enumerate(lines, 1) if r.startswith("front rocker pivot"))
    far = _table_error(_variant(tmp_path / "f", rows_out=("front rocker pivot",),
                                rows_in=("front rocker pivot,1854.2,-193.0,-405.8,",)))
    assert far.startswith(f"{table('f')}:{n - 1}: front rocker pivot: LF ROCKER_PIVOT is ")
    assert "from the nearest tube" in far and "max_offset_mm = 25" in far and k < n
