"""The example's Semi-monocoque sizing set-up the layup benchmarks share (not a benchmark
itself): the variant, its ``design_semimonocoque.yaml`` and the quasi-static standard
states' load cases."""

from __future__ import annotations

from pathlib import Path

EXAMPLE = Path(__file__).resolve().parents[1] / "examples" / "fsae2012"


def sizing_inputs():
    """(vehicle, design, load cases) of the Semi-monocoque's layup sizing."""
    from chassisfe.analyses.loads import quasi_static
    from chassisfe.io.design_file import load_design
    from chassisfe.io.vehicle_folder import load_vehicle

    vehicle = load_vehicle(EXAMPLE).with_variant("semimonocoque")
    design = load_design(EXAMPLE / "design_semimonocoque.yaml", vehicle.frame,
                         [p.name for p in vehicle.panels])
    cases = [c.load_case for c in quasi_static.run(vehicle).cases]
    return vehicle, design, cases
