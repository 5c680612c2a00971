"""The outputs of ``chassisfe optimise`` (docs/optimisation.md): ``gauges.csv`` and
``gauges.md`` (per design group the hand-made, continuous and discrete gauge), ``history.csv``
and ``convergence.png`` (SLSQP iterations), ``pareto.csv`` and ``pareto.png`` (NSGA-II),
``twist.csv`` and ``twist.png`` (the twist distribution per unit torque before and after,
against Rigid), ``summary.json``, and ``vehicle/``: the vehicle folder with the variant
``optimised`` added to its vehicle.yaml, which every other command runs
(``chassisfe twist OUT/vehicle --variant optimised``)."""

from __future__ import annotations

import shutil
from pathlib import Path

import numpy as np
import yaml

from ..analyses.design.optimise import panel_layups, resize_entries
from ..units import INCH
from .mpl import plt
from .summary import write_json
from .tables import markdown, write_csv


def _respond(ev, targets=None) -> dict:
    return {"mass_kg": ev.mass, "twist_nm_per_deg": ev.twist, "twist_support": "spider",
            "torsion_frequency_hz": ev.frequency, "torsion_mode": ev.torsion_mode,
            "min_reserve_factor": ev.min_rf, "ks_utilisation": ev.ks,
            "bay_twist_nm_per_deg": ev.bays, "critical": ev.critical}


def write_vehicle_variant(folder: Path, result, name: str = "optimised") -> None:
    """Copy the vehicle folder's files to ``folder`` and add the variant to vehicle.yaml."""
    src = Path(result.vehicle.folder)
    folder.mkdir(parents=True, exist_ok=True)
    for f in sorted(src.iterdir()):
        if f.is_file() and not f.name.endswith((".py", ".pyc")):
            shutil.copy2(f, folder / f.name)
    entries = resize_entries(result.design, result.discrete.sizes)
    text = (folder / "vehicle.yaml").read_text()
    data = yaml.safe_load(text) or {}
    start = result.vehicle.variant
    lines = [f"  {name}:",
             f'    description: "chassisfe optimise from {start}: least mass gauges '
             f'({Path(result.design.file).name})"']
    new_layups = panel_layups(result.vehicle, result.design, result.discrete.layups)
    if start != "base":          # the variant it started from: its geometry, panels, ...
        spec = {k: v for k, v in (data.get("variants") or {})[start].items()
                if k not in ("description", "resize")}
        if new_layups:           # the design panels as new panels with their new layups
            spec["panels"] = [f"{p}_{name}" if p in new_layups else p
                              for p in spec.get("panels", [])]
            for p, text in new_layups.items():
                data["panels"][f"{p}_{name}"] = {**data["panels"][p], "layup": text}
        lines += ["    " + row for row in yaml.safe_dump(spec, sort_keys=False,
                                                         width=1000).splitlines()]
    lines.append("    resize:")
    for group, old, section in entries:
        frm = f', from: "{old}"' if old is not None else ""
        lines.append(f'      - {{group: {group}{frm}, to: "{section.key}"}}')
    if "variants" not in data:
        text = text.rstrip("\n") + "\nvariants:\n" + "\n".join(lines) + "\n"
    elif list(data)[-1] == "variants" and not new_layups:
        text = text.rstrip("\n") + "\n" + "\n".join(lines) + "\n"
    else:
        variant = yaml.safe_load("\n".join(["x:"] + lines))["x"]
        data["variants"] = {**(data["variants"] or {}), **variant}
        text = "# rewritten by chassisfe optimise\n" + yaml.safe_dump(data, sort_keys=False)
    # one row per new key (two groups may take the same size; the folder's own table may
    # define it already: a key given twice is refused when the folder is read)
    extra = {s.key: s for _, _, s in entries if not s.key.isdigit()}
    table = data.get("sections")
    if table and extra:
        have = {row.split(",")[0].strip() for row in (folder / table).read_text().splitlines()}
        extra = {k: s for k, s in extra.items() if k not in have}
    if extra:
        rows = "".join(f"{k},tube,{s.dims[0] * 1e3:.4f},{s.dims[1] * 1e3:.4f},mm\n"
                       for k, s in extra.items())
        if table:
            with (folder / table).open("a") as handle:
                handle.write(rows)
        else:
            (folder / "sections_optimised.csv").write_text("key,shape,dim1,dim2,units\n" + rows)
            text += "sections: sections_optimised.csv\n"
    (folder / "vehicle.yaml").write_text(text)


def _layup_table(stage: Path, result) -> None:
    """layups.csv / .md: per panel group the hand-made, continuous and discrete layups."""
    model, design = result.model, result.design
    nt = model.n_tube_x
    rows = []
    for g, grp in enumerate(design.panel_groups):
        first = next(p for p in result.vehicle.panels if p.name == grp.panels[0])
        xc = result.continuous.x[nt + 4 * g: nt + 4 * g + 4] * 1e3
        counts, core = result.discrete.plies[g], result.discrete.cores_mm[g]
        rows.append([grp.name, " ".join(grp.panels), first.layup.text,
                     f"{xc[0]:.3f} / {xc[1]:.3f} / {xc[2]:.3f} / {xc[3]:.2f}",
                     f"{counts.n0} / {counts.n45} / {counts.n90} / {core:g}",
                     result.discrete.layups[g]])
    head = ["group", "panels", "initial_layup (first panel)",
            "continuous_mm (t0 / t45 / t90 per face / core)",
            "discrete (plies 0 / 45 / 90 per face / core mm)", "discrete_layup"]
    write_csv(stage / "layups.csv", head, rows)
    (stage / "layups.md").write_text(f"# {result.vehicle.name}: panel layups\n\n"
                                     + markdown(head, rows) + "\n")


def write_optimise(stage: Path, result, command: str = "", variant: bool = True) -> dict:
    """Every file of the module docstring; the ``optimised`` variant of ``stage/vehicle``
    only with ``variant`` (the command leaves it out of an infeasible design unless asked)."""
    stage = Path(stage)
    design, model = result.design, result.model
    x0, xc, xd = model.x0, result.continuous.x, result.discrete.x
    rows = []
    for g, grp in enumerate(design.groups):
        members = int(np.sum(model.member_group == g))
        um = model.unit_mass[2 * g]
        a = lambda x: np.pi * x[2 * g + 1] * (x[2 * g] - x[2 * g + 1])  # noqa: E731
        rows.append([grp.name, " ".join(grp.lines) + (f" ({grp.section})" if grp.section
                                                      else ""),
                     grp.rule or "", members,
                     f"{x0[2 * g] / INCH:.3f} x {x0[2 * g + 1] / INCH:.3f}",
                     f"{xc[2 * g] / INCH:.4f} x {xc[2 * g + 1] / INCH:.4f}",
                     result.discrete.sizes[g].label.replace(" in", ""),
                     f"{um * a(x0):.3f}", f"{um * a(xc):.3f}", f"{um * a(xd):.3f}"])
    head = ["group", "lines", "rule", "members", "initial_in", "continuous_in", "discrete_in",
            "initial_kg", "continuous_kg", "discrete_kg"]
    write_csv(stage / "gauges.csv", head, rows)
    (stage / "gauges.md").write_text(f"# {result.vehicle.name}: tube gauges (OD x wall, in)\n\n"
                                     + markdown(head, rows) + "\n")
    if design.panel_groups:
        _layup_table(stage, result)
    hist = result.continuous.history
    keys = list(hist[0])
    write_csv(stage / "history.csv", keys, [[f"{r[k]:.8g}" if isinstance(r[k], float)
                                              else r[k] for k in keys] for r in hist])
    _convergence(hist, stage / "convergence.png", result)
    _twist(result, stage)
    front = result.pareto
    if front is not None:
        prow = [[f"{m:.4f}", f"{t:.2f}", f"{r:.4f}", f"{f:.3f}",
                 " ".join(design.groups[g].sizes[k].label.replace(" in", "").replace(" ", "")
                          for g, k in enumerate(idx))]
                for m, t, r, f, idx in zip(front.mass, front.twist, front.min_rf,
                                           front.frequency, front.indices)]
        write_csv(stage / "pareto.csv", ["mass_kg", "twist_nm_per_deg", "min_reserve_factor",
                                         "torsion_frequency_hz", "gauges"], prow)
        _pareto(result, stage / "pareto.png")
    if variant:
        write_vehicle_variant(stage / "vehicle", result)
    t = result.targets
    summary = {
        "vehicle": result.vehicle.name, "variant": result.vehicle.variant, "command": command,
        "design": str(design.file), "groups": len(design.groups),
        "variables": len(model.x0), "panel_groups": len(design.panel_groups),
        "load_cases": [c.name for c in model.cases],
        "targets": {"twist_nm_per_deg": t.twist, "torsion_frequency_hz": t.frequency,
                    "bay_twist_nm_per_deg": t.bays, "safety_factor": t.safety_factor,
                    "ks_rho": design.targets.ks_rho, "bays": model.bay_names},
        "initial": _respond(result.initial),
        "rigid": _respond(result.rigid) if result.rigid is not None else None,
        "continuous": {**_respond(result.continuous_eval),
                       "success": result.continuous.success,
                       "message": result.continuous.message,
                       "iterations": result.continuous.iterations,
                       "evaluations": result.continuous.evaluations},
        "discrete": {**_respond(result.discrete.evaluation),
                     "layups": dict(zip([g.name for g in design.panel_groups],
                                        result.discrete.layups)),
                     "feasible": result.discrete.feasible,
                     "evaluations": result.discrete.evaluations,
                     "moves": result.discrete.moves,
                     "gauges": {g.name: s.label for g, s in zip(design.groups,
                                                                result.discrete.sizes)}},
        "mixed_sections_unified": model.mixed,
        "analysis_mesh": {"order": 2, "elements_per_member": design.elements_per_member},
        "checks_at_default_mesh": result.checks,
        "pareto": None if front is None else {
            "points": len(front.mass), "generations": front.generations,
            "evaluations": front.evaluations, "seconds": front.seconds},
        "timings": result.timings,
        "optimised_variant": ({"folder": "vehicle", "name": "optimised"} if variant
                              else None),
        "feasible": bool(result.discrete.feasible),
        "violations": {n: v for n, v in result.violations()},
    }
    write_json(stage / "summary.json", summary)
    return summary


def _convergence(hist, path, result):
    it = [r["iteration"] for r in hist]
    fig, axes = plt.subplots(3, 1, figsize=(7, 7.5), sharex=True)
    axes[0].plot(it, [r["mass_kg"] for r in hist], "o-")
    axes[0].set_ylabel("mass (kg)")
    axes[1].semilogy(it, [max(r["max_violation"], 1e-12) for r in hist], "o-")
    axes[1].set_ylabel("largest violation")
    axes[2].plot(it, [r["min_reserve_factor"] for r in hist], "o-", label="min RF (exact)")
    axes[2].plot(it, [1 / r["ks_utilisation"] for r in hist], "s--", label="1 / KS")
    axes[2].set_ylabel("reserve factor")
    axes[2].set_xlabel("SLSQP iteration")
    axes[2].legend()
    for ax in axes:
        ax.grid(alpha=0.3)
    axes[0].set_title(f"{result.vehicle.name}: continuous gauges (SLSQP)")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def _twist(result, stage):
    model = result.model
    x = model.station_x
    curves = [("initial (hand-made)", result.initial), ("optimised (discrete)",
                                                         result.discrete.evaluation),
              ("continuous", result.continuous_eval)]
    if result.rigid is not None:
        curves.append(("rigid", result.rigid))
    names = [s.name for s in result.vehicle.stations]
    rows = []
    for k, name in enumerate(names):
        rows.append([name, f"{x[k] * 1e3:.1f}"]
                    + [f"{np.degrees(ev.station_angles[k]) * 1e3:.6g}" for _, ev in curves])
    write_csv(stage / "twist.csv", ["station", "x_mm"] + [f"{c}_deg_per_knm".replace(" ", "_")
                                                          for c, _ in curves], rows)
    fig, ax = plt.subplots(figsize=(8, 4.5))
    for label, ev in curves:
        a = np.degrees(ev.station_angles) * 1e3
        ax.plot(x * 1e3, a - a[np.argmin(x)], "o-", label=label)
    top = ax.secondary_xaxis("top")
    top.set_xticks(x * 1e3, names, fontsize=8)
    ax.set_xlabel("x along the chassis (mm, rear to front)")
    ax.set_ylabel("twist relative to the rear (deg per kN m)")
    ax.set_title(f"{result.vehicle.name}: twist distribution (Table 4.1, rigid spiders)")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(stage / "twist.png", dpi=120)
    plt.close(fig)


def _pareto(result, path):
    front = result.pareto
    fig, ax = plt.subplots(figsize=(7, 5))
    if len(front.all_mass):
        ax.plot(front.all_mass, front.all_twist, ".", color="0.8", label="evaluated (feasible)")
    ax.plot(front.mass, front.twist, "o-", label="NSGA-II front")
    for label, ev, mark in (("hand-made", result.initial, "s"),
                            ("continuous", result.continuous_eval, "^"),
                            ("discrete", result.discrete.evaluation, "*")):
        ax.plot(ev.mass, ev.twist, mark, ms=10, label=label)
    ax.set_xlabel("mass (kg)")
    ax.set_ylabel("twist stiffness on rigid spiders (N m / deg)")
    ax.set_title(f"{result.vehicle.name}: mass against twist stiffness (RF >= "
                 f"{result.targets.safety_factor:g})")
    ax.grid(alpha=0.3)
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_refresh(stage: Path, loop, summary: dict) -> dict:
    """The equivalent-static-loads loop's record: ``load_change.json`` and the first run's
    responses in summary.json (``refresh``)."""
    first = loop.first
    summary["refresh"] = {"load_change": loop.change,
                          "first_run": {"continuous": _respond(first.continuous_eval),
                                        "discrete": _respond(first.discrete.evaluation),
                                        "layups": first.discrete.layups,
                                        "gauges": [s.label for s in first.discrete.sizes]}}
    write_json(Path(stage) / "load_change.json", loop.change)
    write_json(Path(stage) / "summary.json", summary)
    return summary
