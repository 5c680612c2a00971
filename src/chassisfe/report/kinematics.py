"""Writers of ``chassisfe kinematics`` (thesis 4.1, 6.2.1).

``kinematics.csv`` / ``kinematics.png``: every corner's wheel-travel sweep (travel in mm,
motion ratio, camber, toe and caster in deg); ``steering.csv`` / ``steering.png``: the
steering calibration (rack travel in mm, steer angles in deg, Ackermann in %, turn radius in
m; Fig. 6.13), when the vehicle has a steered front pair and a rack; ``summary.json``: the
sign conventions, each corner's motion ratio at ride height and over the sweep, the
wheelbase and track (m).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..kinematics.corner import KinematicsTable
from ..kinematics.steering import SteeringTable
from .mpl import plt
from .summary import write_json
from .tables import write_csv

KINEMATICS_HEADER = ["corner", "wheel_travel_mm", "spring_travel_mm", "motion_ratio",
                     "camber_deg", "toe_deg", "caster_deg"]
STEERING_HEADER = ["rack_travel_mm", "steer_left_deg", "steer_right_deg", "steer_mean_deg",
                   "ackermann_pct", "turn_radius_m"]
CONVENTIONS = {
    "wheel_travel": "bump positive (wheel centre moves up, SAE -z), relative to ride height",
    "spring_travel": "compression positive (initial length - length)",
    "motion_ratio": "d spring_travel / d wheel_travel",
    "camber": "SAE: top of the wheel outboard positive",
    "toe": "toe-in positive",
    "caster": "top of the kingpin (LBJ->UBJ) rearward positive",
    "steer": "rotation about SAE z from the design heading, positive nose-right (right turn)",
    "rack_travel": "rack displacement along +y (driver's right)",
    "ackermann_pct": "(d_inner - d_outer) / (d_inner_ideal - d_outer) x 100, "
                     "cot(d_inner_ideal) = cot(d_outer) - track / wheelbase",
    "turn_radius": "R = wheelbase / mean steer (Eq. 6.4)",
}


def write_kinematics(stage: Path, name: str, tables: list[KinematicsTable],
                     steering: SteeringTable | None, note: str | None) -> dict:
    """All the files above into ``stage``; returns the summary written to summary.json."""
    write_csv(stage / "kinematics.csv", KINEMATICS_HEADER, kinematics_rows(tables))
    plot_kinematics(tables, f"{name}: suspension kinematics", stage / "kinematics.png")
    summary = {"vehicle": name, "conventions": CONVENTIONS, "corners": {
        t.corner: {"motion_ratio_design": float(np.interp(0, t.wheel_travel, t.motion_ratio)),
                   "motion_ratio_secant": t.secant_motion_ratio()} for t in tables}}
    if steering is not None:
        write_csv(stage / "steering.csv", STEERING_HEADER, steering_rows(steering))
        plot_steering(steering, f"{name}: steering calibration (Fig. 6.13)",
                      stage / "steering.png")
        summary["steering"] = {"wheelbase_m": steering.wheelbase, "track_m": steering.track,
                               "note": note}
    write_json(stage / "summary.json", summary)
    return summary


def kinematics_rows(tables: list[KinematicsTable]) -> list[list]:
    """Rows of kinematics.csv: lengths in mm, angles in deg."""
    rows = []
    for t in tables:
        for i in range(len(t.wheel_travel)):
            rows.append([t.corner, f"{t.wheel_travel[i] * 1e3:.4f}",
                         f"{t.spring_travel[i] * 1e3:.5f}", f"{t.motion_ratio[i]:.6f}",
                         f"{np.degrees(t.camber[i]):.5f}", f"{np.degrees(t.toe[i]):.5f}",
                         f"{np.degrees(t.caster[i]):.5f}"])
    return rows


def steering_rows(s: SteeringTable) -> list[list]:
    """Rows of steering.csv: rack in mm, angles in deg, Ackermann in %, radius in m (empty
    where undefined, e.g. at zero steer)."""
    ack, radius = s.ackermann, s.turn_radius
    return [[f"{s.rack_travel[i] * 1e3:.4f}", f"{np.degrees(s.steer_left[i]):.5f}",
             f"{np.degrees(s.steer_right[i]):.5f}", f"{np.degrees(s.steer_mean[i]):.5f}",
             "" if np.isnan(ack[i]) else f"{ack[i]:.3f}",
             "" if not np.isfinite(radius[i]) else f"{radius[i]:.4f}"]
            for i in range(len(s.rack_travel))]


def plot_kinematics(tables: list[KinematicsTable], title: str, path: Path) -> None:
    """Six panels against wheel travel: spring travel, motion ratio, camber, toe, caster,
    KPI; one curve a corner."""
    panels = [("spring travel (mm)", lambda t: t.spring_travel * 1e3),
              ("motion ratio", lambda t: t.motion_ratio),
              ("camber (deg)", lambda t: np.degrees(t.camber)),
              ("toe, in + (deg)", lambda t: np.degrees(t.toe)),
              ("caster (deg)", lambda t: np.degrees(t.caster)),
              ("KPI (deg)", lambda t: np.degrees(t.kpi))]
    fig, axes = plt.subplots(2, 3, figsize=(12, 6.5), constrained_layout=True)
    for ax, (label, get) in zip(axes.flat, panels):
        for t in tables:
            ax.plot(t.wheel_travel * 1e3, get(t), label=t.corner)
        ax.set_xlabel("wheel travel, bump + (mm)")
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    axes.flat[0].legend()
    fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot_steering(s: SteeringTable, title: str, path: Path) -> None:
    """Steer angles (left, right, mean) and Ackermann against rack travel (Fig. 6.13)."""
    fig, (a, b) = plt.subplots(1, 2, figsize=(11, 4.5), constrained_layout=True)
    x = s.rack_travel * 1e3
    a.plot(x, np.degrees(s.steer_left), label="left")
    a.plot(x, np.degrees(s.steer_right), label="right")
    a.plot(x, np.degrees(s.steer_mean), "k--", label="mean (Eq. 6.4 delta)")
    a.set_xlabel("rack travel, +y (mm)")
    a.set_ylabel("steer angle, right turn + (deg)")
    a.legend()
    b.plot(x, s.ackermann)
    b.set_xlabel("rack travel, +y (mm)")
    b.set_ylabel("Ackermann (%)")
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.savefig(path, dpi=120)
    plt.close(fig)
