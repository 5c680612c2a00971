"""Natural frequencies of a floor-like sandwich panel against its layup and core (thesis 2.2,
Figs. 2.2 and 2.3).

The thesis ran a floor panel of the 2012 car (its size is not given) with symmetric layups
(Fig. 2.2: ``[45/-45/0]_S`` = [45/-45/0/0/-45/45]) and with a honeycomb core at the
mid-plane (Fig. 2.3: ``[45/-45/90]`` = [45/-45/90/core/90/-45/45]). Here the panel is a
flat rectangle ``length x width`` (0 deg fibres along the length, the car's x), meshed in
pyfe3d Quad4 laminated shells (fe/shell.py: first-order shear deformation with the Rohwer
shear correction, so a soft core shows its shear flexibility), with its edges

- ``simply-supported``: u = v = w = 0 on every edge node, rotations free (Navier's SS2 for
  the bending of a symmetric laminate, whose bending and membrane problems decouple);
- ``clamped``: all six DOFs of every edge node held.

A floor bonded to tubes lies between the two: the tubes resist the edge rotation only by
their torsion. :func:`navier_frequency` is the closed-form check of the simply supported
case for thin specially orthotropic plates (Reddy 2003, Eq. 5.6.7 without rotary inertia).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

import numpy as np

from ...errors import InputError
from ...fe.laminate import Laminate, build_laminate
from ...fe.model import FEModel
from ...fe.shell import ShellBlock, mesh_patch
from ...fe.solvers import solve_modes
from ...model.layup import parse_layup
from .panel_options import PlateOptions

_SUPPORTED_DOFS = {"simply-supported": (0, 1, 2), "clamped": tuple(range(6))}


@dataclass(frozen=True)
class LayupStudy:
    """Fig. 2.2: ``frequencies_hz`` (n_layups, n_modes) of each layup."""

    layups: tuple[str, ...]
    thickness_m: np.ndarray
    areal_mass: np.ndarray
    frequencies_hz: np.ndarray
    options: PlateOptions


@dataclass(frozen=True)
class CoreStudy:
    """Fig. 2.3: ``frequencies_hz`` (n_layups, n_cores, n_modes); ``stacks[i][j]`` is the
    layup string actually run (the core inserted at the mid-plane); core 0 = no core."""

    layups: tuple[str, ...]
    cores_mm: np.ndarray
    stacks: tuple[tuple[str, ...], ...]
    thickness_m: np.ndarray
    areal_mass: np.ndarray
    frequencies_hz: np.ndarray
    options: PlateOptions


def laminate_of(text: str, options: PlateOptions, field: str = "layup") -> Laminate:
    return build_laminate(parse_layup(text, options.ply, options.ply_thickness, options.core,
                                      field=field))


def plate_frequencies(laminate: Laminate, options: PlateOptions) -> np.ndarray:
    """The first ``n_modes`` natural frequencies (Hz) of the supported rectangular panel."""
    options.check()
    nx, ny = options.divisions
    corners = [[0, 0, 0], [options.length, 0, 0], [options.length, options.width, 0],
               [0, options.width, 0]]
    mesh = mesh_patch(corners, nx, ny)
    model = FEModel()
    model.add_nodes(mesh.coords, [f"P{k}" for k in range(len(mesh.coords))], named=False)
    model.add_block(ShellBlock("panel", model.xyz, mesh.quads, laminate,
                               material_axes=[1.0, 0.0, 0.0]))
    for node in mesh.boundary:
        model.constraints.fix(int(node), _SUPPORTED_DOFS[options.edges], why=options.edges)
    modes = solve_modes(model.stiffness(), model.mass(), int(options.n_modes),
                        model.reduction(), model.rigid_body_fields())
    return modes.frequencies_hz


def run_layups(layups, options: PlateOptions = PlateOptions()) -> LayupStudy:
    """Fig. 2.2: frequencies of the panel for each layup string."""
    layups = tuple(layups)
    if not layups:
        raise InputError("no layups given", field="layups")
    lams = [laminate_of(t, options, "layups") for t in layups]
    freqs = np.array([plate_frequencies(lam, options) for lam in lams])
    return LayupStudy(layups, np.array([lam.thickness for lam in lams]),
                      np.array([lam.areal_mass for lam in lams], dtype=float), freqs, options)


_SYMMETRIC = re.compile(r"^\s*\[(?P<body>[^\]]*)\]\s*_\s*[sS]\s*$")
_CORE_ITEM = re.compile(r"^\s*[cC]")


def with_core(layup: str, core_mm: float) -> str:
    """The symmetric layup with a core of ``core_mm`` at its mid-plane (thesis 2.2):
    ``[45/-45/90]_S`` and 6.35 give ``[45/-45/90/c6.35]_S``; an existing core is replaced;
    core 0 gives the layup without a core."""
    match = _SYMMETRIC.match(layup)
    if match is None:
        raise InputError(f"a core sweep needs a symmetric layup '[...]_S', got {layup!r}",
                         field="layups")
    if not (core_mm >= 0 and math.isfinite(core_mm)):
        raise InputError(f"core thickness must be zero or positive, got {core_mm:g} mm",
                         field="cores")
    items = [s for s in match.group("body").split("/") if not _CORE_ITEM.match(s)]
    if not items:
        raise InputError(f"layup {layup!r} has no plies besides the core", field="layups")
    if core_mm > 0:
        items.append(f"c{core_mm:g}")
    return "[" + "/".join(s.strip() for s in items) + "]_S"


def run_cores(layups, cores_mm, options: PlateOptions = PlateOptions()) -> CoreStudy:
    """Fig. 2.3: frequencies of each layup with each core thickness at its mid-plane."""
    layups, cores = tuple(layups), np.asarray(cores_mm, dtype=float).ravel()
    if not layups or not len(cores):
        raise InputError("give at least one layup and one core thickness", field="cores")
    stacks = tuple(tuple(with_core(t, c) for c in cores) for t in layups)
    lams = [[laminate_of(s, options, "layups") for s in row] for row in stacks]
    freqs = np.array([[plate_frequencies(lam, options) for lam in row] for row in lams])
    return CoreStudy(layups, cores, stacks,
                     np.array([[lam.thickness for lam in row] for row in lams]),
                     np.array([[lam.areal_mass for lam in row] for row in lams], dtype=float),
                     freqs, options)


def navier_frequency(laminate: Laminate, length: float, width: float, m: int = 1,
                     n: int = 1) -> float:
    """Closed-form (m, n) frequency (Hz) of a simply supported thin specially orthotropic
    plate (D16 = D26 = 0, B = 0; classical plate theory, no shear or rotary inertia):
    omega^2 rho_h = pi^4 [D11 (m/a)^4 + 2 (D12 + 2 D66) (m/a)^2 (n/b)^2 + D22 (n/b)^4]."""
    D = laminate.D
    p, q = m / length, n / width
    stiffness = math.pi ** 4 * (D[0, 0] * p ** 4 + 2 * (D[0, 1] + 2 * D[2, 2]) * p * p * q * q
                                + D[1, 1] * q ** 4)
    return math.sqrt(stiffness / laminate.areal_mass) / (2 * math.pi)
