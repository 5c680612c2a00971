"""What the multibody assembly would hold twice, found before it runs: a ground pin on a yaw
the suspension already holds (:func:`ground_dofs_held`) and two rigid markers that lock one
body's rotations across a whole tube (:func:`check_locked_marker_pairs`). Held twice, a load
is shared by the chassis's local compliance alone and comes out as a fight (docs/multibody.md,
"A yaw held twice" and "Checks on the loads")."""

from __future__ import annotations

from ..errors import InputError
from .bodies import CHASSIS, Layout


def check_locked_marker_pairs(vm) -> None:
    """Of the multibody vehicle ``vm`` (``mbd/vehicle.VehicleMBD``, as it is built), refuse
    two chassis markers that lock every rotation of one rigid body (the rack's two
    TRANSLATOR mounts) where either marker's footprint reaches the other's node (2-node beams,
    1 element per member: each marker then spans the whole tube between them). Both hold the
    body's rotations, a redundant pair whose moments only the chassis's resistance to the two
    footprints turning apart decides; spanning the tube, that is the frame's bending between
    far nodes: on examples/pushrod_arb 367 N m at rest on a statically complete basis, up to
    +-5e11 N m on the default one, balanced (docs/multibody.md, "Checks on the loads"). With
    2 elements per member they share a midpoint only: 3.5 N m."""
    layout, chassis = vm.layout, vm.chassis
    locked: dict[str, list[str]] = {}
    for mc in vm.connectors.values():
        c = layout.connector(mc.connector.name)
        if mc.kind != "generic" or not all(c.type.constrained_mask[3:]):
            continue
        for end, other in ((c.node_a, c.node_b), (c.node_b, c.node_a)):
            body = layout.owner.get(other, "")
            if layout.owner.get(end) == CHASSIS and not body.startswith("GROUND-"):
                locked.setdefault(body, []).append(layout.anchor(end))
    for body, anchors in locked.items():
        for i, a in enumerate(anchors):
            for b in anchors[i + 1:]:
                ia, ib = chassis.mesh_node(a), chassis.mesh_node(b)
                if a != b and (ib in chassis.nearby_nodes(ia, vm.options.marker_rings)
                               or ia in chassis.nearby_nodes(ib, vm.options.marker_rings)):
                    raise InputError(
                        f"{body}'s mounts {a} and {b} both hold its rotations, and on this "
                        f"chassis mesh ({_elements(vm.options.mesh)}) each mount's rigid marker "
                        f"reaches the other's node: their moments would be a fight across the "
                        f"whole tube (up to 5e11 N m on examples/pushrod_arb); give the "
                        f"multibody chassis 2 or more elements per member (bump/turn "
                        f"--elements, loads --mbd-elements)")


def _elements(mesh) -> str:
    n = mesh.elements_per_member
    return f"{n} element{'' if n == 1 else 's'} per member, order {mesh.order}"


def ground_dofs_held(layout: Layout, corner: str) -> tuple[str, ...]:
    """The ground node's DOFs that ``corner``'s suspension already holds, which a table's
    pin would hold twice: UR3 where the tyre connector locks every rotation (the rear
    TRANSLATOR, 3.4.6: the ground node turns with the upright) and the upright's steer is
    held by a rigid link (a toe link or tie rod with no elastic root, ``bodies.ElasticRoot``).

    Pinned, that yaw is held by the ground and by the link at once: with the link's toe
    change per travel zero the two are redundant and share the yaw by the chassis's local
    compliance at the link's pickup alone (every member rigid), else the pin locks the wheel
    travel. On examples/deck_table (the toe link's inner end 11 mm from frame node N19) the
    link pushed 0.7 kN at rest, where the FE's share is 2 N, and 6.5 kN in the bump
    (docs/multibody.md, "A yaw held twice"). The thesis's rear toe rod on its elastic root
    (examples/fsae2012) keeps the pin: the root's compliance shares the yaw, as the FE's
    elastic rod does."""
    tyre = next((c for c in layout.connectors if c.name == f"{corner}.TYRE"), None)
    if tyre is None or not all(tyre.type.constrained_mask[3:]):
        return ()
    for name in layout.elastic_roots:
        c = layout.connector(name)
        if any(layout.owner.get(n, "").startswith(f"{corner}.") for n in (c.node_a, c.node_b)):
            return ()
    return ("UR3",)
