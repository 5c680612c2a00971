"""The outputs of ``chassisfe loads``: ``loadcases.yaml`` (the cases, docs/loadcases.md),
``envelope.csv`` and ``envelope.md`` (per loaded chassis node and force component, the largest
and smallest value over the cases, which case, manoeuvre and time, N), ``ranking.csv`` (the
cases by chassis strain energy, J, with manoeuvre, time and what made the instant critical),
``ffrf_check.csv`` (per distilled instant: the FFRF-vs-static check, analyses/loads/distill.py),
``wheel_loads.csv`` (the quasi-static tyre forces, N, and aligning moments, N m),
``envelope.png`` (the force range per
node) and ``summary.json``."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.loadcases_file import loadcases_text
from .mpl import plt
from .summary import write_json
from .tables import markdown, write_csv


def write_loads(stage: Path, result, command: str = "") -> dict:
    """Every file of the module docstring into ``stage``; returns the summary."""
    stage = Path(stage)
    (stage / "loadcases.yaml").write_text(loadcases_text(result.cases))
    env = result.envelope()
    header = ["node", "held_by", "component", "max_n", "max_manoeuvre", "max_time_s", "max_case",
              "min_n", "min_manoeuvre", "min_time_s", "min_case"]
    rows = [[_cell(r[k]) for k in header] for r in env]
    write_csv(stage / "envelope.csv", header, rows)
    (stage / "envelope.md").write_text(markdown(header, rows) + "\n")
    rank = result.ranking()
    keys = ["case", "manoeuvre", "time_s", "critical", "strain_energy_j", "largest_load_n",
            "force_unbalance", "moment_unbalance"]
    write_csv(stage / "ranking.csv", keys, [[_cell(r[k]) for k in keys] for r in rank])
    checks = [[t.task.label, f"{c.time_s:.6g}", "; ".join(c.reasons), f"{c.ffrf_vs_static:.4g}",
               f"{c.ffrf_vs_basis_static:.4g}", str(c.dynamic_significant),
               f"{c.basis_truncation:.4g}", str(c.truncation_significant),
               f"{c.ffrf_energy_j:.6g}", f"{c.static_energy_j:.6g}",
               f"{c.full_fe_energy_j:.6g}", f"{c.force_unbalance:.3g}",
               f"{c.moment_unbalance:.3g}"]
              for t in result.tasks if t.ok for c in t.distilled.cases]
    write_csv(stage / "ffrf_check.csv",
              ["manoeuvre", "time_s", "critical", "ffrf_vs_static", "ffrf_vs_basis_static",
               "dynamic_significant", "basis_truncation", "truncation_significant",
               "ffrf_energy_j", "static_energy_j", "full_fe_energy_j",
               "force_unbalance", "moment_unbalance"], checks)
    qs = result.quasi_static
    wheel = [[c.state.name, corner, *(f"{x:.6g}" for x in f),
              f"{c.aligning_moment.get(corner, 0.0):.6g}"]
             for c in qs.cases for corner, f in c.tyre_force.items()]
    write_csv(stage / "wheel_loads.csv", ["case", "corner", "fx_n", "fy_n", "fz_n", "mz_nm"],
              wheel)
    _plot_envelope(env, stage / "envelope.png", f"{result.vehicle} ({result.variant})")
    summary = {
        "vehicle": result.vehicle, "variant": result.variant, "command": command,
        "mass_kg": qs.mass_kg, "centre_of_mass_m": qs.centre_of_mass.tolist(),
        "steering": qs.steering,
        "cases": [{"name": c.state.name, "ax_m_per_s2": c.state.ax, "ay_m_per_s2": c.state.ay,
                   "nz": c.state.nz, "wheel_load_n": c.wheel_load,
                   "rack_force_n": c.rack_force, "aligning_moment_nm": c.aligning_moment,
                   "lifted": c.lifted(),
                   "inplane_acceleration": c.inplane_acceleration.tolist(),
                   "iterations": c.iterations, "stray_n": c.stray_n} for c in qs.cases],
        "ranking": rank,
        "max_force_unbalance": float(np.max(result.response.force_unbalance)),
        "batch_wall_s": result.batch_wall_s,
        "manoeuvres": [_task_summary(t) for t in result.tasks],
        # the tasks that failed or did not complete (the command's exit code 3), and the
        # Dask workers that died under a task (it was run again on another)
        "failed_tasks": [t.task.label for t in result.tasks if not t.completed],
        "worker_restarts": sum(t.restarts for t in result.tasks),
    }
    write_json(stage / "summary.json", summary)
    return summary


def _cell(v):
    if v is None:
        return ""
    return f"{v:.6g}" if isinstance(v, float) else v


def _task_summary(t) -> dict:
    """Per manoeuvre task: completed, events, wall and simulated time, the FFRF-vs-static
    check, or the error."""
    out = {"label": t.task.label, "manoeuvre": t.task.manoeuvre,
           "options": {k: (v if isinstance(v, (int, float, str, bool)) else repr(v))
                       for k, v in t.task.overrides}, "task_wall_s": t.wall_s,
           "status": "ok" if t.completed else "failed", "worker_restarts": t.restarts,
           "worker": t.worker}
    if not t.ok:
        return {**out, "completed": False, "error": t.error}
    s = t.distilled.summary
    return {**out, "completed": s["completed"], "stop": s["stop"], "events": s["events"],
            "wall_s": s["wall_s"], "simulated_s": s["simulated_s"], "steps": s["steps"],
            "chassis_modes": s["chassis_modes"], "check": t.distilled.check()}


def _plot_envelope(env: list[dict], path: Path, title: str) -> None:
    nodes = list(dict.fromkeys(r["node"] for r in env))
    fig, ax = plt.subplots(figsize=(max(8, 0.35 * len(nodes)), 5))
    x = np.arange(len(nodes))
    for k, (comp, colour) in enumerate((("fx", "C0"), ("fy", "C1"), ("fz", "C2"))):
        lo = [next(r["min_n"] for r in env if r["node"] == n and r["component"] == comp)
              for n in nodes]
        hi = [next(r["max_n"] for r in env if r["node"] == n and r["component"] == comp)
              for n in nodes]
        ax.vlines(x + (k - 1) * 0.25, lo, hi, colors=colour, lw=4, label=comp)
    ax.axhline(0.0, color="grey", lw=0.6)
    ax.set_xticks(x, nodes, rotation=90, fontsize=7)
    ax.set_ylabel("force on the chassis (N, SAE axes)")
    ax.set_title(f"{title}: load envelope over the design cases")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)
