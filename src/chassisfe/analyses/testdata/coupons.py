"""Lamina properties from coupon tests by the standards' methods, and coupons simulated from a
material card (the round trip's other half).

Reduction (``reduce_coupons``), per specimen:

- **chord modulus** (ASTM D3039-17, 11.6 and 13.3): E = (sigma(eps_hi) - sigma(eps_lo)) /
  (eps_hi - eps_lo) over the axial strain range 1000-3000 microstrain; the stresses at the two
  strain points are interpolated linearly between the neighbouring samples (the standard
  takes "the data points nearest"; with a sampled curve the interpolation is the same to the
  sampling resolution and makes the result independent of it);
- **Poisson's ratio** (D3039 13.4): nu12 = -(eps_t(eps_hi) - eps_t(eps_lo)) / (eps_hi - eps_lo)
  over the same axial strain range, from the 0 deg coupons;
- **in-plane shear** (ASTM D3518-18, 13): a [+45/-45]ns coupon in tension, tau12 = P / (2 A),
  gamma12 = eps_x - eps_y; the chord shear modulus over gamma12 = 2000-6000 microstrain; the
  shear strength is the largest tau12 up to gamma12 = 5 % (the standard ends the test there
  and reports the stress at 5 % if the coupon has not failed);
- **strengths** from the peak load: F = P_max / A (tension, and compression as magnitudes).

Over the specimens of a property: the mean, the sample standard deviation (n - 1) and the
coefficient of variation (D3039 13.1-13.3). The material card (an
:class:`~chassisfe.model.materials.OrthotropicMaterial`) carries the means; what coupons cannot
measure (through the thickness) is taken from ``CouponSet.assumed`` and named as assumed.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import InputError
from ...fe.laminate import build_laminate
from ...model.coupons import CouponSet, CouponSpecimen
from ...model.layup import parse_layup
from ...model.materials import OrthotropicMaterial

CHORD_D3039 = (1000e-6, 3000e-6)
CHORD_D3518 = (2000e-6, 6000e-6)
SHEAR_STRAIN_LIMIT = 0.05


def _at(x: np.ndarray, y: np.ndarray, x0: float, what: str, file: str) -> float:
    """y where x first reaches x0, linear between the neighbouring samples."""
    above = np.flatnonzero(x >= x0)
    if not len(above):
        raise InputError(f"{what} reaches only {x.max() * 1e6:.0f} microstrain; the chord "
                         f"range needs {x0 * 1e6:.0f}", file=file)
    i = int(above[0])
    if i == 0:
        if x[0] == x0:
            return float(y[0])
        raise InputError(f"{what} starts above {x0 * 1e6:.0f} microstrain", file=file)
    x1, x2, y1, y2 = x[i - 1], x[i], y[i - 1], y[i]
    return float(y1 + (y2 - y1) * (x0 - x1) / (x2 - x1))


def _to_peak(s: CouponSpecimen):
    """The samples up to the peak |load| (the loading curve)."""
    i = int(np.argmax(np.abs(s.load)))
    return slice(0, i + 1)


def chord(x: np.ndarray, y: np.ndarray, lo: float, hi: float, what: str = "strain",
          file: str = "") -> float:
    """(y(hi) - y(lo)) / (hi - lo) on the curve y(x) (module docstring)."""
    return (_at(x, y, hi, what, file) - _at(x, y, lo, what, file)) / (hi - lo)


def tension_modulus(s: CouponSpecimen) -> float:
    """D3039 chord modulus (Pa)."""
    k = _to_peak(s)
    return chord(s.axial[k], s.stress[k], *CHORD_D3039, "axial strain", s.file)


def poisson_ratio(s: CouponSpecimen) -> float:
    """D3039 Poisson's ratio from the transverse strain over the chord range."""
    if s.transverse is None:
        raise InputError("nu12 needs a transverse strain column", file=s.file)
    k = _to_peak(s)
    return -chord(s.axial[k], s.transverse[k], *CHORD_D3039, "axial strain", s.file)


def shear_curve(s: CouponSpecimen) -> tuple[np.ndarray, np.ndarray]:
    """D3518: (gamma12, tau12) = (eps_x - eps_y, P / (2 A))."""
    if s.transverse is None:
        raise InputError("the +-45 shear test needs a transverse strain column", file=s.file)
    return s.axial - s.transverse, s.load / (2 * s.area)


def shear_modulus(s: CouponSpecimen) -> float:
    gamma, tau = shear_curve(s)
    k = _to_peak(s)
    return chord(gamma[k], tau[k], *CHORD_D3518, "shear strain", s.file)


def shear_strength(s: CouponSpecimen) -> float:
    """The largest tau12 up to gamma12 = 5 % (D3518)."""
    gamma, tau = shear_curve(s)
    k = _to_peak(s)
    g, t = gamma[k], tau[k]
    inside = g <= SHEAR_STRAIN_LIMIT
    best = float(t[inside].max()) if inside.any() else -np.inf
    if not inside.all():
        best = max(best, _at(g, t, SHEAR_STRAIN_LIMIT, "shear strain", s.file))
    return best


def strength(s: CouponSpecimen) -> float:
    """P_max / A (magnitude, Pa)."""
    return float(np.abs(s.load).max()) / s.area


@dataclass(frozen=True)
class Statistic:
    """A property over the specimens: ``values`` per specimen, mean, sample standard deviation
    (n - 1) and coefficient of variation (%); one specimen has no spread (None for both)."""

    name: str
    units: str
    method: str
    specimens: tuple[str, ...]
    values: tuple[float, ...]

    @property
    def n(self) -> int:
        return len(self.values)

    @property
    def mean(self) -> float:
        return float(np.mean(self.values))

    @property
    def std(self) -> float | None:
        return float(np.std(self.values, ddof=1)) if self.n > 1 else None

    @property
    def cv_percent(self) -> float | None:
        if self.std is None:
            return None
        return 100.0 * self.std / abs(self.mean) if self.mean else float("nan")

    def as_dict(self, scale: float = 1.0) -> dict:
        return {"mean": self.mean / scale,
                "std": None if self.std is None else self.std / scale,
                "cv_percent": self.cv_percent, "n": self.n, "method": self.method,
                "specimens": {n: v / scale for n, v in zip(self.specimens, self.values)}}


# property -> (test, function, units, method)
PROPERTIES = {
    "E1": ("tension_0", tension_modulus, "Pa", "ASTM D3039 chord modulus, 1000-3000 ue"),
    "nu12": ("tension_0", poisson_ratio, "1", "ASTM D3039 Poisson's ratio, 1000-3000 ue"),
    "xt": ("tension_0", strength, "Pa", "ASTM D3039 P_max / A"),
    "E2": ("tension_90", tension_modulus, "Pa", "ASTM D3039 chord modulus, 1000-3000 ue"),
    "yt": ("tension_90", strength, "Pa", "ASTM D3039 P_max / A"),
    "xc": ("compression_0", strength, "Pa", "P_max / A (ASTM D6641)"),
    "yc": ("compression_90", strength, "Pa", "P_max / A (ASTM D6641)"),
    "G12": ("shear_pm45", shear_modulus, "Pa",
            "ASTM D3518 chord shear modulus, 2000-6000 ue, tau12 = P/(2A), "
            "gamma12 = eps_x - eps_y"),
    "s12": ("shear_pm45", shear_strength, "Pa", "ASTM D3518 max tau12 up to 5 % shear strain"),
}


@dataclass
class CouponResult:
    """The reduced properties with their scatter and the material card built from the means."""

    coupons: CouponSet
    statistics: dict[str, Statistic]
    material: OrthotropicMaterial
    assumed: dict[str, str] = field(default_factory=dict)   # property -> how it was chosen

    def summary(self) -> dict:
        scale = {"Pa": 1e6, "1": 1.0}
        return {"material": self.material.name, "file": self.coupons.file,
                "measured": {(k + "_mpa" if s.units == "Pa" else k): s.as_dict(scale[s.units])
                             for k, s in self.statistics.items()},
                "assumed": self.assumed}


def reduce_coupons(coupons: CouponSet) -> CouponResult:
    """The properties of every test present, their statistics and the material card."""
    stats = {}
    for prop, (test, fn, units, method) in PROPERTIES.items():
        specs = coupons.of(test)
        if specs:
            stats[prop] = Statistic(prop, units, method, tuple(s.name for s in specs),
                                    tuple(fn(s) for s in specs))
    missing = [p for p in ("E1", "E2", "nu12", "G12") if p not in stats]
    if missing:
        raise InputError(f"the card needs {', '.join(missing)}: add tension_0, tension_90 and "
                         "shear_pm45 specimens", file=coupons.file, field="specimens")
    mean = {k: s.mean for k, s in stats.items()}
    a = coupons.assumed
    assumed = {}

    def pick(key, yaml_key, scale, default, why):
        if yaml_key in a:
            assumed[key] = f"given in coupons.yaml ({yaml_key})"
            return a[yaml_key] * scale
        assumed[key] = why
        return default

    if "nu23" not in a and "G23_gpa" not in a:
        raise InputError("coupons cannot measure the through-thickness constants: give "
                         "assumed.nu23 (or assumed.G23_gpa)", file=coupons.file, field="assumed")
    E3 = pick("E3", "E3_gpa", 1e9, mean["E2"], "E3 = E2 (transversely isotropic)")
    nu13 = pick("nu13", "nu13", 1.0, mean["nu12"], "nu13 = nu12 (transversely isotropic)")
    G13 = pick("G13", "G13_gpa", 1e9, mean["G12"], "G13 = G12 (transversely isotropic)")
    if "G23_gpa" in a:
        G23 = a["G23_gpa"] * 1e9
        nu23 = a["nu23"] if "nu23" in a else E3 / (2 * G23) - 1.0
        assumed["G23"] = "given in coupons.yaml (G23_gpa)"
        assumed["nu23"] = ("given in coupons.yaml (nu23)" if "nu23" in a else
                           "nu23 = E2 / (2 G23) - 1")
    else:
        nu23 = a["nu23"]
        G23 = mean["E2"] / (2 * (1 + nu23))
        assumed["nu23"] = "given in coupons.yaml (nu23)"
        assumed["G23"] = "G23 = E2 / (2 (1 + nu23)) (transversely isotropic)"
    rho = a.get("rho_kg_m3")
    strengths = {k: mean.get(k) for k in ("xt", "xc", "yt", "yc", "s12")}
    methods = "; ".join(f"{k}: {stats[k].method} (n = {stats[k].n})" for k in stats)
    mat = OrthotropicMaterial(
        coupons.material, E1=mean["E1"], E2=mean["E2"], E3=E3, nu12=mean["nu12"], nu13=nu13,
        nu23=nu23, G12=mean["G12"], G13=G13, G23=G23, rho=rho,
        source=f"coupon tests {coupons.file}" + (f" ({coupons.source})" if coupons.source
                                                  else "") + f": {methods}",
        allowables_source=("mean of the coupon tests (not a design allowable: no B-basis "
                           "reduction)") if any(v is not None for v in strengths.values())
        else "", **strengths)
    mat.check(coupons.file)
    return CouponResult(coupons, stats, mat, assumed)


# --- coupons simulated from a card (noise-free, linear to failure) -------------------------

LAYUPS = {"tension_0": "[0]_8", "tension_90": "[90]_8", "compression_0": "[0]_8",
          "compression_90": "[90]_8", "shear_pm45": "[45/-45]_2S"}
STRENGTH_OF = {"tension_0": "xt", "tension_90": "yt", "compression_0": "xc",
               "compression_90": "yc", "shear_pm45": "s12"}


def simulated_specimen(material: OrthotropicMaterial, test: str, width: float = 0.025,
                       ply_thickness: float = 0.000125, n_samples: int = 200,
                       name: str | None = None) -> CouponSpecimen:
    """The coupon of ``test`` on the laminate of :data:`LAYUPS` by CLT (``fe/laminate.py``):
    strains eps = a N (a the inverse of ABD, N = P / width) up to the load where the stress
    reaches the card's strength (for +-45: tau12 = P / (2 A) reaches s12; a card without that
    strength is loaded to 1 % strain)."""
    lam = build_laminate(parse_layup(LAYUPS[test], "card", ply_thickness,
                                     materials={"card": material}),
                         materials={"card": material})
    h = lam.thickness
    a = np.linalg.inv(lam.ABD)
    sign = -1.0 if test.startswith("compression") else 1.0
    strength = getattr(material, STRENGTH_OF[test])
    per_load = a[0, 0] / width           # axial strain per newton
    if strength is None:
        p_max = 0.01 / per_load
    elif test == "shear_pm45":
        p_max = 2 * width * h * strength
    else:
        p_max = strength * width * h
    load = sign * np.linspace(0.0, p_max, n_samples)
    N = load / width
    return CouponSpecimen(name or test, test, width, h, load, a[0, 0] * N, a[1, 0] * N)


def simulated_coupons(material: OrthotropicMaterial, tests=None, per_test: int = 3,
                      assumed: dict | None = None) -> CouponSet:
    """``per_test`` identical simulated specimens of each test the card can feed."""
    tests = tests or [t for t in LAYUPS if getattr(material, STRENGTH_OF[t]) is not None
                      or not t.startswith("compression")]
    specs = tuple(simulated_specimen(material, t, name=f"{t}-{k + 1}")
                  for t in tests for k in range(per_test))
    if assumed is None:
        assumed = {"nu23": material.nu23, "E3_gpa": material.E3 / 1e9,
                   "nu13": material.nu13, "G13_gpa": material.G13 / 1e9,
                   "G23_gpa": material.G23 / 1e9}
        if material.rho is not None:
            assumed["rho_kg_m3"] = material.rho
    return CouponSet(material.name, specs, assumed, "simulated from the card")
