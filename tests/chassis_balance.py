"""What the loads leave of the chassis's Newton's and Euler's laws, shared by the load-case and
manoeuvre tests: by hand, from the tubes' geometry, not by the code's own balance function."""

from __future__ import annotations

import numpy as np


def force_imbalance(ds, vm) -> np.ndarray:
    """(time, 3) pickups + occupants + drive + gravity - m a on the chassis (N, global): zero
    when every load on the chassis is recorded with its right sign."""
    return newton_residual(ds, vm.chassis_mass, vm.options.gravity)


def newton_residual(ds, mass: float, gravity) -> np.ndarray:
    """:func:`force_imbalance` of a manoeuvre's history with the chassis's ``mass`` (kg) and
    ``gravity`` (m/s^2, global) given (a run of the CLI, whose model is not at hand)."""
    total = (ds["pickup_force"].values.sum(1) + ds["occupant_load"].values[:, :, :3].sum(1)
             + mass * np.asarray(gravity) - mass * ds["chassis_a"].values)
    total[:, 0] += ds["drive_force"].values
    return total


def tube_inertia(vehicle):
    """The frame's mass, centre and inertia tensor about that centre from its tubes' geometry
    (independent of the FE mass matrix): each tube a slender rod of rho A L at its middle,
    with its own m L^2 / 12 about its middle normal to its axis."""
    frame, xyz = vehicle.frame, vehicle.frame.xyz
    index = {n: i for i, n in enumerate(frame.names)}
    rods = []
    for member in frame.members:
        a, b = xyz[index[member.a]], xyz[index[member.b]]
        rho = frame.materials[member.material or frame.default_material].rho
        rods.append((rho * frame.sections[member.section].area * np.linalg.norm(b - a), a, b))
    m = sum(r[0] for r in rods)
    centre = sum(r[0] * (r[1] + r[2]) / 2 for r in rods) / m
    inertia = np.zeros((3, 3))
    for mass, a, b in rods:
        d, L = (a + b) / 2 - centre, np.linalg.norm(b - a)
        e = (b - a) / L
        inertia += mass * (d @ d * np.eye(3) - np.outer(d, d))
        inertia += mass * L**2 / 12 * (np.eye(3) - np.outer(e, e))
    return m, centre, inertia


def case_residuals(case, xyz, m_c, centre, inertia):
    """Newton and Euler on the chassis for one load case: (the force residual sum F - m_c
    (a - g), the moment residual about the centre of mass sum r x F + M - I alpha - omega x I
    omega, the largest nodal force); ``xyz`` maps a loaded node to its position."""
    F = np.array([np.asarray(v, float)[:3] for v in case.loads.values()])
    largest = float(np.linalg.norm(F, axis=1).max())
    expected = m_c * (np.asarray(case.acceleration) - np.asarray(case.gravity))
    r = np.array([xyz(n) for n in case.loads]) - centre
    moment = np.cross(r, F).sum(0) + sum(np.asarray(v, float)[3:] for v in case.loads.values()
                                         if len(v) == 6)
    w = np.asarray(case.angular_velocity, float)
    euler = inertia @ np.asarray(case.angular_acceleration) + np.cross(w, inertia @ w)
    return F.sum(0) - expected, moment - euler, largest
