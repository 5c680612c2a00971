"""The driver and the engine in the multibody vehicle (thesis 7.2.2): rigid bodies on the
chassis, the same occupants as the FE model (``assembly/occupants.py``).

Each occupant is an exudyn rigid body at its centre of mass with its mass, its inertia tensor
about that centre and gravity. It hangs on the chassis (the FFRF body's
:class:`~chassisfe.mbd.connectors.FlexibleMount` or a rigid chassis's
:class:`~chassisfe.mbd.connectors.RigidMount`) in one of two ways:

- **coupling** (the driver): an ``ObjectJointGeneric`` with all six axes constrained between the
  body and a ``MarkerSuperElementRigid`` on exactly the coupling nodes with the coupling's
  weights. exudyn's marker takes the weighted mean of the nodes' motion and their weighted
  least-squares rotation (J^-1 sum w_i r_i x u_i, J = sum w_i (|r_i|^2 E - r_i r_i^T), its
  "inertia concept"), which is the distributing coupling of the FE (Abaqus *DISTRIBUTING
  COUPLING): the body's load reaches the nodes as forces only and the region between them is
  not stiffened. The joint sits at the nodes' weighted centre (the marker needs no offset
  there; for a joint that fixes all six axes where it sits does not matter). On a rigid
  chassis the coupling is a rigid tie.
- **mounts** (the engine): per mount an ``ObjectConnectorRigidBodySpringDamper`` between a
  rigid marker at the chassis node (its mesh neighbourhood, as for the suspension's rotational
  pickups) and the body, both at the node, marker frames the mount's axes: translational
  stiffness and damping along them, rotational about them, as the FE's ``SpringBlock`` s.
  The engine is a soft body, not a stressed member.

**Spring preload** (:func:`occupant_spring_preload`): the thesis's springs (Table 3.2, 16.8 and
22.4 N/mm, +-25.4 mm travel) carry its bare chassis; with driver and engine aboard (135 kg, most of
it on the rear axle) the rear springs would compress past their stops once the contact patches
slide (measured: the rear settles on its bump stop). A team sets its spring perches with the
driver aboard. So each suspension spring is preloaded by the force the occupants' weight puts
into it, from linear statics on the FE vehicle at the design geometry with the ground nodes of
Table 6.1: with u = K^-1 (f_occ - B t) and e = B^T u the springs' changes of length (B the
springs' length gradients), the tensions t = (B^T K^-1 B)^-1 B^T K^-1 f_occ keep e = 0. The
laden car then sits where the thesis's bare car sits; without gravity the preload is zero.

SAE axes, SI units. :func:`held_mount_frequencies` builds one occupant on a fixed rigid base (a
``RigidMount`` on the ground), which the closed form ``assembly.occupants.mount_modes`` checks.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..assembly.ground import TABLE_6_1, pin_ground
from ..assembly.vehicle import VehicleModel
from ..errors import InputError
from ..fe.connectors import relative_coefficients
from ..fe.solvers import solve_static
from ..model.occupants import Occupant, Occupants
from ..units import GRAVITY_SAE
from .connectors import RigidMount
from .eigen import linearised_frequencies


@dataclass
class OccupantBody:
    """An occupant in the ``mbs``: its body and node, and the items that hold it (the
    coupling's generic joint, or one rigid-body spring-damper per mount)."""

    occupant: Occupant
    body: int
    node: int
    joint: int | None = None
    springs: tuple[int, ...] = ()
    markers: dict = field(default_factory=dict)

    @property
    def name(self) -> str:
        return self.occupant.name

    @property
    def mass(self) -> float:
        return self.occupant.mass

    @property
    def com(self) -> np.ndarray:
        return np.asarray(self.occupant.centre, dtype=float)

    @property
    def inertia(self) -> np.ndarray:
        return self.occupant.inertia_matrix

    @property
    def on_mounts(self) -> bool:
        return self.joint is None


def _rigid_body(mbs, occupant: Occupant, gravity):
    import exudyn as exu
    from exudyn.rigidBodyUtilities import RigidBodyInertia

    d = mbs.CreateRigidBody(referencePosition=list(occupant.centre), gravity=list(gravity),
                            inertia=RigidBodyInertia(mass=occupant.mass,
                                                     inertiaTensor=occupant.inertia_matrix,
                                                     inertiaTensorAtCOM=True),
                            nodeType=exu.NodeType.RotationRxyz, returnDict=True,
                            name=f"OCCUPANT-{occupant.name}")
    return d["bodyNumber"], d["nodeNumber"]


def coupling_centre(occupant: Occupant, xyz: np.ndarray) -> np.ndarray:
    """The coupling nodes' weighted centre (m), where the joint sits."""
    return occupant.coupling.weight_array() @ np.asarray(xyz, dtype=float).reshape(-1, 3)


def add_occupant(mbs, occupant: Occupant, chassis, xyz: dict[str, np.ndarray],
                 gravity=GRAVITY_SAE) -> OccupantBody:
    """Add ``occupant`` to ``mbs`` on the ``chassis`` mount (module docstring); ``xyz`` maps
    its attachment nodes to their positions (m)."""
    import exudyn.itemInterface as eii

    body, node = _rigid_body(mbs, occupant, gravity)
    mount = RigidMount(mbs, f"OCCUPANT-{occupant.name}", body, occupant.centre, node)
    out = OccupantBody(occupant, body, node)
    if occupant.coupling is not None:
        nodes = occupant.coupling.nodes
        x = coupling_centre(occupant, [xyz[n] for n in nodes])
        m0 = chassis.coupling_marker(nodes, occupant.coupling.weight_array(), x)
        m1 = mount.rigid_marker(occupant.name, x, np.eye(3))
        out.joint = mbs.AddObject(eii.ObjectJointGeneric(markerNumbers=[m0, m1],
                                                         constrainedAxes=[1] * 6))
        out.markers = {"chassis": m0, "body": m1}
        return out
    springs = []
    for m in occupant.mounts:
        frame = np.asarray(m.axes, dtype=float).T          # columns: the mount's axes
        m0 = chassis.rigid_marker(m.node, xyz[m.node], frame)
        m1 = mount.rigid_marker(m.node, xyz[m.node], frame)
        K = np.diag(np.concatenate([m.stiffness, m.rotational_stiffness]))
        D = np.diag(np.concatenate([m.damping, m.rotational_damping]))
        springs.append(mbs.AddObject(eii.ObjectConnectorRigidBodySpringDamper(
            markerNumbers=[m0, m1], stiffness=K, damping=D)))
        out.markers[m.node] = (m0, m1)
    out.springs = tuple(springs)
    return out


def add_occupants(mbs, occupants: Occupants, chassis, xyz: dict[str, np.ndarray],
                  gravity=GRAVITY_SAE) -> dict[str, OccupantBody]:
    """Every occupant on the chassis mount, by name."""
    return {o.name: add_occupant(mbs, o, chassis, xyz, gravity) for o in occupants}


def occupant_interface_nodes(occupants: Occupants, coupling: bool = True,
                             mounts: bool = False) -> tuple[str, ...]:
    """Chassis nodes of the occupants to make Craig-Bampton interface nodes: the coupling
    nodes (a joint) and, if asked, the mount nodes (springs only)."""
    out = []
    for o in occupants:
        if o.coupling is not None and coupling:
            out += o.coupling.nodes
        if o.mounts and mounts:
            out += [m.node for m in o.mounts]
    return tuple(dict.fromkeys(out))


def checked_occupants(vehicle, enabled: bool, chassis_nodes) -> Occupants:
    """The vehicle's occupants (none if not ``enabled``), their attachment nodes checked
    against the chassis model's node names (an InputError naming the occupant's field)."""
    if not enabled:
        return Occupants()
    for body in vehicle.occupants:
        try:
            body.check_nodes(chassis_nodes)
        except InputError as e:
            raise InputError(e.detail, field=f"occupants.{body.name}.{e.field}") from None
    return vehicle.occupants


def coupling_load_patterns(occupants: Occupants, interface: str):
    """``(nodes, weights)`` of each distributing coupling whose six load patterns the chassis
    basis gets (``MBDOptions.occupant_interface == "patterns"``, mbd/reduction.py)."""
    if interface != "patterns":
        return []
    return [(o.coupling.nodes, o.coupling.weight_array()) for o in occupants
            if o.coupling is not None]


def held_mount_frequencies(occupant: Occupant, xyz: dict[str, np.ndarray]) -> np.ndarray:
    """Linearised frequencies (Hz) of ``occupant`` alone on its mounts to a fixed rigid base,
    built with the vehicle's mapping (:func:`add_occupant` on a ``RigidMount`` on the
    ground), gravity off."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    ground = mbs.AddObject(eii.ObjectGround())
    add_occupant(mbs, occupant, RigidMount(mbs, "GROUND", ground, np.zeros(3)), xyz,
                 gravity=(0.0, 0.0, 0.0))
    mbs.Assemble()
    return linearised_frequencies(mbs)


def spring_force_patterns(vm: VehicleModel, model) -> np.ndarray:
    """(n_dof, corners): column k the nodal loads of a unit tension in corner k's spring (its
    ends pulled together along the spring); its transpose gives the springs' stretches."""
    B = np.zeros((model.n_dof, len(vm.corners)))
    for k, corner in enumerate(vm.corners):
        spring = vm.connectors[f"{corner}.SPRING"]
        a, b = model.node(spring.node_a), model.node(spring.node_b)
        arm = model.xyz[b] - model.xyz[a]
        dofs, coefs = relative_coefficients(a, b, arm / np.linalg.norm(arm), False, arm)
        np.add.at(B[:, k], dofs, coefs)
    return B


def occupant_spring_preload(vm: VehicleModel, gravity) -> dict[str, float]:
    """Tension (N, negative: compression) to preload each corner's spring with so that the
    occupants' weight leaves the springs at their length (module docstring); corner -> t.
    Solved on a copy of the FE vehicle model ``vm`` (with its occupants) on Table 6.1 ground."""
    g = np.asarray(gravity, dtype=float)
    occupants = [b for b in vm.vehicle.occupants if b.name in vm.occupants]
    if not occupants or not np.any(g):
        return {c: 0.0 for c in vm.corners}
    model = vm.model.copy()
    pin_ground(model, vm.corners, TABLE_6_1, "Table 6.1")
    f = np.zeros(model.n_dof)
    for body in occupants:
        ref = vm.occupants[body.name].body
        f[6 * ref:6 * ref + 3] = body.mass * g
    B = spring_force_patterns(vm, model)
    U = solve_static(model.stiffness(), np.column_stack([f, -B]), model.reduction())
    tension = np.linalg.solve(B.T @ U[:, 1:], -(B.T @ U[:, 0]))
    return {c: float(t) for c, t in zip(vm.corners, tension)}
