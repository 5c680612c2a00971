"""The multibody vehicle (mbd/vehicle.py) against the FE model it is built from, for the
thesis's model: the bare chassis on its suspension, no driver and no engine (``occupants=False``;
tests/test_mbd_occupants.py has them aboard).

(i)   each connector type has one exudyn mapping, with the library's constrained axes, and the
      force outputs are read with the right signs (a body hanging on each kind);
(ii)  the suspension is cut into the thesis's parts; the rear toe rod welded to the upper arm
      (3.5.1) would lock the rear corner if both were rigid, so it keeps an elastic root;
(iii) linearised frequencies (exudyn's linearisation) on pinned ground nodes (Table 5.1) agree
      with the FE model making the same assumptions (rigid suspension members, lumped mass)
      within 2 % for heave, pitch, roll and the first interaction modes (measured 0.25 %),
      and so do they with the ground nodes of the manoeuvre (Tables 6.2/6.3: U3, UR3 pinned);
(iv)  with a rigid chassis and massless suspension parts on sliding contact patches, bounce and
      pitch agree with the coupled closed form (suspension_modal.closed_form);
(v)   the gravity settle (Table 6.1) gives the wheel loads of Eqs. 6.2/6.3 from the computed
      centre of mass within 0.5 %, left and right identical, and the pickup loads balance the
      chassis weight.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from chassisfe.units import STANDARD_GRAVITY
from chassisfe.analyses.modal import on_suspension as sm
from chassisfe.kinematics.corner import motion_ratio
from chassisfe.assembly.vehicle import build_vehicle_model
from chassisfe.fe.mesh import MeshOptions
from chassisfe.fe.solvers import solve_modes
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.mbd.bodies import rigid_link_mobility, suspension_layout
from chassisfe.mbd.connectors import RigidMount, add_connector, force_on_b
from chassisfe.manoeuvres.history import pickup_forces_now
from chassisfe.mbd.linear import fe_twin, mbd_frequencies, twin_modes
from chassisfe.manoeuvres.settle import settle
from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd
from chassisfe.model.connectors import CONNECTOR_TYPES, ConnectorBehaviour, make_connector

exu = pytest.importorskip("exudyn")

# multibody (exudyn): the slow lane (python -m pytest -m "not slow" leaves it out)
pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
# 2-node beams, 4 per member: the rigid markers of the bell-crank and rack pickups span the
# node's neighbours a quarter member away; with 2 per member the torsion interaction mode came
# out 8-14 % stiff, with this mesh and finer the two models agree to 0.3 %
MESH = MeshOptions(order=1, elements_per_member=4)
COARSE = MeshOptions(order=1, elements_per_member=2)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


# (i) ------------------------------------------------------------------------------------------
def _hanging(kind: str):
    """A 2 kg body under gravity (+z, SAE) hung from the ground by one connector at its centre;
    rotations held by a separate generic joint where the connector leaves them free."""
    import exudyn.itemInterface as eii
    from exudyn.rigidBodyUtilities import RigidBodyInertia

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(eii.ObjectGround())
    x = np.array([0.3, -0.2, 0.1])
    body = mbs.CreateRigidBody(referencePosition=list(x), gravity=[0.0, 0.0, 9.81],
                               inertia=RigidBodyInertia(mass=2.0, inertiaTensor=0.01 * np.eye(3),
                                                        inertiaTensorAtCOM=True),
                               nodeType=exu.NodeType.RotationRxyz)
    ga, gb = RigidMount(mbs, "G", ground, np.zeros(3)), RigidMount(mbs, "B", body, x)
    axis = np.array([0.1, 0.2, 1.0])                      # local x mostly along z
    spring = ConnectorBehaviour(5e3, 10.0)
    if kind == "AXIAL":
        xa = x - 0.25 * axis / np.linalg.norm(axis)
        c = make_connector("c", "AXIAL", "a", "b", xa, x, behaviour=spring)
        mc = add_connector(mbs, c, ga, gb, xa, x)
        guide = make_connector("g", "TRANSLATOR", "a", "b", x, x, axis=x - xa)
        add_connector(mbs, guide, ga, gb, x, x)
    else:
        behaviour = spring if kind in ("TRANSLATOR", "CYLINDRICAL") else None
        c = make_connector("c", kind, "a", "b", x, x, axis=axis, behaviour=behaviour)
        mc = add_connector(mbs, c, ga, gb, x, x)
        free_rot = [0 if m else 1 for m in CONNECTOR_TYPES[kind].constrained_mask[3:]]
        if any(free_rot):
            lock = make_connector("l", "BEAM", "a", "b", x, x)
            m0, m1 = ga.rigid_marker("a", x, lock.frame), gb.rigid_marker("b", x, lock.frame)
            mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m0, m1],
                                                 constrainedAxes=[0, 0, 0] + free_rot))
    mbs.Assemble()
    ss = exu.SimulationSettings()
    ss.staticSolver.verboseMode = 0
    mbs.SolveStatic(ss)
    return mbs, mc


@pytest.mark.parametrize("kind", ["JOIN", "UJOINT", "REVOLUTE", "TRANSLATOR", "CYLINDRICAL",
                                  "BEAM", "AXIAL"])
def test_each_connector_type_maps_once_with_its_axes_and_force_signs(kind):
    mbs, mc = _hanging(kind)
    ctype = CONNECTOR_TYPES[kind]
    expected = {"JOIN": "spherical", "AXIAL": "spring"}.get(kind, "generic")
    assert mc.kind == expected
    if expected == "generic":
        assert list(mbs.GetObjectParameter(mc.constraint, "constrainedAxes")) == \
            list(ctype.constrained_mask)
    if kind in ("TRANSLATOR", "CYLINDRICAL", "AXIAL"):       # held by the spring along U1
        assert mc.spring is not None
    # the connector carries the weight: force on the body = -m g (upward)
    f = force_on_b(mbs, mc)
    assert np.allclose(f, [0.0, 0.0, -2.0 * 9.81], atol=1e-6 * 19.62) or kind == "AXIAL"
    if kind == "AXIAL":          # the guide takes the part across the inclined line
        n = mc.connector.frame[:, 0]
        assert f @ n == pytest.approx(-19.62 * n[2], rel=1e-6)


# (ii) -----------------------------------------------------------------------------------------
def test_suspension_cut_into_the_thesis_parts(vehicle):
    vm = build_vehicle_model(vehicle, mesh=COARSE, occupants=False)
    layout = suspension_layout(vm)
    parts = {"UCA", "LCA", "UPRIGHT", "PULLROD", "ROCKER", "TIEROD"}
    for corner in vm.corners:
        assert {n.split(".")[1] for n in layout.bodies if n.startswith(corner + ".")} == parts
    assert "RACK" in layout.bodies
    total = sum(b.mass for b in layout.bodies.values())
    chassis = vm.model.mass(lumped=True).diagonal()[::6][vm.sprung_nodes].sum()
    assert total + chassis == pytest.approx(vm.model.structural_mass(), rel=1e-12)
    # the spring's chassis end is a point of the chassis; only the rear toe rods are elastic
    assert all(layout.owner[f"{c}.SPRING.SPRING_CHASSIS"] == "CHASSIS" for c in vm.corners)
    assert sorted(layout.elastic_roots) == ["LR.TIEROD.UCA", "RR.TIEROD.UCA"]
    # wheel travel; at the rear also the toe rod's spin and stretch on its elastic root
    for corner in vm.corners:
        assert rigid_link_mobility(layout, corner) == (1 if corner.endswith("F") else 3)
    assert rigid_link_mobility(layout, "LR", weld_roots=True) == 0   # welded rigid: locked
    assert rigid_link_mobility(layout, "LF", weld_roots=True) == 1


# (iii) ----------------------------------------------------------------------------------------
def test_linearised_frequencies_agree_with_the_fe_model_of_the_same_assumptions(vehicle):
    twin = twin_modes(fe_twin(vehicle, MESH, occupants=False), 14)
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=MESH, gravity=(0.0, 0.0, 0.0),
                                               occupants=False))
    assert vm.reduction.basis.n_modes >= 20
    f = mbd_frequencies(vm)
    rel = f[:14] / twin.frequencies_hz - 1
    kinds = twin.kinds
    wanted = {}
    for i, k in enumerate(kinds):
        wanted.setdefault(k, i)
    for k in ("heave", "pitch", "roll"):
        assert k in wanted, kinds
    interaction = [i for i, k in enumerate(kinds)
                   if k in ("torsion", "lateral_bending", "bending")][:3]
    assert len(interaction) >= 2
    checked = sorted({wanted["heave"], wanted["pitch"], wanted["roll"], *interaction})
    assert np.abs(rel[checked]).max() < 0.02, (kinds, rel)
    assert np.abs(rel).max() < 0.01, rel             # measured 0.23 % over the first 14


def test_frequencies_agree_with_the_ground_nodes_of_the_manoeuvre(vehicle):
    """Tables 6.2/6.3: ground nodes pinned in U3 and UR3 only (the contact patches slide); the
    rear uprights' yaw is held through their TRANSLATOR tyres, so the car's yaw rides on the
    toe rods' stretch (the elastic roots' axial spring)."""
    twin = fe_twin(vehicle, MESH, occupants=False)
    m = twin.model
    for corner in twin.corners:
        m.constraints.fix(m.node(f"GROUND-{corner}"), [2, 5], why="Table 6.2")
    fe = solve_modes(m.stiffness(), m.mass(lumped=True), 10, m.reduction(),
                     m.rigid_body_fields(about=m.centre_of_mass()))
    assert fe.n_rigid == 2                            # sliding in x and y
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=MESH, gravity=(0.0, 0.0, 0.0),
                                               occupants=False))
    f = mbd_frequencies(vm, pinned=("U3", "UR3"))
    rel = f[:8] / fe.frequencies_hz[:8] - 1
    assert np.abs(rel).max() < 0.005, rel             # measured 0.2 %


# (iv) -----------------------------------------------------------------------------------------
def test_rigid_chassis_bounce_and_pitch_against_the_closed_form(vehicle):
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE, gravity=(0.0, 0.0, 0.0),
                                               rigid_chassis=True, suspension_mass_scale=1e-3,
                                               occupants=False))
    f = mbd_frequencies(vm, pinned=("U3",))          # contact patches free to slide
    fe = build_vehicle_model(vehicle, mesh=COARSE, occupants=False)
    ratios = {c: motion_ratio(fe.suspension.corner(c)) for c in fe.corners}
    closed, _ = sm.closed_form(fe, ratios)
    # measured +1.6 % and +1.4 %: the tyre acts along the inclined kingpin axis and at its
    # ground point, not vertically at the wheel centre as the closed form takes it
    assert f[0] == pytest.approx(closed["heave"], rel=0.02)
    assert f[1] == pytest.approx(closed["pitch"], rel=0.02)
    # with the suspension's real mass the body modes drop (part of it moves with the chassis)
    real = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE, gravity=(0.0, 0.0, 0.0),
                                                 rigid_chassis=True, occupants=False))
    g = mbd_frequencies(real, pinned=("U3",))
    assert g[0] < f[0] and g[1] < f[1]


# (v) ------------------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def settled(vehicle):
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE, occupants=False))
    return vm, settle(vm)


def test_gravity_settle_matches_eqs_6_2_6_3(settled):
    vm, r = settled
    loads = r.vertical_load()
    assert sum(loads.values()) == pytest.approx(vm.total_mass * STANDARD_GRAVITY, rel=1e-9)
    for corner, err in r.relative_error().items():
        assert abs(err) < 0.005, (corner, loads[corner], r.expected_z[corner])
    assert loads["LF"] == pytest.approx(loads["RF"], rel=1e-9)
    assert loads["LR"] == pytest.approx(loads["RR"], rel=1e-9)
    assert loads["LF"] > loads["LR"]                 # the centre of mass is forward of mid


def test_pickup_loads_balance_the_chassis_weight_at_rest(settled):
    vm, _ = settled
    forces = pickup_forces_now(vm)
    assert set(forces) == set(vm.layout.chassis_nodes)
    total = sum(forces.values())
    weight = vm.chassis_mass * STANDARD_GRAVITY
    assert np.allclose(total, [0.0, 0.0, -weight], atol=1e-9 * weight)
    for left, right in (("FUCAF1", "FUCAF2"), ("RLCAF1", "RLCAF2")):
        assert np.allclose(forces[left] * [1, -1, 1], forces[right], atol=1e-6 * weight)
