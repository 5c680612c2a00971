"""Writers of ``chassisfe twist`` (static twist distribution, thesis 4.2-4.4, Table 4.1) and
of each variant's twist in ``chassisfe study``.

``twist.csv``: the twist angle (deg, Eq. 4.1) and the exact angle at every station (x in m)
and load (N); ``twist.md``: the stations at the smallest and largest load with the
linearity R^2, the bay stiffness and the overall stiffness (N m/deg) beside the references;
``twist.nc``: the dataset of report/datasets.py (and ``reference-<variant>-<corner model>.nc``
the same of each model drawn beside it); ``twist_distribution_<load>N.png`` at the
smallest and largest load and ``twist_vs_load.png``; ``summary.json``: mass (kg), stiffness
(N m/deg), wall times (s).
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from .datasets import save, twist_dataset
from .summary import write_json
from .tables import markdown, write_csv
from .thesis import support


def write_twist(stage: Path, result, references: list, figures: bool = True) -> None:
    """All the files above into ``stage``; ``references`` (other variants or corner
    models) are drawn beside ``result`` and compared in twist.md; ``figures=False``: no
    PNG (``chassisfe study --figures``)."""
    rows = [[s, f"{x:.6g}", f"{load:g}", f"{a:.6g}", f"{e:.6g}"]
            for s, x, angles, exact in zip(result.stations, result.station_x, result.angle_deg,
                                           result.exact_angle_deg)
            for load, a, e in zip(result.loads_n, angles, exact)]
    write_csv(stage / "twist.csv", ["station", "x_m", "load_n", "angle_deg", "exact_angle_deg"],
              rows)
    lo, hi = result.loads_n[0], result.loads_n[-1]
    table = [[s, f"{x * 1e3:.0f}", f"{a[0]:.4f}", f"{a[-1]:.4f}", f"{e[-1]:.4f}", f"{r2:.6f}"]
             for s, x, a, e, r2 in zip(result.stations, result.station_x, result.angle_deg,
                                       result.exact_angle_deg, result.linearity_r2)]
    bays = [[f"{a}-{b}", "no torque" if np.isnan(k) else f"{k:.0f}"]
            for a, b, k in zip(result.stations[:-1], result.stations[1:],
                               result.bay_stiffness_nm_per_deg)]
    compare = [[r.variant, support(r.suspension), f"{r.mass_kg:.2f}",
                f"{r.stiffness_nm_per_deg:.0f}", f"{r.wheel_stiffness_nm_per_deg:.0f}",
                f"{r.front_angle_deg[-1]:.4f}"]
               for r in [result, *references]]
    text = (f"# Static twist: {result.name} ({result.variant}, {support(result.suspension)})"
            "\n\n"
            f"Loads +Fz at LF and -Fz at RF, {lo:g} to {hi:g} N; LR and RR fixed; UR3 fixed "
            "at LF and RF (Table 4.1). Angle by Eq. 4.1, positive with the left side down.\n\n"
            + markdown(["station", "x (mm)", f"angle at {lo:g} N (deg)",
                        f"angle at {hi:g} N (deg)", f"exact at {hi:g} N (deg)",
                        "linearity R^2"], table)
            + "\n## Bay stiffness (torque / twist across the bay)\n\n"
            + markdown(["bay", "stiffness (N m/deg)"], bays)
            + "\n## Overall, for reference\n\nChassis: torque / twist of the chassis between "
            "the axles (stations interpolated at the wheel centres). Wheel centres: torque / "
            "twist of the front wheel centres, which includes the suspension when the corners "
            "are the suspension.\n\n"
            + markdown(["variant", "corner model", "mass (kg)", "chassis (N m/deg)",
                        "wheel centres (N m/deg)", f"front twist at {hi:g} N (deg)"], compare))
    (stage / "twist.md").write_text(text)
    save(twist_dataset(result), stage / "twist.nc")
    for r in references:
        save(twist_dataset(r), stage / f"reference-{r.variant}-{r.suspension}.nc")
    if figures:
        from . import plots    # matplotlib: imported only when drawn

        curves = [result, *references]
        for load in sorted({lo, hi}):
            plots.twist_distribution(curves, load, stage / f"twist_distribution_{load:g}N.png")
        plots.twist_against_load(result, stage / "twist_vs_load.png")
    write_json(stage / "summary.json", {
        "vehicle": result.name, "variant": result.variant, "suspension": result.suspension,
        "mass_kg": result.mass_kg, "stiffness_nm_per_deg": result.stiffness_nm_per_deg,
        "wheel_stiffness_nm_per_deg": result.wheel_stiffness_nm_per_deg,
        "bay_stiffness_nm_per_deg": {b[0]: (None if np.isnan(k) else float(k)) for b, k in
                                     zip(bays, result.bay_stiffness_nm_per_deg)},
        "linearity_r2_min": float(np.nanmin(result.linearity_r2)) if np.any(
            np.isfinite(result.linearity_r2)) else None,
        "references": {f"{r.variant} ({r.suspension})": r.stiffness_nm_per_deg
                       for r in references},
        "time_s": result.timings,
    })
