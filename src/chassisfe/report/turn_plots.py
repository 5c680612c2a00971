"""Plots of a turn (matplotlib): the top view of the paths, roll/pitch, springs, the chassis's
speed, yaw rate and lateral acceleration, the pickup loads, and per wheel the tyre forces and
slips (turns on wheels). From the Dataset of ``manoeuvres/turn.py``."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from .mpl import plt


def plot_turn(ds: xr.Dataset, out, name: str = "") -> list:
    """Top-view path, roll/pitch/yaw, spring displacements and pickup loads over time."""
    out = Path(out)
    t = ds["time"].values
    ts = ds.attrs["turn_start_s"]
    files = []
    fig, ax = plt.subplots(figsize=(6, 6))
    for c in ds["corner"].values:
        p = ds["ground_path"].sel(corner=c).values
        ax.plot(p[:, 1], p[:, 0], label=f"GROUND-{c}")
    cx = ds["chassis_x"].values
    ax.plot(cx[:, 1], cx[:, 0], "k--", lw=1, label="chassis (displacement)")
    ax.set_xlabel("y (m, right)")
    ax.set_ylabel("x (m, forward)")
    ax.set_aspect("equal", adjustable="datalim")
    ax.legend()
    ax.set_title(f"{name} top view")
    files.append(_save(fig, out / "turn_path.png"))
    fig, ax = plt.subplots(figsize=(8, 4))
    for k, lab in (("roll", "roll (+ right side down)"), ("pitch", "pitch (+ nose up)")):
        ax.plot(t, np.degrees(ds[k].values), label=lab)
    ax.axvline(ts, color="grey", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("deg")
    ax.legend()
    files.append(_save(fig, out / "turn_roll_pitch.png"))
    fig, ax = plt.subplots(figsize=(8, 4))
    for c in ds["corner"].values:
        ax.plot(t, ds["spring_dl"].sel(corner=c).values * 1e3, label=c)
    ax.axvline(ts, color="grey", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("spring length change (mm, extension +)")
    ax.legend()
    files.append(_save(fig, out / "turn_springs.png"))
    fig, axes = plt.subplots(3, 1, figsize=(8, 7), sharex=True)
    keep = np.r_[True, np.diff(t) > 1e-12]
    v = ds["chassis_v"].values[keep, :2]
    speed = np.linalg.norm(v, axis=1)
    yaw_rate = np.gradient(ds["yaw"].values[keep], t[keep])
    acc = np.gradient(v, t[keep], axis=0)
    lat = (v[:, 0] * acc[:, 1] - v[:, 1] * acc[:, 0]) / np.maximum(speed, 1e-9)
    for ax, y, lab in zip(axes, (speed, np.degrees(yaw_rate), lat),
                          ("speed (m/s)", "yaw rate (deg/s)", "lateral acc. (m/s^2)")):
        ax.plot(t[keep], y)
        ax.axvline(ts, color="grey", lw=0.8)
        ax.set_ylabel(lab)
    axes[2].axhline(ds.attrs["lateral_acceleration_m_per_s2"], color="k", ls=":", lw=0.8,
                    label="v^2/R (Eq. 6.5)")
    axes[2].legend(fontsize=8)
    axes[2].set_xlabel("time (s)")
    axes[0].set_title(f"{name} chassis centre of mass")
    files.append(_save(fig, out / "turn_motion.png"))
    fig, ax = plt.subplots(figsize=(9, 5))
    mag = np.linalg.norm(ds["pickup_force"].values, axis=2)
    order = np.argsort(-mag[t >= ts].max(axis=0)) if (t >= ts).any() else range(0)
    for k in list(order)[:8]:
        ax.plot(t, mag[:, k], label=str(ds["pickup"].values[k]))
    ax.axvline(ts, color="grey", lw=0.8)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("|pickup force| (N)")
    ax.legend(fontsize=7)
    files.append(_save(fig, out / "turn_pickup_loads.png"))
    return files


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_tyres(ds: xr.Dataset, out, name: str = "") -> list:
    """Per wheel over time: load F_z, side force F_y, longitudinal force F_x, slip angle and
    slip ratio (SAE contact axes)."""
    t = ds["time"].values
    after = t >= ds.attrs["switch_to_wheels_s"]
    rows = (("tyre_fz", 1.0, "F_z (N)"), ("tyre_fy", 1.0, "F_y (N)"), ("tyre_fx", 1.0, "F_x (N)"),
            ("slip_angle", 180 / np.pi, "slip angle (deg)"), ("slip_ratio", 1.0, "slip ratio"))
    fig, axes = plt.subplots(len(rows), 1, figsize=(8, 10), sharex=True)
    for ax, (key, scale, label) in zip(axes, rows):
        for c in ds["corner"].values:
            ax.plot(t[after], ds[key].sel(corner=c).values[after] * scale, label=str(c))
        ax.axvline(ds.attrs["turn_start_s"], color="grey", lw=0.8)
        ax.set_ylabel(label)
    axes[0].legend(ncol=4, fontsize=8)
    axes[0].set_title(f"{name} {ds.attrs.get('tyre', '')} tyres (road on tyre, SAE)")
    axes[-1].set_xlabel("time (s)")
    fig.tight_layout()
    path = Path(out) / "turn_tyres.png"
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return [path]
