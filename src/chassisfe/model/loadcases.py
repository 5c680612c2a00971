"""Design load cases on the chassis (pure data; file format in docs/loadcases.md).

A load case is what a static analysis of the bare chassis needs to reproduce the chassis's
state at one instant: the forces and moments the suspension, the driver and the engine put on
its nodes, and the chassis's rigid-body motion, whose d'Alembert load on the chassis's own mass
is, per unit mass at position r,

    b(r) = g - a - alpha x (r - c) - omega x (omega x (r - c)),

with g gravity, a the acceleration of the chassis centre of mass c, alpha and omega its angular
acceleration and velocity (SAE axes, SI). The loads and b balance (up to what inertia relief
reports as the unbalance).
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..units import GRAVITY_SAE, STANDARD_GRAVITY


@dataclass(frozen=True)
class LoadCase:
    """``loads``: node name -> (fx, fy, fz, mx, my, mz) on the chassis (N, N m, global SAE
    axes); ``acceleration``, ``angular_acceleration``, ``angular_velocity`` of the chassis
    (m/s^2, rad/s^2, rad/s); ``source``: where it came from (``kind`` quasi-static or a
    manoeuvre, its inputs, the instant)."""

    name: str
    loads: Mapping[str, tuple[float, ...]]
    acceleration: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_acceleration: tuple[float, float, float] = (0.0, 0.0, 0.0)
    angular_velocity: tuple[float, float, float] = (0.0, 0.0, 0.0)
    gravity: tuple[float, float, float] = GRAVITY_SAE
    source: Mapping[str, object] = field(default_factory=dict)

    def body_load(self, r: np.ndarray, centre: np.ndarray) -> np.ndarray:
        """b(r) (n, 3) of the module docstring at positions ``r`` (n, 3)."""
        d = np.asarray(r, float) - np.asarray(centre, float)
        w, al = np.asarray(self.angular_velocity), np.asarray(self.angular_acceleration)
        return (np.asarray(self.gravity) - np.asarray(self.acceleration) - np.cross(al, d)
                - np.cross(w, np.cross(w, d)))


@dataclass(frozen=True)
class AccelerationState:
    """A quasi-static manoeuvre state of the whole car (SAE, SI): ``ax`` longitudinal
    (braking negative), ``ay`` lateral (a right turn positive: the car accelerates to its
    right), ``nz`` the vertical load factor (1 standing, 3 a 3 g bump): the ground pushes up
    on the car with nz m g in total."""

    name: str
    ax: float = 0.0
    ay: float = 0.0
    nz: float = 1.0

    @property
    def acceleration(self) -> tuple[float, float, float]:
        """The car's acceleration (m/s^2, z down): vertical (1 - nz) g."""
        return (self.ax, self.ay, GRAVITY_SAE[2] * (1.0 - self.nz))


G = STANDARD_GRAVITY
#: The common set of design states ("3 g bump, 2 g braking, 1.5 g cornering"), each alone, and
#: the combinations a team checks (braking while turning, and a bump while turning).
STANDARD_STATES = (
    AccelerationState("3 g bump", nz=3.0),
    AccelerationState("2 g braking", ax=-2.0 * G),
    AccelerationState("1 g acceleration", ax=1.0 * G),
    AccelerationState("1.5 g cornering right", ay=1.5 * G),
    AccelerationState("1.5 g cornering left", ay=-1.5 * G),
    AccelerationState("1 g braking + 1 g cornering right", ax=-1.0 * G, ay=1.0 * G),
    AccelerationState("2 g bump + 1 g cornering right", ay=1.0 * G, nz=2.0),
)
