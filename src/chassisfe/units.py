"""Length units of input files; everything inside is SI."""

from __future__ import annotations

from .errors import InputError

INCH = 0.0254
LENGTH = {"m": 1.0, "mm": 1e-3, "in": INCH}
#: m/s^2, the standard acceleration of gravity (the "g" of 1.5 g, CGPM 1901): the one value of g
#: in the package (the thesis's 9810 mm/s^2 differs by 0.035 %)
STANDARD_GRAVITY = 9.80665
GRAVITY_SAE = (0.0, 0.0, STANDARD_GRAVITY)     # m/s^2, gravity in SAE axes (z down)


def length_factor(units: str, file: str | None = None, field: str = "units") -> float:
    """Metres per input unit; ``in``, ``mm`` or ``m``."""
    try:
        return LENGTH[units.strip().lower()]
    except KeyError:
        raise InputError(f"unknown length unit {units!r} (use one of {', '.join(LENGTH)})",
                         file=file, field=field) from None


# --- the units a data logger or a test machine writes (pint) -------------------------------
#
# Units are read by pint (pinned in pyproject.toml), after the spellings loggers use that pint
# would read otherwise or not at all: MoTeC and AiM write "C" for degrees Celsius (pint:
# coulomb), "G"/"g" for the standard gravity (pint: gauss, gram), "#" for a count, "lambda" or
# "LA" for an air-fuel ratio (pint: a microlitre), "Nm" for newton metres (pint: a "number
# metre"), "ue" for microstrain (pint: a micro elementary charge); a unit in capitals (MM,
# KM/H, KPA) is read in lower case.

#: logger spelling (lower case, spaces removed) -> what pint reads
LOGGER_SPELLINGS = {
    "": "dimensionless", "1": "dimensionless", "-": "dimensionless", "#": "dimensionless",
    "count": "dimensionless", "counts": "dimensionless", "raw": "dimensionless",
    "ratio": "dimensionless", "lambda": "dimensionless", "λ": "dimensionless",
    "la": "dimensionless",
    "afr": "dimensionless", "bit": "dimensionless", "gear": "dimensionless",
    "c": "degC", "°c": "degC", "degc": "degC", "degc.": "degC", "ºc": "degC", "deg.c": "degC",
    "f": "degF", "°f": "degF", "degf": "degF", "k": "kelvin",
    "g": "standard_gravity", "gs": "standard_gravity", "g's": "standard_gravity",
    "ue": "microstrain", "µe": "microstrain", "µε": "microstrain", "με": "microstrain",
    "us": "microsecond", "µs": "microsecond",
    "ustrain": "microstrain", "microstrain": "microstrain", "strain": "strain",
    "mm/mm": "strain", "in/in": "strain", "m/m": "strain",
    "nm": "newton * meter", "n.m": "newton * meter", "n·m": "newton * meter",
    "n-m": "newton * meter", "ftlb": "foot * force_pound", "ft.lbf": "foot * force_pound",
    "lb.ft": "foot * force_pound", "lbft": "foot * force_pound",
    "kph": "km/h", "kmh": "km/h", "km/hr": "km/h", "sec": "second", "secs": "second",
    "deg": "degree", "degs": "degree", "°": "degree", "º": "degree",
    "deg/s": "degree/second", "°/s": "degree/second", "deg/sec": "degree/second",
    "mv/v": "millivolt/volt", "v/v": "volt/volt", "rpm": "revolutions_per_minute",
    "m/s/s": "m/s**2", "m/s2": "m/s**2", "m/s^2": "m/s**2", "m/s²": "m/s**2",
    "psig": "psi", "psia": "psi", "lbf": "force_pound", "lb": "force_pound", "kgf": "kgf",
    "kpa": "kPa", "mpa": "MPa", "gpa": "GPa", "hpa": "hPa", "mbar": "mbar", "kn": "kN",
}
#: what the SI value of each kind of quantity is written in (a dimensionality -> unit)
_SI_OF = ("m", "s", "m/s", "m/s**2", "radian/s", "N", "Pa", "N*m", "V", "A", "W", "kg",
          "kg/s", "m**3", "m**3/s", "K", "Hz", "dimensionless")


class UnitError(ValueError):
    """A unit that is not one, or not of the wanted kind (the message says which)."""


def _registry():
    global _UREG
    if _UREG is None:
        import pint
        _UREG = pint.UnitRegistry(cache_folder=None, autoconvert_offset_to_baseunit=True)
    return _UREG


_UREG = None


def parse_unit(spelling: str):
    """The pint unit of a unit as a logger or a lab export spells it (``km/h``, ``G``, ``C``,
    ``deg/s``, ``(mm)``, ``ue``, ``mV/V``, ``#``, ``lambda``...)."""
    ureg = _registry()
    s = spelling.strip()
    if len(s) >= 2 and s[0] + s[-1] in ("()", "[]"):
        s = s[1:-1].strip()
    key = s.lower().replace(" ", "")
    if key in LOGGER_SPELLINGS:
        return ureg.parse_units(LOGGER_SPELLINGS[key])
    text = s.replace("²", "**2").replace("³", "**3")
    # an export in capitals (MM, KM/H, KPA) means the lower-case unit, not pint's prefixes
    # (MM is not a megamolar); a capital's own unit stays (N, V, K, Pa, MPa)
    tries = [text.lower(), text] if len(text) > 1 and text.isupper() else [text, text.lower()]
    for t in tries:
        try:
            return ureg.parse_units(t)
        except Exception:
            continue
    raise UnitError(f"unknown unit {spelling!r}")


def is_voltage_ratio(spelling: str) -> bool:
    """A bridge output in volts per volt of excitation (mV/V): dimensionless for pint, but a
    strain gauge's reading needs the gauge factor (analyses/testdata/correlation.py)."""
    try:
        unit = parse_unit(spelling)
    except UnitError:
        return False
    return "volt" in str(unit)


def to_unit(values, spelling: str, target: str, what: str = ""):
    """``values`` in the unit ``spelling`` converted to ``target`` (a pint expression); a unit
    of another kind is a :class:`UnitError` naming both."""
    import numpy as np
    ureg = _registry()
    unit = parse_unit(spelling)
    goal = ureg.parse_units(target)
    if unit.dimensionality != goal.dimensionality:
        raise UnitError(f"unit {spelling or '(none)'!r} is not a unit of {what or target} "
                        f"({_describe(goal)})")
    q = ureg.Quantity(np.asarray(values, dtype=float), unit)
    return np.asarray(q.to(goal).magnitude, dtype=float)


def to_si(values, spelling: str):
    """(values in SI, the SI unit's name) of a unit of any kind pint knows: lengths to m,
    speeds to m/s, angles and rates to rad and rad/s, temperatures to K, forces to N,
    pressures to Pa..., others to pint's base units."""
    import numpy as np
    ureg = _registry()
    unit = parse_unit(spelling)
    q = ureg.Quantity(np.asarray(values, dtype=float), unit)
    for target in _SI_OF:
        goal = ureg.parse_units(target)
        if target == "radian/s" and "hertz" in str(unit):
            continue                                 # a frequency, not a rate
        if unit.dimensionality == goal.dimensionality:
            return np.asarray(q.to(goal).magnitude, dtype=float), _name(target)
    base = q.to_base_units()
    return np.asarray(base.magnitude, dtype=float), f"{base.units:~}"


def _name(target: str) -> str:
    return {"m/s**2": "m/s^2", "radian/s": "rad/s", "N*m": "N m", "m**3": "m^3",
            "m**3/s": "m^3/s", "dimensionless": "1"}.get(target, target)


def _describe(unit) -> str:
    dims = str(unit.dimensionality)
    return "no dimension" if dims == "dimensionless" else dims
