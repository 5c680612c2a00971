"""Writers of ``chassisfe modal`` (free-free modes, thesis 5.1.2, Table 5.2; modes on the
suspension, Tables 5.1, 5.4) and of each variant's modes in ``chassisfe study``.

``modes.csv``: every mode (the rigid-body ones first): frequency in Hz, kind, generalized
mass and the effective masses (kg) and inertias (kg m^2) about x, y, z; ``modes.md``: the
first mode of each kind and the same table in Markdown; ``modal.nc``: the dataset of
report/datasets.py; ``mode_NN_<kind>.vtk``: each elastic mode shape on the beam elements
(with the panels' shells as polygons and the shape as point data ``mode_shape``, which
ParaView's Warp by Vector animates; legacy VTK, report/vtk.py; coordinates in m);
``mode_NN_<kind>.png``: the first mode of each kind; ``summary.json``: mass (kg), model size,
first frequencies (Hz), wall times (s).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analyses.modal.free_free import ModalStudy
from ..fe.classify import FREE_FREE_KINDS, SUSPENSION_KINDS
from .datasets import modal_dataset, save
from .summary import write_json
from .tables import markdown, write_csv
from .vtk import vtk_geometry, write_mode_vtk

MODES_HEADER = ["mode", "frequency_hz", "kind", "generalized_mass", "effective_mass_x",
                "effective_mass_y", "effective_mass_z", "effective_inertia_rx",
                "effective_inertia_ry", "effective_inertia_rz"]


def mode_rows(study: ModalStudy) -> list[list]:
    """Rows of modes.csv: the rigid-body modes, then the elastic ones with their kind."""
    m = study.modes
    rows = []
    if m.rigid_generalized_mass is None:
        raise ValueError("the modal result has no rigid-body generalized masses")
    for i, (f, gm) in enumerate(zip(m.rigid_frequencies_hz, m.rigid_generalized_mass)):
        rows.append([i + 1, f"{f:.6g}", "rigid", f"{gm:.6g}", "", "", "", "", "", ""])
    # an effective mass below 1e-9 of its column's largest is round-off (a symmetric car's
    # antisymmetric mode has none in x, z, ry): printed as 0
    eff_all = np.nan_to_num(np.asarray(m.effective_mass, dtype=float))
    scale = np.abs(eff_all).max(axis=0, initial=0.0) if eff_all.size else np.zeros(6)
    for i, (f, kind, gm, eff) in enumerate(zip(study.frequencies_hz, study.kinds,
                                               m.generalized_mass, m.effective_mass)):
        shown = np.where(np.abs(eff) < 1e-9 * scale, 0.0, eff)
        rows.append([m.n_rigid + i + 1, f"{f:.6g}", kind, f"{gm:.6g}",
                     *(f"{e:.4g}" for e in shown)])
    return rows


def write_modal(stage: Path, study, extra_summary: dict | None = None,
                kinds=FREE_FREE_KINDS, title: str = "Free-free modes",
                extra_text: str = "", figures: bool = True) -> None:
    """All the files above into ``stage``; ``kinds`` are listed under 'First modes of each
    kind', ``extra_text`` (Markdown) follows that list, ``extra_summary`` extends
    summary.json; ``figures=False``: no PNG (``chassisfe study --figures``)."""
    header = MODES_HEADER
    rows = mode_rows(study)
    write_csv(stage / "modes.csv", header, rows)
    first = [[k.replace("_", " "), study.first[k][0], study.first[k][1]] if k in study.first
             else [k.replace("_", " "), "-", f"not in the first {len(study.kinds)} modes"]
             for k in kinds]
    text = (f"# {title}: {study.name} ({study.variant})\n\nMass {study.mass_kg:.2f} kg, "
            f"{study.modes.n_rigid} rigid-body modes (expected {study.modes.expected_rigid}).\n\n"
            "## First modes of each kind\n\n"
            + markdown(["mode", "elastic mode no.", "frequency (Hz)"], first)
            + extra_text + "\n## All modes\n\n" + markdown(header, rows))
    (stage / "modes.md").write_text(text)
    save(modal_dataset(study), stage / "modal.nc")
    model = study.chassis.model
    u = study.node_translations()
    lines = element_lines(model)
    quads = shell_quads(model)
    geometry = vtk_geometry(model.xyz, lines, quads)    # the same mesh for every mode
    for i, kind in enumerate(study.kinds):
        write_mode_vtk(stage / f"mode_{i + 1:02d}_{kind}.vtk", model.xyz, lines,
                       {"mode_shape": u[:, :, i]}, quads,
                       title=f"{study.name} mode {i + 1} {kind} {study.frequencies_hz[i]:.3f} Hz",
                       geometry=geometry)
    if figures:
        from . import plots    # matplotlib: imported only when drawn

        plots.mode_shapes(model.xyz, lines, [
            (u[:, :, number - 1], f"{study.name} ({study.variant}): first "
             f"{kind.replace('_', ' ')}, {freq:.1f} Hz", stage / f"mode_{number:02d}_{kind}.png")
            for kind, (number, freq) in study.first.items()])
    summary = {
        "vehicle": study.name, "variant": study.variant, "mass_kg": study.mass_kg,
        "n_nodes": model.n_nodes, "n_dof": model.n_dof,
        "n_elements": int(sum(len(b.nodes) for b in model.blocks if hasattr(b, "nodes")
                              and getattr(b, "order", None))),
        "n_rigid_modes": study.modes.n_rigid,
        "first_modes_hz": {k: v[1] for k, v in study.first.items()},
        "time_s": study.timings,
    }
    summary.update(extra_summary or {})
    write_json(stage / "summary.json", summary)


def write_suspension_modal(stage: Path, study, aboard, without=None) -> None:
    """``chassisfe modal --with-suspension``: the files of :func:`write_modal` for the modes
    on the suspension, with the rigid-chassis closed form (Hz) in modes.md and summary.json,
    the motion ratios, the occupants ``aboard`` and the wheel rates (N/mm); ``without``: the
    same car's modes without the occupants (the thesis's model, Table 5.7), their first
    frequencies in summary.json ``without_occupants`` and a table of modes.md."""
    rows = [[k, f"{study.first[k][1]:.2f}" if k in study.first else "-", f"{f:.2f}"]
            for k, f in study.closed_form_hz.items()]
    text = (f"\nOccupants: {', '.join(aboard) or 'none'} (docs/tyres-and-masses.md).\n"
            "\n## Rigid-chassis closed form (wheel rate k MR^2 in series with the tyre)\n\n"
            "The connector tyre holds each contact patch on its kingpin line (3.4.6), which "
            "the textbook wheel rate ignores; see docs/suspension-modes.md.\n\n"
            + markdown(["mode", "FE (Hz)", "closed form (Hz)"], rows))
    roll = {}
    if study.roll is not None:
        b = study.roll
        roll = {"frequency_hz": b.frequency_hz, "stiffness_nm_per_rad": b.stiffness,
                "closed_stiffness_nm_per_rad": b.closed_stiffness,
                "inertia_sprung_kgm2": b.inertia_sprung,
                "inertia_unsprung_kgm2": b.inertia_unsprung,
                "inertia_cg_kgm2": b.inertia_cg, "inertia_about_axis_kgm2": b.inertia_axis,
                "roll_axis_z_m": b.axis_z,
                "closed_form_about_axis_hz": b.closed_form_about_axis_hz}
        text += ("\n## The roll mode as a Rayleigh quotient (per unit chassis roll)\n\n"
                 + markdown(["quantity", "FE", "closed form"], [
                     ["roll stiffness (N m/rad)", f"{b.stiffness:.0f}",
                      f"{b.closed_stiffness:.0f} (sum k_w dy^2)"],
                     ["sprung inertia (kg m^2)", f"{b.inertia_sprung:.3f}",
                      f"{b.inertia_cg:.3f} about its centre of mass, {b.inertia_axis:.3f} "
                      "about the roll axis"],
                     ["unsprung inertia (kg m^2)", f"{b.inertia_unsprung:.3f}", "-"],
                     ["roll axis height (SAE z, mm)", f"{b.axis_z * 1e3:.1f}", "-"],
                     ["frequency (Hz)", f"{b.frequency_hz:.2f}",
                      f"{b.closed_form_about_axis_hz:.2f} about the axis with the unsprung "
                      f"inertia, {study.closed_form_hz['roll']:.2f} about the centre of "
                      "mass"]]))
    extra = {}
    if without is not None:
        extra["without_occupants"] = {
            "first_modes_hz": {k: v[1] for k, v in without.first.items()},
            "mass_kg": without.mass_kg}
        text += (f"\n## Without {', '.join(aboard)} (the thesis's model, Table 5.7)\n\n"
                 + markdown(["mode", "with them (Hz)", "without (Hz)"],
                            [[k, f"{study.first[k][1]:.2f}" if k in study.first else "-",
                              f"{without.first[k][1]:.2f}" if k in without.first else "-"]
                             for k in SUSPENSION_KINDS]))
    write_modal(stage, study, {**extra, "closed_form_hz": study.closed_form_hz, "roll": roll,
                               "motion_ratios": study.motion_ratios,
                               "occupants": list(aboard),
                               "wheel_rates_n_per_mm": {
                                   k: v / 1e3 for k, v in study.wheel_rates_n_per_m.items()}},
                SUSPENSION_KINDS, "Modes of the chassis on its suspension", text)


def element_lines(model) -> np.ndarray:
    """Segments for drawing: each beam element's consecutive node pairs."""
    segs = []
    for b in model.blocks:
        if getattr(b, "order", None):
            nodes = b.nodes
            for k in range(nodes.shape[1] - 1):
                segs.append(nodes[:, k:k + 2])
    return np.concatenate(segs) if segs else np.zeros((0, 2), int)


def shell_quads(model) -> np.ndarray:
    """Every shell element's four nodes (the panels), for drawing."""
    quads = [b.quads for b in model.blocks if getattr(b, "quads", None) is not None]
    return np.concatenate(quads) if quads else np.zeros((0, 4), int)
