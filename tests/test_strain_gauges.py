"""Strain gauges from the model (analyses/testdata/strain_gauges.py): a cantilever tube under tip
loads, the gauge's strain by hand from statics and Hooke's law (exact for the 2-node beam,
whose end loads are exact), every direction, a reversed member and a gauge placed by the
direction it faces."""

from __future__ import annotations

import numpy as np
import pytest

from chassisfe.analyses.testdata.strain_gauges import frame_block, gauge_strains, locate
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.fe.solvers import solve_static

from frames import STEEL, TUBE, tube_frame

L = 1.0
F = np.array([120.0, -350.0, 800.0])      # tip force, N (global)
T = 45.0                                  # tip torque about x, N m


def _cantilever(order=1, elements=4):
    frame = tube_frame(L)
    model = frame_model(frame, MeshOptions(order=order, elements_per_member=elements))
    model.constraints.fix(model.node("A"), range(6), why="clamped")
    f = np.zeros(model.n_dof)
    f[model.dof("B", 0):model.dof("B", 0) + 3] = F
    f[model.dof("B", 3)] = T
    u = solve_static(model.stiffness(), f[:, None], model.reduction())[:, 0]
    return frame, model, u


def _hand(s, d, direction):
    """Strain at distance s from the root on the surface point at unit offset d (perpendicular
    to x): statics of the part beyond the cut, M = (L - s) x  F + T x; sigma = N/A +
    ((M x d) . x) r_o / I, tau = T r_o / J + the shear flow of V there; Hooke's law."""
    ro = TUBE.dims[0] / 2
    rm, t = ro - TUBE.dims[1] / 2, TUBE.dims[1]
    x = np.array([1.0, 0.0, 0.0])
    M = np.cross((L - s) * x, F) + T * x
    sigma = F[0] / TUBE.area + np.cross(M, d) @ x * ro / TUBE.i22
    tangent = np.cross(x, d)                            # right-handed about x
    tau = T * ro / TUBE.j + (F @ tangent) / (np.pi * rm * t)
    E, G, nu = STEEL.E, STEEL.G, STEEL.nu
    return {"axial": sigma / E, "torsion": tau / G,
            "+45": (1 - nu) * sigma / (2 * E) + tau / (2 * G),
            "-45": (1 - nu) * sigma / (2 * E) - tau / (2 * G)}[direction]


@pytest.mark.parametrize("order", [1, 2])
@pytest.mark.parametrize("direction", ["axial", "+45", "-45", "torsion"])
def test_cantilever_strain_equals_hand_calculation(order, direction):
    frame, model, u = _cantilever(order)
    block = frame_block(model)
    for position, angle in ((0.3, 0.0), (0.3, 90.0), (0.55, 215.0), (0.0, 30.0), (1.0, 300.0)):
        site = locate(block, frame, "SG", ("A", "B"), position, direction, angle)
        e2, e3 = block.rotation[site.element, 1], block.rotation[site.element, 2]
        th = np.radians(angle)
        d = np.cos(th) * e2 + np.sin(th) * e3
        got = gauge_strains(block, [site], u)[0, 0]
        want = _hand(position * L, d, direction)
        assert got == pytest.approx(want, rel=1e-9, abs=1e-14), (position, angle)


def test_reversed_member_and_facing():
    frame, model, u = _cantilever()
    block = frame_block(model)
    top = locate(block, frame, "SG", ("B", "A"), 0.7, "axial", facing=(0, 0, -1))
    got = gauge_strains(block, [top], u)[0, 0]
    assert got == pytest.approx(_hand(0.3, np.array([0.0, 0.0, -1.0]), "axial"), rel=1e-9)
    # the top of the tube in SAE axes (z down) is stretched by a downward (+z) tip force
    assert got > 0
    for d in ("+45", "-45", "torsion"):   # a +-45 line does not depend on the member's sense
        a = locate(block, frame, "SG", ("A", "B"), 0.3, d, facing=(0, 1, 0))
        b = locate(block, frame, "SG", ("B", "A"), 0.7, d, facing=(0, 1, 0))
        assert gauge_strains(block, [a, b], u)[:, 0] == pytest.approx(
            [_hand(0.3, np.array([0.0, 1.0, 0.0]), d)] * 2, rel=1e-9)


def test_bad_gauge_sites_are_named():
    frame, model, _ = _cantilever()
    block = frame_block(model)
    with pytest.raises(InputError, match="no tube joins A and C"):
        locate(block, frame, "SG", ("A", "C"), 0.5)
    with pytest.raises(InputError, match="unknown direction"):
        locate(block, frame, "SG", ("A", "B"), 0.5, "hoop")
    with pytest.raises(InputError, match="along the tube"):
        locate(block, frame, "SG", ("A", "B"), 0.5, facing=(1, 0, 0))
