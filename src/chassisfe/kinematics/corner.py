"""Rigid-link kinematics of one suspension corner: wheel travel and rack travel in, spring
travel, motion ratio, camber, toe and caster out (the thesis's static actuation, 4.1).

The chassis points are fixed. Unknowns: the upright's pose (a rigid body through UBJ, LBJ,
TIE_ROD_UPRIGHT, PULLROD_UPRIGHT, WHEEL_CENTRE, GROUND; 3.4.5) and the bell crank's angle about
its pivot axis (ROCKER_PIVOT -> ROCKER_MOUNT as in 3.5.1, -> ROCKER_AXIS, or the layout's
direction). Seven equations close them: the four arm lengths (each A-arm is a rigid triangle,
so its ball joint keeps its distance to both inboard points), the tie-rod length to the rack
end (moved along y by the rack travel), the push/pull-rod length to the bell crank, and the
prescribed wheel-centre height. Newton's method with the analytic Jacobian solves them; large
moves are taken in small continuation steps so the linkage stays on its assembly branch.

The layouts of model/layouts.py: a point on a wishbone (a rod's or a direct-acting spring's
end, a drop link's) turns with the wishbone about its inboard axis F -> A by the angle that
takes its ball joint B to where the upright puts it, phi = atan2(a . (r0 x r), r0 . r) with
r, r0 the parts of B - F, B0 - F normal to a, so d phi / dB = (a x r) / |r|^2 (the rod
equation's Jacobian goes through it); a direct-acting corner has no rocker (its seventh
equation holds the rocker angle at 0). Every moving point's velocity per unit wheel travel
(``CornerState.velocities``) comes from the same tangent, dq/ds = -J^-1 e_6: the installation
ratios of springs, anti-roll bars and heave springs (``analyses/statics/roll_stiffness.py``).

Sign conventions (reported everywhere in this module):

- ``wheel_travel`` is **bump positive**: the wheel centre moves up towards the chassis, i.e.
  its SAE z (down) changes by ``-wheel_travel``. The thesis's 25.4 mm ground-node move in -z
  (4.1) is +25.4 mm here.
- ``spring_travel`` is **compression positive**: initial length minus current length (the
  thesis plots it negative, Fig. 4.1). ``motion_ratio`` = d spring_travel / d wheel_travel,
  ~0.76 for the thesis's car.
- camber: SAE, top of the wheel outboard positive; toe: toe-in positive; caster: top of the
  kingpin rearward positive; KPI: top of the kingpin inboard positive; steer: rotation of the
  wheel about SAE z from its design heading, positive nose-right (a right turn).
- ``rack_travel``: rack displacement along global +y (to the driver's right).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping, Sequence

import numpy as np

from ..errors import InputError
from ..model.layouts import ARM_BALL, ARM_PIVOTS, LOWER, ROCKER, UPPER, UPRIGHT
from ..model.suspension import Corner

UPRIGHT_POINTS = ("UBJ", "LBJ", "TIE_ROD_UPRIGHT", "PULLROD_UPRIGHT", "WHEEL_CENTRE", "GROUND")
MOVING = ("PULLROD_UPRIGHT", "SPRING_ROCKER", "ARB_LINK", "HEAVE_SPRING")
MAX_STEP = 1e-3        # m of wheel or rack travel per continuation step
MIN_STEP = 1e-7        # below this the linkage is taken as locked
TOL = 1e-12            # m, residual of the length equations


class LinkageLockError(InputError):
    """The corner cannot reach the requested travel: its links lock (no assembly)."""


def _rotation(v: np.ndarray) -> np.ndarray:
    """Rodrigues: the rotation matrix of rotation vector v."""
    angle = float(np.linalg.norm(v))
    if angle < 1e-300:
        return np.eye(3)
    k = v / angle
    kx = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + np.sin(angle) * kx + (1 - np.cos(angle)) * kx @ kx


@dataclass(frozen=True)
class CornerState:
    """One solved position of a corner. Angles in rad, lengths in m (see the module's signs).

    ``translation`` is the wheel centre's displacement from the design position and
    ``rotation`` the upright's rotation; ``points`` are the moved upright, wishbone-bracket and
    bell-crank points, ``velocities`` their d xyz / d wheel_travel (m/m).
    """

    corner: str
    wheel_travel: float
    rack_travel: float
    translation: np.ndarray
    rotation: np.ndarray
    rocker_angle: float
    points: Mapping[str, np.ndarray]
    spring_length: float
    spring_travel: float
    motion_ratio: float
    camber: float
    toe: float
    caster: float
    kpi: float
    steer: float
    velocities: Mapping[str, np.ndarray] | None = None


def _arm_angle(axis, pivot, r0, ball):
    """(phi, d phi / d ball) of a wishbone about its inboard axis (module doc)."""
    r = ball - pivot
    r = r - (r @ axis) * axis
    phi = float(np.arctan2(axis @ np.cross(r0, r), r0 @ r))
    return phi, np.cross(axis, r) / (r @ r)


class _Linkage:
    """A corner's geometry prepared for the residual and Jacobian (all m)."""

    def __init__(self, corner: Corner):
        self.corner = corner
        p, lay = corner.point, corner.layout
        self.arms = [(i, p(r)) for i, r in ((0, "UCAF"), (0, "UCAA"), (1, "LCAF"), (1, "LCAA"))]
        self.names = [n for n in UPRIGHT_POINTS if (n != "GROUND" or n in corner.hardpoints)
                      and (n != "PULLROD_UPRIGHT" or (lay.has_rocker and lay.rod_on == UPRIGHT))]
        self.upright = np.array([p(n) for n in self.names])        # rows in self.names order
        self.centre = p("WHEEL_CENTRE")
        self.tie_inner = p("TIE_ROD_INNER")
        self.rocky = lay.has_rocker
        on = {r: lay.body_of(r) for r in MOVING if corner.has(r)}
        self.rocker_names = [r for r in ("PULLROD_ROCKER",) + MOVING[1:] if self.rocky
                             and (r == "PULLROD_ROCKER" or on.get(r) == ROCKER)]
        self.pivot = p("ROCKER_PIVOT") if self.rocky else self.centre
        self.axis = corner.rocker_axis() if self.rocky else np.array([1.0, 0.0, 0.0])
        self.rocker = np.array([p(n) for n in self.rocker_names]).reshape(-1, 3)
        self.wishbone = {}                     # arm -> (axis, F, r0, ball row, names, points)
        for arm in (UPPER, LOWER):
            names = [r for r, body in on.items() if body == arm]
            if names:
                f, a = (p(r) for r in ARM_PIVOTS[arm])
                axis = (a - f) / np.linalg.norm(a - f)
                r0 = p(ARM_BALL[arm]) - f
                self.wishbone[arm] = (axis, f, r0 - (r0 @ axis) * axis,
                                      self.names.index(ARM_BALL[arm]), names,
                                      np.array([p(n) for n in names]))
        self.rod = on.get("PULLROD_UPRIGHT") if self.rocky else None
        self.spring_chassis = p("SPRING_CHASSIS")
        self.lengths = np.array(
            [np.linalg.norm(self.upright[i] - q) for i, q in self.arms]
            + [np.linalg.norm(p("TIE_ROD_UPRIGHT") - self.tie_inner),
               np.linalg.norm(p("PULLROD_UPRIGHT") - p("PULLROD_ROCKER")) if self.rocky
               else 1.0])
        self.spring_length0 = float(np.linalg.norm(p("SPRING_ROCKER") - self.spring_chassis))
        self.spin0 = corner.spin_axis()

    def pose_points(self, t, rot, theta):
        """Moved upright points (n, 3) and bell-crank points (m, 3)."""
        up = (self.upright - self.centre) @ rot.T + self.centre + t
        rc = (self.rocker - self.pivot) @ _rotation(self.axis * theta).T + self.pivot
        return up, rc

    def arm_points(self, up):
        """Per wishbone with brackets: (names, moved points, d point / d phi, d phi / d ball)."""
        out = {}
        for arm, (axis, f, r0, ball, names, pts) in self.wishbone.items():
            phi, grad = _arm_angle(axis, f, r0, up[ball])
            moved = (pts - f) @ _rotation(axis * phi).T + f
            out[arm] = (names, moved, np.cross(axis, moved - f), grad)
        return out

    def points(self, t, rot, theta) -> dict[str, np.ndarray]:
        """Every moving point by role name."""
        up, rc = self.pose_points(t, rot, theta)
        out = dict(zip(self.names, up)) | dict(zip(self.rocker_names, rc))
        for names, moved, _, _ in self.arm_points(up).values():
            out.update(zip(names, moved))
        return out

    def equations(self, t, rot, theta, travel, rack):
        """Residual g (7,) in m and Jacobian dg/d(dt, dphi, dtheta) (7, 7)."""
        up, rc = self.pose_points(t, rot, theta)
        lever = up - (self.centre + t)        # from the current wheel centre
        tie_end = self.tie_inner + np.array([0.0, rack, 0.0])
        pairs = [(k, q) for k, q in self.arms] + [(self.names.index("TIE_ROD_UPRIGHT"), tie_end)]
        g, jac = np.empty(7), np.zeros((7, 7))
        for row, ((k, other), length) in enumerate(zip(pairs, self.lengths)):
            d = up[k] - other
            g[row] = (d @ d - length**2) / (2 * length)
            jac[row, :3] = d / length
            jac[row, 3:6] = np.cross(lever[k], d) / length
        row, length = 5, self.lengths[5]
        if not self.rocky:                 # direct-acting: no rocker, its angle held at 0
            g[row], jac[row, 6] = theta, 1.0
        elif self.rod == UPRIGHT:
            k = self.names.index("PULLROD_UPRIGHT")
            d = up[k] - rc[0]
            g[row] = (d @ d - length**2) / (2 * length)
            jac[row, :3] = d / length
            jac[row, 3:6] = np.cross(lever[k], d) / length
        else:                              # the rod's outboard end turns with a wishbone
            names, moved, dp, grad = self.arm_points(up)[self.rod]
            i = names.index("PULLROD_UPRIGHT")
            d = moved[i] - rc[0]
            g[row] = (d @ d - length**2) / (2 * length)
            c = (d @ dp[i]) / length
            jac[row, :3] = c * grad
            jac[row, 3:6] = c * np.cross(lever[self.wishbone[self.rod][3]], grad)
        if self.rocky:                     # the rod's inner end moves with the bell crank
            d = (up[self.names.index("PULLROD_UPRIGHT")] if self.rod == UPRIGHT
                 else self.points(t, rot, theta)["PULLROD_UPRIGHT"]) - rc[0]
            jac[row, 6] = -d @ np.cross(self.axis, rc[0] - self.pivot) / length
        g[6] = t[2] + travel             # wheel centre z = design z - bump travel
        jac[6, 2] = 1.0
        return g, jac

    def velocities(self, t, rot, theta, dq) -> dict[str, np.ndarray]:
        """d point / d s of every moving point for the tangent dq = d(t, phi, theta)/ds."""
        up, rc = self.pose_points(t, rot, theta)
        lever = up - (self.centre + t)
        out = {n: dq[:3] + np.cross(dq[3:6], lv) for n, lv in zip(self.names, lever)}
        out |= {n: dq[6] * np.cross(self.axis, x - self.pivot)
                for n, x in zip(self.rocker_names, rc)}
        for arm, (names, moved, dp, grad) in self.arm_points(up).items():
            ball = self.names[self.wishbone[arm][3]]
            out |= {n: v * (grad @ out[ball]) for n, v in zip(names, dp)}
        return out

    def newton(self, t, rot, theta, travel, rack, iterations: int = 30):
        """Newton from (t, rot, theta); None if it does not converge (a locked linkage)."""
        previous = np.inf
        for _ in range(iterations):
            g, jac = self.equations(t, rot, theta, travel, rack)
            size = np.max(np.abs(g))
            if size > 0.5 * previous and size > 1e3 * TOL:
                return None          # not converging (quadratically) from this start
            previous = size
            if size < TOL:
                if np.linalg.cond(jac) > 1e10:
                    return None      # converged onto a dead point: locked
                return t, rot, theta, jac
            try:
                dq = np.linalg.solve(jac, -g)
            except np.linalg.LinAlgError:
                return None
            if not np.all(np.isfinite(dq)) or np.max(np.abs(dq)) > 0.5:
                return None          # a jump this large leaves the assembly branch
            t, rot, theta = t + dq[:3], _rotation(dq[3:6]) @ rot, theta + dq[6]
        return None

    def state(self, t, rot, theta, jac, travel, rack) -> CornerState:
        c = self.corner
        up, _ = self.pose_points(t, rot, theta)
        points = self.points(t, rot, theta)
        rhs = np.zeros(7)
        rhs[6] = -1.0                    # J dq/ds = -dg/ds, and dg/ds = e_6
        velocities = self.velocities(t, rot, theta, np.linalg.solve(jac, rhs))
        spring = points["SPRING_ROCKER"] - self.spring_chassis
        length = float(np.linalg.norm(spring))
        dl_ds = spring @ velocities["SPRING_ROCKER"] / length
        s = rot @ self.spin0
        kingpin = up[0] - up[1]          # LBJ -> UBJ, points up (-z)
        toe = float(np.arctan2(s[0], c.side * s[1]))
        return CornerState(
            c.name, travel, rack, t, rot, float(theta), points, length,
            self.spring_length0 - length, float(-dl_ds),
            float(np.arcsin(np.clip(s[2], -1, 1))), toe,
            float(np.arctan2(-kingpin[0], -kingpin[2])),
            float(np.arctan2(-c.side * kingpin[1], -kingpin[2])),
            float(-c.side * (toe - c.toe)), velocities)


def _lock(corner: Corner, travel: float, rack: float) -> LinkageLockError:
    where = f"wheel travel {travel * 1e3:+.2f} mm (bump +)"
    if rack:
        where += f", rack travel {rack * 1e3:+.2f} mm"
    return LinkageLockError(f"corner {corner.name}: the linkage locks at {where}: Newton "
                            "finds no assembly", field=f"corners.{corner.name}")


def _march(lk: _Linkage, start, target: tuple[float, float], stop_at_lock: bool = False):
    """Continuation from ``start`` = (t, rot, theta, jac, travel, rack) to the target travels in
    steps of at most MAX_STEP, halving a step whose Newton fails. If the links lock on the way
    this raises, or with ``stop_at_lock`` returns the last position reached."""
    t, rot, theta, jac, s0, r0 = start
    s1, r1 = target
    span = max(abs(s1 - s0), abs(r1 - r0))
    if span <= 1e-15:
        solved = lk.newton(t, rot, theta, s1, r1)
        if solved is None:
            raise _lock(lk.corner, s1, r1)
        return (*solved, s1, r1)
    done, step = 0.0, MAX_STEP
    s, r = s0, r0
    while span - done > 1e-15:
        h = min(step, span - done)
        f = (done + h) / span
        s_next, r_next = s0 + f * (s1 - s0), r0 + f * (r1 - r0)
        solved = lk.newton(t, rot, theta, s_next, r_next)
        if solved is None:
            step = h / 2
            if step < MIN_STEP:
                if stop_at_lock and jac is not None:
                    return t, rot, theta, jac, s, r
                raise _lock(lk.corner, s_next, r_next)
            continue
        t, rot, theta, jac = solved
        s, r = s_next, r_next
        done += h
        step = min(2 * h, MAX_STEP)
    return t, rot, theta, jac, s1, r1


def _design():
    """The design position as a march start: no move, no Jacobian yet, zero travels."""
    return np.zeros(3), np.eye(3), 0.0, None, 0.0, 0.0


def reach(corner: Corner, wheel_travel: float, rack_travel: float) -> CornerState:
    """The position closest to the target that the corner reaches on the straight path from
    its design position before its links lock (the target itself if they do not)."""
    _check_rack(corner, rack_travel)
    lk = _Linkage(corner)
    start = _march(lk, _design(), (0.0, 0.0))
    return lk.state(*_march(lk, start, (float(wheel_travel), float(rack_travel)), True))


def _check_rack(corner: Corner, rack_travel: float) -> None:
    if rack_travel and not corner.steered:
        raise InputError(f"corner {corner.name} is not steered: its tie rod does not end on the "
                         "rack, rack travel must be 0", field=f"corners.{corner.name}")


def solve_corner(corner: Corner, wheel_travel: float = 0.0,
                 rack_travel: float = 0.0) -> CornerState:
    """Position of ``corner`` at ``wheel_travel`` (m, bump +) and ``rack_travel`` (m, +y).

    Raises :class:`LinkageLockError` (an InputError) naming the corner and the travel if the
    links lock on the way from the design position.
    """
    _check_rack(corner, rack_travel)
    lk = _Linkage(corner)
    end = _march(lk, _design(), (float(wheel_travel), float(rack_travel)))
    return lk.state(*end)


def _sweep(corner: Corner, targets: Sequence[tuple[float, float]], key) -> list[CornerState]:
    """Solve many (travel, rack) targets outward from the design position: those with
    key >= 0 ascending, then the others descending, each from the previous solution."""
    lk = _Linkage(corner)
    order = sorted(range(len(targets)), key=lambda i: key(targets[i]))
    up = [i for i in order if key(targets[i]) >= 0]
    down = [i for i in reversed(order) if key(targets[i]) < 0]
    states: dict[int, CornerState] = {}
    for branch in (up, down):
        pose = _design()
        for i in branch:
            pose = _march(lk, pose, targets[i])
            states[i] = lk.state(*pose)
    return [states[i] for i in range(len(targets))]


@dataclass(frozen=True)
class KinematicsTable:
    """A sweep of one corner: arrays over the points (m, rad; signs as in the module doc)."""

    corner: str
    wheel_travel: np.ndarray
    rack_travel: np.ndarray
    spring_length: np.ndarray
    spring_travel: np.ndarray
    motion_ratio: np.ndarray
    camber: np.ndarray
    toe: np.ndarray
    caster: np.ndarray
    kpi: np.ndarray
    steer: np.ndarray
    states: tuple[CornerState, ...]

    @staticmethod
    def of(corner: str, states: Sequence[CornerState]) -> "KinematicsTable":
        cols = {f: np.array([getattr(s, f) for s in states]) for f in (
            "wheel_travel", "rack_travel", "spring_length", "spring_travel", "motion_ratio",
            "camber", "toe", "caster", "kpi", "steer")}
        return KinematicsTable(corner, **cols, states=tuple(states))

    def secant_motion_ratio(self) -> float:
        """Spring travel over wheel travel between the sweep's ends (the thesis's 0.76, 4.1)."""
        i, j = np.argmin(self.wheel_travel), np.argmax(self.wheel_travel)
        return float((self.spring_travel[j] - self.spring_travel[i])
                     / (self.wheel_travel[j] - self.wheel_travel[i]))


def sweep_corner(corner: Corner, travels, rack_travel: float = 0.0) -> KinematicsTable:
    """Wheel-travel sweep (m, bump +) at a fixed rack travel (m): the kinematics table."""
    _check_rack(corner, rack_travel)
    travels = np.atleast_1d(np.asarray(travels, dtype=float))
    targets = [(float(s), float(rack_travel)) for s in travels]
    return KinematicsTable.of(corner.name, _sweep(corner, targets, key=lambda st: st[0]))


def sweep_rack(corner: Corner, rack_travels, wheel_travel: float = 0.0) -> KinematicsTable:
    """Rack-travel sweep (m, +y) of a steered corner at a fixed wheel travel (m, bump +)."""
    racks = np.atleast_1d(np.asarray(rack_travels, dtype=float))
    for r in racks:
        _check_rack(corner, float(r))
    targets = [(float(wheel_travel), float(r)) for r in racks]
    return KinematicsTable.of(corner.name, _sweep(corner, targets, key=lambda st: st[1]))


def motion_ratio(corner: Corner, wheel_travel: float = 0.0) -> float:
    """Instantaneous motion ratio d spring_travel / d wheel_travel at a wheel travel (m)."""
    return solve_corner(corner, wheel_travel).motion_ratio
