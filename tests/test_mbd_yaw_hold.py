"""A rear upright's yaw held twice in the multibody car (docs/multibody.md, "A yaw held twice").

The thesis's rear tyre connector (TRANSLATOR, 3.4.6) locks every rotation of the upright to
its ground node, and Tables 6.1-6.3 pin that node's UR3: the ground holds the upright's yaw.
A toe link that is a rigid body holds it too. On examples/deck_table (the toe link's inner end
on a bracket 11 mm from frame node N19, the upper wishbone's rear pivot tied to the tube
30 mm away) the two shared the yaw by the chassis's local stiffness at N19 alone: the toe link
pushed 0.7 kN at rest and 6.5 kN in the bump, where the FE's 1 g share is 2 N. The
suspension's own hold wins now (``vehicle.ground_dofs_held``): that pin is not applied.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from chassisfe.analyses.loads.quasi_static import solve_state, state_model
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.loadcases import AccelerationState

pytest.importorskip("exudyn")

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
MESH = MeshOptions(order=1, elements_per_member=2)
TOE = ("LR.CHASSIS.TIE_ROD_INNER", "RR.CHASSIS.TIE_ROD_INNER")


def _layout(folder):
    from chassisfe.assembly.vehicle import build_vehicle_model
    from chassisfe.mbd.bodies import suspension_layout

    return suspension_layout(build_vehicle_model(load_vehicle(folder), mesh=MESH,
                                                 occupants=False))


def test_the_ground_leaves_a_rigid_toe_links_yaw_alone_and_the_thesis_root_pinned():
    from chassisfe.mbd.vehicle import ground_dofs_held

    deck = _layout(EXAMPLES / "deck_table")
    assert {c: ground_dofs_held(deck, c) for c in ("LF", "RF", "LR", "RR")} == {
        "LF": (), "RF": (), "LR": ("UR3",), "RR": ("UR3",)}
    thesis = _layout(EXAMPLES / "fsae2012")         # the rear toe rods on elastic roots
    assert thesis.elastic_roots
    assert all(ground_dofs_held(thesis, c) == () for c in ("LF", "RF", "LR", "RR"))


def _settled_pickup_forces(vehicle, held: bool):
    """The multibody car under gravity, the contact patches free in the road plane but for
    the car's own x, y and yaw (LF in x and y, LR in y), every ground node's U3 and UR3
    pinned as the manoeuvres pin them: the linkage's loads are then statically determinate
    but for the split of an A-arm's axial load between its pivots. ``held=False``: the
    pins as before the fix (the rear UR3 pinned too)."""
    from chassisfe.manoeuvres.history import pickup_forces_now
    from chassisfe.mbd.options import MBDOptions
    from chassisfe.manoeuvres.settle import simulation_settings
    from chassisfe.mbd.vehicle import build_vehicle_mbd

    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=MESH, occupants=False, n_modes=6))
    if not held:
        for g in vm.ground.values():
            g.held = ()
    vm.set_ground(("U3", "UR3"))
    vm.set_ground(("U1", "U2", "U3", "UR3"), ["LF"])
    vm.set_ground(("U2", "U3", "UR3"), ["LR"])
    vm.set_steering_held(True)
    ss = simulation_settings()
    ss.staticSolver.numberOfLoadSteps = 2
    ss.staticSolver.newton.useModifiedNewton = False
    vm.mbs.SolveStatic(ss, updateInitialValues=True)
    return pickup_forces_now(vm)


@pytest.mark.slow
def test_the_deck_cars_toe_links_carry_the_fe_share_at_rest():
    """Independent: the FE vehicle model's 1 g quasi-static state (elastic members, each tyre
    on a vertical spring at its contact point, ``analyses/loads/quasi_static.py``). The rear toe
    link is a two-force rod, its load determinate: FE 2.2 N, multibody 2.0 N; with the rear
    UR3 pinned as before, 0.3 kN (LR) and 1.1 kN (RR: its patch free in y) of fight."""
    vehicle = load_vehicle(EXAMPLES / "deck_table")
    case = solve_state(state_model(vehicle, MESH), AccelerationState("at rest"))
    fe = {k: np.asarray(v[:3]) for k, v in case.load_case.loads.items()}
    mb = _settled_pickup_forces(vehicle, held=True)
    largest = max(np.linalg.norm(f) for f in fe.values())
    for name in TOE:
        assert np.linalg.norm(mb[name] - fe[name]) < 1.0, (name, mb[name], fe[name])
    # the wishbone's rear pivot beside it: its lateral load (the axial split along the pivot
    # axis, nearly x, is the A-arm's indeterminate part)
    for name in ("LR.CHASSIS.RUCAA", "RR.CHASSIS.RUCAA"):
        assert abs(mb[name][1] - fe[name][1]) < 2.0, (name, mb[name], fe[name])
    # no pickup beyond the FE's largest by more than the A-arms' axial splits (70 N)
    assert max(np.linalg.norm(f) for f in mb.values()) < largest + 75.0
    before = _settled_pickup_forces(vehicle, held=False)
    assert min(np.linalg.norm(before[name]) for name in TOE) > 100 * max(
        np.linalg.norm(fe[name]) for name in TOE)
