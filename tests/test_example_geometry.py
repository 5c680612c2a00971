"""The bundled example vehicle examples/fsae2012: its files are what generate.py writes, and its
frame is a sound, symmetric FSAE-like space frame of plausible mass.

The Appendix B files are parsed here with a few lines of independent code (not chassisfe's
reader), so the mass and connectivity checks do not rest on the code they help to test.
"""

from __future__ import annotations

import importlib.util
import math
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "fsae2012"
GENERATED = ("nodes.inp", "lines.inp", "vehicle.yaml", "suspension.yaml", "occupants.yaml",
             "nodes_semimonocoque.inp", "lines_semimonocoque.inp")
FRAMES = {"base": ("nodes.inp", "lines.inp"),          # the Base steel frame (3.2.1)
          "semimonocoque": ("nodes_semimonocoque.inp", "lines_semimonocoque.inp")}  # 3.3.2
STEEL_RHO = 7860.0          # kg/m^3, thesis Table A.3
INCH = 0.0254


def _generator():
    spec = importlib.util.spec_from_file_location("fsae2012_generate", EXAMPLE / "generate.py")
    module = importlib.util.module_from_spec(spec)
    sys.modules[spec.name] = module
    spec.loader.exec_module(module)
    return module


def _read_nodes(path: Path) -> dict[str, np.ndarray]:
    """Independent reader of Fig. B.1: '** ..., name=SET' then 'x, y, z' rows SET1, SET2..."""
    nodes, current, count = {}, None, 0
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        if line.startswith("**"):
            m = re.search(r"name=(\w+)\s*$", line)
            if m:
                current, count = m.group(1), 0
            continue
        count += 1
        nodes[f"{current}{count}"] = np.array([float(v) for v in line.split(",")])
    return nodes


def _read_lines(path: Path) -> list[tuple[str, str, str, str]]:
    """Independent reader of Fig. B.2: rows 'SET,i,SET,j,KEY' under '** ..., name=GROUP'."""
    members, group = [], None
    for line in path.read_text().splitlines():
        line = line.strip()
        if not line:
            continue
        if line.startswith("**"):
            m = re.search(r"name=(\w+)\s*$", line)
            if m:
                group = m.group(1)
            continue
        sa, ia, sb, ib, key = (p.strip() for p in line.split(","))
        members.append((f"{sa}{ia}", f"{sb}{ib}", key, group))
    return members


@pytest.fixture(scope="module", params=list(FRAMES))
def frame(request):
    """(nodes, members) of each geometry in the folder: the base frame and the
    semi-monocoque variant's own node and line files."""
    node_file, line_file = FRAMES[request.param]
    return _read_nodes(EXAMPLE / node_file), _read_lines(EXAMPLE / line_file), request.param


@pytest.fixture(scope="module")
def nodes(frame):
    return frame[0]


@pytest.fixture(scope="module")
def members(frame):
    return frame[1]


@pytest.fixture(scope="module")
def vehicle_spec():
    return yaml.safe_load((EXAMPLE / "vehicle.yaml").read_text())


@pytest.fixture(scope="module")
def suspension_spec():
    return yaml.safe_load((EXAMPLE / "suspension.yaml").read_text())


def test_committed_files_equal_a_fresh_generation(tmp_path):
    run = subprocess.run([sys.executable, str(EXAMPLE / "generate.py"), "--out", str(tmp_path)],
                         capture_output=True, text=True, check=True)
    assert "tube mass" in run.stdout
    for name in GENERATED:
        assert (tmp_path / name).read_text() == (EXAMPLE / name).read_text(), (
            f"{name} differs from a fresh run of generate.py: regenerate the example")


def test_generation_is_deterministic(tmp_path):
    gen = _generator()
    first = gen.generate(gen.Params(), tmp_path / "a")
    second = gen.generate(gen.Params(), tmp_path / "b")
    assert first == second


def _tube_area_m2(key: str) -> float:
    od, wall = int(key[:-3]) / 1000 * INCH, int(key[-3:]) / 1000 * INCH
    return math.pi / 4 * (od**2 - (od - 2 * wall) ** 2)


def test_tube_mass_is_that_of_an_fsae_steel_frame(frame):
    nodes, members, name = frame
    mass = sum(STEEL_RHO * _tube_area_m2(key) * np.linalg.norm(nodes[b] - nodes[a]) * INCH
               for a, b, key, _ in members)
    assert 22.0 <= mass <= 30.0, mass
    # chassisfe's reader and Frame.tube_mass agree with this independent sum
    from chassisfe.io.vehicle_folder import load_vehicle

    vehicle = load_vehicle(EXAMPLE)
    loaded = vehicle.frame if name == "base" else vehicle.variants[name].frame
    assert loaded.tube_mass() == pytest.approx(mass, rel=1e-9)


def test_tube_sizes_follow_the_fsae_rules(frame):
    _, members, name = frame
    by_group = {}
    for _, _, key, group in members:
        by_group.setdefault(group, set()).add(key)
    # 2012 FSAE rule B3.3.1: hoops and shoulder bar 1.0 x 0.095, side impact and front bulkhead
    # and roll hoop bracing 1.0 x 0.065, bulkhead support and main hoop bracing supports 1.0 x 0.049
    rules = {"FH": "1000095", "MH": "1000095", "MH_SHOULDER": "1000095",
             "SIM_UPPER": "1000065", "SIM_LOWER": "1000065", "SIM_DIAG": "1000065",
             "FB": "1000065", "FH_BRACE": "1000065", "MH_BRACE": "1000065",
             "FBHS_UPPER": "1000049", "FBHS_LOWER": "1000049", "MHBS": "1000049"}
    if name == "base":
        rules["FBHS_DIAG"] = "1000049"
    else:   # thesis 3.3.2: the suspension bulkhead has the front bulkhead's section
        rules["SB"] = "1000065"
    for group, key in rules.items():
        assert by_group[group] == {key}, (group, by_group[group])


def test_every_member_names_existing_distinct_nodes(nodes, members):
    seen = set()
    for a, b, key, group in members:
        assert a in nodes and b in nodes, (a, b, group)
        assert np.linalg.norm(nodes[b] - nodes[a]) > 0.1, (a, b)   # no zero-length members
        pair = frozenset((a, b))
        assert pair not in seen, f"member {a}-{b} given twice"
        seen.add(pair)
        assert re.fullmatch(r"\d{4,}", key)


def test_no_coincident_nodes_and_every_node_used(nodes, members):
    names = list(nodes)
    xyz = np.array([nodes[n] for n in names])
    d = np.linalg.norm(xyz[:, None] - xyz[None], axis=2) + np.eye(len(xyz)) * 1e9
    i, j = np.unravel_index(np.argmin(d), d.shape)
    assert d[i, j] > 0.5, f"{names[i]} and {names[j]} are only {d[i, j]:.3g} in apart"
    used = {n for a, b, _, _ in members for n in (a, b)}
    assert used == set(names), set(names) - used


def test_frame_is_one_connected_structure(nodes, members):
    neighbours = {n: set() for n in nodes}
    for a, b, _, _ in members:
        neighbours[a].add(b)
        neighbours[b].add(a)
    seen, todo = set(), [next(iter(nodes))]
    while todo:
        n = todo.pop()
        if n not in seen:
            seen.add(n)
            todo.extend(neighbours[n] - seen)
    assert seen == set(nodes)


def test_nodes_and_members_are_left_right_symmetric(nodes, members):
    def mirror(v):
        return (round(v[0], 4), round(-v[1], 4), round(v[2], 4))

    where = {(round(v[0], 4), round(v[1], 4), round(v[2], 4)): n for n, v in nodes.items()}
    twin = {n: where.get(mirror(v)) for n, v in nodes.items()}
    assert all(twin.values()), [n for n, t in twin.items() if t is None]
    pairs = {frozenset((a, b)) for a, b, _, _ in members}
    for a, b, key, group in members:
        assert frozenset((twin[a], twin[b])) in pairs, f"{a}-{b} ({group}) has no mirror"
    # sets of pairs hold the left node (y < 0) first, its mirror image next
    for name, v in nodes.items():
        if abs(v[1]) > 1e-9:
            row = int(re.search(r"\d+$", name).group())
            assert (v[1] < 0) == (row % 2 == 1), name
            other = name[: -len(str(row))] + str(row + 1 if row % 2 else row - 1)
            assert twin[name] == other, (name, twin[name])


def test_whole_frame_lies_above_the_ground(nodes):
    z = np.array([v[2] for v in nodes.values()])
    assert np.all(z < 0)             # z down, ground at z = 0
    x = np.array([v[0] for v in nodes.values()])
    assert 78 <= np.ptp(x) <= 91     # 2.0-2.3 m frame


def test_every_named_pickup_and_station_is_a_node(nodes, vehicle_spec, suspension_spec):
    names = []
    for s in vehicle_spec["stations"]:
        names += [s["left"], s["right"]]
    for corner in vehicle_spec["corners"].values():
        names += corner["pickups"]
    for corner in suspension_spec["corners"].values():
        names += [v for v in corner["hardpoints"].values() if isinstance(v, str)]
    names += suspension_spec["rack"]["mounts"]
    missing = sorted(set(names) - set(nodes))
    assert not missing, missing


def test_stations_are_bottom_rail_pairs_front_to_rear(nodes, vehicle_spec):
    xs = []
    for s in vehicle_spec["stations"]:
        left, right = nodes[s["left"]], nodes[s["right"]]
        assert left[1] < 0 < right[1]
        assert left[0] == right[0] and left[2] == right[2] and left[1] == -right[1]
        xs.append(left[0])
    assert 6 <= len(xs) <= 9 and xs == sorted(xs, reverse=True)


def test_corners_pickups_and_mirror_images(nodes, vehicle_spec, suspension_spec):
    corners = suspension_spec["corners"]
    assert set(corners) == {"LF", "RF", "LR", "RR"} == set(vehicle_spec["corners"])
    for left, right in (("LF", "RF"), ("LR", "RR")):
        hl, hr = corners[left]["hardpoints"], corners[right]["hardpoints"]
        assert hl.keys() == hr.keys()
        for key in hl:
            pl = nodes[hl[key]] if isinstance(hl[key], str) else np.array(hl[key])
            pr = nodes[hr[key]] if isinstance(hr[key], str) else np.array(hr[key])
            assert pl[1] < 0 < pr[1] and np.allclose(pl * [1, -1, 1], pr), (left, key)
        # the corner's pickups for the rigid spider are its chassis hardpoints
        chassis = {v for v in hl.values() if isinstance(v, str)}
        assert chassis <= set(vehicle_spec["corners"][left]["pickups"])
    for name in ("LR", "RR"):   # the rear toe rod shares the upper aft mount (3.5.1)
        hp = corners[name]["hardpoints"]
        assert hp["TIE_ROD_INNER"] == hp["RUCAA"]


def test_folder_loads_and_motion_ratio_is_near_the_design_goal():
    from chassisfe.kinematics.corner import sweep_corner
    from chassisfe.io.vehicle_folder import load_vehicle

    suspension = load_vehicle(EXAMPLE).require_suspension()
    for corner in suspension.corners:
        table = sweep_corner(corner, np.linspace(0.0, 0.0254, 5))   # 25.4 mm bump (4.1)
        assert table.secant_motion_ratio() == pytest.approx(0.80, abs=0.01), corner.name
        assert np.ptp(table.motion_ratio) < 0.05                 # nearly constant
        assert np.max(np.abs(np.degrees(table.toe))) < 0.05       # ~no bump steer


def test_moving_the_front_hoop_is_one_number(tmp_path):
    gen = _generator()
    files = gen.generate(gen.Params(fh_x=55.0), tmp_path)
    moved = _read_nodes(tmp_path / "nodes.inp")
    fh = [v for n, v in moved.items() if re.fullmatch(r"FH\d+", n)]
    assert fh and all(v[0] == 55.0 for v in fh)
    base = _read_nodes(EXAMPLE / "nodes.inp")
    assert np.allclose(moved["FB1"], base["FB1"]) and np.allclose(moved["MH1"], base["MH1"])
    assert "FH,1" in files["lines.inp"]
    with pytest.raises(ValueError):
        gen.Params(fh_x=62.0).check()   # the hoop cannot pass the front suspension bay


def test_semimonocoque_keeps_the_pickups_stations_and_the_frame_aft_of_the_front_hoop(
        vehicle_spec, suspension_spec):
    """The Semi-monocoque's own geometry (3.3.2) redesigns only the structure forward of the
    front hoop: the stations and every suspension pickup keep their Base positions (the
    suspension is shared), and aft of the front hoop nodes and members are the Base's."""
    base, semi = _read_nodes(EXAMPLE / "nodes.inp"), _read_nodes(EXAMPLE / FRAMES[
        "semimonocoque"][0])
    names = [n for s in vehicle_spec["stations"] for n in (s["left"], s["right"])]
    names += [p for c in vehicle_spec["corners"].values() for p in c["pickups"]]
    names += [v for c in suspension_spec["corners"].values()
              for v in c["hardpoints"].values() if isinstance(v, str)]
    for name in names:
        assert np.array_equal(base[name], semi[name]), name
    fh_x = base["FH1"][0]

    def aft(nodes, members):
        points = {tuple(v) for v in nodes.values() if v[0] <= fh_x}
        tubes = {(frozenset((tuple(nodes[a]), tuple(nodes[b]))), key, group)
                 for a, b, key, group in members
                 if nodes[a][0] <= fh_x and nodes[b][0] <= fh_x}
        return points, tubes

    assert aft(base, _read_lines(EXAMPLE / "lines.inp")) == aft(
        semi, _read_lines(EXAMPLE / FRAMES["semimonocoque"][1]))


def _crosses(p0, p1, quad) -> bool:
    """Whether the segment p0-p1 passes through the flat convex quad (4, 3)."""
    n = np.cross(quad[2] - quad[0], quad[3] - quad[1])
    s0, s1 = (p0 - quad[0]) @ n, (p1 - quad[0]) @ n
    if s0 * s1 > 0:
        return False
    x = p0 + s0 / (s0 - s1) * (p1 - p0)
    turns = [np.cross(quad[(k + 1) % 4] - quad[k], x - quad[k]) @ n for k in range(4)]
    return all(t > 0 for t in turns) or all(t < 0 for t in turns)


def test_semimonocoque_side_panels_leave_the_tie_rods_room(vehicle_spec, suspension_spec):
    """Thesis 3.3.2: the front's open areas are closed "except for the small area to allow
    for the tie rods to pass": no panel of the variant lies across a tie rod, at ride height
    or with the wheel 1 in up or down."""
    semi = _read_nodes(EXAMPLE / FRAMES["semimonocoque"][0])
    variant = vehicle_spec["variants"]["semimonocoque"]
    quads = []
    for name in variant["panels"]:
        panel = vehicle_spec["panels"][name]
        if "outline" in panel:
            strips = [panel["outline"]]
        else:
            a, b = panel["loft"]["from"], panel["loft"]["to"]
            strips = [(a[k], a[k + 1], b[k + 1], b[k]) for k in range(len(a) - 1)]
        quads += [(name, np.array([semi[n] for n in s])) for s in strips]
    for corner in ("LF", "RF"):
        hp = suspension_spec["corners"][corner]["hardpoints"]
        inner, outer = np.array(hp["TIE_ROD_INNER"]), np.array(hp["TIE_ROD_UPRIGHT"])
        for bump in (-1.0, 0.0, 1.0):
            moved = outer + [0.0, 0.0, -bump]
            hit = [name for name, q in quads if _crosses(inner, moved, q)]
            assert not hit, (corner, bump, hit)
