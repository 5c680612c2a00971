"""The suspension in the FE core: actuation, chassis-on-suspension modes, twist through it."""

from dataclasses import replace

import numpy as np
import pytest

from chassisfe.analyses.statics import actuation, twist
from chassisfe.analyses.modal import on_suspension as suspension_modal
from chassisfe.kinematics.corner import motion_ratio
from chassisfe.io.vehicle_folder import load_vehicle

from paths import EXAMPLE


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


def test_fe_motion_ratio_equals_the_kinematic_derivative(vehicle):
    """docs/validation.md: FE actuation motion ratio = rigid-link kinematics, 1 %."""
    result = actuation.run(vehicle)
    suspension = vehicle.require_suspension()
    for corner in result.corners:
        kin = motion_ratio(suspension.corner(corner))
        assert result.motion_ratio[corner] == pytest.approx(kin, rel=0.01), corner
        # the tyre connector takes part of the ground move (in series)
        assert 0 < result.wheel_travel_m[corner] < 0.0254


def test_chassis_on_suspension_modes(vehicle):
    """The thesis's model (5.1.3): no driver, no engine (with them aboard, see
    tests/test_mbd_occupants.py)."""
    study = suspension_modal.run(vehicle, 20, occupants=False)
    assert study.modes.n_rigid == 0
    for kind in ("heave", "pitch", "roll"):
        assert kind in study.first
        assert 3.0 < study.first[kind][1] < 15.0      # suspension modes of an FSAE car
    # the interaction (twisting) mode lies above the suspension modes
    assert study.first["torsion"][1] > max(study.first[k][1] for k in ("heave", "pitch", "roll"))


def test_rigid_chassis_ride_modes_against_the_closed_form(vehicle):
    """With a rigid chassis, free-scrub tyres (the textbook wheel rate) and the steering
    held (the rack 1000 x stiffer), heave and pitch are the coupled bounce-pitch pair of the
    closed form. Measured: -4.8 % and -6.7 % (the suspension members' and wheels' masses,
    which the closed form leaves out, take part); roll -18 % (the wheels move laterally with
    the rolling body, adding inertia). See docs/suspension-modes.md."""
    suspension = vehicle.require_suspension()
    held = replace(suspension, rack=replace(suspension.rack,
                                            stiffness=1000 * suspension.rack.stiffness))
    study = suspension_modal.run(vehicle.with_variant("rigid"), 10, tyre_guides=False,
                                 suspension=held, occupants=False)
    for kind in ("heave", "pitch"):
        fe, closed = study.first[kind][1], study.closed_form_hz[kind]
        assert -0.08 < fe / closed - 1 < 0.0, kind
    assert -0.25 < study.first["roll"][1] / study.closed_form_hz["roll"] - 1 < 0.0


def test_twist_through_the_suspension(vehicle):
    base = twist.run(vehicle, [50.0, 600.0], "connectors")
    rigid = twist.run(vehicle.with_variant("rigid"), [50.0, 600.0], "connectors")
    # the chassis rolls on the rear springs, so even the rear stations turn (unlike the spider)
    assert np.all(base.angle_deg[:, -1] > 0)
    # Figs. 4.5-4.6: the Rigid chassis keeps an almost constant angle along its length
    spread = lambda r: np.ptp(r.angle_deg[:, -1])  # noqa: E731
    assert spread(rigid) < 0.15 * spread(base)
    assert np.all(np.diff(base.angle_deg[:, -1]) < 0)   # stations front to rear: twist falls
    spider = twist.run(vehicle, [600.0], "spider")
    assert 600 < spider.stiffness_nm_per_deg < 3000 and 600 < base.stiffness_nm_per_deg < 3000


def test_roll_is_low_for_its_inertia_not_its_stiffness(vehicle):
    """The bare car's roll mode (docs/suspension-modes.md): its Rayleigh quotient per unit
    chassis roll gives the FE frequency; the chassis's inertia in the mode is its inertia about
    the roll axis the mode has (I_cg + m h^2, h from the axis a few mm above the ground); with
    the unsprung parts' inertia the closed form about that axis comes within 10 % of the FE,
    while the textbook one about the centre of mass is twice the FE frequency."""
    study = suspension_modal.run(vehicle.without_occupants(), 12)
    b = study.roll
    rayleigh = np.sqrt(b.stiffness / (b.inertia_sprung + b.inertia_unsprung)) / (2 * np.pi)
    assert rayleigh == pytest.approx(b.frequency_hz, rel=1e-6)
    assert b.inertia_sprung == pytest.approx(b.inertia_axis, rel=0.02)
    assert abs(b.axis_z) < 0.02                        # the ground is z = 0 in the example
    assert b.closed_form_about_axis_hz == pytest.approx(b.frequency_hz, rel=0.10)
    assert study.closed_form_hz["roll"] > 1.8 * b.frequency_hz
    assert b.stiffness == pytest.approx(b.closed_stiffness, rel=0.2)   # stiffness: near
