"""The suspension of the FE vehicle model cut into multibody bodies (thesis 3.4-3.5).

The FE model (``assembly/vehicle.py``) has the thesis's element-level suspension: arms, pull
rods, tie rods, bell cranks and the rack as beams, uprights as rigid bodies, connectors between
nodes. The multibody model takes the *same* parts (``corner_parts``, ``rack_parts``) and makes
each connected group of nodes one rigid body: nodes joined by members, by a rigid body (the
upright, 3.4.5) or by a BEAM connector are one body (an A-arm is one body, 3.4.1). Mass, centre
of mass and inertia of each body come from the FE lumped mass at its nodes (so both models
carry the same mass), plus each tube's rotary inertia about its own axis (rho I_p L), which the
lumped FE mass leaves out and without which a rod's spin would have no inertia.

Three kinds of nodes are not parts of a body:

- *chassis nodes* (the pickups), named in connectors but not in the parts: they belong to the
  chassis body (flexible or rigid);
- *connector nodes*: massless nodes without members, tied by a BEAM to another node (the
  spring's chassis end, 3.5.1): they are that node's point;
- *ground nodes* (``GROUND-LF`` ...): they get their own tiny body so that the boundary
  conditions of Tables 5.1 and 6.1-6.3 can be put on their DOFs as in the thesis.

One case needs more than rigid bodies: a member BEAM-connected to *another member* (the rear
toe rod on the upper arm's inboard node, 3.5.1, Fig. 3.22). With both rigid, the rear corner's
linkage locks (the constraint Jacobian has full rank: no wheel travel); the FE resolves it by
the toe rod's bending. So such a member stays a rigid body on an *elastic root* with the
compliance of its tube as a cantilever loaded at the tip: rotations on springs
k_theta = L^2 / (L^3 / 3EI + L / kGA) in bending and GJ / L in torsion, the translation along
the member on EA / L, the lateral translations tied (a rigid rod on these springs has exactly
the cantilever's tip compliance; the far end is a JOIN, so there is no tip moment). The axial
spring matters: with the rear uprights' yaw held by the ground (UR3, Tables 6.1-6.3) the car's
yaw mode is carried by the toe rods' stretch.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..assembly.vehicle import VehicleModel
from ..errors import InputError
from ..fe.beam import BeamBlock
from ..fe.dofs import DOFS_PER_NODE
from ..model.connectors import COMPONENTS, Connector
from ..model.frame import Member
from ..model.suspension_parts import Parts, suspension_parts

CHASSIS = "CHASSIS"
GROUND_PREFIX = "GROUND-"
# kg: a node in the thesis; the body only carries its boundary conditions
GROUND_NODE_MASS = 1e-3
GROUND_NODE_INERTIA = 1e-7   # kg m^2


@dataclass(frozen=True)
class Body:
    """A rigid body of the multibody suspension: its nodes and mass properties (SI).

    ``inertia`` is about the centre of mass ``com`` in global axes (the reference frame)."""

    name: str
    nodes: tuple[str, ...]
    mass: float
    com: np.ndarray
    inertia: np.ndarray


@dataclass(frozen=True)
class ElasticRoot:
    """A BEAM connector realised as an elastic member root (see the module docstring):
    lateral translations tied, ``axial`` (N/m) along the member and rotational ``stiffness``
    (N m/rad) about the local x, y, z of ``frame`` (the member axis first)."""

    connector: str
    member: str
    frame: np.ndarray
    stiffness: np.ndarray
    axial: float = np.inf


@dataclass
class Layout:
    """How the FE vehicle's nodes map onto multibody bodies.

    ``owner`` maps every node name to its body name (``CHASSIS`` for chassis nodes, the
    ground node's own name for a ground node); ``xyz`` the node positions (m);
    ``merged`` the BEAM connectors realised by merging nodes into one body."""

    bodies: dict[str, Body]
    owner: dict[str, str]
    xyz: dict[str, np.ndarray]
    connectors: tuple[Connector, ...]
    chassis_nodes: tuple[str, ...]
    ground_nodes: tuple[str, ...]
    merged: frozenset[str]
    elastic_roots: dict[str, ElasticRoot] = field(default_factory=dict)
    alias: dict[str, str] = field(default_factory=dict)
    off_frame: dict[str, str] = field(default_factory=dict)

    def body_of(self, node: str) -> str:
        return self.owner[node]

    def pickup(self, node: str) -> str:
        """The chassis node a connector end acts on, as the FE model names it: a merged
        connector node by the node it was merged with (the spring's chassis end by its
        chassis node); an off-frame pickup by its own node (``LF.CHASSIS.FUCAF``), where the
        records and load cases carry its force and moment."""
        return self.alias.get(node, node)

    def anchor(self, node: str) -> str:
        """The condensed chassis node a connector end's marker sits on: its :meth:`pickup`,
        or for an off-frame pickup the frame node it is anchored to (``mbd/offframe.py``)."""
        pickup = self.pickup(node)
        return self.off_frame.get(pickup, pickup)

    def connector(self, name: str) -> Connector:
        """Connector ``name`` as the FE vehicle has it (its own end nodes; the multibody
        model's copy names the nodes its markers sit on, ``vehicle.replace_nodes``)."""
        return next(c for c in self.connectors if c.name == name)

    def pickups(self) -> tuple[str, ...]:
        """The chassis nodes connectors act on (:meth:`pickup`), in connector order, each
        once."""
        return tuple(dict.fromkeys(self.pickup(n) for n in self.chassis_nodes))

    def anchors(self) -> tuple[str, ...]:
        """The condensed chassis nodes the pickups' markers sit on (:meth:`anchor`), each
        once."""
        return tuple(dict.fromkeys(self.anchor(n) for n in self.chassis_nodes))


def vehicle_parts(vm: VehicleModel) -> list[Parts]:
    """The same parts the FE model was built from: corners, rack, anti-roll bars."""
    return suspension_parts(vm.suspension)


class _Union:
    def __init__(self):
        self.parent: dict[str, str] = {}

    def find(self, a: str) -> str:
        self.parent.setdefault(a, a)
        root = a
        while self.parent[root] != root:
            root = self.parent[root]
        while self.parent[a] != root:
            self.parent[a], a = root, self.parent[a]
        return root

    def union(self, a: str, b: str) -> None:
        ra, rb = self.find(a), self.find(b)
        if ra != rb:
            self.parent[max(ra, rb)] = min(ra, rb)   # deterministic root


def suspension_layout(vm: VehicleModel, parts: list[Parts] | None = None) -> Layout:
    """Cut the FE vehicle's suspension into bodies (rules in the module docstring)."""
    parts = vehicle_parts(vm) if parts is None else parts
    model = vm.model
    nodes: dict[str, np.ndarray] = {}
    for p in parts:
        nodes.update(p.nodes)
    connectors = tuple(c for p in parts for c in p.connectors)
    chassis = tuple(dict.fromkeys(n for c in connectors for n in (c.node_a, c.node_b)
                                  if n not in nodes))
    missing = [n for n in chassis if n not in model.index]
    if missing:
        raise InputError(f"suspension connectors name node(s) {', '.join(missing)} that are "
                         "neither suspension nor chassis nodes", field="suspension")
    xyz = {n: model.xyz[model.node(n)].copy() for n in list(nodes) + list(chassis)}

    uf = _Union()
    in_member: set[str] = set()
    members: dict[str, list[Member]] = {}
    for p in parts:
        for m in p.members:
            uf.union(m.a, m.b)
            in_member.update((m.a, m.b))
            members.setdefault(m.group, []).append(m)
        for body, body_nodes in p.rigid_bodies.items():
            for n in body_nodes:
                uf.union(n, body_nodes[0])
                in_member.add(n)
    for n in chassis:
        uf.union(n, CHASSIS)
    lone = {n for n in nodes if n not in in_member}

    merged, roots, fixed = set(), {}, []
    alias: dict[str, str] = {}
    for c in connectors:
        if c.type.name != "BEAM":
            continue
        a_lone, b_lone = c.node_a in lone, c.node_b in lone
        if a_lone or b_lone:                        # a connector node: a point of the other side
            uf.union(c.node_a, c.node_b)
            node, other = (c.node_a, c.node_b) if a_lone else (c.node_b, c.node_a)
            lone.discard(node)
            alias[node] = alias.get(other, other)
            merged.add(c.name)
        else:
            fixed.append(c)
    for c in fixed:                                 # BEAM between two bodies with members
        if uf.find(c.node_b) == uf.find(CHASSIS) or uf.find(c.node_a) == uf.find(CHASSIS):
            continue                                # a massive body fixed to the chassis: a joint
        root = _elastic_root(vm, c, uf, nodes)
        if root is None:
            uf.union(c.node_a, c.node_b)
            merged.add(c.name)
        else:
            roots[c.name] = root

    ground = tuple(n for n in lone if n.startswith(GROUND_PREFIX))
    stray = sorted(n for n in lone if not n.startswith(GROUND_PREFIX))
    if stray:
        raise InputError(f"suspension node(s) {', '.join(stray)} belong to no member, rigid "
                         "body or BEAM: the multibody model cannot place them", field="suspension")

    mass = model.mass(lumped=True).diagonal().reshape(-1, DOFS_PER_NODE)[:, 0]
    axial = _member_axial_inertia(vm)
    groups: dict[str, list[str]] = {}
    for n in nodes:
        if n in ground:
            continue
        r = uf.find(n)
        if r != uf.find(CHASSIS):
            groups.setdefault(r, []).append(n)
    bodies, owner = {}, {n: CHASSIS for n in chassis}
    for root_node, group_nodes in groups.items():
        name = _body_name(group_nodes, parts)
        bodies[name] = _mass_properties(name, group_nodes, model, mass, axial)
        owner.update({n: name for n in group_nodes})
    for n in nodes:                                 # connector nodes merged into the chassis
        if n not in owner and uf.find(n) == uf.find(CHASSIS):
            owner[n] = CHASSIS
    for g in ground:
        owner[g] = g
    return Layout(bodies, owner, xyz, connectors, chassis, ground, frozenset(merged), roots,
                  alias)


def _elastic_root(vm: VehicleModel, c: Connector, uf: _Union, nodes) -> ElasticRoot | None:
    """The member on side b of a BEAM between two member bodies, if it is one tube."""
    tubes = [(b, e) for b in _suspension_blocks(vm)
             for e, mi in enumerate(b.member_of)
             if c.node_b in (b.members[mi].a, b.members[mi].b)]
    body_b = [n for n in nodes if uf.find(n) == uf.find(c.node_b)]
    if len(tubes) != 1 or len(body_b) != 2:
        return None
    block, e = tubes[0]
    m = block.members[block.member_of[e]]
    p = {k: float(v[e]) for k, v in block.props.items()}
    length = float(block.length[e])
    frame = block.rotation[e].T                     # columns e1 (axis), e2, e3
    if m.b == c.node_b:                             # axis from the root outwards
        frame = frame @ np.diag([-1.0, -1.0, 1.0])
    shear = length / (p["k"] * p["G"] * p["A"])
    bend = [length**2 / (length**3 / (3 * p["E"] * p[i]) + shear) for i in ("I22", "I33")]
    # bending about e2 uses EI22, about e3 EI33 (fe/beam.py: bending about e3 moves along e2)
    stiffness = np.array([p["G"] * p["J"] / length, bend[0], bend[1]])
    return ElasticRoot(c.name, m.name, frame, stiffness, p["E"] * p["A"] / length)


def _suspension_blocks(vm: VehicleModel) -> list[BeamBlock]:
    """The beam blocks of the suspension members (``<part> members``, vehicle_fe.py)."""
    return [b for b in vm.model.blocks if isinstance(b, BeamBlock)
            and b.name.endswith(" members") and hasattr(b, "member_of")]


def _member_axial_inertia(vm: VehicleModel) -> dict[str, list[tuple[np.ndarray, float]]]:
    """Per node: (unit member axis, half of rho I_p L) for each suspension tube at it."""
    out: dict[str, list] = {}
    model = vm.model
    for block in _suspension_blocks(vm):
        for e in range(len(block.nodes)):
            a, b = block.nodes[e, 0], block.nodes[e, -1]
            axis = model.xyz[b] - model.xyz[a]
            axis = axis / np.linalg.norm(axis)
            j = block.props["rho"][e] * block.props["Ip"][e] * block.length[e]
            for n in (a, b):
                out.setdefault(model.labels[n], []).append((axis, 0.5 * j))
    return out


def _mass_properties(name, body_nodes, model, mass, axial) -> Body:
    ids = [model.node(n) for n in body_nodes]
    m = mass[ids]
    x = model.xyz[ids]
    total = float(m.sum())
    if total <= 0:
        raise InputError(f"body {name} has no mass", field="suspension")
    com = (m[:, None] * x).sum(axis=0) / total
    r = x - com
    inertia = np.einsum("n,nij->ij", m, (r * r).sum(1)[:, None, None] * np.eye(3)
                        - np.einsum("ni,nj->nij", r, r))
    for n in body_nodes:
        for axis, j in axial.get(n, ()):
            inertia += j * np.outer(axis, axis)
    return Body(name, tuple(body_nodes), total, com, 0.5 * (inertia + inertia.T))


def _body_name(body_nodes, parts: list[Parts]) -> str:
    """The rigid body's name (``LF.UPRIGHT``) or the member groups it is made of."""
    members = set(body_nodes)
    for p in parts:
        for body, body_nodes_p in p.rigid_bodies.items():
            if members & set(body_nodes_p):
                return body
    groups = sorted({m.group for p in parts for m in p.members if m.a in members})
    return "+".join(groups) if groups else sorted(body_nodes)[0]


def total_mass(layout: Layout, chassis_mass: float) -> float:
    return chassis_mass + sum(b.mass for b in layout.bodies.values())


def rigid_link_mobility(layout: Layout, corner: str, weld_roots: bool = False) -> int:
    """Degrees of freedom of one corner's linkage with the chassis (and rack) held, tyres off,
    the suspension bodies rigid, from the rank of the linearised constraint Jacobian at the
    reference (each body 6 DOF: small translation t and rotation theta; a point x of a body
    moves t + theta x (x - x_body)). ``weld_roots`` treats the elastic roots as the rigid BEAMs
    they are in the thesis: the rear corner then has no wheel travel left (0), which is why
    they are kept elastic. A working corner has 1 (wheel travel; the rack is held)."""
    names = [n for n in layout.bodies if n.startswith(f"{corner}.")]
    if weld_roots:
        groups = {n: [n] for n in names}
        for root in layout.elastic_roots.values():
            c = next(c for c in layout.connectors if c.name == root.connector)
            a, b = layout.owner[c.node_a], layout.owner[c.node_b]
            if a in groups and b in groups and a != b:
                groups[a] += groups.pop(b)
        names = list(groups)
        merged = {m: k for k, v in groups.items() for m in v}
    else:
        merged = {n: n for n in names}
    index = {n: i for i, n in enumerate(names)}
    rows = []

    def point_row(body, x, n):
        r = np.zeros(6 * len(names))
        b = merged.get(body)
        if b is None:
            return r
        i = 6 * index[b]
        r[i:i + 3], r[i + 3:i + 6] = n, np.cross(x, n)
        return r

    def rot_row(body, n):
        r = np.zeros(6 * len(names))
        b = merged.get(body)
        if b is not None:
            r[6 * index[b] + 3:6 * index[b] + 6] = n
        return r

    for c in layout.connectors:
        a, b = layout.owner[c.node_a], layout.owner[c.node_b]
        if c.name in layout.merged or (a not in merged and b not in merged):
            continue
        if a.startswith("GROUND-") or b.startswith("GROUND-"):
            continue
        comps = COMPONENTS if (c.name in layout.elastic_roots and weld_roots) else \
            (("U2", "U3") if c.name in layout.elastic_roots else c.type.constrained)
        x = layout.xyz[c.node_b]
        for comp in comps:
            n = c.frame[:, COMPONENTS.index(comp) % 3]
            if comp.startswith("UR"):
                rows.append(rot_row(b, n) - rot_row(a, n))
            else:
                rows.append(point_row(b, x, n) - point_row(a, x, n))
    J = np.array(rows)
    s = np.linalg.svd(J, compute_uv=False)
    rank = int((s > 1e-9 * s[0]).sum())
    return J.shape[1] - rank
