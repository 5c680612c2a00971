"""One classification (fe/classify.py): a mode's name is a function of the shares stored and
shown beside it, by one rule (``name_mode``). Tested on closed-form motions and on the
example's modes on the suspension where the old names and shares disagreed: the 10.4 Hz mode
named "other" beside roll 91 % (a wheel mode: the chassis carries a few per cent of its
kinetic energy, which the shares now say), the first pitch mode beside heave 50 % and pitch
39 % (heave and pitch now split about the axles, so the larger is Milliken's
centre-of-oscillation rule)."""

import numpy as np
import pytest

from chassisfe import load_vehicle
from chassisfe.analyses.modal import on_suspension as suspension_modal
from chassisfe.analyses.modal.free_free import run_free_free
from chassisfe.fe.classify import (CATEGORIES, FREE_FREE_KINDS, SUSPENSION_KINDS, mode_shares,
                                   name_mode, name_modes, rigid_fit, with_unsprung)
from chassisfe.fe.mesh import MeshOptions
from paths import EXAMPLE

KINDS = SUSPENSION_KINDS + ("other",)


def _box(n=12, length=2.0):
    """Nodes of a rectangular tube frame along x (four corners per section)."""
    xs = np.linspace(0.0, length, n)
    return np.array([[x, y, z] for x in xs for y in (-0.3, 0.3) for z in (-0.2, 0.2)])


def _row(shares: dict) -> np.ndarray:
    row = np.zeros(len(CATEGORIES))
    for k, v in shares.items():
        row[CATEGORIES.index(k)] = v
    return row


def test_rigid_motions_on_the_suspension_are_named_by_their_plane():
    xyz = _box()
    x = xyz[:, 0]
    axles = (0.2, 1.8)
    heave = np.zeros_like(xyz)
    heave[:, 2] = 1.0
    pitch = np.zeros_like(xyz)
    pitch[:, 2] = x - 1.0                        # about the middle: between the axles
    bounce = np.zeros_like(xyz)
    bounce[:, 2] = x + 0.5                       # about x = -0.5: behind the rear axle
    roll = np.zeros_like(xyz)
    roll[:, 1], roll[:, 2] = -xyz[:, 2], xyz[:, 1]
    u = np.stack([heave, pitch, bounce, roll], axis=2)
    shares = mode_shares(xyz, u, axle_x=axles)
    names, why = name_modes(shares, KINDS, on_suspension=True)
    assert names == ["heave", "pitch", "heave", "roll"], why
    # heave against pitch about the axles is the centre of oscillation's place
    t, theta, _, c = rigid_fit(xyz, u)
    for k in (1, 2):
        centre = c[0] + t[2, k] / theta[1, k]
        assert (axles[0] <= centre <= axles[1]) == (names[k] == "pitch")


def test_a_wheel_mode_is_named_by_the_share_the_wheels_carry():
    """A mode whose chassis motion is a roll but which the chassis carries 9 % of: the shares
    say so (unsprung 91 %), and the name follows from them."""
    xyz = _box()
    roll = np.zeros_like(xyz)
    roll[:, 1], roll[:, 2] = -xyz[:, 2], xyz[:, 1]
    shares = with_unsprung(mode_shares(xyz, roll[:, :, None]), np.array([0.09]))
    assert shares[0, CATEGORIES.index("unsprung")] == pytest.approx(0.91)
    assert np.isclose(shares.sum(), 1.0)
    name, why = name_mode(shares[0], KINDS, on_suspension=True)
    assert name == "other" and "91 %" in why
    carried = with_unsprung(mode_shares(xyz, roll[:, :, None]), np.array([0.9]))
    assert name_mode(carried[0], KINDS, on_suspension=True)[0] == "roll"


def test_the_rule_reads_its_shares():
    twisting = _row({"torsion": 0.6, "roll": 0.1, "local": 0.3})
    assert name_mode(twisting)[0] == "torsion"
    assert name_mode(_row({"bending": 0.2, "axial": 0.2, "local": 0.6}))[0] == "bending"
    assert name_mode(_row({"lateral_bending": 0.5, "torsion": 0.1, "local": 0.4}))[0] \
        == "lateral_bending"
    assert name_mode(_row({"torsion": 0.1, "local": 0.9}))[0] == "other"   # local
    # on the suspension, a yawing chassis is neither roll nor a chassis mode
    yaw = _row({"yaw": 0.6, "roll": 0.2, "torsion": 0.2})
    assert name_mode(yaw, KINDS, on_suspension=True)[0] == "other"


@pytest.fixture(scope="module")
def attached():
    vehicle = load_vehicle(EXAMPLE).with_variant("attached")
    return (suspension_modal.run(vehicle, 12, MeshOptions(), occupants=False),
            run_free_free(vehicle, 12, MeshOptions()))


@pytest.mark.slow
def test_example_names_follow_from_the_stored_shares(attached):
    """Every mode's name is the rule's reading of the shares modal.nc stores and the page
    shows, on the suspension and free-free."""
    on, free = attached
    assert name_modes(on.shares, KINDS, on_suspension=True)[0] == list(on.kinds)
    assert name_modes(free.shares, FREE_FREE_KINDS)[0] == list(free.kinds)
    assert np.allclose(on.shares.sum(axis=1), 1.0)


@pytest.mark.slow
def test_example_modes_where_name_and_shares_disagreed(attached):
    on, _ = attached
    f, kinds, shares = on.frequencies_hz, list(on.kinds), on.shares
    col = {c: i for i, c in enumerate(CATEGORIES)}
    # the ~10.4 Hz mode: was "other" beside roll 91 %; the wheels carry most of it
    k = int(np.argmin(np.abs(f - 10.4)))
    assert abs(f[k] - 10.4) < 0.5 and kinds[k] == "other"
    assert np.argmax(shares[k]) == col["unsprung"] and shares[k, col["unsprung"]] > 0.7
    # every "other" named by rule 1 has the wheels' share largest; every rigid mode its
    # plane's (roll + lateral for roll, the larger of heave and pitch)
    for k, kind in enumerate(kinds):
        s = shares[k]
        if kind == "roll":
            assert s[col["roll"]] + s[col["lateral"]] > s[col["heave"]] + s[col["pitch"]]
        if kind in ("heave", "pitch"):
            other = "pitch" if kind == "heave" else "heave"
            assert s[col[kind]] >= s[col[other]]
    # the first pitch mode (5.6 Hz): was pitch beside heave 50 %, pitch 39 %
    first_pitch = on.first["pitch"][0] - 1
    assert shares[first_pitch, col["pitch"]] > shares[first_pitch, col["heave"]]
