"""A slip-based handling tyre: the Pacejka Magic Formula, pure and combined slip.

Equations: H. B. Pacejka, *Tire and Vehicle Dynamics*, 3rd ed. (Butterworth-Heinemann, 2012),
Sec. 4.3.2, Eqs. (4.E1)-(4.E78), steady state, no turn slip (all zeta = 1), nominal inflation
pressure (no p_P terms), forward rolling (sgn V_cx = +1). Fx0 (4.E9-4.E18), Fy0 (4.E19-4.E30)
with the camber stiffness K_y,gamma0 = Fz (p_Ky6 + p_Ky7 df_z) of MF 6.1, aligning moment
(4.E31-4.E49 pure, 4.E71-4.E78 combined), combined slip by the cosine weighting functions
G_x,alpha and G_y,kappa with the kappa-induced side force S_Vy,kappa (4.E50-4.E67).

The coefficients are used exactly as the book and .tir files give them, in the ISO (TYDEX W)
sign convention: y to the left, z up, tan(alpha) = V_cy / |V_cx|, so p_Dy1 and p_Ky1 are negative.
:func:`magic_formula` takes and returns SAE J670 quantities (our axes: x forward, y right,
z down) and converts at the boundary:

- slip angle alpha = arctan(V_cy / |V_cx|) with V_cy the contact-centre velocity to the right:
  positive when the wheel moves to the right of its heading (clockwise seen from above);
  alpha_ISO = -alpha. A positive alpha gives a *negative* Fy (a force to the left):
  Fy ~ -C_alpha alpha with C_alpha > 0 the cornering stiffness.
- slip ratio kappa = (Re Omega - V_cx) / |V_cx| (same in both): positive when driving, Fx > 0
  forward.
- inclination angle gamma: rotation of the wheel plane about the contact x axis, positive with
  the top of the wheel to the right (+y) in both conventions (a right wheel's positive camber,
  a left wheel's negative camber). Camber thrust is towards the side the top leans.
- Fx, Fy: the road's force on the tyre at the contact centre, along the contact axes (x the
  wheel heading in the road plane, y to its right). Mz about z down: positive clockwise seen
  from above (an aligning moment has the sign of alpha). Fz is the vertical load, >= 0.
- Fy_SAE(alpha, gamma) = -Fy_ISO(-alpha, gamma), Mz_SAE = -Mz_ISO, Fx unchanged.

Scaling factors (the book's lambda, the .tir ``L*`` names, Sec. 4.3.2) default to 1:
``LMUX``/``LMUY`` friction (peak D, not the slip stiffness), ``LKX``/``LKY`` slip stiffnesses,
``LFZO`` nominal load, ``LCX LCY LEX LEY LHX LHY LVX LVY LKYC`` shape/curvature/shifts/camber
stiffness, ``LXAL LYKA LVYKA`` combined slip, ``LTR LRES LS`` the aligning-moment terms.

Kinematic slip (:func:`slip_quantities`) follows Pacejka Sec. 2.2 / 4.3.1; the low-speed
regularisation replaces |V_cx| in the denominators by sqrt(V_cx^2 + v_low^2), like the
fictitious velocity of Rill's TMeasy slips (*Road Vehicle Dynamics*, CRC 2011, ch. 3): at
standstill the slips become slip velocities over v_low, so the tyre acts as a stiff damper.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field, replace
from functools import cached_property
from types import MappingProxyType
from typing import Mapping

import numpy as np

from ..errors import InputError

COEFFICIENTS = (
    "PCX1 PDX1 PDX2 PDX3 PEX1 PEX2 PEX3 PEX4 PKX1 PKX2 PKX3 PHX1 PHX2 PVX1 PVX2 "
    "RBX1 RBX2 RBX3 RCX1 REX1 REX2 RHX1 "
    "PCY1 PDY1 PDY2 PDY3 PEY1 PEY2 PEY3 PEY4 PEY5 PKY1 PKY2 PKY3 PKY4 PKY5 PKY6 PKY7 "
    "PHY1 PHY2 PVY1 PVY2 PVY3 PVY4 "
    "RBY1 RBY2 RBY3 RBY4 RCY1 REY1 REY2 RHY1 RHY2 RVY1 RVY2 RVY3 RVY4 RVY5 RVY6 "
    "QBZ1 QBZ2 QBZ3 QBZ5 QBZ6 QBZ9 QBZ10 QCZ1 QDZ1 QDZ2 QDZ3 QDZ4 QDZ6 QDZ7 QDZ8 QDZ9 "
    "QDZ10 QDZ11 QEZ1 QEZ2 QEZ3 QEZ4 QEZ5 QHZ1 QHZ2 QHZ3 QHZ4 SSZ1 SSZ2 SSZ3 SSZ4").split()
SCALING = ("LFZO LCX LMUX LEX LKX LHX LVX LCY LMUY LEY LKY LKYC LHY LVY "
           "LXAL LYKA LVYKA LTR LRES LS").split()
DEFAULTS = {"PKY4": 2.0}
#: coefficients that make a tyre pull at zero slip and camber (``MagicFormulaTyre.symmetric``)
SIDE_OFFSETS = ("PHX1", "PHX2", "PVX1", "PVX2", "RHX1", "PHY1", "PHY2", "PVY1", "PVY2",
                "RHY1", "RHY2", "RVY1", "RVY2", "RBY3", "PEY3", "QEZ4", "QHZ1", "QHZ2", "QDZ6",
                "QDZ7", "SSZ1",
                "SSZ2")  # p_Ky4 = 2 is the MF 5.2 / 2nd-edition form of K_y,alpha
_EPS = 1e-9


@dataclass(frozen=True)
class MagicFormulaTyre:
    """A Magic Formula coefficient set (ISO sign, .tir names) with its scaling factors.

    ``fz0`` nominal load FNOMIN (N), ``r0`` unloaded radius (m). Absent coefficients are 0
    (the MF convention for unused terms), except PKY4 = 2; absent scaling factors are 1.
    """

    name: str
    fz0: float
    r0: float
    coefficients: Mapping[str, float]
    scaling: Mapping[str, float] = field(default_factory=dict)
    source: str = ""

    def __post_init__(self):
        for label, known, values in (("coefficient", COEFFICIENTS, self.coefficients),
                                     ("scaling factor", SCALING, self.scaling)):
            for key, value in values.items():
                if key not in known:
                    raise InputError(f"unknown Magic Formula {label} {key!r}", field=key)
                if not np.isfinite(value):
                    raise InputError(f"{label} must be a finite number, got {value!r}",
                                     field=key)
        for key, value in (("FNOMIN", self.fz0), ("UNLOADED_RADIUS", self.r0)):
            if not value > 0:
                raise InputError(f"must be positive, got {value!r}", field=key)
        for key in ("LFZO", "LMUX", "LMUY", "LKX", "LKY"):
            if not self.scaling.get(key, 1.0) > 0:
                raise InputError(f"scaling factor must be positive, got {self.scaling[key]!r}",
                                 field=key)
        object.__setattr__(self, "coefficients", MappingProxyType(dict(self.coefficients)))
        object.__setattr__(self, "scaling", MappingProxyType(dict(self.scaling)))

    @cached_property
    def _values(self) -> dict[str, float]:
        """Every coefficient and scaling factor with its value or default (the formula looks
        ~90 of them up per evaluation)."""
        return {**{k: float(self.coefficients.get(k, DEFAULTS.get(k, 0.0)))
                   for k in COEFFICIENTS},
                **{k: float(self.scaling.get(k, 1.0)) for k in SCALING}}

    def c(self, key: str) -> float:
        return self._values[key]

    def lam(self, key: str) -> float:
        return self._values[key]

    def forces(self, fz, kappa, alpha, gamma=0.0) -> "TyreForces":
        """:func:`magic_formula` of this set (the ``TyreLaw`` contract, model/tyre_law.py)."""
        return magic_formula(self, fz, kappa, alpha, gamma)

    def wheel_forces(self, fz: float, kappa: float, alpha: float,
                     gamma: float = 0.0) -> tuple[float, float, float]:
        """:func:`magic_formula_wheel` of this set (one wheel's floats)."""
        return magic_formula_wheel(self, fz, kappa, alpha, gamma)

    def scaled(self, **factors: float) -> "MagicFormulaTyre":
        """The same tyre with scaling factors changed, e.g. ``scaled(LMUY=1.4, LKY=1.8)``."""
        return replace(self, scaling={**self.scaling, **factors})

    def symmetric(self) -> "MagicFormulaTyre":
        """The same tyre without the terms that make it pull to one side at zero slip and
        camber, or differently to the left and the right (conicity and ply steer): the shifts
        of F_x, F_y and M_z, the residual-torque and kappa-induced side-force offsets, the
        combined-slip alpha offset and the sign-dependent curvatures p_Ey3, q_Ez4. With one
        set on all four wheels a car otherwise drifts (the book tyre at F_z0' = 600 N: F_y = 6.3 N
        at zero slip) and a left turn is no mirror of a right one."""
        zero = dict.fromkeys(SIDE_OFFSETS, 0.0)
        return replace(self, coefficients={**self.coefficients, **zero},
                       name=f"{self.name}, symmetric")

    @classmethod
    def from_mapping(cls, data: Mapping, name: str = "tyre",
                     source: str = "") -> "MagicFormulaTyre":
        """From .tir-style keys (case-insensitive): FNOMIN, UNLOADED_RADIUS, coefficients, L*."""
        data = {str(k).upper(): v for k, v in data.items()}
        for key in ("FNOMIN", "UNLOADED_RADIUS"):
            if key not in data:
                raise InputError("missing", field=key)
        values = {}
        for key, value in data.items():
            if key in ("FNOMIN", "UNLOADED_RADIUS"):
                continue
            try:
                values[key] = float(value)
            except (TypeError, ValueError):
                raise InputError(f"expected a number, got {value!r}", field=key) from None
        return cls(name, float(data["FNOMIN"]), float(data["UNLOADED_RADIUS"]),
                   {k: v for k, v in values.items() if k not in SCALING},
                   {k: v for k, v in values.items() if k in SCALING}, source)


#: Pacejka's reference passenger-car tyre, 205/60R15 91V at 2.2 bar, Fz0 = 4000 N,
#: R0 = 0.313 m: *Tire and Vehicle Dynamics*, Appendix 3, Table A3.1 (MF-Tyre parameters,
#: ISO sign). No FSAE tyre set is public (the FSAE TTC data are for members only); scale this
#: one (LFZO, LMUX/LMUY, LKX/LKY) or load a team's own fit with ``from_mapping``.
PACEJKA_205_60R15 = MagicFormulaTyre(
    "205/60R15 91V (Pacejka Table A3.1)", 4000.0, 0.313, {
        "PCX1": 1.685, "PDX1": 1.210, "PDX2": -0.037, "PEX1": 0.344, "PEX2": 0.095,
        "PEX3": -0.020, "PEX4": 0.0, "PKX1": 21.51, "PKX2": -0.163, "PKX3": 0.245,
        "PHX1": -0.002, "PHX2": 0.002, "PVX1": 0.0, "PVX2": 0.0,
        "RBX1": 12.35, "RBX2": -10.77, "RCX1": 1.092, "RHX1": 0.007,
        "PCY1": 1.193, "PDY1": -0.990, "PDY2": 0.145, "PDY3": -11.23, "PEY1": -1.003,
        "PEY2": -0.537, "PEY3": -0.083, "PEY4": -4.787, "PKY1": -14.95, "PKY2": 2.130,
        "PKY3": -0.028, "PKY4": 2.0, "PKY6": -0.92, "PKY7": -0.24, "PHY1": 0.003,
        "PHY2": -0.001, "PVY1": 0.045, "PVY2": -0.024, "PVY3": -0.532, "PVY4": 0.039,
        "RBY1": 6.461, "RBY2": 4.196, "RBY3": -0.015, "RCY1": 1.081, "RHY1": 0.009,
        "RVY1": 0.053, "RVY2": -0.073, "RVY3": 0.517, "RVY4": 35.44, "RVY5": 1.9,
        "RVY6": -10.71,
        "QBZ1": 8.964, "QBZ2": -1.106, "QBZ3": -0.842, "QBZ5": -0.227, "QBZ9": 18.47,
        "QCZ1": 1.180, "QDZ1": 0.100, "QDZ2": -0.001, "QDZ3": 0.007, "QDZ4": 13.05,
        "QDZ6": -0.008, "QDZ8": -0.296, "QDZ9": -0.009, "QEZ1": -1.609, "QEZ2": -0.359,
        "QEZ4": 0.174, "QEZ5": -0.896, "QHZ1": 0.007, "QHZ2": -0.002, "QHZ3": 0.147,
        "QHZ4": 0.004, "SSZ1": 0.043, "SSZ2": 0.001, "SSZ3": 0.731, "SSZ4": -0.238},
    source="H. B. Pacejka, Tire and Vehicle Dynamics, Appendix 3, Table A3.1")


@dataclass(frozen=True)
class TyreForces:
    """Forces and moment in SAE contact axes (N, N m), per wheel; see the module docstring.

    ``fx0``/``fy0`` are the pure-slip forces; ``mu_x``/``mu_y`` the peak friction
    coefficients (>= 0), ``longitudinal_stiffness`` dFx0/dkappa and ``cornering_stiffness``
    -dFy0/dalpha at zero slip (N/unit slip, N/rad, both >= 0 for a normal tyre).
    """

    fx: np.ndarray
    fy: np.ndarray
    mz: np.ndarray
    fx0: np.ndarray
    fy0: np.ndarray
    mu_x: np.ndarray
    mu_y: np.ndarray
    longitudinal_stiffness: np.ndarray
    cornering_stiffness: np.ndarray


class ScalarMath:
    """The numpy functions the formula uses, on Python floats (``math``): one wheel's
    evaluation without numpy's per-call overhead, which dominates arrays of four
    (:func:`magic_formula_wheel`)."""

    pi = math.pi
    sin, cos, tan, arctan = staticmethod(math.sin), staticmethod(math.cos), \
        staticmethod(math.tan), staticmethod(math.atan)
    exp, sqrt, abs = staticmethod(math.exp), staticmethod(math.sqrt), staticmethod(abs)

    @staticmethod
    def sign(x: float) -> float:
        return 1.0 if x > 0 else (-1.0 if x < 0 else 0.0 * x)

    @staticmethod
    def minimum(a: float, b: float) -> float:
        return a if a < b or a != a else b

    @staticmethod
    def where(cond: bool, a: float, b: float) -> float:
        return a if cond else b


def magic_formula_wheel(tyre: "MagicFormulaTyre", fz: float, kappa: float, alpha: float,
                        gamma: float = 0.0) -> tuple[float, float, float]:
    """:func:`magic_formula`'s F_x, F_y, M_z (SAE) for one wheel's floats, the same equations
    on :class:`ScalarMath` (tests/test_tyre.py checks both agree to round-off)."""
    iso = _iso_terms(tyre, max(float(fz), 0.0), float(kappa), -float(alpha), float(gamma),
                     ScalarMath)
    return iso["fx"], -iso["fy"], -iso["mz"]


def magic_curve(x, B, C, D, E, xp=np):
    """The Magic Formula y = D sin(C arctan(Bx - E(Bx - arctan Bx))) (Pacejka Eq. 4.49):
    peak D, slope BCD at the origin, odd in x, tending to D sin(C pi/2) for E < 1."""
    bx = B * x
    return D * xp.sin(C * xp.arctan(bx - E * (bx - xp.arctan(bx))))


def _cos_weight(B, C, E, x, xp=np):
    bx = B * x
    return xp.cos(C * xp.arctan(bx - E * (bx - xp.arctan(bx))))


def _nonzero(v, xp=np):
    return v + _EPS * xp.where(v < 0, -1.0, 1.0)


def _iso(t: MagicFormulaTyre, fz, kappa, alpha, gamma) -> dict:
    """Magic Formula in the ISO convention of the coefficients (Pacejka Sec. 4.3.2)."""
    fz = np.maximum(np.asarray(fz, dtype=float), 0.0)
    fz, kappa, alpha, g = np.broadcast_arrays(fz, np.asarray(kappa, float),
                                              np.asarray(alpha, float), np.asarray(gamma, float))
    return _iso_terms(t, fz, kappa, alpha, g, np)


def _iso_terms(t: MagicFormulaTyre, fz, kappa, alpha, g, xp) -> dict:
    """The equations of :func:`_iso` on arrays (``xp`` numpy) or on one wheel's floats (``xp``
    :class:`ScalarMath`, fz >= 0 given): one text of the formula for both."""
    c = L = t._values.__getitem__      # the dict's own lookup: no Python frame per coefficient
    fz0 = t.fz0 * L("LFZO")
    dfz = (fz - fz0) / fz0
    a = xp.tan(alpha)                                       # alpha* (4.E3), V_cx > 0
    # pure longitudinal slip (4.E9-4.E18)
    shx = (c("PHX1") + c("PHX2") * dfz) * L("LHX")
    kx = kappa + shx
    cx = c("PCX1") * L("LCX")
    mux = (c("PDX1") + c("PDX2") * dfz) * (1 - c("PDX3") * g**2) * L("LMUX")
    dx = mux * fz
    ex = xp.minimum((c("PEX1") + c("PEX2") * dfz + c("PEX3") * dfz**2)
                    * (1 - c("PEX4") * xp.sign(kx)) * L("LEX"), 1.0)
    kxk = fz * (c("PKX1") + c("PKX2") * dfz) * xp.exp(c("PKX3") * dfz) * L("LKX")
    bx = kxk / _nonzero(cx * dx, xp)
    svx = fz * (c("PVX1") + c("PVX2") * dfz) * L("LVX") * L("LMUX")
    fx0 = magic_curve(kx, bx, cx, dx, ex, xp) + svx
    # pure side slip (4.E19-4.E30, camber through K_y,gamma0 as in MF 6.1)
    kya = (c("PKY1") * fz0 * (1 - c("PKY3") * xp.abs(g))
           * xp.sin(c("PKY4") * xp.arctan(fz / ((c("PKY2") + c("PKY5") * g**2) * fz0)))
           * L("LKY"))
    kyg0 = fz * (c("PKY6") + c("PKY7") * dfz) * L("LKYC")
    svyg = fz * (c("PVY3") + c("PVY4") * dfz) * g * L("LKYC") * L("LMUY")
    shy = (c("PHY1") + c("PHY2") * dfz) * L("LHY") + (kyg0 * g - svyg) / _nonzero(kya, xp)
    ay = a + shy
    cy = c("PCY1") * L("LCY")
    muy = (c("PDY1") + c("PDY2") * dfz) * (1 - c("PDY3") * g**2) * L("LMUY")
    dy = muy * fz
    ey = xp.minimum((c("PEY1") + c("PEY2") * dfz)
                    * (1 + c("PEY5") * g**2 - (c("PEY3") + c("PEY4") * g) * xp.sign(ay))
                    * L("LEY"), 1.0)
    by = kya / _nonzero(cy * dy, xp)
    svy = fz * (c("PVY1") + c("PVY2") * dfz) * L("LVY") * L("LMUY") + svyg
    fy0 = magic_curve(ay, by, cy, dy, ey, xp) + svy
    # combined slip (4.E50-4.E67)
    bxa = (c("RBX1") + c("RBX3") * g**2) * xp.cos(xp.arctan(c("RBX2") * kappa)) * L("LXAL")
    cxa, exa, shxa = c("RCX1"), xp.minimum(c("REX1") + c("REX2") * dfz, 1.0), c("RHX1")
    gxa = _cos_weight(bxa, cxa, exa, a + shxa, xp) / _cos_weight(bxa, cxa, exa, shxa, xp)
    fx = gxa * fx0
    byk = ((c("RBY1") + c("RBY4") * g**2) * xp.cos(xp.arctan(c("RBY2") * (a - c("RBY3"))))
           * L("LYKA"))
    cyk, eyk = c("RCY1"), xp.minimum(c("REY1") + c("REY2") * dfz, 1.0)
    shyk = c("RHY1") + c("RHY2") * dfz
    gyk = _cos_weight(byk, cyk, eyk, kappa + shyk, xp) / _cos_weight(byk, cyk, eyk, shyk, xp)
    dvyk = (muy * fz * (c("RVY1") + c("RVY2") * dfz + c("RVY3") * g)
            * xp.cos(xp.arctan(c("RVY4") * a)))
    svyk = dvyk * xp.sin(c("RVY5") * xp.arctan(c("RVY6") * kappa)) * L("LVYKA")
    fy = gyk * fy0 + svyk
    mz = _aligning_moment(t, fz, fz0, dfz, kappa, alpha, a, g, kxk, kya, shy, svy, by, cy,
                          fx, fy - svyk, fy, xp)
    return dict(fx=fx, fy=fy, mz=mz, fx0=fx0, fy0=fy0, mux=mux, muy=muy, kx=kxk, ky=kya)


def _aligning_moment(t, fz, fz0, dfz, kappa, alpha, a, g, kxk, kya, shy, svy, by, cy,
                     fx, fy_prime, fy, xp=np):
    """Mz = -t F'y + Mzr + s Fx (4.E31-4.E49, 4.E71-4.E78): pneumatic trail t, residual
    torque Mzr, both at the slips equivalent to combined slip; F'y = Fy - S_Vy,kappa."""
    c = L = t._values.__getitem__
    cos_a = xp.cos(alpha)                                   # cos'(alpha) in steady state
    kya_p = _nonzero(kya, xp)
    sht = c("QHZ1") + c("QHZ2") * dfz + (c("QHZ3") + c("QHZ4") * dfz) * g
    at = a + sht
    ar = a + shy + svy / kya_p
    ratio2 = (kxk / kya_p) ** 2 * kappa**2
    at_eq = xp.sqrt(at**2 + ratio2) * xp.sign(at)
    ar_eq = xp.sqrt(ar**2 + ratio2) * xp.sign(ar)
    bt = ((c("QBZ1") + c("QBZ2") * dfz + c("QBZ3") * dfz**2)
          * (1 + c("QBZ5") * xp.abs(g) + c("QBZ6") * g**2) * L("LKY") / L("LMUY"))
    ct = c("QCZ1")
    dt = (fz * (t.r0 / fz0) * (c("QDZ1") + c("QDZ2") * dfz)
          * (1 + c("QDZ3") * xp.abs(g) + c("QDZ4") * g**2) * L("LTR"))
    et = xp.minimum((c("QEZ1") + c("QEZ2") * dfz + c("QEZ3") * dfz**2)
                    * (1 + (c("QEZ4") + c("QEZ5") * g) * (2 / xp.pi) * xp.arctan(bt * ct * at)),
                    1.0)
    trail = dt * _cos_weight(bt, ct, et, at_eq, xp) * cos_a
    br = c("QBZ9") * L("LKY") / L("LMUY") + c("QBZ10") * by * cy
    dr = (fz * t.r0 * ((c("QDZ6") + c("QDZ7") * dfz) * L("LRES")
                       + (c("QDZ8") + c("QDZ9") * dfz) * g
                       + (c("QDZ10") + c("QDZ11") * dfz) * g * xp.abs(g)) * L("LMUY") * cos_a)
    mzr = dr * xp.cos(xp.arctan(br * ar_eq))
    s = t.r0 * (c("SSZ1") + c("SSZ2") * fy / fz0 + (c("SSZ3") + c("SSZ4") * dfz) * g) * L("LS")
    return -trail * fy_prime + mzr + s * fx


def magic_formula(tyre: MagicFormulaTyre, fz, kappa, alpha, gamma=0.0) -> TyreForces:
    """Tyre forces for vertical load ``fz`` (N), slip ratio ``kappa``, slip angle ``alpha``
    (rad) and inclination ``gamma`` (rad), all SAE and broadcast together (one per wheel)."""
    iso = _iso(tyre, fz, kappa, -np.asarray(alpha, dtype=float), gamma)
    return TyreForces(fx=iso["fx"], fy=-iso["fy"], mz=-iso["mz"], fx0=iso["fx0"],
                      fy0=-iso["fy0"], mu_x=np.abs(iso["mux"]), mu_y=np.abs(iso["muy"]),
                      longitudinal_stiffness=iso["kx"], cornering_stiffness=-iso["ky"])


# kinematic slip -----------------------------------------------------------------------------
@dataclass(frozen=True)
class Slip:
    """Slip quantities per wheel: ``kappa``, ``alpha`` (rad, SAE), ``gamma`` (rad) and the
    contact-centre velocity along the contact axes ``vx``, ``vy`` (m/s)."""

    kappa: np.ndarray
    alpha: np.ndarray
    gamma: np.ndarray
    vx: np.ndarray
    vy: np.ndarray


def _unit(v):
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def contact_axes(lateral_axis, road_normal=(0.0, 0.0, 1.0)):
    """Contact axes from the wheel's spin axis ``lateral_axis`` (pointing to the wheel's right,
    its SAE y) and the road normal pointing into the road (SAE z, down): x = a x n (heading
    in the road plane), y = n x x, inclination gamma = arcsin(a . n). Arrays (..., 3)."""
    a = _unit(np.asarray(lateral_axis, dtype=float))
    n = _unit(np.broadcast_to(np.asarray(road_normal, dtype=float), a.shape))
    x = _unit(np.cross(a, n))
    y = np.cross(n, x)
    return x, y, np.arcsin(np.clip(np.einsum("...i,...i", a, n), -1.0, 1.0))


def heading_axes(yaw):
    """Contact x and y axes on a flat road (z down) for wheel headings ``yaw`` (rad, SAE:
    positive turning right, clockwise seen from above)."""
    yaw = np.asarray(yaw, dtype=float)
    c, s, z = np.cos(yaw), np.sin(yaw), np.zeros_like(yaw)
    return np.stack([c, s, z], axis=-1), np.stack([-s, c, z], axis=-1)


def rolling_speed(angular_velocity, lateral_axis):
    """Forward rolling speed Omega (rad/s) from the wheel's angular velocity vector (SAE):
    a forward-rolling wheel spins about -y, so Omega = -omega . y_wheel."""
    return -np.einsum("...i,...i", np.asarray(angular_velocity, dtype=float),
                      _unit(np.asarray(lateral_axis, dtype=float)))


def slip_quantities(velocity, omega, radius, x_axis, y_axis, gamma=0.0,
                    v_low: float = 0.5) -> Slip:
    """Slip ratio and slip angle from the wheel-centre velocity ``velocity`` (..., 3) (m/s,
    SAE ground axes; taken for the contact-centre velocity, i.e. without the camber-rate and
    yaw-rate terms), the rolling speed ``omega`` (rad/s, > 0 forward), the effective rolling
    radius ``radius`` (m) and the contact axes.

    kappa = (Re Omega - V_cx) / V, tan(alpha) = V_cy / V with V = sqrt(V_cx^2 + v_low^2)."""
    if not v_low > 0:
        raise InputError(f"must be positive, got {v_low!r}", field="v_low")
    v = np.asarray(velocity, dtype=float)
    vx = np.einsum("...i,...i", v, np.asarray(x_axis, dtype=float))
    vy = np.einsum("...i,...i", v, np.asarray(y_axis, dtype=float))
    speed = np.sqrt(vx**2 + v_low**2)
    kappa = (np.asarray(radius, dtype=float) * np.asarray(omega, dtype=float) - vx) / speed
    gamma = np.broadcast_to(np.asarray(gamma, dtype=float), np.shape(vx))
    return Slip(kappa, np.arctan2(vy, speed), gamma, vx, vy)
