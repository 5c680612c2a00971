"""The reduced chassis cached on disk (mbd/cache.py): used when nothing changed, a miss when a
section changes, rebuilt when the file is corrupt. Every test uses its own cache folder
(CHASSISFE_CACHE_DIR), never the user's."""

from __future__ import annotations

import logging
import time
from pathlib import Path

import numpy as np
import pytest

from frames import STEEL, box_frame

from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.mbd import cache
from chassisfe.mbd.reduction import vehicle_reduction
from chassisfe.model.sections import BeamSection

MESH = MeshOptions(order=1, elements_per_member=4)
PICKUPS = ("S00", "S01", "S20", "S21", "S12")
ROTATIONAL = ("S12",)
EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


@pytest.fixture
def cache_dir(tmp_path, monkeypatch):
    folder = tmp_path / "cache"
    monkeypatch.setenv(cache.ENV_DIR, str(folder))
    monkeypatch.delenv(cache.ENV_SWITCH, raising=False)
    return folder


def box(wall: float = 0.00165):
    return frame_model(box_frame(section=BeamSection.tube("t", 0.0254, wall), material=STEEL),
                       MESH)


def reduce(model, **kw):
    return cache.cached_vehicle_reduction(model, PICKUPS, ROTATIONAL, 6, 1, **kw)


def files(folder: Path) -> list[Path]:
    return sorted(folder.glob("reduction-*.npz"))


def assert_same(a, b):
    np.testing.assert_allclose(a.basis.frequencies_hz, b.basis.frequencies_hz, rtol=1e-12)
    np.testing.assert_allclose(a.basis.matrix, b.basis.matrix, rtol=0, atol=1e-12
                               * np.abs(a.basis.matrix).max())
    np.testing.assert_array_equal(a.condensed.K, b.condensed.K)
    np.testing.assert_allclose(a.reduced_stiffness(), b.reduced_stiffness(), rtol=0,
                               atol=1e-12 * np.abs(a.reduced_stiffness()).max())
    assert (a.condensed.M != b.condensed.M).nnz == 0
    assert (a.adjacency != b.adjacency).nnz == 0
    assert a.condensed.labels == b.condensed.labels
    assert a.interfaces == b.interfaces
    np.testing.assert_array_equal(a.basis.interface_nodes, b.basis.interface_nodes)


def test_second_call_loads_the_same_basis(cache_dir, monkeypatch):
    fresh = vehicle_reduction(box(), PICKUPS, ROTATIONAL, 6, 1)
    first = reduce(box())
    assert len(files(cache_dir)) == 1
    assert_same(fresh, first)

    def no_build(*args, **kw):
        raise AssertionError("built although cached")
    monkeypatch.setattr(cache, "vehicle_reduction", no_build)
    second = reduce(box())
    assert second.stored_stiffness is not None and "c" not in second.condensed._memo
    assert_same(first, second)                     # K3 formed from the chassis on demand
    u = np.random.default_rng(1).standard_normal(second.condensed.n_dof)
    np.testing.assert_allclose(second.condensed.expand(u), fresh.condensed.expand(u),
                               rtol=1e-12, atol=0)


def test_file_holds_no_dense_stiffness(cache_dir):
    """The file is the basis and small arrays (~3 n m numbers), not the (3n)^2 condensed
    stiffness it held before format 2; what it leaves out is made from the chassis."""
    red = reduce(box())
    (path,) = files(cache_dir)
    n_dof, m = red.condensed.n_dof, red.basis.n_modes
    with np.load(path) as z:
        assert int(z["format"]) == cache.FORMAT == 2
        sizes = {k: z[k].size for k in z.files}
    assert max(sizes.values()) == sizes["basis"] == n_dof * m < n_dof ** 2
    assert path.stat().st_size < 1.5 * 8 * n_dof * m + 50_000


def test_sparse_condensation_matches_dense(cache_dir):
    """The basis's sparse products and fixed-interface solves against the dense K3 (float64,
    formed as before format 2), and the mode basis statically exact where it must be."""
    red = vehicle_reduction(box(), PICKUPS, ROTATIONAL, 6, 1)
    cm, psi = red.condensed, red.basis.matrix
    K = cm.K
    X = np.random.default_rng(2).standard_normal((cm.n_dof, 4))
    np.testing.assert_allclose(cm.stiffness_product(X), K @ X, rtol=0,
                               atol=1e-10 * np.abs(K @ X).max())
    b = (3 * red.basis.interface_nodes[:, None] + np.arange(3)).ravel()
    inner = np.setdiff1d(np.arange(cm.n_dof), b)
    F = X[inner]
    dense = np.linalg.solve(K[np.ix_(inner, inner)], F)
    np.testing.assert_allclose(cm.fixed_solver(b)(F), dense, rtol=0,
                               atol=1e-9 * np.abs(dense).max())
    Kr = psi.T @ K @ psi                           # exudyn's own product, dense
    np.testing.assert_allclose(red.reduced_stiffness(), Kr, rtol=0, atol=1e-10 * np.abs(Kr).max())
    f = np.sqrt(np.abs(np.diag(Kr))) / (2 * np.pi)
    np.testing.assert_allclose(f, red.basis.frequencies_hz, rtol=1e-8)


def test_ffrf_interface_matches_exudyn(cache_dir):
    """flexible.ffrf_interface (vectorised, stored Psi^T K Psi) gives every attribute exudyn's
    constructor computes from the dense K3."""
    pytest.importorskip("exudyn")
    from exudyn.FEM import FEMinterface, ObjectFFRFreducedOrderInterface

    from chassisfe.mbd.flexible import ffrf_interface

    reduce(box())
    red = reduce(box())                            # from the cache: stored Psi^T K Psi
    cm = red.condensed
    fem = FEMinterface()
    fem.nodes = {"Position": cm.xyz.copy()}
    fem.massMatrix, fem.stiffnessMatrix = cm.M.tocsr(), cm.K
    fem.modeBasis = {"matrix": red.basis.matrix, "type": "HCBmodes"}
    ref = ObjectFFRFreducedOrderInterface(fem)
    ours = ffrf_interface(ObjectFFRFreducedOrderInterface(), red)
    assert set(vars(ours)) == set(vars(ref))
    # the mean-axis blocks (Phi_t^T M Psi, ...) are round-off: compare on the terms' scale
    scale = np.abs(cm.M @ red.basis.matrix).max() * max(1.0, np.abs(cm.xyz).max())
    for name, want in vars(ref).items():
        got = getattr(ours, name)
        if isinstance(want, np.ndarray):
            assert got.shape == want.shape, name
            np.testing.assert_allclose(got, want, rtol=1e-10, atol=1e-12 * max(
                scale, np.abs(want).max()), err_msg=name)
        else:
            assert str(got) == str(want), name


def test_changed_section_is_a_miss(cache_dir):
    reduce(box())
    other = reduce(box(wall=0.0012))               # thinner tube wall: another chassis
    assert len(files(cache_dir)) == 2
    assert_same(other, vehicle_reduction(box(wall=0.0012), PICKUPS, ROTATIONAL, 6, 1))
    keys = {cache.reduction_key(box(), PICKUPS, ROTATIONAL, 6, 1),
            cache.reduction_key(box(wall=0.0012), PICKUPS, ROTATIONAL, 6, 1),
            cache.reduction_key(box(), PICKUPS, ROTATIONAL, 8, 1),
            cache.reduction_key(box(), PICKUPS[:-1], (), 6, 1),
            cache.reduction_key(box(), PICKUPS, ROTATIONAL, 6, 2)}
    assert len(keys) == 5


@pytest.mark.parametrize("damage", ["truncate", "garbage", "other key"])
def test_corrupt_file_is_rebuilt(cache_dir, caplog, damage):
    good = reduce(box())
    (path,) = files(cache_dir)
    if damage == "truncate":
        path.write_bytes(path.read_bytes()[: path.stat().st_size // 2])
    elif damage == "garbage":
        path.write_bytes(b"not a zip file at all")
    else:                                          # a valid file for another chassis
        cache.save_reduction(path, "0" * 64, good)
    with caplog.at_level(logging.WARNING, logger="chassisfe.mbd.cache"):
        again = reduce(box())
    assert "rebuilding" in caplog.text
    assert_same(good, again)
    assert_same(good, reduce(box()))               # the rebuilt file loads


def test_switched_off(cache_dir, monkeypatch):
    reduce(box(), use_cache=False)
    assert not files(cache_dir)
    monkeypatch.setenv(cache.ENV_SWITCH, "0")
    reduce(box())
    assert not files(cache_dir)


def test_no_temporary_files_left(cache_dir):
    reduce(box())
    assert not list(cache_dir.glob("*.tmp"))


@pytest.mark.slow
def test_second_vehicle_build_is_fast(cache_dir):
    pytest.importorskip("exudyn")
    from chassisfe.io.vehicle_folder import load_vehicle
    from chassisfe.mbd.vehicle import MBDOptions, build_vehicle_mbd

    vehicle = load_vehicle(EXAMPLE)
    t0 = time.perf_counter()
    first = build_vehicle_mbd(vehicle, MBDOptions())
    t1 = time.perf_counter()
    second = build_vehicle_mbd(vehicle, MBDOptions())
    t2 = time.perf_counter()
    (path,) = files(cache_dir)
    assert path.stat().st_size < 30e6
    assert_same(first.reduction, second.reduction)
    assert t2 - t1 < min(0.5 * (t1 - t0), 4.0), (t1 - t0, t2 - t1)
