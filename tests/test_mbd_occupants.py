"""Driver and engine as vehicle inputs (thesis 7.2.2) in the FE and the multibody vehicle.

(i)   the example carries them (``occupants: occupants.yaml``, the values of
      tests/data/occupants.yaml); a bad reference is a one-line error naming file, line, field;
(ii)  FE and multibody vehicle mass and centre of mass = chassis + suspension + occupants
      (closed form (m c + sum m_i c_i) / (m + sum m_i));
(iii) the gravity settle's wheel loads = Eqs. 6.2/6.3 with that mass and centre of mass (0.5 %);
      the occupants' weight reaches the suspension through the chassis; the spring preload
      keeps the laden car at the bare car's ride height;
(iv)  linearised multibody frequencies = its FE twin's, both with the occupants (2 %);
(v)   the engine on its mounts on a held rigid chassis = the rigid-body-on-springs closed form
      (``assembly.occupants.mount_modes``); the rigid-chassis ride modes with the occupants against
      the closed form; the command line's ``--no-occupants``.
"""

from __future__ import annotations

import json
import shutil
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.units import STANDARD_GRAVITY
from chassisfe.assembly import occupants as of
from chassisfe.analyses.modal import on_suspension as sm
from chassisfe.assembly.vehicle import build_vehicle_model
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.occupants_file import load_occupants
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.mbd.bodies import CHASSIS, suspension_layout
from chassisfe.manoeuvres.history import pickup_forces_now
from chassisfe.mbd.linear import fe_twin, mbd_frequencies, twin_modes
from chassisfe.mbd.occupants import held_mount_frequencies
from chassisfe.manoeuvres.settle import settle
from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd, interface_nodes

exu = pytest.importorskip("exudyn")

ROOT = Path(__file__).resolve().parents[1]
EXAMPLE = ROOT / "examples" / "fsae2012"
COARSE = MeshOptions(order=1, elements_per_member=2)
MESH = MeshOptions(order=1, elements_per_member=4)     # as tests/test_mbd_vehicle.py (iii)
G = STANDARD_GRAVITY     # the multibody car's g (chassisfe.units)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def _positions(vehicle, nodes):
    return {n: vehicle.frame.position(n) for n in nodes}


# (i) the example and its file ----------------------------------------------------------------
def test_example_carries_driver_and_engine(vehicle):
    occ = vehicle.occupants
    assert occ.names == ("driver", "engine")
    assert occ == load_occupants(ROOT / "tests" / "data" / "occupants.yaml")   # values, sources
    assert (occ["driver"].mass, occ["engine"].mass) == (77.0, 58.0)
    assert occ["engine"].source.startswith("representative 600 cc")
    assert len(vehicle.without_occupants().occupants) == 0
    assert len(vehicle.with_variant("semimonocoque").occupants) == 2    # nodes in its geometry


@pytest.fixture()
def folder(tmp_path):
    out = tmp_path / "car"
    shutil.copytree(EXAMPLE, out, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    return out


@pytest.mark.parametrize("value, message", [
    ("missing.yaml", "occupants: file 'missing.yaml' not found in"),
    ("[a, b]", "occupants: must be the name of an occupants file"),
])
def test_bad_occupants_reference_is_one_line(folder, value, message):
    spec = folder / "vehicle.yaml"
    lines = spec.read_text().splitlines()
    k = next(i for i, line in enumerate(lines) if line.startswith("occupants:"))
    lines[k] = f"occupants: {value}"
    spec.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    text = str(err.value)
    assert text.startswith(f"{spec}:{k + 1}: ") and message in text and "\n" not in text


def test_error_inside_the_occupants_file_names_that_file(folder):
    path = folder / "occupants.yaml"
    text = path.read_text()
    assert "FLOOR3" in text
    path.write_text(text.replace("FLOOR3", "FLOOR9"))
    line = next(i for i, s in enumerate(path.read_text().splitlines(), 1) if "FLOOR9" in s)
    with pytest.raises(InputError) as err:
        load_vehicle(folder)
    assert str(err.value) == (f"{path}:{line}: occupants.driver.coupling.nodes[4]: unknown "
                              "chassis node 'FLOOR9'")


# (ii) mass and centre of mass ----------------------------------------------------------------
@pytest.fixture(scope="module")
def fe_pair(vehicle):
    return (build_vehicle_model(vehicle, mesh=COARSE),
            build_vehicle_model(vehicle, mesh=COARSE, occupants=False))


def _closed_form_centre(mass, centre, occupants):
    total = mass + sum(o.mass for o in occupants)
    return total, (mass * np.asarray(centre) + sum(o.mass * np.asarray(o.centre)
                                                   for o in occupants)) / total


def test_fe_vehicle_mass_and_centre_of_mass(vehicle, fe_pair):
    laden, bare = fe_pair
    assert set(laden.occupants) == {"driver", "engine"} and not bare.occupants
    m0, c0 = bare.model.structural_mass(), bare.model.centre_of_mass()
    total, centre = _closed_form_centre(m0, c0, vehicle.occupants)
    assert laden.model.structural_mass() == pytest.approx(m0 + 135.0, rel=1e-12)
    assert laden.model.structural_mass() == pytest.approx(total, rel=1e-12)
    np.testing.assert_allclose(laden.model.centre_of_mass(), centre, atol=1e-9)
    assert 190.0 < total < 210.0                      # chassis 27.9 + suspension 38 + 135 kg


@pytest.fixture(scope="module")
def mbd(vehicle):
    return build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE))


@pytest.mark.slow
def test_mbd_mass_and_centre_of_mass(vehicle, mbd, fe_pair):
    laden, bare = fe_pair
    vm = mbd
    assert set(vm.occupants) == {"driver", "engine"}
    suspension = sum(b.mass for b in vm.layout.bodies.values())
    assert vm.total_mass == pytest.approx(vm.chassis_mass + suspension + 135.0, rel=1e-12)
    # the FE vehicle carries the same mass: chassis (lumped) + suspension + occupants
    assert vm.total_mass == pytest.approx(laden.model.structural_mass(), rel=1e-9)
    total, centre = _closed_form_centre(bare.model.structural_mass(),
                                        bare.model.centre_of_mass(), vehicle.occupants)
    np.testing.assert_allclose(vm.centre_of_mass(), centre, atol=1e-9)
    # the occupants' bodies sit at their centres with their mass and inertia
    for name, o in vm.occupants.items():
        x = vm.mbs.GetNodeOutput(o.node, exu.OutputVariableType.Position)
        np.testing.assert_allclose(x, vehicle.occupants[name].centre, atol=1e-12)
        np.testing.assert_allclose(o.inertia, vehicle.occupants[name].inertia_matrix)
    assert vm.occupants["driver"].joint is not None and len(vm.occupants["engine"].springs) == 4


@pytest.mark.slow
def test_interface_choice(vehicle, mbd):
    """The driver's coupling enters the basis as its six load patterns (6 columns); as
    interface nodes it would cost 27 (docs/tyres-and-masses.md: the same frequencies)."""
    layout = suspension_layout(build_vehicle_model(vehicle, mesh=COARSE, occupants=False))
    bare = interface_nodes(layout, vehicle.without_occupants().occupants, MBDOptions())
    assert interface_nodes(layout, vehicle.occupants, MBDOptions()) == bare
    nodes = interface_nodes(layout, vehicle.occupants, MBDOptions(occupant_interface="nodes"))
    assert set(nodes) - set(bare) == set(vehicle.occupants["driver"].nodes)
    with pytest.raises(InputError, match="occupant_interface must be one of"):
        interface_nodes(layout, vehicle.occupants, MBDOptions(occupant_interface="all"))


# (iii) the gravity settle -----------------------------------------------------------------------
@pytest.fixture(scope="module")
def settled(mbd):
    return mbd, settle(mbd)


def _spring_lengths(vm):
    return np.array([vm.mbs.GetObjectOutput(vm.spring(c).spring,
                                            exu.OutputVariableType.Distance)
                     - vm.spring(c).connector.initial_length for c in vm.corners])


@pytest.mark.slow
def test_gravity_settle_with_occupants_matches_eqs_6_2_6_3(vehicle, settled, fe_pair):
    vm, r = settled
    laden, bare = fe_pair
    total, com = _closed_form_centre(bare.model.structural_mass(), bare.model.centre_of_mass(),
                                     vehicle.occupants)
    x = {c: vm.ground[c].xyz[0] for c in vm.corners}
    x_front, x_rear = (x["LF"] + x["RF"]) / 2, (x["LR"] + x["RR"]) / 2
    a1, a2 = x_front - com[0], com[0] - x_rear             # Eqs. 6.2/6.3
    eq = {"front": total * G * a2 / (2 * (a1 + a2)), "rear": total * G * a1 / (2 * (a1 + a2))}
    loads = r.vertical_load()
    assert sum(loads.values()) == pytest.approx(total * G, rel=1e-9)
    for c, f in loads.items():
        expected = eq["front" if c.endswith("F") else "rear"]
        assert f == pytest.approx(expected, rel=0.005), (c, f, expected)   # measured 0.19 %
        assert r.expected_z[c] == pytest.approx(expected, rel=1e-9)
    assert r.total_mass == pytest.approx(total) and r.occupant_mass == 135.0
    assert loads["LR"] > loads["LF"]             # the engine puts the weight on the rear
    assert loads["LF"] == pytest.approx(loads["RF"], rel=1e-9)


@pytest.mark.slow
def test_occupants_weight_reaches_the_suspension_through_the_chassis(settled):
    vm, _ = settled
    total = sum(pickup_forces_now(vm).values())
    weight = (vm.chassis_mass + vm.occupant_mass) * G
    np.testing.assert_allclose(total, [0.0, 0.0, -weight], atol=1e-7 * weight)


@pytest.mark.slow
def test_spring_preload_keeps_the_bare_ride_height(vehicle, settled):
    """Without the preload the laden car would settle 14.5 mm (front) and 10.5 mm (rear)
    lower on its springs, and once the contact patches slide the rear runs onto its stops."""
    vm, _ = settled
    laden = _spring_lengths(vm)
    bare = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE, occupants=False))
    settle(bare)
    assert np.abs(laden - _spring_lengths(bare)).max() < 0.5e-3      # measured 0.19 mm
    assert all(t < 0 for t in vm.spring_preload.values())            # compression
    assert vm.spring_preload["LR"] < vm.spring_preload["LF"]         # the rear carries more
    assert not bare.spring_preload


# (iv) linearised multibody against the FE twin ----------------------------------------------------
@pytest.mark.slow
def test_linearised_frequencies_with_occupants_agree_with_the_fe_twin(vehicle):
    twin = twin_modes(fe_twin(vehicle, MESH), 14)
    assert set(twin.vehicle_model.occupants) == {"driver", "engine"}
    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=MESH, gravity=(0.0, 0.0, 0.0)))
    assert not any(vm.spring_preload.values())                       # no gravity, no preload
    f = mbd_frequencies(vm)
    rel = f[:14] / twin.frequencies_hz - 1
    wanted = {}
    for i, k in enumerate(twin.kinds):
        wanted.setdefault(k, i)
    assert {"heave", "pitch", "roll"} <= set(wanted), twin.kinds
    assert np.abs(rel).max() < 0.02, rel                             # measured 0.45 %
    # the occupants lower the ride modes: heave, pitch, roll near 3 Hz, not 6-7 Hz
    assert all(2.0 < twin.frequencies_hz[wanted[k]] < 4.5 for k in ("heave", "pitch", "roll"))


# (v) closed forms -------------------------------------------------------------------------------
@pytest.mark.slow
def test_engine_mount_modes_on_a_held_chassis(vehicle):
    engine = vehicle.occupants["engine"]
    xyz = _positions(vehicle, engine.nodes)
    closed, _ = of.mount_modes(engine, np.array([xyz[n] for n in engine.nodes]))
    alone = held_mount_frequencies(engine, xyz)
    np.testing.assert_allclose(alone, closed, rtol=1e-5)
    # in the vehicle: the rigid chassis held by the ground, the engine's modes among its modes
    import exudyn.itemInterface as eii

    vm = build_vehicle_mbd(vehicle, MBDOptions(mesh=COARSE, rigid_chassis=True,
                                               gravity=(0.0, 0.0, 0.0)))
    ground = vm.mbs.AddObject(eii.ObjectGround())
    m0 = vm.mbs.AddMarker(eii.MarkerBodyRigid(bodyNumber=ground, localPosition=list(vm.origin)))
    m1 = vm.mounts[CHASSIS].rigid_marker(CHASSIS, vm.origin, np.eye(3))
    vm.mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m0, m1], constrainedAxes=[1] * 6))
    vm.mbs.Assemble()
    f = mbd_frequencies(vm)
    for fc in closed:                                   # 12.33 ... 27.46 Hz
        assert np.min(np.abs(f - fc)) < 1e-4 * fc, (fc, f)


def test_rigid_chassis_ride_modes_with_occupants_against_the_closed_form(vehicle):
    """As tests/test_suspension_fe.py for the bare car: the closed form counts the occupants
    as sprung mass; measured heave -0.2 %, pitch -2.2 % (bare car -4.8 %, -6.7 %: the
    suspension's own mass matters less under 135 kg more)."""
    from dataclasses import replace


    s = vehicle.require_suspension()
    held = replace(s, rack=replace(s.rack, stiffness=1000 * s.rack.stiffness))
    study = sm.run(vehicle.with_variant("rigid"), 6, mesh=COARSE, tyre_guides=False,
                   suspension=held)
    mass, _, _, _ = sm.sprung_properties(study.vehicle_model)
    assert mass == pytest.approx(study.vehicle_model.chassis.chassis_mass() + 135.0, rel=1e-9)
    for kind in ("heave", "pitch"):
        fe, closed = study.first[kind][1], study.closed_form_hz[kind]
        assert -0.05 < fe / closed - 1 < 0.0, kind


def test_cli_modal_with_suspension_and_no_occupants(tmp_path):
    def run(*extra):
        out = tmp_path / ("m" + "".join(extra))
        result = CliRunner().invoke(app, ["modal", str(EXAMPLE), "--with-suspension",
                                          "--modes", "4", "--order", "1", "--elements", "2",
                                          "--out", str(out), *extra])
        assert result.exit_code == 0, result.output
        return json.loads((out / "summary.json").read_text())

    laden, bare = run(), run("--no-occupants")
    assert laden["occupants"] == ["driver", "engine"] and bare["occupants"] == []
    assert laden["mass_kg"] == pytest.approx(bare["mass_kg"] + 135.0, rel=1e-9)
    assert laden["first_modes_hz"]["heave"] < bare["first_modes_hz"]["heave"]
