"""Progress that helps (issue 27 item 6): the multibody build tells its stages in order with
done == total at the end, the optimiser a line per SLSQP iteration with the mass and the worst
constraint, the fit a line per run with its objective and parameters; off a terminal they
are plain lines (no cursor movement, no colour codes), with -q nothing."""

from __future__ import annotations

import io
import re

import pytest
from rich.console import Console
from rich.progress import Progress

from chassisfe.analyses.design.optimise import minimise
from chassisfe.analyses.design.ten_bar import TenBarTruss
from chassisfe.commands import _progress
from chassisfe.mbd.build_progress import BUILD_STAGES, BUILT, BuildProgress
from chassisfe.mbd.cache import CACHED_STAGE

from cli_runner import run_cli
from paths import EXAMPLE

MISS = [*BUILD_STAGES, BUILT]
HIT = ["FE vehicle assembly", "occupants", CACHED_STAGE, "exudyn assembly", BUILT]


@pytest.fixture
def plain(monkeypatch):
    """The progress console as a pipe: not a terminal; returns its text so far."""
    buf = io.StringIO()
    monkeypatch.setattr(_progress, "console", Console(file=buf, width=200))
    return buf


def _calls():
    seen = []
    return seen, lambda stage, done, total: seen.append((stage, done, total))


def _check_sequence(seen, stages):
    assert [s for s, _, _ in seen] == stages
    done = [d for _, d, _ in seen]
    assert done == sorted(done) and done[0] == 0.0
    assert seen[-1][1] == seen[-1][2] > 0                     # done == total at the end
    assert all(d <= t for _, d, t in seen)


def test_build_progress_bookkeeping():
    seen, cb = _calls()
    p = BuildProgress(cb)
    for stage in MISS[:-1]:
        p(stage)
    p.finish()
    _check_sequence(seen, MISS)
    assert seen[-1][2] == pytest.approx(sum(BUILD_STAGES.values()))
    seen, cb = _calls()                    # a hit drops the condensation and the mode basis
    p = BuildProgress(cb)
    for stage in HIT[:-1]:
        p(stage)
    p.finish()
    _check_sequence(seen, HIT)
    assert seen[-1][2] < sum(BUILD_STAGES.values()) - BUILD_STAGES["mode basis"]
    # an unreadable cache file: the load, then the rebuild
    seen, cb = _calls()
    p = BuildProgress(cb)
    for stage in ("FE vehicle assembly", "occupants", CACHED_STAGE, "condensation",
                  "mode basis", "exudyn assembly"):
        p(stage)
    p.finish()
    assert seen[-1][1] == seen[-1][2] > sum(BUILD_STAGES.values())


@pytest.mark.slow
def test_build_tells_every_stage_in_order(tmp_path, monkeypatch):
    """A real build (2-node beams, 2 per member): every stage, in order, a miss then a hit."""
    pytest.importorskip("exudyn")
    from chassisfe.fe.mesh import MeshOptions
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd.options import MBDOptions
    from chassisfe.mbd.vehicle import build_vehicle_mbd

    monkeypatch.setenv("CHASSISFE_CACHE_DIR", str(tmp_path))
    vehicle = load_vehicle(EXAMPLE)
    options = MBDOptions(mesh=MeshOptions(order=1, elements_per_member=2))
    for stages in (MISS, HIT):
        seen, cb = _calls()
        build_vehicle_mbd(vehicle, options, progress=cb)
        _check_sequence(seen, stages)


def test_build_lines_off_a_terminal(plain):
    show = _progress.BuildDisplay()
    seen, cb = _calls()
    p = BuildProgress(lambda *a: (cb(*a), show(*a)))
    for stage in MISS[:-1]:
        p(stage)
    p.finish()
    lines = plain.getvalue().splitlines()
    assert len(lines) == len(MISS)
    assert re.fullmatch(r"  building the model: condensation \(stage 3\), \d+\.\d s elapsed, "
                        r"about \d+\.\d s left", lines[2]), lines[2]
    assert re.fullmatch(r"  model built \(5 stages\), \d+\.\d s elapsed", lines[-1])
    assert "\x1b" not in plain.getvalue() and "\r" not in plain.getvalue()


def test_build_row_on_a_terminal():
    buf = io.StringIO()
    term = Console(file=buf, force_terminal=True, width=120)
    with Progress(*_progress.manoeuvre_columns(), console=term, auto_refresh=False) as bar:
        p = BuildProgress(_progress.BuildDisplay(bar))
        p("FE vehicle assembly")
        task = bar.tasks[0]
        assert task.description == "building the model: FE vehicle assembly"
        assert not task.finished
        p("occupants")
        p.finish()
        assert task.description == "model built" and task.finished
    assert "model built" in buf.getvalue()


def test_build_estimate():
    assert _progress.build_left(0.0, 0.0, 2.0, 0.0) == 2.0          # the example's times
    assert _progress.build_left(3.0, 1.0, 2.0, 2.0) == 1.0          # twice as slow: 4 s
    assert _progress.build_left(9.0, 1.0, 2.0, 2.0) == 0.0
    assert _progress.items_left(10.0, 2, 5) == 15.0 and _progress.items_left(1.0, 0, 5) is None
    assert _progress.clock(3725) == "1:02:05" and _progress.clock(None) == "-:--"
    assert _progress.clock(4.24) == "4.2 s" and _progress.clock(61) == "1:01"


def test_manoeuvre_progress_off_a_terminal_and_quiet(plain, monkeypatch):
    """The command's glue (``run_manoeuvre``) with the build and the run stood in for."""
    from chassisfe.manoeuvres import simulate as sim

    def fake(vehicle, options, progress=None, build_progress=None):
        p = BuildProgress(build_progress)
        for stage in HIT[:-1]:
            p(stage)
        p.finish()
        for t in (0.0, 0.5, 1.0):
            progress(t, 1.0, "settle")
        return "result"
    monkeypatch.setattr(sim, "simulate", fake)
    assert _progress.run_manoeuvre(None, None) == "result"
    text = plain.getvalue()
    assert "building the model: mode basis from the cache (stage 3)" in text
    assert "t = 1.000 / 1.000 s" in text and "\x1b" not in text and "\r" not in text
    plain.truncate(0)
    plain.seek(0)
    _progress.console.quiet = True
    assert _progress.run_manoeuvre(None, None) == "result"
    assert plain.getvalue() == ""


def test_an_iteration_line_per_slsqp_iteration(plain):
    truss = TenBarTruss(2.0)
    result = minimise(truss, maxiter=4, progress=_progress.IterationLines())
    lines = plain.getvalue().splitlines()
    assert len(lines) == len(result.history) >= 3
    assert re.fullmatch(r"  SLSQP 0/4: objective 4196.47, worst constraint g\[25\] -0.97 "
                        r"\(infeasible\), \d+\.\d s elapsed", lines[0]), lines[0]
    assert lines[1].startswith("  SLSQP 1/4: objective ") and lines[1].endswith(" left")
    assert [r["iteration"] for r in result.history] == list(range(len(lines)))
    row = {"mass_kg": 24.5123, "objective": 0.9, "max_violation": 0.0, "min_reserve_factor": 1.5,
           "worst_constraint": "strength (KS)", "worst_value": 0.012}
    assert _progress.iteration_text(3, 200, row, 4.2, 190.0) == (
        "SLSQP 3/200: 24.512 kg, worst constraint strength (KS) +0.012 (feasible), min RF "
        "1.500, 4.2 s elapsed, at most 3:10 left")


def test_an_evaluation_line_per_run(plain):
    show = _progress.EvaluationLines()
    show(1, 37, {"front_spring_rate": 35000.0, "tube_stiffness:FH": 2.0e11}, 1.07639)
    show(2, 37, {"front_spring_rate": 35350.0, "tube_stiffness:FH": 2.0e11}, 0.5)
    lines = plain.getvalue().splitlines()
    assert re.fullmatch(r"  evaluation 1 of at most 37: objective 1.07639; front_spring_rate "
                        r"35000 N/m, tube_stiffness:FH 2e\+11 Pa; \d+\.\d s elapsed, at most "
                        r"\d+\.\d s left", lines[0]), lines[0]
    assert lines[1].startswith("  evaluation 2 of at most 37: objective 0.5; ")


def _optimise(tmp_path, *flags):
    from test_optimise import _cases
    from chassisfe.io.loadcases_file import loadcases_text

    loads = tmp_path / "loadcases.yaml"
    loads.write_text(loadcases_text(_cases()))
    return run_cli([*flags, "optimise", str(EXAMPLE), "--loads", str(loads), "--out",
                    str(tmp_path / "out"), "--generations", "0", "--maxiter", "1",
                    "--no-check", "--discrete-seconds", "0.1"])


@pytest.mark.slow
def test_optimise_quiet_shows_no_iterations(tmp_path):
    """-q: not the iterations (tests/test_optimise.py's CLI run checks them shown)."""
    assert _optimise(tmp_path, "-q").stderr == ""


def test_quiet_lines(plain):
    _progress.console.quiet = True
    _progress.IterationLines()(0, 5, {"objective": 1.0, "max_violation": 0.0})
    _progress.EvaluationLines()(1, 5, {"front_spring_rate": 1.0}, 1.0)
    _progress.BuildDisplay()("occupants", 0.3, 2.0)
    assert plain.getvalue() == ""


def test_refresh_loads_passes_are_headed(plain):
    show = _progress.IterationLines()
    for n in (1, 2):
        show(0, 3, {"mass_kg": 27.9, "max_violation": 0.0, "objective": 1.0, "pass": n})
    lines = plain.getvalue().splitlines()
    assert lines[0] == "  optimisation 1 of 2" and lines[2].startswith("  optimisation 2 of 2")
    assert lines[3].startswith("  SLSQP 0/3: 27.900 kg, worst constraint ? +0 (feasible)")


def test_later_phase_lines():
    """The discrete repair's, NSGA-II's, the checks' and the refresh's lines: the budget left
    is the smaller of the evaluations' and --discrete-seconds'."""
    row = {"evaluations": 50, "max_evaluations": 2000, "elapsed_s": 2.0, "max_seconds": 10.0,
           "mass_kg": 25.9411, "feasible": False, "violation": 0.0123, "move": "up FB"}
    assert _progress.phase_text("discrete", row) == (
        "discrete 50/2000 evaluations: 25.941 kg, violation 0.0123, 2.0 s elapsed, at most "
        "8.0 s left; up FB")
    row.update(max_seconds=None, feasible=True)
    assert ", feasible, 2.0 s elapsed, at most 1:18 left; up FB" in _progress.phase_text(
        "discrete", row)
    assert _progress.phase_text("generation", {
        "generation": 4, "generations": 20, "evaluations": 160, "feasible": 0,
        "lightest_kg": None, "elapsed_s": 2.0}) == (
        "NSGA-II 4/20: 160 designs, 0 feasible, none feasible yet, 2.0 s elapsed, at most "
        "8.0 s left")
    assert _progress.phase_text("pareto_start", {"workers": 2, "scheduler": None}) == (
        "NSGA-II: starting 2 Dask worker(s)")
    assert _progress.phase_text("checks", {"car": "optimised"}).startswith("checks: ")
    assert _progress.phase_text("refresh", {"what": "x"}) == "refresh: x"
