"""Writers of ``chassisfe study``: every chassis variant's twist and modes with the
comparison tables of the thesis (4.3-4.4, 5.2.1, 5.2.4).

``twist-<variant>/``: the files of report/twist.py; ``modal-<variant>/`` and
``modal-suspension-<variant>/``: those of report/modal.py; ``twist_distribution_<load>N.png``
of all variants at the smallest and largest load; ``variants.csv`` / ``variants.md``: each
variant's mass (kg), first frequencies (Hz) and twist stiffness (N m/deg) through the
suspension (``stiffness_nm_per_deg``, the thesis's supports, Table 4.1) and on rigid spiders
(``spider_stiffness_nm_per_deg``, Riley's; empty without a suspension) (Tables 5.2, 5.6),
with ``variants_on_suspension.csv`` and a section of variants.md for the modes on the
suspension (Tables 5.4, 5.7); ``summary.json`` (with ``wall_s`` and ``cpu_s``, the time by
phase, s, when given). The command builds ``report.html`` from these files
(report/interactive.py).
"""

from __future__ import annotations

import time
from pathlib import Path

from ..fe.classify import FREE_FREE_KINDS, SUSPENSION_KINDS
from . import plots
from .modal import write_modal
from .summary import write_json
from .tables import markdown, write_csv
from .thesis import support
from .twist import write_twist


def write_study(stage: Path, vehicle, twists, studies, spiders, on_suspension,
                wall_s: dict | None = None, started: float | None = None,
                cpu_s: dict | None = None, cpu_started: float | None = None) -> None:
    """All the files above into ``stage``: ``twists`` and ``studies`` one a variant,
    ``spiders`` the spider-corner twists (empty without a suspension), ``on_suspension`` the
    modes on the suspension (empty without one); ``wall_s`` the computing phases' wall times
    (s), completed here with ``writing`` and, from ``started`` (``time.perf_counter()``),
    ``total``; ``cpu_s`` and ``cpu_started`` (``time.process_time()``) the same in CPU
    time (``cpu_s``); summary.json is written last."""
    t_write, c_write = time.perf_counter(), time.process_time()
    for k, (t, s) in enumerate(zip(twists, studies)):
        (stage / f"twist-{t.variant}").mkdir()
        write_twist(stage / f"twist-{t.variant}", t, spiders[k:k + 1])
        (stage / f"modal-{s.variant}").mkdir()
        write_modal(stage / f"modal-{s.variant}", s)
    for m in on_suspension:
        folder = stage / f"modal-suspension-{m.variant}"
        folder.mkdir()
        write_modal(folder, m, {"closed_form_hz": m.closed_form_hz}, SUSPENSION_KINDS,
                    "Modes of the chassis on its suspension")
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
    write_json(stage / "summary.json", summary)
