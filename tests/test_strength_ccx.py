"""Tube section stresses of a statically indeterminate space frame against CalculiX B32R PIPE.

The frame: four columns clamped at the floor, a sloped top ring with a diagonal, two tube
sizes; a force at one top corner and a moment at another, so every member carries axial
force, two bending moments and torsion, shared by compatibility (the frame is redundant).
chassisfe: 2-node beams (16 per member), section forces from the element solution
(fe/beam_forces.section_forces, linear along an element under nodal loads), stresses by
fe/beam_forces.tube_stresses at the points where CalculiX integrates its PIPE section
(io/calculix_pipe.py: two stations per B32R, eight points round the ring radius r_g).
CalculiX: the same frame as B32R, ``SECTION=PIPE``, 16 per member, ``*EL PRINT`` S.

Compared at three elements of each member (the 4th, 9th and 13th of 16, away from joints and
clamps), 27 stations of 8 points each:

- the normal stress at every point, within 3 % of the station's peak;
- the torsion shear (the ring mean of the tangential shear: transverse shear cancels in it),
  within 3 % of the station's peak shear;
- the shear force (the ring sum of the shear tractions times A / 8), within 3 %.

Not compared point by point: the transverse shear, which ccx's brick spreads near uniformly
(~V / A) where the thin-walled tube has V Q / (I t) (io/calculix_pipe.py).
"""

from __future__ import annotations

import shutil

import numpy as np
import pytest

from beam_statics import clamped_section_forces

from chassisfe.fe.beam_forces import tube_stresses
from chassisfe.io.calculix import LoadCase, deck_text, default_local2, parse_dat, run_frame
from chassisfe.io.calculix_pipe import pipe_points, pipe_ring_radius, section_tractions
from chassisfe.model.frame import Frame, Member
from chassisfe.model.materials import STEEL
from chassisfe.model.sections import BeamSection

THIN = BeamSection.tube("thin", 0.0254, 0.00165)
THICK = BeamSection.tube("thick", 0.0254, 0.0024)
POINTS = {"A1": (0, 0, 0), "A2": (1.0, 0, 0), "A3": (1.0, 0.6, 0), "A4": (0, 0.6, 0),
          "B1": (0, 0, 0.5), "B2": (1.0, 0, 0.45), "B3": (1.0, 0.6, 0.5), "B4": (0, 0.6, 0.55)}
MEMBERS = [("A1", "B1", "thick"), ("A2", "B2", "thick"), ("A3", "B3", "thin"),
           ("A4", "B4", "thin"), ("B1", "B2", "thin"), ("B2", "B3", "thin"),
           ("B3", "B4", "thin"), ("B4", "B1", "thin"), ("B1", "B3", "thin")]
LOADS = {"B2": (600.0, -400.0, -1500.0, 0.0, 0.0, 0.0), "B3": (0.0, 0.0, 0.0, 80.0, -40.0, 0.0)}
CLAMPED = ("A1", "A2", "A3", "A4")
N = 16
PROBED = (3, 8, 12)


def _frame() -> Frame:
    names = tuple(POINTS)
    return Frame(names, np.array([POINTS[n] for n in names], float),
                 tuple(Member(a, b, s, "g") for a, b, s in MEMBERS),
                 {THIN.key: THIN, THICK.key: THICK}, {STEEL.name: STEEL}, STEEL.name)


def _ours(frame: Frame):
    _, block, forces = clamped_section_forces(frame, LOADS, CLAMPED, N)
    return block, forces


def _shear_resultant(stress: np.ndarray, tangent: np.ndarray, area: float) -> np.ndarray:
    """(2, 3) ring sums of the shear traction times A / 8 at the element's two stations."""
    s = stress
    S = np.stack([np.stack([s[:, 0], s[:, 3], s[:, 4]], -1),
                  np.stack([s[:, 3], s[:, 1], s[:, 5]], -1),
                  np.stack([s[:, 4], s[:, 5], s[:, 2]], -1)], -2)
    traction = S @ tangent
    shear = traction - (traction @ tangent)[:, None] * tangent
    return area / 8 * shear.reshape(2, 8, 3).sum(axis=1)


@pytest.mark.slow
@pytest.mark.ccx
@pytest.mark.skipif(shutil.which("ccx") is None, reason="CalculiX ccx not on PATH")
def test_indeterminate_frame_stresses_match_calculix_pipe_beams(tmp_path):
    frame = _frame()
    block, forces = _ours(frame)
    case = LoadCase("corner", tuple((name, d + 1, v) for name, f in LOADS.items()
                                    for d, v in enumerate(f) if v))
    sol = run_frame(tmp_path, frame, elements_per_member=N,
                    clamps={name: range(1, 7) for name in CLAMPED}, load_cases=[case],
                    stress_members=[m.name for m in frame.members])
    stresses = sol.results.stresses[0]
    worst = {"normal": 0.0, "torsion": 0.0, "shear force": 0.0}
    for k, member in enumerate(frame.members):
        section = frame.sections[member.section]
        od, wall = section.dims
        elements = np.flatnonzero(block.member_of == k)
        for e in PROBED:
            R = block.rotation[elements[e]]
            tangent = R[0]
            along, offsets = pipe_points(od / 2, wall, default_local2(tangent), tangent)
            ccx = stresses[sol.numbers.elements[member.name][e]]
            sigma_ccx, tau_ccx = section_tractions(ccx, tangent, offsets)
            # our section forces are linear along an element under nodal loads
            f = forces[elements[e]]
            at = (1 - along)[:, None] * f[0] + along[:, None] * f[1]          # (16, 6)
            theta = np.arctan2(offsets @ R[2], offsets @ R[1])
            sigma, tau, _ = tube_stresses(at, od, wall, section.area, section.i22,
                                          section.i33, section.j, theta=theta[:, None],
                                          radius=pipe_ring_radius(od / 2, wall))
            sigma, tau = sigma[:, 0], tau[:, 0]
            for s in (slice(0, 8), slice(8, 16)):
                worst["normal"] = max(worst["normal"], np.abs(sigma[s] - sigma_ccx[s]).max()
                                      / np.abs(sigma_ccx[s]).max())
                worst["torsion"] = max(worst["torsion"], abs(tau[s].mean() - tau_ccx[s].mean())
                                       / np.abs(tau_ccx[s]).max())
            V_ccx = _shear_resultant(ccx, tangent, section.area)
            V = at[[0, 8], 1, None] * R[1] + at[[0, 8], 2, None] * R[2]
            worst["shear force"] = max(worst["shear force"], float(
                (np.linalg.norm(V - V_ccx, axis=1) / np.linalg.norm(V, axis=1)).max()))
    assert all(w < 0.03 for w in worst.values()), worst
    assert min(worst.values()) > 0          # two different models: a real comparison


def test_deck_prints_the_stresses_of_the_chosen_members_and_the_dat_is_read():
    frame = _frame()
    text, numbers = deck_text(frame, elements_per_member=2, clamps={"A1": range(1, 7)},
                              load_cases=[LoadCase("c", (("B2", 3, -1.0),))],
                              stress_members=["B1-B2"])
    assert numbers.elements["B1-B2"] == (9, 10)        # the 5th member's two B32Rs
    assert "*ELSET, ELSET=EPRINT\n9, 10\n" in text and "*EL PRINT, ELSET=EPRINT\nS\n" in text
    with pytest.raises(Exception, match="unknown member"):
        deck_text(frame, load_cases=[LoadCase("c", (("B2", 3, -1.0),))],
                  stress_members=["B2-B1"])
    dat = (" stresses (elem, integ.pnt.,sxx,syy,szz,sxy,sxz,syz) for set EPRINT and time "
           " 0.1000000E+01\n\n"
           "         9   1 -1.2E+08 -3.3E+07 -1.1E+07  1.2E+06  1.3E+07  3.0E+03\n"
           "         9   2 -8.3E+07 -2.3E+07 -7.8E+06 -8.7E+06  9.5E+06  7.8-100\n\n")
    res = parse_dat(dat)
    assert res.times == (1.0,)
    np.testing.assert_allclose(res.stresses[0][9][1], [-8.3e7, -2.3e7, -7.8e6, -8.7e6, 9.5e6,
                                                       7.8e-100])


def test_pipe_points_integrate_the_section_exactly():
    """Eight equal weights A / 8 on the ring r_g integrate A, the static moments and I."""
    t = np.array([1.0, 2.0, -0.5]) / np.linalg.norm([1.0, 2.0, -0.5])
    along, p = pipe_points(THIN.dims[0] / 2, THIN.dims[1], default_local2(t), t)
    assert np.allclose(along[:8], (1 - 1 / np.sqrt(3)) / 2) and np.allclose(p[:8], p[8:])
    np.testing.assert_allclose(p @ t, 0.0, atol=1e-15)
    w = THIN.area / 8
    np.testing.assert_allclose(w * p[:8].sum(axis=0), 0.0, atol=1e-15)
    e2 = default_local2(t)
    assert w * np.sum((p[:8] @ e2) ** 2) == pytest.approx(THIN.i22, rel=1e-12)
    assert w * np.sum((p[:8] @ np.cross(t, e2)) ** 2) == pytest.approx(THIN.i33, rel=1e-12)
