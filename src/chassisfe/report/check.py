"""What ``chassisfe check`` writes: a picture of what was read (PNG and VTK) and the table of
every pickup with its role and how it is attached (CSV and Markdown)."""

from __future__ import annotations

import csv
from pathlib import Path

import numpy as np

from ..model.layouts import ARM_BALL, ROCKER, UPRIGHT
from ..model.suspension import HARDPOINTS, Corner, Suspension
from ..model.vehicle import Vehicle
from .mpl import plt
from .stations_view import draw_stations
from .vtk import write_frame_vtk

# (from, to, kind) of the links every corner has; the layout adds the others (_corner_links)
LINKS = (("UCAF", "UBJ", "arm"), ("UCAA", "UBJ", "arm"), ("LCAF", "LBJ", "arm"),
         ("LCAA", "LBJ", "arm"), ("UBJ", "LBJ", "upright"),
         ("SPRING_ROCKER", "SPRING_CHASSIS", "spring"),
         ("TIE_ROD_UPRIGHT", "TIE_ROD_INNER", "tie rod"))
KINDS = ("frame", "arm", "upright", "push/pull rod", "rocker", "rocker axis", "spring",
         "tie rod", "rack", "bracket", "anti-roll bar", "drop link", "heave spring")
COLOURS = dict(zip(KINDS, ("0.6", "tab:blue", "k", "tab:green", "tab:purple", "tab:gray",
                           "tab:red", "tab:orange", "tab:brown", "tab:olive", "tab:pink",
                           "tab:cyan", "m")))
AXIS_DRAWN = 0.06      # m of the rocker's pivot axis drawn each side of the pivot


def pickup_rows(vehicle: Vehicle) -> list[dict]:
    """Every hardpoint of every corner: corner, name, role, x, y, z (m), attachment."""
    rows = []
    if vehicle.suspension is not None:
        for c in vehicle.suspension.corners:
            for role, (what, where) in HARDPOINTS.items():
                key = c.thesis_name(role)
                if key not in c.hardpoints:
                    continue
                how = c.attachment(role) or ("on the rack" if role == "TIE_ROD_INNER"
                                             and c.steered else _moves_with(c, role))
                x, y, z = c.hardpoints[key]
                rows.append({"corner": c.name, "name": key, "role": what, "x_m": x, "y_m": y,
                             "z_m": z, "attachment": how})
    for name, corner in vehicle.corners.items():
        for p in corner.pickups:
            x, y, z = vehicle.frame.position(p)
            rows.append({"corner": name, "name": p, "role": "rigid-spider pickup (twist)",
                         "x_m": x, "y_m": y, "z_m": z, "attachment": f"frame node {p}"})
    return rows


def _moves_with(c: Corner, role: str) -> str:
    body = c.layout.body_of(role)
    return ("suspension point" if body == UPRIGHT else
            f"suspension point on the {body.replace('_', ' ')}")


def _corner_links(c: Corner) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """The links of one corner as its layout builds them (model/suspension_parts.py)."""
    out = [(c.point(a), c.point(b), kind) for a, b, kind in LINKS]
    lay = c.layout
    on_arm = [r for r in ("PULLROD_UPRIGHT", "SPRING_ROCKER", "ARB_LINK", "HEAVE_SPRING")
              if c.has(r) and lay.body_of(r) in ARM_BALL]
    out += [(c.point(ARM_BALL[lay.body_of(r)]), c.point(r), "bracket") for r in on_arm]
    if lay.has_rocker:
        pivot = c.point("ROCKER_PIVOT")
        out.append((c.point("PULLROD_UPRIGHT"), c.point("PULLROD_ROCKER"), "push/pull rod"))
        out += [(pivot, c.point(r), "rocker") for r in ("PULLROD_ROCKER", "SPRING_ROCKER",
                                                         "ARB_LINK", "HEAVE_SPRING")
                if c.has(r) and lay.body_of(r) == ROCKER]
        axis = c.rocker_axis() * AXIS_DRAWN
        out.append((pivot - axis, pivot + axis, "rocker axis"))
    if c.has("ARB_LINK"):
        out.append((c.point("ARB_ARM"), c.point("ARB_LINK"), "drop link"))
    return out


def _axle_links(s: Suspension) -> list[tuple[np.ndarray, np.ndarray, str]]:
    """Anti-roll bars (U: the bar and its blade arms; T: shaft and lever) and heave springs."""
    out = []
    for name, axle in s.axles.items():
        if axle.anti_roll_bar is None and axle.heave_spring is None:
            continue
        left, right = s.pair(name)
        if axle.anti_roll_bar is not None and axle.anti_roll_bar.kind == "U":
            out.append((left.point("ARB_PIVOT"), right.point("ARB_PIVOT"), "anti-roll bar"))
            out += [(c.point("ARB_PIVOT"), c.point("ARB_ARM"), "anti-roll bar")
                    for c in (left, right)]
        elif axle.anti_roll_bar is not None:
            junction = left.point("ARB_JUNCTION")
            out.append((left.point("ARB_PIVOT"), junction, "anti-roll bar"))
            out += [(junction, c.point("ARB_ARM"), "anti-roll bar") for c in (left, right)]
        if axle.heave_spring is not None:
            out.append((left.point("HEAVE_SPRING"), right.point("HEAVE_SPRING"),
                        "heave spring"))
    return out


def _segments(vehicle: Vehicle) -> list[tuple[np.ndarray, np.ndarray, str]]:
    f = vehicle.frame
    out = [(f.position(m.a), f.position(m.b), "frame") for m in f.members]
    s = vehicle.suspension
    if s is None:
        return out
    for c in s.corners:
        out += _corner_links(c)
    out += _axle_links(s)
    if s.rack is not None:
        ends = [c.point("TIE_ROD_INNER") for c in s.corners if c.steered]
        pts = sorted(list(s.rack.mount_xyz) + ends, key=lambda p: p[1])
        out += [(p, q, "rack") for p, q in zip(pts, pts[1:])]
    return out


def write_check(folder: Path, vehicle: Vehicle) -> dict:
    """picture.png, picture.vtk, pickups.csv, pickups.md; returns a summary."""
    folder = Path(folder)
    rows = pickup_rows(vehicle)
    fields = ["corner", "name", "role", "x_m", "y_m", "z_m", "attachment"]
    with open(folder / "pickups.csv", "w", newline="") as handle:
        w = csv.DictWriter(handle, fieldnames=fields)
        w.writeheader()
        w.writerows(rows)
    md = ["| " + " | ".join(fields) + " |", "|" + "---|" * len(fields)]
    md += ["| " + " | ".join(f"{r[k]:.4f}" if k.endswith("_m") else str(r[k]) for k in fields)
           + " |" for r in rows]
    (folder / "pickups.md").write_text(f"# Pickups of {vehicle.name}\n\n" + "\n".join(md) + "\n")
    segments = _segments(vehicle)
    xyz = np.array([p for a, b, _ in segments for p in (a, b)])
    lines = np.arange(len(xyz)).reshape(-1, 2)
    write_frame_vtk(folder / "picture.vtk", xyz, lines,
                    {"kind": np.array([KINDS.index(k) for *_, k in segments], float)},
                    title=f"chassisfe check {vehicle.name}: kind = {', '.join(KINDS)}")
    fig = plt.figure(figsize=(11, 8))
    ax = fig.add_subplot(projection="3d")
    drawn = set()
    for a, b, kind in segments:
        ax.plot(*np.array([a, b]).T, color=COLOURS[kind], lw=0.8 if kind == "frame" else 1.6,
                label=None if kind in drawn else kind)
        drawn.add(kind)
    if vehicle.suspension is not None:
        for c in vehicle.suspension.corners:
            given = {r for r in HARDPOINTS if c.has(r)}
            for role in c.layout.chassis_roles(given):
                if not c.has(role):
                    continue
                p = c.point(role)
                ax.scatter(*p, s=12, color="tab:red" if c.attachment(role).startswith(
                    ("tied", "rigid")) else "k")
                if c.side < 0:
                    ax.text(*p, c.thesis_name(role), fontsize=5)
    draw_stations(ax, vehicle)
    for body in vehicle.occupants.bodies:
        ax.scatter(*body.centre, s=60, marker="s", color="tab:cyan")
        ax.text(*body.centre, body.name, fontsize=7)
    ax.set_xlabel("x (m, forward)")
    ax.set_ylabel("y (m, right)")
    ax.set_zlabel("z (m, down)")
    ax.invert_zaxis()
    ax.set_box_aspect(np.ptp(xyz, axis=0) + 1e-3)
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"{vehicle.name}: what was read (red dots: pickups tied or on brackets)")
    fig.savefig(folder / "picture.png", dpi=150)
    plt.close(fig)
    tied = sum(r["attachment"].startswith(("tied", "rigid")) for r in rows)
    return {"pickups": len(rows), "off_frame_nodes": tied, "members": len(vehicle.frame.members),
            "nodes": len(vehicle.frame.names)}


ROLL_FIELDS = ("axle", "track_m", "springs_nm_per_deg", "bar_nm_per_deg",
               "bar_textbook_nm_per_deg", "heave_spring_nm_per_deg", "closed_nm_per_deg",
               "fe_nm_per_deg", "fe_without_bar_nm_per_deg", "bar_rate_nm_per_deg",
               "installation_ratio_rad_per_m")


def write_roll_stiffness(folder: Path, rolls: dict) -> list[dict]:
    """roll_stiffness.csv and .md: each axle's roll stiffness, closed form (springs, bar, heave
    spring) and FE on a rigid chassis with and without the bar
    (analyses/statics/roll_stiffness.py)."""
    deg = np.pi / 180.0
    rows = []
    for name, r in rolls.items():
        rows.append({"axle": name, "track_m": r.track, "springs_nm_per_deg": r.springs * deg,
                     "bar_nm_per_deg": r.bar * deg,
                     "bar_textbook_nm_per_deg": r.textbook_bar * deg,
                     "heave_spring_nm_per_deg": r.heave * deg,
                     "closed_nm_per_deg": r.closed * deg,
                     "fe_nm_per_deg": np.nan if r.fe is None else r.fe * deg,
                     "fe_without_bar_nm_per_deg": (np.nan if r.fe_without_bar is None
                                                   else r.fe_without_bar * deg),
                     "bar_rate_nm_per_deg": r.bar_rate * deg,
                     "installation_ratio_rad_per_m": r.installation_ratio})
    with open(Path(folder) / "roll_stiffness.csv", "w", newline="") as handle:
        w = csv.DictWriter(handle, fieldnames=ROLL_FIELDS)
        w.writeheader()
        w.writerows(rows)
    md = ["| " + " | ".join(ROLL_FIELDS) + " |", "|" + "---|" * len(ROLL_FIELDS)]
    md += ["| " + " | ".join(str(r[k]) if k == "axle" else f"{r[k]:.4g}" for k in ROLL_FIELDS)
           + " |" for r in rows]
    (Path(folder) / "roll_stiffness.md").write_text(
        "# Roll stiffness per axle\n\nClosed form from the rigid-link installation ratios "
        "(k_s MR^2 t^2/2 + k_bar IR^2 t^2/2, k_bar = 2 x the bar's torsional rate) and the FE "
        "on a rigid chassis, wheel centres held (docs/own-car.md).\n\n" + "\n".join(md) + "\n")
    return rows
