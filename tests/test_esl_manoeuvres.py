"""The equivalent-static-loads loop with manoeuvres (analyses/design/esl.py, ``chassisfe optimise
--refresh-loads --refresh-manoeuvres``): the envelope change by hand, the option's one-line
error, and one outer iteration with a short bump run on Dask on the hand-made and on the
optimised car (slow)."""

from __future__ import annotations

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.analyses.design import esl
from chassisfe.analyses.loads.study import make_tasks
from chassisfe.analyses.design.optimise import OptimiseOptions
from chassisfe.cli import app
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.design_file import load_design
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.model.loadcases import LoadCase
from paths import EXAMPLE


def test_envelope_change_is_the_largest_peak_move_over_the_largest_peak():
    old = [LoadCase("bump t=1.0s", {"P": (300.0, 0.0, 400.0), "Q": (0.0, 100.0, 0.0)}),
           LoadCase("bump t=1.2s", {"P": (0.0, 0.0, 200.0), "Q": (0.0, 0.0, 150.0)})]
    new = [LoadCase("bump t=1.1s", {"P": (0.0, 0.0, 510.0), "Q": (0.0, 120.0, 0.0)}),
           LoadCase("bump t=1.3s", {"Q": (0.0, 0.0, 180.0)})]
    out = esl.envelope_change(old, new)
    # peaks: P 500 -> 510, Q 150 -> 180 (over the largest old peak, 500 N)
    assert out["node"] == "Q" and out["change_pct"] == pytest.approx(30 / 500 * 100)
    assert (out["peak_old_n"], out["peak_new_n"]) == pytest.approx((150.0, 180.0))
    assert esl.envelope_change([], new)["change_pct"] == 0.0


def test_refresh_manoeuvres_needs_refresh_loads(tmp_path):
    res = CliRunner().invoke(app, ["optimise", str(EXAMPLE), "--refresh-manoeuvres", "bump",
                                   "--out", str(tmp_path / "o")])
    assert res.exit_code == 2
    assert "--refresh-manoeuvres" in res.output and "--refresh-loads" in res.output
    assert not (tmp_path / "o").exists()


@pytest.mark.slow
def test_one_outer_iteration_with_a_bump_and_the_skidpad():
    """``--refresh-manoeuvres bump,skidpad`` (the example of ``optimise --help``), short."""
    pytest.importorskip("exudyn")
    vehicle = load_vehicle(EXAMPLE)
    design = load_design(EXAMPLE / "design.yaml", vehicle.frame, [p.name for p in vehicle.panels])
    tasks = make_tasks(["bump", "skidpad"], None, {
        "hold_time": 0.3, "bump.ramp_time": 0.5, "bump.pad": 0.02, "bump.after": 0.15,
        "skidpad.ramp_time": 1.5, "skidpad.angle": 0.35},
        dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2)))
    assert [t.manoeuvre for t in tasks] == ["bump", "skidpad"]
    options = OptimiseOptions(maxiter=8, generations=0, workers=1, check=False)
    quasi = esl.quasi_static_cases(vehicle)
    loop = esl.run(vehicle, design, options, quasi, tasks)
    moved = loop.change["manoeuvres"]
    # the manoeuvres' cases were sized for: more cases than the quasi-static ones alone
    # (the model's cases: these, and the Table 4.1 twist)
    assert len(loop.first.model.cases) > len(quasi) + 1
    assert len(loop.second.model.cases) > len(quasi) + 1
    def of(result, name):
        return [c for c in result.model.cases if c.source.get("kind") == "manoeuvre"
                and c.source.get("manoeuvre") == name]
    for name in ("bump", "skidpad"):
        assert of(loop.first, name) and of(loop.second, name), name
    # a lighter chassis on the same suspension: the bump's pickup peaks move, but by little
    assert loop.first.discrete.evaluation.mass < loop.first.initial.mass
    bump = esl.envelope_change(of(loop.first, "bump"), of(loop.second, "bump"))
    assert 0.0 < bump["change_pct"] < 20.0, bump
    # over both manoeuvres the largest move is the skidpad's at a rack mount (measured 59 %
    # at RACK2): the rack's two mounts are redundant, their self-balancing set follows the
    # chassis's compliance there (docs/loadcases.md)
    assert 0.0 < moved["change_pct"] and np.isfinite(moved["change_pct"]), moved
    assert np.isfinite(loop.change["max"]["change_pct"])
    # with the bump alone the second run ends feasible; under the skidpad's refreshed rack
    # mount loads (RACK2 1745 -> 4115 N on the lighter car) 8 SLSQP iterations do not reach
    # a feasible design (measured): the loop reports it, it does not hide it
    assert np.isfinite(loop.second.discrete.evaluation.mass)
    assert loop.second.discrete.feasible == (not loop.second.violations())
