"""Does a tailored layup raise the torsion frequency by 20 Hz? (docs/optimisation.md)

    python benchmarks/layup_frequency.py [--json out.json] [--factors 1.0,1.2] [--layups-only]
                        # default JSON: benchmarks/results/layup_frequency[_layups_only].json

On the example's Semi-monocoque (``design_semimonocoque.yaml``, its quasi-static cases and
the twist case): the hand-made car's first free-free torsion frequency, then the most the
continuous relaxation reaches at mass <= factor x the hand-made mass
(``analyses/design/frequency_study.py``), with the tubes fixed (layups only) and with tubes and
layups, and each point's rounded-up discrete design evaluated exactly. A study, not a speed
measurement: it prints the table the docs quote, with the wall time and load average.
"""

from __future__ import annotations

import os
import time

from conditions import Run, json_path, parser
from semimonocoque import sizing_inputs


def main(argv: list[str] | None = None) -> None:
    ap = parser(__doc__, "layup_frequency")
    ap.add_argument("--factors", default="1.0,1.2",
                    help="mass caps as factors of the hand-made mass (default 1.0,1.2)")
    ap.add_argument("--layups-only", action="store_true", help="only with the tubes fixed")
    args = ap.parse_args(argv)
    path = json_path(args, "layup_frequency", "layups_only" if args.layups_only else "")
    run = Run("layup_frequency")
    from chassisfe.analyses.design import frequency_study
    from chassisfe.analyses.design.sizing import SizingModel

    factors = [float(f) for f in args.factors.split(",")]
    vehicle, design, cases = sizing_inputs()
    t0 = time.perf_counter()
    model = SizingModel(vehicle, design, cases)
    initial = model.evaluate(model.x0, False, model.panel_c0)
    rows = [{"design": "hand-made", "mass_cap_kg": None, "mass_kg": initial.mass,
             "torsion_hz": initial.frequency, "twist_nm_per_deg": initial.twist,
             "min_rf_tubes": initial.min_rf}]
    kinds = (True,) if args.layups_only else (True, False)
    for fixed, factor in [(f, m) for m in factors for f in kinds]:
        for p in frequency_study.frequency_front(model, initial, design.targets.safety_factor,
                                                 [factor], tubes_fixed=fixed):
            for label, ev in (("continuous", p.continuous), ("discrete", p.discrete)):
                rows.append({"design": f"{'layups only' if fixed else 'tubes + layups'}, "
                                       f"{label}", "mass_cap_kg": p.mass_cap,
                             "mass_kg": ev.mass, "torsion_hz": ev.frequency,
                             "twist_nm_per_deg": ev.twist, "min_rf_tubes": ev.min_rf,
                             "gain_hz": ev.frequency - initial.frequency,
                             "iterations": p.iterations, "success": p.success})
            print(rows[-2], rows[-1], flush=True)
    out = {"rows": rows, "seconds": time.perf_counter() - t0, "cpus": os.cpu_count(),
           "load_average": os.getloadavg()[0]}
    for r in rows:
        print(f"{r['design']:32s} cap {r['mass_cap_kg'] or 0:7.2f}  {r['mass_kg']:7.3f} kg  "
              f"{r['torsion_hz']:7.2f} Hz  {r['twist_nm_per_deg']:7.0f} N m/deg  "
              f"RF {r['min_rf_tubes']:.3f}")
    print(f"{out['seconds']:.0f} s, load average {out['load_average']:.1f}")
    run.write(path, out)


if __name__ == "__main__":
    main()
