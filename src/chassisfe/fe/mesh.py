"""Mesh a tube frame into beam elements: each member subdivided by count or length."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import InputError
from ..model.frame import Frame
from .beam import BeamBlock, default_reference
from .discrete import PointMassBlock
from .model import FEModel


@dataclass(frozen=True)
class MeshOptions:
    """``order`` 1: 2-node beams (B31-like), 2: 3-node beams (B32-like).

    Each member gets ``max(elements_per_member, ceil(L / max_element_length))`` elements.
    """

    order: int = 2
    elements_per_member: int = 4
    max_element_length: float | None = None

    def __post_init__(self):
        if isinstance(self.order, bool) or self.order not in (1, 2):
            raise InputError(f"beam order must be 1 (2-node) or 2 (3-node), got {self.order!r}",
                             field="order")
        n = self.elements_per_member
        if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or not 1 <= n <= 64:
            raise InputError(f"elements per member must lie in 1..64, got {n!r}",
                             field="elements_per_member")
        m = self.max_element_length
        if m is not None and not (np.isfinite(m) and m > 0):
            raise InputError(f"must be a positive length in m, got {m!r}",
                             field="max_element_length")

    def count(self, length: np.ndarray) -> np.ndarray:
        n = np.full(len(length), max(1, int(self.elements_per_member)))
        if self.max_element_length:
            n = np.maximum(n, np.ceil(length / self.max_element_length).astype(int))
        return n


def add_frame(model: FEModel, frame: Frame, options: MeshOptions = MeshOptions(),
              name: str = "frame") -> BeamBlock:
    """Add the frame's nodes (named) and its members as beams to ``model``."""
    model.add_nodes(frame.xyz, list(frame.names))
    return add_members(model, frame.members, frame.sections, frame.materials,
                       frame.default_material, options, name)


def add_members(model: FEModel, members, sections, materials, default_material: str,
                options: MeshOptions = MeshOptions(), name: str = "beams") -> BeamBlock:
    """Add members between named nodes already in ``model`` as one block of beams, each
    member subdivided per ``options`` (interior nodes are unnamed)."""
    members = tuple(members)
    ia = np.array([model.node(m.a) for m in members])
    ib = np.array([model.node(m.b) for m in members])
    xa, xb = model.xyz[ia], model.xyz[ib]
    length = np.linalg.norm(xb - xa, axis=1)
    n_el = options.count(length)
    order = options.order
    ref_member = default_reference((xb - xa) / length[:, None])
    conns, element_member, refs = [], [], []
    for m, member in enumerate(members):
        n_pts = order * n_el[m] + 1
        t = np.linspace(0.0, 1.0, n_pts)[1:-1]
        inner = xa[m] + t[:, None] * (xb[m] - xa[m])
        labels = [f"{member.a}-{member.b}:{k + 1}" for k in range(len(t))]
        ids = model.add_nodes(inner, labels, named=False) if len(t) else np.array([], int)
        chain = np.concatenate([[ia[m]], ids, [ib[m]]])
        for e in range(n_el[m]):
            conns.append(chain[order * e: order * e + order + 1])
        element_member.extend([m] * n_el[m])
        refs.append(np.repeat(ref_member[m][None], n_el[m], axis=0))
    member_of = np.array(element_member)
    props = _element_properties(members, sections, materials, default_material, member_of)
    block = BeamBlock(name, model.xyz, np.array(conns), ref=np.concatenate(refs), order=order,
                      **props)
    block.member_of = member_of
    block.members = members
    model.add_block(block)
    return block


def _element_properties(members, sections, materials, default_material,
                        member_of: np.ndarray) -> dict[str, np.ndarray]:
    """Section and material properties per element, from each element's member."""
    rows = []
    for member in members:
        sec = sections[member.section]
        mat = materials[member.material or default_material]
        rows.append((mat.E, mat.G, mat.rho, sec.area, sec.i22, sec.i33, sec.j,
                     sec.shear_factor(mat.nu), sec.i22 + sec.i33))
    table = np.array(rows)[member_of]
    keys = ("E", "G", "rho", "A", "I22", "I33", "J", "k", "Ip")
    return {k: table[:, i] for i, k in enumerate(keys)}


def frame_model(frame: Frame, options: MeshOptions = MeshOptions()) -> FEModel:
    """A new FE model holding just the frame (and its point masses)."""
    model = FEModel()
    add_frame(model, frame, options)
    if frame.masses:
        inertia = []
        for pm in frame.masses:
            ixx, iyy, izz, ixy, ixz, iyz = pm.inertia
            inertia.append([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
        model.add_block(PointMassBlock([model.node(pm.node) for pm in frame.masses],
                                       [pm.mass for pm in frame.masses], inertia))
    return model
