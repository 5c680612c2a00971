"""The standard histories every manoeuvre records (``manoeuvres/history.py``'s channels as an xarray
Dataset with units and descriptions), the events every run is checked for, and the peak pickup
loads of a time window."""

from __future__ import annotations

import numpy as np
import xarray as xr

from .contract import Event, RunRecord, Variable
from .history import drive_force, occupant_loads, pickup_forces, pickup_moments
from ..mbd.bodies import CHASSIS
from ..mbd.vehicle import VehicleMBD

AXES = ["x", "y", "z"]
LOAD_COMPONENTS = ["fx", "fy", "fz", "mx", "my", "mz"]


# --- the standard histories ----------------------------------------------------------------

def history_dataset(vm: VehicleMBD, record: RunRecord) -> xr.Dataset:
    """The standard histories of every manoeuvre (SI, SAE axes; ``manoeuvres/history.py``) and the
    manoeuvre's own variables, each with units and a description."""
    rec = record.recorder
    t = rec.times()
    n = len(t)
    corners = list(vm.corners)
    nodes = list(rec.nodes)

    def stack(name, keys, cols=None):
        if not len(keys):
            return np.zeros((n, 0) if cols is None else (n, 0, len(cols)))
        arrs = [rec.array(name, (k,)) for k in keys]
        arrs = [a if len(a) else np.zeros((n, 1 if cols is None else len(cols))) for a in arrs]
        if cols is None:
            return np.stack([a[:, 0] for a in arrs], axis=1)
        return np.stack([a[:, cols] for a in arrs], axis=1)

    L0 = np.array([vm.spring(c).connector.initial_length for c in corners])
    forces = pickup_forces(rec) if n else {}
    pickups = list(vm.layout.pickups())
    pf = (np.stack([forces.get(p, np.zeros((n, 3))) for p in pickups], axis=1) if n else
          np.zeros((0, len(pickups), 3)))
    moments = pickup_moments(rec) if n else {}
    pm = (np.stack([moments.get(p, np.zeros((n, 3))) for p in pickups], axis=1) if n else
          np.zeros((0, len(pickups), 3)))
    attachments = list(rec.attachments)
    loads = occupant_loads(rec) if n else {}
    ol = (np.stack([loads[k] for k in attachments], axis=1) if n and attachments else
          np.zeros((n, len(attachments), 6)))
    n_modes = vm.reduction.basis.n_modes if vm.chassis is not None else 0
    q = rec.array("modal_q") if n and vm.chassis is not None else np.zeros((n, n_modes))
    drawn, drawn_xyz, shapes = frame_mode_shapes(vm)

    def frame(name):
        return rec.array(name) if n else np.zeros((0, 3))
    R = rec.array("chassis_rot").reshape(n, 3, 3) if n else np.zeros((0, 3, 3))
    tc, tca, tn = ("time", "corner"), ("time", "corner", "axis"), ("time", "node", "axis")
    variables = {
        "spring_dl": Variable(tc, stack("spring_len", corners) - L0, "m",
                              "spring length minus initial length (extension +)"),
        "spring_force": Variable(tc, spring_tension(rec, corners, n), "N", "tension +"),
        "tyre_dl": Variable(tc, stack("tyre_d", corners, [0])[..., 0], "m",
                            "tyre connector U1 (ground node along the kingpin axis, upright "
                            "frame)"),
        "tyre_force": Variable(tc, stack("tyre_f", corners, [0])[..., 0], "N",
                               "tyre connector k U1 + c dU1/dt, tension +"),
        "ground_u": Variable(tca, stack("ground_u", corners, [0, 1, 2]), "m",
                             "ground node displacement, global axes"),
        "wheel_v": Variable(tca, stack("wheel_v", corners, [0, 1, 2]), "m/s",
                            "wheel centre velocity, global axes"),
        "chassis_x": Variable(("time", "axis"), rec.array("chassis_x") if n else
                              np.zeros((0, 3)), "m", "chassis frame origin (its centre of "
                              "mass) displacement, global axes"),
        "chassis_v": Variable(("time", "axis"), rec.array("chassis_v") if n else
                              np.zeros((0, 3)), "m/s", "chassis centre of mass velocity"),
        "chassis_rot": Variable(("time", "axis", "frame_axis"), R, "1",
                                "chassis frame rotation matrix (frame axes to global axes)"),
        "pitch": Variable(("time",), np.arcsin(np.clip(-R[:, 2, 0], -1, 1)), "rad",
                          "chassis frame pitch, nose up positive (rotation about +y, SAE)"),
        "roll": Variable(("time",), np.arctan2(R[:, 2, 1], R[:, 2, 2]), "rad",
                         "chassis frame roll, right side down positive (about +x, SAE)"),
        "node_u": Variable(tn, stack("node_u", nodes, [0, 1, 2]), "m",
                           "chassis node displacement, global axes"),
        "node_e": Variable(tn, stack("node_e", nodes, [0, 1, 2]), "m",
                           "elastic displacement in the chassis frame"),
        "pickup_force": Variable(("time", "pickup", "axis"), pf, "N",
                                 "force of the suspension on the chassis at each pickup, "
                                 "global axes"),
        "pickup_moment": Variable(("time", "pickup", "axis"), pm, "N m",
                                  "moment of the suspension on the chassis about each pickup "
                                  "node, global axes (nonzero only where a connector's chassis "
                                  "marker is rigid)"),
        "chassis_a": Variable(("time", "axis"), frame("chassis_a"), "m/s^2",
                              "chassis floating frame (its centre of mass) acceleration, global "
                              "axes (exudyn's node output Acceleration)"),
        "chassis_omega": Variable(("time", "axis"), frame("chassis_omega"), "rad/s",
                                  "chassis floating frame angular velocity, global axes "
                                  "(exudyn's AngularVelocity)"),
        "chassis_alpha": Variable(("time", "axis"), frame("chassis_alpha"), "rad/s^2",
                                  "chassis floating frame angular acceleration, global axes "
                                  "(exudyn's AngularAcceleration)"),
        "drive_force": Variable(("time",), drive_force(rec) if n else np.zeros(0), "N",
                                "the speed drive's force on the chassis frame along global x "
                                "(a mass-proportional load on the chassis; zero while off)"),
        "frame_torque": Variable(("time", "axis"), frame_torque(vm, t), "N m",
                                 "torque on the chassis floating frame, global axes: the "
                                 "reaction of a drive torque on the wheels (engine and "
                                 "differential; a rigid-body load on the chassis, which no "
                                 "pickup carries; zero without one)"),
        "modal_q": Variable(("time", "mode"), q, "1",
                            "FFRF modal coordinates of the chassis (elastic displacement = "
                            "basis x q; M-orthonormal basis, so q is in sqrt(kg) m)"),
        "frame_mode_shape": Variable(("mode", "frame_node", "axis"), shapes, "1/sqrt(kg)",
                                     "the mode basis at the frame's nodes and each member's "
                                     "middle mesh node, chassis frame axes (elastic "
                                     "displacement there = sum over modes of shape x modal_q; "
                                     "the report draws the whole frame deformed from them)"),
        "frame_node_xyz": Variable(("frame_node", "axis"), drawn_xyz, "m",
                                   "undeformed position of each frame_node (SAE)"),
        "occupant_load": Variable(("time", "attachment", "load"), ol, "N, N m",
                                  "force (fx, fy, fz, N) and moment (mx, my, mz, N m) of each "
                                  "occupant attachment on the chassis, global axes: at the "
                                  "coupling centre (occupant:coupling) or the mount node "
                                  "(occupant:NODE)"),
    }
    variables.update(record.manoeuvre.variables(vm, record))
    ds = xr.Dataset({k: (v.dims, v.values) for k, v in variables.items()},
                    coords={"time": t, "corner": corners, "axis": AXES, "node": nodes,
                            "pickup": pickups, "mode": np.arange(n_modes),
                            "frame_node": drawn,
                            "attachment": attachments, "load": LOAD_COMPONENTS,
                            "frame_axis": AXES})
    for k, v in variables.items():
        ds[k].attrs.update(units=v.units, description=v.description)
    ds["time"].attrs.update(units="s", description="simulated time (the settle ends at "
                                                   "gravity_step_s)")
    m = record.manoeuvre
    ds.attrs.update({
        "manoeuvre": m.name, "units": "SI (m, N, s, rad)",
        "axes": "SAE J670: x forward, y right, z down",
        "wheelbase_m": vm.fe.suspension.wheelbase(), "gravity_step_s": m.gravity_time,
        "completed": int(record.completed), "stop": record.stop,
        "rigid_pickups": " ".join(p for p in pickups if p in rec.rigid_pickups),
        # off-frame pickups are recorded at the frame node they are anchored to
        "anchored_pickups": "; ".join(f"{n} -> {vm.layout.anchor(n)}"
                                      for n in vm.layout.chassis_nodes
                                      if vm.layout.anchor(n) != n),
    })
    ds.attrs.update(m.attributes(record))
    return ds


def frame_mode_shapes(vm: VehicleMBD) -> tuple[list[str], np.ndarray, np.ndarray]:
    """The chassis's mode basis where the report draws the frame: every frame node and, of a
    member with interior mesh nodes, the one nearest its middle (``A-B:k``, fe/mesh.py):
    (names, undeformed positions (SAE, m), shapes (mode, node, axis)). None without an
    elastic chassis or the vehicle's frame."""
    frame = getattr(getattr(vm.fe, "vehicle", None), "frame", None)
    if vm.chassis is None or frame is None:
        n_modes = vm.reduction.basis.n_modes if vm.chassis is not None else 0
        return [], np.zeros((0, 3)), np.zeros((n_modes, 0, 3))
    cm, basis = vm.reduction.condensed, vm.reduction.basis.matrix
    where = {name: i for i, name in enumerate(cm.labels)}
    names = [n for n in frame.names if n in where]
    for m in frame.members:
        inner = [lab for lab in cm.labels if lab.startswith(f"{m.a}-{m.b}:")]
        if inner:
            names.append(f"{m.a}-{m.b}:{max(1, (len(inner) + 1) // 2)}")
    rows = np.array([where[n] for n in names], dtype=int)
    shapes = basis.reshape(cm.n_nodes, 3, -1)[rows].transpose(2, 0, 1)
    xyz = vm.fe.bare_chassis.model.xyz[np.asarray(cm.nodes)[rows]].reshape(-1, 3)
    return names, xyz, shapes


def spring_tension(rec, corners, n: int) -> np.ndarray:
    """(time, corner) each spring-damper's force, tension positive: its Force vector (tension
    times the unit vector of its Displacement, marker 0 -> 1) along that Displacement. (The
    records took the vector's global x component until this was found: on examples/deck_table
    1.6 N for the front springs' 103 N.)"""
    out = np.zeros((n, len(corners)))
    for k, c in enumerate(corners):
        f, d = rec.array("spring_force", (c,)), rec.array("spring_vec", (c,))
        if len(f):
            out[:, k] = np.einsum("ni,ni->n", f, d) / np.maximum(np.linalg.norm(d, axis=1),
                                                                 1e-300)
    return out


def frame_torque(vm: VehicleMBD, t: np.ndarray) -> np.ndarray:
    """(time, 3) the torques on the chassis's floating frame at the sample times ``t``, summed
    (global axes, N m): the drive reactions logged by ``tyre_force.add_rear_drive``, zero
    before each drive's first step."""
    out = np.zeros((len(t), 3))
    for log in vm.user.get("frame_torques", ()):
        if not log:
            continue
        times = np.array([x for x, _ in log])
        values = np.array([v for _, v in log], dtype=float).reshape(len(log), 3)
        for k in range(3):
            out[:, k] += np.interp(t, times, values[:, k], left=0.0)
    return out


def spring_and_tyre_events(vm: VehicleMBD, ds: xr.Dataset) -> list[Event]:
    """Springs outside their stops and connector tyres in tension (a real wheel would lift),
    each with the first time it happens; the connector tyres only until the wheels take over
    (``switch_to_wheels_s``): their tension says nothing after."""
    t = ds["time"].values
    connector = t <= ds.attrs.get("switch_to_wheels_s", np.inf) + 1e-9
    events = []
    if not len(t):
        return events
    for c in vm.corners:
        mc = vm.spring(c)
        stops = mc.connector.behaviour.stops if mc.connector.behaviour else None
        dl = ds["spring_dl"].sel(corner=c).values
        if stops is not None:
            out = np.flatnonzero((dl < stops[0]) | (dl > stops[1]))
            if len(out):
                i = out[0]
                events.append(Event("spring_stop", float(t[i]), c,
                                    f"spring travel {dl[i] * 1e3:+.2f} mm beyond its stops "
                                    f"{stops[0] * 1e3:+.1f}/{stops[1] * 1e3:+.1f} mm"))
        f = ds["tyre_force"].sel(corner=c).values     # k U1 + c U1': negative in compression
        lift = np.flatnonzero((f > 0) & connector)
        if len(lift):
            i = lift[0]
            events.append(Event("wheel_lift", float(t[i]), c,
                                f"tyre connector in tension ({f[i]:.1f} N): the wheel would "
                                "leave the ground"))
    return events


# --- what no suspension does ----------------------------------------------------------------

#: A pickup load beyond this many times the car's weight is reported (``pickup_peak``): the
#: busiest pickup of the examples' bumps and design states carries 0.5-2.5 weights
#: (examples/deck_table's bump 2.2, examples/pushrod_arb's 0.6); a rear yaw held twice made
#: 9.8 on the deck car (docs/multibody.md, "A yaw held twice"), a locked rear ~30.
PEAK_WEIGHTS = 5.0
#: A corner is reported locked (``suspension_locked``) when the load change at its chassis
#: pickups exceeds LOCK_LINKS times its spring-damper's force change and LOCK_WEIGHTS times
#: the car's weight: a working corner's links carry about its spring's change (0.8-1.6 on
#: examples/deck_table's bump), a locked one's links fight (8.0 with a rear toe change per
#: travel held by the ground's yaw pin: the springs moved 2.5 mm of their 6.6).
LOCK_LINKS = 5.0
LOCK_WEIGHTS = 3.0


def corner_pickups(vm: VehicleMBD) -> dict[str, list[str]]:
    """Per corner, the chassis pickups (as recorded) of the connectors to its bodies."""
    layout, out = vm.layout, {c: [] for c in vm.corners}
    for c in layout.connectors:
        for chassis_end, other in ((c.node_a, c.node_b), (c.node_b, c.node_a)):
            if layout.owner.get(chassis_end) != CHASSIS:
                continue
            corner = layout.owner.get(other, "").split(".")[0]
            pickup = layout.pickup(chassis_end)
            if corner in out and pickup not in out[corner]:
                out[corner].append(pickup)
    return out


def frame_size(vm: VehicleMBD) -> float:
    """The frame's size (m): the largest extent of its nodes."""
    return float(np.ptp(vm.fe.bare_chassis.model.xyz, axis=0).max())


def implausible_moments(vm: VehicleMBD, ds: xr.Dataset) -> list[dict]:
    """Pickups whose recorded moment exceeds the largest pickup force of the same instant
    times the frame's size (no suspension makes such a couple on a frame: a constraint's
    multiplier that nothing determines, docs/multibody.md), each at its worst instant, worst
    first: ``pickup``, ``time_s``, ``moment_nm``, ``force_n`` (the instant's largest pickup
    force), ``size_m``."""
    if "pickup_moment" not in ds or not ds.sizes.get("time"):
        return []
    t, size = ds["time"].values, frame_size(vm)
    m = np.linalg.norm(ds["pickup_moment"].values, axis=2)            # (time, pickup)
    f = np.linalg.norm(ds["pickup_force"].values, axis=2).max(axis=1)  # (time,)
    ratio = m / np.maximum(f * size, 1e-300)[:, None]
    out = []
    for k in np.flatnonzero((ratio > 1.0).any(axis=0)):
        i = int(np.argmax(ratio[:, k]))
        out.append({"pickup": str(ds["pickup"].values[k]), "time_s": float(t[i]),
                    "moment_nm": float(m[i, k]), "force_n": float(f[i]), "size_m": size})
    return sorted(out, key=lambda x: -x["moment_nm"] / max(x["force_n"], 1e-300))


def moment_message(bad: list[dict]) -> str:
    """One line on :func:`implausible_moments`' pickups, with the option to change."""
    w = bad[0]
    names = ", ".join(b["pickup"] for b in bad[:4]) + (" ..." if len(bad) > 4 else "")
    return (f"pickup moments beyond the largest pickup force times the frame's size at "
            f"{names} ({w['moment_nm']:.3g} N m at t = {w['time_s']:.4f} s against "
            f"{w['force_n']:.0f} N x {w['size_m']:.2f} m): no suspension puts that on a "
            f"frame; a redundant pair of rigid markers (the rack's two mounts) on a chassis "
            f"mesh too coarse for them does: give the multibody chassis 2 or more elements "
            f"per member (bump/turn --elements, loads --mbd-elements)")


def plausibility_events(vm: VehicleMBD, ds: xr.Dataset) -> list[Event]:
    """What no suspension does, each as one event (docs/multibody.md, "Checks on the loads"):
    ``implausible_moment`` (:func:`implausible_moments`), ``pickup_peak`` (a pickup load beyond
    ``PEAK_WEIGHTS`` times the car's weight after the settle) and ``suspension_locked`` (a
    corner whose links' load changes beyond ``LOCK_LINKS`` times its spring-damper's and
    ``LOCK_WEIGHTS`` times the car's weight: it fights instead of moving on its spring)."""
    events = []
    if not ds.sizes.get("time"):
        return events
    bad = implausible_moments(vm, ds)
    if bad:
        events.append(Event("implausible_moment", bad[0]["time_s"], bad[0]["pickup"],
                            moment_message(bad)))
    weight = vm.total_mass * float(np.linalg.norm(vm.options.gravity))
    t = ds["time"].values
    dynamic = t > float(ds.attrs.get("gravity_step_s", 0.0)) + 1e-9
    if weight <= 0 or not dynamic.any():
        return events
    f = np.linalg.norm(ds["pickup_force"].values[dynamic], axis=2)      # (time, pickup)
    i, k = np.unravel_index(int(np.argmax(f)), f.shape)
    if f[i, k] > PEAK_WEIGHTS * weight:
        events.append(Event("pickup_peak", float(t[dynamic][i]), str(ds["pickup"].values[k]),
                            f"pickup load {f[i, k] / 1e3:.3g} kN, {f[i, k] / weight:.1f} times "
                            f"the car's weight ({weight:.0f} N; a suspension puts at most "
                            f"~3 on a pickup): look for a spring on its stops, a locked "
                            f"corner or a constraint held twice"))
    forces = ds["pickup_force"].values[dynamic]
    pickups = [str(p) for p in ds["pickup"].values]
    for c, names in corner_pickups(vm).items():
        idx = [pickups.index(n) for n in names if n in pickups]
        if not idx:
            continue
        change = np.linalg.norm(forces[:, idx] - forces[:1, idx], axis=2)    # (time, pickup)
        spring = float(np.ptp(ds["spring_force"].sel(corner=c).values[dynamic]))
        worst = float(change.max())
        if worst > LOCK_WEIGHTS * weight and worst > LOCK_LINKS * spring:
            i, k = np.unravel_index(int(np.argmax(change)), change.shape)
            events.append(Event("suspension_locked", float(t[dynamic][i]), c,
                                f"{pickups[idx[k]]}'s load changed by {worst / 1e3:.3g} kN, "
                                f"the spring-damper's force by {spring:.0f} N: the corner "
                                f"fights on its links instead of moving on its spring "
                                f"(something holds it twice: a toe link against a ground "
                                f"node holding the upright's yaw, ground paths that change "
                                f"the track)"))
    return events


def peak_pickup_loads(ds: xr.Dataset, window: np.ndarray) -> dict:
    """Per pickup: the largest |F| on the chassis over ``window`` (a time mask) with its time
    and components, and the force at the window's start (N, global axes)."""
    t, f = ds["time"].values, ds["pickup_force"].values
    if not window.any():
        return {}
    first = int(np.argmax(window))
    out = {}
    for k, p in enumerate(ds["pickup"].values):
        mag = np.linalg.norm(f[window, k], axis=1)
        i = int(np.argmax(mag))
        out[str(p)] = {"peak_n": float(mag[i]), "time_s": float(t[window][i]),
                       "force_xyz_n": f[window][i, k].tolist(),
                       "at_start_xyz_n": f[first, k].tolist()}
    return out
