"""Time histories of the multibody vehicle, recorded by exudyn sensors (C++, every output
period) and collected after each solver chunk (exudyn keeps one chunk's samples per solve).

Channels (SI, SAE axes, as the thesis plots them in Figs. 6.4-6.11):

- ``spring_dl`` (corner): spring length minus its initial length (extension positive, CU1);
- ``spring_force`` (corner): spring-damper force, tension positive;
- ``tyre_dl`` (corner): the tyre connector's U1, the ground node's travel along the kingpin
  axis in the upright's frame (positive: the tyre extends);
- ``tyre_force`` (corner): the tyre behaviour's force along U1 on the ground node;
- ``ground_u`` (corner, axis): ground node displacements;
- ``wheel_v`` (corner, axis): wheel-centre velocities;
- ``chassis_x``, ``chassis_v`` (axis): the chassis frame origin (its centre of mass)
  displacement and velocity; ``chassis_rot`` (3x3) its rotation;
- ``chassis_a``, ``chassis_omega``, ``chassis_alpha`` (axis): the floating frame's linear
  acceleration, angular velocity and angular acceleration, global axes, exudyn's own node
  outputs (``Acceleration``, ``AngularVelocity``, ``AngularAcceleration``: the solver's
  accelerations, not differentiated velocities);
- ``modal_q`` (mode): the FFRF body's modal coordinates (the generic ODE2 node of
  ``ObjectFFRFreducedOrder``; the elastic field is the basis times them, ``mbd/flexible.py``);
- ``node_u`` (node, axis): displacements of chassis nodes (bulkheads, pickups);
- ``node_e`` (node, axis): their elastic part in the chassis frame (``DisplacementLocal``);
- ``drive`` the speed drive's force on the chassis frame's x coordinate (:func:`drive_force`);
- ``joint_raw`` per connector at a pickup: the raw force output, turned into the force on the
  chassis in global axes by :func:`pickup_forces`, and the torque of every connector whose
  chassis marker is rigid (a joint constraining rotations, a rigid-body spring-damper) into
  the moment on the chassis at the pickup node by :func:`pickup_moments`;
- ``occupant_*`` per attachment of an occupant (the driver's coupling, each engine mount): the
  joint's or mount's force and torque and its chassis marker's rotation, turned into the force
  and moment on the chassis (global axes) at the coupling centre or the mount node by
  :func:`occupant_loads`.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..mbd.bodies import CHASSIS
from ..mbd.connectors import force_on_b
from ..mbd.joint_loads import DRIVE_SIGN, DYNAMIC_JOINT_SIGN, torque_on_marker1
from ..mbd.vehicle import VehicleMBD

__all__ = ["DRIVE_SIGN", "DYNAMIC_JOINT_SIGN", "Recorder", "attach_recorder", "pickup_forces",
           "pickup_moments", "occupant_loads", "drive_force", "pickup_forces_now"]


@dataclass
class Channel:
    name: str
    sensor: int
    key: tuple = ()


@dataclass
class Recorder:
    """Sensors on a :class:`VehicleMBD` and the samples collected so far."""

    vm: VehicleMBD
    nodes: tuple[str, ...]
    channels: list[Channel] = field(default_factory=list)
    time: list = field(default_factory=list)
    data: dict = field(default_factory=dict)
    pickup_connectors: dict = field(default_factory=dict)
    attachments: dict = field(default_factory=dict)   # "occupant:place" -> (occupant, item, node)
    rigid_pickups: set = field(default_factory=set)   # a connector's chassis marker is rigid

    def add(self, name, sensor, key=()):
        self.channels.append(Channel(name, sensor, key))
        self.data[(name, key)] = []

    def collect(self, skip_first: bool) -> None:
        """Append the samples of the last solve (the first row repeats the previous end)."""
        mbs = self.vm.mbs
        first = 1 if skip_first else 0
        t = None
        for ch in self.channels:
            d = np.asarray(mbs.GetSensorStoredData(ch.sensor))
            if d.ndim == 1:
                d = d[None]
            if t is None:
                t = d[first:, 0]
            self.data[(ch.name, ch.key)].append(d[first:, 1:])
        if t is not None:
            self.time.append(t)

    def array(self, name, key=()):
        parts = self.data[(name, key)]
        return np.concatenate(parts) if parts else np.zeros((0, 0))

    def times(self) -> np.ndarray:
        return np.concatenate(self.time) if self.time else np.zeros(0)


def attach_recorder(vm: VehicleMBD, nodes) -> Recorder:
    """Sensors for every channel of the module docstring on ``nodes`` (chassis node names)."""
    import exudyn as exu
    import exudyn.itemInterface as eii

    out = exu.OutputVariableType
    mbs = vm.mbs
    rec = Recorder(vm, tuple(nodes))

    def sensor(item):
        return mbs.AddSensor(item)

    def obj(o, var):
        return sensor(eii.SensorObject(objectNumber=o, outputVariableType=var, storeInternal=True,
                                       writeToFile=False))

    for c in vm.corners:
        rec.add("spring_len", obj(vm.spring(c).spring, out.Distance), (c,))
        # exudyn's Force of a spring-damper is a vector: tension times the unit vector of its
        # Displacement (marker 0 -> 1), recorded with it (manoeuvres/records.py takes the tension)
        rec.add("spring_force", obj(vm.spring(c).spring, out.Force), (c,))
        rec.add("spring_vec", obj(vm.spring(c).spring, out.Displacement), (c,))
        rec.add("tyre_d", obj(vm.tyre(c).spring, out.DisplacementLocal), (c,))
        rec.add("tyre_f", obj(vm.tyre(c).spring, out.ForceLocal), (c,))
        g = vm.ground[c]
        rec.add("ground_u", sensor(eii.SensorNode(nodeNumber=g.node,
                                                  outputVariableType=out.Displacement,
                                                  storeInternal=True, writeToFile=False)), (c,))
        body, _ = vm.bodies[f"{c}.UPRIGHT"]
        com = vm.layout.bodies[f"{c}.UPRIGHT"].com
        wc = vm.layout.xyz[c] - com
        rec.add("wheel_v", sensor(eii.SensorBody(bodyNumber=body, localPosition=list(wc),
                                                 outputVariableType=out.Velocity,
                                                 storeInternal=True, writeToFile=False)), (c,))
    for var, name in ((out.Displacement, "chassis_x"), (out.Velocity, "chassis_v"),
                      (out.RotationMatrix, "chassis_rot"), (out.Acceleration, "chassis_a"),
                      (out.AngularVelocity, "chassis_omega"),
                      (out.AngularAcceleration, "chassis_alpha")):
        rec.add(name, sensor(eii.SensorNode(nodeNumber=vm.chassis_node, outputVariableType=var,
                                            storeInternal=True, writeToFile=False)))
    if vm.chassis is not None:
        for n in rec.nodes:
            i = vm.chassis.mesh_node(n)
            for var, name in ((out.Displacement, "node_u"), (out.DisplacementLocal, "node_e")):
                rec.add(name, sensor(eii.SensorSuperElement(
                    bodyNumber=vm.chassis.object_number, meshNodeNumber=i, outputVariableType=var,
                    storeInternal=True, writeToFile=False)), (n,))
        rec.add("modal_q", sensor(eii.SensorNode(nodeNumber=vm.chassis.modal_node,
                                                 outputVariableType=out.Coordinates,
                                                 storeInternal=True, writeToFile=False)))
    for name, ob in vm.occupants.items():
        items = ([(f"{name}:coupling", ob.joint, ob.markers["chassis"], None)]
                 if ob.joint is not None else
                 [(f"{name}:{m.node}", spring, ob.markers[m.node][0], m.node)
                  for m, spring in zip(ob.occupant.mounts, ob.springs)])
        for key, item, marker, node in items:
            rec.attachments[key] = (name, item, node)
            rec.add("occupant_force", obj(item, out.ForceLocal), (key,))
            rec.add("occupant_torque", obj(item, out.TorqueLocal), (key,))
            rec.add("occupant_frame", sensor(eii.SensorMarker(
                markerNumber=marker, outputVariableType=out.RotationMatrix, storeInternal=True,
                writeToFile=False)), (key,))
            if node is None:          # the joint's torque needs its marker 1's axes too
                rec.add("occupant_frame1", sensor(eii.SensorMarker(
                    markerNumber=ob.markers["body"], outputVariableType=out.RotationMatrix,
                    storeInternal=True, writeToFile=False)), (key,))
    if vm.steer_hold is not None:
        rec.add("steer_hold", obj(vm.steer_hold, out.ForceLocal))
        if vm.steer_hold_marker is not None:     # its force's axes, with the elastic rotation
            rec.add("steer_hold_frame", sensor(eii.SensorMarker(
                markerNumber=vm.steer_hold_marker, outputVariableType=out.RotationMatrix,
                storeInternal=True, writeToFile=False)))
    if vm.drive is not None:
        rec.add("drive", obj(vm.drive, out.Force))
    for name, mc in vm.connectors.items():
        own = vm.layout.connector(name)                # its FE end nodes
        a, b = vm.layout.owner[own.node_a], vm.layout.owner[own.node_b]
        if CHASSIS not in (a, b):
            continue
        side = "a" if a == CHASSIS else "b"
        pickup = vm.layout.pickup(own.node_a if side == "a" else own.node_b)
        rec.pickup_connectors.setdefault(pickup, []).append((name, side))
        arm = joint_point(vm, mc) - vm.layout.xyz[own.node_a]
        if mc.kind != "spring" and (mc.kind != "spherical" or mc.spring is not None
                                    or (side == "a" and np.linalg.norm(arm) > 1e-9)):
            rec.rigid_pickups.add(pickup)
        if mc.kind == "spring":
            rec.add("joint_spring", obj(mc.spring, out.Force), (name,))
            continue
        var = out.Force if mc.kind == "spherical" else out.ForceLocal
        rec.add("joint_constraint", obj(mc.constraint, var), (name,))
        if "marker0" in mc.extra:
            rec.add("joint_frame", sensor(eii.SensorMarker(
                markerNumber=mc.extra["marker0"], outputVariableType=out.RotationMatrix,
                storeInternal=True, writeToFile=False)), (name,))
            rec.add("joint_torque", obj(mc.constraint, out.TorqueLocal), (name,))
            if "marker1" in mc.extra:
                rec.add("joint_frame1", sensor(eii.SensorMarker(
                    markerNumber=mc.extra["marker1"], outputVariableType=out.RotationMatrix,
                    storeInternal=True, writeToFile=False)), (name,))
        if mc.spring is not None:
            rec.add("joint_behaviour", obj(mc.spring, out.ForceLocal), (name,))
            rec.add("joint_behaviour_torque", obj(mc.spring, out.TorqueLocal), (name,))
    return rec


def pickup_forces(rec: Recorder) -> dict[str, np.ndarray]:
    """Force on the chassis (N, global SAE axes) at every pickup, (time, 3): the sum of the
    connectors acting there (joint reaction plus the behaviour's spring force).

    Joint outputs are the force on marker 1 (global for the spherical joint, marker 0's axes
    for the generic joint); the rigid-body spring-damper gives the force on marker 0 in marker 0's
    axes; the spring-damper tension times the unit vector marker 0 -> marker 1, i.e. the force on
    marker 0 (``mbd/connectors.py``). Marker 0's axes are the chassis rotation times the
    marker's own rotation (recorded), which includes the elastic rotation at the pickup."""
    vm = rec.vm
    n = len(rec.times())
    R = rec.array("chassis_rot").reshape(n, 3, 3)
    out = {}
    for pickup, items in rec.pickup_connectors.items():
        total = np.zeros((n, 3))
        for name, side in items:
            mc = vm.connectors[name]
            frame = None
            if ("joint_frame", (name,)) in rec.data:          # marker 0's own rotation
                frame = rec.array("joint_frame", (name,)).reshape(n, 3, 3)
            elif side == "a":
                frame = R @ mc.connector.frame
            if mc.kind == "spring":
                f0 = rec.array("joint_spring", (name,))          # force on marker 0
                total += f0 if side == "a" else -f0
                continue
            f1 = DYNAMIC_JOINT_SIGN * rec.array("joint_constraint", (name,))  # on marker 1
            if mc.kind in ("generic", "root"):
                f1 = np.einsum("nij,nj->ni", frame, f1)
            total += -f1 if side == "a" else f1
            if (name,) in [ch.key for ch in rec.channels if ch.name == "joint_behaviour"]:
                f0 = np.einsum("nij,nj->ni", frame, rec.array("joint_behaviour", (name,)))
                total += f0 if side == "a" else -f0
        out[pickup] = total
    # the hold's force in its chassis marker's axes: recorded, so with the chassis's elastic
    # rotation there (the floating frame's alone misdirects a steering force of ~200 N by
    # ~1e-3 rad: 0.2 N of unbalance in the skidpad, 2e-4 of its largest pickup load)
    hold_frame = (rec.array("steer_hold_frame").reshape(n, 3, 3)
                  if ("steer_hold_frame", ()) in rec.data else R @ _steer_frame(vm))
    for mount, share in _steer_hold_shares(vm):
        f1 = DYNAMIC_JOINT_SIGN * rec.array("steer_hold")       # force on the rack (marker 1)
        out[mount] = out[mount] - share * np.einsum("nij,nj->ni", hold_frame, f1)
    return out


def _frame(rec: Recorder, name: str, mc, side: str, R: np.ndarray) -> np.ndarray:
    """Marker 0's axes (n, 3, 3) of connector ``name``: recorded, or the chassis rotation
    times the connector frame (a spherical joint's behaviour)."""
    n = len(R)
    if ("joint_frame", (name,)) in rec.data:
        return rec.array("joint_frame", (name,)).reshape(n, 3, 3)
    return R @ mc.connector.frame if side == "a" else np.broadcast_to(mc.connector.frame,
                                                                       (n, 3, 3))


def pickup_moments(rec: Recorder) -> dict[str, np.ndarray]:
    """Moment on the chassis (N m, global axes) about every pickup node, (time, 3), where a
    connector's chassis marker is rigid (a joint constraining rotations, a rigid-body
    spring-damper): the joint's torque (``joint_loads.torque_on_marker1`` from its
    multipliers and both markers' axes; minus it on a chassis marker 0), the behaviour's
    torque (on marker 0), and the moment of the connector's force about the pickup node
    when the markers sit away from it (both sit at node b). Pickups where every connector
    is a point force are left out (their moment is zero)."""
    vm = rec.vm
    n = len(rec.times())
    R = rec.array("chassis_rot").reshape(n, 3, 3)
    out = {}
    for pickup, items in rec.pickup_connectors.items():
        total, rigid = np.zeros((n, 3)), False
        for name, side in items:
            mc = vm.connectors[name]
            sign = -1.0 if side == "a" else 1.0
            frame = _frame(rec, name, mc, side, R)
            if ("joint_torque", (name,)) in rec.data:
                rigid = True
                frame1 = (rec.array("joint_frame1", (name,)).reshape(n, 3, 3)
                          if ("joint_frame1", (name,)) in rec.data else frame)
                total += sign * torque_on_marker1(rec.array("joint_torque", (name,)),
                                                  _joint_mask(mc), frame, frame1)
            if ("joint_behaviour_torque", (name,)) in rec.data:
                rigid = True
                total -= sign * np.einsum("nij,nj->ni", frame,
                                          rec.array("joint_behaviour_torque", (name,)))
        if rigid:
            out[pickup] = total
    for pickup, items in rec.pickup_connectors.items():
        for name, side in items:
            c = vm.layout.connector(name)
            if side != "a" or vm.connectors[name].kind == "spring":
                continue
            arm = joint_point(vm, vm.connectors[name]) - vm.layout.xyz[c.node_a]
            if np.linalg.norm(arm) > 1e-9:
                share = _connector_force(rec, name, side, R)
                out[pickup] = out.get(pickup, np.zeros((n, 3))) + np.cross(arm, share)
    return out


def joint_point(vm: VehicleMBD, mc) -> np.ndarray:
    """Where a connector's markers sit (m): node b (``connectors.add_connector``)."""
    return vm.layout.xyz[vm.layout.connector(mc.connector.name).node_b]


def _joint_mask(mc) -> list[int]:
    """The ``constrainedAxes`` of a connector's ``ObjectJointGeneric`` (mbd/connectors.py)."""
    if mc.kind == "root":
        return [0, 1, 1, 0, 0, 0]
    return list(mc.connector.type.constrained_mask)


def _connector_force(rec: Recorder, name: str, side: str, R: np.ndarray) -> np.ndarray:
    """Force (n, 3) of one connector on the chassis, global axes (as in pickup_forces)."""
    mc = rec.vm.connectors[name]
    frame = _frame(rec, name, mc, side, R)
    f1 = DYNAMIC_JOINT_SIGN * rec.array("joint_constraint", (name,))
    if mc.kind in ("generic", "root"):
        f1 = np.einsum("nij,nj->ni", frame, f1)
    total = -f1 if side == "a" else f1
    if ("joint_behaviour", (name,)) in rec.data:
        f0 = np.einsum("nij,nj->ni", frame, rec.array("joint_behaviour", (name,)))
        total = total + (f0 if side == "a" else -f0)
    return total


def occupant_loads(rec: Recorder) -> dict[str, np.ndarray]:
    """Force and moment (time, 6: fx, fy, fz, mx, my, mz; N, N m, global axes) each occupant
    attachment puts on the chassis: the driver's coupling joint (six axes) at the coupling
    centre, minus its load on the occupant's marker 1 (``mbd/joint_loads.py``); each engine
    mount's rigid-body spring-damper at its node (the load on the chassis's marker 0, in
    marker 0's axes). Keys ``occupant:coupling`` and ``occupant:NODE``."""
    n = len(rec.times())
    out = {}
    for key, (_, _, node) in rec.attachments.items():
        frame = rec.array("occupant_frame", (key,)).reshape(n, 3, 3)
        f = np.einsum("nij,nj->ni", frame, rec.array("occupant_force", (key,)))
        if node is None:              # the joint: its loads on marker 1, minus them on 0
            f = -DYNAMIC_JOINT_SIGN * f
            m = -torque_on_marker1(rec.array("occupant_torque", (key,)), [1] * 6, frame,
                                   rec.array("occupant_frame1", (key,)).reshape(n, 3, 3))
        else:
            m = np.einsum("nij,nj->ni", frame, rec.array("occupant_torque", (key,)))
        out[key] = np.hstack([f, m])
    return out


def drive_force(rec: Recorder) -> np.ndarray:
    """(time,) the speed drive's force (N) on the chassis frame along global x (zero while
    it is off): a generalized force on the frame's translation, i.e. a mass-proportional load
    on the chassis (the frame origin is its centre of mass)."""
    n = len(rec.times())
    if ("drive", ()) not in rec.data:
        return np.zeros(n)
    return DRIVE_SIGN * rec.array("drive")[:, 0]


def _steer_frame(vm) -> np.ndarray:
    mounts = [mc for mc in vm.connectors.values() if mc.connector.type.name == "TRANSLATOR"
              and vm.layout.owner[mc.connector.node_b] == "RACK"]
    return mounts[0].connector.frame


def _steer_hold_shares(vm):
    """The steering hold acts between the rack and a chassis marker spread evenly over both
    rack mounts (vehicle._add_steer_hold): half its force to each mount."""
    if vm.steer_hold is None:
        return []
    mounts = [vm.layout.pickup(vm.layout.connector(mc.connector.name).node_a)
              for mc in vm.connectors.values()
              if mc.connector.type.name == "TRANSLATOR"
              and vm.layout.owner[mc.connector.node_b] == "RACK"]
    return [(m, 1.0 / len(mounts)) for m in mounts]


def pickup_forces_now(vm: VehicleMBD) -> dict[str, np.ndarray]:
    """Force on the chassis (N, global) at every pickup in the current state (the same sums as
    :func:`pickup_forces`, read directly from the items) after a *static* solve (the settle):
    ``connectors.force_on_b`` reads joints with the static solver's sign
    (``DYNAMIC_JOINT_SIGN``)."""
    import exudyn as exu

    R = np.asarray(vm.mbs.GetNodeOutput(vm.chassis_node, exu.OutputVariableType.RotationMatrix))
    R = R.reshape(3, 3)
    out: dict[str, np.ndarray] = {}
    for mc in vm.connectors.values():
        c = vm.layout.connector(mc.connector.name)
        a, b = vm.layout.owner[c.node_a], vm.layout.owner[c.node_b]
        if CHASSIS not in (a, b):
            continue
        if a == CHASSIS:
            f = -force_on_b(vm.mbs, mc)
            pickup = vm.layout.pickup(c.node_a)
        else:
            f = force_on_b(vm.mbs, mc, None)
            pickup = vm.layout.pickup(c.node_b)
        out[pickup] = out.get(pickup, np.zeros(3)) + f
    if vm.steer_hold is not None and vm.mbs.GetObjectParameter(vm.steer_hold, "activeConnector"):
        f1 = np.asarray(vm.mbs.GetObjectOutput(vm.steer_hold, exu.OutputVariableType.ForceLocal))
        frame = (np.asarray(vm.mbs.GetMarkerOutput(vm.steer_hold_marker,
                                                   exu.OutputVariableType.RotationMatrix))
                 .reshape(3, 3) if vm.steer_hold_marker is not None else R @ _steer_frame(vm))
        for mount, share in _steer_hold_shares(vm):
            out[mount] = out[mount] - share * (frame @ f1)
    return out
