"""Roll stiffness of each axle: the springs', the anti-roll bar's and the heave spring's, by
the closed form from the rigid-link installation ratios and by the FE vehicle model on a rigid
chassis (docs/own-car.md, "Anti-roll bars").

Closed form. Roll the chassis by phi about x with the wheel centres held vertically: corner s
(wheel centre at y_s) bumps by z_s = phi y_s. A spring of rate k_s and motion ratio MR_s stores
k_s (MR_s z_s)^2 / 2; the bar twists by theta = sum_s (d theta / d z_s) z_s and stores
k_t theta^2 / 2 (k_t its torsional rate); a heave spring changes length by
sum_s (d l / d z_s) z_s. So

    K_springs = sum_s k_s MR_s^2 y_s^2,   K_bar = k_t (sum_s (d theta / d z_s) y_s)^2,

which on a mirrored axle of track t is the textbook k_s MR^2 t^2 / 2 and
k_bar IR^2 t^2 / 2 (Milliken & Milliken, Race Car Vehicle Dynamics, 1995, ch. 16), with
IR = |d theta / d z| (rad of twist per metre of one wheel's travel, the other held) and
k_bar = 2 k_t, the bar's rate per side (each arm turns by half the twist); a heave spring
adds nothing in roll (its ends move together). The derivatives come from
``kinematics/corner.py``'s point velocities and the bar's own rigid links:

- U-bar: arm end A on a circle about the bar axis e through its bearing P, drop link A-L of
  fixed length: (A - L) . (d alpha e x (A - P) - dL) = 0; theta = alpha_L - alpha_R;
- T-bar: lever ends A_s move by d beta f x (A_s - P) + d psi s x (A_s - J) (f the pivot axis,
  s the shaft P -> J); both drop links give two equations for (d beta, d psi); theta = psi.

FE: the vehicle model (tyres off, occupants off), every chassis node moved as a rigid body
rotated by phi about x (a rigid chassis), the rack's travel held (the steering), one
axle's wheel centres held in z; K = 2 U / phi^2 from the strain energy U.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from ...assembly.vehicle import build_vehicle_model
from ...fe.mesh import MeshOptions
from ...fe.solvers import solve_static
from ...model.suspension import Corner, Suspension
from ...model.vehicle import Vehicle
from ...kinematics.corner import solve_corner

ROLL_ANGLE = 1e-3      # rad: the FE is linear, any small angle gives the same K


def _unit(v) -> np.ndarray:
    v = np.asarray(v, float)
    return v / np.linalg.norm(v)


def twist_rates(suspension: Suspension, axle: str) -> dict[str, float]:
    """d theta / d z_s (rad/m) of the axle's anti-roll bar per corner (module doc)."""
    bar = suspension.axles[axle].anti_roll_bar
    left, right = suspension.pair(axle)
    link = {c.name: solve_corner(c).velocities["ARB_LINK"] for c in (left, right)}
    if bar.kind == "U":
        e = _unit(right.point("ARB_PIVOT") - left.point("ARB_PIVOT"))
        out = {}
        for c, sign in ((left, 1.0), (right, -1.0)):
            a, lp = c.point("ARB_ARM"), c.point("ARB_LINK")
            d = a - lp
            out[c.name] = sign * float(d @ link[c.name]) / float(d @ np.cross(e, a - c.point(
                "ARB_PIVOT")))
        return out
    p, j = left.point("ARB_PIVOT"), left.point("ARB_JUNCTION")
    f, s = _unit(bar.pivot_axis), _unit(j - p)
    rows = []
    for c in (left, right):
        a = c.point("ARB_ARM")
        d = a - c.point("ARB_LINK")
        rows.append([d @ np.cross(f, a - p), d @ np.cross(s, a - j)])
    m = np.array(rows)
    out = {}
    for k, c in enumerate((left, right)):
        rhs = np.zeros(2)
        rhs[k] = (c.point("ARB_ARM") - c.point("ARB_LINK")) @ link[c.name]
        out[c.name] = float(np.linalg.solve(m, rhs)[1])
    return out


def heave_rates(suspension: Suspension, axle: str) -> dict[str, float]:
    """d l / d z_s (m/m) of the axle's heave spring per corner (l its length)."""
    left, right = suspension.pair(axle)
    e = _unit(right.point("HEAVE_SPRING") - left.point("HEAVE_SPRING"))
    return {left.name: -float(e @ solve_corner(left).velocities["HEAVE_SPRING"]),
            right.name: float(e @ solve_corner(right).velocities["HEAVE_SPRING"])}


@dataclass(frozen=True)
class AxleRoll:
    """One axle's roll stiffness (N m/rad): the closed forms and, if computed, the FE's on a
    rigid chassis with and without the bar."""

    axle: str
    track: float                      # m, between the wheel centres
    motion_ratios: dict[str, float]
    springs: float                    # sum k_s MR_s^2 y_s^2
    bar: float                        # k_t (sum d theta/dz_s y_s)^2 (0: no bar)
    heave: float                      # the heave spring's (~0 on a mirrored axle)
    bar_rate: float = 0.0             # k_t, N m/rad
    installation_ratio: float = 0.0   # rad/m, mean |d theta / d z|
    fe: float | None = None
    fe_without_bar: float | None = None

    @property
    def textbook_bar(self) -> float:
        """k_bar IR^2 t^2 / 2 with k_bar = 2 k_t."""
        return 2 * self.bar_rate * self.installation_ratio ** 2 * self.track ** 2 / 2

    @property
    def closed(self) -> float:
        return self.springs + self.bar + self.heave


def closed_form(suspension: Suspension, axle: str) -> AxleRoll:
    """The closed-form roll stiffness of an axle (module doc)."""
    spec = suspension.axles[axle]
    corners = suspension.axle_corners(axle)
    y = {c.name: float(c.point("WHEEL_CENTRE")[1]) for c in corners}
    mr = {c.name: solve_corner(c).motion_ratio for c in corners}
    springs = float(sum(spec.spring.stiffness * mr[n] ** 2 * y[n] ** 2 for n in y))
    bar = heave = k_t = ir = 0.0
    if spec.anti_roll_bar is not None:
        rates = twist_rates(suspension, axle)
        k_t = spec.anti_roll_bar.rate
        bar = k_t * sum(rates[n] * y[n] for n in y) ** 2
        ir = float(np.mean([abs(v) for v in rates.values()]))
    if spec.heave_spring is not None:
        rates = heave_rates(suspension, axle)
        heave = spec.heave_spring.behaviour.stiffness * sum(rates[n] * y[n] for n in y) ** 2
    track = max(y.values()) - min(y.values())
    return AxleRoll(axle, track, mr, springs, float(bar), float(heave), k_t, ir)


def without_bar(suspension: Suspension, axle: str) -> Suspension:
    """The suspension with the axle's anti-roll bar taken out (its points dropped)."""
    spec = suspension.axles[axle]
    layout = replace(spec.layout, bar=None)
    axles = dict(suspension.axles)
    axles[axle] = replace(spec, anti_roll_bar=None, layout=layout)
    corners = []
    for c in suspension.corners:
        if c.axle == axle:
            keep = {k: v for k, v in c.hardpoints.items() if not k.startswith("ARB_")}
            c = Corner(c.name, c.axle, keep,
                       {k: v for k, v in c.chassis_nodes.items() if k in keep}, c.camber,
                       c.toe, {k: v for k, v in c.attachments.items() if k in keep}, layout)
        corners.append(c)
    return Suspension(axles, tuple(corners), suspension.rack, suspension.members)


def heave_closed_form(suspension: Suspension, axle: str) -> float:
    """Heave stiffness (N/m) of an axle, wheel centres held, the chassis moved down by z:
    sum_s k_s MR_s^2 + k_h (sum_s d l / d z_s)^2 (the bar adds nothing: it turns whole)."""
    spec = suspension.axles[axle]
    k = sum(spec.spring.stiffness * solve_corner(c).motion_ratio ** 2
            for c in suspension.axle_corners(axle))
    if spec.heave_spring is not None:
        rates = heave_rates(suspension, axle)
        k += spec.heave_spring.behaviour.stiffness * sum(rates.values()) ** 2
    return float(k)


def fe_roll_stiffness(vehicle: Vehicle, axle: str, suspension: Suspension | None = None,
                      mesh: MeshOptions = MeshOptions(order=1, elements_per_member=1),
                      motion: str = "roll") -> float:
    """The FE roll stiffness (N m/rad) of one axle on a rigid chassis (module doc);
    ``motion="heave"``: the chassis moved down instead, the heave stiffness (N/m)."""
    suspension = suspension or vehicle.require_suspension()
    v = replace(vehicle, suspension=suspension).without_occupants()
    vm = build_vehicle_model(v, suspension, mesh=mesh, tyres=False, occupants=False)
    model = vm.model
    held = vm.holdable_chassis_nodes()
    e = np.array([ROLL_ANGLE, 0.0, 0.0]) if motion == "roll" else np.zeros(3)
    move = np.zeros(3) if motion == "roll" else np.array([0.0, 0.0, ROLL_ANGLE])
    for i in held:   # u = phi e_x x r, rotation phi e_x: the chassis a rigid body
        u = np.cross(e, model.xyz[i]) + move
        model.constraints.fix(int(i), range(6), [*u, *e], why="rigid chassis moved")
    if suspension.rack is not None:   # the rack's travel (its TRANSLATORs' U1) held
        for mount in suspension.rack.mounts:
            i = model.node(f"RACK.{mount}")
            model.constraints.fix(i, [1], [np.cross(e, model.xyz[i])[1]], why="steering held")
    for c in suspension.axle_corners(axle):
        model.constraints.fix(model.node(c.name), [2], [0.0], why=f"{c.name} wheel held")
    K = model.stiffness()
    u = solve_static(K, np.zeros(model.n_dof), model.reduction())
    return float(u @ (K @ u)) / ROLL_ANGLE ** 2


def run(vehicle: Vehicle, fe: bool = True) -> dict[str, AxleRoll]:
    """Every axle's closed-form roll stiffness; with ``fe`` also the FE's on a rigid chassis,
    with and (for an axle with a bar) without its bar."""
    s = vehicle.require_suspension()
    out = {}
    for axle in s.axles:
        if not s.axle_corners(axle):
            continue
        r = closed_form(s, axle)
        if fe:
            k = fe_roll_stiffness(vehicle, axle, s)
            k0 = (fe_roll_stiffness(vehicle, axle, without_bar(s, axle))
                  if s.axles[axle].anti_roll_bar else k)
            r = replace(r, fe=k, fe_without_bar=k0)
        out[axle] = r
    return out
