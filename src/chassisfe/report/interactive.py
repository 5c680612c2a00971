"""``report.html`` of any output folder: one self-contained page (report/page.py) built from
the files the command wrote, so ``chassisfe report DIR`` rebuilds it at any time.

By what the folder holds: a study (``variants.csv``): the variants' tables with the thesis's
values beside ours (Tables 5.2, 5.4, 5.6, 5.7) and the difference, the twist distributions,
every variant's modes animated; a modal folder (``modal.nc``): its first modes beside the
thesis and the modes animated; a twist folder (``twist.nc``); a manoeuvre (``history.nc``):
the gravity check (Table 6.4) and the playback (report/playback.py, which also writes the
ParaView series); ``envelope.csv`` (loads) and ``utilisation.vtk`` (strength): the maps of
report/maps.py. ``vehicle``, when the command passes it, is written as ``geometry.json`` (the
undeformed geometry the manoeuvre and load pages draw on) before the page is built.
"""

from __future__ import annotations

import csv
import html
import json
from pathlib import Path

import numpy as np
import plotly.graph_objects as go
import xarray as xr

from ..errors import InputError
from ..fe.classify import FREE_FREE_KINDS, SUSPENSION_KINDS
from . import thesis
from .geometry import read_geometry, write_geometry
from .maps import loads_sections, strength_sections
from .mode_view import mode_section
from .page import compare_cell, figure, fmt, table, write_page
from .playback import manoeuvre_section

LABELS = {"mass_kg": "mass (kg)", "torsion": "twisting (Hz)",
          "lateral_bending": "lateral bending (Hz)", "bending": "bending (Hz)",
          "heave": "heave (Hz)", "pitch": "pitch (Hz)", "roll": "roll (Hz)",
          "stiffness": "twist stiffness (N m/deg)"}


def _stiffness_label(suspension: str) -> str:
    return f"twist stiffness {thesis.support(suspension)} (N m/deg)"


def build_report(folder: Path, vehicle=None) -> Path:
    """Write ``folder/report.html`` (and ``geometry.json`` from ``vehicle`` if given);
    returns the page's path."""
    folder = Path(folder)
    if vehicle is not None:
        write_geometry(folder, vehicle)
    geo = read_geometry(folder)
    summary = _json(folder / "summary.json")
    name = summary.get("vehicle") or (geo or {}).get("vehicle") or folder.name
    sections: list[tuple[str, str]] = []
    kind = "output"
    if (folder / "variants.csv").exists():
        kind = "study"
        sections += study_sections(folder)
    elif (folder / "modal.nc").exists():
        kind = "modes"
        sections += modal_sections(folder, summary)
    elif (folder / "twist.nc").exists():
        kind = "twist"
        sections.append(("Twist distribution", twist_figure([folder])))
    if (folder / "history.nc").exists():
        kind = summary.get("manoeuvre", "manoeuvre")
        sections += manoeuvre_section(folder, geo)
    if (folder / "envelope.csv").exists():
        kind = "design loads"
        sections += loads_sections(folder, geo)
    if (folder / "utilisation.vtk").exists():
        kind = "strength"
        sections += strength_sections(folder)
    if not sections:
        raise InputError(f"{folder}: no result files a report is built from (variants.csv, "
                         "modal.nc, twist.nc, history.nc, envelope.csv, utilisation.vtk)",
                         field="FOLDER")
    variant = summary.get("variant")
    title = f"chassisfe {kind}: {name}" + (f" ({variant})" if variant else "")
    note = ("Built from the files of this folder; <code>chassisfe report DIR</code> "
            "rebuilds it. Axes: SAE J670 in the tables, ISO (x forward, y left, "
            "z up) in the 3D views.")
    return write_page(folder / "report.html", title, sections, note)


def _json(path: Path) -> dict:
    return json.loads(path.read_text()) if path.exists() else {}


def _csv(path: Path) -> list[dict]:
    if not path.exists():
        return []
    with path.open(newline="") as handle:
        return list(csv.DictReader(handle))


def _num(text):
    try:
        v = float(text)
    except (TypeError, ValueError):
        return None
    return v if np.isfinite(v) else None


def comparison(rows: list[tuple]) -> str:
    """(variant, quantity, ours, thesis, source[, not comparable because]) rows as a table with
    the difference; a row with a reason says "not comparable" and why instead of a
    difference."""
    out, classes = [], []
    for variant, quantity, ours, ref, src, *why in rows:
        reason = why[0] if why else None
        d, cls = compare_cell(ours, ref) if not reason else (f"not comparable: {reason}",
                                                             "not-comparable")
        spec = ".2f" if quantity.startswith("mass") else (
            ".0f" if "stiffness" in quantity else ".1f")
        out.append([variant, LABELS.get(quantity, quantity), fmt(ours, spec), fmt(ref, spec), d,
                    src if ref is not None or src.startswith("none") else "-"])
        classes.append(["", "", "", "", cls, ""])
    return table(["variant", "quantity", "ours", "thesis", "ours vs thesis", "thesis table"],
                 out, classes)


def _support_of(folder: Path, variant: str) -> str:
    path = folder / f"twist-{variant}" / "twist.nc"
    if not path.exists():
        return "connectors"
    with xr.open_dataset(path) as ds:
        return str(ds.attrs.get("suspension", "connectors"))


def study_sections(folder: Path) -> list[tuple[str, str]]:
    sections = []
    free = _csv(folder / "variants.csv")
    rows = []
    for r in free:
        v = r["variant"]
        ref = thesis.FREE_FREE.get(v, {})
        src = thesis.source(thesis.FREE_FREE_SOURCE, v, "Table 5.6")
        rows.append((v, "mass_kg", _num(r["mass_kg"]), ref.get("mass_kg"), src))
        for k, col in zip(FREE_FREE_KINDS, ("twisting_hz", "lateral_bending_hz", "bending_hz")):
            rows.append((v, k, _num(r.get(col)), ref.get(k), src))
        none = "none given (4.3)"
        rows.append((v, _stiffness_label(_support_of(folder, v)),
                     _num(r.get("stiffness_nm_per_deg")), None, none))
        if _num(r.get("spider_stiffness_nm_per_deg")) is not None:
            rows.append((v, _stiffness_label("spider"),
                         _num(r.get("spider_stiffness_nm_per_deg")), None, none))
    sections.append(("Free-free chassis variants (Tables 5.2, 5.6)", comparison(rows)
                     + "<p class='note'>Like for like: ours and the thesis's both free-free "
                     "chassis, no suspension, no driver or engine (5.1.2). N/A: no mode of "
                     "that kind among the modes computed (ours) or none given (thesis). Green: "
                     "within 10 %. The thesis gives no single twist stiffness (4.3); ours is "
                     "printed with the supports it stands on.</p>"))
    sus = _csv(folder / "variants_on_suspension.csv")
    if sus:
        rows = []
        for r in sus:
            v = r["variant"]
            ref = thesis.ON_SUSPENSION.get(v, {})
            src = thesis.source(thesis.ON_SUSPENSION_SOURCE, v, "Table 5.7")
            for k in SUSPENSION_KINDS:
                rows.append((v, k, _num(r.get(f"{k}_hz")), ref.get(k), src))
        sections.append(("On the suspension, ground pinned (Tables 5.4, 5.7)", comparison(rows)
                         + "<p class='note'>Like for like: both without driver or engine, "
                         "ground nodes pinned (Table 5.1), as the thesis's model (5.1.3, "
                         "6.1).</p>"))
    rank = {r["variant"]: k for k, r in enumerate(free)}
    twists = sorted((p.parent for p in folder.glob("twist-*/twist.nc")),
                    key=lambda f: (rank.get(f.name[len("twist-"):], len(rank)), f.name))
    if twists:
        sections.append(("Twist distributions (Figs. 4.5, 4.6, 4.8, 4.9)",
                         twist_figure(twists) + twist_table(twists)))
    order = [r["variant"] for r in free]
    folders = [(folder / f"modal-{v}", f"{v}, free-free") for v in order
               if (folder / f"modal-{v}").is_dir()]
    folders += [(folder / f"modal-suspension-{v}", f"{v}, on the suspension") for v in order
                if (folder / f"modal-suspension-{v}").is_dir()]
    if folders:
        sections.append(("Mode shapes", mode_section(folders)))
    return sections


def modal_sections(folder: Path, summary: dict) -> list[tuple[str, str]]:
    on_suspension = "closed_form_hz" in summary
    kinds = SUSPENSION_KINDS if on_suspension else FREE_FREE_KINDS
    variant = summary.get("variant", "base")
    first = summary.get("first_modes_hz", {})
    ref_table = thesis.ON_SUSPENSION if on_suspension else thesis.FREE_FREE
    ref = ref_table.get(variant, {})
    src = (thesis.source(thesis.ON_SUSPENSION_SOURCE, variant, "Table 5.7") if on_suspension
           else thesis.source(thesis.FREE_FREE_SOURCE, variant, "Table 5.6"))
    aboard = summary.get("occupants") or [] if on_suspension else []
    note = ""
    if aboard:
        who = " and ".join(aboard)
        why = f"{who} aboard, the thesis's model had neither (6.1)"
        bare = (summary.get("without_occupants") or {}).get("first_modes_hz")
        rows = []
        if bare is not None:
            rows += [(f"{variant}, without {who} (as the thesis)", k, bare.get(k), ref.get(k),
                      src) for k in kinds]
        rows += [(f"{variant}, {who} aboard", k, first.get(k), ref.get(k), src, why)
                 for k in kinds]
        note = ("<p class='note'>The thesis columns compare with the same car without "
                f"{who}, computed in the same run.</p>" if bare is not None else
                f"<p class='note'>Not comparable: this run has {who} aboard and no model "
                "without them (run with <code>--no-occupants</code> for the thesis's "
                "model).</p>")
    else:
        rows = [(variant, k, first.get(k), ref.get(k), src) for k in kinds]
        if not on_suspension:
            rows.insert(0, (variant, "mass_kg", summary.get("mass_kg"), ref.get("mass_kg"),
                            src))
        note = ("<p class='note'>Like for like: no driver or engine, as the thesis's model "
                "(6.1).</p>")
    title = "On the suspension, ground pinned" if on_suspension else "Free-free"
    return [(f"{title}: first modes of each kind", comparison(rows) + note),
            ("Mode shapes", mode_section([(folder, f"{variant}, {title.lower()}")]))]


def _twist_sets(folders: list[Path]) -> list[xr.Dataset]:
    """Each folder's twist and the models drawn beside it (``reference-*.nc``), each
    (variant, corner model) once, the folders' own first."""
    sets, seen = [], set()
    paths = [f / "twist.nc" for f in folders]
    paths += [p for f in folders for p in sorted(f.glob("reference-*.nc"))]
    for path in paths:
        ds = xr.load_dataset(path)
        key = (ds.attrs["variant"], ds.attrs.get("suspension", ""))
        if key not in seen:
            seen.add(key)
            sets.append(ds)
    return sets


COLOURS = ("#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#ff7f0e", "#8c564b", "#e377c2",
           "#17becf")


def twist_figure(folders: list[Path]) -> str:
    """The twist angle along the chassis per variant and support (through the suspension
    solid, on rigid spiders dashed), a slider over the loads; the thesis's figures are plots
    without values in its text (report/thesis.py), said under the chart."""
    sets = _twist_sets(folders)
    loads = sets[0]["load"].values
    variants = list(dict.fromkeys(ds.attrs["variant"] for ds in sets))
    fig = go.Figure()
    for ds in sets:
        support = ds.attrs.get("suspension", "")
        colour = COLOURS[variants.index(ds.attrs["variant"]) % len(COLOURS)]
        fig.add_trace(go.Scatter(
            x=1e3 * ds["station_x_m"].values, y=ds["angle_deg"].values[:, -1],
            text=[str(s) for s in ds["station"].values], mode="lines+markers",
            line={"color": colour, "dash": "dash" if support == "spider" else "solid"},
            name=f"{ds.attrs['variant']}, {thesis.support(support, short=True)} "
                 f"({ds.attrs['stiffness_nm_per_deg']:.0f} N m/deg)",
            hovertemplate="%{text}: %{y:.4f} deg<extra>%{fullData.name}</extra>"))
    steps = [{"label": f"{load:g}", "method": "restyle",
              "args": [{"y": [ds["angle_deg"].values[:, k].tolist() for ds in sets]}]}
             for k, load in enumerate(loads)]
    fig.update_layout(
        xaxis_title="station x (mm, SAE)", yaxis_title="twist angle (deg, Eq. 4.1)",
        title="twist distribution: +Fz at LF, -Fz at RF (Table 4.1)", height=520,
        legend={"title": {"text": "variant, supports (stiffness)"}},
        sliders=[{"active": len(loads) - 1, "currentvalue": {"prefix": "load (N) = "},
                  "steps": steps, "pad": {"t": 60}}], margin={"t": 50})
    return (figure(fig, "twist-" + folders[0].name)
            + f"<p class='note'>{html.escape(thesis.TWIST_NOTE)}</p>")


def twist_table(folders: list[Path]) -> str:
    sets = _twist_sets(folders)
    load = sets[0]["load"].values[-1]
    rows = [[str(s), f"{1e3 * x:.0f}",
             *(f"{ds['angle_deg'].values[i, -1] + 0.0:.4f}".replace("-0.0000", "0.0000")
               for ds in sets)]
            for i, (s, x) in enumerate(zip(sets[0]["station"].values,
                                           sets[0]["station_x_m"].values))]
    rows.append(["stiffness (N m/deg)", "",
                 *(f"{ds.attrs['stiffness_nm_per_deg']:.0f}" for ds in sets)])
    head = [f"{ds.attrs['variant']}, {thesis.support(ds.attrs.get('suspension', ''), True)}"
            for ds in sets]
    return (f"<p>Angle at {load:g} N (deg); the stiffness: torque over the twist of the "
            "chassis between the axles, on the supports named:</p>"
            + table(["station", "x (mm)", *head], rows))
