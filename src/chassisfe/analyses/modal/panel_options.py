"""The panel study's options and defaults (analyses/modal/panel_study.py): what ``chassisfe
panel-study`` needs to declare its options, importable without the FE solvers."""

from __future__ import annotations

import math
from dataclasses import dataclass

from ...errors import InputError
from ...model.layup import DEFAULT_CORE_MATERIAL, DEFAULT_PLY_MATERIAL, DEFAULT_PLY_THICKNESS

EDGES = ("simply-supported", "clamped")
#: Fig. 2.2's symmetric layups and Fig. 2.3's core thicknesses (mm)
DEFAULT_LAYUPS = ("[0/0/0]_S", "[90/90/90]_S", "[0/90/0]_S", "[90/0/90]_S", "[45/-45/0]_S",
                  "[45/-45/90]_S", "[45/-45/45]_S")
DEFAULT_CORES_MM = (3.0, 6.35, 9.5, 12.7, 19.0)


@dataclass(frozen=True)
class PlateOptions:
    """The panel (m) and its mesh, supports, modes and materials (library names)."""

    length: float = 0.6
    width: float = 0.4
    element_size: float = 0.025
    edges: str = "simply-supported"
    n_modes: int = 4
    ply: str = DEFAULT_PLY_MATERIAL
    ply_thickness: float = DEFAULT_PLY_THICKNESS
    core: str = DEFAULT_CORE_MATERIAL

    def check(self) -> None:
        for name in ("length", "width", "element_size", "ply_thickness"):
            value = getattr(self, name)
            if not (value > 0 and math.isfinite(value)):
                raise InputError(f"must be positive, got {value:g}", field=name)
        if self.edges not in EDGES:
            raise InputError(f"must be one of {', '.join(EDGES)}, got {self.edges!r}",
                             field="edges")
        if int(self.n_modes) != self.n_modes or self.n_modes < 1:
            raise InputError(f"must be a positive integer, got {self.n_modes!r}",
                             field="n_modes")

    @property
    def divisions(self) -> tuple[int, int]:
        """Elements along the length and the width."""
        return (max(2, math.ceil(self.length / self.element_size - 1e-9)),
                max(2, math.ceil(self.width / self.element_size - 1e-9)))
