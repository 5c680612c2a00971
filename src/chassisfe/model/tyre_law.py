"""A tyre's force law at its contact patch: what every manoeuvre on the slip tyre asks of it,
and the registry the tyre file's ``model:`` picks from.

The slip tyre (``manoeuvres/tyres/models.SlipTyre``) carries one :class:`TyreLaw` on every
wheel; braking, the launch, the skidpad, braking in a turn, the slip turn and the
quasi-static aligning moments read nothing else of it:

- :meth:`~TyreLaw.forces`: F_x, F_y, M_z (SAE contact axes, the road on the tyre) at load
  F_z, slip ratio kappa, slip angle alpha and inclination gamma, broadcast together, with the
  pure-slip forces and the peak friction coefficients mu_x, mu_y at that load (a
  :class:`~chassisfe.model.tyre.TyreForces`);
- :meth:`~TyreLaw.wheel_forces`: F_x, F_y, M_z of one wheel on Python floats, the same law
  (the multibody load evaluates it a few thousand times a simulated second);
- ``name`` and ``r0`` (the unloaded radius, m).

A new law is a class with these members and a ``from_mapping(data, name, source)``
classmethod (the tyre file's keys, a one-line ``InputError`` naming the field on a bad one),
entered in :data:`TYRE_LAWS` under the name a tyre file gives as ``model:``
(docs/architecture.md, "Adding a tyre"). The Magic Formula is ``magic-formula``, the default.
"""

from __future__ import annotations

from typing import Mapping, Protocol, Self

import numpy as np

from .tyre import MagicFormulaTyre, TyreForces


class TyreLaw(Protocol):
    """The force law of the module docstring; mypy checks every law against it
    (tests/typing_contracts.py)."""

    @property
    def name(self) -> str: ...

    @property
    def r0(self) -> float: ...

    def forces(self, fz, kappa, alpha, gamma=0.0) -> TyreForces: ...

    def wheel_forces(self, fz: float, kappa: float, alpha: float,
                     gamma: float = 0.0) -> tuple[float, float, float]: ...

    @classmethod
    def from_mapping(cls, data: Mapping, name: str = "tyre", source: str = "") -> Self: ...


#: the laws by the name a tyre file's ``model:`` gives (absent: ``magic-formula``)
TYRE_LAWS: dict[str, type[TyreLaw]] = {"magic-formula": MagicFormulaTyre}
DEFAULT_LAW = "magic-formula"


def lateral_slip(tyre: TyreLaw, fz, fy, gamma=0.0, limit: float = 0.35):
    """The slip angle (rad, SAE) at which the tyre gives the side force ``fy`` (N, SAE) at
    load ``fz`` and inclination ``gamma`` in pure side slip (kappa = 0), and its aligning
    moment M_z there (N m): the inverse of the law's F_y on its rising branch
    (between its two peaks in |alpha| <= ``limit``), clipped at the peak when ``fy`` is beyond
    it; arrays broadcast together (one per wheel). Returns (alpha, mz, saturated)."""
    fz, fy, gamma = np.broadcast_arrays(*(np.asarray(a, float) for a in (fz, fy, gamma)))
    grid = np.linspace(-limit, limit, 1401)
    alpha = np.zeros(fz.shape)
    saturated = np.zeros(fz.shape, bool)
    for i in np.ndindex(fz.shape):
        curve = tyre.forces(np.full_like(grid, fz[i]), 0.0, grid, gamma[i]).fy
        lo, hi = sorted((int(np.argmin(curve)), int(np.argmax(curve))))
        branch, angles = curve[lo:hi + 1], grid[lo:hi + 1]
        if branch[0] > branch[-1]:                  # F_y falls with alpha (SAE: it does)
            branch, angles = branch[::-1], angles[::-1]
        saturated[i] = not branch[0] <= fy[i] <= branch[-1]
        alpha[i] = np.interp(fy[i], branch, angles)
    mz = np.where(fz > 0, tyre.forces(fz, 0.0, alpha, gamma).mz, 0.0)
    return alpha, mz, saturated
