"""The names of the parameters a calibration can fit (analyses/testdata/calibration.py, whose module
docstring says what each one changes), with their units: what ``chassisfe correlate --fit``
needs to declare and check its option, importable without the solvers."""

from __future__ import annotations

from ...errors import InputError

#: name -> (axle, what) of the suspension's parameters
PARAMETERS = {
    f"{axle}_{what}": (axle, what) for axle in ("front", "rear")
    for what in ("damper_rate", "spring_rate", "tyre_stiffness", "tyre_damping")
}
PARAMETER_UNITS = {"damper_rate": "N s/m", "spring_rate": "N/m", "tyre_stiffness": "N/m",
                   "tyre_damping": "N s/m"}
TUBE = "tube_stiffness:"
#: the settle's preload beyond the occupants' per axle (N, compression +): added, not a ratio
PRELOAD = {"front_spring_preload": "front", "rear_spring_preload": "rear"}


def check_name(name: str) -> None:
    """A one-line error for a name that is no parameter (before the vehicle is read)."""
    if name in PARAMETERS or name in PRELOAD or (name.startswith(TUBE) and len(name) > len(TUBE)):
        return
    raise InputError(f"unknown parameter {name!r} (one of {', '.join(PARAMETERS)}, "
                     f"{', '.join(PRELOAD)}, {TUBE}GROUP or {TUBE}A-B)", field="parameters")


def parameter_units(name: str) -> str:
    if name in PRELOAD:
        return "N"
    return "Pa" if name.startswith(TUBE) else PARAMETER_UNITS[PARAMETERS[name][1]]
