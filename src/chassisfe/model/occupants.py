"""The driver and the engine as vehicle inputs (thesis 7.2.2): rigid masses on the chassis.

Each occupant is a rigid mass (kg) with its centre of mass (m, SAE axes: x forward, y right,
z down) and its inertia tensor about that centre (kg m^2, SAE axes; the off-diagonal entries
are tensor components, I_xy = -sum m x y, as in ``Frame`` point masses). It is attached to the
chassis in one of two ways:

- :class:`Coupling`: a distributing coupling to a set of chassis nodes (Abaqus
  *DISTRIBUTING COUPLING): the body follows the weighted least-squares rigid motion of the
  nodes and puts its load on them as nodal forces only, without stiffening the region
  between them. The thesis's suggestion for the driver: tied in its initial orientation,
  restrained by the seat and harness (7.2.2).
- :class:`Mount` s: soft mounts, each a six-component spring-damper between a chassis node
  and the body (translational stiffness and damping along the mount's axes, rotational
  stiffness and damping about them). The thesis's engine: "a soft body ... not a stressed
  member" (7.2.2); also a driver on seat-foam and harness springs.

Validation raises one-line :class:`~chassisfe.errors.InputError` s whose field is relative to
the occupant (``mass_kg``, ``inertia_kg_m2``, ``mounts[2].stiffness_n_per_mm``); loaders prefix
the occupant's path.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Iterable, Iterator

import numpy as np

from ..errors import InputError

Vec3 = tuple[float, float, float]


def inertia_matrix(xx: float, yy: float, zz: float, xy: float = 0.0, xz: float = 0.0,
                   yz: float = 0.0) -> np.ndarray:
    """The symmetric 3x3 tensor from its six components (I_xy etc. tensor entries)."""
    return np.array([[xx, xy, xz], [xy, yy, yz], [xz, yz, zz]], dtype=float)


def check_inertia(inertia, field: str = "inertia_kg_m2") -> np.ndarray:
    """A 3x3 inertia tensor that is symmetric, positive definite and physically realisable
    (each principal moment at most the sum of the other two); else an InputError."""
    I = np.asarray(inertia, dtype=float)
    if I.shape != (3, 3) or not np.all(np.isfinite(I)):
        raise InputError("expected a finite 3x3 matrix", field=field)
    scale = max(np.abs(I).max(), 1e-300)
    if np.abs(I - I.T).max() > 1e-9 * scale:
        raise InputError("inertia tensor is not symmetric", field=field)
    principal = np.linalg.eigvalsh(0.5 * (I + I.T))
    if principal[0] <= 1e-12 * scale:
        raise InputError(f"inertia tensor is not positive definite (principal moments "
                         f"{', '.join(f'{p:.4g}' for p in principal)} kg m^2)", field=field)
    if principal[2] > principal[0] + principal[1] + 1e-9 * scale:
        raise InputError(f"inertia tensor is not physically realisable (principal moment "
                         f"{principal[2]:.4g} exceeds the sum of the other two)", field=field)
    return 0.5 * (I + I.T)


def parallel_axis(mass: float, inertia, offset) -> np.ndarray:
    """Inertia about a point displaced by ``offset`` from the centre of mass (Steiner):
    I_o = I_c + m (|d|^2 E - d d^T)."""
    d = np.asarray(offset, dtype=float)
    return np.asarray(inertia, dtype=float) + mass * (d @ d * np.eye(3) - np.outer(d, d))


def composite(masses, centres, inertias=None) -> tuple[float, np.ndarray, np.ndarray]:
    """Total mass, centre of mass and inertia about it of rigid parts (each with its own
    inertia about its own centre, default point masses)."""
    m = np.asarray(masses, dtype=float)
    c = np.asarray(centres, dtype=float).reshape(-1, 3)
    own = np.zeros((len(m), 3, 3)) if inertias is None else np.asarray(inertias, float)
    total = float(m.sum())
    centre = (m[:, None] * c).sum(axis=0) / total
    inertia = sum((parallel_axis(mi, Ii, ci - centre) for mi, Ii, ci in zip(m, own, c)),
                  np.zeros((3, 3)))
    return total, centre, inertia


def _vec3(value, field: str, nonnegative: bool = False) -> Vec3:
    """Three numbers, or one number for all three directions."""
    v = np.broadcast_to(np.asarray(value, dtype=float), (3,)) if np.ndim(value) == 0 \
        else np.asarray(value, dtype=float)
    if v.shape != (3,) or not np.all(np.isfinite(v)):
        raise InputError(f"expected a number or three numbers, got {value!r}", field=field)
    if nonnegative and np.any(v < 0):
        raise InputError(f"must not be negative, got {value!r}", field=field)
    x, y, z = (float(c) for c in v)
    return x, y, z


@dataclass(frozen=True)
class Mount:
    """A soft mount between chassis node ``node`` and the body, at that node's position.

    ``stiffness`` (N/m) and ``damping`` (N s/m) along the mount's x, y, z axes;
    ``rotational_stiffness`` (N m/rad) and ``rotational_damping`` (N m s/rad) about them.
    ``axes`` rows are the mount's axes in SAE vehicle axes (default the vehicle's)."""

    node: str
    stiffness: Vec3
    rotational_stiffness: Vec3 = (0.0, 0.0, 0.0)
    damping: Vec3 = (0.0, 0.0, 0.0)
    rotational_damping: Vec3 = (0.0, 0.0, 0.0)
    axes: tuple[Vec3, Vec3, Vec3] = ((1.0, 0.0, 0.0), (0.0, 1.0, 0.0), (0.0, 0.0, 1.0))

    def __post_init__(self):
        for name in ("stiffness", "rotational_stiffness", "damping", "rotational_damping"):
            object.__setattr__(self, name, _vec3(getattr(self, name), name, nonnegative=True))
        if not any(self.stiffness) and not any(self.rotational_stiffness):
            raise InputError("a mount needs a positive stiffness", field="stiffness")
        R = np.asarray(self.axes, dtype=float)
        if R.shape != (3, 3) or np.abs(R @ R.T - np.eye(3)).max() > 1e-6 \
                or np.linalg.det(R) < 0:
            raise InputError("mount axes must be three orthonormal right-handed rows",
                             field="axes")
        object.__setattr__(self, "axes", tuple(tuple(float(x) for x in r) for r in R))


@dataclass(frozen=True)
class Coupling:
    """Distributing coupling to chassis nodes with optional positive weights (default equal)."""

    nodes: tuple[str, ...]
    weights: tuple[float, ...] | None = None

    def __post_init__(self):
        object.__setattr__(self, "nodes", tuple(str(n) for n in self.nodes))
        if len(self.nodes) < 3:
            raise InputError("a distributing coupling needs at least 3 nodes", field="nodes")
        if len(set(self.nodes)) != len(self.nodes):
            twice = sorted({n for n in self.nodes if self.nodes.count(n) > 1})
            raise InputError(f"node {twice[0]!r} listed twice", field="nodes")
        if self.weights is not None:
            w = tuple(float(x) for x in self.weights)
            if len(w) != len(self.nodes):
                raise InputError(f"{len(w)} weights for {len(self.nodes)} nodes", field="weights")
            if not all(np.isfinite(x) and x > 0 for x in w):
                raise InputError("weights must be positive", field="weights")
            object.__setattr__(self, "weights", w)

    def weight_array(self) -> np.ndarray:
        w = np.ones(len(self.nodes)) if self.weights is None else np.asarray(self.weights)
        return w / w.sum()


@dataclass(frozen=True)
class Occupant:
    """A rigid mass on the chassis: by a distributing ``coupling`` or on soft ``mounts``."""

    name: str
    mass: float
    centre: Vec3
    inertia: tuple[Vec3, Vec3, Vec3]
    coupling: Coupling | None = None
    mounts: tuple[Mount, ...] = ()
    source: str = ""

    def __post_init__(self):
        if not (np.isfinite(self.mass) and self.mass > 0):
            raise InputError(f"mass must be positive, got {self.mass!r}", field="mass_kg")
        object.__setattr__(self, "centre", _vec3(self.centre, "centre"))
        I = check_inertia(self.inertia)
        object.__setattr__(self, "inertia", tuple(tuple(float(x) for x in r) for r in I))
        object.__setattr__(self, "mounts", tuple(self.mounts))
        if (self.coupling is None) == (not self.mounts):
            raise InputError("give either a coupling or mounts (exactly one)",
                             field="coupling" if self.coupling is not None else "mounts")

    @property
    def inertia_matrix(self) -> np.ndarray:
        return np.array(self.inertia)

    @property
    def nodes(self) -> tuple[str, ...]:
        """The chassis nodes it is attached to."""
        return self.coupling.nodes if self.coupling else tuple(m.node for m in self.mounts)

    def check_nodes(self, known: Iterable[str]) -> None:
        """InputError naming the first attachment node that is not a chassis node."""
        known = set(known)
        if self.coupling:
            for k, node in enumerate(self.coupling.nodes):
                if node not in known:
                    raise InputError(f"unknown chassis node {node!r}", field=f"coupling.nodes[{k}]")
        for k, mount in enumerate(self.mounts):
            if mount.node not in known:
                raise InputError(f"unknown chassis node {mount.node!r}", field=f"mounts[{k}].node")


@dataclass(frozen=True)
class Occupants:
    """The occupants of a vehicle (driver, engine, ...), by name."""

    bodies: tuple[Occupant, ...] = ()

    def __post_init__(self):
        names = [b.name for b in self.bodies]
        for name in names:
            if names.count(name) > 1:
                raise InputError(f"occupant {name!r} given twice", field=name)

    def __iter__(self) -> Iterator[Occupant]:
        return iter(self.bodies)

    def __len__(self) -> int:
        return len(self.bodies)

    def __getitem__(self, name: str) -> Occupant:
        for b in self.bodies:
            if b.name == name:
                return b
        raise KeyError(name)

    @property
    def names(self) -> tuple[str, ...]:
        return tuple(b.name for b in self.bodies)

    def total_mass(self) -> float:
        return float(sum(b.mass for b in self.bodies))

    def composite(self) -> tuple[float, np.ndarray, np.ndarray]:
        """Mass, centre of mass and inertia about it of all occupants together."""
        return composite([b.mass for b in self.bodies], [b.centre for b in self.bodies],
                         [b.inertia_matrix for b in self.bodies])
