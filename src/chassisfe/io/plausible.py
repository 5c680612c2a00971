"""The plausibility findings of :mod:`chassisfe.model.plausibility`, logged when a frame or a
vehicle is read (a warning: every command shows it, ``-q`` hides it; a note at INFO: ``-v``),
each naming the file and the field whose units are in doubt."""

from __future__ import annotations

import logging

import numpy as np

from ..model.frame import Frame
from ..model.plausibility import Finding, car_findings, frame_findings
from ..model.vehicle import Vehicle

log = logging.getLogger(__name__)


def _log(findings: list[tuple[str, Finding]]) -> list[str]:
    """Log each ``(prefix, finding)``; the warnings' lines (with the prefix) are returned."""
    out = []
    for prefix, f in findings:
        line = f"{prefix}{f.message}"
        if f.level == "warning":
            log.warning("%s", line)
            out.append(line)
        else:
            log.info("%s", line)
    return out


def frame_warnings(frame: Frame, units: str, file: str, field: str = "--units") -> list[str]:
    """The frame's findings as ``file: field: ...`` lines, logged; returns the warnings."""
    return _log([(f"{file}: {field}: ", f) for f in frame_findings(frame, units)])


def _wheelbase(vehicle: Vehicle) -> float | None:
    if not all(c in vehicle.corners for c in ("LF", "RF", "LR", "RR")):
        return None
    x = {c: vehicle.corners[c].wheel_centre[0] for c in ("LF", "RF", "LR", "RR")}
    return float(abs(0.5 * (x["LF"] + x["RF"] - x["LR"] - x["RR"])))


def car_mass(vehicle: Vehicle) -> float:
    """Frame tubes, point masses, the suspension's uprights and wheels, the occupants (kg)."""
    frame = vehicle.frame
    total = frame.tube_mass() + sum(m.mass for m in frame.masses)
    s = vehicle.suspension
    if s is not None:
        total += sum(s.axles[c.axle].upright_mass + s.axles[c.axle].wheel_mass
                     for c in s.corners)
    return float(total + vehicle.occupants.total_mass())


def vehicle_warnings(vehicle: Vehicle, frame_file: str) -> list[str]:
    """A vehicle folder's findings (its frame, named ``frame_file``, and the car: wheelbase,
    and the total mass when it has occupants), logged; returns the warnings."""
    file = vehicle.file
    found = [(f"{file}: units: {frame_file}: ", f)
             for f in frame_findings(vehicle.frame, vehicle.units)]
    mass = car_mass(vehicle) if vehicle.occupants.bodies else None
    found += [(f"{file}: {'corners' if 'wheelbase' in f.message else 'masses'}: ", f)
              for f in car_findings(_wheelbase(vehicle), mass)]
    return _log(found)


def size_line(vehicle: Vehicle) -> str:
    """``2.13 x 0.635 x 1 m, 28 kg of tubes`` for a summary line."""
    ext = np.ptp(vehicle.frame.xyz, axis=0)
    return (f"{ext[0]:.3g} x {ext[1]:.3g} x {ext[2]:.3g} m, "
            f"{vehicle.frame.tube_mass():.3g} kg of tubes")
