"""The outputs of ``chassisfe strength``: ``strength.csv`` (every member and load case, the
columns of analyses/strength/rows.py: reserve factor, mode, utilisations, and what redoes it
by hand: for a tube the section forces at the governing station, the stress components, von
Mises and the allowable used, the buckling inputs; for a panel its worst element, the worst
ply's stresses, the ply strengths and the criterion's terms), ``strength.md`` (the 20 lowest
of the strength cases first, then the stiffness cases' lowest, each with its tube and panel
details), ``critical.csv`` (per member its critical strength case), ``utilisation.png``
(the frame coloured by each member's largest utilisation over the strength cases, and the
panels' shells by each element's), ``utilisation.vtk`` (the frame as cell data, ParaView),
``panels.vtk`` (the panels' shells with each element's largest utilisation, reserve factor
and the worst ply's reserve factor as cell data; only with panels) and ``summary.json``.
Tube and panel rows share one table (``kind``); a panel row is the panel's worst element in
that case. A stiffness case's rows (``case_type``, the Table 4.1 twist) are written but not
counted in the minimum, the critical cases, the failing members or the pictures (unless
there is no strength case)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import Normalize
from mpl_toolkits.mplot3d.art3d import Line3DCollection, Poly3DCollection

from ..analyses.strength.rows import stiffness_line
from .mpl import plt
from .summary import write_json
from .tables import markdown, write_csv
from .vtk import write_frame_vtk, write_shell_vtk

#: every row's columns (the first ones those of earlier versions, in their order)
COMMON = ("kind", "member", "group", "section", "case", "case_type", "mode", "reserve_factor")
OLD_TUBE = ("yield_utilisation", "buckling_utilisation", "von_mises_mpa", "axial_n")
OLD_PANEL = ("element", "ply", "criterion", "ply_rf", "core_shear_rf", "wrinkling_rf",
             "dimpling_rf", "interlaminar_rf", "interlaminar_mpa", "flatwise_rf", "buckling_rf")
#: a tube row by hand: the governing station and point, section forces, stresses, allowable
TUBE = ("station_m", "point_deg", "od_mm", "wall_mm", "N_n", "Vy_n", "Vz_n", "T_nm", "My_nm",
        "Mz_nm", "sigma_axial_mpa", "sigma_bending_mpa", "tau_torsion_mpa", "tau_shear_mpa",
        "allowable", "allowable_mpa", "buckling_load_n", "length_m", "buckling_length_m",
        "e_gpa", "yield_mpa", "x_axis", "y_axis", "point_direction", "allowable_source")
#: a panel row by hand: the worst ply's stresses, the strengths and the criterion's terms
PANEL = ("ply_material", "sigma1_mpa", "sigma2_mpa", "tau12_mpa", "xt_mpa", "xc_mpa",
         "yt_mpa", "yc_mpa", "s12_mpa", "criterion_mode", "criterion_a", "criterion_b",
         "criterion_terms")
COLUMNS = COMMON + OLD_TUBE + OLD_PANEL + TUBE + PANEL
#: strength.md's tables: the overview, then per kind the by-hand columns
MD_OVERVIEW = COMMON + ("yield_utilisation", "buckling_utilisation", "von_mises_mpa",
                        "element", "ply")
MD_TUBE = ("member", "case", "reserve_factor", "station_m", "point_deg", "od_mm", "wall_mm",
           "N_n", "Vy_n", "Vz_n", "T_nm", "My_nm", "Mz_nm", "sigma_axial_mpa",
           "sigma_bending_mpa", "tau_torsion_mpa", "tau_shear_mpa", "von_mises_mpa",
           "allowable_mpa", "allowable", "axial_n", "buckling_load_n")
MD_PANEL = ("member", "case", "reserve_factor", "element", "ply", "ply_rf", "sigma1_mpa",
            "sigma2_mpa", "tau12_mpa", "criterion_mode", "criterion_a", "criterion_b",
            "criterion_terms")


def _cells(row: dict, columns=COLUMNS, fmt: str = "{:.8g}") -> list:
    """The row's values in ``columns``; floats with ``fmt`` (the CSV's 8 significant digits:
    enough to redo a row by hand to 1e-7), None empty."""
    out = []
    for k in columns:
        v = row.get(k)
        out.append("" if v is None else fmt.format(v) if isinstance(v, float) else v)
    return out


def _md_tables(rows: list[dict]) -> str:
    """The overview and the tubes' and panels' by-hand tables of ``rows``."""
    def cells(cols, rs):
        return [_cells(r, cols, "{:.4g}") for r in rs]
    text = markdown(list(MD_OVERVIEW), cells(MD_OVERVIEW, rows))
    tubes = [r for r in rows if r["kind"] == "tube" and "N_n" in r]
    if tubes:
        text += ("\nTubes, at the governing station (`station_m` from the member's first "
                 "node) and point round the section (`point_deg` from the local y axis "
                 "towards z): section forces in the member's local axes (N, N m), stresses "
                 "(MPa); von Mises = sqrt((sigma_axial + sigma_bending)^2 + 3 (tau_torsion "
                 "+ tau_shear)^2); RF = min(allowable / von Mises, buckling_load / "
                 "|axial|)\n\n" + markdown(list(MD_TUBE), cells(MD_TUBE, tubes)))
    panels = [r for r in rows if r["kind"] == "panel" and "sigma1_mpa" in r]
    if panels:
        text += ("\nPanels, at the worst element's worst ply (MPa, its 1-2 axes): the "
                 "criterion's terms at the ply's stresses; ply_rf solves a R^2 + b R = 1"
                 "\n\n" + markdown(list(MD_PANEL), cells(MD_PANEL, panels)))
    return text


def by_hand(row: dict) -> str:
    """One line of what redoes ``row``'s reserve factor by hand (the console's)."""
    if row.get("N_n") is not None:
        first = row["member"].split("-")[0]
        text = (f"at {row['station_m']:.3f} m from {first}, {row['point_deg']:g} deg round "
                f"the section: N {row['N_n']:.4g}, Vy {row['Vy_n']:.4g}, Vz {row['Vz_n']:.4g} N, "
                f"T {row['T_nm']:.4g}, My {row['My_nm']:.4g}, Mz {row['Mz_nm']:.4g} N m; "
                f"sigma axial {row['sigma_axial_mpa']:.4g}, bending "
                f"{row['sigma_bending_mpa']:.4g}; tau torsion {row['tau_torsion_mpa']:.4g}, "
                f"shear {row['tau_shear_mpa']:.4g} MPa: von Mises {row['von_mises_mpa']:.4g} "
                f"MPa against the {row['allowable']} {row['allowable_mpa']:.4g} MPa")
        if row["mode"] == "buckling":
            text += (f"; axial {row['axial_n']:.4g} N against the buckling load "
                     f"{row['buckling_load_n']:.4g} N")
        return text + " (strength.csv)"
    if row.get("sigma1_mpa") is not None:
        return (f"element {row['element']}, ply {row['ply']} of {row['ply_material']}: "
                f"sigma1 {row['sigma1_mpa']:.4g}, sigma2 {row['sigma2_mpa']:.4g}, tau12 "
                f"{row['tau12_mpa']:.4g} MPa; {row['criterion']} {row['criterion_terms']}: "
                f"ply RF {row['ply_rf']:.4g} (strength.csv)")
    return "(strength.csv)"


def _brief(row: dict) -> dict:
    return {k: row[k] for k in ("reserve_factor", "member", "kind", "case", "mode", "element")}


def _strength_mask(result) -> np.ndarray:
    """(n_cases,) the cases the pictures and the map count: the strength cases, or every
    case when there are only stiffness cases."""
    mask = result.strength_cases()
    return mask if mask.any() else np.ones_like(mask)


def write_strength(stage: Path, result, vehicle, command: str = "") -> dict:
    """Every file of the module docstring into ``stage``; returns the summary."""
    stage = Path(stage)
    rows = result.rows()
    design = [r for r in rows if r["case_type"] == "strength"]
    stiff = [r for r in rows if r["case_type"] != "strength"]
    note = stiffness_line(result)
    write_csv(stage / "strength.csv", list(COLUMNS), [_cells(r) for r in rows])
    low = result.minimum()
    head = (f"Minimum reserve factor over the strength cases: {low['reserve_factor']:.4g}, "
            f"{low['kind']} {low['member']} ({low['mode']}) in {low['case']!r}.\n"
            if low else "No strength (design) load cases: give --loads-file.\n")
    md = (f"# {result.vehicle} ({result.variant}): the lowest reserve factors\n\n{head}"
          + (f"\nNote: {note}\n" if note else "")
          + "\n## The 20 lowest in the strength cases\n\n" + _md_tables(design[:20]))
    if stiff:
        md += ("\n## The 10 lowest in the stiffness cases (shown, not counted)\n\n"
               + _md_tables(stiff[:10]))
    (stage / "strength.md").write_text(md)
    critical = result.critical()
    write_csv(stage / "critical.csv", list(COLUMNS), [_cells(r) for r in critical.values()])
    frame = vehicle.frame
    index = {n: i for i, n in enumerate(frame.names)}
    lines = np.array([[index[t.name.split("-")[0]], index[t.name.split("-")[1]]]
                      for t in result.tubes])
    mask = _strength_mask(result)
    worst = np.array([t.utilisation()[mask].max() for t in result.tubes])
    write_frame_vtk(stage / "utilisation.vtk", frame.xyz, lines,
                    {"utilisation": worst, "reserve_factor": 1.0 / np.maximum(worst, 1e-300)},
                    f"{result.vehicle} {result.variant} utilisation")
    shells = None
    if result.panels:
        xyz = result.response.chassis.model.xyz
        quads = np.concatenate([p.block.quads for p in result.panels])
        util = np.concatenate([p.utilisation(mask) for p in result.panels])
        ply = np.concatenate([p.check.ply_rf[:, mask].min(axis=1) for p in result.panels])
        panel_id = np.concatenate([np.full(len(p.block.quads), k)
                                   for k, p in enumerate(result.panels)])
        write_shell_vtk(stage / "panels.vtk", xyz, quads,
                        {"utilisation": util,
                         "reserve_factor": 1.0 / np.maximum(util, 1e-300),
                         "ply_reserve_factor": np.minimum(ply, 1e30), "panel": panel_id},
                        f"{result.vehicle} {result.variant} panel utilisation "
                        f"({result.criterion})")
        shells = (xyz[quads], util)
    _plot_frame(frame.xyz, lines, worst, stage / "utilisation.png",
                f"{result.vehicle} ({result.variant}): largest utilisation per tube"
                + (" and panel element" if shells else "")
                + ("" if mask.all() else " (strength cases)"), shells)
    kinds = {k: result.minimum(k) for k in ("tube", "panel")}
    stiff_low = min(stiff, key=lambda r: r["reserve_factor"]) if stiff else {}
    summary = {
        "vehicle": result.vehicle, "variant": result.variant, "command": command,
        "load_cases": [c.name for c in result.cases],
        "case_types": {c.name: t for c, t in zip(result.cases, result.case_types())},
        "minimum_reserve_factor": low.get("reserve_factor"),
        "critical_member": low.get("member"), "critical_case": low.get("case"),
        "critical_mode": low.get("mode"), "critical_kind": low.get("kind"),
        "criterion": result.criterion,
        "minimum_by_kind": {k: _brief(r) for k, r in kinds.items() if r},
        "members_below_1": sorted({r["member"] for r in design if r["reserve_factor"] < 1.0}),
        "stiffness_cases": [c.name for c, t in zip(result.cases, result.case_types())
                            if t != "strength"],
        "stiffness_minimum": _brief(stiff_low) if stiff_low else None,
        "stiffness_members_below_1": sorted({r["member"] for r in stiff
                                             if r["reserve_factor"] < 1.0}),
        "stiffness_note": note,
        "not_checked": result.not_checked,
        "load_case_unbalance": {c.name: {"force": float(f), "moment": float(m)}
                                for c, f, m in zip(result.cases,
                                                   result.response.force_unbalance,
                                                   result.response.moment_unbalance)},
        "worst": design[:20],
        "worst_stiffness": stiff[:10],
    }
    write_json(stage / "summary.json", summary)
    return summary


def _plot_frame(xyz, lines, value, path: Path, title: str, shells=None) -> None:
    """The frame's lines coloured by ``value``; ``shells`` (quad corners (n, 4, 3), values)
    drawn as translucent polygons on the same scale."""
    fig = plt.figure(figsize=(9, 6))
    ax = fig.add_subplot(projection="3d")
    top = max([1.0, float(value.max())] + ([float(shells[1].max())] if shells else []))
    norm = Normalize(0.0, top)
    cmap = colormaps["plasma"]
    segs = xyz[lines]
    if shells is not None:
        ax.add_collection3d(Poly3DCollection(shells[0], facecolors=cmap(norm(shells[1])),
                                             edgecolors="none", alpha=0.75))
    ax.add_collection3d(Line3DCollection(segs, colors=cmap(norm(value)), linewidths=2.5))
    lo, hi = xyz.min(axis=0), xyz.max(axis=0)
    flat = hi - lo < 1e-9                          # a planar frame: give the axis a width
    lo, hi = np.where(flat, lo - 0.05, lo), np.where(flat, hi + 0.05, hi)
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_zlim(hi[2], lo[2])                      # SAE z down: draw up as up
    ax.set_box_aspect(np.maximum(hi - lo, 1e-3))
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("z (m)")
    fig.colorbar(plt.cm.ScalarMappable(norm=norm, cmap=cmap), ax=ax, shrink=0.6,
                 label="utilisation (1 / reserve factor)")
    ax.set_title(title)
    fig.savefig(path, dpi=110)
    plt.close(fig)
