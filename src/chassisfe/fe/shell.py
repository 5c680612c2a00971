"""Laminated shell elements (pyfe3d 0.11.0 Quad4) behind the ElementBlock interface.

The element is pyfe3d's ``Quad4``: bilinear first-order shear deformation (Reissner-Mindlin)
shell with the ABD and Rohwer transverse shear of the laminate, 2x2 bending and one-point
shear quadrature (Hughes, Taylor and Kanoknukulchai 1977), and the physics-based drilling
stiffness of Allman / Hughes-Brezzi / Ibrahimbegovic (pyfe3d's default ``drilling_model=0``).
Its DOF layout (6 per node, node-major, global DOF 6 n + k) is ours (fe/dofs.py), so the
triplets pyfe3d writes are already on global DOFs.

Element frame (pyfe3d, as Nastran CQUAD4): normal z_e along (x2 - x4) x (x3 - x1), i.e. the
right-hand rule over the node order 1-2-3-4; x_e along the bisector of the diagonals.
Ply 1 of the layup lies on the negative-normal side. Because x_e changes from element to
element on a distorted mesh, ply angles are measured from a *material axis* projected onto
each element; the default follows Abaqus: the projection of global x, or of global z when
the normal is within 0.1 deg of global x.

Known limits of Quad4 0.11.0, measured for this project (tests/test_shell.py):

- A free mesh has 7 zero-energy modes, not 6: the one-point transverse shear leaves the
  w-hourglass w = (x - x_c)(y - y_c) per element, which assembles into a checkerboard of w
  with zero rotations. Neither drilling model changes it (it involves no in-plane motion);
  only the "modified one-point shear" that pyfe3d switches on when h >= sqrt(element area)
  stiffens it. Any support or tie that constrains w along a line of nodes removes it (a
  panel tied to tubes, a clamped or simply supported edge). Free-plate studies must skip
  one extra near-zero mode.
- The mass has no drilling inertia, so M is singular: use shift-invert
  ``eigsh(K, k, M, sigma=-shift)``, never a dense ``eigh(K, M)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import numpy.typing as npt
from pyfe3d import INT, Quad4, Quad4Data, Quad4Probe
from pyfe3d.shellprop_utils import laminated_plate as pyfe3d_laminated_plate

from ..errors import InputError
from ..model.geometry import invalid_quads
from .dofs import DOFS_PER_NODE
from .laminate import Laminate

_QUAD = Quad4Data()
_ABAQUS_PARALLEL_DEG = 0.1


def shell_prop(lam: Laminate):
    """pyfe3d ``ShellProp`` of a laminate, built from the same plies (pyfe3d's CLT copy).

    pyfe3d refuses a ``composites.Laminate``; its own ``laminated_plate`` must reproduce
    our ABD and shear stiffness, which is checked here (relative 1e-12).
    """
    prop = pyfe3d_laminated_plate(list(lam.angles), plyts=[p.thickness_m for p in lam.layup.plies],
                                  laminaprops=list(lam.laminaprops), rhos=list(lam.densities),
                                  shear_correction=lam.shear_correction)
    for ours, theirs in ((lam.ABD, np.asarray(prop.ABD)), (lam.shear, np.asarray(prop.Ats))):
        if not np.allclose(ours, theirs, rtol=1e-12, atol=1e-12 * np.abs(ours).max()):
            raise RuntimeError("pyfe3d and composites disagree on the laminate stiffness")
    return prop


def quad_normals(coords: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Unit normals (ne, 3) as pyfe3d defines them: (x2 - x4) x (x3 - x1)."""
    x = coords[quads]
    n = np.cross(x[:, 1] - x[:, 3], x[:, 2] - x[:, 0])
    return n / np.linalg.norm(n, axis=1, keepdims=True)


def default_material_axes(normals: np.ndarray) -> np.ndarray:
    """Abaqus's default local direction 1: global x, or global z where x is near the normal."""
    axes = np.tile([1.0, 0.0, 0.0], (len(normals), 1))
    near_x = np.abs(normals[:, 0]) > np.cos(np.radians(_ABAQUS_PARALLEL_DEG))
    axes[near_x] = [0.0, 0.0, 1.0]
    return axes


def check_consistent_normals(quads: np.ndarray, name: str = "shell") -> None:
    """Raise InputError if two quads sharing an edge traverse it the same way.

    Neighbours with opposite normals put ply 1 on opposite faces; CalculiX silently
    stiffens such meshes (seen with ccx 2.20) and an unsymmetric laminate would flip B. Edges
    shared by three or more quads (T-junctions of panels) are not checked.
    """
    directed = np.stack([quads, np.roll(quads, -1, axis=1)], axis=2).reshape(-1, 2)
    undirected = np.sort(directed, axis=1)
    _, inverse, counts = np.unique(undirected, axis=0, return_inverse=True,
                                   return_counts=True)
    manifold = counts[inverse.ravel()] == 2
    edges, dcounts = np.unique(directed[manifold], axis=0, return_counts=True)
    if np.any(dcounts > 1):
        bad = edges[np.argmax(dcounts > 1)]
        raise InputError(f"quads sharing the edge between nodes {bad[0]} and {bad[1]} have "
                         "opposite normals; order all quads the same way round", field=name)


def flip_quads(quads: np.ndarray) -> np.ndarray:
    """The same quads with the opposite normal (node order 1-4-3-2)."""
    return np.asarray(quads)[:, [0, 3, 2, 1]]


MAX_WARP = 1e-4   # out-of-plane offset of a quad's corners / its diagonal


def quad_warp(coords: np.ndarray, quads: np.ndarray) -> np.ndarray:
    """Warp of each quad: half the distance between its two diagonals' closest points (the
    corners' offset from their mean plane), over the longer diagonal."""
    p = coords[quads]
    d1, d2 = p[:, 2] - p[:, 0], p[:, 3] - p[:, 1]
    n = np.cross(d1, d2)
    n /= np.linalg.norm(n, axis=1, keepdims=True)
    offset = np.abs(np.einsum("ij,ij->i", p[:, 1] - p[:, 0], n)) / 2
    return offset / np.maximum(np.linalg.norm(d1, axis=1), np.linalg.norm(d2, axis=1))


class ShellBlock:
    """Quad4 laminated shells on global nodes; an :class:`~chassisfe.fe.blocks.ElementBlock`.

    ``coords`` (nn, 3) holds every node of the model (m); ``quads`` (ne, 4) global node
    indices ordered counter-clockwise about the intended normal; ``material_axes`` (3,) or
    (ne, 3) the global direction from which ply angles are measured (projected onto each
    element), by default Abaqus's (see the module docstring).
    """

    # a panel's edge nodes, set by assembly.panels.attach_panel on the shells it adds (other
    # shells have none: read with hasattr)
    edge_nodes: np.ndarray

    def __init__(self, name: str, coords: np.ndarray, quads: np.ndarray, laminate: Laminate,
                 material_axes: npt.ArrayLike | None = None, drilling_model: int = 0):
        self.name = name
        self.coords = np.ascontiguousarray(coords, dtype=float)
        self.quads = np.asarray(quads, dtype=INT)
        if self.quads.ndim != 2 or self.quads.shape[1] != 4 or len(self.quads) == 0:
            raise InputError(f"quads must be an (ne, 4) array, got shape {self.quads.shape}",
                             field=name)
        if self.quads.min() < 0 or self.quads.max() >= len(self.coords):
            raise InputError("quad node index outside the coordinate array", field=name)
        bad = invalid_quads(self.coords, self.quads)
        if len(bad):
            raise InputError(f"{len(bad)} degenerate, crossed or non-convex quads, the first "
                             f"is quad {bad[0]} (nodes {self.quads[bad[0]].tolist()})", field=name)
        check_consistent_normals(self.quads, name)
        warp = quad_warp(self.coords, self.quads)
        if warp.max() > MAX_WARP:
            k = int(np.argmax(warp))
            raise InputError(f"quad {k} (nodes {self.quads[k].tolist()}) is warped by "
                             f"{warp[k]:.1e} of its size: pyfe3d's flat Quad4 then strains "
                             "under rigid-body rotation (false zero-energy loss); make the "
                             "panel flat or split it into flat pieces", field=name)
        self.laminate = laminate
        self.prop = shell_prop(laminate)
        self.normals = quad_normals(self.coords, self.quads)
        axes = default_material_axes(self.normals) if material_axes is None else \
            np.broadcast_to(np.asarray(material_axes, float), self.normals.shape)
        along_normal = np.linalg.norm(np.cross(axes, self.normals), axis=1) < 1e-8
        if np.any(along_normal):
            raise InputError(f"material axis parallel to the normal of quad "
                             f"{int(np.argmax(along_normal))}", field=name)
        self.material_axes = np.array(axes)
        self.drilling_model = drilling_model
        self._elements = self._make_elements()

    def __getstate__(self) -> dict:
        """Pickled without pyfe3d's elements (Cython objects that do not pickle) and the
        matrix cache; :meth:`__setstate__` makes the elements again (a study's variant comes
        back from its Dask worker this way)."""
        return {k: v for k, v in self.__dict__.items()
                if k not in ("_elements", "_probe", "_coo_cache")}

    def __setstate__(self, state: dict) -> None:
        self.__dict__.update(state)
        self._elements = self._make_elements()

    def _make_elements(self) -> list:
        """One pyfe3d Quad4 per element: pyfe3d has no batched call, so this loop is forced.

        Each element costs a few microseconds (frame, projected coordinates, material
        rotation); the matrices are computed in the same loop structure on demand.
        """
        x = self.coords.ravel()
        self._probe = Quad4Probe()
        elements = []
        for e, (nodes, axis) in enumerate(zip(self.quads, self.material_axes)):
            quad = Quad4(self._probe)
            quad.eid = e
            quad.n1, quad.n2, quad.n3, quad.n4 = (int(n) for n in nodes)
            quad.c1, quad.c2, quad.c3, quad.c4 = (DOFS_PER_NODE * int(n) for n in nodes)
            quad.init_k_KC0 = e * _QUAD.KC0_SPARSE_SIZE
            quad.init_k_M = e * _QUAD.M_SPARSE_SIZE
            quad.drilling_model = self.drilling_model
            quad.update_rotation_matrix(x, *axis)
            quad.update_probe_xe(x)
            elements.append(quad)
        self.areas = np.array([q.area for q in elements])
        return elements

    def _cached(self, key: str, compute):
        """``compute()``'s triplets, kept while this block's ``prop`` and ``coords`` are the
        same objects: a study assembles the same panels into several models (twist, free-free,
        on the suspension), and pyfe3d's per-element loop is the slow part. A copy with another
        ``prop`` (analyses/design/sizing_panels.py) computes its own. The arrays are read-only,
        so that no caller can change what the next one gets."""
        cache = self.__dict__.get("_coo_cache")
        if cache is None or cache["owner"] != id(self):    # none yet, or a copy's
            cache = self.__dict__["_coo_cache"] = {"owner": id(self)}
        hit = cache.get(key)
        if hit is not None and hit[0] is self.prop and hit[1] is self.coords:
            return hit[2]
        out = tuple(compute())
        for a in out:
            a.flags.writeable = False
        cache[key] = (self.prop, self.coords, out)
        return out

    def stiffness_coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        return self._cached("K", self._stiffness_coo)

    def _stiffness_coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = len(self._elements) * _QUAD.KC0_SPARSE_SIZE
        rows, cols, vals = np.zeros(n, INT), np.zeros(n, INT), np.zeros(n)
        x = self.coords.ravel()
        for quad in self._elements:  # per-element pyfe3d call (see _make_elements)
            quad.update_probe_xe(x)  # the probe is shared: reload this element's geometry
            quad.update_KC0(rows, cols, vals, self.prop)
        return rows, cols, vals

    def mass_coo(self, lumped: bool = False) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Consistent mass (pyfe3d mtype=0: translations and rotary inertia rho I about the
        in-plane axes, none about the normal), or a lumped diagonal of translations only."""
        mass_per_area = self._areal_mass()
        if lumped:
            node_mass = np.repeat(mass_per_area * self.areas / 4.0, 4)
            dofs = (DOFS_PER_NODE * self.quads.ravel()[:, None] + np.arange(3)).ravel()
            return dofs, dofs, np.repeat(node_mass, 3)
        return self._cached("M", self._consistent_mass_coo)

    def _consistent_mass_coo(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        n = len(self._elements) * _QUAD.M_SPARSE_SIZE
        rows, cols, vals = np.zeros(n, INT), np.zeros(n, INT), np.zeros(n)
        x = self.coords.ravel()
        for quad in self._elements:  # per-element pyfe3d call
            quad.update_probe_xe(x)
            quad.update_M(rows, cols, vals, self.prop, 0)
        return rows, cols, vals

    def mass_total(self) -> float:
        return float(self._areal_mass() * self.areas.sum())

    def _areal_mass(self) -> float:
        if self.laminate.areal_mass is None:
            raise InputError("a ply material has no density; the shell mass is undefined",
                             field=self.name)
        return self.laminate.areal_mass


@dataclass(frozen=True)
class PatchMesh:
    """Structured mesh of a four-sided patch; nodes numbered from ``first_node``.

    ``coords`` (nodes, 3); ``quads`` (nx ny, 4) with node indices offset by ``first_node``;
    ``sides[k]`` the node indices along the side from corner k to corner k+1 (mod 4), in
    that order, corners included.
    """

    coords: np.ndarray
    quads: np.ndarray
    sides: tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]
    first_node: int = 0

    @property
    def boundary(self) -> np.ndarray:
        """The boundary nodes once each, as a loop from corner 0 through corners 1, 2, 3."""
        return np.concatenate([s[:-1] for s in self.sides])


def mesh_patch(corners, nx: int, ny: int, first_node: int = 0) -> PatchMesh:
    """Bilinear (transfinite with straight sides) mesh of the patch with corners c0-c3.

    Node (i, j), i along c0 -> c1 (nx divisions) and j along c0 -> c3 (ny divisions), is
    first_node + j (nx + 1) + i at x = (1-u)(1-v) c0 + u(1-v) c1 + u v c2 + (1-u) v c3.
    Quads run counter-clockwise about (c1 - c0) x (c3 - c0), so the normals agree.
    """
    corners = np.asarray(corners, float)
    if corners.shape != (4, 3):
        raise InputError(f"a patch needs 4 corner points in 3D, got shape {corners.shape}",
                         field="patch")
    if int(nx) != nx or int(ny) != ny or nx < 1 or ny < 1:
        raise InputError(f"nx and ny must be positive integers, got {nx} x {ny}",
                         field="patch")
    nx, ny = int(nx), int(ny)
    u, v = np.meshgrid(np.linspace(0, 1, nx + 1), np.linspace(0, 1, ny + 1))
    u, v = u.ravel()[:, None], v.ravel()[:, None]
    coords = ((1 - u) * (1 - v) * corners[0] + u * (1 - v) * corners[1]
              + u * v * corners[2] + (1 - u) * v * corners[3])
    grid = first_node + np.arange((nx + 1) * (ny + 1)).reshape(ny + 1, nx + 1)
    quads = np.stack([grid[:-1, :-1], grid[:-1, 1:], grid[1:, 1:], grid[1:, :-1]],
                     axis=-1).reshape(-1, 4)
    if len(invalid_quads(coords, quads - first_node)):
        raise InputError("patch corners give degenerate or crossed quads (corners repeated, "
                         "or not in order round the patch)", field="patch")
    sides = (grid[0, :], grid[:, -1], grid[-1, ::-1], grid[::-1, 0])
    return PatchMesh(coords, quads.astype(INT), sides, first_node)


def boundary_nodes(quads: np.ndarray) -> np.ndarray:
    """Sorted nodes on edges used by one quad only (the free edges of a shell mesh)."""
    quads = np.asarray(quads)
    edges = np.sort(np.stack([quads, np.roll(quads, -1, axis=1)], axis=2).reshape(-1, 2),
                    axis=1)
    unique, counts = np.unique(edges, axis=0, return_counts=True)
    return np.unique(unique[counts == 1])


def nodes_on_segment(coords: np.ndarray, a, b, tol: float = 1e-6,
                     candidates: np.ndarray | None = None) -> np.ndarray:
    """Nodes within ``tol`` (m) of segment a-b, ordered from a to b (tie a panel to a tube)."""
    coords = np.asarray(coords, float)
    idx = np.arange(len(coords)) if candidates is None else np.asarray(candidates)
    a, b = np.asarray(a, float), np.asarray(b, float)
    axis = b - a
    length = np.linalg.norm(axis)
    if length == 0:
        raise InputError("segment has zero length", field="segment")
    rel = coords[idx] - a
    s = rel @ axis / length
    dist = np.linalg.norm(rel - np.outer(s, axis / length), axis=1)
    on = (dist <= tol) & (s >= -tol) & (s <= length + tol)
    return idx[on][np.argsort(s[on], kind="stable")]
