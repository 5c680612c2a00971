"""The panel checks of the strength run that need more than one element: the panel's buckling
as a plate, and the out-of-plane normal stress its own inertia puts on the core.

Buckling (``panel_buckling``, optional: ``strength.run(..., panel_buckling=True)``): each
panel idealised as one flat rectangular plate simply supported on its four edges (the tubes
it is tied to; their rotational restraint is neglected, which is conservative), of the mean
side lengths of its loft (along the loft: the mean length of its two polylines; across: the
mean distance between their matching nodes), side ``a`` the one nearer the panel's material
axis. Its load per case is the area-weighted mean of the elements' membrane resultants
(N_x, N_y, N_xy) in the material axes; the reserve factor is the factor on them at which the
plate buckles (fe/plate_buckling.py: biaxial compression and shear together, the sandwich's
transverse shear flexibility from the laminate's A44, A55; bending stiffness
D - B A^-1 B). A curved or folded loft is taken as flat (its curvature would stiffen it).

Flatwise compression (``inertia_normal_stress``): the load cases put loads on chassis nodes
only (suspension pickups, the occupants' couplings), none on a panel's face, so the only
out-of-plane load a panel carries is its own inertia under the case's body load b (the
d'Alembert field of model/loadcases.py, less the rigid-body acceleration inertia relief
added). The core carries at most the whole areal mass's normal inertia, sigma_z =
-m'' |b . n| (the bound used, as a compression): a local load (a seat, a harness or pedal
mount on a panel) is not in the model and not checked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...fe.plate_buckling import buckling_factor
from ...fe.shell import ShellBlock, quad_normals
from ...model.panels import PanelSpec
from ...model.vehicle import Vehicle


@dataclass(frozen=True)
class Plate:
    """The panel as a plate: sides a (along the material axis) and b (m), the mean membrane
    resultants (3, nc) in material axes (N/m), the buckling reserve factor (nc,)."""

    a: float
    b: float
    N: np.ndarray
    reserve_factor: np.ndarray


def quad_areas(block: ShellBlock) -> np.ndarray:
    """(ne,) areas of the block's quads: half the cross product of the diagonals."""
    c = block.coords[block.quads]
    return 0.5 * np.linalg.norm(np.cross(c[:, 2] - c[:, 0], c[:, 3] - c[:, 1]), axis=1)


def plate_sides(vehicle: Vehicle, spec: PanelSpec, block: ShellBlock) -> tuple[float, float]:
    """(a, b) of the module docstring for a panel of ``vehicle``'s frame."""
    frame = vehicle.frame
    p = np.array([frame.position(n) for n in spec.loft_from])
    q = np.array([frame.position(n) for n in spec.loft_to])
    along = 0.5 * (np.linalg.norm(np.diff(p, axis=0), axis=1).sum()
                   + np.linalg.norm(np.diff(q, axis=0), axis=1).sum())
    across = float(np.linalg.norm(q - p, axis=1).mean())
    u = (p[-1] - p[0]) + (q[-1] - q[0])
    v = (q - p).sum(axis=0)
    w = quad_areas(block)
    axis = (block.material_axes * w[:, None]).sum(axis=0)
    if abs(axis @ u) / np.linalg.norm(u) >= abs(axis @ v) / np.linalg.norm(v):
        return float(along), across
    return across, float(along)


def panel_buckling(vehicle: Vehicle, spec: PanelSpec, block: ShellBlock,
                   N: np.ndarray) -> Plate:
    """The module docstring's plate and its buckling reserve factor per case, from the
    elements' resultants ``N`` (ne, 3, nc) in material axes."""
    a, b = plate_sides(vehicle, spec, block)
    w = quad_areas(block)
    mean = np.einsum("e,eic->ic", w, np.asarray(N, float)) / w.sum()      # (3, nc)
    lam = block.laminate
    D = lam.D - lam.B @ np.linalg.solve(lam.A, lam.B)
    shear = (lam.shear[1, 1], lam.shear[0, 0])                          # (A55, A44)
    rf = np.array([buckling_factor(a, b, D, mean[:, j], shear=shear)
                   for j in range(mean.shape[1])])
    return Plate(a, b, mean, rf)


def inertia_normal_stress(block: ShellBlock, cases, centre: np.ndarray,
                          acceleration: np.ndarray) -> np.ndarray:
    """(ne, nc) sigma_z = -m'' |b . n| at each element centre (module docstring), Pa;
    ``acceleration`` (6, nc) the rigid-body accelerations inertia relief added (about
    ``centre``)."""
    m = block.laminate.areal_mass
    ne = len(block.quads)
    if not m:
        return np.zeros((ne, len(cases)))
    r = block.coords[block.quads].mean(axis=1)
    n = quad_normals(block.coords, block.quads)
    out = np.empty((ne, len(cases)))
    for j, case in enumerate(cases):
        acc = np.asarray(acceleration)[:, j]
        b = case.body_load(r, centre) - (acc[:3] + np.cross(acc[3:], r - centre))
        out[:, j] = -m * np.abs(np.sum(b * n, axis=1))
    return out


__all__ = ["Plate", "inertia_normal_stress", "panel_buckling", "plate_sides", "quad_areas"]
