"""Plots of a critical manoeuvre (braking, launch, skidpad, braking in a turn; matplotlib):
the chassis's speed and accelerations with the phase marks, and per wheel the tyre load, the
tyre forces and the slips. From the Dataset of the manoeuvres on the
slip tyre (``manoeuvres/braking.py``, ``launch.py``, ``skidpad.py``); nothing computed here
beyond unit conversions."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import xarray as xr

from ..units import STANDARD_GRAVITY
from .mpl import plt

MARKS = ("switch_to_wheels_s", "hold_end_s", "brake_start_s", "launch_start_s",
         "turn_start_s", "steady_start_s")


def _marks(ax, ds) -> None:
    for key in MARKS:
        if key in ds.attrs:
            ax.axvline(float(ds.attrs[key]), color="grey", lw=0.7, ls=":")


def _save(fig, path):
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
    return path


def plot_critical(ds: xr.Dataset, out, name: str = "", prefix: str = "critical") -> list:
    """``{prefix}_motion.png`` (speed, target speed, longitudinal and lateral acceleration in
    g, pitch and roll) and ``{prefix}_tyres.png`` (per wheel F_z, F_x, F_y, slip ratio and
    slip angle)."""
    out = Path(out)
    t = ds["time"].values
    files = []
    fig, axs = plt.subplots(3, 1, figsize=(8, 8), sharex=True)
    speed = np.linalg.norm(ds["chassis_v"].values[:, :2], axis=1)
    axs[0].plot(t, speed, label="chassis speed")
    if "target_speed" in ds:
        axs[0].plot(t, ds["target_speed"].values, "--", label="target")
    axs[0].set_ylabel("m/s")
    axs[0].legend()
    g = STANDARD_GRAVITY
    axs[1].plot(t, ds["accel_long"].values / g, label="longitudinal")
    axs[1].plot(t, ds["accel_lat"].values / g, label="lateral (+ right)")
    axs[1].set_ylabel("g")
    axs[1].legend()
    axs[2].plot(t, np.degrees(ds["pitch"].values), label="pitch (+ nose up)")
    axs[2].plot(t, np.degrees(ds["roll"].values), label="roll (+ right side down)")
    axs[2].set_ylabel("deg")
    axs[2].set_xlabel("time (s)")
    axs[2].legend()
    for ax in axs:
        _marks(ax, ds)
    axs[0].set_title(f"{name} {ds.attrs.get('manoeuvre', '')}".strip())
    files.append(_save(fig, out / f"{prefix}_motion.png"))
    fig, axs = plt.subplots(5, 1, figsize=(8, 11), sharex=True)
    for c in ds["corner"].values:
        for ax, key, scale in zip(axs, ("tyre_fz", "tyre_fx", "tyre_fy", "slip_ratio",
                                        "slip_angle"), (1, 1, 1, 1, 180 / np.pi)):
            ax.plot(t, ds[key].sel(corner=c).values * scale, label=str(c))
    for ax, lab in zip(axs, ("F_z (N)", "F_x (N)", "F_y (N)", "slip ratio", "slip angle (deg)")):
        ax.set_ylabel(lab)
        _marks(ax, ds)
    axs[0].legend(ncol=4)
    axs[-1].set_xlabel("time (s)")
    files.append(_save(fig, out / f"{prefix}_tyres.png"))
    return files
