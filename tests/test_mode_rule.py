"""The chassis mode count by rule (mbd/vehicle.py): fixed-interface modes below 1 / (k h) for
the manoeuvre's smallest time step h, n_modes an explicit override."""

from __future__ import annotations

import numpy as np
import pytest

from frames import box_frame

from chassisfe.manoeuvres.bump import BumpOptions
from chassisfe.manoeuvres.simulate import ModelOptions, smallest_step
from chassisfe.fe.mesh import MeshOptions, frame_model
from chassisfe.mbd import condense_rotations, craig_bampton_modes
from chassisfe.mbd.modes import fixed_interface_frequencies
from chassisfe.manoeuvres.speed_step import SpeedStep
from chassisfe.mbd.options import STEPS_PER_PERIOD, mode_cutoff_hz

CORNERS = ["S00", "S01", "S20", "S21"]


@pytest.fixture(scope="module")
def condensed():
    return condense_rotations(frame_model(box_frame(), MeshOptions(order=1,
                                                                   elements_per_member=8)))


def test_cutoff_keeps_the_modes_below_it(condensed):
    nodes = [condensed.labels.index(n) for n in CORNERS]
    f = fixed_interface_frequencies(condensed, nodes, 40)
    assert np.all(np.diff(f) >= 0)
    for cut in (0.5 * f[0], 0.5 * (f[6] + f[7]), 0.5 * (f[30] + f[31])):
        count = int(np.sum(f <= cut))
        by_rule = craig_bampton_modes(condensed, nodes, None, cutoff_hz=cut)
        explicit = craig_bampton_modes(condensed, nodes, count)
        assert by_rule.n_modes == explicit.n_modes == 3 * 4 + count + 6 - 6
        np.testing.assert_allclose(by_rule.frequencies_hz, explicit.frequencies_hz, rtol=1e-8)


def test_cutoff_from_the_smallest_step():
    bump = BumpOptions()
    h = smallest_step(bump)
    assert h == pytest.approx(0.1016 / 11.176 / 100)
    assert mode_cutoff_hz(h) == pytest.approx(1 / (STEPS_PER_PERIOD * h))
    assert smallest_step(SpeedStep(step=0.02)) == pytest.approx(0.02)
    assert ModelOptions().mbd(h).mode_cutoff_hz == pytest.approx(mode_cutoff_hz(h))
    explicit = ModelOptions(n_modes=20).mbd(h)
    assert explicit.n_modes == 20 and explicit.mode_cutoff_hz is None
