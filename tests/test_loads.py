"""Design load cases (issue: critical manoeuvres and design load cases): inertia relief against
closed forms and determinate supports, the quasi-static states against rigid-body statics, the
load cases reproducing the chassis's state, and loadcases.yaml."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.loads import chassis_loads, quasi_static
from chassisfe.assembly.chassis import build_chassis
from chassisfe.assembly.loads import load_vector
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.inertia_relief import inertia_relief
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.fe.solvers import solve_static
from chassisfe.io.loadcases_file import loadcases_text, parse_loadcases
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.frame import Frame, Member
from chassisfe.model.loadcases import G, AccelerationState, LoadCase
from chassisfe.model.materials import STEEL
from chassisfe.model.sections import BeamSection
from paths import EXAMPLE

COARSE = MeshOptions(order=1, elements_per_member=2)
TUBE = BeamSection.tube("t", 0.0254, 0.0016)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def states():
    return (AccelerationState("bump", nz=3.0), AccelerationState("braking", ax=-2.0 * G),
            AccelerationState("corner", ay=1.5 * G),
            AccelerationState("braking in a turn", ax=-1.0 * G, ay=1.0 * G, nz=1.2))


@pytest.fixture(scope="module")
def result(vehicle, states):
    return quasi_static.run(vehicle, states, COARSE)


def _bar(n=40, length=2.0):
    """A free straight steel tube along x: one member meshed in ``n`` 2-node beams."""
    frame = Frame(("N0", "N40"), np.array([[0.0, 0.0, 0.0], [length, 0.0, 0.0]]),
                  (Member("N0", "N40", TUBE.key, "bar"),), {TUBE.key: TUBE},
                  {STEEL.name: STEEL}, STEEL.name)
    return frame_model(frame, MeshOptions(order=1, elements_per_member=n))


def test_inertia_relief_of_a_free_bar_pulled_at_one_end():
    """A free bar of length L pulled by P at x = L accelerates at P / m and carries
    N(x) = P x / L: the end-to-end stretch is P L / (2 E A) (exact for linear elements with
    the consistent load of the uniform inertia)."""
    model, P, L = _bar(), 1000.0, 2.0
    F = np.zeros(model.n_dof)
    F[6 * model.node("N40")] = P
    M = model.mass()
    sol = inertia_relief(model.stiffness(), M, F, model.reduction(), model.rigid_body_fields())
    mass = TUBE.area * STEEL.rho * L
    assert sol.acceleration[0] == pytest.approx(P / mass, rel=1e-9)
    stretch = sol.u[6 * model.node("N40")] - sol.u[0]
    assert stretch == pytest.approx(P * L / (2 * STEEL.E * TUBE.area), rel=1e-9)
    R = model.rigid_body_fields()
    assert np.abs(R.T @ (M @ sol.u)).max() < 1e-12 * np.abs(sol.u).max()   # no rigid part


def test_inertia_relief_equals_determinate_supports_that_carry_nothing(vehicle):
    """A balanced load on the chassis: inertia relief and 3-2-1 supports give the same
    deformation (up to rigid motion), and the supports' reactions vanish."""
    chassis = build_chassis(vehicle, COARSE)
    m = chassis.model
    a, b = m.node("FB1"), m.node("FB2")
    c1, c2 = m.node("RB1"), m.node("RB2")
    F = np.zeros(m.n_dof)
    F[6 * a + 2], F[6 * b + 2] = 500.0, -500.0          # a twisting couple at the front
    ratio = (m.xyz[b, 1] - m.xyz[a, 1]) / (m.xyz[c2, 1] - m.xyz[c1, 1])
    F[6 * c1 + 2], F[6 * c2 + 2] = -500.0 * ratio, 500.0 * ratio   # and its reaction
    K, M = m.stiffness(), m.mass()
    sol = inertia_relief(K, M, F, m.reduction(), m.rigid_body_fields(m.centre_of_mass()))
    assert np.abs(sol.acceleration).max() < 1e-9
    supported = m.copy()
    p, q, r = (supported.node(n) for n in ("RB1", "RB2", "FB1"))
    supported.constraints.fix(p, [0, 1, 2])
    supported.constraints.fix(q, [0, 2])
    supported.constraints.fix(r, [2])
    u = solve_static(K, F, supported.reduction())
    R = m.rigid_body_fields(m.centre_of_mass())
    u = u - R @ np.linalg.solve(R.T @ M @ R, R.T @ (M @ u))
    assert np.abs(u - sol.u).max() < 1e-9 * np.abs(sol.u).max()
    reaction = K @ u - F
    for node, dofs in ((p, [0, 1, 2]), (q, [0, 2]), (r, [2])):
        assert np.abs(reaction[6 * node + np.array(dofs)]).max() < 1e-6 * 500.0


def test_quasi_static_wheel_loads_obey_rigid_body_statics(result, states):
    """Moment equilibrium about the ground (linear FE: in the reference geometry) at the real
    contact points: sum Fz = n_z m g, sum x_i Fz_i = m (n_z g x_c - a_x h) - a_x S,
    sum y_i Fz_i = m (n_z g y_c - a_y h) - a_y S, h the centre of mass's height above the
    ground, S = sum I_s / r the wheels' spin inertia over their radius (the gyroscopic roll
    moment and the spin's pitch moment, analyses/loads/quasi_static.py), less the d'Alembert forces
    of
    the yaw acceleration alpha that the aligning moments leave (-alpha M r_yaw, their moment
    about the ground below the centre of mass M_x added, M_y taken away); the tyres take
    m (a_x, a_y)."""
    m, c = result.mass_kg, result.centre_of_mass
    model = quasi_static.state_model(load_vehicle(EXAMPLE), COARSE).model
    yaw_load = -model.mass() @ model.rigid_body_fields(about=c)[:, 5]    # per rad/s^2
    vm_ground = _ground_points()
    axles = load_vehicle(EXAMPLE).require_suspension().axles
    spin = sum(axles[a].spin_inertia() / axles[a].tyre.radius for a in ("front", "rear")) * 2
    assert spin == pytest.approx(4 * 7 * 0.7 ** 2 * 0.254, rel=1e-12)   # 7 kg wheels, r 254 mm
    for case, s in zip(result.cases, states):
        fz = np.array([case.wheel_load[k] for k in vm_ground])
        xy = np.array([vm_ground[k] for k in vm_ground])
        h = xy[:, 2].mean() - c[2]
        scale = s.nz * m * G
        assert fz.sum() == pytest.approx(scale, rel=1e-9)
        tyre = np.array([case.tyre_force[k] for k in vm_ground])
        arm = xy[:, 2] - c[2]        # each tyre's in-plane force at its own contact's height
        ground = np.array([c[0], c[1], xy[:, 2].mean()])
        yaw = case.inplane_acceleration[2] * (
            model.rigid_body_fields(about=ground)[:, 3:5].T @ yaw_load)
        assert fz @ xy[:, 0] == pytest.approx(m * s.nz * G * c[0] - tyre[:, 0] @ arm
                                              - s.ax * spin - yaw[1], abs=1e-6 * scale)
        assert fz @ xy[:, 1] == pytest.approx(m * s.nz * G * c[1] - tyre[:, 1] @ arm
                                              - s.ay * spin + yaw[0], abs=1e-6 * scale)
        assert abs(arm.mean() - h) < 0.01 * h
        assert tyre[:, :2].sum(axis=0) == pytest.approx([m * s.ax, m * s.ay], abs=1e-9 * scale)
        assert case.stray_n < 1e-6 * max(np.linalg.norm(v[:3]) for v in
                                         case.load_case.loads.values())


def _ground_points():
    """The contact patches' reference positions: below the wheel centres by the tyre radius."""
    s = load_vehicle(EXAMPLE).require_suspension()
    return {c.name: c.point("WHEEL_CENTRE") + [0.0, 0.0, s.axles[c.axle].tyre.radius]
            for c in s.corners}


def test_load_cases_reproduce_the_chassis_state(vehicle, result):
    """The loads recovered on the chassis, applied to the bare chassis by inertia relief, give
    the chassis's deformation in the vehicle model (up to rigid motion) and balance."""
    cases = [c.load_case for c in result.cases]
    response = chassis_loads.run(vehicle, cases, COARSE)
    m = response.chassis.model
    K, M = m.stiffness(), m.mass()
    R = m.rigid_body_fields(m.centre_of_mass())
    for j, case in enumerate(result.cases):
        u = case.displacement[:m.n_dof]
        u = u - R @ np.linalg.solve(R.T @ M @ R, R.T @ (M @ u))
        d = response.u[:, j] - u
        assert np.sqrt(d @ K @ d / (u @ K @ u)) < 1e-6
    assert response.force_unbalance.max() < 1e-8 and response.moment_unbalance.max() < 1e-8
    assert np.all(response.energy_j > 0)


def test_loadcases_file_round_trip_and_errors(result):
    cases = [c.load_case for c in result.cases]
    back = parse_loadcases(loadcases_text(cases))
    assert [c.name for c in back] == [c.name for c in cases]
    for a, b in zip(cases, back):
        assert set(a.loads) == set(b.loads)
        for n in a.loads:
            np.testing.assert_allclose(a.loads[n], b.loads[n], rtol=1e-8, atol=1e-6)
        np.testing.assert_allclose(a.acceleration, b.acceleration, rtol=1e-8, atol=1e-12)
    one = LoadCase("hand", {"FB1": (0.0, 0.0, 100.0)})
    assert parse_loadcases(loadcases_text([one]))[0].loads["FB1"] == (0, 0, 100, 0, 0, 0)
    for text, where, message in (
            ("units: SI\nload_cases:\n- name: a\n  loads: {FB1: [1, 2]}\n", ":4:", "3 or 6"),
            ("units: SI\nload_cases:\n- name: a\n  load: {}\n", ":4:", "unknown key"),
            ("units: mm\nload_cases: []\n", ":1:", "units must be SI"),
            ("units: SI\nload_cases:\n- name: a\n- name: a\n", ":4:", "appears twice"),
            ("units: SI\nload_cases:\n- name: a\n  loads: {XX: [1, 2, 3]}\n", ":4:",
             "not a chassis node")):
        with pytest.raises(InputError) as info:
            parse_loadcases(text, "l.yaml", nodes=["FB1"])
        s = str(info.value)
        assert s.startswith("l.yaml" + where) and message in s and "\n" not in s


def test_hand_written_case_on_the_chassis_is_balanced_by_its_inertia(vehicle):
    """A single unbalanced force on a node: inertia relief accelerates the chassis by F/m."""
    chassis = build_chassis(vehicle, COARSE)
    case = LoadCase("push", {"FB1": (100.0, 0.0, 0.0)}, gravity=(0.0, 0.0, 0.0))
    r = chassis_loads.solve(chassis, [case])
    assert r.acceleration[0, 0] == pytest.approx(100.0 / chassis.mass_kg, rel=1e-6)
    F = load_vector(chassis.model, case, chassis.model.centre_of_mass())
    assert F.reshape(-1, 6)[:, 0].sum() == pytest.approx(100.0)


def test_cli_loads_writes_the_load_cases(tmp_path):
    out = tmp_path / "loads"
    res = CliRunner().invoke(app, ["loads", str(EXAMPLE), "--order", "1", "--elements", "2",
                                   "--state", "kerb:0,0.5,2.5", "--state", "stop:-1.5,0,1",
                                   "--out", str(out)])
    assert res.exit_code == 0, res.output
    for f in ("loadcases.yaml", "envelope.csv", "envelope.md", "ranking.csv", "wheel_loads.csv",
              "envelope.png", "summary.json"):
        assert (out / f).exists(), f
    cases = parse_loadcases((out / "loadcases.yaml").read_text())
    assert [c.name for c in cases] == ["kerb", "stop"]
    bad = CliRunner().invoke(app, ["loads", str(EXAMPLE), "--state", "kerb:0,x,1", "--out",
                                   str(tmp_path / "no")])
    assert bad.exit_code == 2 and not (tmp_path / "no").exists()
