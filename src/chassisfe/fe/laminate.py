"""Classical Lamination Theory of a layup, through the ``composites`` library (0.10.1).

Formulation: Hyer, *Stress Analysis of Fiber-Reinforced Composite Materials* (2009), ch. 7-9
(reduced stiffnesses Q, transformed Qbar, the ABD matrix, mid-plane strains and curvatures),
and Reddy, *Mechanics of Laminated Composite Plates and Shells* (2003), ch. 3 (first-order
shear deformation theory). Everything is SI: A in N/m, B in N, D in N m, the transverse
shear stiffness in N/m, the areal mass in kg/m^2.

Transverse shear uses the library's default equilibrium correction of Rohwer (1988), not a
constant 5/6: for a sandwich the 5/6 factor on sum(G h) counts the soft core and the stiff
faces alike and comes out 6-11 times too stiff, while Rohwer lands on the sandwich estimate
G_core d^2 / t_c (Zenkert, An Introduction to Sandwich Construction, ch. 3;
docs/validation.md).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from composites import laminated_plate

from ..errors import InputError
from ..model.layup import Layup, Material, lookup_material, parse_layup, substitute_angle
from ..model.materials import IsotropicMaterial

# rows/columns of the in-plane components (xx, yy, xy) in composites' 6x6 stress order
# {xx, yy, zz, yz, xz, xy}
_IN_PLANE = np.array([0, 1, 5])


def laminaprop(mat: Material) -> tuple[float, ...]:
    """(E1, E2, nu12, G12, G13, G23) of a material (Pa), the ``composites`` plane-stress tuple."""
    if isinstance(mat, IsotropicMaterial):
        return (mat.E, mat.E, mat.nu, mat.G, mat.G, mat.G)
    return (mat.E1, mat.E2, mat.nu12, mat.G12, mat.G13, mat.G23)


@dataclass(frozen=True)
class EngineeringConstants:
    """Equivalent in-plane constants of the laminate (Pa), from the inverse a of ABD.

    Ex = 1 / (h a11), Ey = 1 / (h a22), Gxy = 1 / (h a66), nuxy = -a12 / a11: the laminate
    under a membrane load with zero moments and free curvatures (Hyer 9.3; identical to
    the A-inverse values of a symmetric laminate).
    """

    Ex: float
    Ey: float
    Gxy: float
    nuxy: float
    nuyx: float


@dataclass(frozen=True, eq=False)
class Laminate:
    """CLT stiffnesses of a layup in SI units; plies bottom (z = -h/2) to top.

    ``shear`` is [[A44, A45], [A45, A55]] with 4 = yz and 5 = xz (Reddy's order), the shear
    correction already applied. ``z`` holds the ply interfaces from the mid-plane.
    ``areal_mass`` (kg/m^2) and ``rotary_inertia`` (integral of rho z^2, kg) are None when
    a ply material has no density (Hyer's Table 2.1 materials).
    """

    layup: Layup
    ABD: np.ndarray
    shear: np.ndarray
    z: np.ndarray
    areal_mass: float | None
    rotary_inertia: float | None
    constants: EngineeringConstants
    laminaprops: tuple[tuple[float, ...], ...]
    densities: tuple[float, ...]
    shear_correction: str | None = "rohwer"
    # the composites.Laminate behind it (Any: composites is untyped)
    clt: Any = field(default=None, repr=False)

    @property
    def A(self) -> np.ndarray:
        return self.ABD[:3, :3]

    @property
    def B(self) -> np.ndarray:
        return self.ABD[:3, 3:]

    @property
    def D(self) -> np.ndarray:
        return self.ABD[3:, 3:]

    @property
    def thickness(self) -> float:
        return float(self.z[-1] - self.z[0])

    @property
    def angles(self) -> tuple[float, ...]:
        return self.layup.angles


def build_laminate(layup: Layup, shear_correction: str | None = "rohwer",
                   materials: Mapping[str, Material] | None = None) -> Laminate:
    """ABD, transverse shear, areal mass and equivalent constants of ``layup``.

    ``shear_correction`` is passed to ``composites.laminated_plate``; keep the default
    ``'rohwer'`` for sandwiches (see the module docstring). Ply materials are looked up
    in ``materials`` first, then in the library.
    """
    if len(layup) == 0:
        raise InputError("layup has no plies", field="layup")
    mats = [lookup_material(p.material_name, materials) for p in layup.plies]
    props = tuple(laminaprop(m) for m in mats)
    rhos = tuple(float(m.rho) if m.rho is not None else 0.0 for m in mats)
    thicknesses = [p.thickness_m for p in layup.plies]
    if min(thicknesses) <= 0:
        raise InputError(f"ply thicknesses must be positive, got {min(thicknesses):g} m",
                         field="layup")
    clt = laminated_plate(list(layup.angles), plyts=thicknesses, laminaprops=list(props),
                          rhos=list(rhos), shear_correction=shear_correction)
    z = np.concatenate(([0.0], np.cumsum(thicknesses))) - clt.h / 2
    has_mass = all(m.rho is not None for m in mats)
    constants = EngineeringConstants(clt.e1, clt.e2, clt.g12, clt.nu12, clt.nu21)
    return Laminate(layup, np.array(clt.ABD), np.array(clt.Ats), z,
                    float(clt.intrho) if has_mass else None,
                    float(clt.intrhoz2) if has_mass else None, constants, props, rhos,
                    shear_correction, clt)


@dataclass(frozen=True)
class PlyResponse:
    """Mid-plane strains/curvatures and per-ply strains and stresses in material axes.

    ``z`` is (nplies, 3): bottom, middle and top of each ply (m). ``strain`` is
    (nplies, 3, 3) with the last axis (eps1, eps2, gamma12) (engineering shear);
    ``stress`` likewise (sigma1, sigma2, tau12) in Pa. ``strain_xy`` holds the same
    strains in laminate axes (eps_x, eps_y, gamma_xy).
    """

    eps0: np.ndarray
    kappa: np.ndarray
    z: np.ndarray
    strain_xy: np.ndarray
    strain: np.ndarray
    stress: np.ndarray


def ply_response(lam: Laminate, N=(0.0, 0.0, 0.0), M=(0.0, 0.0, 0.0)) -> PlyResponse:
    """Ply strains and stresses for resultants N (N/m) and M (N m/m) (Hyer 9.1-9.2).

    Solve {N; M} = ABD {eps0; kappa}, take eps = eps0 + z kappa at each ply's bottom,
    middle and top, rotate to the ply axes with the engineering-strain transformation
    (the transpose of the lamina-to-laminate stress transformation, Hyer 5.4) and apply
    the ply's reduced stiffness Q.
    """
    load = np.concatenate([np.asarray(N, float), np.asarray(M, float)])
    if load.shape != (6,):
        raise InputError("N and M need three components each", field="resultants")
    eps0, kappa = np.split(np.linalg.solve(lam.ABD, load), 2)
    zb, zt = lam.z[:-1], lam.z[1:]
    z = np.stack([zb, (zb + zt) / 2, zt], axis=1)
    strain_xy = eps0 + z[..., None] * kappa
    t_strain = np.array([_strain_to_material(p) for p in lam.clt.plies])
    q = np.array([_reduced_stiffness(p) for p in lam.laminaprops])
    strain = np.einsum("kij,kpj->kpi", t_strain, strain_xy)
    stress = np.einsum("kij,kpj->kpi", q, strain)
    return PlyResponse(eps0, kappa, z, strain_xy, strain, stress)


def ply_states(lam: Laminate, eps0: np.ndarray, kappa: np.ndarray):
    """Ply strains and stresses in material axes at the bottom and top of every ply.

    ``eps0`` and ``kappa`` (..., 3) are the laminate-axis mid-plane strains and curvatures
    (for example one per element and case); eps(z) = eps0 + z kappa (CLT, Hyer 6.2) at
    z = lam.z[k] and lam.z[k + 1], rotated by the ply angle (Hyer 5.4) and multiplied by
    the ply's reduced stiffness Q. Returns (strain, stress), each (..., n_plies, 2, 3):
    (eps1, eps2, gamma12) and (sigma1, sigma2, tau12) in Pa, index 0 the ply's bottom.
    """
    eps0, kappa = np.asarray(eps0, float), np.asarray(kappa, float)
    z = np.stack([lam.z[:-1], lam.z[1:]], axis=1)                      # (n_plies, 2)
    strain_xy = eps0[..., None, None, :] + z[..., None] * kappa[..., None, None, :]
    t_strain = np.array([_strain_to_material(p) for p in lam.clt.plies])
    q = np.array([_reduced_stiffness(p) for p in lam.laminaprops])
    strain = np.einsum("kij,...kpj->...kpi", t_strain, strain_xy)
    return strain, np.einsum("kij,...kpj->...kpi", q, strain)


def _strain_to_material(ply) -> np.ndarray:
    """3x3 map of (eps_x, eps_y, gamma_xy) to (eps1, eps2, gamma12) for one ply."""
    to_laminate = np.asarray(ply.get_transf_matrix_stress_to_laminate())
    return to_laminate.T[np.ix_(_IN_PLANE, _IN_PLANE)]


def _reduced_stiffness(prop: tuple[float, ...]) -> np.ndarray:
    """Plane-stress reduced stiffness Q in material axes (Hyer eq. 4.4)."""
    e1, e2, nu12, g12 = prop[:4]
    nu21 = nu12 * e2 / e1
    den = 1.0 - nu12 * nu21
    return np.array([[e1 / den, nu12 * e2 / den, 0.0],
                     [nu12 * e2 / den, e2 / den, 0.0],
                     [0.0, 0.0, g12]])


@dataclass(frozen=True)
class AngleSweep:
    """Ply mid-plane strains/stresses (material axes) of a layup template against theta.

    ``strain`` and ``stress`` are (n_theta, n_plies, 3); ``ply_angles`` (n_theta, n_plies).
    """

    theta_deg: np.ndarray
    ply_angles: np.ndarray
    z_mid: np.ndarray
    strain: np.ndarray
    stress: np.ndarray


def angle_sweep(template: str, theta_deg, N=(0.0, 0.0, 0.0), M=(0.0, 0.0, 0.0),
                **layup_options) -> AngleSweep:
    """Thesis Fig. 2.1 (after Hyer ch. 9): how ply strains follow the fibre angle.

    ``template`` is a layup string with the placeholder ``theta`` (``[theta]_8``);
    ``layup_options`` go to :func:`~chassisfe.model.layup.parse_layup`.
    """
    theta = np.atleast_1d(np.asarray(theta_deg, float))
    results = []
    for t in theta:
        lam = build_laminate(parse_layup(substitute_angle(template, t), **layup_options))
        results.append((lam.angles, ply_response(lam, N, M)))
    if len({len(a) for a, _ in results}) != 1:  # pragma: no cover - same template throughout
        raise InputError("the template gives different ply counts", field="layup")
    return AngleSweep(theta, np.array([a for a, _ in results]),
                      results[0][1].z[:, 1],
                      np.array([r.strain[:, 1] for _, r in results]),
                      np.array([r.stress[:, 1] for _, r in results]))
