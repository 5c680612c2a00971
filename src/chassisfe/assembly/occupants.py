"""The driver and the engine in an FE model (thesis 7.2.2): point masses with inertia, tied
to the chassis by a distributing coupling or carried on soft mounts.

- Each occupant is one node at its centre of mass with a
  :class:`~chassisfe.fe.discrete.PointMassBlock` (mass and inertia tensor about that node).
- A distributing coupling (Abaqus Analysis User's Guide, "Coupling constraints",
  *DISTRIBUTING COUPLING) makes the body node follow the weighted least-squares rigid motion
  of the coupling nodes (their translations only): with weights w_i (sum 1), centroid
  x_c = sum w_i x_i, r_i = x_i - x_c and J = sum w_i (|r_i|^2 E - r_i r_i^T),
  u_c = sum w_i u_i, theta = J^-1 sum w_i r_i x u_i, u_body = u_c + theta x (x_body - x_c).
  These are six linear constraint equations on the body node's DOFs. Rigid motions of the
  nodes pass exactly to the body (so no rigid-body mode is lost), the body's load reaches the
  nodes as forces only (the transpose of the map), and nothing stiffens the region between
  the nodes, unlike a rigid body or *KINEMATIC coupling.
- Soft mounts: an engine-side node at each mount's chassis node, rigidly part of the body
  (``Constraints.rigid_body``), joined to the chassis node by translational and rotational
  :class:`~chassisfe.fe.discrete.SpringBlock` springs and dashpots along the mount's axes.
  The engine carries no chassis load beyond what the mounts pass ("soft body", 7.2.2).

:func:`mount_modes` is the closed form the soft mounts are checked against: the six modes
of a rigid body on springs to a rigid base (Harris & Piersol, *Shock and Vibration Handbook*,
5th ed., ch. 3, "Vibration of a resiliently supported rigid body"), K q = w^2 M q with
M = diag(m E, I) and K = sum over mounts and axes of k b b^T.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from ..errors import InputError
from ..fe.coupling import distributing_coupling, skew
from ..fe.discrete import PointMassBlock, SpringBlock
from ..fe.dofs import DOFS_PER_NODE
from ..fe.model import FEModel
from ..model.occupants import Occupant, Occupants


@dataclass(frozen=True)
class OccupantNodes:
    """Where an occupant sits in the FE model: its body node, the chassis nodes it hangs on
    and, for mounts, the body-side mount nodes (one per mount)."""

    name: str
    body: int
    chassis: np.ndarray
    mount_nodes: np.ndarray


def _chassis_index(model: FEModel, body: Occupant, known) -> np.ndarray:
    try:
        body.check_nodes(known)
    except InputError as e:
        raise InputError(e.detail, field=f"occupants.{body.name}.{e.field}") from None
    return np.array([model.node(n) for n in body.nodes], dtype=np.int64)


def _new_node(model: FEModel, label: str, xyz) -> int:
    if label in model.index:
        raise InputError(f"node {label!r} already exists in the model", field="occupants")
    return model.add_node(label, xyz)


def _add_coupling(model: FEModel, ref: int, chassis: np.ndarray, body: Occupant) -> None:
    if body.coupling is None:
        raise ValueError(f"occupant {body.name!r} has no distributing coupling")
    G = distributing_coupling(model.xyz[chassis], body.coupling.weight_array(),
                              model.xyz[ref])
    seat = (DOFS_PER_NODE * chassis[:, None] + np.arange(3)).ravel()
    why = f"{body.name} distributing coupling"
    for k in range(6):
        slave = DOFS_PER_NODE * ref + k
        model.constraints.equation(np.concatenate([[slave], seat]),
                                   np.concatenate([[1.0], -G[k]]), slave=slave, why=why)


def _add_mounts(model: FEModel, ref: int, chassis: np.ndarray, body: Occupant) -> np.ndarray:
    label = body.name.upper()
    mount_nodes = np.array([_new_node(model, f"{label}-{m.node}", model.xyz[c])
                            for m, c in zip(body.mounts, chassis)], dtype=np.int64)
    model.constraints.rigid_body(ref, mount_nodes, model.xyz, why=f"{body.name} (rigid)")
    for rotational, k_name, c_name in ((False, "stiffness", "damping"),
                                       (True, "rotational_stiffness", "rotational_damping")):
        springs = [(node_c, node_b, axis, k, c)
                   for m, node_c, node_b in zip(body.mounts, chassis, mount_nodes)
                   for axis, k, c in zip(m.axes, getattr(m, k_name), getattr(m, c_name))
                   if k or c]
        if springs:
            a, b, n, k, c = (list(v) for v in zip(*springs))
            model.add_block(SpringBlock(a, b, n, k, c, rotational=rotational))
    return mount_nodes


def add_occupants(model: FEModel, occupants: Occupants) -> dict[str, OccupantNodes]:
    """Add every occupant to ``model`` (its attachment nodes must be named nodes of it)."""
    known = set(model.index)
    placed = {}
    for body in occupants:
        chassis = _chassis_index(model, body, known)
        ref = _new_node(model, body.name.upper(), body.centre)
        model.add_block(PointMassBlock([ref], [body.mass], [body.inertia_matrix]))
        if body.coupling is not None:
            _add_coupling(model, ref, chassis, body)
            mounts = np.array([], dtype=np.int64)
        else:
            mounts = _add_mounts(model, ref, chassis, body)
        placed[body.name] = OccupantNodes(body.name, ref, chassis, mounts)
    return placed


# closed forms ------------------------------------------------------------------------------
def expected_centre_of_mass(mass: float, centre, occupants: Occupants):
    """Mass and centre of mass of a structure (``mass``, ``centre``) plus the occupants:
    (m c + sum m_i c_i) / (m + sum m_i)."""
    total = mass + occupants.total_mass()
    moment = mass * np.asarray(centre, dtype=float) + sum(
        b.mass * np.asarray(b.centre) for b in occupants)
    return total, moment / total


def mount_stiffness(body: Occupant, positions, about=None) -> np.ndarray:
    """6x6 stiffness of the body on its mounts (at ``positions`` (n, 3), the mounts' chassis
    nodes) against a rigid base, in rigid-body coordinates q = [u; theta] about ``about``
    (default the body's centre of mass): K = sum B^T diag(k) B with B = R [E, -[r]x] for the
    translational and R [0, E] for the rotational springs (R the mount's axes)."""
    o = np.asarray(body.centre if about is None else about, dtype=float)
    K = np.zeros((6, 6))
    for m, x in zip(body.mounts, np.asarray(positions, dtype=float).reshape(-1, 3)):
        R = np.asarray(m.axes)
        Bt = R @ np.hstack([np.eye(3), -skew(x - o)])
        Br = R @ np.hstack([np.zeros((3, 3)), np.eye(3)])
        K += Bt.T @ np.diag(m.stiffness) @ Bt + Br.T @ np.diag(m.rotational_stiffness) @ Br
    return K


def body_mass_matrix(body: Occupant, about=None) -> np.ndarray:
    """6x6 rigid-body mass matrix about ``about`` (default the centre of mass)."""
    o = np.asarray(body.centre if about is None else about, dtype=float)
    S = skew(np.asarray(body.centre) - o)
    M = np.zeros((6, 6))
    M[:3, :3] = body.mass * np.eye(3)
    M[:3, 3:] = -body.mass * S
    M[3:, :3] = body.mass * S
    M[3:, 3:] = body.inertia_matrix - body.mass * S @ S
    return M


def rigid_mass_matrix(model: FEModel, about) -> np.ndarray:
    """6x6 rigid-body mass matrix R^T M R of a whole FE model about a point (rigid motions
    satisfy every constraint, so the full mass matrix gives it exactly)."""
    R = model.rigid_body_fields(about)
    return R.T @ (model.mass() @ R)


def mount_modes(body: Occupant, positions, base_mass: np.ndarray | None = None):
    """Frequencies (Hz, ascending) and shapes of the body on its mounts: on a fixed rigid base
    (6 modes), or, with the base's 6x6 rigid mass matrix about the body's centre of mass, on a
    free rigid base (the 6 non-zero modes of the two-body system)."""
    K = mount_stiffness(body, positions)
    M = body_mass_matrix(body)
    if base_mass is not None:
        K = np.block([[K, -K], [-K, K]])
        M = sla.block_diag(M, np.asarray(base_mass, dtype=float))
    w2, shapes = sla.eigh(K, M)
    keep = np.argsort(w2)[-6:]
    return np.sqrt(np.maximum(w2[keep], 0.0)) / (2 * np.pi), shapes[:, keep]
