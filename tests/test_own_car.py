"""Your own car in: bare frames for every chassis study, hardpoint tables, off-node pickups."""

import json
import shutil
from dataclasses import replace

import numpy as np
import pytest
import yaml
from cli_runner import run_cli as _run

from chassisfe.analyses.statics import twist
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.hardpoint_table import read_hardpoint_table
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.layout import derive_corners, derive_stations
from chassisfe.model.suspension import Attachment, Suspension, hardpoint_name
from paths import DATA, EXAMPLE

BOX = DATA / "box_vehicle"
NODES, LINES = str(BOX / "nodes.inp"), str(BOX / "lines.inp")


def _summary(folder):
    return json.loads((folder / "summary.json").read_text())


# --- bare frames -------------------------------------------------------------------------

def test_derived_layout_is_the_hand_written_one():
    """The rule (model/layout.py) finds the box vehicle's stations and spider pickups."""
    v = load_vehicle(BOX)
    assert derive_stations(v.frame) == v.stations
    derived = derive_corners(v.frame)
    for name, corner in v.corners.items():
        assert set(derived[name].pickups) == set(corner.pickups)
    for name in ("LF", "RF"):   # at the pickups' mean x, as the hand-written front corners
        assert derived[name].wheel_centre[0] == pytest.approx(v.corners[name].wheel_centre[0])


def test_bare_twist_with_stations_file_equals_the_folder(tmp_path):
    spec = yaml.safe_load((BOX / "vehicle.yaml").read_text())
    layout = tmp_path / "stations.yaml"
    layout.write_text(yaml.safe_dump({k: spec[k] for k in ("units", "stations", "corners")}))
    _run(["twist", str(BOX), "--out", str(tmp_path / "a")])
    _run(["twist", "--nodes", NODES, "--lines", LINES, "--units", "in", "--stations",
          str(layout), "--out", str(tmp_path / "b")])
    a, b = _summary(tmp_path / "a"), _summary(tmp_path / "b")
    assert b["stiffness_nm_per_deg"] == pytest.approx(a["stiffness_nm_per_deg"], rel=1e-12)
    assert b["references"]["rigid (spider)"] == pytest.approx(a["references"]["rigid (spider)"],
                                                              rel=1e-12)
    _run(["twist", "--nodes", NODES, "--lines", LINES, "--out", str(tmp_path / "c")])
    c = _summary(tmp_path / "c")     # derived: wheel centres at y = -+0.6 m, same pickups
    assert c["stiffness_nm_per_deg"] == pytest.approx(a["stiffness_nm_per_deg"], rel=0.25)


def test_bare_modal_rigid_is_sqrt10_and_unknown_variant_refused(tmp_path):
    base = ["modal", "--nodes", NODES, "--lines", LINES, "--modes", "6"]
    _run(base + ["--out", str(tmp_path / "b")])
    _run(base + ["--variant", "rigid", "--out", str(tmp_path / "r")])
    fb = np.loadtxt(tmp_path / "b" / "modes.csv", delimiter=",", skiprows=1, usecols=1)
    fr = np.loadtxt(tmp_path / "r" / "modes.csv", delimiter=",", skiprows=1, usecols=1)
    # modes.csv prints 6-7 digits
    assert fr[6:] / fb[6:] == pytest.approx(np.full(6, np.sqrt(10)), rel=2e-5)
    for command in ("modal", "twist", "export-ccx"):
        out = _run([command, "--nodes", NODES, "--lines", LINES, "--variant", "nosuch",
                    "--out", str(tmp_path / "x")], code=2).output.strip()
        assert out == "error: --variant: unknown variant 'nosuch' (have: base, rigid)"


def test_bare_study_strength_export(tmp_path):
    bare = ["--nodes", NODES, "--lines", LINES, "--units", "in"]
    _run(["study", *bare, "--modes", "6", "--out", str(tmp_path / "s")])
    rows = (tmp_path / "s" / "variants.csv").read_text().splitlines()
    assert [r.split(",")[0] for r in rows[1:]] == ["base", "rigid"]
    _run(["export-ccx", *bare, "--out", str(tmp_path / "c")])
    assert "*RIGID BODY" in (tmp_path / "c" / "twist.inp").read_text()
    _run(["strength", *bare, "--out", str(tmp_path / "st")])
    assert (tmp_path / "st" / "summary.json").exists()


def test_folder_without_rigid_still_compares_rigid(tmp_path):
    folder = tmp_path / "car"
    shutil.copytree(BOX, folder)
    spec = yaml.safe_load((folder / "vehicle.yaml").read_text())
    del spec["variants"]
    (folder / "vehicle.yaml").write_text(yaml.safe_dump(spec))
    _run(["twist", str(folder), "--out", str(tmp_path / "t")])
    with_rigid = _run(["twist", str(BOX), "--out", str(tmp_path / "u")])
    assert with_rigid and (_summary(tmp_path / "t")["references"]["rigid (spider)"] ==
                           pytest.approx(_summary(tmp_path / "u")["references"]
                                         ["rigid (spider)"], rel=1e-12))


# --- hardpoint tables --------------------------------------------------------------------

ROLES_OUT = ("UBJ", "LBJ", "PULLROD_UPRIGHT", "PULLROD_ROCKER", "ROCKER_PIVOT", "SPRING_ROCKER",
             "TIE_ROD_UPRIGHT", "TIE_ROD_INNER", "WHEEL_CENTRE")


def _rows(vehicle, corners, names):
    """(name, x, y, z) in mm of the example's hardpoints, ``names(corner, role)``."""
    rows = []
    for c in (vehicle.suspension.corner(n) for n in corners):
        for key, xyz in c.hardpoints.items():
            role = key[1:] if key[1:] in ("UCAF", "UCAA", "LCAF", "LCAA") else key
            rows.append((names(c, role), *(float(v) for v in xyz * 1e3)))
    return rows


def _example_with_table(tmp_path, table_name, text):
    folder = tmp_path / "car"
    shutil.copytree(EXAMPLE, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    spec = yaml.safe_load((folder / "suspension.yaml").read_text())
    for axle in ("front", "rear"):
        spec["axles"][axle]["camber_deg"] = -1
    del spec["corners"]
    spec["hardpoints"] = table_name
    (folder / "suspension.yaml").write_text(yaml.safe_dump(spec))
    (folder / table_name).write_text(text)
    return folder


@pytest.fixture(scope="module")
def example():
    return load_vehicle(EXAMPLE)


def test_mirrored_csv_equals_both_sides_yaml_equals_suspension_yaml(tmp_path, example):
    axle = {"front": "front", "rear": "rear"}
    one = _rows(example, ("LF", "LR"), lambda c, r: f"{axle[c.axle]} {r}")
    csv_text = "units,mm\nname,x,y,z\n" + "".join(f"{n},{x!r},{y!r},{z!r}\n"
                                                  for n, x, y, z in one)
    both = _rows(example, ("LF", "RF", "LR", "RR"), lambda c, r: f"{c.name}.{r}")
    yaml_text = yaml.safe_dump({"units": "mm",
                                "points": {n: [float(x), float(y), float(z)]
                                           for n, x, y, z in both}})
    a = load_vehicle(_example_with_table(tmp_path / "a", "hardpoints.csv", csv_text))
    b = load_vehicle(_example_with_table(tmp_path / "b", "hardpoints.yaml", yaml_text))
    for c in example.suspension.corners:
        ca, cb = a.suspension.corner(c.name), b.suspension.corner(c.name)
        assert dict(ca.chassis_nodes) == dict(cb.chassis_nodes)
        assert {k: v for k, v in c.chassis_nodes.items() if k != "TIE_ROD_INNER" or
                c.axle == "rear"} == dict(ca.chassis_nodes)
        for key, xyz in c.hardpoints.items():
            assert np.allclose(ca.point(key) if key in ca.hardpoints else ca.hardpoints[key],
                               xyz, atol=1e-12)
            assert np.allclose(ca.hardpoints[key], cb.hardpoints[key], atol=1e-12)
        assert ca.camber == pytest.approx(c.camber)


def _offnode(suspension, frame):
    """Every frame-node pickup as a tube tie at that node (xi = 0, no offset)."""
    corners = []
    for c in suspension.corners:
        nodes, att = dict(c.chassis_nodes), {}
        for key, node in list(nodes.items()):
            m = next(m for m in frame.members if node in (m.a, m.b))
            a, b = (m.a, m.b) if m.a == node else (m.b, m.a)
            att[key] = Attachment("tube", a=a, b=b, xi=0.0, distance=0.0)
            del nodes[key]
        corners.append(replace(c, chassis_nodes=nodes, attachments=att))
    return Suspension(suspension.axles, tuple(corners), suspension.rack, suspension.members)


def test_pickup_tied_at_a_node_reproduces_the_frame_node(example):
    """The tie (fe/tie.py, with its rigid offset) of a pickup lying at a frame node gives the
    frame-node model's twist through the suspension to round-off."""
    v = example.without_occupants()
    tied = replace(v, suspension=_offnode(v.suspension, v.frame))
    mesh = MeshOptions(order=1, elements_per_member=2)
    a = twist.run(v, [600.0], "connectors", mesh)
    b = twist.run(tied, [600.0], "connectors", mesh)
    assert b.stiffness_nm_per_deg == pytest.approx(a.stiffness_nm_per_deg, rel=1e-9)
    assert b.wheel_stiffness_nm_per_deg == pytest.approx(a.wheel_stiffness_nm_per_deg, rel=1e-9)


def test_pickup_off_the_tube_is_tied_with_its_offset(tmp_path, example):
    """A pickup 10 mm off the tube: tied (bracket-free) with a 10 mm rigid offset; the same
    pickup on a bracket to that tube's end node is the same point, another attachment."""
    c = example.suspension.corner("LF")
    node = c.chassis_nodes["FUCAF"]
    p = example.frame.position(node) * 1e3 + np.array([0.0, 0.0, -10.0])
    one = [r for r in _rows(example, ("LF", "LR"), lambda c, r: f"{c.axle} {r}")]
    text = "units,mm\nname,x,y,z,attach\n"
    for n, x, y, z in one:
        if n == "front UCAF":
            x, y, z = (float(v) for v in p)
        text += f"{n},{x!r},{y!r},{z!r},\n"
    v = load_vehicle(_example_with_table(tmp_path, "hp.csv", text))
    lf = v.suspension.corner("LF")
    assert "FUCAF" not in lf.chassis_nodes
    how = lf.attachments["FUCAF"]
    assert how.kind == "tube" and how.distance == pytest.approx(0.010, abs=2e-3)
    assert lf.attachment("UCAF").startswith("tied to tube")
    result = twist.run(v.without_occupants(), [600.0], "connectors",
                       MeshOptions(order=1, elements_per_member=2))
    assert result.stiffness_nm_per_deg > 0


BAD = [
    ("units,mm\nname,x,y,z\nfront upper wishbone middle,1,2,3\n", 3, "unknown hardpoint name"),
    ("name,x,y,z\nfront.UBJ,1,2,3\n", 1, "the unit is not given"),
    ("units,mm\nname,x,y,z\nfront.UBJ,1,-2,3\nLF.UBJ,1,-2,3\n", 4, "given twice"),
    ("units,mm\nname,x,y,z\nfront.UBJ,1,-2,x\n", 3, "not a number"),
]


@pytest.mark.parametrize("text, line, message", BAD)
def test_bad_tables_are_one_line_errors(tmp_path, text, line, message):
    path = tmp_path / "hp.csv"
    path.write_text(text)
    with pytest.raises(InputError) as err:
        read_hardpoint_table(path)
    assert str(err.value).startswith(f"{path}:{line}: ") and message in str(err.value)


def test_missing_point_and_far_pickup(tmp_path, example):
    rows = _rows(example, ("LF", "LR"), lambda c, r: f"{c.axle} {r}")
    text = "units,mm\nname,x,y,z\n" + "".join(f"{n},{x!r},{y!r},{z!r}\n" for n, x, y, z in rows
                                              if n != "rear LBJ")
    with pytest.raises(InputError, match=r"hp.csv: LR.LBJ: corner LR lacks LBJ"):
        load_vehicle(_example_with_table(tmp_path / "a", "hp.csv", text))
    far = [(n, x, y - 80.0 if n == "front LCAF" else y, z) for n, x, y, z in rows]
    text = "units,mm\nname,x,y,z\n" + "".join(f"{n},{x!r},{y!r},{z!r}\n" for n, x, y, z in far)
    line = 3 + [r[0] for r in far].index("front LCAF")
    with pytest.raises(InputError) as err:
        load_vehicle(_example_with_table(tmp_path / "b", "hp.csv", text))
    assert f"hp.csv:{line}: front LCAF: LF LCAF is" in str(err.value)
    assert "more than max_offset_mm = 25" in str(err.value)


def test_names_map_to_roles():
    from chassisfe.io.hardpoint_table import parse_name
    assert parse_name("FUCAF1", "f", 1, "n") == (["LF"], "UCAF", False)
    assert parse_name("front push-rod outboard", "f", 1, "n") == (["LF", "RF"],
                                                                    "PULLROD_UPRIGHT", True)
    assert parse_name("RR.wheel center", "f", 1, "n") == (["RR"], "WHEEL_CENTRE", False)
    assert hardpoint_name("rear", "UCAF") == "RUCAF"


def test_check_writes_picture_and_pickup_table(tmp_path, example):
    c = example.suspension.corner("LF")
    p = example.frame.position(c.chassis_nodes["FUCAF"]) * 1e3 + np.array([0.0, 0.0, -10.0])
    rows = _rows(example, ("LF", "LR"), lambda c, r: f"{c.axle} {r}")
    text = "units,mm\nname,x,y,z,attach\n" + "".join(
        f"{n},{x!r},{y!r},{z!r},{'FLCAF1' if n == 'front UCAA' else ''}\n" if n != "front UCAF"
        else f"{n},{float(p[0])!r},{float(p[1])!r},{float(p[2])!r},\n" for n, x, y, z in rows)
    folder = _example_with_table(tmp_path, "hp.csv", text)
    _run(["check", str(folder), "--out", str(tmp_path / "c")])
    for name in ("picture.png", "picture.vtk", "pickups.csv", "pickups.md"):
        assert (tmp_path / "c" / name).exists()
    table = {(r.split(",")[0], r.split(",")[1]): r for r in
             (tmp_path / "c" / "pickups.csv").read_text().splitlines()}
    assert "tied to tube" in table[("LF", "FUCAF")] and "tied to tube" in table[("RF", "FUCAF")]
    # (bracketed to another node than the one front UCAF holds on to: both pivots of one
    # wishbone on one node are refused, tests/test_hardpoint_layouts.py); mirrored to RF
    assert "rigid bracket to node FLCAF1" in table[("LF", "FUCAA")]
    assert "rigid bracket to node FLCAF2" in table[("RF", "FUCAA")]
    assert "frame node FLCAF1" in table[("LF", "FLCAF")]
    assert "on the rack" in table[("LF", "TIE_ROD_INNER")]
