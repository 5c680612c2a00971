"""The rows of ``chassisfe strength``'s table (analyses/strength/study.py's results): one per member
or panel and load case, with what a reader needs to redo its reserve factor by hand
(docs/strength.md, "A tube row by hand"; report/strength.py writes them).

A tube row: the reserve factor RF = 1 / max(yield utilisation, buckling utilisation). The
yield utilisation is ``von_mises_mpa`` at the governing point of the governing station over
``allowable_mpa`` there (``allowable`` which, ``allowable_source`` whence). The station
(``station_m`` from the member's first node) carries the section forces ``N_n``, ``Vy_n``,
``Vz_n``, ``T_nm``, ``My_nm``, ``Mz_nm`` in the member's local axes (``x_axis``, ``y_axis``
global; z = x cross y) on the cut face whose outward normal is +x; the point is
``point_deg`` from y towards z (``point_direction`` global); the stress components
``sigma_axial_mpa`` + ``sigma_bending_mpa`` = sigma and ``tau_torsion_mpa`` +
``tau_shear_mpa`` = tau there (analyses/strength/study.Station), von Mises sqrt(sigma^2 +
3 tau^2). The buckling utilisation is |``axial_n``| (the most compressive axial force, 0 in
tension) over ``buckling_load_n`` (Euler/Johnson from ``od_mm``, ``wall_mm``, ``e_gpa``,
``yield_mpa`` and ``buckling_length_m`` = K ``length_m``).

A panel row: its worst element; the worst ply's stresses in the ply's 1-2 axes
(``sigma1_mpa``, ``sigma2_mpa``, ``tau12_mpa``), its strengths and the criterion's terms there
(fe/failure.criterion_terms: ``ply_rf`` solves ``criterion_a`` R^2 + ``criterion_b`` R = 1).

Load cases have a role (``case_type``): ``strength`` (a design load case: its reserve factors
judge the chassis) or ``stiffness`` (the Table 4.1 twist: a stiffness test of the twist
distribution, 50-600 N in the thesis, not a design load; its reserve factors are shown for
information and are not counted in the minimum, the critical cases or the failing members;
``stiffness_line`` says so).
"""

from __future__ import annotations

import numpy as np

from ...fe.failure import criterion_terms
from ...model.layup import lookup_material

#: which allowable a tube station used (analyses/strength/study.Station.allowable indexes it)
ALLOWABLES = ("yield", "welded yield", "yield (no welded value)")
STIFFNESS_KINDS = ("twist",)


def case_type(case) -> str:
    """``stiffness`` for a case made by a stiffness test (its ``source`` kind in
    STIFFNESS_KINDS: the Table 4.1 twist), else ``strength``."""
    return "stiffness" if dict(case.source).get("kind") in STIFFNESS_KINDS else "strength"


def stiffness_line(result) -> str | None:
    """One line for the console and the summaries on the stiffness cases of a
    StrengthResult ``result`` (what their reserve factors mean), None without any."""
    stiff = [r for r in result.rows() if r["case_type"] != "strength"]
    if not stiff:
        return None
    names = list(dict.fromkeys(r["case"] for r in stiff))
    low = stiff[0]
    one = len(names) == 1
    what = "is a stiffness case" if one else "are stiffness cases"
    text = (f"{', '.join(repr(n) for n in names)} {what} (Table 4.1's twist test, not a design "
            f"load): lowest RF {low['reserve_factor']:.3f} ({low['kind']} {low['member']}, "
            f"{low['mode']}), shown in strength.csv but not counted in the minimum")
    if low["reserve_factor"] < 1.0:
        text += (f"; below 1 means the test load itself overstresses that {low['kind']}, not "
                 "that a design load does")
    return text + " (docs/strength.md)"


def _finite(value) -> float:
    return float(value) if np.isfinite(value) else float("inf")


def _vector(v) -> str:
    return " ".join(f"{float(x):.6f}" for x in v)


def tube_rows(t, cases) -> list[dict]:
    """The rows of a TubeResult ``t`` (analyses/strength/study.py) under ``cases``."""
    out = []
    for j, case in enumerate(cases):
        u = t.utilisation()[j]
        mode = "buckling" if t.buckling_utilisation[j] > t.yield_utilisation[j] else \
            ("yield at weld" if t.at_weld[j] else "yield")
        row = {"kind": "tube", "member": t.name, "group": t.group, "section": t.section,
               "case": case.name, "case_type": case_type(case), "mode": mode,
               "reserve_factor": 1.0 / u if u > 0 else float("inf"),
               "yield_utilisation": float(t.yield_utilisation[j]),
               "buckling_utilisation": float(t.buckling_utilisation[j]),
               "von_mises_mpa": float(t.max_von_mises_pa[j] / 1e6),     # without a station
               "axial_n": float(t.compression_n[j]), "buckling_load_n": float(t.buckling_load_n),
               "length_m": float(t.length_m), "buckling_length_m": float(t.buckling_length_m),
               "e_gpa": float(t.E / 1e9), "yield_mpa": float(t.yield_strength / 1e6),
               "element": None, "ply": None, "criterion": "von Mises"}
        s = t.station
        if s is not None:
            N, V2, V3, T, M2, M3 = (float(x) for x in s.forces[j])
            axial, bending, torsion, shear = (float(x) / 1e6 for x in s.stresses[j])
            row.update({"od_mm": s.outer_diameter * 1e3, "wall_mm": s.wall * 1e3,
                        "station_m": float(s.distance_m[j]),
                        "x_axis": _vector(s.axes[0]), "y_axis": _vector(s.axes[1]),
                        "point_deg": float(np.degrees(s.theta[j])),
                        "point_direction": _vector(s.point_direction()[j]),
                        "N_n": N, "Vy_n": V2, "Vz_n": V3, "T_nm": T, "My_nm": M2, "Mz_nm": M3,
                        "sigma_axial_mpa": axial, "sigma_bending_mpa": bending,
                        "tau_torsion_mpa": torsion, "tau_shear_mpa": shear,
                        # at the governing point (the member's peak unless a lower
                        # welded allowable makes a weld govern)
                        "von_mises_mpa": float(s.von_mises_pa()[j] / 1e6),
                        "allowable": ALLOWABLES[int(s.allowable[j])],
                        "allowable_mpa": float(s.allowable_pa[j] / 1e6),
                        "allowable_source": s.allowable_source})
        out.append(row)
    return out


def panel_rows(p, cases, materials=None) -> list[dict]:
    """The rows of a PanelResult ``p`` (analyses/strength/study.py) under ``cases``: per case its
    worst element; ``materials`` the vehicle's (ply strengths by name)."""
    rf = p.reserve_factor()
    c = p.check
    out = []
    for j, case in enumerate(cases):
        e = int(np.argmin(rf[:, j]))
        row = {"kind": "panel", "member": p.name, "group": "panel", "section": p.layup,
               "case": case.name, "case_type": case_type(case), "mode": p.mode(e, j),
               "reserve_factor": _finite(rf[e, j]), "yield_utilisation": None,
               "buckling_utilisation": None, "von_mises_mpa": None,
               "axial_n": None, "element": e, "ply": p.ply_label(e, j),
               "criterion": p.criterion,
               "ply_rf": _finite(c.ply_rf[e, j]),
               "core_shear_rf": _finite(c.core_shear_rf[e, j]),
               "wrinkling_rf": _finite(c.wrinkling_rf[e, j]),
               "dimpling_rf": _finite(c.dimpling_rf[e, j]),
               "interlaminar_rf": _finite(c.interlaminar_rf[e, j]),
               "interlaminar_mpa": float(c.interlaminar_tau[e, j] / 1e6),
               "flatwise_rf": _finite(c.flatwise_rf[e, j]),
               "buckling_rf": None if p.plate is None
               else _finite(p.plate.reserve_factor[j])}
        ply = p.block.laminate.layup.plies[int(c.ply[e, j])]
        mat = lookup_material(ply.material_name, materials)
        if c.ply_stress is not None and getattr(mat, "has_ply_strengths", False):
            stress = c.ply_stress[e, j]
            terms = criterion_terms(stress, mat, p.criterion)
            row.update({"ply_material": mat.name,
                        "sigma1_mpa": float(stress[0] / 1e6),
                        "sigma2_mpa": float(stress[1] / 1e6),
                        "tau12_mpa": float(stress[2] / 1e6),
                        "xt_mpa": mat.xt / 1e6, "xc_mpa": mat.xc / 1e6,
                        "yt_mpa": mat.yt / 1e6, "yc_mpa": mat.yc / 1e6,
                        "s12_mpa": mat.s12 / 1e6, "criterion_mode": terms.mode,
                        "criterion_a": terms.a, "criterion_b": terms.b,
                        "criterion_terms": terms.text()})
        out.append(row)
    return out
