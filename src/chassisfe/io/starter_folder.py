"""A starting vehicle folder from a frame and a hardpoint table (``chassisfe new``,
docs/own-car.md "A new vehicle folder"): the frame's files and the table copied in, a
``vehicle.yaml`` with the twist stations derived by the rule of :mod:`chassisfe.model.layout`
and the corners' wheel centres and spider pickups from the table, and a ``suspension.yaml``
naming the table, its layout read off the table's roles, its springs, tyres, masses and
sections placeholders marked ``EDIT``; a ``tyres.yaml`` for the slip tyre (the published
Magic Formula set of :data:`~chassisfe.model.tyre.PACEJKA_205_60R15` at an FSAE corner load,
on the table's tyre radius: a placeholder, so that braking, the launch, the skidpad and the
slip turn run on the folder as written); the ``allowables:`` of a tube material without
strengths and a ``design.yaml`` (io/starter_design.py), so that ``strength`` and ``optimise``
run on the folder as written. The caller stages the folder (io/outdir.py) and reads
it back before it is swapped in, so a folder that would not load is never written.
"""

from __future__ import annotations

import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import yaml

from ..model.frame import Frame
from ..model.layout import RULE, derive_stations
from ..model.spider import spread
from ..model.tyre import PACEJKA_205_60R15
from ..units import length_factor
from .bare_frame import table_corners
from .hardpoint_table import HardpointTable, read_hardpoint_table
from .starter_design import starter_allowables, starter_design
from .starter_layout import axle_layout

# Placeholders a team replaces with its own numbers (the fsae2012 example's, Table 3.2).
AXLE_PLACEHOLDER = {
    "spring": {"stiffness_n_per_mm": 30.0, "damping_ns_per_mm": 2.0, "travel_mm": 25.0},
    "tyre": {"stiffness_n_per_mm": 120.0, "damping_ns_per_mm": 0.1, "radius_mm": 254.0},
    "upright_mass_kg": 1.2, "wheel_mass_kg": 7.0, "camber_deg": 0.0}
#: the starter tyre's nominal load: an FSAE corner load (a ~250 kg car with its driver on four
#: wheels), the nominal-load scaling LFZO = 600 N / FNOMIN of Pacejka's Sec. 4.3.2
TYRE_CORNER_LOAD_N = 600.0
MEMBERS_PLACEHOLDER = {"control_arm": "625035", "pull_rod": "625049", "tie_rod": "500049",
                       "bell_crank": {"shape": "rectangle", "width_mm": 25.4,
                                      "height_mm": 6.35, "material": "aluminium",
                                      "mass_kg": 0.25},
                       "rack": "1000095"}


def _axle_spec(table: HardpointTable, axle: str) -> tuple[dict, list[str]]:
    """An axle's block: the placeholders, and the layout the table states or implies
    (io/starter_layout.py), with the notes of what was inferred."""
    spec = {k: (dict(v) if isinstance(v, dict) else v) for k, v in AXLE_PLACEHOLDER.items()}
    keys, notes = axle_layout(table, axle)
    if "tyre_radius_mm" in keys:
        spec["tyre"]["radius_mm"] = keys.pop("tyre_radius_mm")
    else:                                   # the table states it: the reader fills it in
        del spec["tyre"]["radius_mm"]
    spec.update(keys)
    return spec, notes


def starter_tyre(radius_m: float) -> str:
    """tyres.yaml of the starter folder: Pacejka's published set (Table A3.1) moved to
    :data:`TYRE_CORNER_LOAD_N` by its own nominal-load scaling, made symmetric (one set on
    every wheel), with the car's unloaded radius ``radius_m``."""
    t = PACEJKA_205_60R15
    doc = {"name": f"{t.name} at {TYRE_CORNER_LOAD_N:.0f} N",
           "source": t.source, "FNOMIN": t.fz0, "UNLOADED_RADIUS": round(radius_m, 6),
           "symmetric": True, "scaling": {"LFZO": TYRE_CORNER_LOAD_N / t.fz0},
           "coefficients": dict(t.coefficients)}
    return ("# Written by chassisfe new: a placeholder tyre to EDIT (docs/tyres-and-masses.md).\n"
            "# Pacejka's reference 205/60R15 at an FSAE corner load (LFZO), on the hardpoint\n"
            "# table's tyre radius; no FSAE-size set is public: put your own fit here.\n"
            + yaml.safe_dump(doc, sort_keys=False))


def write_starter(stage: Path, name: str, frame: Frame, frame_files: dict[str, Path],
                  units: str, hardpoints: Path) -> dict:
    """Write the folder's files into ``stage``; ``frame_files`` maps ``nodes``/``lines`` or
    ``abaqus`` to the user's files. Returns what was derived (for the command's report)."""
    stage = Path(stage)
    copied = {}
    for key, path in frame_files.items():
        shutil.copyfile(path, stage / Path(path).name)
        copied[key] = Path(path).name
    shutil.copyfile(hardpoints, stage / Path(hardpoints).name)
    table = read_hardpoint_table(hardpoints)
    corners = {name: replace(c, pickups=spread(c.pickups, frame.names, frame.xyz,
                                               1 if c.wheel_centre[1] > 0 else -1))
               for name, c in table_corners(Path(hardpoints), frame).items()}
    stations = derive_stations(frame)
    scale = length_factor(units)
    vehicle = {"name": name,
               "description": "EDIT: a starting folder written by chassisfe new",
               "units": units, **copied,
               "stations": [{"name": s.name, "left": s.left, "right": s.right}
                            for s in stations],
               "corners": {c.name: {"wheel_centre": [round(float(v) / scale, 6)
                                                     for v in c.wheel_centre],
                                    "pickups": list(c.pickups)}
                           for c in corners.values()},
               "suspension": "suspension.yaml", "tyres": "tyres.yaml"}
    allowables, other = starter_allowables(frame)
    if allowables:
        vehicle["allowables"] = allowables
    axles, notes = {}, []
    for corner in table.corners():
        if table.axle(corner) not in axles:
            axles[table.axle(corner)], more = _axle_spec(table, table.axle(corner))
            notes += more
    # the tyre radius the axle's block gives, or the table states (its reader fills it in)
    radii = [float(spec["tyre"]["radius_mm"]) if "radius_mm" in spec["tyre"]
             else float(table.layout[axle]["tyre_radius_mm"].value)
             for axle, spec in axles.items()]
    (stage / "tyres.yaml").write_text(starter_tyre(float(np.mean(radii)) * 1e-3))
    other.append("tyres.yaml: Pacejka's 205/60R15 set at a 600 N corner load, a placeholder: "
                 "EDIT with your tyre's fit")
    suspension = {"hardpoints": Path(hardpoints).name, "axles": axles,
                  "members": MEMBERS_PLACEHOLDER}
    fronts = [c for c in table.corners() if table.axle(c) == "front"]
    if fronts:    # a front tie rod ends on the rack: its mounts the nearest frame nodes
        mounts = []
        for corner in fronts:
            if (corner, "TIE_ROD_INNER") not in table.points:
                continue        # the suspension file's reader names what is missing
            p = table.points[(corner, "TIE_ROD_INNER")].xyz
            k = int(np.argmin(np.linalg.norm(frame.xyz - p, axis=1)))
            mounts.append(frame.names[k])
        if mounts:
            suspension["rack"] = {"stiffness_n_per_mm": 10.0, "travel_mm": 76.2,
                                  "mounts": list(dict.fromkeys(mounts))}
    head = ("# Written by chassisfe new: a starting point to edit (docs/vehicle-format.md,\n"
            "# docs/own-car.md). Stations derived: " + RULE + ";\n"
            "# corners from the hardpoint table.\n"
            + "".join(f"# {n}\n" for n in other if n.startswith("allowables")))
    (stage / "vehicle.yaml").write_text(head + yaml.safe_dump(vehicle, sort_keys=False))
    design, more = starter_design(frame)
    (stage / "design.yaml").write_text(design)
    other += more
    (stage / "suspension.yaml").write_text(
        "# Written by chassisfe new. EDIT the springs, tyres, masses, camber, the rack's\n"
        "# mounts (the frame nodes nearest the front tie rods' inner ends) and the sections.\n"
        "# The layout: stated in the hardpoint table (docs/hardpoints.md) or inferred here:\n"
        + "".join(f"#   {n}\n" for n in notes)
        + yaml.safe_dump(suspension, sort_keys=False))
    return {"stations": len(stations), "corners": tuple(corners),
            "rack": suspension.get("rack", {}).get("mounts", []), "layout": notes,
            "notes": other}
