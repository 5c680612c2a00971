"""Manoeuvre playback from a bump or turn folder's ``history.nc`` (with ``geometry.json`` for
where the nodes are): the car in 3D through the manoeuvre, its elastic deformation scaled by
a factor the reader sets, a time slider synchronised with the springs, tyre loads, roll,
pitch and pickup forces; and the chassis deformation as a ParaView time series
(``paraview/chassis.pvd``, one ``.vtu`` per output time).

The page gets the histories decimated (``FRAMES`` output times for the 3D car per window,
``history_view.POINTS`` samples for the plots); history.nc keeps everything. Nothing here is
physics: the positions drawn are the recorded displacements added to the undeformed geometry.
The chassis's rigid motion (its rotation from roll, pitch and yaw, SAE Z-Y-X, and the
translation fitted to the recorded nodes) carries the whole frame; its elastic field, times
the factor, is the mode basis at the frame's nodes and each member's middle mesh node
(history.nc ``frame_mode_shape``, once in the page) times the modal coordinates of the time
shown (``modal_q``), summed in the browser: the whole frame deforms, tubes bent at their
middle node. A history without ``frame_mode_shape`` (written before it was recorded) draws the
frame carried rigidly and only the recorded nodes (bulkheads and pickups) deformed; those are
drawn in either case, their recorded elastic displacement times the factor. A wheel is drawn
as a circle at its ground node.
3D views use ISO axes (x forward, y left, z up: SAE with y and z flipped).
"""

from __future__ import annotations

import base64
import html
import json
from collections import defaultdict
from pathlib import Path

import numpy as np
import xarray as xr

from . import thesis
from .history_view import decimate, event_window, history_figure
from .page import VIEW_ASPECT, compare_cell, data_block, f32, figure, table
from .vtk import write_pvd, write_vtu

FRAMES = 240
#: the deformation factors offered; the page starts at the largest that draws the largest
#: elastic displacement within 0.1 m
SCALES = (1, 20, 100, 500)
ISO = np.array([1.0, -1.0, -1.0])       # SAE -> ISO display axes


def _rotation(ds) -> np.ndarray:
    """(n, 3, 3) chassis rotation from roll, pitch, yaw (Z-Y-X, as the histories define them)."""
    n = ds.sizes["time"]
    phi, theta = ds["roll"].values, ds["pitch"].values
    psi = ds["yaw"].values if "yaw" in ds else np.zeros(n)
    c, s = np.cos, np.sin
    R = np.empty((n, 3, 3))
    R[:, 0] = np.stack([c(psi) * c(theta), c(psi) * s(theta) * s(phi) - s(psi) * c(phi),
                        c(psi) * s(theta) * c(phi) + s(psi) * s(phi)], axis=1)
    R[:, 1] = np.stack([s(psi) * c(theta), s(psi) * s(theta) * s(phi) + c(psi) * c(phi),
                        s(psi) * s(theta) * c(phi) - c(psi) * s(phi)], axis=1)
    R[:, 2] = np.stack([-s(theta), c(theta) * s(phi), c(theta) * c(phi)], axis=1)
    return R


def skeleton(names: list[str], members: list[list[str]], recorded: list[str]) -> np.ndarray:
    """Pairs of recorded nodes joined by a frame member; a recorded node with none is joined
    to the recorded nodes two members away (through one unrecorded node)."""
    adj = defaultdict(set)
    for a, b in members:
        adj[a].add(b)
        adj[b].add(a)
    index = {n: i for i, n in enumerate(recorded)}
    pairs = {tuple(sorted((index[a], index[b]))) for a, b in members
             if a in index and b in index}
    joined = {i for p in pairs for i in p}
    for node in recorded:
        if index[node] in joined:
            continue
        for mid in adj[node]:
            for other in adj[mid]:
                if mid not in index and other in index and other != node:
                    pairs.add(tuple(sorted((index[node], index[other]))))
    return np.array(sorted(pairs), dtype=int).reshape(-1, 2)


def motion(ds, geo: dict) -> dict:
    """Positions (SAE, m) at every recorded time: the recorded nodes' rigid part and elastic
    part (global), the frame carried rigidly, the ground nodes and wheel centres."""
    names = geo["frame"]["names"]
    fxyz = np.array(geo["frame"]["xyz"])
    index = {n: i for i, n in enumerate(names)}
    recorded = [str(n) for n in ds["node"].values if str(n) in index]
    k = [list(map(str, ds["node"].values)).index(n) for n in recorded]
    X0 = fxyz[[index[n] for n in recorded]]
    R = _rotation(ds)
    u, e = ds["node_u"].values[:, k], ds["node_e"].values[:, k]
    Re = np.einsum("tij,tnj->tni", R, e)
    rigid = X0 + u - Re
    T = (rigid - np.einsum("tij,nj->tni", R, X0)).mean(axis=1)
    frame = np.einsum("tij,nj->tni", R, fxyz) + T[:, None]
    corners = [str(c) for c in ds["corner"].values]
    G0 = np.array([geo["corners"][c]["ground"] for c in corners])
    W0 = np.array([geo["corners"][c]["wheel_centre"] for c in corners])
    ground = ds["ground_path"].values if "ground_path" in ds else G0 + ds["ground_u"].values
    return {"recorded": recorded, "X0": X0, "rigid": rigid, "elastic": Re, "frame": frame,
            "R": R, "T": T, "ground": ground, "wheel": ground + (W0 - G0),
            "radius": [geo["corners"][c]["tyre_radius"] for c in corners],
            "skeleton": skeleton(names, geo["frame"]["members"], recorded),
            "members": np.array([[index[a], index[b]] for a, b in geo["frame"]["members"]]),
            "corners": corners}


def frame_field(ds, geo: dict) -> dict:
    """The frame as the page draws it: its nodes (SAE, m, undeformed), the segments between
    them, and the mode basis there (mode, node, 3; chassis axes) with the modal coordinates
    (time, mode). From history.nc's ``frame_mode_shape`` (the frame's nodes and each member's
    middle mesh node: a member is drawn through it); without it, geometry.json's nodes, no
    modes (the frame rigid)."""
    names = [str(n) for n in geo["frame"]["names"]]
    members = geo["frame"]["members"]
    if "frame_mode_shape" in ds and ds.sizes.get("frame_node", 0) and "modal_q" in ds:
        drawn = [str(n) for n in ds["frame_node"].values]
        index = {n: i for i, n in enumerate(drawn)}
        lines = []
        for a, b in members:
            if a not in index or b not in index:
                continue
            mid = next((n for n in drawn if n.startswith(f"{a}-{b}:")), None)
            lines += [[index[a], index[mid]], [index[mid], index[b]]] if mid else \
                [[index[a], index[b]]]
        return {"names": drawn, "xyz": ds["frame_node_xyz"].values,
                "lines": np.array(lines, dtype=int).reshape(-1, 2),
                "shapes": ds["frame_mode_shape"].values, "q": ds["modal_q"].values}
    index = {n: i for i, n in enumerate(names)}
    n_t = ds.sizes["time"]
    return {"names": names, "xyz": np.array(geo["frame"]["xyz"], dtype=float),
            "lines": np.array([[index[a], index[b]] for a, b in members], dtype=int),
            "shapes": np.zeros((0, len(names), 3)), "q": np.zeros((n_t, 0))}


def bump_ribbon(ds, mo) -> dict | None:
    """The bump on the ground (SAE, m): the front-left ground node's path over the front
    bump, drawn across the track."""
    if "bump_input" not in ds or "front_bump_start_s" not in ds.attrs:
        return None
    t = ds["time"].values
    t0 = ds.attrs["front_bump_start_s"]
    t1 = t0 + ds.attrs["bump_length_m"] / ds.attrs["speed_m_per_s"]
    w = (t >= t0 - 1e-9) & (t <= t1 + 1e-9)
    if w.sum() < 2:
        return None
    g = mo["ground"][w, 0]
    y = mo["ground"][0, :, 1]
    return {"x": g[:, 0].tolist(), "z": g[:, 2].tolist(),
            "y": [float(y.min()) - 0.15, float(y.max()) + 0.15]}


def uniform_in_time(t: np.ndarray, t0: float, t1: float, most: int) -> np.ndarray:
    """Indices of the samples nearest ``most`` times evenly spaced over [t0, t1] (each once):
    a slider over them is linear in time."""
    want = np.linspace(t0, t1, most)
    k = np.clip(np.searchsorted(t, want), 1, len(t) - 1)
    k = np.where(np.abs(t[k - 1] - want) <= np.abs(t[k] - want), k - 1, k)
    return np.unique(k)


def playback_data(ds, geo: dict, window=None) -> tuple[dict, dict]:
    mo = motion(ds, geo)
    t = ds["time"].values
    whole = uniform_in_time(t, float(t[0]), float(t[-1]), FRAMES)
    near = uniform_in_time(t, window[0], window[1], FRAMES) if window else whole[:0]
    idx = np.union1d(whole, near)
    position = {int(i): k for k, i in enumerate(idx)}
    views = []
    if window:
        views.append({"name": "event", "label": window[2], "t0": window[0], "t1": window[1],
                      "idx": [position[int(i)] for i in near]})
    views.append({"name": "whole", "label": "the whole run", "t0": float(t[0]),
                  "t1": float(t[-1]), "idx": [position[int(i)] for i in whole]})
    # the view follows the car: each frame is drawn about the frame's horizontal centroid
    shift = mo["frame"][idx].mean(axis=1) - mo["frame"][0].mean(axis=0)
    shift[:, 2] = 0.0

    def iso(a):
        return a * ISO
    field = frame_field(ds, geo)
    n_modes = field["shapes"].shape[0]
    # the frame's elastic field at the frames shown (chassis axes), for its peak
    field_e = np.einsum("tm,mni->tni", field["q"][idx], field["shapes"])
    peak = np.abs(field["shapes"]).reshape(n_modes, -1).max(axis=1, initial=0.0) \
        if n_modes else np.ones(0)
    peak = np.where(peak > 0, peak, 1.0)
    shapes16 = base64.b64encode(np.round(field["shapes"] * ISO / peak[:, None, None] * 32767)
                                .astype("<i2").tobytes()).decode()
    heading = iso(mo["R"][idx][:, :, 0])
    yaw = np.unwrap(np.arctan2(mo["R"][:, 1, 0], mo["R"][:, 0, 0]))
    paths = mo["ground"][decimate(len(t), 2 * FRAMES)]
    data = {
        "t": np.round(t[idx], 5).tolist(), "views": views,
        "yawing": bool(np.ptp(yaw) > np.radians(5.0)),
        "shift": f32(iso(shift)), "n_rec": len(mo["recorded"]),
        "names": mo["recorded"],
        "rigid": f32(iso(mo["rigid"][idx])), "elastic": f32(iso(mo["elastic"][idx])),
        # the frame: its nodes undeformed, the chassis's rotation (ISO: D R D) and translation
        # per frame shown, one shape per mode (ISO axes) and the modal coordinates per frame
        "n_frame": len(field["names"]), "frame_xyz": f32(iso(field["xyz"])),
        "R": f32(mo["R"][idx] * ISO[None, :, None] * ISO[None, None, :]),
        "T": f32(iso(mo["T"][idx])),
        # each shape as int16 of its largest component, that peak / 32767 folded into its q
        "n_modes": n_modes, "shapes": shapes16, "q": f32(field["q"][idx] * peak / 32767),
        "frame_lines": field["lines"].ravel().tolist(),
        "skeleton": mo["skeleton"].ravel().tolist(),
        "ground": f32(iso(mo["ground"][idx])), "wheel": f32(iso(mo["wheel"][idx])),
        "heading": f32(heading), "radius": mo["radius"], "corners": mo["corners"],
        "paths": f32(iso(paths)), "n_paths": len(paths),
        "scales": list(SCALES),
        "peak_elastic_mm": round(1e3 * max(
            float(np.linalg.norm(mo["elastic"], axis=2).max(initial=0.0)),
            float(np.linalg.norm(field_e, axis=2).max(initial=0.0))), 3),
    }
    # the largest factor that draws the largest elastic displacement within 0.1 m
    data["scale"] = max([s for s in SCALES if s * data["peak_elastic_mm"] <= 100.0] or [1])
    ribbon = bump_ribbon(ds, mo)
    if ribbon:
        data["bump"] = {"x": ribbon["x"], "y": [-v for v in ribbon["y"]],
                        "z": [-v for v in ribbon["z"]]}
    return data, mo


def gravity_table(summary: dict) -> str:
    """Our settle's wheel loads beside Eqs. 6.2/6.3 and the thesis's Table 6.4, like for like:
    the thesis's model had no driver or engine (6.1), so a run with them aboard is compared
    with the same car without them (Eqs. 6.2/6.3 from the run's own model,
    ``settle_without_occupants``), and its own loads are not compared with the thesis's."""
    s = summary.get("settle", {})
    if not s.get("wheel_load_n"):
        return ""
    occupants = summary.get("occupants") or []
    bare = summary.get("settle_without_occupants")
    who = " and ".join(occupants)
    header = ["ground node", "ours (N)", "ours by Eqs. 6.2/6.3 (N)", "ours vs Eqs."]
    if occupants and bare:
        header.append(f"ours without {who}, Eqs. 6.2/6.3 (N)")
    header += ["thesis Eqs. 6.2/6.3 (N)", "thesis Abaqus (N)", "ours vs thesis"]
    rows, classes = [], []
    for c in ("LF", "RF", "LR", "RR"):
        if c not in s["wheel_load_n"]:
            continue
        ours = float(s["wheel_load_n"][c])
        eq = float(s["eq_6_2_6_3_n"][c])
        ref = thesis.GRAVITY[c]
        row = [f"GROUND-{c}", f"{ours:.2f}", f"{eq:.2f}", f"{100 * s['relative_error'][c]:+.3f} %"]
        if not occupants:
            d, cls = compare_cell(ours, ref["abaqus"])             # Abaqus against ours
        elif bare:
            mine = float(bare["eq_6_2_6_3_n"][c])
            row.append(f"{mine:.2f}")
            d, cls = compare_cell(mine, ref["calculated"])         # Eqs. against Eqs.
        else:
            d, cls = f"not comparable: {who} aboard", "not-comparable"
        rows.append(row + [f"{ref['calculated']:.2f}", f"{ref['abaqus']:.2f}", d])
        classes.append([""] * (len(row) + 2) + [cls])
    mass = s.get("total_mass_kg", float("nan"))
    if not occupants:
        note = (f"Like for like: no driver or engine, as Table 6.4's model (6.1); ours "
                f"{mass:.1f} kg against the thesis's {thesis.GRAVITY_MASS_KG:.1f} kg "
                "(its four calculated loads). Ours vs thesis: our settle against its Abaqus.")
    elif bare:
        note = (f"This run has {who} aboard ({mass:.1f} kg in all); Table 6.4's model had "
                f"neither (6.1). Ours vs thesis compares like for like: the same car without "
                f"them, {bare['total_mass_kg']:.1f} kg (Eqs. 6.2/6.3 from this run's model), "
                f"against the thesis's Eqs. 6.2/6.3 ({thesis.GRAVITY_MASS_KG:.1f} kg).")
    else:
        note = (f"Not comparable: this run has {who} aboard ({mass:.1f} kg), Table 6.4's "
                "model had neither (6.1); a run with <code>--no-occupants</code> is its "
                "configuration.")
    return table(header, rows, classes) + f"<p class='note'>{note}</p>"


def write_series(folder: Path, ds, mo: dict) -> Path:
    """``paraview/chassis.pvd``: the recorded chassis nodes joined as in the frame, at their
    undeformed positions with point data ``displacement`` (global, m; Warp by Vector with
    factor 1 moves the car) and ``elastic`` (chassis frame, m; the deformation to scale)."""
    out = Path(folder) / "paraview"
    out.mkdir(exist_ok=True)
    for old in out.glob("chassis_*.vtu"):
        old.unlink()
    t = ds["time"].values
    names = [str(n) for n in ds["node"].values]
    k = [names.index(n) for n in mo["recorded"]]
    u, e = ds["node_u"].values[:, k], ds["node_e"].values[:, k]
    entries = []
    for j, i in enumerate(decimate(len(t), FRAMES)):
        name = f"chassis_{j:04d}.vtu"
        write_vtu(out / name, mo["X0"], mo["skeleton"],
                  {"displacement": u[i], "elastic": e[i], "elastic_global": mo["elastic"][i]})
        entries.append((float(t[i]), name))
    write_pvd(out / "chassis.pvd", entries)
    return out / "chassis.pvd"


def manoeuvre_section(folder: Path, geo: dict | None, key: str = "play") -> list[tuple[str, str]]:
    folder = Path(folder)
    ds = xr.load_dataset(folder / "history.nc")
    summary = json.loads((folder / "summary.json").read_text()) \
        if (folder / "summary.json").exists() else {}
    sections = []
    events = summary.get("events", [])
    info = [["manoeuvre", ds.attrs.get("manoeuvre", "")],
            ["completed", "yes" if ds.attrs.get("completed", 1) else
             f"no ({ds.attrs.get('stop', '')})"],
            ["simulated (s)", f"{summary.get('simulated_s', float('nan')):.3f}"],
            ["steps", summary.get("steps", ds.sizes["time"])],
            ["occupants", ", ".join(summary.get("occupants") or []) or "none"]]
    body = table(["", ""], info)
    if events:
        body += table(["event", "time (s)", "where", "detail"],
                      [[e["kind"], f"{e['time_s']:.4f}", e["where"], e["detail"]]
                       for e in events])
    sections.append(("Run", body))
    grav = gravity_table(summary)
    if grav:
        sections.append(("Gravity settle (Eqs. 6.2/6.3, Table 6.4)", grav))
    if len(ds["time"]) < 2:
        return sections
    if geo is None or not geo.get("corners"):
        sections.append(("Playback", "<p class='note'>no geometry.json in this folder: "
                         "rebuild with <code>chassisfe report DIR --vehicle EXAMPLE</code> to "
                         "draw the car.</p>"
                         + figure(history_figure(ds, None, event_window(ds, summary)),
                                  f"{key}-hist")))
        return sections
    window = event_window(ds, summary)
    data, mo = playback_data(ds, geo, window)
    pvd = write_series(folder, ds, mo)
    buttons = "".join(f'<button data-scale="{s}">{s}x</button>' for s in SCALES)
    views = "".join(f'<button data-view="{v["name"]}">{html.escape(v["label"])} '
                    f'({v["t0"]:.2f}-{v["t1"]:.2f} s)</button>' for v in data["views"])
    if data["n_modes"]:
        drawn = (f"The frame moves with the chassis's rigid motion plus its elastic field "
                 f"times the factor: the {data['n_modes']} chassis modes at the frame's "
                 f"{data['n_frame']} drawn nodes (its nodes and each tube's middle) times "
                 f"their modal coordinates (largest {data['peak_elastic_mm']:.3f} mm); the "
                 "recorded nodes (bulkheads and pickups, joined as in the frame) are "
                 "marked. ")
    else:
        why = ("the chassis has no elastic modes in this run" if "frame_mode_shape" in ds
               else "this history.nc has no frame_mode_shape: rerun the manoeuvre to draw "
               "the whole frame deformed")
        drawn = (f"The frame moves with the chassis's rigid motion ({why}); "
                 "the recorded nodes (bulkheads and pickups, joined as in the frame) add "
                 "their elastic displacement times the factor (largest "
                 f"{data['peak_elastic_mm']:.3f} mm). ")
    body = (f"<p class='note'>{drawn}"
            f"{len(data['t'])} of {ds.sizes['time']} output times, evenly spaced in time over "
            "the window shown; every one is in history.nc. The view follows the car; wheels "
            "are drawn at their ground nodes. The slider also moves the line on the plots "
            "below; the window buttons set both.</p>"
            f'<div class="controls" id="{key}-views">window: {views}</div>'
            f'<div class="controls" id="{key}-scales">elastic deformation x {buttons}'
            f' <span id="{key}-scale-now"></span></div>'
            f'<div id="{key}" class="playback" data-kind="playback" data-hist="{key}-hist"'
            f' style="aspect-ratio:{VIEW_ASPECT:g}"></div><div id="{key}-player"></div>'
            + data_block(f"{key}-data", data)
            + figure(history_figure(ds, geo, window), f"{key}-hist")
            + f"<p class='note'>ParaView: open <code>{pvd.relative_to(folder)}</code> "
            "(one file per output time above), Warp By Vector with <code>displacement"
            "</code> (factor 1) for the motion.</p>")
    sections.append(("Playback", body))
    return sections
