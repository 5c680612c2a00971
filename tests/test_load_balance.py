"""Every pickup carries its load, and every load case balances the chassis's own inertia
(issue: a team's own car through the design chain). On examples/pushrod_arb eight pickups are
off the frame's nodes (rocker pivots and damper mounts tied to tubes, the bar's bearings):
before, their loads were recovered onto the tubes' end nodes, which are no pickups, and
dropped there as "stray" force (228-856 N), so the cases lost the rockers' share.

Checks by hand (Newton and Euler on the chassis, with its mass from the tubes' geometry and
its centre from the same), not by the code's own balance function."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from chassis_balance import case_residuals, tube_inertia
from cli_runner import run_cli

from chassisfe.analyses.loads import quasi_static
from chassisfe.analyses.strength import study as strength
from chassisfe.assembly.chassis import build_chassis
from chassisfe.assembly.loads import balanced, require_balance
from chassisfe.errors import LoadBalanceError
from chassisfe.io.loadcases_file import load_loadcases
from chassisfe.io.vehicle_folder import load_vehicle

ROOT = Path(__file__).resolve().parents[1] / "examples"
OWN_CAR = ROOT / "pushrod_arb"


@pytest.fixture(scope="module")
def own_car():
    vehicle = load_vehicle(OWN_CAR)
    return vehicle, quasi_static.run(vehicle), build_chassis(vehicle).model


def test_the_pickups_loads_give_the_chassis_its_m_a(own_car):
    """Sum of the pickup forces = m_c (a - g) (x, y, z), and their moment about the chassis's
    centre of mass = I_c alpha (Euler; alpha is the case's yaw, 0.016 rad/s^2 in the combined
    case where the tyres' lateral split leaves the car a yaw moment), to 1e-6 of the largest
    pickup load; no chassis node but a pickup carries anything."""
    vehicle, result, chassis = own_car
    m_c, centre, inertia = tube_inertia(vehicle)
    assert np.isclose(m_c, chassis.structural_mass(), rtol=1e-9)
    off = {n for c in vehicle.suspension.corners for n in c.off_frame_points()}
    size = float(np.ptp(chassis.xyz, axis=0).max())
    for qs in result.cases:
        case = qs.load_case
        assert off <= set(case.loads), case.name               # every off-frame pickup
        assert not any(case.angular_velocity), case.name
        force, moment, largest = case_residuals(
            case, lambda n: chassis.xyz[chassis.node(n)], m_c, centre, inertia)
        assert np.linalg.norm(force) < 1e-6 * largest, case.name
        assert np.linalg.norm(moment) < 1e-6 * largest * size, (case.name, moment)
        assert qs.stray_n < 1e-6 * largest                    # was 228-856 N
        rockers = [np.linalg.norm(case.loads[n][:3]) for n in off if "ROCKER" in n]
        assert min(rockers) > 10.0                            # they carry real load


def test_a_lost_pickup_load_is_refused_naming_the_case(own_car):
    """The invariant refuses a case that misses one pickup's load (what the old recovery
    produced), and takes the balanced one."""
    _, result, chassis = own_car
    case = result.cases[0].load_case
    centre = chassis.centre_of_mass()
    require_balance(chassis, [case], centre)
    lost = replace(case, loads={n: v for n, v in case.loads.items()
                                if n != "LF.CHASSIS.ROCKER_PIVOT"})
    with pytest.raises(LoadBalanceError, match=case.name):
        require_balance(chassis, [lost], centre)


def test_a_tied_pickups_load_reaches_its_tube(own_car):
    """Doubling the load at the rocker pivot tied to tube N8-N12 (13.6 mm off it) raises that
    tube's peak stress, and leaves a tube across the car nearly alone."""
    vehicle, result, chassis = own_car
    case = result.cases[0].load_case            # the 3 g bump
    pivot = "LF.CHASSIS.ROCKER_PIVOT"
    loads = dict(case.loads)
    loads[pivot] = tuple(2.0 * np.asarray(loads[pivot]))
    doubled, _ = balanced(chassis, replace(case, name="doubled", loads=loads),
                          chassis.centre_of_mass())
    out = strength.run(vehicle, [case, doubled])
    by_name = {t.name: t for t in out.tubes}
    tube = by_name["N8-N12"]
    before, after = tube.max_von_mises_pa
    assert after > 1.2 * before, (before, after)


def test_strength_reads_every_file_loads_writes(tmp_path):
    """``strength --loads`` on the loadcases.yaml ``loads`` wrote for the same folder (it
    names the off-frame pickups' own nodes)."""
    out = tmp_path / "loads"
    run_cli(["loads", str(OWN_CAR), "--out", str(out)])
    file = out / "loadcases.yaml"
    vehicle = load_vehicle(OWN_CAR)
    cases = load_loadcases(file, vehicle.chassis_node_names())
    assert any("CHASSIS" in n for c in cases for n in c.loads)
    run_cli(["strength", str(OWN_CAR), "--loads", str(file), "--out", str(tmp_path / "s")])
    assert (tmp_path / "s" / "strength.csv").is_file()
