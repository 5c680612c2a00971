"""Sizing optimisation (docs/optimisation.md): the sensitivities against central finite
differences, the responses against the standard studies, the 10-bar truss against its
published optimum, design.yaml's one-line errors, the resize variant, and the CLI."""

from __future__ import annotations

import json

import numpy as np
import pytest
from typer.testing import CliRunner
from sensitivities import RESPONSES, central_differences

from chassisfe.analyses.modal import free_free as modal
from chassisfe.analyses.strength import study as strength
from chassisfe.analyses.statics import twist
from chassisfe.analyses.design.optimise import minimise
from chassisfe.analyses.design.sizing import SizingModel
from chassisfe.analyses.design.ten_bar import (PUBLISHED_STRESS_ONLY_LB, PUBLISHED_WEIGHT_LB,
                                               TenBarTruss)
from chassisfe.analyses.statics.twist import twist_load_case
from chassisfe.assembly.chassis import build_chassis
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.design_file import load_design, parse_design
from chassisfe.io.loadcases_file import loadcases_text
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.loadcases import LoadCase
from paths import EXAMPLE

G = 9.80665


def _cases():
    """Two hand-written cases touching every term of the load: nodal forces and moments,
    gravity, a linear and an angular acceleration, an angular velocity."""
    bump = LoadCase("bump", {"FLCAF1": (0.0, 0.0, -2000.0), "FLCAF2": (0.0, 0.0, -2000.0),
                             "RLCAF1": (0.0, 0.0, -1500.0), "RLCAF2": (0.0, 0.0, -1500.0, 0.0,
                                                                       20.0, 0.0)},
                    acceleration=(0.0, 0.0, -2 * G))
    turn = LoadCase("turn", {"FUCAF1": (300.0, 900.0, -400.0), "RUCAF2": (-200.0, 700.0, 300.0)},
                    acceleration=(-5.0, 12.0, 0.0), angular_acceleration=(3.0, -2.0, 5.0),
                    angular_velocity=(0.1, 0.2, 0.8))
    return [bump, turn]


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def design(vehicle):
    return load_design(EXAMPLE / "design.yaml", vehicle.frame)


@pytest.fixture(scope="module")
def sizing(vehicle, design):
    return SizingModel(vehicle, design, _cases())


def test_sensitivities_match_central_differences(sizing):
    rng = np.random.default_rng(3)
    x = sizing.x0 * (1 + 0.05 * rng.standard_normal(len(sizing.x0)))
    ev = sizing.evaluate(x)
    # an OD and a wall of a ruled hoop, a bracing, a side-impact and an unregulated group
    for j in (0, 1, 8, 15, 28, 41):
        fds = central_differences(sizing, x, j, 1e-4 * x[j])
        for name in RESPONSES:
            fd = fds[name]
            an = getattr(ev, "d" + name)[j]
            assert abs(an - fd) <= 1e-4 * abs(fd), (j, name, an, fd)
        fd = fds["bays"]
        assert np.abs(ev.dbays[:, j] - fd).max() <= 1e-4 * np.abs(fd).max(), j


def test_responses_equal_the_strength_and_modal_studies(vehicle, design, sizing):
    """The six determinate supports give inertia relief's stresses; the twist is Table 4.1's
    (``chassisfe twist``, rigid spiders); the torsion mode is modal's; mass the chassis's."""
    ev = sizing.evaluate(sizing.x0, gradients=False)
    mesh = MeshOptions(order=2, elements_per_member=design.elements_per_member)
    cases = _cases() + [twist_load_case(vehicle, design.twist_force_n)]
    st = strength.run(vehicle, cases, mesh, design.effective_length)
    # the sizing constraint covers the twist case too: compare over every case
    assert ev.min_rf == pytest.approx(st.minimum(stiffness=True)["reserve_factor"], rel=1e-8)
    mo = modal.run_free_free(vehicle, 10, mesh)
    assert ev.frequency == pytest.approx(mo.first["torsion"][1], rel=1e-8)
    assert ev.mass == pytest.approx(build_chassis(vehicle, mesh).chassis_mass(), rel=1e-12)
    # Table 4.1, spider; Eq. 4.1's arcsin against its linearisation: theta^2 / 6 ~ 5e-6
    tw = twist.run(vehicle, loads=[design.twist_force_n], mesh=mesh)
    assert ev.twist == pytest.approx(tw.stiffness_nm_per_deg, rel=2e-5)
    np.testing.assert_allclose(ev.bays, tw.bay_stiffness_nm_per_deg[sizing.bay_index],
                               rtol=2e-5)
    np.testing.assert_allclose(np.degrees(ev.station_angles * sizing.torque),
                               tw.angle_deg[:, 0], rtol=2e-5)


@pytest.mark.parametrize("limit, published", [(2.0, PUBLISHED_WEIGHT_LB),
                                              (None, PUBLISHED_STRESS_ONLY_LB)])
def test_ten_bar_truss_reaches_the_published_optimum(limit, published):
    truss = TenBarTruss(limit)
    A = truss.x0 * (1 + 0.3 * np.random.default_rng(0).random(10))
    _, _, _, dg = truss.responses(A)
    j, h = 3, 1e-4 * A[3]
    Ap, Am = A.copy(), A.copy()
    Ap[j] += h
    Am[j] -= h
    fd = (truss.responses(Ap)[2] - truss.responses(Am)[2]) / (2 * h)
    assert np.abs(fd - dg[:, j]).max() <= 1e-6 * np.abs(fd).max()
    result = minimise(truss, maxiter=300, ftol=1e-10)
    weight = truss.weight(result.x)
    assert abs(weight - published) <= 0.005 * published
    assert np.all(truss.responses(result.x)[2] >= -1e-4)      # SLSQP: 4e-5 of a limit


BASE = """catalogue:
  units: in
  sizes: [[0.625, 0.035], [1.0, 0.049], [1.0, 0.065], [1.0, 0.095]]
rules:
  units: mm
  sizes:
    A: {od: 25.0, wall: 2.0, area: 173, inertia: 11320}
groups:
  FH: {rule: A}
"""


@pytest.mark.parametrize("text, line, field, message", [
    (BASE.replace("[1.0, 0.095]]", "[1.0, 0.6]]"), 3, "catalogue.sizes[3]", "half the OD"),
    (BASE.replace("units: in", "units: ft"), 2, "catalogue.units", "unknown length unit"),
    (BASE + "  XX: {}\n", 10, "groups.XX.lines", "no line-file group"),
    (BASE + "  MH: {rule: Z}\n", 10, "groups.MH.rule", "unknown rule size"),
    (BASE + "  FH2: {lines: [FH]}\n", 10, "groups.FH2.lines", "already in design group"),
    (BASE + "  REAR_SIDE: {section: '999035'}\n", 10, "groups.REAR_SIDE.section",
     "no member of section"),
    (BASE.replace("inertia: 11320", "inertia: 99999"), 9, "groups.FH.rule",
     "no catalogue size meets"),
    (BASE + "targets:\n  twist_stiffness: {min_nm_per_deg: -1}\n", 11,
     "targets.twist_stiffness.min_nm_per_deg", "must be positive"),
    (BASE + "targets:\n  frequency: {}\n", 11, "targets.frequency", "unknown field"),
    (BASE + "analysis: {elements_per_member: 0}\n", 10, "analysis.elements_per_member",
     "whole number"),
])
def test_design_file_errors_are_one_line(vehicle, text, line, field, message):
    with pytest.raises(InputError) as info:
        parse_design(text, "d.yaml", vehicle.frame)
    s = str(info.value)
    assert s.startswith(f"d.yaml:{line}: {field}:") and message in s and "\n" not in s, s


def test_design_file_reads_the_example(vehicle, design):
    assert len(design.groups) == 24
    hoop = design.groups[0]
    assert hoop.rule == "A" and all(design.rules["A"].admits(s) for s in hoop.sizes)
    assert [f"{s.od / 0.0254:.3f}x{s.wall / 0.0254:.3f}" for s in hoop.sizes] == ["1.000x0.095"]
    sizes = {f"{s.od / 0.0254:.3f}x{s.wall / 0.0254:.3f}" for s in design.groups[3].sizes}
    assert "1.000x0.065" in sizes and "1.000x0.049" not in sizes       # rule B: area 114


def test_semimonocoque_design_reads_against_its_frame(vehicle):
    semi = vehicle.with_variant("semimonocoque")
    design = load_design(EXAMPLE / "design_semimonocoque.yaml", semi.frame)
    assert {g.name for g in design.groups} >= {"SB", "FRONT_RINGS", "FH", "MH"}
    assert design.elements_per_member == 4
    with pytest.raises(InputError, match="no line-file group 'SIM_UPPER'"):
        load_design(EXAMPLE / "design.yaml", semi.frame)


def test_resize_variant(tmp_path, vehicle):
    folder = tmp_path / "car"
    folder.mkdir()
    for f in EXAMPLE.iterdir():
        if f.is_file():
            (folder / f.name).write_bytes(f.read_bytes())
    text = (folder / "vehicle.yaml").read_text()
    (folder / "vehicle.yaml").write_text(text + "  light:\n    resize:\n"
                                         "      - {group: REAR_SIDE, from: '750035', to: "
                                         "'625035'}\n      - {group: FH, to: '1000083'}\n")
    v = load_vehicle(folder).with_variant("light")
    rear = {m.section for m in v.frame.members if m.group == "REAR_SIDE"}
    assert rear == {"625035"}
    assert {m.section for m in v.frame.members if m.group == "FH"} == {"1000083"}
    assert v.frame.tube_mass() < vehicle.frame.tube_mass()
    (folder / "vehicle.yaml").write_text(text + "  bad:\n    resize:\n"
                                         "      - {group: NOPE, to: '625035'}\n")
    with pytest.raises(InputError, match="no line group 'NOPE'"):
        load_vehicle(folder)


@pytest.mark.slow
def test_cli_optimise_small(tmp_path):
    loads = tmp_path / "loadcases.yaml"
    loads.write_text(loadcases_text(_cases()))
    out = tmp_path / "opt"
    result = CliRunner().invoke(app, ["optimise", str(EXAMPLE), "--loads", str(loads),
                                      "--out", str(out), "--generations", "1",
                                      "--pop-size", "4", "--workers", "1", "--maxiter", "8",
                                      "--no-check"])
    assert result.exit_code == 0, result.output
    summary = json.loads((out / "summary.json").read_text())
    # a line per SLSQP iteration with the mass and the worst constraint (issue 27 item 6)
    lines = [s.strip() for s in result.stderr.splitlines() if s.strip().startswith("SLSQP ")]
    assert lines[0].startswith("SLSQP 0/8: ")
    rows = (out / "history.csv").read_text().splitlines()[1:]
    assert len(lines) == len(rows) and [r.split(",")[0] for r in rows[:2]] == ["0", "1"]
    assert " kg, worst constraint " in lines[-1] and "left" in lines[-1]
    # and lines for the later phases: the discrete repair's moves, each NSGA-II generation
    later = [s.strip() for s in result.stderr.splitlines()]
    discrete = [s for s in later if s.startswith("discrete ") and " evaluations: " in s]
    assert discrete and discrete[0].startswith("discrete 1/2000 evaluations: ")
    assert "rounded up: " in discrete[0]
    told = {s.split("; ", 1)[1] for s in discrete}
    assert set(summary["discrete"]["moves"]) <= told       # every move kept, as it was kept
    assert [s.split(":")[0] for s in later if s.startswith("NSGA-II")] == [
        "NSGA-II", "NSGA-II 1/1"]
    assert summary["discrete"]["feasible"]
    assert summary["discrete"]["mass_kg"] < summary["initial"]["mass_kg"]
    for name in ("gauges.csv", "history.csv", "convergence.png", "pareto.png", "pareto.csv",
                 "twist.png", "twist.csv", "vehicle/vehicle.yaml"):
        assert (out / name).is_file(), name
    v = load_vehicle(out / "vehicle").with_variant("optimised")
    assert v.frame.tube_mass() == pytest.approx(summary["discrete"]["mass_kg"], rel=1e-9)


@pytest.mark.slow
def test_nsga2_on_a_dask_scheduler_address(sizing):
    """``--scheduler ADDRESS``: the population evaluated on an external cluster equals the
    in-process evaluation, and the front is non-dominated."""
    from dask.distributed import LocalCluster

    from chassisfe.analyses.design import pareto

    rng = np.random.default_rng(0)
    X = np.column_stack([rng.integers(0, len(g.sizes), 4) for g in sizing.design.groups])
    with LocalCluster(n_workers=1, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster:
        with pareto.dask_client(cluster.scheduler_address) as client:
            evaluator = pareto.DaskEvaluator(client, sizing)
            np.testing.assert_allclose(evaluator(X), pareto.evaluate_batch(sizing, X),
                                       rtol=1e-12)
            front = pareto.nsga2(sizing, evaluator, pop_size=6, generations=2)
    assert len(front.mass) >= 1 and np.all(np.diff(front.mass) >= 0)
    assert np.all(np.diff(front.twist) > 0)          # heavier only if stiffer


@pytest.mark.slow
def test_most_torsion_frequency_at_the_hand_made_mass(sizing):
    """analyses/design/frequency_study.py on the Base: SLSQP maximising the torsion frequency at
    mass <= the hand-made mass ends feasible (mass cap, tube KS, rule sizes) with a higher
    frequency than the hand-made gauges, and its objective's gradient is -df/f0."""
    from chassisfe.analyses.design.frequency_study import MaxFrequencyProblem
    from chassisfe.analyses.design.optimise import minimise

    initial = sizing.evaluate(sizing.x0, gradients=False)
    problem = MaxFrequencyProblem(sizing, 1.0, initial.mass, initial.frequency)
    f, df, g, dg = problem.responses(problem.x0)
    ev0 = problem.last
    assert f == pytest.approx(-ev0.frequency / initial.frequency)
    np.testing.assert_allclose(df, -ev0.dfrequency / initial.frequency)
    assert g[0] == pytest.approx(1 - ev0.mass / initial.mass) and len(g) == len(dg)
    result = minimise(problem, maxiter=40)
    ev = sizing.evaluate(result.x, gradients=False)
    g, _ = problem.constraints(ev, gradients=False)
    assert ev.mass <= initial.mass * (1 + 1e-5)
    assert g.min() > -1e-5
    assert ev.frequency > initial.frequency + 1.0
