"""What ``chassisfe new`` writes from a hardpoint table, the chain runs (issue 24, items 3, 4):
load spreaders that are not collinear, mirrored rows that mirror their ``attach``, redundant
pivots refused by name, and the layouts the table states."""

import shutil

import numpy as np
import pytest
import yaml
from cli_runner import run_cli as _run

from chassisfe.kinematics.corner import solve_corner
from chassisfe.errors import InputError
from chassisfe.io.hardpoint_table import corner_points, read_hardpoint_table
from chassisfe.io.vehicle_folder import load_vehicle
from paths import EXAMPLE, ROOT

CAR = ROOT / "examples" / "pushrod_arb"
TABLE = (CAR / "hardpoints.csv").read_text().splitlines()
MM = 1e-3


def _table(path, attach=None, rows_out=(), rows_in=(), settings=()):
    """The pushrod_arb table with ``attach`` {row name: node} set, rows dropped or added and
    key,value ``settings`` rows after ``units``."""
    out = []
    for row in TABLE:
        name = row.split(",")[0]
        if name in rows_out:
            continue
        if attach and name in attach:
            row = ",".join(row.split(",")[:4] + [attach[name]])
        out.append(row)
        if row.startswith("units,"):
            out += list(settings)
    path.write_text("\n".join(out + list(rows_in)) + "\n")
    return path


def _rank(xyz, tol=1e-6):
    """The rank of points' spread about their centroid: < 2 is on one line."""
    xyz = np.asarray(xyz, float)
    return np.linalg.matrix_rank(xyz - xyz.mean(axis=0), tol=tol)


# --- load spreaders never collinear ----------------------------------------------------------

REAR_ON_TWO = {"rear UCAF": "RLCAF1", "rear LCAF": "RLCAF1", "rear UCAA": "RLCAA1",
               "rear LCAA": "RLCAA1", "rear rocker pivot": "RLCAA1",
               "rear damper chassis": "RLCAA1", "rear toe link inboard": "RLCAA1"}


def test_new_adds_a_node_off_the_line_of_two_spreader_nodes_and_strength_runs(tmp_path):
    """Every rear chassis pickup on a bracket to one of two nodes (the issue's car: two
    spreader nodes per rear corner): new's spider gets a third node off their line, and
    strength on the folder runs (it stopped with 'coupling nodes are collinear')."""
    hp = _table(tmp_path / "hp.csv", REAR_ON_TWO)
    folder = tmp_path / "car"
    _run(["new", str(folder), "--nodes", str(EXAMPLE / "nodes.inp"), "--lines",
          str(EXAMPLE / "lines.inp"), "--units", "in", "--hardpoints", str(hp)])
    v = load_vehicle(folder)
    for name in ("LR", "RR"):
        pickups = v.corners[name].pickups
        two = [p for p in pickups if p[:5] in ("RLCAF", "RLCAA")]
        assert len(two) == 2 and len(pickups) == 3, pickups
        xyz = [v.frame.position(p) for p in pickups]
        assert _rank(xyz) == 2
        side = np.sign(v.corners[name].wheel_centre[1])
        assert all(side * x[1] > 0 for x in xyz)
    _run(["strength", str(folder), "--out", str(tmp_path / "s")])


def test_collinear_spreader_in_vehicle_yaml_is_refused_naming_the_corner(tmp_path):
    folder = tmp_path / "car"
    shutil.copytree(EXAMPLE, folder)
    spec = (folder / "vehicle.yaml").read_text()
    lines = spec.splitlines()
    lr = next(i for i, r in enumerate(lines) if r.strip().startswith("LR:"))
    k = next(i for i, r in enumerate(lines[lr:], lr + 1) if "pickups:" in r)
    v = load_vehicle(EXAMPLE)
    two = v.corners["LR"].pickups[:2]
    row = lines[k - 1]
    lines[k - 1] = row[:row.index("pickups:")] + f"pickups: [{', '.join(two)}]"
    (folder / "vehicle.yaml").write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    message = str(err.value)
    assert message.startswith(f"{folder / 'vehicle.yaml'}:{k}: corners.LR.pickups: corner LR")
    assert ", ".join(two) in message and "one line" in message and "\n" not in message
    assert _rank([v.frame.position(p) for p in two]) < 2


# --- mirrored rows mirror their attach -------------------------------------------------------

def _frame_nodes(vehicle):
    return dict(zip(vehicle.frame.names, vehicle.frame.xyz))


def test_mirrored_attach_brackets_each_side_to_its_own_node(tmp_path):
    """A mirrored front row bracketed to a left frame node: the right corner's bracket is to
    the frame node at that node's mirror image, not across the car to the left one."""
    ref = load_vehicle(CAR)
    nodes = _frame_nodes(ref)
    pivot = ref.suspension.corner("LF").point("ROCKER_PIVOT")
    names = list(nodes)
    xyz = np.array(list(nodes.values()))
    near = np.linalg.norm(xyz - pivot, axis=1)
    left = names[int(np.argsort(near)[1])]     # not the nearest: a real bracket, not a node
    right = names[int(np.argmin(np.linalg.norm(xyz - nodes[left] * [1, -1, 1], axis=1)))]
    assert right != left and nodes[right][1] == pytest.approx(-nodes[left][1])
    folder = tmp_path / "car"
    shutil.copytree(CAR, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    _table(folder / "hardpoints.csv", {"front rocker pivot": left})
    v = load_vehicle(folder)
    lf, rf = (v.suspension.corner(n).attachments["ROCKER_PIVOT"] for n in ("LF", "RF"))
    assert (lf.kind, lf.node, rf.kind, rf.node) == ("bracket", left, "bracket", right)
    assert rf.distance == pytest.approx(lf.distance, abs=2e-4)
    assert rf.distance < 0.2                # the bracket was 513 mm across the car
    rows = (tmp_path / "c" / "pickups.csv")
    _run(["check", str(folder), "--out", str(tmp_path / "c")])
    text = rows.read_text()
    assert f"rigid bracket to node {right}" in text and f"rigid bracket to node {left}" in text


def test_mirrored_attach_without_a_mirror_node_names_line_and_field(tmp_path):
    ref = load_vehicle(CAR)
    nodes = _frame_nodes(ref)
    nodes["X1"] = np.array([1854.2, -230.0, -380.0]) * MM       # no node at (x, +230, z)
    members = [(m.a, m.b) for m in ref.frame.members]
    hp = _table(tmp_path / "hp.csv", {"front rocker pivot": "X1"})
    table = read_hardpoint_table(hp)
    line = next(i for i, r in enumerate(hp.read_text().splitlines(), 1)
                if r.startswith("front rocker pivot"))
    corner_points(table, "LF", nodes, members, None)            # the left side is as given
    with pytest.raises(InputError) as err:
        corner_points(table, "RF", nodes, members, None)
    message = str(err.value)
    assert message.startswith(f"{hp}:{line}: front rocker pivot.attach: attach 'X1' mirrored "
                              "to corner RF: no frame node at its mirror image")
    assert "\n" not in message


# --- redundant pivots on one node refused ----------------------------------------------------

def test_both_pivots_of_a_wishbone_on_one_node_are_refused_by_new_and_check(tmp_path):
    """front UCAA bracketed to the frame node front UCAF is: one wishbone joined twice to one
    node, refused at the table's line naming the corner and the joints; new writes nothing."""
    ref = load_vehicle(CAR)
    lf = ref.suspension.corner("LF")
    node = lf.chassis_nodes["FUCAF"]
    hp = _table(tmp_path / "hp.csv", {"front UCAA": node})
    line = next(i for i, r in enumerate(hp.read_text().splitlines(), 1)
                if r.startswith("front UCAA"))
    folder = tmp_path / "car"
    result = _run(["new", str(folder), "--abaqus", str(CAR / "frame.inp"), "--units", "mm",
                   "--hardpoints", str(hp)], 2)
    message = [r for r in result.output.splitlines() if r.startswith("error:")]
    assert len(message) == 1 and not folder.exists()
    assert f"{folder.name}" not in [p.name for p in tmp_path.iterdir()]
    assert f"{hp}:{line}: front UCAA: corner LF: the joints LF.UCA.FUCAF and " \
           f"LF.UCA.FUCAA" in message[0] and f"frame node {node}" in message[0]
    # the same table in a folder: check refuses it
    copy = tmp_path / "copy"
    shutil.copytree(CAR, copy, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    shutil.copyfile(hp, copy / "hardpoints.csv")
    result = _run(["check", str(copy), "--out", str(tmp_path / "c")], 2)
    assert f"{copy / 'hardpoints.csv'}:{line}: front UCAA: corner LF: the joints" in result.output


def test_pivots_tied_near_one_tube_end_are_refused_too(tmp_path):
    """front LCAA moved 5 mm off the node front LCAF is (tied to a tube whose nearer end is
    that node): the same anchor, refused."""
    ref = load_vehicle(CAR)
    lf = ref.suspension.corner("LF")
    xyz = lf.point("LCAF") / MM + [0.0, 0.0, -5.0]
    row = f"front LCAA,{xyz[0]:.1f},{xyz[1]:.1f},{xyz[2]:.1f},"
    folder = tmp_path / "car"
    shutil.copytree(CAR, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    _table(folder / "hardpoints.csv", rows_out=("front LCAA",), rows_in=(row,))
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    assert "the joints LF.LCA.FLCAF and LF.LCA.FLCAA" in str(err.value)
    assert f"frame node {lf.chassis_nodes['FLCAF']}" in str(err.value)


# --- the table states every layout -----------------------------------------------------------

def _new(tmp_path, hp, name="car"):
    folder = tmp_path / name
    result = _run(["new", str(folder), "--abaqus", str(CAR / "frame.inp"), "--units", "mm",
                   "--hardpoints", str(hp)])
    return folder, result.output


def _ratios(vehicle):
    return {c.name: solve_corner(c).motion_ratio for c in vehicle.suspension.corners}


@pytest.fixture(scope="module")
def example_ratios():
    """The hand-edited example's (push rod on the lower wishbone, rocker on two points;
    pull rod on the upper wishbone, rocker axis a direction): 0.5667 front, 0.8644 rear."""
    ratios = _ratios(load_vehicle(CAR))
    assert ratios["LF"] == pytest.approx(0.5667, abs=1e-4)
    assert ratios["LR"] == pytest.approx(0.8644, abs=1e-4)
    return ratios


STATED = ("front.rod_on,lower_wishbone", "front.rod,push", "rear.rod_on,upper_wishbone",
          "rear.rocker_axis,-1,0,0", "front.tyre_radius_mm,254", "rear.tyre_radius_mm,254")


def test_table_stating_the_rods_on_the_wishbones_gives_the_examples_motion_ratios(
        tmp_path, example_ratios):
    """The table states the layout; new leaves it to the table (suspension.yaml has no
    rod_on), the reader fills it in: the motion ratios of the hand-edited example to 1e-6."""
    folder, output = _new(tmp_path, _table(tmp_path / "hp.csv", settings=STATED))
    spec = yaml.safe_load((folder / "suspension.yaml").read_text())
    assert "rod_on" not in (spec["axles"]["front"].get("layout") or {})
    assert "radius_mm" not in spec["axles"]["front"]["tyre"]
    assert "front.rod_on lower_wishbone: stated in the table (line 5)" in output
    v = load_vehicle(folder)
    assert v.suspension.corner("LF").layout.rod_on == "lower_wishbone"
    assert v.suspension.corner("RR").layout.rod_on == "upper_wishbone"
    assert v.suspension.axles["rear"].tyre.radius == pytest.approx(0.254)
    for name, ratio in _ratios(v).items():
        assert ratio == pytest.approx(example_ratios[name], abs=1e-6), name


def test_new_infers_the_layout_from_the_geometry(tmp_path, example_ratios):
    """No statement: the rod's member is the body its outboard end lies nearest to, the rear
    rocker's axis the normal of its plane, the bar's links on the rockers; written into
    suspension.yaml with a note each, and the example's motion ratios to 1e-6."""
    folder, output = _new(tmp_path, CAR / "hardpoints.csv")
    spec = yaml.safe_load((folder / "suspension.yaml").read_text())["axles"]
    assert spec["front"]["layout"]["rod_on"] == "lower_wishbone"
    assert spec["front"]["layout"]["rod"] == "push"
    assert spec["rear"]["layout"]["rod_on"] == "upper_wishbone"
    assert spec["rear"]["layout"]["rod"] == "pull"
    assert np.allclose(np.abs(spec["rear"]["layout"]["rocker_axis"]), [1, 0, 0])
    assert spec["front"]["anti_roll_bar"]["links_to"] == "rocker"
    assert "PULLROD_UPRIGHT lies 25.0 mm from the lower_wishbone" in output
    assert "# " + "  front.rod_on lower_wishbone" in (folder / "suspension.yaml").read_text()
    for name, ratio in _ratios(load_vehicle(folder)).items():
        assert ratio == pytest.approx(example_ratios[name], abs=1e-6), name


def test_a_stated_layout_overrides_the_inference(tmp_path, example_ratios):
    """F.rod_on,upright (against the geometry's lower wishbone): obeyed; the motion ratio is
    then that of a rod on the upright (3.3 % above the example's on this geometry)."""
    folder, _ = _new(tmp_path, _table(tmp_path / "hp.csv", settings=("F.rod_on,upright",)))
    v = load_vehicle(folder)
    assert v.suspension.corner("LF").layout.rod_on == "upright"
    off = _ratios(v)["LF"] / example_ratios["LF"] - 1
    assert abs(off) > 1e-2, off


def test_direct_acting_t_bar_heave_spring_and_ground_from_the_table(tmp_path):
    """The other layouts: a direct-acting rear spring on the lower wishbone (no rod rows), a
    front T-bar with its links on the rockers, a heave spring on the rockers and the tyre
    radius from GROUND."""
    drop = ("rear pull rod outboard", "rear pull rod inboard", "rear rocker pivot",
            "rear damper rocker", "front ARB bearing")
    hp = _table(tmp_path / "hp.csv", rows_out=drop, rows_in=(
        "rear damper wishbone,216.0,-400.0,-150.0,", "front ARB pivot,1955.8,0.0,-340.0,",
        "front ARB junction,1854.2,0.0,-311.0,", "front heave spring,1854.2,-168.0,-409.1,",
        "rear ground,203.2,-600.0,0.0,"))
    folder, output = _new(tmp_path, hp)
    spec = yaml.safe_load((folder / "suspension.yaml").read_text())["axles"]
    assert spec["rear"]["layout"] == {"spring_on": "lower_wishbone"}
    assert spec["front"]["anti_roll_bar"]["type"] == "T"
    assert spec["front"]["anti_roll_bar"]["links_to"] == "rocker"
    assert spec["front"]["heave_spring"]["on"] == "rocker"
    assert spec["rear"]["tyre"]["radius_mm"] == pytest.approx(254.0)      # 0 - (-254) mm
    v = load_vehicle(folder)
    assert v.suspension.corner("RR").layout.spring_on == "lower_wishbone"
    assert v.suspension.axles["front"].heave_spring is not None
    assert "rear.spring_on lower_wishbone: no rod in the table" in output


def test_yaml_table_states_the_layout_too(tmp_path, example_ratios):
    table = read_hardpoint_table(CAR / "hardpoints.csv")
    points = {f"{c}.{role}": [float(v) / MM for v in p.xyz]
              for (c, role), p in table.points.items()}
    hp = tmp_path / "hp.yaml"
    hp.write_text(yaml.safe_dump({"units": "mm", "max_offset_mm": 25, "axles": {
        "front": {"rod_on": "lower_wishbone"},
        "rear": {"rod_on": "upper_wishbone", "rocker_axis": [-1, 0, 0]}}, "points": points}))
    assert read_hardpoint_table(hp).layout["rear"]["rocker_axis"].value == [-1.0, 0.0, 0.0]
    folder, _ = _new(tmp_path, hp)
    for name, ratio in _ratios(load_vehicle(folder)).items():
        assert ratio == pytest.approx(example_ratios[name], abs=1e-6), name


def test_table_and_suspension_yaml_disagreeing_is_an_error_naming_both(tmp_path):
    folder = tmp_path / "car"
    shutil.copytree(CAR, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    _table(folder / "hardpoints.csv", settings=("front.rod_on,upright",))
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    message = str(err.value)
    assert message.startswith(f"{folder / 'suspension.yaml'}:")
    assert "axles.front.layout.rod_on: is 'lower_wishbone' but the hardpoint table states " \
           f"front.rod_on = 'upright' ({folder / 'hardpoints.csv'}:5)" in message


@pytest.mark.parametrize("row, message", [
    ("front.rod_in,upright", "front.rod_in: unknown layout setting 'rod_in'"),
    ("front.rod_on,rocker", "front.rod_on: must be one of upright, lower_wishbone, "
                            "upper_wishbone, got rocker"),
    ("rear.rocker_axis,1,0", "rear.rocker_axis: a direction needs three numbers"),
    ("rear.rocker_axis,0,0,0", "rear.rocker_axis: a direction [x, y, z] must not be zero"),
    ("front.tyre_radius_mm,x", "front.tyre_radius_mm: not a number: 'x'"),
])
def test_bad_layout_rows_name_file_line_and_field(tmp_path, row, message):
    hp = _table(tmp_path / "hp.csv", settings=(row,))
    with pytest.raises(InputError) as err:
        read_hardpoint_table(hp)
    assert str(err.value).startswith(f"{hp}:5: {message}"), str(err.value)
