"""A bare frame as a vehicle (docs/own-car.md): node/line files or an Abaqus deck, with its
twist stations and rigid-spider corners given in a small YAML (``--stations FILE``), taken
from a hardpoint table (``--hardpoints FILE``: the wheel centres and the frame nodes the
inboard pickups hold on to), or derived by the rule of :mod:`chassisfe.model.layout`."""

from __future__ import annotations

from pathlib import Path

from ..errors import InputError
from ..model.frame import Frame
from ..model.layout import MIRROR_TOL, RULE, derive_corners, derive_stations
from ..model.vehicle import Corner, Vehicle
from .abaqus_input import read_abaqus
from .hardpoint_table import corner_points, read_hardpoint_table
from .plausible import frame_warnings
from .frame_files import load_frame
from .vehicle_folder import load_layout


def read_frame(nodes: Path | None, lines: Path | None, abaqus: Path | None, units: str,
               material: str = "steel") -> tuple[Frame, str]:
    """The frame of ``--nodes/--lines`` (Appendix B) or ``--abaqus`` and the file it came
    from; exactly one of the two must be given. An implausible size or mass (a unit mismatch
    suspected) is logged as a warning (io/plausible.py)."""
    if abaqus is not None:
        if nodes is not None or lines is not None:
            raise InputError("give --abaqus or --nodes/--lines, not both", field="--abaqus")
        frame, source = read_abaqus(abaqus, units).frame, str(abaqus)
    elif nodes is None or lines is None:
        raise InputError("give both --nodes and --lines (or --abaqus)",
                         field="--lines" if lines is None else "--nodes")
    else:
        frame, source = load_frame(Path(nodes), Path(lines), units, material), str(nodes)
    frame_warnings(frame, units, source)     # logged: size and mass, a unit mismatch
    return frame, source


def table_corners(path: Path, frame: Frame) -> dict[str, Corner]:
    """Rigid-spider corners from a hardpoint table: the wheel centre, and as pickups the
    frame nodes its chassis points hold on to (the node itself, a bracket's node, or the
    nearer end of the tube a pickup is tied to) on the corner's side of the car (y of the
    wheel centre's sign): a node on the centreline is left out."""
    table = read_hardpoint_table(path)
    nodes = dict(zip(frame.names, frame.xyz))
    members = [(m.a, m.b) for m in frame.members]
    corners = {}
    for name in table.corners():
        points, on_nodes, attachments = corner_points(table, name, nodes, members, None)
        pickups = list(on_nodes.values())
        for att in attachments.values():
            if att.kind == "bracket":
                pickups.append(att.node)
            else:
                pickups.append(att.a if att.xi <= 0.5 else att.b)
        centre = tuple(float(v) for v in points["WHEEL_CENTRE"])
        sign = 1.0 if centre[1] > 0 else -1.0      # a centreline node in both spiders would
        side = [p for p in dict.fromkeys(pickups)   # tie the two wheels together
                if sign * frame.position(p)[1] > MIRROR_TOL]
        if not side:
            raise InputError(f"corner {name}: none of its chassis pickups holds on to a frame "
                             "node on its side of the car", file=str(path), field=name)
        corners[name] = Corner(name, centre, tuple(side))
    return corners


def bare_vehicle(frame: Frame, source: str, units: str, stations_file: Path | None = None,
                 hardpoints: Path | None = None, need_layout: bool = True) -> Vehicle:
    """The frame as a vehicle with base and (built in) rigid variants; stations and corners
    from ``stations_file``, else the corners from ``hardpoints``, else derived (module doc).
    ``need_layout=False``: a frame the rule cannot lay out still loads (with none), for the
    free-free modes."""
    stations, corners, how = (), {}, {}
    if stations_file is not None:
        stations, corners = load_layout(stations_file, frame)
        how = {"stations": f"given in {stations_file}", "corners": f"given in {stations_file}"}
    if not corners and hardpoints is not None:
        corners = table_corners(Path(hardpoints), frame)
        how["corners"] = f"from the hardpoint table {hardpoints}"
    try:
        if not stations:
            stations, how["stations"] = derive_stations(frame), f"derived ({RULE})"
        if not corners:
            corners, how["corners"] = derive_corners(frame), f"derived ({RULE})"
    except InputError:
        if need_layout:
            raise
    name = Path(source).stem
    return Vehicle(name, Path(source).parent, frame, tuple(stations), corners, {}, "base",
                   f"bare frame {source}", units, source=source, layout=how)

