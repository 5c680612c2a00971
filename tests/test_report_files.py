"""The report's file pieces without a browser: the mode VTK read back as written (lines, panel
quads, the shape as point data), the ParaView series (.vtu per time, .pvd), the polyline
joining, the frame skeleton of the recorded nodes and the chassis rotation from roll, pitch
and yaw as the histories define them; ``chassisfe report DIR`` rebuilds the page a command
wrote byte for byte and refuses a folder with no results."""

import numpy as np
import pytest
import xarray as xr
from typer.testing import CliRunner

from chassisfe.cli import app

from chassisfe.report.mode_view import chains
from chassisfe.report.playback import _rotation, frame_field, skeleton
from chassisfe.report.vtk import read_vtk, read_vtk_vectors, write_mode_vtk, write_pvd, \
    write_vtu
from paths import DATA


def test_mode_vtk_round_trip(tmp_path):
    xyz = np.array([[0, 0, 0], [1, 0, 0], [1, 1, 0], [0, 1, 0.0]])
    lines = np.array([[0, 1], [1, 2]])
    quads = np.array([[0, 1, 2, 3]])
    shape = np.arange(12.0).reshape(4, 3) / 11
    write_mode_vtk(tmp_path / "m.vtk", xyz, lines, {"mode_shape": shape}, quads, "t")
    back = read_vtk(tmp_path / "m.vtk")
    assert np.allclose(back["xyz"], xyz) and (back["lines"] == lines).all()
    assert (back["quads"] == quads).all()
    assert np.allclose(back["point_vectors"]["mode_shape"], shape)
    assert np.allclose(read_vtk_vectors(tmp_path / "m.vtk", "mode_shape"), shape)


def test_series_files(tmp_path):
    xyz = np.eye(3)
    write_vtu(tmp_path / "c_0000.vtu", xyz, np.array([[0, 1], [1, 2]]),
              {"displacement": 2 * xyz, "elastic": 0 * xyz})
    write_pvd(tmp_path / "c.pvd", [(1.5, "c_0000.vtu")])
    assert 'timestep="1.5"' in (tmp_path / "c.pvd").read_text()
    meshio = pytest.importorskip("meshio")
    mesh = meshio.read(tmp_path / "c_0000.vtu")
    assert np.allclose(mesh.points, xyz)
    assert mesh.cells_dict["line"].tolist() == [[0, 1], [1, 2]]
    assert np.allclose(mesh.point_data["displacement"], 2 * xyz)


def test_chains_draw_every_segment_once():
    segs = np.array([[0, 1], [1, 2], [2, 3], [1, 4], [5, 6], [6, 7], [7, 5]])
    flat = chains(segs)
    drawn = set()
    for run in " ".join(map(str, flat)).split(" -1 "):
        nodes = [int(v) for v in run.split()]
        drawn |= {tuple(sorted(p)) for p in zip(nodes, nodes[1:])}
    assert drawn == {tuple(sorted(s)) for s in segs.tolist()}
    assert flat.count(-1) <= 3                     # joined through the degree-2 nodes


def test_skeleton_joins_recorded_nodes():
    members = [["A", "B"], ["B", "x"], ["x", "C"], ["C", "D"]]
    pairs = skeleton(["A", "B", "C", "D", "x"], members, ["A", "B", "C", "D"])
    assert sorted(map(tuple, pairs.tolist())) == [(0, 1), (2, 3)]
    lone = skeleton(["A", "x", "C"], [["A", "x"], ["x", "C"]], ["A", "C"])
    assert lone.tolist() == [[0, 1]]               # through the unrecorded node


def test_frame_field_draws_members_through_their_middle_node():
    geo = {"frame": {"names": ["A", "B", "C"], "xyz": [[0, 0, 0], [1, 0, 0], [1, 1, 0]],
                     "members": [["A", "B"], ["B", "C"]]}}
    shapes = np.arange(2 * 4 * 3, dtype=float).reshape(2, 4, 3)
    ds = xr.Dataset({"frame_mode_shape": (("mode", "frame_node", "axis"), shapes),
                     "frame_node_xyz": (("frame_node", "axis"),
                                        [[0, 0, 0], [1, 0, 0], [1, 1, 0], [0.5, 0, 0]]),
                     "modal_q": (("time", "mode"), np.ones((3, 2)))},
                    coords={"frame_node": ["A", "B", "C", "A-B:1"]})
    f = frame_field(ds, geo)
    assert f["lines"].tolist() == [[0, 3], [3, 1], [1, 2]]     # A-B through its middle
    assert f["shapes"].shape == (2, 4, 3) and f["q"].shape == (3, 2)
    old = frame_field(ds.drop_vars(["frame_mode_shape", "frame_node_xyz"]), geo)
    assert old["lines"].tolist() == [[0, 1], [1, 2]] and old["shapes"].shape == (0, 3, 3)


def test_rotation_matches_the_history_angles():
    roll, pitch, yaw = 0.1, -0.2, 0.7
    ds = xr.Dataset({"roll": ("time", [roll]), "pitch": ("time", [pitch]),
                     "yaw": ("time", [yaw])})
    R = _rotation(ds)[0]
    assert np.allclose(R @ R.T, np.eye(3))
    # as manoeuvres/runner.py and manoeuvres/connector_turn.py read them back
    assert np.isclose(np.arctan2(R[2, 1], R[2, 2]), roll)
    assert np.isclose(np.arcsin(-R[2, 0]), pitch)
    assert np.isclose(np.arctan2(R[1, 0], R[0, 0]), yaw)


def test_report_command_rebuilds_the_page(tmp_path):
    runner = CliRunner()
    out = tmp_path / "m"
    res = runner.invoke(app, ["modal", str(DATA / "box_vehicle"), "--modes", "6", "--out",
                              str(out)])
    assert res.exit_code == 0, res.output
    first = (out / "report.html").read_bytes()
    assert b"Plotly" in first and b"<script src" not in first      # plotly.js inline
    assert (out / "geometry.json").exists()
    (out / "report.html").unlink()
    res = runner.invoke(app, ["report", str(out)])
    assert res.exit_code == 0, res.output
    assert (out / "report.html").read_bytes() == first
    (tmp_path / "empty").mkdir()
    res = runner.invoke(app, ["report", str(tmp_path / "empty")])
    assert res.exit_code == 2 and "no result files" in res.output
