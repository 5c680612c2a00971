"""``design.yaml``: the design variables and targets of ``chassisfe optimise``
(docs/optimisation.md).

    catalogue: {units: in, sizes: [[0.625, 0.035], [0.75, 0.035], [1.0, 0.065]]}  # OD, wall
    rules:                           # Formula SAE Rules 2021 F.3.4.1: all four minimums
      units: mm                      # od, wall in mm; area mm^2; inertia mm^4
      sizes:
        A: {od: 25.0, wall: 2.0, area: 173, inertia: 11320}
    groups:                          # one gauge each: line-file groups (default: its name)
      FH: {rule: A}
      HOOPS_BRACING: {lines: [FH_BRACE, MH_BRACE], rule: B}
      REAR_RAILS: {lines: [REAR_SIDE], section: "750035"}   # only members of that key
    targets:
      twist_stiffness: {fraction_of_initial: 1.0}            # or {min_nm_per_deg: 2500}
      bay_twist: {fraction_of_rigid: 0.08}                   # optional
      torsion_frequency: {fraction_of_initial: 1.0}          # or {min_hz: 55}
      torsion_separation: {above_suspension_hz: 10}          # optional, over the on-
                                                             # suspension modes
      strength: {safety_factor: 1.5, ks_rho: 50}
    analysis: {elements_per_member: 1, twist_force_n: 600, effective_length: 1.0}
    panels:                          # optional: layups as variables (a variant with panels)
      cores_mm: [6.35, 9.525, 12.7, 19.05]                  # the core catalogue
      plies_per_face: {p0: [1, 12], p45: [2, 12], p90: [1, 8]}   # [min, max] per family
      min_family_fraction: 0.10      # of the plies in each family
      max_equal_in_row: 4
      groups:                        # one layup each: the variant's panels
        FLOOR: [floor_driver, floor_feet_rear, floor_feet_front]

Every error is one line naming the file, the line and the field (``io/yaml_doc.py``).
"""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.design import Design, DesignGroup, PanelGroup, RuleSize, Targets, TubeSize
from ..model.frame import Frame
from ..units import length_factor
from .yaml_doc import YamlDoc, count, mapping, number, read_input

TOP = ("catalogue", "rules", "groups", "targets", "analysis", "panels")
PANELS = ("cores_mm", "plies_per_face", "min_family_fraction", "max_equal_in_row", "groups")
FAMILY_KEYS = {"p0": "0", "p45": "45", "p90": "90"}
TARGETS = ("twist_stiffness", "bay_twist", "torsion_frequency", "torsion_separation",
           "strength")


def _units(doc: YamlDoc, spec: dict, path: tuple) -> float:
    if "units" not in spec:
        raise doc.error(path, "missing field units (in or mm)")
    try:
        return length_factor(str(spec["units"]))
    except InputError as exc:
        raise doc.error(path + ("units",), exc.detail) from None


def _catalogue(doc: YamlDoc, spec) -> tuple[TubeSize, ...]:
    path = ("catalogue",)
    spec = mapping(doc, spec, path, ("units", "sizes"), ("sizes",))
    scale = _units(doc, spec, path)
    sizes = spec["sizes"]
    if not isinstance(sizes, list) or not sizes:
        raise doc.error(path + ("sizes",), "expected a non-empty list of [OD, wall]")
    out = []
    for k, s in enumerate(sizes):
        p = path + ("sizes", k)
        if not isinstance(s, list) or len(s) != 2:
            raise doc.error(p, f"expected [OD, wall], got {s!r}")
        od, wall = (number(doc, v, p + (i,), 0.0, strict=True) * scale for i, v in enumerate(s))
        if not 2 * wall < od:
            raise doc.error(p, f"wall {s[1]} must be less than half the OD {s[0]}")
        size = TubeSize(od, wall)
        if size in out:
            raise doc.error(p, f"size {s!r} appears twice")
        out.append(size)
    return tuple(sorted(out, key=lambda t: (t.area, t.od)))


def _rules(doc: YamlDoc, spec) -> dict[str, RuleSize]:
    if spec is None:
        return {}
    path = ("rules",)
    spec = mapping(doc, spec, path, ("units", "sizes"), ("sizes",))
    scale = _units(doc, spec, path)
    out = {}
    for name, r in mapping(doc, spec["sizes"], path + ("sizes",)).items():
        p = path + ("sizes", name)
        keys = ("od", "wall", "area", "inertia")
        r = mapping(doc, r, p, keys, keys)
        od, wall, area, inertia = (number(doc, r[k], p + (k,)) for k in keys)
        out[str(name)] = RuleSize(str(name), od * scale, wall * scale, area * scale ** 2,
                                  inertia * scale ** 4)
    return out


def _fraction(doc: YamlDoc, spec, path: tuple, absolute: str, fraction: str):
    spec = mapping(doc, spec, path, (absolute, fraction))
    if len(spec) != 1:
        raise doc.error(path, f"give one of {absolute} or {fraction}")
    key = next(iter(spec))
    return key, number(doc, spec[key], path + (key,), 0.0, strict=True)


def _targets(doc: YamlDoc, spec) -> Targets:
    path = ("targets",)
    spec = mapping(doc, spec or {}, path, TARGETS)
    values: dict = {"twist_fraction": None, "frequency_fraction": None}
    if "twist_stiffness" in spec:
        key, v = _fraction(doc, spec["twist_stiffness"], path + ("twist_stiffness",),
                           "min_nm_per_deg", "fraction_of_initial")
        values["twist_nm_per_deg" if key == "min_nm_per_deg" else "twist_fraction"] = v
    if "torsion_frequency" in spec:
        key, v = _fraction(doc, spec["torsion_frequency"], path + ("torsion_frequency",),
                           "min_hz", "fraction_of_initial")
        values["frequency_hz" if key == "min_hz" else "frequency_fraction"] = v
    if "torsion_separation" in spec:
        p = path + ("torsion_separation",)
        sep = mapping(doc, spec["torsion_separation"], p, ("above_suspension_hz",),
                      ("above_suspension_hz",))
        values["frequency_above_suspension_hz"] = number(doc, sep["above_suspension_hz"],
                                                         p + ("above_suspension_hz",), 0.0)
    if "bay_twist" in spec:
        p = path + ("bay_twist",)
        bay = mapping(doc, spec["bay_twist"], p, ("fraction_of_rigid",), ("fraction_of_rigid",))
        values["bay_fraction_of_rigid"] = number(doc, bay["fraction_of_rigid"],
                                                 p + ("fraction_of_rigid",), 0.0, strict=True)
    if "strength" in spec:
        p = path + ("strength",)
        s = mapping(doc, spec["strength"], p, ("safety_factor", "ks_rho"))
        if "safety_factor" in s:
            values["safety_factor"] = number(doc, s["safety_factor"], p + ("safety_factor",),
                                             0.0, strict=True)
        if "ks_rho" in s:
            values["ks_rho"] = number(doc, s["ks_rho"], p + ("ks_rho",), 1.0)
    return Targets(**values)


def _panel_groups(doc: YamlDoc, spec, file: str, panels) -> tuple[PanelGroup, ...]:
    """The ``panels`` section; ``panels`` (the variant's panel names) checks the groups."""
    if spec is None:
        return ()
    path = ("panels",)
    spec = mapping(doc, spec, path, PANELS, ("cores_mm", "groups"))
    cores = spec["cores_mm"]
    if not isinstance(cores, list) or not cores:
        raise doc.error(path + ("cores_mm",), "expected a non-empty list of core thicknesses "
                        "(mm)")
    cores = tuple(sorted({number(doc, c, path + ("cores_mm", k), 0.0, strict=True) * 1e-3
                          for k, c in enumerate(cores)}))
    lo, hi = dict(PanelGroup.__dataclass_fields__["min_plies"].default_factory()), \
        dict(PanelGroup.__dataclass_fields__["max_plies"].default_factory())
    p = path + ("plies_per_face",)
    per_face = mapping(doc, spec.get("plies_per_face") or {}, p, tuple(FAMILY_KEYS))
    for key, fam in FAMILY_KEYS.items():
        if key not in per_face:
            continue
        bounds = per_face[key]
        if not isinstance(bounds, list) or len(bounds) != 2:
            raise doc.error(p + (key,), f"expected [min, max] plies per face, got {bounds!r}")
        lo[fam], hi[fam] = (count(doc, b, p + (key, i), 1 if fam != "45" else 2, 200)
                            for i, b in enumerate(bounds))
        if lo[fam] > hi[fam]:
            raise doc.error(p + (key,), f"min {lo[fam]} is more than max {hi[fam]}")
        if fam == "45" and (lo[fam] % 2 or hi[fam] % 2):
            raise doc.error(p + (key,), "the +-45 plies of a face come in pairs: give even "
                            "numbers")
    fraction = number(doc, spec.get("min_family_fraction", 0.10),
                      path + ("min_family_fraction",), 0.0, maximum=1 / 3)
    run = count(doc, spec.get("max_equal_in_row", 4), path + ("max_equal_in_row",), 1, 200)
    groups = mapping(doc, spec["groups"], path + ("groups",))
    if not groups:
        raise doc.error(path + ("groups",), "expected at least one panel group")
    out, owner = [], {}
    for name, members in groups.items():
        gp = path + ("groups", name)
        if isinstance(members, str):
            members = [members]
        if not isinstance(members, list) or not members:
            raise doc.error(gp, "expected a list of panel names")
        for k, m in enumerate(members):
            if panels is not None and m not in panels:
                raise doc.error(gp + (k,), f"no panel {m!r} in the variant (have: "
                                f"{', '.join(panels) or 'none'})")
            if m in owner:
                raise doc.error(gp + (k,), f"panel {m!r} is already in group {owner[m]!r}")
            owner[m] = str(name)
        out.append(PanelGroup(str(name), tuple(str(m) for m in members), cores, dict(lo),
                              dict(hi), fraction, run, f"{file}:{doc.line(gp)}"))
    return tuple(out)


def parse_design(text: str, file: str = "design.yaml", frame: Frame | None = None,
                 panels=None) -> Design:
    """The design of a design.yaml text; ``frame`` checks the groups against its members
    (every group present, its members tubes, no member in two design groups), ``panels``
    (the variant's panel names) the panel groups."""
    doc = YamlDoc(text, file)
    data = doc.data
    if not isinstance(data, dict):
        raise doc.error((), "expected a mapping (catalogue, rules, groups, targets)", line=1)
    mapping(doc, data, (), TOP)
    for key in ("catalogue", "groups"):
        if key not in data:
            raise doc.error((), f"missing field {key}", line=1)
    catalogue = _catalogue(doc, data["catalogue"])
    rules = _rules(doc, data.get("rules"))
    specs = mapping(doc, data["groups"], ("groups",))
    if not specs:
        raise doc.error(("groups",), "expected at least one design group")
    by_group: dict[str, set] = {}
    if frame is not None:
        for m in frame.members:
            by_group.setdefault(m.group, set()).add(m.section)
    groups, owner = [], {}
    for name, g in specs.items():
        p = ("groups", name)
        g = mapping(doc, g or {}, p, ("lines", "section", "rule"))
        lines = g.get("lines", [name])
        if isinstance(lines, str):
            lines = [lines]
        if not isinstance(lines, list) or not lines:
            raise doc.error(p + ("lines",), "expected a list of line-file group names")
        lines = tuple(str(x) for x in lines)
        section = None if g.get("section") is None else str(g["section"])
        rule = None if g.get("rule") is None else str(g["rule"])
        if rule is not None and rule not in rules:
            raise doc.error(p + ("rule",), f"unknown rule size {rule!r} (have: "
                            f"{', '.join(rules) or 'none: add rules.sizes'})")
        for line in lines:
            if frame is None:
                continue
            if line not in by_group:
                raise doc.error(p + ("lines",), f"no line-file group {line!r} in the frame "
                                f"(have: {', '.join(sorted(by_group))})")
            if section is not None and section not in by_group[line]:
                raise doc.error(p + ("section",), f"group {line!r} has no member of section "
                                f"{section!r} (has: {', '.join(sorted(by_group[line]))})")
            for sec in by_group[line]:
                if section is not None and sec != section:
                    continue
                if frame.sections[sec].shape != "tube":
                    raise doc.error(p + ("lines",), f"group {line!r} section {sec!r} is not "
                                    "a tube")
                if (line, sec) in owner:
                    raise doc.error(p + ("lines",), f"the members of {line!r} (section "
                                    f"{sec}) are already in design group {owner[line, sec]!r}")
                owner[line, sec] = str(name)
        sizes = tuple(s for s in catalogue if rule is None or rules[rule].admits(s))
        if not sizes:
            raise doc.error(p + ("rule",), f"no catalogue size meets every minimum of rule "
                            f"size {rule}")
        groups.append(DesignGroup(str(name), lines, section, rule, sizes,
                                  f"{file}:{doc.line(p)}"))
    analysis = mapping(doc, data.get("analysis") or {}, ("analysis",),
                       ("elements_per_member", "twist_force_n", "effective_length"))
    epm = analysis.get("elements_per_member", 1)
    if isinstance(epm, bool) or not isinstance(epm, int) or epm < 1:
        raise doc.error(("analysis", "elements_per_member"), f"must be a whole number >= 1, "
                        f"got {epm!r}")
    force = number(doc, analysis.get("twist_force_n", 600.0), ("analysis", "twist_force_n"),
                   0.0, strict=True)
    k_len = number(doc, analysis.get("effective_length", 1.0), ("analysis", "effective_length"),
                   0.0, strict=True)
    return Design(catalogue, rules, tuple(groups), _targets(doc, data.get("targets")), epm,
                  force, k_len, file, _panel_groups(doc, data.get("panels"), file, panels))


def load_design(path: str | Path, frame: Frame | None = None, panels=None) -> Design:
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=str(path))
    return parse_design(read_input(path, "design file"), str(path), frame, panels)
