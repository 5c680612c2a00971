"""The quasi-static states' steering and contact patch (issue 25, items 2-4;
analyses/loads/quasi_static.py): the front share of the lateral load transfer against Milliken's
closed form with the model's own roll stiffnesses and roll-centre heights, the rack held or
free, and the rack force against the virtual work of the tyre forces and aligning moments
through the rigid-link steering kinematics (kinematics/corner.py, an independent model)."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from chassisfe.analyses.loads import quasi_static
from chassisfe.analyses.statics import roll_stiffness
from chassisfe.kinematics.corner import reach, solve_corner
from chassisfe.fe.dofs import DOFS_PER_NODE
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.loadcases import G, AccelerationState
from paths import EXAMPLE

COARSE = MeshOptions(order=1, elements_per_member=2)
CORNERING = AccelerationState("1.5 g right", ay=1.5 * G)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def _moved(corner, point, travel=0.0, rack=0.0):
    """Where a point on the upright goes at (wheel travel, rack travel), rigid links."""
    state = reach(corner, travel, rack) if rack else solve_corner(corner, travel)
    wc = corner.point("WHEEL_CENTRE")
    return wc + state.translation + state.rotation @ (np.asarray(point) - wc), state.rotation


def _roll_centre_height(suspension, axle, h=1e-4):
    """The geometric roll centre (front view): each contact patch moves, in bump, along a
    path whose normal through the patch passes through the corner's instant centre; the two
    normals meet at the roll centre. Its height above the ground (m)."""
    rows, rhs, ground = [], [], []
    for c in suspension.axle_corners(axle):
        p0 = c.contact_point(suspension.axles[axle].tyre.radius)
        v = (_moved(c, p0, h)[0] - _moved(c, p0, -h)[0]) / (2 * h)
        rows.append(v[1:])                       # (p - p0) . v = 0 in the y-z plane
        rhs.append(p0[1:] @ v[1:])
        ground.append(p0[2])
    _, z = np.linalg.solve(np.array(rows), np.array(rhs))
    return float(np.mean(ground) - z)            # SAE z is down


def _front_share(loads, suspension):
    transfer = {a: abs(loads[left.name] - loads[right.name]) / 2
                for a, (left, right) in ((a, suspension.pair(a)) for a in ("front", "rear"))}
    return transfer["front"] / (transfer["front"] + transfer["rear"])


def test_front_share_of_lateral_transfer_is_milliken_on_the_rigid_chassis(vehicle):
    """Milliken & Milliken, Race Car Vehicle Dynamics (1995), ch. 18: per axle
    dW = m a_y / t (H K / (K_f + K_r) + (b / l) z_rc), H the centre of mass over the roll
    axis, K the axle's roll stiffness (the FE's on a rigid chassis, the steering held, in
    series with the tyres' k_t t^2 / 2), z_rc the geometric roll centre. On the Rigid variant
    with the steering held, the front share within 3 % (measured 44.85 against 44.68 %); the
    elastic Base chassis moves it by its own twist (measured in the docs)."""
    rigid = vehicle.with_variant("rigid")
    s = rigid.require_suspension()
    vm = quasi_static.state_model(rigid, COARSE, "held")
    case = quasi_static.solve_state(vm, CORNERING, aligning=False)
    mass, com = float(vm.model.structural_mass()), vm.model.centre_of_mass()
    axle = {}
    for a in ("front", "rear"):
        corners = s.axle_corners(a)
        tyre = s.axles[a].tyre
        patch = [c.contact_point(tyre.radius) for c in corners]
        track = abs(patch[0][1] - patch[1][1])
        k = 1 / (1 / roll_stiffness.fe_roll_stiffness(rigid, a, s)
                 + 1 / (tyre.stiffness * track ** 2 / 2))
        axle[a] = dict(x=np.mean([p[0] for p in patch]), ground=patch[0][2], t=track, k=k,
                       z=_roll_centre_height(s, a))
    f, r = axle["front"], axle["rear"]
    assert 0.0 < f["z"] < 0.1 and 0.0 < r["z"] < 0.1          # low, above the ground
    wheelbase = f["x"] - r["x"]
    a_ = f["x"] - com[0]                                       # centre of mass to the front
    height = f["ground"] - com[2]
    H = height - (f["z"] + (r["z"] - f["z"]) * a_ / wheelbase)
    W = mass * CORNERING.ay
    dW_front = W / f["t"] * (H * f["k"] / (f["k"] + r["k"]) + (wheelbase - a_) / wheelbase
                             * f["z"])
    dW_rear = W / r["t"] * (H * r["k"] / (f["k"] + r["k"]) + a_ / wheelbase * r["z"])
    closed = dW_front / (dW_front + dW_rear)
    assert _front_share(case.wheel_load, s) == pytest.approx(closed, rel=0.03)


def test_held_rack_does_not_move_and_a_free_one_steers(vehicle):
    """Held (the default): the rack's travel on its mounts is the force over HELD_RACK_RATE
    (micrometres); free: the rack steers on its Table 3.4 springs (2 x 10 N/mm) by millimetres,
    its force their reaction, which the wheels' other steer stiffness (the tyres' jacking on
    their vertical springs, the elastic links) leaves below the held force."""
    held = quasi_static.solve_state(quasi_static.state_model(vehicle, COARSE, "held"),
                                    CORNERING)
    vm = quasi_static.state_model(vehicle, COARSE, "free")
    free = quasi_static.solve_state(vm, CORNERING)
    rack = vm.suspension.rack

    def travel(case):
        u = case.displacement
        return np.mean([u[DOFS_PER_NODE * vm.model.node(f"RACK.{m}") + 1]
                        - u[DOFS_PER_NODE * vm.model.node(m) + 1] for m in rack.mounts])
    assert abs(travel(held)) * 1e3 < 0.01               # under 10 micrometres
    assert abs(travel(free)) * 1e3 > 5                  # millimetres
    assert free.rack_force == pytest.approx(len(rack.mounts) * rack.stiffness * travel(free),
                                            rel=1e-9)
    assert 0.5 < free.rack_force / held.rack_force < 1.0
    with pytest.raises(Exception, match="steering"):
        quasi_static.state_model(vehicle, COARSE, "loose")


def _rack_rates(corner, point, h=1e-4):
    """d point / d rack travel and the upright's d yaw / d rack travel, the wheel centre's
    height held (rigid links)."""
    (p1, r1), (p0, r0) = _moved(corner, point, rack=h), _moved(corner, point, rack=-h)
    return (p1 - p0) / (2 * h), ((r1 - r0) / (2 * h))[1, 0]


def test_aligning_moment_reaches_the_rack_by_its_virtual_work(vehicle):
    """The slip tyres' aligning moments (a 0.8 g turn: below their peak, where M_z is large)
    change the force to hold the rack by sum M_z d psi / d s, psi the upright's yaw and s the
    rack's travel (rigid-link kinematics): within 2 % (measured 0.3 % at 1.5 g)."""
    state = AccelerationState("0.8 g right", ay=0.8 * G)
    vm = quasi_static.state_model(vehicle, COARSE, "held")
    on, off = (quasi_static.solve_state(vm, state, aligning=a) for a in (True, False))
    work = sum(on.aligning_moment[c.name] * _rack_rates(c, c.point("WHEEL_CENTRE"))[1]
               for c in vm.suspension.corners if c.steered)
    assert abs(work) > 10                                # N: a real share of the rack force
    assert on.rack_force - off.rack_force == pytest.approx(work, rel=0.02)


def test_the_tyre_acts_at_its_contact_patch_not_on_the_kingpin(vehicle):
    """Moving the tyres' contact from the kingpin axis's ground point (the thesis's connector,
    no scrub radius, no trail) to the wheel centre's ground point changes the force to hold
    the rack by the virtual work of the tyre forces, sum F . (d p_patch / d s - d p_kingpin /
    d s) (rigid links); within 15 % (measured +277 against +244 N at 1.5 g: the wheel loads
    the wider track redistributes move the springs' share, which the tyre forces' work leaves
    out)."""
    s = vehicle.require_suspension()
    corners = []
    for c in s.corners:
        hardpoints = dict(c.hardpoints)
        hardpoints["GROUND"] = c.ground_point(s.axles[c.axle].tyre.radius)
        corners.append(dataclasses.replace(c, hardpoints=hardpoints))
    on_kingpin = dataclasses.replace(vehicle, suspension=dataclasses.replace(
        s, corners=tuple(corners)))
    real, kingpin = (quasi_static.solve_state(quasi_static.state_model(v, COARSE, "held"),
                                              CORNERING, aligning=False)
                     for v in (vehicle, on_kingpin))
    work = 0.0
    for c in s.corners:
        if c.steered:
            r = s.axles[c.axle].tyre.radius
            force = (real.tyre_force[c.name] + kingpin.tyre_force[c.name]) / 2
            work += force @ (_rack_rates(c, c.contact_point(r))[0]
                             - _rack_rates(c, c.ground_point(r))[0])
    assert abs(work) > 100
    assert real.rack_force - kingpin.rack_force == pytest.approx(work, rel=0.15)


def test_cli_steering_option_is_checked_before_any_work(tmp_path):
    from cli_runner import run_cli

    result = run_cli(["loads", str(EXAMPLE), "--steering", "loose", "--out",
                      str(tmp_path / "out")], code=2)
    assert "--steering" in result.output and "held or free" in result.output
    assert not (tmp_path / "out").exists()


def test_a_wheel_that_would_lift_is_said(vehicle, caplog):
    """A state past the car's roll-over limit of its inner wheels (3 g right: the static
    inner load, less a transfer m a_y h / t of ~1600 N per axle pair) leaves negative wheel
    loads; the linear state holds them on the road, and the warning and summary say so."""
    import logging

    state = AccelerationState("3 g right", ay=3.0 * G)
    with caplog.at_level(logging.WARNING, logger="chassisfe"):
        case = quasi_static.run(vehicle, (state,), COARSE).cases[0]
    assert set(case.lifted()) == {"RF", "RR"}
    assert all(case.wheel_load[c] < 0 for c in case.lifted())
    assert "RF, RR would lift" in caplog.text
    calm = quasi_static.solve_state(quasi_static.state_model(vehicle, COARSE), CORNERING)
    assert calm.lifted() == []                     # 1.5 g: RF keeps ~21 N
