"""The model's strain at a strain gauge on a tube (docs/testdata.md), from the beam section
forces of ``fe/beam_forces.py``.

**The site.** A gauge sits on the tube between frame nodes ``member`` = (a, b) at
``position`` (0..1 from a) on the outer surface, at ``angle`` round the circumference measured
from the element's e2 towards e3 (the member's local axes as the frame lists it: e1 from its
first node to its second, e2 from the reference vector, ``fe/beam.py``), or at the point whose
outward normal is nearest a global direction ``facing`` (e.g. (0, 0, -1): the top of the tube
in SAE axes, z down).

**The section forces there**: those of the element holding the point, interpolated linearly
between its two ends, f(xi) = (1 - xi) f_a + xi f_b. That is exact under nodal loads (N, V, T
constant along an element, M linear); under the chassis's own distributed inertia it is the
consistent-end-force approximation of ``section_forces``.

**The stresses at the point**: ``tube_stresses`` at theta = 0 of the section axes turned by
the gauge's angle theta (e2' = cos theta e2 + sin theta e3, e3' = e1 x e2'; so V and M in the
turned axes are V2' = V2 cos + V3 sin, V3' = -V2 sin + V3 cos, the same for M), which is the
one formula of that module at theta (a round tube: I22 = I33):

    sigma = N / A + (M2 sin theta - M3 cos theta) r_o / I,
    tau   = T r_o / J + (V3 cos theta - V2 sin theta) / (pi r_m t).

**The strains** (Hooke's law, plane stress on the free surface, x along e1, s the tangent
right-handed about e1): eps_x = sigma / E, eps_s = -nu sigma / E, gamma_xs = tau / G, and a
gauge at phi from the axis towards s reads (the strain transformation)

    eps(phi) = eps_x cos^2 phi + eps_s sin^2 phi + gamma_xs sin phi cos phi,

so ``axial`` eps_x; ``+45`` (1 - nu) sigma / (2 E) + tau / (2 G); ``-45`` the same with
- tau / (2 G); ``torsion`` the difference of a +-45 pair, eps(+45) - eps(-45) = gamma_xs (a
torsion bridge read as shear strain). A +-45 line is the same whichever way e1 points, so
only the position depends on the order of (a, b). E and G are the element's (so a scaled
tube's strain follows its modulus), nu = E / (2 G) - 1. The gauge is a point: its grid
length and transverse sensitivity are not modelled.

**In a manoeuvre** (:func:`modal_strains`): the FFRF chassis's elastic field is Psi q
(``modal_q``, the M-orthonormal basis of ``mbd/modes.py`` on the condensed chassis), its
rotations recovered by the condensation's expansion (``mbd/condensed.py``); the strain is
linear in q, so each mode's gauge strain is computed once and eps(t) = sum_k g_k q_k(t).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...fe.beam import BeamBlock
from ...fe.beam_forces import section_forces, tube_stresses
from ...mbd.condensed import condense_rotations
from ...model.frame import Frame
from ...model.testlog import DIRECTIONS


@dataclass(frozen=True)
class GaugeSite:
    """Where a gauge reads: element ``element`` of the frame's beam block at ``xi`` (0..1
    from its first node), at ``theta`` (rad, from e2 towards e3), along ``direction``; the
    tube's outer diameter and wall (m)."""

    name: str
    element: int
    xi: float
    theta: float
    direction: str
    outer_diameter: float
    wall: float


def frame_block(model, frame: Frame | None = None) -> BeamBlock:
    """The beam block of the frame's tubes (``fe/mesh.add_members`` tags a block with its
    members; a vehicle model has the suspension's too): the one with ``frame``'s members, or
    the first."""
    for b in model.blocks:
        if isinstance(b, BeamBlock) and hasattr(b, "members") and (
                frame is None or tuple(b.members) == tuple(frame.members)):
            return b
    raise InputError("the model has no frame tubes to put a strain gauge on", field="frame")


def locate(block: BeamBlock, frame: Frame, name: str, member: tuple[str, str],
           position: float, direction: str = "axial", angle_deg: float = 0.0,
           facing=None) -> GaugeSite:
    """The site of a gauge (module docstring); errors name the channel's field."""
    where = f"channels.{name}"
    if direction not in DIRECTIONS:
        raise InputError(f"unknown direction {direction!r} (one of {', '.join(DIRECTIONS)})",
                         field=f"{where}.direction")
    a, b = member
    found = [(m, mm.a == a) for m, mm in enumerate(block.members) if {mm.a, mm.b} == {a, b}]
    if not found:
        raise InputError(f"no tube joins {a} and {b} in the frame", field=f"{where}.member")
    m, forward = found[0]
    section = frame.sections[block.members[m].section]
    if section.shape != "tube":
        raise InputError(f"member {a}-{b} has a {section.shape} section: gauges are modelled "
                         "on round tubes only", field=f"{where}.member")
    s = position if forward else 1.0 - position          # along the frame's member a -> b
    elements = np.flatnonzero(block.member_of == m)      # in order from the member's a
    k = min(int(np.floor(s * len(elements))), len(elements) - 1)
    xi = s * len(elements) - k
    e = int(elements[k])
    if facing is not None:
        d = np.asarray(facing, dtype=float)
        e2, e3 = block.rotation[e, 1], block.rotation[e, 2]
        if np.hypot(d @ e2, d @ e3) < 1e-9 * np.linalg.norm(d):
            raise InputError(f"facing {list(d)} is along the tube", field=f"{where}.facing")
        theta = float(np.arctan2(d @ e3, d @ e2))
    else:
        theta = float(np.radians(angle_deg))
    od, wall = section.dims
    return GaugeSite(name, e, float(xi), theta, direction, float(od), float(wall))


def gauge_strains(block: BeamBlock, sites: list[GaugeSite], U: np.ndarray) -> np.ndarray:
    """(n_sites, n_cases) strain of each gauge for each column of displacements ``U``
    (n_dof,) or (n_dof, n_cases) of the model the block belongs to (module docstring)."""
    U = np.asarray(U, dtype=float)
    cols = U[:, None] if U.ndim == 1 else U
    forces = np.stack([section_forces(block, cols[:, j]) for j in range(cols.shape[1])],
                      axis=-1)                                      # (ne, 2, 6, nc)
    p = block.props
    out = np.zeros((len(sites), cols.shape[1]))
    for i, g in enumerate(sites):
        e = g.element
        if not np.isclose(p["I22"][e], p["I33"][e], rtol=1e-12):
            raise InputError(f"gauge {g.name}: the tube's section is not round (I22 != I33)")
        f = (1.0 - g.xi) * forces[e, 0] + g.xi * forces[e, 1]      # (6, nc)
        c, s = np.cos(g.theta), np.sin(g.theta)
        turned = f.copy()
        turned[1], turned[2] = c * f[1] + s * f[2], -s * f[1] + c * f[2]     # V2', V3'
        turned[4], turned[5] = c * f[4] + s * f[5], -s * f[4] + c * f[5]     # M2', M3'
        sigma, tau, _ = tube_stresses(turned.T, g.outer_diameter, g.wall, p["A"][e],
                                      p["I22"][e], p["I33"][e], p["J"][e], n_points=1)
        sigma, tau = sigma[:, 0], tau[:, 0]
        E, G = p["E"][e], p["G"][e]
        nu = E / (2.0 * G) - 1.0
        if g.direction == "axial":
            out[i] = sigma / E
        elif g.direction == "torsion":
            out[i] = tau / G
        else:
            sign = 1.0 if g.direction == "+45" else -1.0
            out[i] = (1.0 - nu) * sigma / (2.0 * E) + sign * tau / (2.0 * G)
    return out


def sites_for(model, frame: Frame, specs) -> list[GaugeSite]:
    """The sites of the channel map's strain channels (``ChannelSpec``) on ``model``."""
    block = frame_block(model, frame)
    return [locate(block, frame, c.channel, c.member, c.position, c.direction,
                   c.angle_deg, c.facing) for c in specs]


def modal_strains(vm, specs) -> np.ndarray:
    """(n_gauges, n_modes): each FFRF mode's strain at each gauge of ``specs`` (module
    docstring); ``vm`` the multibody vehicle (``mbd/vehicle.VehicleMBD``) a manoeuvre ran on."""
    if vm is None or vm.reduction is None:
        raise InputError("strain gauges need the flexible chassis (not a rigid one)")
    chassis = vm.fe.bare_chassis.model
    cm = condense_rotations(chassis)           # with its expansion (a cached one has none)
    if cm.labels != vm.reduction.condensed.labels:
        raise ValueError("the condensed chassis differs from the one the manoeuvre ran on")
    psi = vm.reduction.basis.matrix
    U = np.column_stack([cm.expand(psi[:, k]) for k in range(psi.shape[1])])
    sites = sites_for(chassis, vm.fe.vehicle.frame, specs)
    return gauge_strains(frame_block(chassis, vm.fe.vehicle.frame), sites, U)
