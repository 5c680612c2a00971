"""Driver and engine: the occupants file, its one-line errors, and the occupants in the FE
model of the example chassis (mass, centre of mass, rigid-body modes, mount modes)."""

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from chassisfe.analyses.statics import occupants as occupants_analysis
from chassisfe.assembly import occupants as of
from chassisfe.assembly.chassis import build_chassis
from chassisfe.errors import InputError
from chassisfe.fe.model import FEModel
from chassisfe.fe.solvers import solve_modes
from chassisfe.io.occupants_file import load_occupants, parse_occupants
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.occupants import Occupants, composite, parallel_axis

ROOT = Path(__file__).resolve().parents[1]
DATA = ROOT / "tests" / "data" / "occupants.yaml"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(ROOT / "examples" / "fsae2012")


@pytest.fixture(scope="module")
def occupants(vehicle):
    return load_occupants(DATA, vehicle.frame.names)


def _mount_positions(vehicle, body):
    return vehicle.frame.xyz[[vehicle.frame.names.index(m.node) for m in body.mounts]]


# the file ----------------------------------------------------------------------------------
def test_occupants_file(occupants):
    assert occupants.names == ("driver", "engine")
    driver, engine = occupants["driver"], occupants["engine"]
    assert (driver.mass, engine.mass) == (77.0, 58.0)
    assert driver.centre == pytest.approx((1.163, 0.0, -0.384))               # mm -> m
    assert driver.inertia_matrix[0, 2] == driver.inertia_matrix[2, 0] == -2.17
    assert len(engine.mounts) == 4 and engine.mounts[0].node == "RLCAF1"
    assert engine.mounts[0].stiffness == pytest.approx((150e3, 150e3, 250e3))  # N/mm -> N/m
    assert engine.mounts[0].rotational_stiffness == pytest.approx((5 * 180 / np.pi,) * 3)
    assert engine.mounts[0].damping == pytest.approx((200.0,) * 3)


def test_driver_data_matches_the_segment_estimate(occupants):
    """The file's driver against its derivation (docs/tyres-and-masses.md): de Leva (1996)
    male segment masses, a 25 deg reclined posture; head a sphere, trunk a box, limbs rods."""
    m = 77.0
    up = np.array([-np.sin(25 * np.pi / 180), 0.0, -np.cos(25 * np.pi / 180)])
    hip = np.array([1.10, 0.0, -0.17])
    parts = [(0.0694 * m, hip + 0.65 * up, 0.4 * 0.0694 * m * 0.10**2 * np.eye(3))]
    R = np.array([up, [0, 1, 0], np.cross([0, 1, 0], up)])
    box = 0.4346 * m / 12 * np.diag([0.32**2 + 0.20**2, 0.53**2 + 0.20**2, 0.53**2 + 0.32**2])
    parts.append((0.4346 * m, hip + 0.265 * up, R.T @ box @ R))

    def rod(mass, a, b):
        a, b = np.array(a), np.array(b)
        e = (b - a) / np.linalg.norm(b - a)
        return mass, (a + b) / 2, mass * np.sum((b - a) ** 2) / 12 * (np.eye(3) - np.outer(e, e))

    for s in (-1, 1):
        elbow, wrist = [1.08, 0.23 * s, -0.50], np.array([1.30, 0.17 * s, -0.52])
        knee = [1.50, 0.10 * s, -0.33]
        parts += [rod(0.0271 * m, [0.897, 0.19 * s, -0.605], elbow),
                  rod((0.0162 + 0.0061) * m, elbow, wrist + 0.25 * (wrist - elbow)),
                  rod(0.1416 * m, [1.10, 0.09 * s, -0.17], knee),
                  rod(0.0433 * m, knee, [1.90, 0.09 * s, -0.20]),
                  (0.0137 * m, np.array([1.95, 0.09 * s, -0.24]), np.zeros((3, 3)))]
    mass, centre, inertia = composite(*zip(*parts))
    driver = occupants["driver"]
    assert mass == pytest.approx(driver.mass, rel=1e-3)          # de Leva's fractions sum to 1
    np.testing.assert_allclose(centre, driver.centre, atol=1e-3)
    np.testing.assert_allclose(inertia, driver.inertia_matrix, atol=0.01)


def test_parallel_axis_and_composite():
    # two 1 kg point masses 2 m apart along x: I_yy = I_zz = 2 kg m^2 about the middle
    m, c, I = composite([1.0, 1.0], [[-1, 0, 0], [1, 0, 0]])
    assert m == 2 and np.allclose(c, 0) and np.allclose(I, np.diag([0, 2, 2]))
    np.testing.assert_allclose(parallel_axis(2.0, np.zeros((3, 3)), [0, 0, 1]),
                               np.diag([2, 2, 0]))


GOOD = """
units: m
occupants:
  driver:
    mass_kg: 70
    centre: [1.1, 0, -0.35]
    inertia_kg_m2: {xx: 3, yy: 8, zz: 7}
    coupling: {nodes: [MH1, MH2, CK1]}
"""


@pytest.mark.parametrize("old, new, message", [
    ("MH2, CK1", "MH2, XX9", ":8: occupants.driver.coupling.nodes[2]: unknown chassis node 'XX9'"),
    ("mass_kg: 70", "mass_kg: 0", ":5: occupants.driver.mass_kg: must be positive, got 0"),
    ("mass_kg: 70", "mass_kg: -3", "occupants.driver.mass_kg: must be positive"),
    ("{xx: 3, yy: 8, zz: 7}", "[[3, 0, 1], [0, 8, 0], [0, 0, 7]]",
     ":7: occupants.driver.inertia_kg_m2: inertia tensor is not symmetric"),
    ("{xx: 3, yy: 8, zz: 7}", "{xx: 3, yy: 8, zz: -7}",
     "occupants.driver.inertia_kg_m2: inertia tensor is not positive definite"),
    ("{xx: 3, yy: 8, zz: 7}", "{xx: 1, yy: 1, zz: 7}",
     "occupants.driver.inertia_kg_m2: inertia tensor is not physically realisable"),
    ("{xx: 3, yy: 8, zz: 7}", "{xx: 3, yy: 8}", "inertia_kg_m2: missing field zz"),
    ("[MH1, MH2, CK1]", "[MH1, MH2]", "occupants.driver.coupling.nodes: a distributing "
                                      "coupling needs at least 3 nodes"),
    ("[MH1, MH2, CK1]", "[MH1, MH2, CK1], weights: [1, 0, 1]",
     "occupants.driver.coupling.weights: weights must be positive"),
    ("mass_kg: 70", "mass: 70", "occupants.driver.mass: unknown field mass"),
    ("units: m", "units: furlong", ":2: units: unknown length unit 'furlong'"),
    ("    coupling: {nodes: [MH1, MH2, CK1]}", "    coupling: {nodes: [MH1, MH2, CK1]}\n"
     "    mounts: [{node: RB1, stiffness_n_per_mm: 100}]", "give either coupling"),
])
def test_bad_input_is_one_line_naming_the_field(vehicle, old, new, message):
    assert old in GOOD
    with pytest.raises(InputError) as err:
        parse_occupants(GOOD.replace(old, new), "occ.yaml", vehicle.frame.names)
    assert message in str(err.value) and "\n" not in str(err.value)
    assert str(err.value).startswith("occ.yaml:")


@pytest.mark.parametrize("mount, message", [
    ("{node: RB9, stiffness_n_per_mm: 100}", "mounts\\[0\\].node: unknown chassis node 'RB9'"),
    ("{node: RB1, stiffness_n_per_mm: 0}", "mounts\\[0\\].stiffness_n_per_mm: a mount needs a "
                                           "positive stiffness"),
    ("{node: RB1, stiffness_n_per_mm: [1, 2]}", "mounts\\[0\\].stiffness_n_per_mm: must be a list "
                                                "of 3 numbers"),
    ("{node: RB1, stiffness_n_per_mm: -5}",
     "mounts\\[0\\].stiffness_n_per_mm: must be zero or positive"),
    ("{node: RB1, stiffness_n_per_mm: 100, axes: [[1, 0, 0], [1, 0, 0], [0, 0, 1]]}",
     "mounts\\[0\\].axes: mount axes must be three orthonormal right-handed rows"),
])
def test_bad_mounts(vehicle, mount, message):
    text = GOOD.replace("driver", "engine").replace(
        "coupling: {nodes: [MH1, MH2, CK1]}", f"mounts: [{mount}]")
    with pytest.raises(InputError, match=message):
        parse_occupants(text, "occ.yaml", vehicle.frame.names)


# in the FE model ---------------------------------------------------------------------------
@pytest.fixture(scope="module")
def with_occupants(vehicle, occupants):
    return occupants_analysis.run(vehicle, occupants, n_modes=12)


def test_total_mass_and_centre_of_mass(with_occupants, occupants):
    r = with_occupants
    assert 25.0 < r.chassis_mass_kg < 31.0                                # README: 27.9 kg
    assert r.mass_kg == pytest.approx(r.chassis_mass_kg + 77.0 + 58.0, rel=1e-12)
    # closed form: (m_c c_c + m_d c_d + m_e c_e) / (m_c + m_d + m_e)
    expected = (r.chassis_mass_kg * r.chassis_centre
                + 77.0 * np.array(occupants["driver"].centre)
                + 58.0 * np.array(occupants["engine"].centre)) / r.mass_kg
    np.testing.assert_allclose(r.centre_of_mass, expected, atol=1e-9)
    np.testing.assert_allclose(r.expected_centre, expected, atol=1e-12)


def test_free_free_keeps_exactly_six_rigid_body_modes(with_occupants):
    modes = with_occupants.modes
    assert modes.expected_rigid == 6 and modes.n_rigid == 6
    assert np.all(modes.frequencies_hz > 5.0)


def test_engine_mount_modes_on_a_held_chassis(vehicle, occupants):
    engine = occupants["engine"]
    chassis = build_chassis(vehicle)
    model = chassis.model
    of.add_occupants(model, Occupants((engine,)))
    for node in chassis.chassis_nodes:
        model.constraints.fix(int(node))
    res = solve_modes(model.stiffness(), model.mass(), 6, model.reduction(),
                      model.rigid_body_fields())
    closed, _ = of.mount_modes(engine, _mount_positions(vehicle, engine))
    np.testing.assert_allclose(res.frequencies_hz, closed, rtol=1e-6)
    # the centre sits over the mounts' stiffness centre: bounce is sqrt(sum k_z / m)
    bounce = np.sqrt(4 * 250e3 / 58.0) / (2 * np.pi)
    assert np.min(np.abs(res.frequencies_hz - bounce)) < 1e-6 * bounce
    assert 15.0 < bounce < 25.0


def test_engine_mount_modes_free_free(vehicle, occupants):
    """Free-free, the engine rattles against the rest of the car: two rigid bodies on springs.
    With the stiff (*Rigid*, E x 10) chassis the FE modes agree to 1 %; the real chassis's
    flexibility lowers the upper mount modes (coupling with its torsion)."""
    engine = occupants["engine"]
    r = occupants_analysis.run(vehicle.with_variant("rigid"), occupants, n_modes=7)
    base = of.rigid_mass_matrix(r.chassis.model, engine.centre) - of.body_mass_matrix(engine)
    closed, _ = of.mount_modes(engine, _mount_positions(vehicle, engine), base)
    np.testing.assert_allclose(r.modes.frequencies_hz[:6], closed, rtol=0.01)
    assert closed[0] > 10.0 and closed[-1] < r.modes.frequencies_hz[6] / 2


def test_mount_damping_reaches_the_engine(vehicle, occupants):
    engine = occupants["engine"]
    model = FEModel()
    names = [m.node for m in engine.mounts]
    for name, xyz in zip(names, _mount_positions(vehicle, engine)):
        model.constraints.fix(model.add_node(name, xyz))
    nodes = of.add_occupants(model, Occupants((engine,)))
    red = model.reduction()
    C = red.reduce_matrix(model.damping())
    K = red.reduce_matrix(model.stiffness())
    q = list(red.masters).index(6 * nodes["engine"].body + 2)      # the engine's z DOF
    assert C[q, q] == pytest.approx(4 * 200.0)
    assert K[q, q] == pytest.approx(4 * 250e3)


def test_distributing_coupling_adds_no_stiffness(vehicle, occupants):
    def first_modes(tie=None):
        model = build_chassis(vehicle).model
        if tie is not None:
            tie(model)
        return solve_modes(model.stiffness(), model.mass(), 3, model.reduction(),
                           model.rigid_body_fields()).frequencies_hz

    driver = occupants["driver"]
    bare = first_modes()
    light = replace(driver, mass=1e-6, inertia=tuple(map(tuple, 1e-8 * np.eye(3))))
    np.testing.assert_allclose(first_modes(lambda m: of.add_occupants(m, Occupants((light,)))),
                               bare, rtol=1e-6)

    def rigid(model):                                     # a rigid seat would stiffen the frame
        ids = [model.node(n) for n in driver.coupling.nodes]
        model.constraints.rigid_body(ids[0], ids[1:], model.xyz)

    assert first_modes(rigid)[0] > 1.5 * bare[0]
    assert first_modes(lambda m: of.add_occupants(m, Occupants((driver,))))[0] < bare[0]


def test_coupling_map_rigid_motion_and_force_distribution():
    rng = np.random.default_rng(3)
    X = rng.normal(size=(6, 3))
    w = rng.uniform(0.5, 2.0, 6)
    ref = np.array([0.3, -0.2, 1.5])
    G = of.distributing_coupling(X, w, ref)
    a, theta = np.array([0.1, -0.3, 0.2]), np.array([0.02, 0.05, -0.01])
    u = (a + np.cross(theta, X)).ravel()                  # a rigid motion of the nodes
    np.testing.assert_allclose(G @ u, np.concatenate([a + np.cross(theta, ref), theta]))
    # the transpose puts a force F and moment M at the reference on the nodes as forces only,
    # with the same resultant and moment about the reference
    F, M = np.array([10.0, -4.0, 700.0]), np.array([3.0, 50.0, -8.0])
    f = (G.T @ np.concatenate([F, M])).reshape(-1, 3)
    np.testing.assert_allclose(f.sum(axis=0), F)
    np.testing.assert_allclose(np.cross(X - ref, f).sum(axis=0), M)
    # at the nodes' weighted centroid the reference moves with their weighted mean
    t = rng.normal(size=(6, 3))
    np.testing.assert_allclose(of.distributing_coupling(X, w, w @ X / w.sum())[:3] @ t.ravel(),
                               w @ t / w.sum(), atol=1e-12)
    with pytest.raises(InputError, match="collinear"):
        of.distributing_coupling([[0, 0, 0], [1, 0, 0], [2, 0, 0]], [1, 1, 1], [0, 0, 1])


def test_unknown_node_in_the_fe_model():
    model = FEModel()
    for k, xyz in enumerate(np.eye(3)):
        model.add_node(f"N{k}", xyz)
    occ = parse_occupants(GOOD.replace("MH1, MH2, CK1", "N0, N1, N7"))
    with pytest.raises(InputError, match=r"occupants.driver.coupling.nodes\[2\]: unknown "
                                         r"chassis node 'N7'"):
        of.add_occupants(model, occ)
