"""Load distillation (analyses/loads/distill.py) and the Dask batch of ``chassisfe loads``: the
recorded loads balance the chassis, the distilled cases balance under inertia relief, the
FFRF body's deformation matches its equivalent static load case where the car is static or
cruising (the dynamic part flagged elsewhere), and one failing task of a batch loses nothing
else. Short manoeuvres on a coarse mesh (as tests/test_bump.py), on the statically complete
chassis basis (``all_pickups``), so what is left between the FFRF body and the static case is
the recording, the load case and the dynamics."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla

from chassis_balance import force_imbalance

from chassisfe.manoeuvres.bump import BumpOptions, run
from chassisfe.analyses.loads.condensed_solver import CondensedSolver
from chassisfe.analyses.loads.distill import TOLERANCE, distill
from chassisfe.analyses.loads.study import Task, make_tasks, run_batch
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres.contract import SolverSettings

pytest.importorskip("exudyn")
pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
COARSE = MeshOptions(order=1, elements_per_member=2)
SHORT = dict(ramp_time=0.5, hold_time=0.3, pad=0.02, after=0.15, mesh=COARSE, n_modes=10)
# Newton's relative tolerance 1e-6, not the bump's default 1e-5: the chassis balances to the
# Newton residual (3e-5 of the largest pickup load at 1e-5, measured), and the balance test
# below checks the recorded loads' signs at 1e-5.
COMPLETE = dict(SHORT, all_pickups=True, solver=SolverSettings(newton_tolerance=1e-6))
CRUISE = 0.79            # s after the settle: at speed, before the bump (ramp 0.5 + hold 0.3)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def _distilled(vehicle, **options):
    result = run(vehicle, BumpOptions(**COMPLETE, **options))
    gravity = result.record.manoeuvre.gravity_time
    return result, distill(result, extra_times=(gravity, gravity + CRUISE))


@pytest.fixture(scope="module")
def bump(vehicle):
    return _distilled(vehicle)


@pytest.fixture(scope="module")
def kerb(vehicle):
    """The single-wheel bump under the left front wheel."""
    return _distilled(vehicle, corners=("LF",))


def test_recorded_loads_balance_the_chassis(bump):
    """Pickups, occupants, the drive and gravity give the chassis its m a at every sample:
    the signs of the recorded joint reactions (history.DYNAMIC_JOINT_SIGN), the occupants'
    loads and the drive force (DRIVE_SIGN) are right."""
    result, _ = bump
    ds, vm = result.dataset, result.vehicle_mbd
    total = force_imbalance(ds, vm)
    largest = np.abs(ds["pickup_force"].values).max()
    assert np.abs(total).max() < 1e-5 * largest
    # the new channels are there, with units
    for name in ("chassis_a", "chassis_omega", "chassis_alpha", "modal_q", "occupant_load",
                 "pickup_moment", "drive_force"):
        assert ds[name].attrs["units"] and ds[name].attrs["description"]
    assert ds.sizes["mode"] == vm.reduction.basis.n_modes
    assert "driver:coupling" in ds["attachment"].values
    # the driver's weight on the chassis at rest (SAE z down)
    drv = ds["occupant_load"].sel(attachment="driver:coupling").values[0]
    assert drv[2] == pytest.approx(77.0 * 9.81, rel=0.02)


def _moment_about_centre(ds, vm) -> np.ndarray:
    """(time, 3) moment of every recorded load on the chassis about its centre of mass:
    pickup forces at the pickups (their recorded positions) and their moments, the
    occupants' loads at the coupling centre and the mount nodes (reference positions carried
    by the frame: their elastic displacement is not recorded)."""
    from chassisfe.mbd.occupants import coupling_centre

    R, com = ds["chassis_rot"].values, vm.origin + ds["chassis_x"].values
    fe = vm.fe.bare_chassis.model

    def at(x):
        return com + np.einsum("nij,j->ni", R, np.asarray(x) - vm.origin)
    M = np.zeros((ds.sizes["time"], 3))
    for k, p in enumerate(ds["pickup"].values):
        arm = fe.xyz[fe.node(str(p))] + ds["node_u"].sel(node=p).values - com
        M += np.cross(arm, ds["pickup_force"].values[:, k]) + ds["pickup_moment"].values[:, k]
    for k, key in enumerate(ds["attachment"].values):
        name, place = str(key).split(":", 1)
        if place == "coupling":
            o = vm.occupants[name].occupant
            x = coupling_centre(o, [fe.xyz[fe.node(n)] for n in o.coupling.nodes])
        else:
            x = fe.xyz[fe.node(place)]
        load = ds["occupant_load"].values[:, k]
        M += np.cross(at(x) - com, load[:, :3]) + load[:, 3:]
    return M


def test_sparse_inertia_relief_is_the_dense_condensed_system(bump):
    """The check's static solve and energies, made without the dense K3 (one sparse LU of
    the uncondensed saddle-point system), are those of the dense condensed system
    [K3, M R; (M R)^T, 0] formed and factored here, to round-off."""
    result, d = bump
    solver = CondensedSolver(result.vehicle_mbd)
    cm = result.vehicle_mbd.reduction.condensed
    K3 = cm.K                                         # dense, formed here only
    Kr = solver.psi.T @ K3 @ solver.psi
    assert np.abs(Kr - solver.Kr).max() < 1e-12 * np.abs(Kr).max()
    R = cm.rigid_body_fields(about=cm.centre_of_mass())
    MR = cm.M @ R
    lu = sla.lu_factor(np.block([[K3, MR], [MR.T, np.zeros((6, 6))]]))
    for c in d.cases:
        F = solver.load_vector(c.case)
        a = np.linalg.solve(R.T @ MR, R.T @ F)
        dense = sla.lu_solve(lu, np.concatenate([F - MR @ a, np.zeros(6)]))[:len(F)]
        sparse = solver.static(c.case)
        assert np.abs(sparse - dense).max() < 1e-9 * np.abs(dense).max(), c.case.name
        assert solver.energy(sparse) == pytest.approx(0.5 * dense @ K3 @ dense, rel=1e-9)


@pytest.mark.parametrize("which", ["bump", "kerb"])
def test_recorded_moments_turn_the_chassis(which, request):
    """Euler's equations for the chassis about its centre of mass, M = J alpha + omega x J
    omega (J of the condensed chassis's masses; its elastic momentum is small): the pickup
    moments (the generic joints' torques, mbd/joint_loads.py), the forces' levers and the
    occupants' moments are right; the settled car is in moment equilibrium. The kerb strike
    rolls and yaws the car as well as pitching it."""
    result, _ = request.getfixturevalue(which)
    ds, vm = result.dataset, result.vehicle_mbd
    M = _moment_about_centre(ds, vm)
    cm = vm.reduction.condensed
    m = cm.M.diagonal().reshape(-1, 3)[:, 0]
    r = cm.xyz - cm.centre_of_mass()
    J = np.einsum("n,nij->ij", m, (r * r).sum(1)[:, None, None] * np.eye(3)
                  - np.einsum("ni,nj->nij", r, r))
    R = ds["chassis_rot"].values
    Jg = np.einsum("nij,jk,nlk->nil", R, J, R)
    w, a = ds["chassis_omega"].values, ds["chassis_alpha"].values
    H = np.einsum("nij,nj->ni", Jg, a) + np.cross(w, np.einsum("nij,nj->ni", Jg, w))
    assert np.abs(M - H).max() < 2e-3 * np.abs(H).max()
    settled = int(np.argmin(np.abs(ds["time"].values - result.record.manoeuvre.gravity_time)))
    assert np.linalg.norm(M[settled]) < 1e-5 * np.abs(ds["pickup_force"].values).max()


def test_distilled_cases_balance_under_inertia_relief(bump):
    _, d = bump
    assert len(d.cases) >= 4
    reasons = {r for c in d.cases for r in c.reasons}
    assert "peak strain energy" in reasons and "peak axle twist" in reasons
    assert any(r.startswith("peak |F| at") for r in reasons)
    for c in d.cases:
        assert c.force_unbalance < 0.01, (c.case.name, c.force_unbalance)
        assert c.moment_unbalance < 0.01, (c.case.name, c.moment_unbalance)
        assert c.full_fe_energy_j > 0 and c.static_energy_j > 0
        assert c.case.source["kind"] == "manoeuvre"


def test_ffrf_vs_static_is_reported(bump):
    """The check's own numbers are consistent: the dynamic part flags an instant, and on the
    complete basis the truncation is nil, so FFRF vs static is the dynamic part."""
    _, d = bump
    check = d.check()
    assert check["tolerance"] == TOLERANCE
    assert check["max_basis_truncation"] < 1e-3
    for c in d.cases:
        assert c.dynamic_significant == (c.ffrf_vs_basis_static > TOLERANCE)
        assert c.ffrf_vs_static == pytest.approx(c.ffrf_vs_basis_static, abs=1e-3)
        assert np.isfinite(c.ffrf_vs_static) and np.isfinite(c.ffrf_vs_basis_static)
    # the bump's strikes are dynamic: some instant says so
    assert check["dynamic_significant"] is True


@pytest.mark.parametrize("which", ["bump", "kerb"])
def test_static_and_cruising_states_match_their_static_cases(which, request):
    """Where nothing accelerates the chassis's modes (the settled car; at speed before the
    bump), the FFRF body's elastic field equals the static field of its equivalent load case
    on the condensed FE chassis within 5 % in the energy norm (measured 0.4 % and 3.1 %;
    before the generic-joint torques were read as exudyn defines them and the offset markers
    got their brackets, the settled car was 13 % off within the FFRF basis; the default basis
    adds a 22 % truncation, hence the complete one here)."""
    result, d = request.getfixturevalue(which)
    gravity = result.record.manoeuvre.gravity_time
    for t in (gravity, gravity + CRUISE):
        c = min(d.cases, key=lambda c: abs(c.time_s - t))
        assert abs(c.time_s - t) < 0.011
        assert c.ffrf_vs_static < TOLERANCE, (which, c.time_s, c.ffrf_vs_static)
        assert not c.dynamic_significant


def test_dask_batch_reports_a_failing_task_and_keeps_the_other(vehicle):
    """A task that fails in its worker (here: options make_tasks would refuse up front,
    given as a Task directly) is reported with its one-line error; the other is kept."""
    good = make_tasks(["bump"], {"speed": [11.176]}, dict(SHORT))[0]
    bad = Task("bump speed=-1.0", "bump", tuple({**dict(good.overrides), "speed": -1.0}.items()))
    tasks = [good, bad]
    seen = []
    results = run_batch(vehicle, tasks, n_workers=2,
                        progress=lambda r, done, total: seen.append((r.task.label, done)))
    assert [r.task.label for r in results] == ["bump speed=11.176", "bump speed=-1.0"]
    good, bad = results
    assert good.ok and good.distilled.cases and good.distilled.summary["completed"]
    assert not bad.ok and "speed" in bad.error and "InputError" in bad.error
    assert sorted(d for _, d in seen) == [1, 2]


def test_the_drive_torque_on_the_frame_is_in_the_slip_tyre_cases(vehicle):
    """Braking on the slip tyre (short): the speed ramp's drive torque is reacted on the
    chassis's floating frame (engine and differential), which no pickup carries; the distilled
    cases carry it as an angular acceleration (alpha - J^-1 T), so the recorded loads balance
    the chassis (1001 N m of moment left in the ramp without it, 0.28 of the largest pickup
    load times the chassis's size) and the FFRF body's dynamic part at the ramp's instant is
    small (measured 0.4-2.8 %)."""
    from chassisfe.manoeuvres import braking
    from chassisfe.manoeuvres.simulate import simulate

    r = simulate(vehicle, braking.BrakingOptions(
        speed=5.0, ramp_time=0.8, hold_time=0.1, end_speed=3.0, n_modes=10, mesh=COARSE))
    assert r.completed
    m, ds = r.record.manoeuvre, r.dataset
    t = ds["time"].values
    ramp = (t > m.ramp_start + 0.1) & (t < m.ramp_start + m.ramp_time - 0.1)
    torque = np.linalg.norm(ds["frame_torque"].values[ramp], axis=1)
    assert torque.min() > 100.0                        # N m: m a r of the ramp, ~1000
    middle = m.ramp_start + 0.5 * m.ramp_time
    d = distill(r, extra_times=(m.gravity_time, middle))
    case = min(d.cases, key=lambda c: abs(c.time_s - middle))
    assert np.linalg.norm(case.case.source["frame_torque_nm"]) > 100.0
    assert case.moment_unbalance < 1e-4                # measured 2e-6
    # elsewhere the chassis's elastic inertia (which the frame's Euler equations leave out)
    # is what remains: measured up to 2.8e-4 in moment, as on the coarse bumps (~2e-3)
    assert max(c.moment_unbalance for c in d.cases) < 2e-3
    assert max(c.force_unbalance for c in d.cases) < 1e-5
    assert case.ffrf_vs_basis_static < TOLERANCE
