"""The sandwich panels' layups as sizing parameters (docs/optimisation.md, "Layups").

A Quad4 shell's stiffness is linear in its constitutive matrices A, B, D and A_s (the
element integrates B^T C B; its drilling term is A_66 times a fixed matrix; the thickness h
only selects the transverse-shear quadrature, h / sqrt(area) < 1 on every panel here), and its
mass linear in intrho and intrhoz2 (pyfe3d 0.11 ``Quad4``, fe/shell.py). For a laminate of
plies of the materials m (the ply at 0, +45, -45, 90 deg and the core), CLT gives (Hyer 7.2)

    A = sum_m a_m Qbar_m,   D = sum_m d_m Qbar_m,
    a_m = sum_k (z_k+1 - z_k),   d_m = sum_k (z_k+1^3 - z_k^3) / 3

over the plies k of material m; B = 0 for the symmetric layups the rules require. So every
panel group contributes 15 parameters c = (a_0, a_+45, a_-45, a_90, a_core, d_0, ..., d_core,
A_s44, A_s45, A_s55, intrho, intrhoz2) whose parts are the shells' matrices with one unit
entry. With a stacking's exact coefficients they reproduce the assembled shells' matrices to
round-off where the panel's material axis is its elements' x (the example's panels); skewed
to them, pyfe3d rotates Rohwer's transverse-shear compliance to each element while the parts
rotate A_s as a tensor, a difference of 1.7e-4 of the largest stiffness entry on a test
patch (tests/test_layup_sizing.py).

Two maps from the design to c:

- ``exact_coefficients``: a stacking sequence (a discrete design, the hand-made layups), CLT
  as above with the plies where they are, and A_s from ``fe/laminate.build_laminate``
  (Rohwer); this is the model the other commands build;
- ``smeared_coefficients``: the continuous relaxation, x = (t_0, t_45, t_90, t_c) per group,
  each t_f the thickness of family f in one face (t_45 counts +45 and -45 alike, half each)
  and t_c the core. Each face, from z = t_c / 2 to t_c / 2 + t_face, is smeared: family f
  fills the fraction t_f / t_face of it at every depth, so a_m and d_m are exact for a face
  of one family and in general differ from the stacked layup's d_m by where the plies sit
  (the sandwich approximation). A_s is the sandwich's G_c d^2 / t_c (Zenkert, An
  Introduction to Sandwich Construction, ch. 3; d = t_c + t_face the faces' centroid
  distance) with G_c the core's G_23 (A_s44) and G_13 (A_s55). Its Jacobian is analytic.
"""

from __future__ import annotations

import copy
from dataclasses import dataclass

import numpy as np
from pyfe3d.shellprop import ShellProp

from ...errors import InputError
from ...fe.laminate import build_laminate, laminaprop
from ...fe.shell import ShellBlock
from ...model.layup import Layup, lookup_material, parse_layup

MATERIALS = ("0", "+45", "-45", "90", "core")
K_PARTS = tuple(f"a_{m}" for m in MATERIALS) + tuple(f"d_{m}" for m in MATERIALS) + (
    "As44", "As45", "As55")
M_PARTS = ("intrho", "intrhoz2")
N_COEFFS = len(K_PARTS) + len(M_PARTS)
PLY_ANGLES = {"0": 0.0, "+45": 45.0, "-45": -45.0, "90": 90.0}


@dataclass(frozen=True)
class LayupMaterials:
    """The ply and core of a panel group: Qbar of the ply at each family angle and Q of the
    core (3x3, N/m^2, in the panel's material axes), the core's transverse shear moduli, the
    densities and the cured ply thickness."""

    ply: str
    core: str
    qbar: dict
    g13_core: float
    g23_core: float
    rho_ply: float
    rho_core: float
    ply_thickness: float

    @classmethod
    def of_layup(cls, layup: Layup, materials=None) -> "LayupMaterials":
        plies = [p for k, p in enumerate(layup.plies) if not _is_core(k, layup)]
        cores = [p for k, p in enumerate(layup.plies) if _is_core(k, layup)]
        if len(cores) != 1 or len({p.material_name for p in plies}) != 1 \
                or len({p.thickness_m for p in plies}) != 1:
            raise InputError(f"layup {layup.text!r}: a design panel needs one core at the "
                             "mid-plane and plies of one material and thickness")
        ply, core = plies[0], cores[0]
        qbar = {}
        for name, angle in PLY_ANGLES.items():
            lam = build_laminate(parse_layup(f"[{angle:g}]", ply.material_name, 1e-3,
                                             materials=materials), materials=materials)
            qbar[name] = lam.A / 1e-3
        lam = build_laminate(parse_layup("[c1]", core_material=core.material_name,
                                         materials=materials), materials=materials)
        qbar["core"] = lam.A / 1e-3
        props = laminaprop(lookup_material(core.material_name, materials))
        rho_ply = lookup_material(ply.material_name, materials).rho
        rho_core = lookup_material(core.material_name, materials).rho
        if rho_ply is None or rho_core is None:
            raise InputError(f"layup {layup.text!r}: a ply or core material has no density")
        return cls(ply.material_name, core.material_name, qbar, props[4], props[5],
                   float(rho_ply), float(rho_core),
                   ply.thickness_m)


def _is_core(k: int, layup: Layup) -> bool:
    """Ply k is the sandwich's core: the middle layer of an odd stack, of another material
    than the outer ply."""
    n = len(layup.plies)
    return n % 2 == 1 and k == n // 2 and layup.plies[k].material_name != \
        layup.plies[0].material_name


def ply_family(angle: float) -> str:
    for name, a in PLY_ANGLES.items():
        if abs(angle - a) < 1e-9:
            return name
    raise InputError(f"ply angle {angle:g} deg is outside the 0, +-45, 90 families of a "
                     "design panel")


def exact_coefficients(layup: Layup, mats: LayupMaterials, materials=None) -> np.ndarray:
    """c of a stacking sequence (module docstring), plies at their own depths."""
    t = np.array([p.thickness_m for p in layup.plies])
    z = np.concatenate([[0.0], np.cumsum(t)]) - t.sum() / 2
    c = np.zeros(N_COEFFS)
    for k, p in enumerate(layup.plies):
        m = "core" if _is_core(k, layup) else ply_family(p.angle_deg)
        j = MATERIALS.index(m)
        c[j] += t[k]
        c[5 + j] += (z[k + 1] ** 3 - z[k] ** 3) / 3
        rho = mats.rho_core if m == "core" else mats.rho_ply
        c[13] += rho * t[k]
        c[14] += rho * (z[k + 1] ** 3 - z[k] ** 3) / 3
    if tuple(layup.angles) != tuple(reversed(layup.angles)) or \
            not np.allclose(t, t[::-1], rtol=1e-12):
        raise InputError(f"layup {layup.text!r} is not symmetric: a design panel's B must "
                         "vanish")
    shear = build_laminate(layup, materials=materials).shear
    c[10:13] = shear[0, 0], shear[0, 1], shear[1, 1]
    return c


def smeared_coefficients(x: np.ndarray, mats: LayupMaterials):
    """c (15,) of x = (t_0, t_45, t_90, t_c) (one face's family thicknesses and the core, m)
    and dc/dx (15, 4) (module docstring)."""
    t0, t45, t90, tc = (float(v) for v in x)
    tf = t0 + t45 + t90
    share = np.array([t0, t45 / 2, t45 / 2, t90])           # 0, +45, -45, 90 in one face
    dshare = np.array([[1, 0, 0], [0, .5, 0], [0, .5, 0], [0, 0, 1]], float)
    zi, zo = tc / 2, tc / 2 + tf
    w = 2 * (zo ** 3 - zi ** 3) / 3                          # both faces' integral of z^2
    dw_dtf, dw_dtc = 2 * zo ** 2, zo ** 2 - zi ** 2
    c, J = np.zeros(N_COEFFS), np.zeros((N_COEFFS, 4))
    c[:4] = 2 * share
    J[:4, :3] = 2 * dshare
    c[4], J[4, 3] = tc, 1.0
    # d_m = (share_m / tf) w
    c[5:9] = share / tf * w
    J[5:9, :3] = dshare / tf * w + np.outer(share, np.ones(3)) * (
        -w / tf ** 2 + dw_dtf / tf)
    J[5:9, 3] = share / tf * dw_dtc
    c[9], J[9, 3] = tc ** 3 / 12, tc ** 2 / 4
    d = tc + tf
    for k, g in ((10, mats.g23_core), (12, mats.g13_core)):
        c[k] = g * d ** 2 / tc
        J[k, :3] = 2 * g * d / tc
        J[k, 3] = g * (2 * d / tc - d ** 2 / tc ** 2)
    rp, rc = mats.rho_ply, mats.rho_core
    c[13] = rp * 2 * tf + rc * tc
    J[13, :3], J[13, 3] = 2 * rp, rc
    c[14] = rp * w + rc * tc ** 3 / 12
    J[14, :3], J[14, 3] = rp * dw_dtf, rp * dw_dtc + rc * tc ** 2 / 4
    return c, J


def face_thicknesses(layup: Layup) -> np.ndarray:
    """x = (t_0, t_45, t_90, t_c) of a symmetric sandwich layup (one face's families)."""
    x = np.zeros(4)
    for k, p in enumerate(layup.plies):
        if _is_core(k, layup):
            x[3] += p.thickness_m
            continue
        fam = ply_family(p.angle_deg)
        x[{"0": 0, "+45": 1, "-45": 1, "90": 2}[fam]] += p.thickness_m / 2
    return x


def _unit_prop(h: float, entries: dict) -> ShellProp:
    prop = ShellProp()
    for name in ("A11", "A12", "A16", "A22", "A26", "A66", "B11", "B12", "B16", "B22", "B26",
                 "B66", "D11", "D12", "D16", "D22", "D26", "D66", "A44", "A45", "A55",
                 "intrho", "intrhoz", "intrhoz2"):
        setattr(prop, name, 0.0)
    prop.h = h
    for name, value in entries.items():
        setattr(prop, name, float(value))
    return prop


def _matrix_entries(kind: str, Q: np.ndarray) -> dict:
    ij = {"11": (0, 0), "12": (0, 1), "16": (0, 2), "22": (1, 1), "26": (1, 2), "66": (2, 2)}
    return {f"{kind}{k}": Q[i, j] for k, (i, j) in ij.items()}


def shell_parts(block: ShellBlock, mats: LayupMaterials):
    """The 13 stiffness and 2 mass parts of a panel's shells, COO triplets each
    (``K_PARTS``, ``M_PARTS``)."""
    h = block.laminate.thickness
    length = np.sqrt(block.areas.min())
    if h >= length:
        raise InputError(f"panel {block.name}: thickness {h * 1e3:.1f} mm is not below its "
                         f"smallest element's size {length * 1e3:.1f} mm (pyfe3d's thin-shell "
                         "transverse shear, which the layup sensitivities assume)")
    props = []
    for kind in ("A", "D"):
        for m in MATERIALS:
            props.append(_unit_prop(h, _matrix_entries(kind, mats.qbar[m])))
    props += [_unit_prop(h, {"A44": 1.0}), _unit_prop(h, {"A45": 1.0}),
              _unit_prop(h, {"A55": 1.0})]
    work = copy.copy(block)
    k_parts = []
    for prop in props:
        work.prop = prop
        k_parts.append(work.stiffness_coo())
    m_parts = []
    for name in M_PARTS:
        work.prop = _unit_prop(h, {name: 1.0})
        m_parts.append(work.mass_coo())
    return k_parts, m_parts
