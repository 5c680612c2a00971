"""What ``chassisfe new`` writes besides the frame and the suspension, so that the design chain
runs on the folder as written (docs/own-car.md, "A new vehicle folder"):

- :func:`starter_allowables`: the ``allowables:`` of vehicle.yaml for a tube material that
  has none (an Abaqus deck's ``*MATERIAL`` gives no strengths): a steel (E 190-215 GPa,
  rho 7.7-8.1 t/m^3) gets the Formula SAE rules' values for any steel (Rules 2021,
  F.3.4.2: 305 MPa yield, 180 MPa welded); another material gets none and a note, so
  ``chassisfe strength`` asks for them;
- :func:`starter_design`: a ``design.yaml`` for ``chassisfe optimise``: one gauge per line
  group (a deck's ELSET) and tube size, chosen from the common 4130 stock sizes plus the
  frame's own; each group held to the largest F.3.4.1 minimum size (A, B, C) its tubes meet
  now, so that no tube is thinned below the rules' class it has (the team states the classes
  the rules give its primary structure); targets: the twist stiffness and the first torsion
  frequency of the frame as written, every reserve factor >= 1.
"""

from __future__ import annotations

import yaml

from ..model.design import RuleSize, TubeSize
from ..model.frame import Frame
from ..model.materials import FSAE_STEEL_ALLOWABLES, IsotropicMaterial
from ..units import INCH

STEEL_E_PA = (190e9, 215e9)
STEEL_RHO = (7700.0, 8100.0)
#: common 4130 normalised tube, OD x wall (in): the fsae2012 example's catalogue
STOCK_IN = ((0.500, 0.035), (0.625, 0.035), (0.625, 0.049), (0.750, 0.035), (0.750, 0.049),
            (0.750, 0.065), (0.875, 0.035), (0.875, 0.049), (0.875, 0.065), (1.000, 0.035),
            (1.000, 0.049), (1.000, 0.065), (1.000, 0.083), (1.000, 0.095), (1.125, 0.049),
            (1.125, 0.065), (1.250, 0.049), (1.250, 0.065))
#: Formula SAE Rules 2021, F.3.4.1 (mm, mm, mm^2, mm^4): a tube meets all four minimums
RULES_MM = {"A": (25.0, 2.0, 173.0, 11320.0),      # main and front hoops, shoulder bar
            "B": (25.0, 1.2, 114.0, 8509.0),       # bulkhead, hoop bracing, side impact
            "C": (25.0, 1.2, 91.0, 6695.0)}        # bulkhead support, bracing supports


def _steel(mat: IsotropicMaterial) -> bool:
    return (STEEL_E_PA[0] <= mat.E <= STEEL_E_PA[1] and mat.rho is not None
            and STEEL_RHO[0] <= mat.rho <= STEEL_RHO[1])


def starter_allowables(frame: Frame) -> tuple[dict, list[str]]:
    """vehicle.yaml's ``allowables:`` block (MPa) for the tube materials without a yield
    strength, and the notes of what was assumed or left out."""
    used = {m.material or frame.default_material for m in frame.members
            if frame.sections[m.section].shape == "tube"}
    out, notes = {}, []
    for name in sorted(used):
        mat = frame.materials[name]
        if not isinstance(mat, IsotropicMaterial) or mat.yield_strength is not None:
            continue
        if not _steel(mat):
            notes.append(f"allowables: none written for {name} (E {mat.E / 1e9:.0f} GPa is "
                         "not a steel's): give its yield_mpa and welded_yield_mpa in "
                         "vehicle.yaml before chassisfe strength")
            continue
        a = FSAE_STEEL_ALLOWABLES
        out[name] = {"yield_mpa": round(a["yield_strength"] / 1e6, 6),
                     "welded_yield_mpa": round(a["welded_yield"] / 1e6, 6),
                     "ultimate_mpa": round(a["ultimate_strength"] / 1e6, 6),
                     "welded_ultimate_mpa": round(a["welded_ultimate"] / 1e6, 6),
                     "source": f"{a['allowables_source']} (any steel): written by chassisfe "
                               "new, EDIT with your tubes' own"}
        notes.append(f"allowables.{name}: the FSAE rules' steel (F.3.4.2, 305 MPa yield, 180 "
                     "MPa welded): EDIT with your tubes' own")
    return out, notes


def _rules() -> dict[str, RuleSize]:
    return {k: RuleSize(k, od * 1e-3, wall * 1e-3, area * 1e-6, inertia * 1e-12)
            for k, (od, wall, area, inertia) in RULES_MM.items()}


def _mm(value: float) -> float:
    return round(value * 1e3, 4) + 0.0


def starter_design(frame: Frame) -> tuple[str, list[str]]:
    """The text of a starting design.yaml for ``frame`` (module doc) and its notes."""
    groups: dict[str, set] = {}
    for m in frame.members:
        if frame.sections[m.section].shape == "tube":
            groups.setdefault(m.group, set()).add(m.section)
    sizes = [TubeSize(od * INCH, wall * INCH) for od, wall in STOCK_IN]
    for g in groups.values():
        for key in g:
            od, wall = frame.sections[key].dims
            if not any(abs(s.od - od) < 1e-7 and abs(s.wall - wall) < 1e-7 for s in sizes):
                sizes.append(TubeSize(od, wall))
    sizes.sort(key=lambda s: (s.area, s.od))
    rules = _rules()
    spec: dict[str, dict] = {}
    held: dict[str, list[str]] = {}
    for group in sorted(groups):
        keys = sorted(groups[group])
        for key in keys:
            od, wall = frame.sections[key].dims
            rule = next((r for r in rules.values() if r.admits(TubeSize(od, wall), 1e-6)),
                        None)
            name = group or "UNGROUPED"          # a deck's element in no ELSET
            entry: dict[str, object] = {} if group else {"lines": [group]}
            if len(keys) > 1:
                name, entry = f"{name}_{key}", {"lines": [group], "section": key}
            if rule is not None:
                entry["rule"] = rule.name
                held.setdefault(rule.name, []).append(name)
            spec[name] = entry
    design = {"catalogue": {"units": "mm", "sizes": [[_mm(s.od), _mm(s.wall)] for s in sizes]},
              "rules": {"units": "mm", "sizes": {k: dict(zip(("od", "wall", "area", "inertia"),
                                                             v))
                                                 for k, v in RULES_MM.items()}},
              "groups": spec,
              "targets": {"twist_stiffness": {"fraction_of_initial": 1.0},
                          "torsion_frequency": {"fraction_of_initial": 1.0},
                          "strength": {"safety_factor": 1.0, "ks_rho": 100}},
              "analysis": {"elements_per_member": 1, "twist_force_n": 600,
                           "effective_length": 1.0}}
    notes = [f"design.yaml: {len(spec)} gauges; held to F.3.4.1 size "
             + "; ".join(f"{k}: {', '.join(sorted(set(v)))}" for k, v in sorted(held.items()))
             + " (the largest size each meets now): EDIT to the classes the rules give them"
             if held else f"design.yaml: {len(spec)} gauges, none meets an F.3.4.1 size: "
             "EDIT the rule of each primary-structure group"]
    head = ("# Written by chassisfe new: the design of chassisfe optimise (docs/optimisation.md)\n"
            "# to EDIT. One gauge per line group and tube size, from the common 4130 stock\n"
            "# sizes and the frame's own; each group held to the largest Formula SAE F.3.4.1\n"
            "# size its tubes meet now (state the classes the rules give your primary\n"
            "# structure); targets: the frame's twist stiffness and torsion frequency as\n"
            "# written, every reserve factor >= 1.\n")
    return head + yaml.safe_dump(design, sort_keys=False, default_flow_style=None), notes
