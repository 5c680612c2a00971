"""The vehicle as a flexible multibody system on exudyn, built from the same model as the FE.

- **chassis**: one FFRF body (``mbd/flexible.py``) with our Craig-Bampton basis, every chassis
  pickup a single-node interface (beam rotations condensed out), inertia-relief modes
  included; or, with ``rigid_chassis``, one rigid body with the chassis's FE mass. Its floating
  frame has its origin at the chassis centre of mass, so a force on the frame coordinates
  (the speed drive of Table 6.2) is a mass-proportional force with no pitching moment.
- **suspension**: the FE vehicle's parts cut into rigid bodies (``mbd/bodies.py``), each
  connector mapped once per type (``mbd/connectors.py``); springs with their stops; the tyre as
  the thesis's connector along the kingpin axis (3.4.6) to a ground node.
- **occupants** (driver, engine: thesis 7.2.2, ``mbd/occupants.py``): rigid bodies with their
  mass and inertia, the driver on a distributing coupling (a six-axis generic joint to a rigid
  marker over the coupling nodes), the engine on six-component spring-dampers at its mounts;
  ``MBDOptions.occupants=False`` leaves them out. The chassis basis gets the static responses to
  the coupling's six load patterns (``reduction.coupling_patterns``: as exact as making its nine
  nodes interface nodes, for 6 columns instead of 27); the mount nodes carry springs only and
  are not interface nodes (:func:`interface_nodes`).
- **ground nodes**: tiny bodies whose six DOFs carry the boundary conditions of Tables 5.1 and
  6.1-6.3 as coordinate constraints, switched on and off per step
  (:meth:`VehicleMBD.set_ground`); U3 takes the bump profile. A rear ground node whose
  upright's yaw a rigid toe link holds never has its UR3 pinned (:func:`ground_dofs_held`).

SAE axes (x forward, y right, z down), SI units. The exudyn items are created once; the steps of a
manoeuvre only switch constraints (``activeConnector``) and offsets.
"""

from __future__ import annotations

from dataclasses import dataclass, field, replace
from typing import Any

import numpy as np

from ..assembly.ground import DOF_NAMES, TABLE_5_1, TABLE_6_1
from ..assembly.vehicle import VehicleModel, build_vehicle_model
from ..errors import InputError
from ..model.occupants import Occupants
from ..model.vehicle import Vehicle
from .bodies import (CHASSIS, GROUND_NODE_INERTIA, GROUND_NODE_MASS, Layout,
                     suspension_layout)
from .build_progress import BuildProgress
from .cache import cached_vehicle_reduction
from .condensed import condense_rotations
from .connectors import (FlexibleMount, MappedConnector, RigidMount, add_connector,
                         add_elastic_root)
from .flexible import ChassisReduction, add_flexible_chassis
from .offframe import anchor_off_frame_pickups
from .redundancy import check_locked_marker_pairs, ground_dofs_held
from .options import (DEFAULT_CUTOFF_HZ, OCCUPANT_INTERFACES, STEPS_PER_PERIOD, MBDOptions,
                      mode_cutoff_hz)
from .occupants import (OccupantBody, add_occupants, checked_occupants, coupling_load_patterns,
                        occupant_interface_nodes, occupant_spring_preload)

# Boundary conditions on the ground nodes per step of the thesis (pinned DOFs; Tables 5.1 and
# 6.1 in assembly/ground.py); the options and the mode-count rule live in mbd/options.py and
# are named here too, where older scripts (benchmarks --baseline) import them
__all__ = ["DOF_NAMES", "TABLE_5_1", "TABLE_6_1", "TABLE_6_2", "TABLE_6_3", "MBDOptions",
           "VehicleMBD", "GroundNode", "build_vehicle_mbd",
           "mode_cutoff_hz", "STEPS_PER_PERIOD", "DEFAULT_CUTOFF_HZ"]
TABLE_6_2 = ("U3", "UR3")                       # velocity step (U3 = 0)
TABLE_6_3 = ("U3", "UR3")                       # bump step (U3 prescribed)
@dataclass
class GroundNode:
    """A ground node's body and its six coordinate constraints (U1..UR3, global axes)."""

    name: str
    corner: str
    body: int
    node: int
    xyz: np.ndarray
    constraints: tuple[int, ...]
    held: tuple[str, ...] = ()           # DOFs the suspension holds: never pinned (set_ground)


@dataclass
class VehicleMBD:
    """The assembled multibody vehicle and what a manoeuvre needs to drive and read it."""

    SC: Any                              # exudyn's SystemContainer and MainSystem (Any:
    mbs: Any                             # exudyn is untyped)
    options: MBDOptions
    fe: VehicleModel
    layout: Layout
    reduction: ChassisReduction | None
    chassis: object                      # FlexibleChassis, or None for a rigid chassis
    chassis_body: int                    # the FFRF object or the rigid chassis body
    chassis_node: int                    # the floating-frame (or rigid-body) node
    origin: np.ndarray                   # chassis frame origin: its centre of mass (m)
    chassis_mass: float
    bodies: dict[str, tuple[int, int]]   # name -> (object, node)
    mounts: dict[str, object]
    connectors: dict[str, MappedConnector]
    ground: dict[str, GroundNode]
    drive: object = None                 # coordinate constraint on the chassis frame x
    steer_hold: object = None            # rack travel held (STEER NODE U1 = 0)
    steer_hold_marker: int | None = None  # its chassis marker (the axes of its force)
    corners: tuple[str, ...] = ()
    user: dict = field(default_factory=dict)  # mutable state read by the user functions
    occupants: dict[str, OccupantBody] = field(default_factory=dict)   # driver, engine
    spring_preload: dict[str, float] = field(default_factory=dict)     # corner -> tension, N

    @property
    def occupant_mass(self) -> float:
        return float(sum(o.mass for o in self.occupants.values()))

    @property
    def total_mass(self) -> float:
        """Chassis + suspension bodies + occupants (kg)."""
        return (self.chassis_mass + sum(b.mass for b in self.layout.bodies.values())
                + self.occupant_mass)

    def centre_of_mass(self) -> np.ndarray:
        """Reference centre of mass of the whole vehicle (chassis + suspension bodies +
        occupants)."""
        parts = list(self.layout.bodies.values()) + list(self.occupants.values())
        m = [self.chassis_mass] + [b.mass for b in parts]
        x = [self.origin] + [b.com for b in parts]
        return np.average(np.array(x), axis=0, weights=np.array(m))

    def set_ground(self, pinned, corners=None) -> None:
        """Pin the named ground DOFs (``TABLE_6_1`` ...) and release the others; a DOF the
        corner's suspension already holds (``GroundNode.held``, :func:`ground_dofs_held`) is
        never pinned."""
        pinned = set(pinned)
        for corner, g in self.ground.items():
            if corners is not None and corner not in corners:
                continue
            for name, item in zip(DOF_NAMES, g.constraints):
                self.mbs.SetObjectParameter(item, "activeConnector",
                                            name in pinned and name not in g.held)

    def set_steering_held(self, held: bool) -> None:
        if self.steer_hold is not None:
            self.mbs.SetObjectParameter(self.steer_hold, "activeConnector", bool(held))

    def set_drive(self, active: bool) -> None:
        if self.drive is not None:
            self.mbs.SetObjectParameter(self.drive, "activeConnector", bool(active))

    def spring(self, corner: str) -> MappedConnector:
        return self.connectors[f"{corner}.SPRING"]

    def tyre(self, corner: str) -> MappedConnector:
        return self.connectors[f"{corner}.TYRE"]


def _shift(reduction: ChassisReduction, origin: np.ndarray) -> ChassisReduction:
    """The same reduction with mesh coordinates relative to ``origin`` (frame origin)."""
    cm = reduction.condensed
    return replace(reduction, condensed=replace(cm, xyz=cm.xyz - origin))


def constrained_pickups(layout: Layout) -> tuple[str, ...]:
    """Chassis nodes where a connector constrains motion (a joint): the Craig-Bampton
    interface. A pickup that only carries a spring-damper (the spring's chassis end) takes a
    soft force the fixed-interface and inertia-relief modes represent well enough, and each
    interface node costs three modes."""
    out = []
    for c in layout.connectors:
        if c.name in layout.merged or not any(c.type.constrained_mask):
            continue
        for node in (c.node_a, c.node_b):
            if layout.owner[node] == CHASSIS:
                out.append(layout.anchor(node))
    return tuple(dict.fromkeys(out))


def interface_nodes(layout: Layout, occupants: Occupants, options: MBDOptions) -> tuple[str, ...]:
    """The Craig-Bampton interface nodes: the constrained pickups (every pickup with
    ``all_pickups``, and then also the engine's mount nodes) and, with ``occupant_interface``
    ``"nodes"``, the driver's coupling nodes."""
    choice = options.occupant_interface
    if choice not in OCCUPANT_INTERFACES:
        raise InputError(f"occupant_interface must be one of {', '.join(OCCUPANT_INTERFACES)}, "
                         f"got {choice!r}", field="occupant_interface")
    pickups = layout.anchors() if options.all_pickups else constrained_pickups(layout)
    extra = occupant_interface_nodes(occupants, coupling=choice == "nodes",
                                     mounts=options.all_pickups)
    return tuple(dict.fromkeys(tuple(pickups) + extra))


def rotational_pickups(layout: Layout) -> tuple[str, ...]:
    """Chassis nodes whose connector constrains rotations (a rigid marker there)."""
    out = []
    for c in layout.connectors:
        if c.name in layout.merged or c.name in layout.elastic_roots:
            continue
        for node in (c.node_a, c.node_b):
            if layout.owner[node] == CHASSIS and any(c.type.constrained_mask[3:]):
                out.append(layout.anchor(node))
    return tuple(dict.fromkeys(out))


def build_vehicle_mbd(source: Vehicle | VehicleModel, options: MBDOptions = MBDOptions(),
                      progress=None) -> VehicleMBD:
    """The multibody vehicle built from the FE vehicle model ``source`` (``assembly/vehicle.py``:
    its bodies' masses, its connectors and its bare chassis, which is reduced here); a
    :class:`Vehicle` is assembled first with ``options.mesh`` and ``options.occupants``.
    ``progress(stage, done, total)``: called as each stage of
    ``mbd.build_progress.BUILD_STAGES`` starts and once at the end (:class:`BuildProgress`)."""
    stages = BuildProgress(progress)
    stages("FE vehicle assembly")
    import exudyn as exu
    import exudyn.itemInterface as eii
    from exudyn.rigidBodyUtilities import RigidBodyInertia

    fe = source if isinstance(source, VehicleModel) else build_vehicle_model(
        source, mesh=options.mesh, occupants=options.occupants)
    vehicle = fe.vehicle
    if bool(fe.occupants) != bool(options.occupants and len(vehicle.occupants)):
        raise ValueError("the FE vehicle model's occupants differ from MBDOptions.occupants")
    layout = suspension_layout(fe)
    frame = fe.bare_chassis.model
    anchor_off_frame_pickups(layout, fe.suspension,    # tied pickups: on their frame node
                             lambda n: frame.xyz[frame.node(n)])
    if options.suspension_mass_scale != 1.0:
        k = float(options.suspension_mass_scale)
        layout.bodies = {n: replace(b, mass=b.mass * k, inertia=b.inertia * k)
                         for n, b in layout.bodies.items()}
    if len(layout.ground_nodes) == 0:
        raise InputError("the suspension has no ground nodes (tyres): nothing to stand on",
                         field="corners")
    SC = exu.SystemContainer()
    mbs = SC.AddSystem()
    gravity = list(map(float, options.gravity))
    chassis_fe = fe.bare_chassis.model
    stages("occupants")
    occupants = checked_occupants(vehicle, options.occupants, chassis_fe.index)
    reduction, flexible = None, None
    if options.rigid_chassis:
        stages("condensation")
        cm = condense_rotations(chassis_fe)
        m = cm.M.diagonal().reshape(-1, 3)[:, 0]
        origin = cm.centre_of_mass()
        r = cm.xyz - origin
        J = np.einsum("n,nij->ij", m, (r * r).sum(1)[:, None, None] * np.eye(3)
                      - np.einsum("ni,nj->nij", r, r))
        mass = float(m.sum())
        stages("exudyn assembly")
        d = mbs.CreateRigidBody(referencePosition=list(origin), gravity=gravity,
                                inertia=RigidBodyInertia(mass=mass, inertiaTensor=J,
                                                         inertiaTensorAtCOM=True),
                                nodeType=exu.NodeType.RotationEulerParameters, returnDict=True)
        body, node = d["bodyNumber"], d["nodeNumber"]
        chassis_mount = RigidMount(mbs, CHASSIS, body, origin, node)
    else:
        pickups = interface_nodes(layout, occupants, options)
        try:
            # every pickup an interface: the engine's mounts carry markers too, and their
            # and the rotational markers' force patterns make the basis statically complete
            rotational = rotational_pickups(layout) + (tuple(
                m.node for o in occupants for m in o.mounts) if options.all_pickups else ())
            reduction = cached_vehicle_reduction(
                chassis_fe, pickups, tuple(dict.fromkeys(rotational)), options.n_modes,
                options.marker_rings, coupling_load_patterns(occupants,
                                                             options.occupant_interface),
                cutoff_hz=None if options.n_modes is not None else (
                    options.mode_cutoff_hz or DEFAULT_CUTOFF_HZ),
                use_cache=options.cache, marker_forces=options.all_pickups, progress=stages)
        except (ValueError, KeyError) as exc:   # rotary inertia, collinear pickups, ...
            if isinstance(exc, InputError):
                raise
            raise InputError(f"the chassis cannot be reduced for the multibody model: {exc}",
                             field="chassis") from None
        stages("exudyn assembly")
        origin = reduction.condensed.centre_of_mass()
        mass = reduction.condensed.total_mass()
        flexible = add_flexible_chassis(mbs, _shift(reduction, origin), gravity=gravity,
                                        position=origin,
                                        stiffness_damping=options.chassis_damping)
        body, node = flexible.object_number, flexible.rigid_node
        chassis_mount = FlexibleMount(mbs, flexible, origin, options.marker_rings)

    mounts: dict[str, object] = {CHASSIS: chassis_mount}
    bodies = {}
    for name, b in layout.bodies.items():
        d = mbs.CreateRigidBody(referencePosition=list(b.com), gravity=gravity,
                                inertia=RigidBodyInertia(mass=b.mass, inertiaTensor=b.inertia,
                                                         inertiaTensorAtCOM=True),
                                nodeType=exu.NodeType.RotationRxyz, returnDict=True, name=name)
        bodies[name] = (d["bodyNumber"], d["nodeNumber"])
        mounts[name] = RigidMount(mbs, name, d["bodyNumber"], b.com, d["nodeNumber"])

    positions = {n: chassis_fe.xyz[chassis_fe.node(n)] for o in occupants for n in o.nodes}
    placed = add_occupants(mbs, occupants, chassis_mount, positions, gravity)

    ground_node = mbs.AddNode(eii.NodePointGround())
    ground_coord = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=ground_node, coordinate=0))
    vm = VehicleMBD(SC, mbs, options, fe, layout, reduction, flexible, body, node, origin, mass,
                    bodies, mounts, {}, {}, corners=tuple(c.name for c in fe.suspension.corners),
                    occupants=placed)
    vm.user.update({"bump": None, "drive": None, "release": None})
    for g in layout.ground_nodes:
        vm.ground[g.removeprefix("GROUND-")] = _ground_node(vm, g, ground_coord)
        mounts[g] = RigidMount(mbs, g, vm.ground[g.removeprefix("GROUND-")].body,
                               layout.xyz[g])

    for c in layout.connectors:
        if c.name in layout.merged:
            continue
        a, b = layout.owner[c.node_a], layout.owner[c.node_b]
        node_a, node_b = layout.anchor(c.node_a), layout.anchor(c.node_b)
        if a == b:
            raise InputError(f"connector {c.name} joins two nodes of the same body {a}",
                             field=c.name)
        if c.name in layout.elastic_roots:
            mc = add_elastic_root(mbs, replace_nodes(c, node_a, node_b),
                                  layout.elastic_roots[c.name], mounts[a], mounts[b],
                                  layout.xyz[c.node_b])
        else:
            mc = add_connector(mbs, replace_nodes(c, node_a, node_b), mounts[a], mounts[b],
                               layout.xyz[c.node_a], layout.xyz[c.node_b])
        vm.connectors[c.name] = mc
    for corner, g in vm.ground.items():
        g.held = ground_dofs_held(layout, corner)

    if options.occupant_preload and len(occupants):
        vm.spring_preload = occupant_spring_preload(fe, gravity)
        for corner, tension in vm.spring_preload.items():
            mbs.SetObjectParameter(vm.spring(corner).spring, "force", tension)
    if vm.chassis is not None:
        check_locked_marker_pairs(vm)
    _add_drive(vm, ground_coord)
    _add_steer_hold(vm)
    mbs.Assemble()
    stages.finish()
    return vm


def replace_nodes(c, node_a: str, node_b: str):
    """The connector with its ends renamed to the nodes the markers sit on (a merged
    connector node is known by the node it was merged with)."""
    if (node_a, node_b) == (c.node_a, c.node_b):
        return c
    return replace(c, node_a=node_a, node_b=node_b)


def _ground_node(vm: VehicleMBD, name: str, ground_coord: int) -> GroundNode:
    """A ground node: a tiny body at GROUND-xx with its six DOFs on coordinate constraints
    (all pinned at first); U3's offset follows ``vm.user['bump']`` (a function of corner, t)."""
    import exudyn as exu
    import exudyn.itemInterface as eii
    from exudyn.rigidBodyUtilities import RigidBodyInertia

    mbs = vm.mbs
    xyz = vm.layout.xyz[name]
    corner = name.removeprefix("GROUND-")
    d = mbs.CreateRigidBody(referencePosition=list(xyz), gravity=[0.0, 0.0, 0.0],
                            inertia=RigidBodyInertia(mass=GROUND_NODE_MASS,
                                                     inertiaTensor=GROUND_NODE_INERTIA * np.eye(3),
                                                     inertiaTensorAtCOM=True),
                            nodeType=exu.NodeType.RotationRxyz, returnDict=True, name=name)
    items = []
    for k in range(6):
        mk = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=d["nodeNumber"], coordinate=k))
        kwargs = {}
        if k == 2:
            user = vm.user

            def offset(mbs, t, itemNumber, lOffset, corner=corner):
                bump = user["bump"]
                return 0.0 if bump is None else bump(corner, t)
            kwargs["offsetUserFunction"] = offset
        items.append(mbs.AddObject(eii.ObjectConnectorCoordinate(
            markerNumbers=[ground_coord, mk], offset=0.0,
            **kwargs)))
    user = vm.user

    def release(mbs, t, load, corner=corner):
        f = user.get("release")
        return [0.0, 0.0, 0.0] if f is None else list(f(corner, t))
    # the settle's in-plane reactions, let go gradually when U1/U2 are released (settle.py);
    # while the ground node is pinned its pins simply carry this load
    marker = mbs.AddMarker(eii.MarkerNodePosition(nodeNumber=d["nodeNumber"]))
    mbs.AddLoad(eii.LoadForceVector(markerNumber=marker, loadVector=[0.0, 0.0, 0.0],
                                    loadVectorUserFunction=release))
    return GroundNode(name, corner, d["bodyNumber"], d["nodeNumber"], xyz, tuple(items))


def _add_drive(vm: VehicleMBD, ground_coord: int) -> None:
    """The chassis speed (Table 6.2, CHASSIS V1): the frame's x coordinate follows
    ``vm.user['drive'](t)`` (a displacement, m); off until a manoeuvre switches it on."""
    import exudyn.itemInterface as eii

    mbs, user = vm.mbs, vm.user
    mx = mbs.AddMarker(eii.MarkerNodeCoordinate(nodeNumber=vm.chassis_node, coordinate=0))

    def offset(mbs, t, itemNumber, lOffset):
        drive = user["drive"]
        return 0.0 if drive is None else drive(t)
    vm.drive = mbs.AddObject(eii.ObjectConnectorCoordinate(
        markerNumbers=[ground_coord, mx], offsetUserFunction=offset, activeConnector=False))


def _add_steer_hold(vm: VehicleMBD) -> None:
    """STEER NODE U1 = 0 (Tables 6.1, 6.2): the rack's travel held against the chassis at the
    middle between its TRANSLATOR mounts (a rigid marker on both mounts' neighbourhoods), so the
    hold is as symmetric as the car; held at one mount, the chassis's lateral stretch between
    the mounts would steer the wheels."""
    import exudyn.itemInterface as eii

    mounts = [mc for mc in vm.connectors.values()
              if mc.connector.type.name == "TRANSLATOR"
              and vm.layout.owner[mc.connector.node_a] == CHASSIS
              and vm.layout.owner[mc.connector.node_b] == "RACK"]
    if not mounts:
        return
    c = mounts[0].connector
    x = np.mean([vm.layout.xyz[mc.connector.node_b] for mc in mounts], axis=0)
    nodes = tuple(vm.layout.anchor(mc.connector.node_a) for mc in mounts)
    m0 = vm.mounts[CHASSIS].rigid_marker(nodes if vm.chassis is not None else nodes[0], x,
                                         c.frame)
    m1 = vm.mounts["RACK"].rigid_marker(c.node_b, x, c.frame)
    vm.steer_hold = vm.mbs.AddObject(eii.ObjectJointGeneric(
        markerNumbers=[m0, m1], constrainedAxes=[1, 0, 0, 0, 0, 0], activeConnector=False))
    vm.steer_hold_marker = m0
