"""CalculiX input decks for a tube frame: the independent peer of chassisfe's own FE.

Each member becomes ``N`` quadratic beams B32R (end, midside, end nodes; the midside node at
the midpoint) with ``*BEAM SECTION, SECTION=PIPE`` (outer radius, wall) for tubes or
``SECTION=RECT`` (side along the section's 1-axis, side along its 2-axis) for rectangles
(CalculiX 2.20 manual, sections 6.2.33 "Beam elements" and 7.8 "*BEAM SECTION"). Units are
SI throughout: m, N, Pa, kg/m^3.

Node numbers: frame node ``i`` is ccx node ``i + 1``; reference nodes (for rigid bodies)
follow, then one rotational node per reference node (``*RIGID BODY, ROT NODE=``: its
translational DOFs 1-3 are the rigid body's rotations), then the members' interior nodes.
Supports and loads on a reference node use DOFs 1-6 as on a beam node; the writer sends
DOFs 4-6 to the rotational node.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from ..errors import InputError
from ..model.frame import Frame, Member

DOFS = (1, 2, 3, 4, 5, 6)  # u1 u2 u3 and rotations about 1 2 3, as *BOUNDARY and *CLOAD
COLLINEAR_TOL = 1e-6       # second / first singular value of a rigid body's node cloud


@dataclass(frozen=True)
class RigidBody:
    """Frame nodes that move as one rigid body with reference node ``ref`` (``*RIGID BODY``).

    CalculiX needs three or more non-collinear nodes; with collinear ones it returns
    garbage without a message (seen with ccx 2.20), so the writer refuses them.
    """

    ref: str
    nodes: tuple[str, ...]


@dataclass(frozen=True)
class LoadCase:
    """One static load case: concentrated loads ``(node name, dof 1-6, value in N or N m)``."""

    name: str
    loads: tuple[tuple[str, int, float], ...]


@dataclass(frozen=True)
class NodeNumbers(Mapping):
    """Frame and reference node names -> ccx node numbers; ``rot[ref]`` is the rotational
    node of a reference node. Reads a node's motion from a parsed displacement table."""

    numbers: Mapping[str, int]
    rot: Mapping[str, int] = field(default_factory=dict)
    n_nodes: int = 0
    n_elements: int = 0
    elements: Mapping[str, tuple[int, ...]] = field(default_factory=dict)  # member -> B32Rs

    def __getitem__(self, name: str) -> int:
        return self.numbers[name]

    def __iter__(self):
        return iter(self.numbers)

    def __len__(self) -> int:
        return len(self.numbers)

    def translation(self, table: Mapping[int, tuple], name: str) -> np.ndarray:
        """(u1, u2, u3) of a node from one step's displacement table."""
        return np.array(table[self.numbers[name]], dtype=float)

    def rotation(self, table: Mapping[int, tuple], ref: str) -> np.ndarray:
        """Rotation vector (rad) of a rigid body from its rotational node's printed U."""
        return np.array(table[self.rot[ref]], dtype=float)


def default_local2(direction: np.ndarray) -> np.ndarray:
    """Section axis 2 (ccx's section 1-axis n1): global z projected normal to the member,
    global x for members within 2.6 deg of z. Only rectangles care which way it points."""
    t = direction / np.linalg.norm(direction)
    guess = np.array([0.0, 0.0, 1.0]) if abs(t[2]) < 0.999 else np.array([1.0, 0.0, 0.0])
    n1 = guess - (guess @ t) * t
    return n1 / np.linalg.norm(n1)


def deck_text(frame: Frame, *, elements_per_member: int = 16,
              clamps: Mapping[str, Iterable[int]] | None = None,
              reference_nodes: Mapping[str, Iterable[float]] | None = None,
              rigid_bodies: Iterable[RigidBody] = (), modes: int | None = None,
              load_cases: Iterable[LoadCase] = (), print_nodes: Iterable[str] | None = None,
              local2: Callable[[np.ndarray], np.ndarray] = default_local2,
              drop_rotary_inertia: bool = False,
              heading: str = "chassisfe frame",
              stress_members: Iterable[str] = ()) -> tuple[str, NodeNumbers]:
    """The text of a CalculiX deck for ``frame`` and its node numbering.

    ``modes`` adds a ``*FREQUENCY`` step; each load case adds a linear ``*STATIC`` step with
    ``*CLOAD, OP=NEW`` (so cases do not accumulate) and ``*NODE PRINT`` of U for
    ``print_nodes`` (default: every frame and reference node, rotational nodes included);
    the B32Rs of the ``stress_members`` (member names ``a-b``) get ``*EL PRINT`` of S, the
    stresses at the integration points of their expanded elements (io/calculix_pipe.py).
    """
    n = _check_count(elements_per_member, "elements_per_member")
    refs = {name: np.asarray(xyz, dtype=float).reshape(3)
            for name, xyz in (reference_nodes or {}).items()}
    bodies = tuple(rigid_bodies)
    cases = tuple(load_cases)
    if modes is None and not cases:
        raise InputError("a deck needs a *FREQUENCY step (modes=) or at least one load case")
    numbers, rot = _number_nodes(frame, refs, bodies)
    lines = ["*HEADING", heading.replace("\n", " ")[:120]]
    beams = _beam_cards(frame, n, len(numbers) + len(rot) + 1, local2)
    node_lines, elem_lines, section_lines, next_node, next_elem = beams
    lines += ["*NODE"] + [f"{i + 1}, {fmt(x)}, {fmt(y)}, {fmt(z)}"
                          for i, (x, y, z) in enumerate(frame.xyz)]
    lines += [f"{numbers[r]}, {fmt(p[0])}, {fmt(p[1])}, {fmt(p[2])}" for r, p in refs.items()]
    lines += [f"{rot[r]}, {fmt(p[0])}, {fmt(p[1])}, {fmt(p[2])}" for r, p in refs.items()]
    lines += node_lines + elem_lines  # interior nodes continue the first *NODE block
    lines += _mass_cards(frame, numbers, next_elem, drop_rotary_inertia)
    lines += _material_cards(frame) + section_lines
    lines += _rigid_body_cards(frame, bodies, numbers, rot)
    lines += _boundary_cards(clamps or {}, numbers, rot, _rigid_members(bodies))
    printed = _print_set(print_nodes, frame, refs, numbers, rot)
    if printed:
        lines += ["*NSET, NSET=NPRINT"] + num_lines(printed)
    elements = {m.name: tuple(range(k * n + 1, (k + 1) * n + 1))
                for k, m in enumerate(frame.members)}
    stressed = _stress_set(stress_members, elements)
    if stressed:
        lines += ["*ELSET, ELSET=EPRINT"] + num_lines(stressed)
    if modes is not None:
        lines += ["*STEP", "*FREQUENCY", str(_check_count(modes, "modes")), "*END STEP"]
    for case in cases:
        lines += _static_step(case, numbers, rot, bool(printed), bool(stressed))
    numbering = NodeNumbers(numbers, rot, next_node - 1, next_elem - 1 + len(frame.masses),
                            elements)
    return "\n".join(lines) + "\n", numbering


def write_deck(path: str | Path, frame: Frame, **options) -> NodeNumbers:
    """Write ``deck_text(frame, **options)`` to ``path`` (``job.inp``); return the numbering."""
    text, numbering = deck_text(frame, **options)
    path = Path(path)
    if path.suffix != ".inp":
        raise InputError(f"a CalculiX deck must end in .inp, got {path.name}")
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return numbering


def fmt(x: float) -> str:
    """A real as ccx reads it: shortest round-trip text of the float."""
    return repr(float(x))


def num_lines(numbers: Iterable[int], per_line: int = 8) -> list[str]:
    """Node numbers for a set's data lines, a few per line (cards stay under 132 chars)."""
    numbers = list(numbers)
    return [", ".join(str(v) for v in numbers[i:i + per_line])
            for i in range(0, len(numbers), per_line)]


def check_dof(dof, what: str) -> int:
    if isinstance(dof, bool) or not isinstance(dof, (int, np.integer)) or dof not in DOFS:
        raise InputError(f"{what}: DOF must be an integer 1-6, got {dof!r}")
    return int(dof)


def _check_count(value, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < 1:
        raise InputError(f"{what} must be a positive integer, got {value!r}")
    return int(value)


def _number_nodes(frame: Frame, refs: dict, bodies: tuple[RigidBody, ...]):
    """Frame nodes 1..n, then reference nodes, then their rotational nodes."""
    numbers = {name: i + 1 for i, name in enumerate(frame.names)}
    clash = [r for r in refs if r in numbers]
    if clash:
        raise InputError(f"reference node {clash[0]!r} has the name of a frame node")
    used = [b.ref for b in bodies]
    for r in refs:
        if used.count(r) != 1:
            raise InputError(f"reference node {r!r} must be the REF NODE of exactly one rigid "
                             f"body (it is of {used.count(r)}); a free node makes K singular")
    n = len(frame.names)
    numbers.update({r: n + k + 1 for k, r in enumerate(refs)})
    rot = {r: n + len(refs) + k + 1 for k, r in enumerate(refs)}
    bad = [r for r, p in refs.items() if not np.all(np.isfinite(p))]
    if bad:
        raise InputError(f"reference node {bad[0]!r} has non-finite coordinates")
    return numbers, rot


def _beam_cards(frame: Frame, n: int, first_node: int, local2):
    """Interior nodes, B32R elements (one ELSET per member) and one *BEAM SECTION each."""
    node_lines, elem_lines, section_lines = [], [], []
    next_node, next_elem = first_node, 1
    materials = _material_names(frame)
    for k, m in enumerate(frame.members):
        for end in (m.a, m.b):
            if not frame.has_node(end):
                raise InputError(f"member {m.name} names unknown node {end!r}",
                                 file=m.source or None)
        a, b = frame.position(m.a), frame.position(m.b)
        length = float(np.linalg.norm(b - a))
        if not length > 0:
            raise InputError(f"member {m.name} has zero length", file=m.source or None)
        ids = [frame.index(m.a) + 1]
        for j in range(1, 2 * n):  # midside and element-end nodes along the member
            p = a + (b - a) * (j / (2 * n))
            node_lines.append(f"{next_node}, {fmt(p[0])}, {fmt(p[1])}, {fmt(p[2])}")
            ids.append(next_node)
            next_node += 1
        ids.append(frame.index(m.b) + 1)
        elem_lines.append(f"*ELEMENT, TYPE=B32R, ELSET=M{k + 1}")
        for e in range(n):
            elem_lines.append(f"{next_elem}, {ids[2 * e]}, {ids[2 * e + 1]}, {ids[2 * e + 2]}")
            next_elem += 1
        section_lines += _section_cards(frame, m, k, materials,
                                        _section_axis(local2, m, (b - a) / length))
    return node_lines, elem_lines, section_lines, next_node, next_elem


def _section_axis(local2, m: Member, t: np.ndarray) -> np.ndarray:
    """ccx's n1 for a member: ``local2(t)``, which must not be parallel to the member."""
    n1 = np.asarray(local2(t), dtype=float).reshape(3)
    if not np.all(np.isfinite(n1)) or np.linalg.norm(np.cross(n1, t)) < 1e-6 * np.linalg.norm(n1):
        raise InputError(f"member {m.name}: section axis {n1} is parallel to the member",
                         file=m.source or None)
    return n1


def _section_cards(frame: Frame, m: Member, k: int, materials: dict, n1) -> list[str]:
    try:
        sec = frame.sections[m.section]
    except KeyError:
        raise InputError(f"member {m.name} uses unknown section {m.section!r}",
                         file=m.source or None) from None
    mat = materials[m.material or frame.default_material]
    dims: tuple[float, ...]
    if sec.shape == "tube":
        kind, dims = "PIPE", (sec.dims[0] / 2, sec.dims[1])  # outer radius, wall
    elif sec.shape == "rectangle":
        kind, dims = "RECT", (sec.dims[0], sec.dims[1])      # side along n1, side along n2
    elif sec.shape == "box":                                 # a, b, t1..t4 (uniform wall)
        kind, dims = "BOX", (sec.dims[0], sec.dims[1]) + (sec.dims[2],) * 4
    else:
        raise InputError(f"section {sec.key!r} has shape {sec.shape!r}; ccx peer knows "
                         "tube and rectangle")
    return [f"*BEAM SECTION, ELSET=M{k + 1}, MATERIAL={mat}, SECTION={kind}",
            ", ".join(fmt(d) for d in dims), f"{fmt(n1[0])}, {fmt(n1[1])}, {fmt(n1[2])}"]


def _material_names(frame: Frame) -> dict[str, str]:
    """ccx names (upper-cased, <= 80 chars) are generated; the real name goes in a comment."""
    used = {m.material or frame.default_material for m in frame.members}
    missing = sorted(u for u in used if u not in frame.materials)
    if missing:
        raise InputError(f"members use unknown material {missing[0]!r}")
    return {name: f"MAT{j + 1}" for j, name in enumerate(sorted(used))}


def _material_cards(frame: Frame) -> list[str]:
    lines = []
    for name, ccx_name in _material_names(frame).items():
        mat = frame.materials[name]
        lines += [f"** material {name}", f"*MATERIAL, NAME={ccx_name}", "*ELASTIC",
                  f"{fmt(mat.E)}, {fmt(mat.nu)}", "*DENSITY", fmt(mat.rho)]
    return lines


def _mass_cards(frame: Frame, numbers: dict, first_elem: int, drop_inertia: bool) -> list[str]:
    """One MASS element per point mass. ccx 2.20 has no *ROTARY INERTIA (it warns that the
    card cannot be interpreted and goes on), so an inertia is refused unless dropped."""
    lines = []
    for k, pm in enumerate(frame.masses):
        if pm.node not in numbers:
            raise InputError(f"point mass {pm.name!r} sits on unknown node {pm.node!r}")
        if not pm.mass > 0:
            raise InputError(f"point mass {pm.name!r} must be positive, got {pm.mass}")
        if any(pm.inertia) and not drop_inertia:
            raise InputError(f"point mass {pm.name!r} has a rotary inertia, which CalculiX "
                             "2.20 cannot take (no *ROTARY INERTIA); pass drop_rotary_inertia")
        lines += [f"*ELEMENT, TYPE=MASS, ELSET=PM{k + 1}",
                  f"{first_elem + k}, {numbers[pm.node]}",
                  f"*MASS, ELSET=PM{k + 1}", fmt(pm.mass)]
    return lines


def _rigid_body_cards(frame: Frame, bodies, numbers: dict, rot: dict) -> list[str]:
    """``*RIGID BODY, NSET=RBk, REF NODE=, ROT NODE=`` over 3+ non-collinear frame nodes."""
    lines: list[str] = []
    taken: dict[str, str] = {}                 # frame node -> the body's REF NODE
    ends = {m.a for m in frame.members} | {m.b for m in frame.members}
    for k, body in enumerate(bodies):
        if body.ref not in rot:
            raise InputError(f"rigid body {k + 1}: REF NODE {body.ref!r} is not among the "
                             "reference nodes")
        nodes = list(dict.fromkeys(body.nodes))
        unknown = [x for x in nodes if not frame.has_node(x)]
        if unknown:
            raise InputError(f"rigid body at {body.ref!r}: {unknown[0]!r} is not a frame node")
        for x in nodes:
            if x in taken:
                raise InputError(f"frame node {x!r} is in the rigid bodies at {taken[x]!r} "
                                 f"and {body.ref!r}; a node may follow one body only")
            taken[x] = body.ref
        # ccx ties only the translations of beam nodes (measured: the members' rotations at
        # the nodes stay free), so the body turns only through nodes that carry members.
        carried = [x for x in nodes if x in ends]
        check_not_collinear(body.ref, frame.xyz[[frame.index(x) for x in carried]])
        lines += [f"*NSET, NSET=RB{k + 1}"] + num_lines(numbers[x] for x in nodes)
        lines.append(f"*RIGID BODY, NSET=RB{k + 1}, REF NODE={numbers[body.ref]}, "
                     f"ROT NODE={rot[body.ref]}")
    return lines


def check_not_collinear(ref: str, xyz: np.ndarray) -> None:
    """Refuse a rigid body whose nodes are fewer than 3 or lie on one line: ccx then solves
    without complaint and returns garbage (seen with ccx 2.20)."""
    if len(xyz) < 3:
        raise InputError(f"rigid body at {ref!r} needs 3 or more distinct frame nodes that "
                         f"carry members, got {len(xyz)}")
    s = np.linalg.svd(xyz - xyz.mean(axis=0), compute_uv=False)
    if not s[1] > COLLINEAR_TOL * s[0]:
        raise InputError(f"rigid body at {ref!r}: its {len(xyz)} member-carrying nodes are "
                         "collinear; CalculiX needs 3+ non-collinear ones (else silent garbage)")


def _ccx_dof(name: str, dof, numbers: dict, rot: dict, what: str) -> tuple[int, int]:
    """(ccx node, ccx dof) of DOF 1-6 at a named node; rotations of a reference node live on
    its rotational node's DOFs 1-3."""
    if name not in numbers:
        raise InputError(f"{what} names unknown node {name!r}")
    d = check_dof(dof, f"{what} at {name}")
    if name in rot and d > 3:
        return rot[name], d - 3
    return numbers[name], d


def _rigid_members(bodies) -> dict[str, str]:
    return {x: body.ref for body in bodies for x in body.nodes}


def _boundary_cards(clamps: Mapping[str, Iterable[int]], numbers: dict, rot: dict,
                    followers: dict[str, str]) -> list[str]:
    """*BOUNDARY lines; a node that follows a rigid body cannot be clamped (ccx stops: a DOF
    on the dependent side of an MPC and an SPC), its reference node can."""
    lines = []
    for name, dofs in clamps.items():
        if name in followers:
            raise InputError(f"clamp at {name!r}: the node follows the rigid body at "
                             f"{followers[name]!r}; clamp that reference node instead")
        if isinstance(dofs, (str, bytes)) or not isinstance(dofs, Iterable):
            raise InputError(f"clamp at {name!r}: give a list of DOFs 1-6, got {dofs!r}")
        for d in sorted({check_dof(x, f"clamp at {name}") for x in dofs}):
            node, dof = _ccx_dof(name, d, numbers, rot, "clamp")
            lines.append(f"{node}, {dof}, {dof}")
    return ["*BOUNDARY"] + lines if lines else []


def _print_set(print_nodes, frame: Frame, refs: dict, numbers: dict, rot: dict) -> list[int]:
    names = list(frame.names) + list(refs) if print_nodes is None else list(print_nodes)
    out = []
    for name in names:
        if name not in numbers:
            raise InputError(f"print_nodes names unknown node {name!r}")
        out.append(numbers[name])
        if name in rot:
            out.append(rot[name])
    return sorted(set(out))


def _stress_set(members: Iterable[str], elements: dict[str, tuple[int, ...]]) -> list[int]:
    out: list[int] = []
    for name in members:
        if name not in elements:
            raise InputError(f"stress_members names unknown member {name!r}")
        out += elements[name]
    return sorted(set(out))


def _static_step(case: LoadCase, numbers: dict, rot: dict, printing: bool,
                 stresses: bool = False) -> list[str]:
    if not case.loads:
        raise InputError(f"load case {case.name!r} has no loads")
    lines = [f"** load case {case.name}", "*STEP", "*STATIC", "*CLOAD, OP=NEW"]
    for load in case.loads:
        if len(load) != 3:
            raise InputError(f"load case {case.name!r}: a load is (node, dof, value), got {load!r}")
        name, dof, value = load
        if not math.isfinite(float(value)):
            raise InputError(f"load case {case.name!r}: load at {name} is not finite")
        node, d = _ccx_dof(name, dof, numbers, rot, f"load case {case.name!r}")
        lines.append(f"{node}, {d}, {fmt(float(value))}")
    if printing:
        lines += ["*NODE PRINT, NSET=NPRINT", "U"]
    if stresses:
        lines += ["*EL PRINT, ELSET=EPRINT", "S"]
    return lines + ["*END STEP"]


__all__ = ["DOFS", "LoadCase", "NodeNumbers", "RigidBody", "deck_text", "default_local2",
           "write_deck"]
