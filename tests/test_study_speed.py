"""``chassisfe study`` (issue 28 item 2): each variant's chassis built once and reused, the
shell matrices cached per block, ``--figures``, and the time by phase and variant."""

import copy
import json
import re
from pathlib import Path

import numpy as np
import pytest

from chassisfe.analyses.modal import on_suspension
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.analyses.statics import twist
from chassisfe.assembly.chassis import build_chassis
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from cli_runner import run_cli
from paths import ROOT

DATA = Path(__file__).parent / "data"
BOX = str(DATA / "box_vehicle")
EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"


def test_a_reused_chassis_gives_the_same_numbers_and_is_not_changed():
    vehicle = load_vehicle(EXAMPLE)       # a suspension: connectors, spiders and ground
    mesh = MeshOptions()
    chassis = build_chassis(vehicle, mesh)
    n_nodes, n_rows = chassis.model.n_nodes, len(chassis.model.constraints)
    reused = [twist.run(vehicle, twist.DEFAULT_LOADS, s, mesh, chassis)
              for s in ("connectors", "spider")]
    ff = run_free_free(vehicle, 6, mesh, chassis=chassis)
    on = on_suspension.run(vehicle, 6, mesh, occupants=False, chassis=chassis)
    # the twists, the spiders and the suspension went onto copies
    assert (chassis.model.n_nodes, len(chassis.model.constraints)) == (n_nodes, n_rows)
    fresh = [twist.run(vehicle, twist.DEFAULT_LOADS, s, mesh) for s in ("connectors", "spider")]
    for a, b in zip(reused, fresh):
        assert np.array_equal(a.angle_deg, b.angle_deg)
        assert a.stiffness_nm_per_deg == b.stiffness_nm_per_deg
    assert np.array_equal(ff.frequencies_hz, run_free_free(vehicle, 6, mesh).frequencies_hz)
    assert np.array_equal(on.frequencies_hz,
                          on_suspension.run(vehicle, 6, mesh, occupants=False).frequencies_hz)


def test_shell_triplets_are_cached_per_prop_and_read_only():
    vehicle = load_vehicle(EXAMPLE).with_variant("semimonocoque")
    shell = next(b for b in build_chassis(vehicle, MeshOptions(order=1)).model.blocks
                 if hasattr(b, "prop"))
    k1, k2 = shell.stiffness_coo(), shell.stiffness_coo()
    assert all(a is b for a, b in zip(k1, k2))          # the second call is the cache
    with pytest.raises(ValueError):
        k1[2][0] = 1.0                                   # nobody can change what others get
    m = shell.mass_coo()
    assert m[2].sum() != k1[2].sum() and shell.mass_coo()[2] is m[2]
    # a copy with another prop (analyses/design/sizing_panels.py) gets its own matrices
    work = copy.copy(shell)
    work.prop = copy.copy(shell.prop)
    work.prop.A11 *= 2.0
    doubled = work.stiffness_coo()
    assert not np.array_equal(doubled[2], k1[2])
    assert shell.stiffness_coo()[2] is k1[2]             # and the original keeps its own


def test_figures_option_and_the_time_by_phase_and_variant(tmp_path):
    run_cli(["study", BOX, "--modes", "6", "--out", str(tmp_path / "none")])
    out = tmp_path / "none"
    assert not list(out.rglob("*.png"))                   # the default: none
    assert (out / "report.html").exists() and list(out.rglob("*.vtk"))
    summary = json.loads((out / "summary.json").read_text())
    assert set(summary["variants_s"]) == {"base", "rigid"}
    for variant in summary["variants_s"].values():
        # the box has no suspension: no modes on it
        assert set(variant["wall_s"]) == set(variant["cpu_s"]) == {
            "chassis", "twist", "free_free_modes"}
    wall = summary["wall_s"]
    assert wall["report"] > 0 and wall["total"] >= sum(v for k, v in wall.items()
                                                       if k != "total") * 0.999
    phases = summary["phases_s"]
    assert phases["workers"] == 2                    # the default: two variants side by side
    for phase in ("twist", "free_free_modes"):      # the variants add up to the phase
        assert sum(v["cpu_s"][phase] for v in summary["variants_s"].values()) == \
            pytest.approx(phases["cpu_s"][phase], rel=1e-12)
    # and the phases to the variants' CPU: all of the workers' CPU is in a phase
    assert sum(phases["cpu_s"].values()) == pytest.approx(summary["cpu_s"]["variants"],
                                                          rel=1e-12)
    run_cli(["study", BOX, "--modes", "6", "--figures", "png", "--out", str(tmp_path / "p")])
    assert sorted(p.name for p in (tmp_path / "p").rglob("*.png")) == [
        "twist_distribution_50N.png", "twist_distribution_600N.png"]
    run_cli(["study", BOX, "--modes", "6", "--figures", "all", "--out", str(tmp_path / "a")])
    every = {str(p.relative_to(tmp_path / "a")) for p in (tmp_path / "a").rglob("*.png")}
    assert "twist-base/twist_vs_load.png" in every and any(
        p.startswith("modal-rigid/mode_") for p in every) and len(every) > 2
    result = run_cli(["study", BOX, "--figures", "some", "--out", str(tmp_path / "x")], code=2)
    assert "--figures" in result.output


def test_the_variants_side_by_side_give_what_one_process_gives(tmp_path):
    """``--workers 2`` (the default: the variants on forked Dask workers) and ``--workers 1``
    (in the command's process) write the same numbers, every one."""
    import subprocess
    import sys

    for n in (1, 2):
        run_cli(["study", BOX, "--modes", "6", "--workers", str(n), "--out",
                 str(tmp_path / str(n))])
    done = subprocess.run([sys.executable, str(ROOT / "benchmarks" / "compare_outputs.py"),
                           str(tmp_path / "1"), str(tmp_path / "2"), "--netcdf"],
                          capture_output=True, text=True)
    assert done.returncode == 0, done.stdout[-2000:]
    numbers = int(re.search(r"compared, (\d+) numbers", done.stdout).group(1))
    assert numbers > 10000 and " 0 differences" in done.stdout


def test_forked_map_keeps_the_order_and_forks():
    import os

    from chassisfe.analyses.cluster import forked_map

    assert forked_map(_pid_of, [3, 1, 2], 1) == [(3, os.getpid()), (1, os.getpid()),
                                                  (2, os.getpid())]
    out = forked_map(_pid_of, [3, 1, 2], 2)
    assert [x for x, _ in out] == [3, 1, 2]
    assert os.getpid() not in {pid for _, pid in out}


def _pid_of(x):
    import os

    return x, os.getpid()


def test_a_shell_block_pickles_without_its_pyfe3d_elements():
    """A study variant comes back from its worker pickled: the shell block drops pyfe3d's
    elements and makes them again, to the same matrices."""
    import pickle

    vehicle = load_vehicle(EXAMPLE).with_variant("semimonocoque")
    shell = next(b for b in build_chassis(vehicle, MeshOptions(order=1)).model.blocks
                 if hasattr(b, "prop"))
    back = pickle.loads(pickle.dumps(shell))
    for a, b in zip(shell.stiffness_coo(), back.stiffness_coo()):
        assert np.array_equal(a, b)
