"""Writers of ``chassisfe study``: every chassis variant's twist and modes with the
comparison tables of the thesis (4.3-4.4, 5.2.1, 5.2.4).

``twist-<variant>/``: the files of report/twist.py; ``modal-<variant>/`` and
``modal-suspension-<variant>/``: those of report/modal.py (their PNGs with ``figures="all"``);
``twist_distribution_<load>N.png`` of all variants at the smallest and largest load (with
``figures`` ``png`` or ``all``); ``variants.csv`` / ``variants.md``: each
variant's mass (kg), first frequencies (Hz) and twist stiffness (N m/deg) through the
suspension (``stiffness_nm_per_deg``, the thesis's supports, Table 4.1) and on rigid spiders
(``spider_stiffness_nm_per_deg``, Riley's; empty without a suspension) (Tables 5.2, 5.6),
with ``variants_on_suspension.csv`` and a section of variants.md for the modes on the
suspension (Tables 5.4, 5.7); ``summary.json`` (with ``wall_s`` and ``cpu_s``, the time by
phase, s, when given: ``load``, ``variants`` (the variants' analyses, side by side on the
command's Dask workers), ``writing``, ``report``, ``total``; ``phases_s``, the variants' times
summed by phase, and ``variants_s``, each variant's time by phase). The command builds
``report.html`` from these files (report/interactive.py) and adds its time to summary.json
(:func:`write_timings`).
"""

from __future__ import annotations

import json
import time
from pathlib import Path

from ..fe.classify import FREE_FREE_KINDS, SUSPENSION_KINDS
from .modal import write_modal
from .summary import write_json
from .tables import markdown, write_csv
from .thesis import support
from .twist import write_twist

FIGURE_LEVELS = ("none", "png", "all")


def write_study(stage: Path, vehicle, twists, studies, spiders, on_suspension,
                wall_s: dict | None = None, started: float | None = None,
                cpu_s: dict | None = None, cpu_started: float | None = None,
                figures: str = "all", variant_times: dict | None = None,
                phase_times: dict | None = None) -> None:
    """All the files above into ``stage``: ``twists`` and ``studies`` one a variant,
    ``spiders`` the spider-corner twists (empty without a suspension), ``on_suspension`` the
    modes on the suspension (empty without one); ``wall_s`` the computing phases' wall times
    (s), completed here with ``writing`` and, from ``started`` (``time.perf_counter()``),
    ``total``; ``cpu_s`` and ``cpu_started`` (``time.process_time()``) the same in CPU
    time (``cpu_s``); ``figures``: ``none``, ``png`` or ``all`` (module docstring);
    ``variant_times``: {variant: {"wall_s": {phase: s}, "cpu_s": {phase: s}}}, in
    summary.json as ``variants_s``; ``phase_times``: {"wall_s": {phase: s}, "cpu_s": ...,
    "workers": n}, the variants' times summed by phase, as ``phases_s``; summary.json is
    written last."""
    if figures not in FIGURE_LEVELS:
        raise ValueError(f"figures must be one of {FIGURE_LEVELS}, got {figures!r}")
    every = figures == "all"
    t_write, c_write = time.perf_counter(), time.process_time()
    for k, (t, s) in enumerate(zip(twists, studies)):
        (stage / f"twist-{t.variant}").mkdir()
        write_twist(stage / f"twist-{t.variant}", t, spiders[k:k + 1], figures=every)
        (stage / f"modal-{s.variant}").mkdir()
        write_modal(stage / f"modal-{s.variant}", s, figures=every)
    for m in on_suspension:
        folder = stage / f"modal-suspension-{m.variant}"
        folder.mkdir()
        write_modal(folder, m, {"closed_form_hz": m.closed_form_hz}, SUSPENSION_KINDS,
                    "Modes of the chassis on its suspension", figures=every)
    if figures != "none":
        from . import plots    # matplotlib: imported only when drawn

        for load in (twists[0].loads_n[0], twists[0].loads_n[-1]):
            plots.twist_distribution(twists + spiders, load,
                                     stage / f"twist_distribution_{load:g}N.png")
    header = ["variant", "mass_kg", "twisting_hz", "lateral_bending_hz", "bending_hz",
              "stiffness_nm_per_deg", "spider_stiffness_nm_per_deg"]
    rows = []
    spider = {r.variant: r for r in spiders}
    for t, s in zip(twists, studies):
        rows.append([s.variant, f"{s.mass_kg:.2f}",
                     *(f"{s.first[k][1]:.1f}" if k in s.first else "N/A"
                       for k in FREE_FREE_KINDS), f"{t.stiffness_nm_per_deg:.0f}",
                     f"{spider[s.variant].stiffness_nm_per_deg:.0f}" if s.variant in spider
                     else ""])
    write_csv(stage / "variants.csv", header, rows)
    corner = twists[0].suspension
    md_header = ["variant", "mass (kg)", "twisting (Hz)", "lateral bending (Hz)",
                 "bending (Hz)", f"twist stiffness {support(corner)} (N m/deg)",
                 f"twist stiffness {support('spider')} (N m/deg)"]
    (stage / "variants.md").write_text(
        f"# {vehicle.name}: chassis variants (like Tables 5.2 and 5.6)\n\n"
        + markdown(md_header, rows))
    sus_header = ["variant", "heave (Hz)", "pitch (Hz)", "roll (Hz)", "twisting (Hz)",
                  "lateral bending (Hz)", "bending (Hz)"]
    sus_rows = [[m.variant, *(f"{m.first[k][1]:.1f}" if k in m.first else "N/A"
                              for k in SUSPENSION_KINDS)] for m in on_suspension]
    if sus_rows:
        write_csv(stage / "variants_on_suspension.csv",
                  ["variant", *(f"{k}_hz" for k in SUSPENSION_KINDS)], sus_rows)
        with (stage / "variants.md").open("a") as handle:
            handle.write("\n## On the suspension, ground pinned (like Tables 5.4 and 5.7)\n\n"
                         + markdown(sus_header, sus_rows))
    summary = {
        "vehicle": vehicle.name,
        "variants": {s.variant: {"mass_kg": s.mass_kg,
                                 "first_modes_hz": {k: v[1] for k, v in s.first.items()},
                                 "stiffness_nm_per_deg": t.stiffness_nm_per_deg,
                                 "stiffness_support": t.suspension,
                                 **({"spider_stiffness_nm_per_deg":
                                     spider[s.variant].stiffness_nm_per_deg}
                                    if s.variant in spider else {})}
                     for t, s in zip(twists, studies)}}
    if wall_s is not None:
        now = time.perf_counter()
        summary["wall_s"] = {**wall_s, "writing": now - t_write,
                             **({"total": now - started} if started is not None else {})}
    if cpu_s is not None:
        now = time.process_time()
        summary["cpu_s"] = {**cpu_s, "writing": now - c_write,
                            **({"total": now - cpu_started} if cpu_started is not None else {})}
    if variant_times is not None:
        summary["variants_s"] = variant_times
    if phase_times is not None:
        summary["phases_s"] = phase_times
    write_json(stage / "summary.json", summary)


def write_timings(stage: Path, report_wall: float, report_cpu: float,
                  started: float | None = None, cpu_started: float | None = None) -> dict:
    """Add the report page's build time (``report``, s) to summary.json's ``wall_s`` and
    ``cpu_s`` (written by :func:`write_study`, read by the page for the vehicle's name) and
    their ``total`` from ``started`` / ``cpu_started`` (``time.perf_counter()``,
    ``time.process_time()``); returns {"wall_s": ..., "cpu_s": ...}."""
    path = stage / "summary.json"
    summary = json.loads(path.read_text())
    now, cpu_now = time.perf_counter(), time.process_time()
    for key, value, start, clock in (("wall_s", report_wall, started, now),
                                     ("cpu_s", report_cpu, cpu_started, cpu_now)):
        phases = {k: v for k, v in summary.get(key, {}).items() if k != "total"}
        phases["report"] = value
        if start is not None:
            phases["total"] = clock - start
        summary[key] = phases
    write_json(path, summary)
    return {"wall_s": summary["wall_s"], "cpu_s": summary["cpu_s"]}
