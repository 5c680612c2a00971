"""First-ply failure of a unidirectional ply under plane stress, and the sandwich checks.

Every criterion returns the reserve factor R: the factor on the ply's stress state
(sigma1, sigma2, tau12) at which the criterion reaches 1 (R < 1 fails; utilisation 1 / R),
and the failure mode. Strengths are magnitudes (Xc, Yc > 0), Pa.

- ``max-stress``: R = min(X / |sigma1|, Y / |sigma2|, S / |tau12|), X = Xt or Xc and
  Y = Yt or Yc by the sign (Kaw, Mechanics of Composite Materials, 2nd ed., 2.8.1).
- ``tsai-wu``: F1 s1 + F2 s2 + F11 s1^2 + F22 s2^2 + F66 t^2 + 2 F12 s1 s2 = 1 with
  F1 = 1/Xt - 1/Xc, F2 = 1/Yt - 1/Yc, F11 = 1/(Xt Xc), F22 = 1/(Yt Yc), F66 = 1/S^2 and by
  default F12 = -1/2 sqrt(F11 F22) (Tsai & Hahn 1980; Kaw 2.8.4); the load factor solves
  a R^2 + b R = 1, a the quadratic and b the linear part: R = (-b + sqrt(b^2 + 4 a)) / (2 a).
  Mode: the stress component with the largest share of a R^2 + b R.
- ``hashin`` (Hashin, J. Appl. Mech. 47, 1980, plane stress):
  fibre tension (s1 >= 0) (s1/Xt)^2 + (t/S)^2 = 1; fibre compression (s1 < 0) |s1| = Xc;
  matrix tension (s2 >= 0) (s2/Yt)^2 + (t/S)^2 = 1; matrix compression (s2 < 0)
  (s2/(2 S_T))^2 + [(Yc/(2 S_T))^2 - 1] s2/Yc + (t/S)^2 = 1, S_T the transverse shear
  strength (default: S, stated where used). R is the smallest of the fibre and matrix
  factors, each solved exactly (the quadratics in R, a R^2 + b R = 1).

Sandwich checks (``sandwich_checks``):

- core shear tau = Q / d, d the distance between the face centroids (Zenkert, An
  Introduction to Sandwich Construction, 1995, eq. 4.9: the core carries the whole shear
  force, uniformly, when the core is weak), Q_xz against the L strength and Q_yz against the
  W strength (axis 1 of the core = the shell's material axis = the ribbon direction L); the
  utilisation is the quadratic interaction sqrt((tau_xz/S_L)^2 + (tau_yz/S_W)^2).
- face wrinkling: sigma_wr = 0.5 (E_f E_c G_c)^(1/3) (Hoff & Mautner, J. Aeronaut. Sci. 12,
  1945; Zenkert eq. 8.16, the usual design value with the 0.5 knock-down), E_f the face's
  membrane modulus in the loaded direction, E_c the core's through-thickness modulus and G_c
  its transverse shear modulus in that direction; against the face's compressive membrane
  stress.
- intracell dimpling: sigma_d = 2 E_f / (1 - nu_f^2) (t_f / s)^2, s the cell size (Kuenzi,
  FPL-070, 1965; Zenkert eq. 8.20; HexWeb Honeycomb Sandwich Design Technology), t_f the face
  thickness; against the same face stress.

The through-thickness checks (interlaminar shear at the ply interfaces, the core's flatwise
compression) are fe/through_thickness.py's, called from ``check_laminate``.

Both face checks take the face's in-plane stress resultant, averaged through it (N_face /
t_f), in the laminate axes x and y and its most compressive principal value; E_f and nu_f are
the face laminate's membrane constants (1 / (t_f a11), -a12 / a11 of its own A-inverse).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..model.layup import lookup_material
from .laminate import Laminate, ply_states
from .through_thickness import flatwise_compression_rf, interlaminar_shear
from .through_thickness import ply_qbar as _qbar

CRITERIA = ("max-stress", "tsai-wu", "hashin")
PLY_MODES = ("fibre tension", "fibre compression", "matrix tension", "matrix compression",
             "in-plane shear")


def _strengths(mat):
    return mat.xt, mat.xc, mat.yt, mat.yc, mat.s12


def _quadratic_factor(a, b):
    """The positive root of a R^2 + b R = 1 (a >= 0), cancellation-free: 2 / (b + sqrt(b^2
    + 4 a)) for b > 0, (sqrt(b^2 + 4 a) - b) / (2 a) otherwise; inf if nothing loads it."""
    a, b = np.broadcast_arrays(np.asarray(a, float), np.asarray(b, float))
    disc = np.sqrt(b * b + 4 * a)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = np.where(b > 0, 2.0 / (b + disc), (disc - b) / (2 * a))
    return np.where((a <= 0) & (b <= 0), np.inf, out)


def max_stress(stress, mat):
    """(R, mode index into PLY_MODES) for stresses (..., 3)."""
    xt, xc, yt, yc, s = _strengths(mat)
    s1, s2, t = (np.asarray(stress, float)[..., k] for k in range(3))
    with np.errstate(divide="ignore"):
        ratios = np.stack([np.where(s1 >= 0, s1 / xt, 0.0), np.where(s1 < 0, -s1 / xc, 0.0),
                           np.where(s2 >= 0, s2 / yt, 0.0), np.where(s2 < 0, -s2 / yc, 0.0),
                           np.abs(t) / s], axis=-1)
    worst = ratios.max(axis=-1)
    with np.errstate(divide="ignore"):
        return np.where(worst > 0, 1.0 / worst, np.inf), ratios.argmax(axis=-1)


def tsai_wu_coefficients(mat, f12: float | None = None):
    """F1, F2, F11, F22, F66, F12 (module docstring); ``f12`` the normalised interaction
    F12 / sqrt(F11 F22), default -1/2."""
    xt, xc, yt, yc, s = _strengths(mat)
    f11, f22 = 1 / (xt * xc), 1 / (yt * yc)
    return (1 / xt - 1 / xc, 1 / yt - 1 / yc, f11, f22, 1 / s ** 2,
            (-0.5 if f12 is None else f12) * np.sqrt(f11 * f22))


def tsai_wu(stress, mat, f12: float | None = None):
    """(R, mode) by Tsai-Wu, R solving a R^2 + b R = 1 (module docstring)."""
    F1, F2, F11, F22, F66, F12 = tsai_wu_coefficients(mat, f12)
    s1, s2, t = (np.asarray(stress, float)[..., k] for k in range(3))
    a = F11 * s1 ** 2 + F22 * s2 ** 2 + F66 * t ** 2 + 2 * F12 * s1 * s2
    b = F1 * s1 + F2 * s2
    R = _quadratic_factor(a, b)
    # mode: the largest positive share of the criterion at failure
    with np.errstate(invalid="ignore"):
        share = np.stack([F1 * s1 * R + F11 * (s1 * R) ** 2,
                          F2 * s2 * R + F22 * (s2 * R) ** 2, F66 * (t * R) ** 2], axis=-1)
    k = np.nan_to_num(share, nan=0.0, posinf=0.0).argmax(axis=-1)
    mode = np.select([k == 0, k == 1], [np.where(s1 >= 0, 0, 1), np.where(s2 >= 0, 2, 3)], 4)
    return R, mode


def hashin(stress, mat, transverse_shear: float | None = None):
    """(R, mode) by Hashin's 1980 plane-stress criteria (module docstring); S_T defaults
    to S12."""
    xt, xc, yt, yc, s = _strengths(mat)
    st = s if transverse_shear is None else transverse_shear
    s1, s2, t = (np.asarray(stress, float)[..., k] for k in range(3))
    shear = (t / s) ** 2
    fibre = np.where(s1 >= 0, _quadratic_factor((s1 / xt) ** 2 + shear, 0.0),
                     _quadratic_factor(0.0, -s1 / xc))
    matrix = np.where(s2 >= 0, _quadratic_factor((s2 / yt) ** 2 + shear, 0.0),
                      _quadratic_factor((s2 / (2 * st)) ** 2 + shear,
                                        ((yc / (2 * st)) ** 2 - 1) * s2 / yc))
    R = np.minimum(fibre, matrix)
    mode = np.where(fibre <= matrix, np.where(s1 >= 0, 0, 1), np.where(s2 >= 0, 2, 3))
    return R, mode


def ply_reserve(stress, mat, criterion: str = "tsai-wu"):
    """(R, mode index) of plies of material ``mat`` by ``criterion`` (CRITERIA)."""
    if criterion not in CRITERIA:
        raise InputError(f"unknown criterion {criterion!r} (one of {', '.join(CRITERIA)})",
                         field="criterion")
    if not mat.has_ply_strengths:
        raise InputError(f"ply material {mat.name!r} has no strengths (xt, xc, yt, yc, s12)",
                         field="materials")
    return {"max-stress": max_stress, "tsai-wu": tsai_wu, "hashin": hashin}[criterion](
        stress, mat)


@dataclass(frozen=True)
class CriterionTerms:
    """One ply stress state by one criterion, written out so that its reserve factor can be
    redone by hand: the governing mode, its terms (name -> value, dimensionless, at the
    ply's stresses, i.e. at R = 1), which of them are quadratic in the load factor (the rest
    are linear), and their sums ``a`` (quadratic) and ``b`` (linear); the reserve factor is
    the positive root of a R^2 + b R = 1 (``reserve_factor``)."""

    mode: str
    terms: dict
    quadratic: tuple
    a: float
    b: float

    @property
    def reserve_factor(self) -> float:
        return float(_quadratic_factor(self.a, self.b))

    def text(self) -> str:
        """"name = value; ..." (quadratic terms marked by their squares in the name)."""
        return "; ".join(f"{k} = {v:.6g}" for k, v in self.terms.items())


def criterion_terms(stress, mat, criterion: str = "tsai-wu") -> CriterionTerms:
    """The terms of ``criterion`` (CRITERIA; module docstring) at one ply stress state
    (sigma1, sigma2, tau12) of material ``mat``: for Tsai-Wu all six (a = F11 s1^2 + F22
    s2^2 + F66 t12^2 + 2 F12 s1 s2, b = F1 s1 + F2 s2); for Hashin the governing mode's
    (the smaller of the fibre and matrix factors); for maximum stress the three ratios, b
    the largest (a = 0)."""
    s1, s2, t = (float(x) for x in stress)
    xt, xc, yt, yc, s = _strengths(mat)
    if criterion == "tsai-wu":
        F1, F2, F11, F22, F66, F12 = tsai_wu_coefficients(mat)
        terms = {"F1 s1": F1 * s1, "F2 s2": F2 * s2, "F11 s1^2": F11 * s1 ** 2,
                 "F22 s2^2": F22 * s2 ** 2, "F66 t12^2": F66 * t ** 2,
                 "2 F12 s1 s2": 2 * F12 * s1 * s2}
        quadratic = ("F11 s1^2", "F22 s2^2", "F66 t12^2", "2 F12 s1 s2")
        mode = PLY_MODES[int(tsai_wu(np.array([s1, s2, t]), mat)[1])]
    elif criterion == "hashin":
        modes = {}
        if s1 >= 0:
            modes["fibre tension"] = ({"(s1/Xt)^2": (s1 / xt) ** 2, "(t12/S)^2": (t / s) ** 2},
                                      ("(s1/Xt)^2", "(t12/S)^2"))
        else:
            modes["fibre compression"] = ({"-s1/Xc": -s1 / xc}, ())
        if s2 >= 0:
            modes["matrix tension"] = ({"(s2/Yt)^2": (s2 / yt) ** 2, "(t12/S)^2": (t / s) ** 2},
                                       ("(s2/Yt)^2", "(t12/S)^2"))
        else:          # S_T = S12 (``hashin``'s default)
            modes["matrix compression"] = (
                {"(s2/(2 S_T))^2": (s2 / (2 * s)) ** 2,
                 "((Yc/(2 S_T))^2 - 1) s2/Yc": ((yc / (2 * s)) ** 2 - 1) * s2 / yc,
                 "(t12/S)^2": (t / s) ** 2}, ("(s2/(2 S_T))^2", "(t12/S)^2"))

        def factor(item):
            terms, quad = item[1]
            return float(_quadratic_factor(sum(v for k, v in terms.items() if k in quad),
                                           sum(v for k, v in terms.items() if k not in quad)))
        fibre, matrix = list(modes.items())
        mode, (terms, quadratic) = fibre if factor(fibre) <= factor(matrix) else matrix
    elif criterion == "max-stress":
        terms = {("s1/Xt" if s1 >= 0 else "-s1/Xc"): s1 / xt if s1 >= 0 else -s1 / xc,
                 ("s2/Yt" if s2 >= 0 else "-s2/Yc"): s2 / yt if s2 >= 0 else -s2 / yc,
                 "|t12|/S": abs(t) / s}
        quadratic = ()
        mode = PLY_MODES[int(max_stress(np.array([s1, s2, t]), mat)[1])]
        top = max(terms.values())
        return CriterionTerms(mode, terms, quadratic, 0.0, top)
    else:
        raise InputError(f"unknown criterion {criterion!r} (one of {', '.join(CRITERIA)})",
                         field="criterion")
    a = sum(v for k, v in terms.items() if k in quadratic)
    b = sum(v for k, v in terms.items() if k not in quadratic)
    return CriterionTerms(mode, terms, tuple(quadratic), float(a), float(b))


def wrinkling_stress(E_face: float, E_core: float, G_core: float) -> float:
    """Hoff & Mautner's face wrinkling stress 0.5 (E_f E_c G_c)^(1/3) (module docstring)."""
    return 0.5 * np.cbrt(E_face * E_core * G_core)


def dimpling_stress(E_face: float, nu_face: float, t_face: float, cell: float) -> float:
    """Intracell dimpling stress 2 E_f / (1 - nu_f^2) (t_f / s)^2 (module docstring)."""
    return 2.0 * E_face / (1.0 - nu_face ** 2) * (t_face / cell) ** 2


@dataclass(frozen=True)
class Sandwich:
    """A laminate with one core ply between two faces: the core's index, material and
    thickness, the faces' ply indices, thicknesses, centroid distance d (m) and membrane
    constants (the smaller of E_x, E_y of each face's own A-inverse, and its nu_xy)."""

    core: int
    core_material: object
    core_thickness: float
    faces: tuple[np.ndarray, np.ndarray]
    face_thickness: tuple[float, float]
    d: float
    face_modulus: tuple[float, float]
    face_poisson: tuple[float, float]


def sandwich_of(lam: Laminate, materials=None) -> Sandwich | None:
    """The laminate as a sandwich (one ply whose material is a honeycomb core with plies on
    both sides), or None."""
    mats = [lookup_material(p.material_name, materials) for p in lam.layup.plies]
    cores = [k for k, m in enumerate(mats) if getattr(m, "is_core", False)]
    if len(cores) != 1 or cores[0] in (0, len(mats) - 1):
        return None
    k = cores[0]
    faces = (np.arange(k), np.arange(k + 1, len(mats)))
    zc = (lam.z[:-1] + lam.z[1:]) / 2
    t = np.diff(lam.z)
    centroids = [float((zc[f] * t[f]).sum() / t[f].sum()) for f in faces]
    moduli, poisson = [], []
    for f in faces:
        A = np.zeros((3, 3))
        for j in f:
            A += _qbar(lam, j) * t[j]
        a = np.linalg.inv(A)
        tf = t[f].sum()
        moduli.append(float(min(1 / (tf * a[0, 0]), 1 / (tf * a[1, 1]))))
        poisson.append(float(-a[0, 1] / a[0, 0]))
    return Sandwich(k, mats[k], float(t[k]), faces, (float(t[faces[0]].sum()),
                    float(t[faces[1]].sum())), centroids[1] - centroids[0], tuple(moduli),
                    tuple(poisson))


@dataclass(frozen=True)
class LaminateCheck:
    """Per element and case (arrays (ne, nc)): the worst ply's reserve factor, its ply index,
    position (0 bottom, 1 top of the ply) and mode (index into PLY_MODES); the core shear,
    face wrinkling and intracell dimpling reserve factors (inf if not a sandwich or the core
    has no allowables), and the core shear stresses tau_L, tau_W (Pa); the interlaminar
    shear at the ply interfaces and the core's flatwise compression
    (fe/through_thickness.py)."""

    ply_rf: np.ndarray
    ply: np.ndarray
    position: np.ndarray
    ply_mode: np.ndarray
    core_shear_rf: np.ndarray
    wrinkling_rf: np.ndarray
    dimpling_rf: np.ndarray
    tau_core: np.ndarray
    face_stress: np.ndarray
    interlaminar_rf: np.ndarray | None = None     # (ne, nc), fe/through_thickness.py
    interlaminar_tau: np.ndarray | None = None    # (ne, nc) the largest interface shear, Pa
    interface: np.ndarray | None = None           # (ne, nc) between plies k and k + 1
    flatwise_rf: np.ndarray | None = None         # (ne, nc) core flatwise compression
    ply_stress: np.ndarray | None = None          # (ne, nc, 3) the worst ply's s1, s2, t12, Pa


def check_laminate(lam: Laminate, eps0, kappa, Q, criterion: str = "tsai-wu",
                   materials=None, sigma_z=None) -> LaminateCheck:
    """Ply failure and the sandwich checks (module docstring) of a laminate whose centre
    strains ``eps0``, ``kappa`` (ne, 3, nc) and shear resultants ``Q`` (ne, 2, nc, Q_xz and
    Q_yz) are in its material axes (fe/shell_strains.py); the interlaminar shear from ``Q``
    and, for a sandwich, the core's flatwise compression under the out-of-plane normal
    stress ``sigma_z`` (ne, nc; Pa, compression negative) where given."""
    eps0, kappa = np.moveaxis(eps0, 1, -1), np.moveaxis(kappa, 1, -1)      # (ne, nc, 3)
    strain, stress = ply_states(lam, eps0, kappa)                         # (ne, nc, k, 2, 3)
    mats = [lookup_material(p.material_name, materials) for p in lam.layup.plies]
    shape = eps0.shape[:2]
    rf = np.full(shape + (len(mats), 2), np.inf)
    mode = np.zeros(shape + (len(mats), 2), int)
    for name in {m.name for m in mats}:
        k = [j for j, m in enumerate(mats) if m.name == name]
        mat = mats[k[0]]
        if getattr(mat, "is_core", False) or not getattr(mat, "has_ply_strengths", False):
            continue
        rf[..., k, :], mode[..., k, :] = ply_reserve(stress[..., k, :, :], mat, criterion)
    flat = rf.reshape(shape + (-1,))
    worst = flat.argmin(axis=-1)
    ply, position = np.divmod(worst, 2)
    ply_rf = np.take_along_axis(flat, worst[..., None], -1)[..., 0]
    ply_mode = np.take_along_axis(mode.reshape(shape + (-1,)), worst[..., None], -1)[..., 0]
    worst_stress = np.take_along_axis(stress.reshape(shape + (-1, 3)), worst[..., None, None],
                                      -2)[..., 0, :]
    inf = np.full(shape, np.inf)
    ils = interlaminar_shear(lam, Q, mats)
    through = dict(interlaminar_rf=ils.reserve_factor, interlaminar_tau=ils.tau,
                   interface=ils.interface, ply_stress=worst_stress)
    sw = sandwich_of(lam, materials)
    if sw is None:
        return LaminateCheck(ply_rf, ply, position, ply_mode, inf, inf, inf,
                             np.zeros(shape + (2,)), np.zeros(shape + (2,)), **through,
                             flatwise_rf=inf)
    core = sw.core_material
    tau = np.moveaxis(np.asarray(Q, float), 1, -1) / sw.d                  # (ne, nc, 2)
    if core.core_shear_l and core.core_shear_w:
        util = np.hypot(tau[..., 0] / core.core_shear_l, tau[..., 1] / core.core_shear_w)
        with np.errstate(divide="ignore"):
            core_rf = np.where(util > 0, 1 / np.maximum(util, 1e-300), np.inf)
    else:
        core_rf = inf
    # face membrane stress (laminate axes): the mean through each face of Qbar eps(z)
    t = np.diff(lam.z)
    wr_rf, dm_rf, face_min = inf.copy(), inf.copy(), np.zeros(shape + (2,))
    for side, f in enumerate(sw.faces):
        zc = (lam.z[:-1] + lam.z[1:])[f] / 2
        Nf = sum(np.einsum("ij,...j->i...", _qbar(lam, j), eps0 + zc[i] * kappa) * t[j]
                 for i, j in enumerate(f))                                  # (3, ne, nc)
        sx, sy, txy = Nf / sw.face_thickness[side]
        smin = (sx + sy) / 2 - np.hypot((sx - sy) / 2, txy)                 # most compressive
        face_min[..., side] = smin
        E_f, nu_f = sw.face_modulus[side], sw.face_poisson[side]
        allow_wr = wrinkling_stress(E_f, core.E3, min(core.G13, core.G23))
        comp = np.maximum(-smin, 0.0)
        with np.errstate(divide="ignore"):
            wr_rf = np.minimum(wr_rf, np.where(comp > 0, allow_wr / comp, np.inf))
            if core.cell_size:
                allow_dm = dimpling_stress(E_f, nu_f, sw.face_thickness[side], core.cell_size)
                dm_rf = np.minimum(dm_rf, np.where(comp > 0, allow_dm / comp, np.inf))
    flat = inf if sigma_z is None else flatwise_compression_rf(sigma_z, core)
    return LaminateCheck(ply_rf, ply, position, ply_mode, core_rf, wr_rf, dm_rf, tau, face_min,
                         **through, flatwise_rf=flat)
