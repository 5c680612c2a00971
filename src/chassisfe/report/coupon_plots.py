"""Coupon curves with the lines the reduction fitted (docs/testdata.md): per test, every
specimen's stress against axial strain (the +-45 coupon's tau12 against gamma12) with its chord
modulus drawn as a line over the chord range and a little beyond, the chord points marked; for
the 0 deg coupons the transverse against the axial strain with the Poisson line. PNG, one per
test present (``coupons_<test>.png``)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from ..analyses.testdata.coupons import (CHORD_D3039, CHORD_D3518, CouponResult, _at, _to_peak,
                                         shear_curve)
from .mpl import plt

TITLES = {"tension_0": "0 deg tension (ASTM D3039): E1, nu12, Xt",
          "tension_90": "90 deg tension (ASTM D3039): E2, Yt",
          "compression_0": "0 deg compression: Xc", "compression_90": "90 deg compression: Yc",
          "shear_pm45": "+-45 tension (ASTM D3518): G12, S12"}


def _chord(ax, x, y, lo, hi, colour, file, yscale=1e-6):
    """The chord line through the curve's points at lo and hi, drawn from 0.5 lo to 1.5 hi
    (x in ue, y times ``yscale``: MPa by default)."""
    y_lo, y_hi = _at(x, y, lo, "strain", file), _at(x, y, hi, "strain", file)
    slope = (y_hi - y_lo) / (hi - lo)
    xs = np.array([0.5 * lo, min(1.5 * hi, float(np.max(x)))])
    ax.plot(xs * 1e6, (y_lo + slope * (xs - lo)) * yscale, "--", color=colour, lw=2.2, alpha=0.7)
    ax.plot(np.array([lo, hi]) * 1e6, np.array([y_lo, y_hi]) * yscale, "o", color=colour,
            ms=4)
    return slope


def plot_coupons(result: CouponResult, folder: Path) -> list[Path]:
    """One PNG per test of the coupon set (module docstring)."""
    folder = Path(folder)
    out = []
    tests = dict.fromkeys(s.test for s in result.coupons.specimens)
    for test in tests:
        specs = result.coupons.of(test)
        with_poisson = test == "tension_0" and any(s.transverse is not None for s in specs)
        fig, axes = plt.subplots(1, 2 if with_poisson else 1, figsize=(11 if with_poisson else
                                                                       6.5, 4.2), squeeze=False)
        ax = axes[0, 0]
        for k, s in enumerate(specs):
            colour = f"C{k % 10}"
            cut = _to_peak(s)
            if test == "shear_pm45":
                x, y = shear_curve(s)
                x, y = x[cut], y[cut]
                slope = _chord(ax, x, y, *CHORD_D3518, colour, s.file)
                label = f"{s.name}: G12 {slope / 1e9:.3g} GPa"
            else:
                sign = -1.0 if test.startswith("compression") else 1.0
                x, y = sign * s.axial[cut], sign * s.stress[cut]
                label = f"{s.name}: peak {np.max(y) / 1e6:.4g} MPa"
                if test.startswith("tension"):
                    slope = _chord(ax, x, y, *CHORD_D3039, colour, s.file)
                    label = f"{s.name}: E {slope / 1e9:.4g} GPa, peak {np.max(y) / 1e6:.4g} MPa"
            ax.plot(x * 1e6, y / 1e6, "-", color=colour, lw=1.0, label=label)
            if with_poisson and s.transverse is not None:
                bx = axes[0, 1]
                bx.plot(s.axial[cut] * 1e6, s.transverse[cut] * 1e6, "-", color=colour,
                        lw=1.0)
                nu = -_chord(bx, s.axial[cut], s.transverse[cut], *CHORD_D3039, colour,
                             s.file, yscale=1e6)
                bx.lines[-3].set_label(f"{s.name}: nu12 {nu:.3f}")
        shear = test == "shear_pm45"
        ax.set_xlabel("shear strain gamma12 (ue)" if shear else
                      ("|axial strain| (ue)" if test.startswith("compression") else
                       "axial strain (ue)"))
        ax.set_ylabel("tau12 = P / 2A (MPa)" if shear else
                      ("|stress| P / A (MPa)" if test.startswith("compression") else
                       "stress P / A (MPa)"))
        ax.set_title(TITLES.get(test, test) + "; dashed: the chord, dots: its points",
                     fontsize=9)
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        if with_poisson:
            bx = axes[0, 1]
            bx.set_xlabel("axial strain (ue)")
            bx.set_ylabel("transverse strain (ue)")
            bx.set_title("Poisson's ratio: chord of the transverse strain", fontsize=9)
            bx.grid(alpha=0.3)
            bx.legend(fontsize=8)
        fig.tight_layout()
        path = folder / f"coupons_{test}.png"
        fig.savefig(path, dpi=110)
        plt.close(fig)
        out.append(path)
    return out
