"""``loadcases.yaml``: design load cases on the chassis (docs/loadcases.md), written by
``chassisfe loads`` or by hand, read by every analysis that needs loads (strength,
optimisation): a design iteration needs no manoeuvre.

    units: SI                  # N, N m, m/s^2, rad/s^2, rad/s; SAE axes (x fwd, y right, z down)
    load_cases:
      - name: 2 g braking
        source: {kind: quasi-static, ax_m_per_s2: -19.6133, ay_m_per_s2: 0.0, nz: 1.0}
        acceleration: [-19.6133, 0.0, 0.0]      # of the chassis centre of mass
        angular_acceleration: [0.0, 0.0, 0.0]   # optional
        angular_velocity: [0.0, 0.0, 0.0]       # optional
        gravity: [0.0, 0.0, 9.80665]            # optional (this value)
        loads:                                  # on the chassis, at its nodes
          FLCAF1: [fx, fy, fz]                  # or [fx, fy, fz, mx, my, mz]

Every error is one line naming the file, the line and the field (``io/yaml_doc.py``).
"""

from __future__ import annotations

import math
from pathlib import Path

import yaml

from ..errors import InputError
from ..model.loadcases import GRAVITY_SAE, LoadCase
from .yaml_doc import YamlDoc, read_input

LOADCASES_MAX_MB = 20.0     # MB: the largest loadcases.yaml read (load_loadcases)
CASE_KEYS = ("name", "source", "acceleration", "angular_acceleration", "angular_velocity",
             "gravity", "loads")


def _vector(doc: YamlDoc, value, path: tuple, sizes=(3,)) -> tuple[float, ...]:
    if not isinstance(value, list) or len(value) not in sizes:
        raise doc.error(path, f"expected a list of {' or '.join(map(str, sizes))} numbers, "
                              f"got {value!r}")
    out = []
    for k, v in enumerate(value):
        if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
            raise doc.error(path + (k,), f"must be a finite number, got {v!r}")
        out.append(float(v))
    return tuple(out) + (0.0,) * (max(sizes) - len(out))


def parse_loadcases(text: str, file: str = "loadcases.yaml", nodes=None) -> list[LoadCase]:
    """The cases of a loadcases.yaml text; ``nodes`` (names) checks the load nodes."""
    doc = YamlDoc(text, file)
    data = doc.data
    if not isinstance(data, dict):
        raise doc.error((), "expected a mapping with units and load_cases", line=1)
    for key in data:
        if key not in ("units", "load_cases"):
            raise doc.error((key,), "unknown key (known: units, load_cases)")
    if data.get("units") != "SI":
        raise doc.error(("units",), f"units must be SI (N, m, s), got {data.get('units')!r}",
                        line=None if "units" in data else 1)
    cases = data.get("load_cases")
    if not isinstance(cases, list) or not cases:
        raise doc.error(("load_cases",), "expected a non-empty list of load cases",
                        line=None if "load_cases" in data else 1)
    known = set(nodes) if nodes is not None else None
    out, names = [], set()
    for i, c in enumerate(cases):
        path = ("load_cases", i)
        if not isinstance(c, dict):
            raise doc.error(path, "expected a mapping (name, loads, acceleration, ...)")
        for key in c:
            if key not in CASE_KEYS:
                raise doc.error(path + (key,), f"unknown key (known: {', '.join(CASE_KEYS)})")
        name = c.get("name")
        if not isinstance(name, str) or not name.strip():
            raise doc.error(path + ("name",), "every load case needs a name")
        if name in names:
            raise doc.error(path + ("name",), f"load case {name!r} appears twice")
        names.add(name)
        loads = c.get("loads", {})
        if not isinstance(loads, dict):
            raise doc.error(path + ("loads",), "expected a mapping of node names to forces")
        values = {}
        for node, v in loads.items():
            if known is not None and str(node) not in known:
                raise doc.error(path + ("loads", node), f"node {node!r} is not a chassis node")
            values[str(node)] = _vector(doc, v, path + ("loads", node), (3, 6))
        vec = {k: _vector(doc, c[k], path + (k,)) for k in
               ("acceleration", "angular_acceleration", "angular_velocity", "gravity")
               if k in c}
        source = c.get("source", {})
        if not isinstance(source, dict):
            raise doc.error(path + ("source",), "expected a mapping")
        out.append(LoadCase(name, values, vec.get("acceleration", (0.0, 0.0, 0.0)),
                            vec.get("angular_acceleration", (0.0, 0.0, 0.0)),
                            vec.get("angular_velocity", (0.0, 0.0, 0.0)),
                            vec.get("gravity", GRAVITY_SAE), dict(source)))
    return out


def load_loadcases(path: str | Path, nodes=None) -> list[LoadCase]:
    path = Path(path)
    if not path.is_file():
        raise InputError("file not found", file=str(path))
    # ~3 kB a case: 20 MB is ~6000 cases, parsed (with its line numbers) in about 1.5 min
    return parse_loadcases(read_input(path, "loadcases file", max_mb=LOADCASES_MAX_MB),
                           str(path), nodes)


def loadcases_text(cases: list[LoadCase]) -> str:
    """The YAML text of ``cases`` (read back by :func:`parse_loadcases` to the same values)."""
    def vec(v):
        return [float(f"{x:.9g}") for x in v]

    def plain(v):
        return float(f"{v:.9g}") if isinstance(v, float) else v
    doc = {"units": "SI", "load_cases": [{
        "name": c.name, "source": {k: plain(v) for k, v in c.source.items()},
        "acceleration": vec(c.acceleration),
        "angular_acceleration": vec(c.angular_acceleration),
        "angular_velocity": vec(c.angular_velocity), "gravity": vec(c.gravity),
        "loads": {n: vec(v) for n, v in c.loads.items()}} for c in cases]}
    head = ("# Design load cases on the chassis (docs/loadcases.md): forces and moments on its "
            "nodes\n# (N, N m) and its rigid-body motion (m/s^2, rad/s^2, rad/s); SAE axes: x "
            "forward, y right, z down.\n")
    return head + yaml.safe_dump(doc, sort_keys=False, default_flow_style=None, width=100)
