"""chassisfe against OpenSeesPy (analyses/opensees_peer.py), a true beam peer on the same mesh
nodes, sections, material, axes and supports (docs/validation.md, "OpenSees as the peer").

The tolerances follow from the element formulations:

- chassisfe's 2-node beam and OpenSees's ElasticTimoshenkoBeam (-cMass) are the same element:
  the exact shear-flexible stiffness (Przemieniecki) and the shear-dependent consistent mass
  with rotary inertia. On the same mesh they differ only by round-off and ARPACK's
  convergence (measured 4e-12 on 20 modes): held to 1e-8.
- chassisfe's 3-node beam (quadratic, reduced shear integration) on the CLI mesh (x 4 per
  member) lies 0.19 % above its own converged frequencies (measured, 20 modes); OpenSees's two
  cubic elements per 3-node element 0.012 % above theirs, and the two converged values agree to
  0.002 %: so within 0.3 % (measured up to 0.18 %).
- The static twist loads the members at their ends only: both elements are exact at the nodes
  there (any mesh), so the only difference is OpenSees's penalty on the spiders (measured
  3e-7 in the stiffness, residual 2e-8): held to 1e-5.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from chassisfe.analyses.statics import twist
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.analyses.opensees_peer import ops_free_free, ops_twist, twist_stiffness
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def test_same_element_gives_the_same_free_free_frequencies(vehicle):
    mesh = MeshOptions(order=1, elements_per_member=1)
    ours = run_free_free(vehicle.frame, 20, mesh).frequencies_hz
    peer = ops_free_free(vehicle.frame, 20, mesh)
    assert len(peer.rigid_hz) == 6 and np.all(np.abs(peer.rigid_hz) < 0.01)
    assert peer.n_dof == 6 * (len(vehicle.frame.names)) and peer.n_elements == 172
    assert ours[0] > 40.0                                   # elastic modes, not rigid ones
    np.testing.assert_allclose(peer.frequencies_hz, ours, rtol=1e-8)


def test_peer_sees_a_different_element(vehicle):
    """The 1e-8 above discriminates: chassisfe's 3-node element on one element per member is
    a different (coarse) discretisation of the same beams, 0.17 % to 15 % off (measured)."""
    mesh = MeshOptions(order=2, elements_per_member=1)
    ours = run_free_free(vehicle.frame, 20, mesh).frequencies_hz
    peer = ops_free_free(vehicle.frame, 20, mesh).frequencies_hz
    diff = np.abs(peer / ours - 1)
    assert diff.min() > 1e-4 and diff.max() > 0.05


@pytest.mark.slow
def test_free_free_at_the_cli_mesh_within_0_3_percent(vehicle):
    ours = run_free_free(vehicle.frame, 20, MeshOptions()).frequencies_hz
    peer = ops_free_free(vehicle.frame, 20, MeshOptions()).frequencies_hz
    diff = peer / ours - 1
    assert np.max(np.abs(diff)) < 3e-3
    assert np.all(diff < 1e-6)          # the 3-node mesh is the stiffer of the two (measured)


@pytest.mark.parametrize("order", [1, 2])
def test_twist_stiffness_matches_opensees(vehicle, order):
    mesh = MeshOptions(order=order, elements_per_member=1)
    ours = twist.run(vehicle, np.array([50.0, 600.0]), "spider", mesh)
    peer = ops_twist(vehicle, np.array([50.0, 600.0]), mesh)
    assert peer.spider_residual < 1e-6
    assert ours.stiffness_nm_per_deg == pytest.approx(
        twist_stiffness(vehicle, ours.loads_n, ours.angle_deg)[0], rel=1e-12)
    assert peer.stiffness_nm_per_deg == pytest.approx(ours.stiffness_nm_per_deg, rel=1e-5)
    scale = np.max(np.abs(ours.angle_deg))
    assert np.max(np.abs(peer.angle_deg - ours.angle_deg)) < 1e-5 * scale
    np.testing.assert_allclose(peer.front_angle_deg, ours.front_angle_deg, rtol=1e-5)
