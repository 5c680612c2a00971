"""The elastic chassis as an exudyn FFRF body against the FE model it comes from.

(i)   rotations condensed out: free-free frequencies equal the 6-DOF lumped-mass FE model;
(ii)  free FFRF body with normal modes: exudyn's linearised frequencies equal the FE ones;
(iii) Craig-Bampton body on grounded springs at the pickups: exudyn against the full FE model
      with the same springs (fe.discrete.SpringBlock, node_a = -1);
(iv)  gravity drop on the springs (generalized-alpha, fixed step): the settled state equals
      the FE static deflection under M g (z down, SAE).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from frames import box_frame

from chassisfe.fe.discrete import PointMassBlock, SpringBlock
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.fe.solvers import solve_modes, solve_static
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.mbd import (GRAVITY_SAE, add_flexible_chassis, condense_rotations,
                           craig_bampton_modes, reduce_chassis)

exu = pytest.importorskip("exudyn")

# multibody (exudyn): the slow lane (python -m pytest -m "not slow" leaves it out)
pytestmark = pytest.mark.slow
import exudyn.itemInterface as eii  # noqa: E402

MESH = MeshOptions(order=1, elements_per_member=4)
BOX_CORNERS = ["S00", "S01", "S20", "S21"]        # z = 0 is the bottom (z down)
BOX_VEHICLE = Path(__file__).parent / "data" / "box_vehicle"


def box_model():
    return frame_model(box_frame(), MESH)


def fe_with_springs(model, names, k_xyz):
    """The FE model plus grounded x, y, z springs at the named nodes."""
    nodes = np.repeat([model.node(n) for n in names], 3)
    model.add_block(SpringBlock(np.full(len(nodes), -1), nodes, np.tile(np.eye(3), (len(names), 1)),
                                np.tile(k_xyz, len(names))))
    return model


def springs_to_ground(mbs, chassis, names, k_xyz, c_xyz=(0.0, 0.0, 0.0)):
    """Cartesian spring-dampers from ground to the named chassis nodes (one marker each)."""
    ground = mbs.AddObject(eii.ObjectGround())
    xyz = chassis.reduction.condensed.xyz
    for name in names:
        mg = mbs.AddMarker(eii.MarkerBodyPosition(bodyNumber=ground,
                                                  localPosition=list(xyz[chassis.mesh_node(name)])))
        mbs.AddObject(eii.ObjectConnectorCartesianSpringDamper(
            markerNumbers=[mg, chassis.position_marker(name)], stiffness=list(k_xyz),
            damping=list(c_xyz)))


def exudyn_frequencies(mbs):
    mbs.Assemble()
    f, _ = mbs.ComputeODE2Eigenvalues(convert2Frequencies=True)
    return np.sort(np.asarray(f))


def test_condensed_free_free_frequencies_equal_6dof_lumped():
    model = box_model()
    cm = condense_rotations(model)
    assert cm.n_dof == 3 * model.n_nodes
    assert np.allclose(cm.M.toarray(), np.diag(cm.M.diagonal()))       # lumped: diagonal
    assert cm.total_mass() == pytest.approx(model.structural_mass(), rel=1e-12)
    fe = solve_modes(model.stiffness(), model.mass(lumped=True), 20,
                     rigid_fields=model.rigid_body_fields())
    w2 = sla.eigh(cm.K, cm.M.toarray(), eigvals_only=True)
    f3 = np.sqrt(np.abs(w2)) / (2 * np.pi)
    assert np.all(f3[:6] < 1e-3 * f3[6])                                 # 6 rigid modes
    assert np.allclose(f3[6:26], fe.frequencies_hz, rtol=1e-8, atol=0)


def test_condensed_expand_recovers_fe_static_rotations():
    """Rotations recovered from the condensed solution equal the 6-DOF static solution."""
    model = fe_with_springs(box_model(), BOX_CORNERS, np.array([1e4, 1e4, 2e4]))
    cm = condense_rotations(model)
    F = model.mass(lumped=True) @ np.tile([0, 0, 9.81, 0, 0, 0], model.n_nodes)
    u6 = solve_static(model.stiffness(), F)
    u3 = np.linalg.solve(cm.K, F.reshape(-1, 6)[cm.nodes, :3].ravel())
    assert np.allclose(cm.expand(u3), u6, rtol=0, atol=1e-9 * np.abs(u6).max())


def test_condensation_refuses_rotary_inertia():
    model = box_model()
    model.add_block(PointMassBlock([model.node("S11")], [5.0], [np.diag([0.1, 0.1, 0.1])]))
    with pytest.raises(ValueError, match="rotary inertia"):
        condense_rotations(model)


def test_free_ffrf_body_reproduces_fe_elastic_frequencies():
    model = box_model()
    red = reduce_chassis(model, None, n_modes=10**6)                    # the full basis
    assert red.basis.n_modes == 3 * model.n_nodes - 6
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    add_flexible_chassis(mbs, red, gravity=(0, 0, 0))
    f = exudyn_frequencies(mbs)
    fe = solve_modes(model.stiffness(), model.mass(lumped=True), 30,
                     rigid_fields=model.rigid_body_fields())
    assert np.all(f[:6] < 1e-6)                                         # free floating frame
    assert np.allclose(f[6:36], fe.frequencies_hz, rtol=1e-9, atol=0)
    assert np.allclose(f[6:], red.basis.frequencies_hz, rtol=1e-9, atol=0)


def test_craig_bampton_basis_is_mass_orthonormal_without_rigid_content():
    cm = condense_rotations(box_model())
    nodes = [cm.labels.index(n) for n in BOX_CORNERS]
    basis = craig_bampton_modes(cm, nodes, 20)
    psi, M = basis.matrix, cm.M
    assert basis.n_modes == 3 * 4 + 20 + 6 - 6
    assert np.allclose(psi.T @ (M @ psi), np.eye(basis.n_modes), atol=1e-10)
    R = cm.rigid_body_fields()
    assert np.abs(R.T @ (M @ psi)).max() < 1e-10 * np.abs(R.T @ (M @ R)).max()
    Kr = psi.T @ cm.K @ psi
    assert np.allclose(Kr, np.diag((2 * np.pi * basis.frequencies_hz) ** 2),
                       atol=1e-8 * np.abs(Kr).max())


def test_craig_bampton_refuses_collinear_interface():
    cm = condense_rotations(box_model())
    with pytest.raises(ValueError, match="collinear"):
        craig_bampton_modes(cm, [cm.labels.index(n) for n in ("S00", "S10", "S20")], 5)


@pytest.mark.parametrize("case", ["box corners", "box vehicle pickups"])
def test_craig_bampton_on_springs_matches_fe_with_springs(case):
    if case == "box corners":
        model, frame = box_model(), box_frame()
        sets = [[n] for n in BOX_CORNERS]
        k_xyz = np.array([1e4, 1e4, 2e4])
        limit = 0.0025                      # measured: 0.17 % worst of the first 12
    else:
        vehicle = load_vehicle(BOX_VEHICLE)
        frame = vehicle.frame
        model = frame_model(frame, MESH)
        sets = [c.pickups for c in vehicle.corners.values()]
        k_xyz = np.array([500.0, 500.0, 1000.0])
        limit = 0.005                       # measured: 0.31 % worst of the first 10
    red = reduce_chassis(model, sets, n_modes=20)
    names = [n for s in sets for n in s]
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    chassis = add_flexible_chassis(mbs, red, gravity=(0, 0, 0))
    springs_to_ground(mbs, chassis, names, k_xyz)
    f = exudyn_frequencies(mbs)
    fe_model = fe_with_springs(frame_model(frame, MESH), names, k_xyz)
    fe = solve_modes(fe_model.stiffness(), fe_model.mass(lumped=True), 12,
                     rigid_fields=fe_model.rigid_body_fields())
    n = 12 if case == "box corners" else 10
    rel = f[:n] / fe.frequencies_hz[:n] - 1
    assert np.all(fe.frequencies_hz[:6] < 0.5 * fe.frequencies_hz[6])  # 6 modes on springs
    assert np.abs(rel[:6]).max() < 1e-6                                 # statically exact
    assert np.abs(rel).max() < limit, rel


def test_rigid_marker_sits_on_its_node_and_refuses_collinear_nodes():
    model = box_model()
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    chassis = add_flexible_chassis(mbs, reduce_chassis(model, [[n] for n in BOX_CORNERS], 5))
    marker = chassis.rigid_marker("S00")
    assert chassis.rigid_marker("S00") == marker                        # cached, not re-added
    mid_rail = chassis.reduction.condensed.labels.index("S00-S10:2")
    assert len(chassis.nearby_nodes(mid_rail)) == 3
    with pytest.raises(ValueError, match="collinear"):
        chassis.rigid_marker("S00-S10:2")
    mbs.Assemble()
    p = mbs.GetMarkerOutput(marker, exu.OutputVariableType.Position)
    assert np.allclose(p, model.xyz[model.node("S00")], atol=1e-12)


def test_gravity_drop_settles_on_fe_static_deflection():
    model = box_model()
    k_xyz, c_xyz = np.array([1e4, 1e4, 2e4]), np.array([150.0, 150.0, 250.0])
    red = reduce_chassis(model, [[n] for n in BOX_CORNERS], n_modes=20)
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    chassis = add_flexible_chassis(mbs, red, gravity=GRAVITY_SAE, stiffness_damping=1e-3)
    springs_to_ground(mbs, chassis, BOX_CORNERS, k_xyz, c_xyz)
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.timeIntegration.endTime = 0.5
    ss.timeIntegration.numberOfSteps = 500                     # h = 1 ms, fixed
    ss.timeIntegration.adaptiveStep = False
    ss.timeIntegration.verboseMode = 0
    ss.timeIntegration.generalizedAlpha.spectralRadius = 0.8
    ss.solution.file.write = False
    ss.linearSolver.solverType = exu.LinearSolverType.EigenSparse
    mbs.SolveDynamic(ss, solverType=exu.DynamicSolverType.GeneralizedAlpha)
    u_mbd = chassis.displacements()

    fe_model = fe_with_springs(box_model(), BOX_CORNERS, k_xyz)
    M = fe_model.mass(lumped=True)
    u_fe = solve_static(fe_model.stiffness(), M @ np.tile([0, 0, GRAVITY_SAE[2], 0, 0, 0],
                                                          model.n_nodes))
    u_fe = u_fe.reshape(-1, 6)[red.condensed.nodes, :3]
    assert u_fe[:, 2].mean() > 1e-3                              # sinks ~1.8 mm along +z (down)
    assert np.abs(u_mbd - u_fe).max() < 1e-4 * np.abs(u_fe).max()   # measured 1.6e-6
    # the elastic part alone (minus the best-fit rigid motion): measured 2.6e-4
    R = red.condensed.rigid_body_fields()
    elastic = [u.ravel() - R @ np.linalg.lstsq(R, u.ravel(), rcond=None)[0] for u in (u_mbd, u_fe)]
    assert np.abs(elastic[0] - elastic[1]).max() < 1e-2 * np.abs(elastic[1]).max()
