"""The chassis mode basis for the vehicle: Craig-Bampton on the pickups plus moment modes.

``flexible.reduce_chassis`` gives the Craig-Bampton basis with every pickup a single-node
interface: loads *at the pickup nodes* are represented statically exactly. A connector that
also constrains rotations (the bell-crank REVOLUTE, the rack's TRANSLATOR, 3.5.1) acts on an
exudyn ``MarkerSuperElementRigid`` (the pickup node and its mesh neighbours), so its moments
reach the chassis as forces on the neighbours, which are interior nodes. The fixed-interface
modes kept represent that local bending poorly: with 20 of them the torsion interaction mode of
the example car came out 17 % stiff. As for the inertia-relief modes (modal truncation
augmentation, Dickens, Nakagawa & Wittbrodt, Comput. Struct. 62, 1997), the fixed-interface
static responses to the three unit-moment load patterns of each such marker are added:

    f_i = w_i (A^-1 e_k) x r_i,   A = sum_i w_i (|r_i|^2 I - r_i r_i^T),

the virtual work of a moment through the least-squares rotation of the marker's nodes
(r_i from their weighted centre). The enlarged space is made free-free, mean-axis and
M-orthonormal again by the reduced eigenproblem, as ``modes.craig_bampton_modes`` does.
Three columns per rotational pickup instead of three per neighbour node. A distributing
coupling (the driver, mbd/occupants.py) gets the same treatment: the static responses to the
six load patterns G^T e_k of a unit force and moment at its nodes' weighted centre
(``fe/coupling.py``), six columns instead of three per coupling node.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import scipy.linalg as sla

from ..fe.coupling import distributing_coupling
from ..fe.model import FEModel
from ..fe.blas import one_blas_thread
from .flexible import ChassisReduction, nearby_mesh_nodes, reduce_chassis
from .modes import ModeBasis


def moment_patterns(reduction: ChassisReduction, node: str, rings: int = 1) -> np.ndarray:
    """(3n, 3) nodal force patterns of unit moments about x, y, z on a rigid marker at
    ``node`` carried by its neighbours ``rings`` elements away (equal weights)."""
    cm = reduction.condensed
    nodes = nearby_mesh_nodes(reduction.adjacency, reduction.mesh_node(node), rings)
    w = np.full(len(nodes), 1.0 / len(nodes))
    r = cm.xyz[nodes] - w @ cm.xyz[nodes]
    A = np.einsum("n,nij->ij", w, (r * r).sum(1)[:, None, None] * np.eye(3)
                  - np.einsum("ni,nj->nij", r, r))
    F = np.zeros((cm.n_dof, 3))
    for k in range(3):
        a = np.linalg.solve(A, np.eye(3)[k])
        F[(3 * nodes[:, None] + np.arange(3)).ravel(), k] = (w[:, None] * np.cross(a, r)).ravel()
    return F


def force_patterns(reduction: ChassisReduction, node: str, rings: int = 1) -> np.ndarray:
    """(3n, 3) nodal force patterns of a unit force along x, y, z on a rigid marker at the
    centre of ``node``'s neighbours ``rings`` elements away (equal weights: w_i e_k)."""
    cm = reduction.condensed
    nodes = nearby_mesh_nodes(reduction.adjacency, reduction.mesh_node(node), rings)
    F = np.zeros((cm.n_dof, 3))
    rows = (3 * nodes[:, None] + np.arange(3)).ravel()
    F[rows] = np.tile(np.eye(3), (len(nodes), 1)) / len(nodes)
    return F


def coupling_patterns(reduction: ChassisReduction, nodes, weights) -> np.ndarray:
    """(3n, 6) nodal force patterns of a unit force along x, y, z and a unit moment about
    them at the weighted centre of ``nodes``, through a distributing coupling (G^T)."""
    cm = reduction.condensed
    ids = np.array([reduction.mesh_node(n) for n in nodes])
    w = np.asarray(weights, dtype=float) / np.sum(weights)
    G = distributing_coupling(cm.xyz[ids], w, w @ cm.xyz[ids])
    F = np.zeros((cm.n_dof, 6))
    F[(3 * ids[:, None] + np.arange(3)).ravel()] = G.T
    return F


@one_blas_thread                                   # dense factors: see fe.blas
def vehicle_reduction(chassis: FEModel, pickups, rotational=(), n_modes: int | None = 20,
                      rings: int = 1, couplings=(), cutoff_hz: float | None = None,
                      marker_forces: bool = False, progress=None) -> ChassisReduction:
    """Craig-Bampton basis on the ``pickups`` (each a single node) with ``n_modes``
    fixed-interface modes (``None``: every one below ``cutoff_hz``), inertia-relief modes,
    moment modes at the ``rotational`` pickups and coupling modes for each ``(nodes,
    weights)`` of ``couplings`` (see the module docstring); ``marker_forces``: also the
    force patterns of each rotational marker (a force there is spread over its nodes),
    which with every load node an interface makes the basis statically complete.
    ``progress(stage)``: told when the condensation and the mode basis start
    (``flexible.reduce_chassis``)."""
    red = reduce_chassis(chassis, [[p] for p in pickups], n_modes, cutoff_hz, progress)
    if not len(rotational) and not len(couplings):
        return red
    cm = red.condensed
    F = np.hstack([moment_patterns(red, p, rings) for p in rotational]
                  + [coupling_patterns(red, n, w) for n, w in couplings]
                  + [force_patterns(red, p, rings) for p in (rotational if marker_forces else ())])
    b = (3 * red.basis.interface_nodes[:, None] + np.arange(3)).ravel()
    inner = np.setdiff1d(np.arange(cm.n_dof), b)
    M = cm.M
    X = np.zeros_like(F)
    X[inner] = cm.fixed_solver(b)(F[inner])        # the Craig-Bampton basis's sparse factor
    psi = np.hstack([red.basis.matrix, X])
    psi = _drop_dependent(cm, psi)
    Kr = psi.T @ cm.stiffness_product(psi)
    Mr = psi.T @ (M @ psi)
    w2, v = sla.eigh(0.5 * (Kr + Kr.T), 0.5 * (Mr + Mr.T))
    shapes = psi @ v
    gen = np.einsum("ij,ij->j", shapes, M @ shapes)
    shapes = shapes / np.sqrt(gen)
    basis = ModeBasis(shapes, np.sqrt(np.abs(w2)) / (2 * np.pi), "craig-bampton",
                      red.basis.interface_nodes)
    return replace(red, basis=basis)


def _drop_dependent(cm, psi: np.ndarray) -> np.ndarray:
    """Remove rigid-body content (mean axis) and directions already spanned (M-metric),
    each column first scaled to unit M-norm."""
    R = cm.rigid_body_fields(about=cm.centre_of_mass())
    MR = cm.M @ R
    psi = psi - R @ np.linalg.solve(R.T @ MR, MR.T @ psi)
    psi = psi / np.sqrt(np.einsum("ij,ij->j", psi, cm.M @ psi))
    gram = psi.T @ (cm.M @ psi)
    w, v = np.linalg.eigh(0.5 * (gram + gram.T))
    keep = w > 1e-10 * w.max()
    return psi @ (v[:, keep] / np.sqrt(w[keep]))
