"""The animated 3D mode shapes of a modal folder for the page: every elastic mode from its
``mode_NN_<kind>.vtk`` (lines, the panels' shells, the shape as point data) with its name,
frequency and the classifier's shares from ``modal.nc``; the player (player.js) builds the
plotly animation frames of the selected mode in the browser.
"""

from __future__ import annotations

import html
import re
from collections import defaultdict
from pathlib import Path

import numpy as np
import xarray as xr
from scipy.spatial import cKDTree

from ..fe.classify import CATEGORIES, FREE_FREE_KINDS, LABELS, SUSPENSION_KINDS, name_mode
from .page import VIEW_ASPECT, data_block, f32, i8
from .vtk import read_vtk, read_vtk_vectors

ISO = np.array([1.0, -1.0, -1.0])       # SAE -> ISO display axes (x forward, y left, z up)
AMPLITUDE = 0.08          # largest displayed displacement as a share of the model's size
MODE_FILE = re.compile(r"mode_(\d+)_(\w+)\.vtk$")


def chains(segments: np.ndarray) -> list[int]:
    """Segments joined into polylines through nodes with two segments, as one index list
    with -1 between polylines (one Scatter3d trace draws them all)."""
    segments = np.asarray(segments, dtype=int).reshape(-1, 2)
    adj: dict[int, list[int]] = defaultdict(list)
    for k, (a, b) in enumerate(segments):
        adj[a].append(k)
        adj[b].append(k)
    used = np.zeros(len(segments), bool)
    out: list[int] = []

    def walk(node: int, seg: int) -> None:
        path = [node]
        while True:
            used[seg] = True
            a, b = segments[seg]
            node = b if a == node else a
            path.append(node)
            nxt = [s for s in adj[node] if not used[s]]
            if len(adj[node]) != 2 or not nxt:
                break
            seg = nxt[0]
        out.extend(path + [-1])

    for node in sorted(adj, key=lambda n: len(adj[n]) == 2):
        for seg in adj[node]:
            if not used[seg]:
                walk(node, seg)
    return [int(v) for v in out[:-1]]


def mode_files(folder: Path) -> list[tuple[int, str, Path]]:
    found = []
    for p in sorted(Path(folder).glob("mode_*.vtk")):
        m = MODE_FILE.search(p.name)
        if m:
            found.append((int(m.group(1)), m.group(2), p))
    return found


def mode_data(folder: Path, title: str) -> dict | None:
    """The compact data of every mode of ``folder`` (None without mode files)."""
    files = mode_files(folder)
    if not files:
        return None
    first = read_vtk(files[0][2])
    xyz, lines, quads = first["xyz"], first["lines"], first["quads"]
    used = np.unique(np.concatenate([lines.ravel(), quads.ravel()]).astype(int))
    new = -np.ones(len(xyz), int)
    new[used] = np.arange(len(used))
    ds = xr.load_dataset(Path(folder) / "modal.nc") if (Path(folder) / "modal.nc").exists() \
        else None
    # the chassis's nodes (modal.nc) apart from the suspension parts (in the VTK only)
    chassis = np.ones(len(xyz), bool)
    if ds is not None:
        dist, _ = cKDTree(ds["node_xyz"].values).query(xyz)
        chassis = dist < 1e-7
    on_chassis = chassis[lines].all(axis=1)
    size = float(np.linalg.norm(np.ptp(xyz[used], axis=0)))
    out = {"title": title, "xyz": f32(xyz[used] * ISO),
           "chassis": chains(new[lines[on_chassis]]),
           "parts": chains(new[lines[~on_chassis]]),
           "tri": (new[quads][:, [0, 1, 2, 0, 2, 3]].reshape(-1, 3).T.tolist()
                   if len(quads) else None),
           "amplitude": AMPLITUDE * size, "modes": []}
    cats = [str(c) for c in ds["category"].values] if ds is not None else []
    on_suspension = bool(ds.attrs.get("on_suspension", 0)) if ds is not None else False
    kinds = SUSPENSION_KINDS + ("other",) if on_suspension else FREE_FREE_KINDS
    numbers = list(ds["mode"].values) if ds is not None else []
    freqs = ds["frequency_hz"].values if ds is not None else []
    share = ds["share"].values if ds is not None else []
    for number, kind, path in files:
        u = read_vtk_vectors(path, "mode_shape")[used] * ISO
        q, _ = i8(u / max(float(np.max(np.linalg.norm(u, axis=1))), 1e-300))
        entry = {"n": number, "kind": kind.replace("_", " "), "u": q}
        if number in numbers:
            k = numbers.index(number)
            entry["f"] = round(float(freqs[k]), 4)
            shares = [(c, float(v)) for c, v in zip(cats, share[k]) if np.isfinite(v)]
            entry["shares"] = [[LABELS.get(c, c.replace("_", " ")), round(v, 3)]
                               for c, v in sorted(shares, key=lambda cs: -cs[1]) if v >= 0.02]
            if tuple(cats) == CATEGORIES:      # the rule of fe/classify.py, on these shares
                entry["why"] = name_mode(share[k], kinds, on_suspension)[1]
        out["modes"].append(entry)
    if ds is not None:
        ds.close()
    return out


def mode_section(folders: list[tuple[Path, str]], key: str = "modes") -> str:
    """One viewer for the modes of every folder in ``folders`` ((folder, title) each): the
    plot with play/pause and the phase slider, the mode list, the shares, and its data."""
    sets = [d for d in (mode_data(f, t) for f, t in folders) if d is not None]
    if not sets:
        return '<p class="note">no mode shape files</p>'
    groups = []
    for si, data in enumerate(sets):
        options = "".join(
            f'<option value="{si}:{k}">{html.escape(data["title"])}: mode {m["n"]}, '
            f'{html.escape(m["kind"])}' + (f', {m["f"]:.2f} Hz' if "f" in m else "")
            + "</option>" for k, m in enumerate(data["modes"]))
        groups.append(f'<optgroup label="{html.escape(data["title"])}">{options}</optgroup>')
    return (f'<div class="controls"><label>mode <select id="{key}-select">{"".join(groups)}'
            f'</select></label></div><div class="info" id="{key}-info"></div>'
            f'<div id="{key}" class="modeview" data-kind="modes" '
            f'style="aspect-ratio:{VIEW_ASPECT:g}"></div>'
            f'<div id="{key}-player"></div>' + data_block(f"{key}-data", sets))
