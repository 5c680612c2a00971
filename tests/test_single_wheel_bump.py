"""The single-wheel bump (kerb strike): the Eq. 6.1 cam under one corner only. The other
corners' ground stays flat, and a bump under the left front mirrors one under the right front
(the example car is symmetric: spring travel of the bumped corner equal, roll opposite, within
the tolerances of the mirror tests of tests/test_turn.py). Short manoeuvres, coarse mesh."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.manoeuvres.bump import BumpOptions, run
from chassisfe.cli import app
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

pytest.importorskip("exudyn")

pytestmark = pytest.mark.slow

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
SHORT = dict(ramp_time=0.5, hold_time=0.3, pad=0.02, after=0.15, n_modes=10,
             mesh=MeshOptions(order=1, elements_per_member=2))
MIRROR = {"LF": "RF", "RF": "LF", "LR": "RR", "RR": "LR"}


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def lf(vehicle):
    return run(vehicle, BumpOptions(corners=("LF",), **SHORT))


@pytest.fixture(scope="module")
def rf(vehicle):
    return run(vehicle, BumpOptions(corners=("RF",), **SHORT))


def test_only_the_chosen_corner_rises(lf):
    assert lf.completed, lf.events
    ds = lf.dataset
    z = -ds["ground_u"].sel(axis="z")
    assert float(z.sel(corner="LF").max()) == pytest.approx(0.0254, rel=1e-6)
    for c in ("RF", "LR", "RR"):                               # the unbumped ground is flat
        assert np.abs(z.sel(corner=c).values).max() < 1e-9, c
        assert np.abs(ds["bump_input"].sel(corner=c).values).max() == 0.0
    assert np.allclose(z.values, ds["bump_input"].values, atol=1e-9)
    # a front-only bump needs no rear fine steps: the run ends `after` s after the front bump
    t_front = ds.attrs["front_bump_start_s"]
    assert ds["time"].values[-1] == pytest.approx(t_front + 0.1016 / 11.176 + 0.15, abs=1e-6)
    # the bumped corner compresses most; the chassis rolls (a twist input, not a heave)
    dl = ds["spring_dl"].values - ds["spring_dl"].values[0]
    corners = list(ds["corner"].values)
    assert np.argmin(dl.min(axis=0)) == corners.index("LF")
    assert np.abs(ds["roll"].values - ds["roll"].values[0]).max() > 1e-4


def test_left_and_right_single_wheel_bumps_mirror(lf, rf):
    a, b = lf.dataset, rf.dataset
    assert a.sizes["time"] == b.sizes["time"]
    for c, m in MIRROR.items():
        x, y = a["spring_dl"].sel(corner=c).values, b["spring_dl"].sel(corner=m).values
        assert np.allclose(x, y, atol=1e-3 * np.abs(x - x[0]).max() + 1e-7), c
    ra, rb = a["roll"].values, b["roll"].values
    assert np.abs(ra - ra[0]).max() > 1e-4
    assert np.allclose(ra, -rb, atol=1e-3 * np.abs(ra).max())
    za, zb = a["ground_u"].sel(axis="z"), b["ground_u"].sel(axis="z")
    for c, m in MIRROR.items():
        assert np.allclose(za.sel(corner=c).values, zb.sel(corner=m).values, atol=1e-12)


def test_single_wheel_schedule_and_bad_corners(vehicle):
    m = BumpOptions(corners=("LR",))
    names = [ph.name for ph in m.schedule(1.6002, ("rear",))]
    assert "rear bump" in names and "front bump" not in names
    both = BumpOptions().schedule(1.6002)
    assert m.schedule(1.6002, ("rear",))[-1].t1 == pytest.approx(both[-1].t1)
    with pytest.raises(InputError) as exc:
        BumpOptions(corners=("LF", "LF"))
    assert exc.value.field == "corners"
    with pytest.raises(InputError) as exc:
        run(vehicle, BumpOptions(corners=("XX",), **SHORT))
    assert "XX" in str(exc.value) and exc.value.field == "corners"
    r = CliRunner().invoke(app, ["bump", str(EXAMPLE), "--corner", "XX", "--out",
                                 "/tmp/never-written"])
    assert r.exit_code == 2 and "--corner" in r.output
