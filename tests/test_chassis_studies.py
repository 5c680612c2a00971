"""The chassis studies on the example vehicle (chassis issue): plausibility and the thesis's
own checks (docs/validation.md)."""

import numpy as np
import pytest

from chassisfe.analyses.statics import twist
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.io.vehicle_folder import load_vehicle

from paths import EXAMPLE


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def modes(vehicle):
    return run_free_free(vehicle, 20), run_free_free(vehicle.with_variant("rigid"), 20)


def test_free_free_modes_are_plausible_and_rigid_is_sqrt10(modes):
    base, rigid = modes
    assert base.modes.n_rigid == 6 and rigid.modes.n_rigid == 6
    assert 22 < base.mass_kg < 30 and rigid.mass_kg == pytest.approx(base.mass_kg, rel=1e-12)
    assert 35 < base.first["torsion"][1] < 80
    ratio = rigid.frequencies_hz / base.frequencies_hz
    assert np.max(np.abs(ratio / np.sqrt(10) - 1)) < 1e-6
    assert base.kinds == rigid.kinds   # the same shapes get the same names


def test_twist_distribution(vehicle):
    loads = np.arange(50.0, 601.0, 50.0)
    for corners in ("spider", "connectors"):
        r = twist.run(vehicle, loads, corners)
        assert 600 < r.stiffness_nm_per_deg < 3000, corners
        twisted = np.abs(r.angle_deg[:, -1]) > 1e-6
        assert np.all(r.linearity_r2[twisted] > 0.9999)
        # Eq. 4.1 and the exact angle agree for these small angles
        assert np.allclose(r.angle_deg, r.exact_angle_deg, rtol=1e-3, atol=1e-9)
        # twist grows from the rear (held) to the front (loaded)
        assert np.all(np.diff(r.angle_deg[:, -1]) <= 1e-9)
        # the bays carrying the whole torque have finite positive stiffness
        bays = r.bay_stiffness_nm_per_deg[np.isfinite(r.bay_stiffness_nm_per_deg)]
        assert len(bays) >= 3 and np.all(bays > 0)
