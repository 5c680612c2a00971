"""chassisfe against CalculiX on the same tube frames (foundation issue, item 6)."""

import numpy as np
import pytest

from chassisfe.analyses.statics import twist
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.analyses.peer import ccx_free_free, ccx_twist
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.fe.solvers import solve_static
from chassisfe.io.calculix import LoadCase, run_frame
from chassisfe.io.vehicle_folder import load_vehicle

from frames import box_frame
from paths import DATA, EXAMPLE

pytestmark = [pytest.mark.ccx, pytest.mark.slow]


def test_box_frame_free_free_frequencies_within_2_percent(tmp_path):
    frame = box_frame()
    ours = run_free_free(frame, 10).frequencies_hz
    theirs, _ = ccx_free_free(frame, 10, tmp_path, elements_per_member=16)
    assert len(theirs) == 10
    assert ours == pytest.approx(theirs, rel=0.02)


def test_box_frame_static_twist_within_1_percent(tmp_path):
    """Rear ring clamped, a vertical couple on the front ring's bottom corners."""
    frame = box_frame()
    rear = [n for n in frame.names if n.startswith("S0")]
    model = frame_model(frame, MeshOptions())
    for n in rear:
        model.constraints.fix(model.node(n))
    F = np.zeros(model.n_dof)
    F[model.dof("S20", 2)] = 100.0
    F[model.dof("S21", 2)] = -100.0
    u = solve_static(model.stiffness(), F, model.reduction())
    sol = run_frame(tmp_path, frame, clamps={n: range(1, 7) for n in rear},
                    load_cases=[LoadCase("couple", (("S20", 3, 100.0), ("S21", 3, -100.0)))],
                    print_nodes=["S20", "S21", "S22", "S23"])
    table = sol.results.displacements[0]
    for n in ("S20", "S21", "S22", "S23"):
        ours = u[model.dof(n, 0): model.dof(n, 0) + 3]
        theirs = sol.numbers.translation(table, n)
        assert np.linalg.norm(ours - theirs) < 0.01 * np.linalg.norm(theirs)


def test_vehicle_twist_distribution_matches_calculix(tmp_path):
    vehicle = load_vehicle(DATA / "box_vehicle")
    ours = twist.run(vehicle, [100.0, 600.0])
    angles, front, _ = ccx_twist(vehicle, [100.0, 600.0], tmp_path)
    twisted = np.abs(angles[:, -1]) > 1e-6
    assert ours.angle_deg[twisted] == pytest.approx(angles[twisted], rel=0.02)
    assert ours.front_angle_deg == pytest.approx(front, rel=0.02)


def test_example_chassis_through_calculix(tmp_path):
    """Chassis issue, item 6: the example's classified free-free modes and its twist at each
    station within 2 % of CalculiX (B32R x 16 per member)."""
    vehicle = load_vehicle(EXAMPLE)
    study = run_free_free(vehicle, 12)
    theirs, _ = ccx_free_free(vehicle.frame, 12, tmp_path / "modal")
    for kind, (number, freq) in study.first.items():
        assert freq == pytest.approx(theirs[number - 1], rel=0.02), kind
    ours = twist.run(vehicle, [50.0, 600.0])
    angles, front, _ = ccx_twist(vehicle, [50.0, 600.0], tmp_path / "twist")
    twisted = np.abs(angles[:, -1]) > 1e-4
    assert twisted.sum() >= 4
    assert ours.angle_deg[twisted] == pytest.approx(angles[twisted], rel=0.02)
    assert ours.front_angle_deg == pytest.approx(front, rel=0.02)
