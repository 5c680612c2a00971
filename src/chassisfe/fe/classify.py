"""Name the modes of a chassis by fitting its cross-sections' motions along x.

The chassis nodes are cut into slices along x. In each slice a least-squares fit gives the
section's translation (tx, ty, tz) and roll rx about its centroid (u_y = t_y - rx dz,
u_z = t_z + rx dy). A section that rolls about a point inside its own height (a frame's
shear centre is rarely its centroid) is rolling, not swaying: the lateral translation is
taken at the pivot inside the section that makes it smallest. Along x, the series are split
into a rigid part (mean roll; ty linear in x: lateral and yaw; tz linear in x: heave and
pitch) and an elastic part (roll varying along x: torsion; ty, tz bending away from their
linear fit: lateral bending, bending). Each part's share of the mode's motion names it:
rotation about x is twisting, about z lateral bending, about y bending (thesis 5.2.1).

One rule (:func:`name_mode`) turns a mode's shares into its name, and the shares it reads are
the ones stored and shown (modal.nc ``share``, the report's "Classifier shares"): the name is
a function of the shares alone. On the suspension the shares carry one more category,
``unsprung``: the share of the mode's kinetic energy outside the chassis (wheels and
suspension members), the chassis's own categories scaled to the rest; and heave and pitch are
split about the axles, so that the larger of the two is Milliken's centre-of-oscillation rule
(RCVD 16.2: between the axles pitch, outside heave).
"""

from __future__ import annotations

import numpy as np

from .blas import one_blas_thread

CATEGORIES = ("heave", "pitch", "roll", "lateral", "yaw", "axial", "torsion",
              "lateral_bending", "bending", "local", "unsprung")
#: what the shares' names mean on the page
LABELS = {"lateral": "lateral (sway)", "axial": "axial (fore-aft)",
          "lateral_bending": "lateral bending",
          "unsprung": "wheels and suspension members"}
FREE_FREE_KINDS = ("torsion", "lateral_bending", "bending")
SUSPENSION_KINDS = ("heave", "pitch", "roll", "torsion", "lateral_bending", "bending")


def _slices(x: np.ndarray, n_slices: int):
    edges = np.linspace(x.min(), x.max(), n_slices + 1)
    which = np.clip(np.searchsorted(edges, x, side="right") - 1, 0, n_slices - 1)
    return [np.flatnonzero(which == s) for s in range(n_slices)]


@one_blas_thread           # many small least-squares fits: 2 threads only wait for each other
def mode_shares(xyz: np.ndarray, u: np.ndarray, n_slices: int = 14,
                axle_x: tuple[float, float] | None = None) -> np.ndarray:
    """Shares (n_modes, len(CATEGORIES)) of each mode's squared motion; rows sum to 1
    (``unsprung`` 0: :func:`with_unsprung` adds it).

    ``xyz`` (n, 3) chassis node positions, ``u`` (n, 3, n_modes) their translations.
    ``axle_x`` (the two axles' x): the linear part of tz is split into heave and pitch by the
    axles' motions z_1, z_2 (heave ((z_1 + z_2) / 2)^2 against pitch ((z_1 - z_2) / 2)^2 of
    its energy: heave is the larger exactly when the axles move in phase, the centre of
    oscillation outside the wheelbase); without, about the sections' centroid (mean and
    slope)."""
    n_modes = u.shape[2]
    groups = [g for g in _slices(xyz[:, 0], n_slices) if len(g) >= 3]
    x_list, r_list, fits, resid = [], [], [], np.zeros(n_modes)
    for g in groups:
        c = xyz[g].mean(axis=0)
        dy, dz = xyz[g, 1] - c[1], xyz[g, 2] - c[2]
        if np.ptp(dy) < 1e-9 and np.ptp(dz) < 1e-9:
            continue
        n = len(g)
        # unknowns tx, ty, tz, rx; equations u_x, u_y, u_z per node
        A = np.zeros((3 * n, 4))
        A[0::3, 0] = 1
        A[1::3, 1] = 1
        A[2::3, 2] = 1
        A[1::3, 3] = -dz
        A[2::3, 3] = dy
        b = u[g].reshape(3 * n, n_modes)
        sol, *_ = np.linalg.lstsq(A, b, rcond=None)
        resid += np.sum((A @ sol - b) ** 2, axis=0)
        # the pivot: the height inside the section (from the centroid) where the lateral
        # motion u_y(z) = t_y - rx z vanishes, z_p = t_y / rx, kept within the section
        rx = sol[3]
        with np.errstate(divide="ignore", invalid="ignore"):
            zp = np.where(np.abs(rx) > 0, sol[1] / rx, 0.0)
        zp = np.clip(np.nan_to_num(zp), dz.min(), dz.max())
        sol = sol.copy()
        sol[1] = sol[1] - rx * zp       # lateral translation at the pivot
        x_list.append(c[0])
        r_list.append(np.sqrt(np.mean(dy[:, None] ** 2 + (dz[:, None] - zp[None]) ** 2, axis=0)))
        fits.append(np.vstack([sol, np.full((1, n_modes), n)]))  # last row: weight
    if len(fits) < 3:  # e.g. a single straight tube: no cross-sections to fit
        return np.full((n_modes, len(CATEGORIES)), np.nan)
    xs, radius = np.array(x_list), np.array(r_list)
    F = np.array(fits)                       # (ns, 5, n_modes): tx, ty, tz, rx, count
    w = F[:, 4, 0]
    tx, ty, tz, rx = F[:, 0], F[:, 1], F[:, 2], F[:, 3]
    V = np.stack([np.ones_like(xs), xs - np.average(xs, weights=w)], axis=1)
    Wsqrt = np.sqrt(w)[:, None]

    def linear_split(series):
        coef, *_ = np.linalg.lstsq(V * Wsqrt, series * Wsqrt, rcond=None)
        return V[:, :1] * coef[:1], V[:, 1:] * coef[1:], series - V @ coef

    ty_mean, ty_slope, ty_bend = linear_split(ty)
    tz_mean, tz_slope, tz_bend = linear_split(tz)
    rx_mean = np.average(rx, axis=0, weights=w)[None]
    r2 = np.array(radius) ** 2                 # (ns, n_modes): about each pivot
    heave, pitch = tz_mean**2, tz_slope**2
    if axle_x is not None:
        coef, *_ = np.linalg.lstsq(V * Wsqrt, tz * Wsqrt, rcond=None)
        centre = np.average(xs, weights=w)
        z1, z2 = (coef[0] + coef[1] * (a - centre) for a in axle_x)
        h2, p2 = ((z1 + z2) / 2) ** 2, ((z1 - z2) / 2) ** 2
        in_phase = h2 / np.maximum(h2 + p2, 1e-300)
        line = (tz_mean + tz_slope) ** 2
        heave, pitch = line * in_phase, line * (1 - in_phase)
    parts = {
        "heave": heave,
        "pitch": pitch,
        "roll": rx_mean**2 * r2,
        "lateral": ty_mean**2,
        "yaw": ty_slope**2,
        "axial": tx**2,
        "torsion": (rx - rx_mean) ** 2 * r2,
        "lateral_bending": ty_bend**2,
        "bending": tz_bend**2,
    }
    energy = np.stack([np.sum(w[:, None] * parts[k], axis=0) for k in CATEGORIES[:-2]]
                      + [resid, np.zeros(n_modes)], axis=1)
    return energy / energy.sum(axis=1, keepdims=True)


def with_unsprung(shares: np.ndarray, carried: np.ndarray) -> np.ndarray:
    """The shares of a mode of the whole car: the chassis's scaled by ``carried`` (n_modes,
    the chassis's and what rides on it's share of the kinetic energy), ``unsprung`` the
    rest."""
    out = np.array(shares, dtype=float) * np.asarray(carried, dtype=float)[:, None]
    out[:, CATEGORIES.index("unsprung")] = 1.0 - np.asarray(carried, dtype=float)
    return out


SYMMETRIC = ("heave", "pitch", "axial", "bending")          # motion in the x-z plane
ANTISYMMETRIC = ("roll", "lateral", "yaw", "torsion", "lateral_bending")
RIGID = ("heave", "pitch", "roll", "lateral", "yaw", "axial")
CARRIED_MIN = 0.3     # the chassis's least share of the kinetic energy in a chassis mode
RIGID_MIN = 0.75      # the rigid categories' least share of the chassis's motion, suspension
GLOBAL_MIN = 0.3      # the global categories' least share of it, else a local mode


def _pct(v: float) -> str:
    return f"{100 * v:.0f} %"


def name_mode(row, kinds=FREE_FREE_KINDS, on_suspension: bool = False,
              global_min: float = GLOBAL_MIN, rigid_min: float = RIGID_MIN
              ) -> tuple[str, str]:
    """The one rule: a mode's name and why, from its shares (a row over ``CATEGORIES``) alone.

    1. On the suspension, the chassis carries less than ``CARRIED_MIN`` of the kinetic energy
       (``unsprung`` above 1 - CARRIED_MIN): a wheel-hop or suspension-member mode, ``other``.
    2. On the suspension, the rigid categories (heave, pitch, roll, lateral, yaw, axial) carry
       ``rigid_min`` of the chassis's motion: the chassis moves as a rigid body on its springs,
       a suspension mode named by its plane (Milliken, RCVD 16.2): ``roll`` (roll and lateral,
       which a pinned car couples through its roll centre) if at least the pitch plane (heave
       and pitch) and fore-aft and yaw; else the larger of ``heave`` and ``pitch`` (split about
       the axles: the centre of oscillation outside or between them) if the pitch plane is at
       least fore-aft and yaw; else ``other``.
    3. Otherwise (and always free-free): if the global categories (all but local and
       unsprung) carry less than ``global_min`` of the chassis's motion, a local mode of a
       few tubes, ``other``. Else the plane with the larger share names it: x-z (heave, pitch,
       axial, bending: a frame's hoops swing fore-aft as it bends) is ``bending``; the
       antisymmetric one (roll, lateral, yaw, torsion, lateral bending) ``torsion`` or
       ``lateral_bending``, whichever is larger.

    A name not in ``kinds`` is ``other``."""
    row = np.asarray(row, dtype=float)
    s = dict(zip(CATEGORIES, row))
    if not np.all(np.isfinite(row)):
        return "other", "no cross-sections to fit"
    unsprung = s["unsprung"]
    chassis = max(1.0 - unsprung, 1e-300)

    def named(name: str, why: str) -> tuple[str, str]:
        if name not in kinds:
            return "other", why + f" ({name.replace('_', ' ')} not among the kinds named)"
        return name, why
    if on_suspension and 1.0 - unsprung < CARRIED_MIN:
        return "other", (f"wheels and suspension members carry {_pct(unsprung)} of the "
                         f"kinetic energy, the chassis {_pct(1 - unsprung)} (< "
                         f"{_pct(CARRIED_MIN)}): a wheel or suspension-member mode")
    rigid = sum(s[c] for c in RIGID) / chassis
    if on_suspension and rigid >= rigid_min:
        roll, plane, fore = s["roll"] + s["lateral"], s["heave"] + s["pitch"], \
            s["axial"] + s["yaw"]
        why = (f"rigid chassis motion, {_pct(rigid)} of the chassis's: roll + lateral "
               f"{_pct(roll)}, heave + pitch {_pct(plane)}, fore-aft + yaw {_pct(fore)}")
        if roll >= max(plane, fore):
            return named("roll", why)
        if plane >= fore:
            name = "pitch" if s["pitch"] >= s["heave"] else "heave"
            return named(name, why + f"; pitch {_pct(s['pitch'])} vs heave {_pct(s['heave'])}"
                         " (about the axles)")
        return named("other", why)
    local = s["local"] / chassis
    if 1.0 - local < global_min:
        return "other", (f"local {_pct(s['local'])}: the global motions carry "
                         f"{_pct(1 - local)} of the chassis's (< {_pct(global_min)})")
    sym = sum(s[c] for c in SYMMETRIC)
    anti = sum(s[c] for c in ANTISYMMETRIC)
    lead = (f"elastic (rigid motion {_pct(rigid)} < {_pct(rigid_min)}); " if on_suspension
            else "")
    if sym >= anti:
        return named("bending", lead + f"x-z plane {_pct(sym)} (heave, pitch, axial, "
                     f"bending) >= antisymmetric {_pct(anti)}")
    name = "torsion" if s["torsion"] >= s["lateral_bending"] else "lateral_bending"
    return named(name, lead + f"antisymmetric {_pct(anti)} > x-z plane {_pct(sym)}; torsion "
                 f"{_pct(s['torsion'])} vs lateral bending {_pct(s['lateral_bending'])}")


def name_modes(shares: np.ndarray, kinds=FREE_FREE_KINDS, on_suspension: bool = False
               ) -> tuple[list[str], list[str]]:
    """:func:`name_mode` of every row: (names, reasons)."""
    named = [name_mode(row, kinds, on_suspension) for row in np.atleast_2d(shares)]
    return [n for n, _ in named], [w for _, w in named]


def classify(shares: np.ndarray, kinds=FREE_FREE_KINDS, global_min: float = GLOBAL_MIN
             ) -> list[str]:
    """Names of free-free modes by :func:`name_mode` (rule 3)."""
    return [name_mode(row, kinds, False, global_min)[0] for row in np.atleast_2d(shares)]


def first_of_each(kinds: list[str], frequencies: np.ndarray, wanted
                  ) -> dict[str, tuple[int, float]]:
    """Mode number (1-based among the elastic modes) and frequency of the first of each kind."""
    found = {}
    for i, kind in enumerate(kinds):
        if kind in wanted and kind not in found:
            found[kind] = (i + 1, float(frequencies[i]))
    return found


@one_blas_thread
def rigid_fit(xyz: np.ndarray, u: np.ndarray):
    """Best rigid motion of the nodes per mode: translation t at the centroid (3, m), rotation
    theta (3, m), the fraction of the motion it explains (m,) and the centroid."""
    c = xyz.mean(axis=0)
    r = xyz - c
    n = len(xyz)
    A = np.zeros((3 * n, 6))
    A[0::3, 0] = A[1::3, 1] = A[2::3, 2] = 1.0
    # u = t + theta x r
    A[0::3, 4], A[0::3, 5] = r[:, 2], -r[:, 1]
    A[1::3, 3], A[1::3, 5] = -r[:, 2], r[:, 0]
    A[2::3, 3], A[2::3, 4] = r[:, 1], -r[:, 0]
    b = u.reshape(3 * n, -1)
    sol, *_ = np.linalg.lstsq(A, b, rcond=None)
    quality = 1 - np.sum((A @ sol - b) ** 2, axis=0) / np.maximum(np.sum(b**2, axis=0), 1e-300)
    return sol[:3], sol[3:], quality, c


def classify_on_suspension(xyz: np.ndarray, u: np.ndarray, shares: np.ndarray | None,
                           axle_x: tuple[float, float], rigid_min: float = RIGID_MIN,
                           carried: np.ndarray | None = None) -> list[str]:
    """Names for the modes of a chassis on its suspension (thesis 5.2.2) by :func:`name_mode`
    (rules 1 and 2 before 3), the shares taken with heave and pitch split about the axles
    (``shares`` without that split are recomputed from ``xyz`` and ``u``); ``carried`` the
    chassis's share of each mode's kinetic energy (rule 1; all of it if not given)."""
    split = mode_shares(xyz, u, axle_x=axle_x)
    if carried is not None:
        split = with_unsprung(split, carried)
    return [name_mode(row, SUSPENSION_KINDS + ("other",), True, rigid_min=rigid_min)[0]
            for row in split]
