"""The same studies through CalculiX (the independent peer), for tests and benchmarks."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..io.calculix import LoadCase, RigidBody, run_frame
from ..model.frame import Frame
from ..model.vehicle import Vehicle
from .statics.twist import station_angles


def ccx_free_free(frame: Frame, n_modes: int, folder: Path, elements_per_member: int = 16,
                  rigid_tol_hz: float = 0.5) -> tuple[np.ndarray, float]:
    """Elastic free-free frequencies (Hz) of a frame from CalculiX B32R, and the wall time."""
    sol = run_frame(folder, frame, job="modal", elements_per_member=elements_per_member,
                    modes=n_modes + 6)
    f = np.asarray(sol.results.frequencies)
    return f[f > rigid_tol_hz][:n_modes], sol.run.seconds


def ccx_twist(vehicle: Vehicle, loads, folder: Path, elements_per_member: int = 16):
    """Table 4.1 static twist with rigid spiders in CalculiX: station angles (Eq. 4.1,
    (n_stations, n_loads)) and front wheel-centre angles (n_loads,)."""
    frame = vehicle.frame
    refs = {c: vehicle.corners[c].wheel_centre for c in ("LF", "RF", "LR", "RR")}
    bodies = [RigidBody(c, vehicle.corners[c].pickups) for c in refs]
    clamps = {"LR": range(1, 7), "RR": range(1, 7), "LF": [6], "RF": [6]}
    cases = [LoadCase(f"Fz={p:g}", (("LF", 3, float(p)), ("RF", 3, -float(p)))) for p in loads]
    names = sorted({n for s in vehicle.stations for n in (s.left, s.right)} | set(refs))
    sol = run_frame(folder, frame, job="twist", elements_per_member=elements_per_member,
                    clamps=clamps, reference_nodes=refs, rigid_bodies=bodies,
                    load_cases=cases, print_nodes=names)
    tables = sol.results.displacements
    index = {n: i for i, n in enumerate(names)}
    xyz = np.array([frame.position(n) if frame.has_node(n) else refs[n] for n in names])
    u = np.stack([np.array([sol.numbers.translation(t, n) for n in names]) for t in tables],
                 axis=2)
    left = np.array([index[s.left] for s in vehicle.stations])
    right = np.array([index[s.right] for s in vehicle.stations])
    angles, _ = station_angles(xyz, u, left, right)
    front, _ = station_angles(xyz, u, np.array([index["LF"]]), np.array([index["RF"]]))
    return angles, front[0], sol.run.seconds
