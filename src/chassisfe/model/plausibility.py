"""Is what was read an FSAE car? Overall size and mass per class (a frame, a car), and the
length unit the numbers suggest when they are off (docs/own-car.md, "Plausibility").

Two levels: outside an FSAE car's range a ``note`` (logged at INFO, ``-v``: the thesis's box
frame is 1.2 m long); outside the range of any vehicle frame (a factor 3 or more beyond,
``ANY_*``) a ``warning``. Neither is an error: chassisfe reads frames that are not FSAE cars
(a test rig, a scale model), and the grossest mismatch, a frame in mm read as m, is already
refused by the readers' 1 km limit on coordinates. Each finding names the numbers and, when
another length unit would make the frame's length plausible, asks about it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .frame import Frame

FRAME_LENGTH_M = (1.5, 3.0)     # an FSAE frame's length (x extent of its nodes)
FRAME_MASS_KG = (10.0, 80.0)    # its tubes
WHEELBASE_M = (1.5, 2.2)        # FSAE: at least 1525 mm (rule D.1)
CAR_MASS_KG = (120.0, 450.0)    # frame, suspension, driver and engine
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "in": 0.0254}
ANY_FRAME_M = (0.5, 6.0)        # any vehicle frame; another unit giving this is suggested
ANY_FRAME_KG = (2.0, 300.0)
ANY_WHEELBASE_M = (0.5, 6.0)
ANY_CAR_KG = (40.0, 1500.0)


@dataclass(frozen=True)
class Finding:
    level: str              # "warning" (outside any vehicle's range) or "note" (any FSAE car's)
    message: str


@dataclass(frozen=True)
class Size:
    length_m: float
    width_m: float
    height_m: float
    mass_kg: float


def frame_size(frame: Frame) -> Size:
    """The frame's x, y, z extents (m) and tube mass (kg)."""
    length, width, height = (float(v) for v in np.ptp(frame.xyz, axis=0))
    return Size(length, width, height, frame.tube_mass())


def _outside(value: float, bounds: tuple[float, float]) -> bool:
    return not bounds[0] <= value <= bounds[1]


def _fmt(value: float) -> str:
    return f"{value:.3g}" if value < 1000 else f"{value:.0f}"


def suggested_units(length_m: float, units: str,
                    bounds: tuple[float, float] = ANY_FRAME_M) -> list[str]:
    """The length units in which the coordinates read as ``units`` would give a length in
    ``bounds``."""
    if units not in LENGTH_UNITS:
        return []
    raw = length_m / LENGTH_UNITS[units]
    return [u for u, f in LENGTH_UNITS.items() if u != units and not _outside(raw * f, bounds)]


def _level(value: float, anything: tuple[float, float]) -> str:
    return "warning" if _outside(value, anything) else "note"


def frame_findings(frame: Frame, units: str) -> list[Finding]:
    """The frame's size and tube mass against an FSAE frame's (empty when both fit)."""
    s = frame_size(frame)
    long_off = _outside(s.length_m, FRAME_LENGTH_M)
    heavy_off = _outside(s.mass_kg, FRAME_MASS_KG)
    if not (long_off or heavy_off):
        return []
    gross = (_outside(s.length_m, ANY_FRAME_M) or _outside(s.mass_kg, ANY_FRAME_KG))
    level = "warning" if gross else "note"
    what = (f"the frame is {_fmt(s.length_m)} m long and its tubes weigh "
            f"{_fmt(s.mass_kg)} kg; an FSAE frame is {FRAME_LENGTH_M[0]:g}-"
            f"{FRAME_LENGTH_M[1]:g} m long with {FRAME_MASS_KG[0]:g}-{FRAME_MASS_KG[1]:g} kg "
            "of tubes")
    others = suggested_units(s.length_m, units) if long_off else []
    if others:
        raw = s.length_m / LENGTH_UNITS[units]
        alt = ", ".join(f"{_fmt(raw * LENGTH_UNITS[u])} m in {u}" for u in others)
        return [Finding(level, f"{what}: are the units {' or '.join(others)}, not {units}? "
                               f"({alt})")]
    if long_off:
        return [Finding(level, f"{what}: check the coordinates and their units ({units})")]
    return [Finding(level, f"{what}: check the sections and the material's density (its "
                           f"units: {units})")]


def car_findings(wheelbase_m: float | None, mass_kg: float | None) -> list[Finding]:
    """A whole car's wheelbase (None: no corners) and total mass of frame, suspension and
    occupants (None: no occupants, not a whole car) against an FSAE car's."""
    out = []
    if wheelbase_m is not None and _outside(wheelbase_m, WHEELBASE_M):
        out.append(Finding(_level(wheelbase_m, ANY_WHEELBASE_M),
                           f"the wheelbase (front to rear wheel centres) is "
                           f"{_fmt(wheelbase_m)} m; an FSAE car's is {WHEELBASE_M[0]:g}-"
                           f"{WHEELBASE_M[1]:g} m: check the corners' wheel centres and "
                           "their units"))
    if mass_kg is not None and _outside(mass_kg, CAR_MASS_KG):
        out.append(Finding(_level(mass_kg, ANY_CAR_KG),
                           f"the car (frame, suspension, occupants) weighs {_fmt(mass_kg)} "
                           f"kg; an FSAE car with its driver weighs {CAR_MASS_KG[0]:g}-"
                           f"{CAR_MASS_KG[1]:g} kg: check the masses and their units"))
    return out
