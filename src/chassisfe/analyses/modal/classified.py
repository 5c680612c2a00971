"""What every modal study gives (free-free, on the suspension): the modes with their names
(``kind``, ``fe/classify.py``) and the first of each kind."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ...fe.model import FEModel
from ...fe.solvers import ModalResult


@dataclass
class ClassifiedModes:
    """``modes`` of the FE model :meth:`fe_model` of ``name`` (``variant``, structural mass
    ``mass_kg``), each named in ``kinds`` from the chassis nodes' motion ``shares``;
    ``first`` the (index, frequency) of the first mode of each kind."""

    name: str
    variant: str
    mass_kg: float
    modes: ModalResult
    kinds: list[str]
    shares: np.ndarray
    first: dict[str, tuple[int, float]]

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.modes.frequencies_hz

    def fe_model(self) -> FEModel:
        raise NotImplementedError

    def node_translations(self) -> np.ndarray:
        """(n_nodes, 3, n_modes) translations of every node."""
        m = self.fe_model()
        return self.modes.shapes.reshape(m.n_nodes, 6, -1)[:, :3]
