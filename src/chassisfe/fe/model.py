"""An FE model under construction: nodes, element blocks, constraints; assembly to sparse."""

from __future__ import annotations

import numpy as np
import scipy.sparse as sp

from .constraints import Constraints
from .dofs import DOFS_PER_NODE


class FEModel:
    """Nodes (named or interior), element blocks and linear constraints.

    Named nodes are the ones a user refers to (frame nodes ``FB1``, wheel centres ``LF``);
    interior nodes carry labels like ``FB1-FB2:3`` for messages.
    """

    _cache: np.ndarray | None            # xyz of all nodes; None (or absent): to be rebuilt

    def __init__(self):
        self._xyz: list[np.ndarray] = []
        self.labels: list[str] = []
        self.index: dict[str, int] = {}
        self.blocks: list = []
        self.constraints = Constraints(labels=lambda i: self.labels[i])

    def copy(self) -> "FEModel":
        """An independent model with the same nodes, blocks and constraints, to which more can
        be added (the blocks are shared: they are not changed once added)."""
        new = FEModel()
        new._xyz = [self.xyz.copy()]
        new.labels = list(self.labels)
        new.index = dict(self.index)
        new.blocks = list(self.blocks)
        new.constraints = self.constraints.copy(labels=lambda i: new.labels[i])
        return new

    # nodes -----------------------------------------------------------------------------
    def add_nodes(self, xyz: np.ndarray, labels: list[str], named: bool = True) -> np.ndarray:
        xyz = np.asarray(xyz, dtype=float).reshape(-1, 3)
        start = len(self.labels)
        self._xyz.append(xyz)
        self.labels.extend(labels)
        if named:
            for k, label in enumerate(labels):
                if label in self.index:
                    raise ValueError(f"node {label!r} added twice")
                self.index[label] = start + k
        self._cache = None
        return np.arange(start, start + len(xyz))

    def add_node(self, label: str, xyz, named: bool = True) -> int:
        return int(self.add_nodes(np.asarray(xyz)[None], [label], named)[0])

    @property
    def xyz(self) -> np.ndarray:
        cache = getattr(self, "_cache", None)
        if cache is None or len(cache) != len(self.labels):
            cache = self._cache = np.concatenate(self._xyz) if self._xyz else np.zeros((0, 3))
        return cache

    @property
    def n_nodes(self) -> int:
        return len(self.labels)

    @property
    def n_dof(self) -> int:
        return DOFS_PER_NODE * self.n_nodes

    def node(self, name: str) -> int:
        return self.index[name]

    def dof(self, name: str, k: int) -> int:
        return DOFS_PER_NODE * self.index[name] + k

    # elements --------------------------------------------------------------------------
    def add_block(self, block) -> None:
        self.blocks.append(block)

    def _assemble(self, getter) -> sp.csr_matrix:
        parts = [getter(b) for b in self.blocks]
        parts = [p for p in parts if p is not None and len(p[0])]
        n = self.n_dof
        if not parts:
            return sp.csr_matrix((n, n))
        rows = np.concatenate([p[0] for p in parts])
        cols = np.concatenate([p[1] for p in parts])
        vals = np.concatenate([p[2] for p in parts])
        return sp.coo_matrix((vals, (rows, cols)), shape=(n, n)).tocsr()

    def stiffness(self) -> sp.csr_matrix:
        return self._assemble(lambda b: b.stiffness_coo())

    def mass(self, lumped: bool = False) -> sp.csr_matrix:
        return self._assemble(lambda b: b.mass_coo(lumped))

    def damping(self) -> sp.csr_matrix:
        return self._assemble(lambda b: b.damping_coo() if hasattr(b, "damping_coo") else None)

    def structural_mass(self) -> float:
        return float(sum(b.mass_total() for b in self.blocks))

    def reduction(self):
        return self.constraints.build(self.n_dof)

    def centre_of_mass(self) -> np.ndarray:
        """Centre of mass from the lumped (translational) mass of every block."""
        m = self.mass(lumped=True).diagonal().reshape(-1, DOFS_PER_NODE)[:, 0]
        return (m[:, None] * self.xyz).sum(axis=0) / m.sum()

    def rigid_body_fields(self, about=None) -> np.ndarray:
        """(n_dof, 6) rigid-body displacement fields: unit translations x, y, z and unit
        rotations about axes through ``about`` (default the origin)."""
        x = self.xyz - (np.zeros(3) if about is None else np.asarray(about))
        n = self.n_nodes
        R = np.zeros((n, 6, 6))
        for k in range(3):
            R[:, k, k] = 1.0
            R[:, 3 + k, 3 + k] = 1.0
        # rotation theta about axis k: u = e_k x r
        for k in range(3):
            e = np.zeros(3)
            e[k] = 1.0
            R[:, :3, 3 + k] = np.cross(e, x)
        return R.reshape(6 * n, 6)
