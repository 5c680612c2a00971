"""Plots of a bump run like the thesis's Figs. 6.4-6.11 (matplotlib, Agg), from the Dataset of
``manoeuvres/bump.py``. Lengths in mm, forces in N, time in s as in the thesis."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .mpl import plt


def _many(ax, n: int) -> None:
    """Distinct colours for up to 20 lines (the pickups)."""
    ax.set_prop_cycle(color=[plt.cm.tab20(i % 20) for i in range(max(n, 1))])


def _save(fig, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def _window(ds, before=0.05, after=None):
    """Time mask around the bump step: from just before the front bump to the end."""
    t = ds["time"].values
    a = ds.attrs["front_bump_start_s"] - before
    b = t[-1] if after is None else ds.attrs["rear_bump_start_s"] + after
    return (t >= a) & (t <= b)


def _velocity_step(ds):
    t = ds["time"].values
    return t <= ds.attrs["hold_end_s"] + 1e-9


def pickup_axles(vehicle) -> dict[str, str]:
    """Chassis pickup -> its axle (front, rear): every corner's pickups on frame nodes and off
    them, the rack's mounts front."""
    out: dict[str, str] = {}
    suspension = vehicle.suspension
    for c in suspension.corners:
        for node in list(c.chassis_nodes.values()) + list(c.off_frame_points()):
            out.setdefault(node, c.axle)
    if suspension.rack is not None:
        for node in suspension.rack.mounts:
            out.setdefault(node, "front")
    return out


def _front(pickup: str, axle_of) -> bool:
    """A pickup of the front axle: by ``axle_of`` (pickup -> axle) when it names it, else by
    its name (an off-frame pickup's ``LF.``/``RF.`` corner, a thesis node's F or RACK)."""
    if axle_of and pickup in axle_of:
        return axle_of[pickup] == "front"
    return pickup.startswith(("F", "RACK", "LF.", "RF."))


def plot_all(ds, out: Path, name: str = "", axle_of=None) -> list[Path]:
    """Every figure of a run; returns the files written. ``axle_of`` (pickup -> front or
    rear) splits the pickups' figures by axle (a deck's ``N<k>`` nodes say nothing by name).
    An off-frame pickup's elastic displacement is that of the frame node it is anchored to
    (the dataset's ``anchored_pickups``), where the multibody chassis holds it."""
    out = Path(out)
    files: list[Path] = []
    t = ds["time"].values
    if len(t) < 2:
        return files
    title = f"{name}: " if name else ""
    corners = [str(c) for c in ds["corner"].values]
    vel = _velocity_step(ds)

    fig, ax = plt.subplots(figsize=(7, 4))                       # Fig. 6.4
    ax.plot(t[vel], ds["chassis_v"].values[vel, 0], label="chassis (centre of mass)")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("velocity, x (m/s)")
    ax.set_title(f"{title}chassis velocity through the velocity step (Fig. 6.4)")
    ax.grid(alpha=0.3)
    files.append(_save(fig, out / "fig_6_4_chassis_velocity.png"))

    fig, ax = plt.subplots(figsize=(7, 4))                       # Fig. 6.5
    for k, c in enumerate(corners):
        ax.plot(t[vel], ds["wheel_v"].values[vel, k, 0], label=c)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("velocity, x (m/s)")
    ax.set_title(f"{title}wheel-centre velocities (Fig. 6.5)")
    ax.legend()
    ax.grid(alpha=0.3)
    files.append(_save(fig, out / "fig_6_5_wheel_velocity.png"))

    fig, ax = plt.subplots(figsize=(7, 4))                       # Fig. 6.6
    for k, c in enumerate(corners):
        ax.plot(t[vel], 1e3 * ds["spring_dl"].values[vel, k], label=c)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("spring relative displacement (mm)")
    ax.set_title(f"{title}springs through the velocity step (Fig. 6.6)")
    ax.legend()
    ax.grid(alpha=0.3)
    files.append(_save(fig, out / "fig_6_6_spring_velocity_step.png"))

    w = _window(ds)
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(11, 4))          # Fig. 6.7
    for k, c in enumerate(corners):
        a1.plot(t[w], 1e3 * ds["spring_dl"].values[w, k], label=c)
        a2.plot(t[w], 1e3 * ds["ground_u"].values[w, k, 2], label=c)
    a1.set_ylabel("spring relative displacement (mm)")
    a2.set_ylabel("ground node z displacement (mm, down +)")
    for a in (a1, a2):
        a.set_xlabel("time (s)")
        a.legend()
        a.grid(alpha=0.3)
    fig.suptitle(f"{title}springs and ground nodes in the bump (Fig. 6.7)")
    files.append(_save(fig, out / "fig_6_7_spring_and_ground.png"))

    fig, ax = plt.subplots(figsize=(8, 4.5))                     # Fig. 6.8
    for k, c in enumerate(corners):
        ax.plot(t[w], 1e3 * ds["spring_dl"].values[w, k], label=f"spring {c}")
        ax.plot(t[w], 1e3 * ds["tyre_dl"].values[w, k], "--", label=f"tyre {c}")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("relative displacement (mm)")
    ax.set_title(f"{title}springs and tyres in the bump (Fig. 6.8)")
    ax.legend(fontsize=8, ncol=2)
    ax.grid(alpha=0.3)
    files.append(_save(fig, out / "fig_6_8_spring_and_tyre.png"))

    bulk = ds.attrs.get("bulkhead_nodes", "").split()
    nodes = [str(n) for n in ds["node"].values]
    if bulk:
        fig, ax = plt.subplots(figsize=(7, 4))                   # Fig. 6.9
        i0 = int(np.argmax(w))
        for n in bulk:
            k = nodes.index(n)
            u = ds["node_u"].values[:, k, 2]
            ax.plot(t[w], 1e3 * (u[w] - u[i0]), label=n)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("z displacement from before the bump (mm, down +)")
        ax.set_title(f"{title}bulkhead lower nodes: pitch in the bump (Fig. 6.9)")
        ax.legend()
        ax.grid(alpha=0.3)
        files.append(_save(fig, out / "fig_6_9_bulkhead_displacement.png"))

    pickups = [str(p) for p in ds["pickup"].values]
    front = [p for p in pickups if _front(p, axle_of)]
    rear = [p for p in pickups if p not in front]
    anchored = dict(item.split(" -> ") for item in
                    ds.attrs.get("anchored_pickups", "").split("; ") if " -> " in item)
    for group, label, fname in ((front, "front", "fig_6_10_front_pickups.png"),
                                (rear, "rear", "fig_6_11_rear_pickups.png")):
        if not group:
            continue
        fig, ax = plt.subplots(figsize=(8, 4.5))                 # Figs. 6.10, 6.11
        _many(ax, len(group))
        for p in group:
            node = anchored.get(p, p)
            if node not in nodes:
                continue
            k = nodes.index(node)
            ax.plot(t[w], 1e3 * ds["node_e"].values[w, k, 1],
                    label=p if node == p else f"{p} (at {node})")
        ax.set_xlabel("time (s)")
        ax.set_ylabel("elastic y displacement (mm)")
        ax.set_title(f"{title}{label} suspension pickups, y (Figs. 6.10/6.11)")
        ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
        files.append(_save(fig, out / fname))

    for group, label in ((front, "front"), (rear, "rear")):      # the design loads
        if not group:
            continue
        fig, ax = plt.subplots(figsize=(8, 4.5))
        _many(ax, len(group))
        for p in group:
            k = pickups.index(p)
            ax.plot(t[w], np.linalg.norm(ds["pickup_force"].values[w, k], axis=1), label=p)
        ax.set_xlabel("time (s)")
        ax.set_ylabel("joint reaction force on the chassis |F| (N)")
        ax.set_title(f"{title}{label} pickup loads in the bump")
        ax.legend(fontsize=7, ncol=3)
        ax.grid(alpha=0.3)
        files.append(_save(fig, out / f"pickup_loads_{label}.png"))
    return files
