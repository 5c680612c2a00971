"""The "add a tyre" recipe of docs/architecture.md, followed in a test: a tyre law written here
(Burckhardt's friction law, not the Magic Formula the manoeuvres were built on), entered in the
registry by name, picked by a vehicle's tyres.yaml (``model: burckhardt``), and run by the
launch, whose slip-ratio controller holds the rear tyres at the law's own peak.

Burckhardt's law (U. Kiencke, L. Nielsen, *Automotive Control Systems*, 2nd ed., Springer 2005,
Sec. 7.2, Eq. 7.33 and Table 7.1, after M. Burckhardt, *Fahrwerktechnik: Radschlupf-
Regelsysteme*, Vogel 1993): mu(s) = c1 (1 - exp(-c2 s)) - c3 s of the resultant slip s, dry
asphalt c1 = 1.2801, c2 = 23.99, c3 = 0.52. Its peak is a closed form: s* = ln(c1 c2 / c3) / c2
= 0.170, mu* = c1 - c3 / c2 - c3 s* = 1.170 (the Magic Formula set of the example peaks near
kappa 0.1 with mu_x 1.2, so a launch on it cannot pass for one on this law).
"""

from __future__ import annotations

import math
import shutil
from dataclasses import dataclass
from pathlib import Path
from typing import Mapping

import numpy as np
import pytest

from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres.launch import LaunchOptions, traction_limit
from chassisfe.manoeuvres.simulate import simulate
from chassisfe.model import tyre_law
from chassisfe.model.tyre import TyreForces

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
DRY_ASPHALT = {"c1": 1.2801, "c2": 23.99, "c3": 0.52}


# --- the recipe's one file: the law -------------------------------------------------------------

@dataclass(frozen=True)
class BurckhardtTyre:
    """Burckhardt's friction law (module docstring) on the resultant slip s = |(kappa,
    tan alpha)|, the same in every direction: F = mu(s) F_z along the slip, no aligning
    moment."""

    name: str
    r0: float
    c1: float
    c2: float
    c3: float

    @property
    def peak_slip(self) -> float:
        return math.log(self.c1 * self.c2 / self.c3) / self.c2

    @property
    def peak_mu(self) -> float:
        return self.mu(self.peak_slip)

    def mu(self, s):
        return self.c1 * (1.0 - np.exp(-self.c2 * s)) - self.c3 * s

    def _per_slip(self, s):
        """mu(s) / s, its limit c1 c2 - c3 at s = 0."""
        s = np.asarray(s, float)
        small = s < 1e-9
        return np.where(small, self.c1 * self.c2 - self.c3,
                        self.mu(np.where(small, 1.0, s)) / np.where(small, 1.0, s))

    def forces(self, fz, kappa, alpha, gamma=0.0) -> TyreForces:
        fz, kappa, alpha = np.broadcast_arrays(*(np.asarray(a, float) for a in (fz, kappa, alpha)))
        fz = np.maximum(fz, 0.0)
        sy = np.tan(alpha)
        k = fz * self._per_slip(np.hypot(kappa, sy))
        stiffness = fz * (self.c1 * self.c2 - self.c3)
        return TyreForces(fx=k * kappa, fy=-k * sy, mz=np.zeros_like(fz),
                          fx0=np.sign(kappa) * fz * self.mu(np.abs(kappa)),
                          fy0=-np.sign(sy) * fz * self.mu(np.abs(sy)),
                          mu_x=np.full_like(fz, self.peak_mu),
                          mu_y=np.full_like(fz, self.peak_mu),
                          longitudinal_stiffness=stiffness, cornering_stiffness=stiffness)

    def wheel_forces(self, fz, kappa, alpha, gamma=0.0):
        sy = math.tan(alpha)
        s = math.hypot(kappa, sy)
        k = max(fz, 0.0) * (self.c1 * self.c2 - self.c3 if s < 1e-9
                            else (self.c1 * (1.0 - math.exp(-self.c2 * s)) - self.c3 * s) / s)
        return k * kappa, -k * sy, 0.0

    @classmethod
    def from_mapping(cls, data: Mapping, name: str = "tyre", source: str = ""):
        """UNLOADED_RADIUS (m) and c1, c2, c3, each a positive number."""
        values = {}
        for key in ("UNLOADED_RADIUS", "c1", "c2", "c3"):
            if key not in data:
                raise InputError("missing", field=key)
            value = data[key]
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not value > 0:
                raise InputError(f"must be a positive number, got {value!r}", field=key)
            values[key] = float(value)
        unknown = set(data) - set(values)
        if unknown:
            raise InputError("unknown key", field=sorted(unknown)[0])
        return cls(name, values["UNLOADED_RADIUS"], values["c1"], values["c2"], values["c3"])


def _tyre_file(**values) -> str:
    lines = ["model: burckhardt", "name: Burckhardt dry asphalt",
             "source: Kiencke & Nielsen, Automotive Control Systems, Table 7.1"]
    lines += [f"{k}: {v}" for k, v in {"UNLOADED_RADIUS": 0.254, **DRY_ASPHALT,
                                        **values}.items()]
    return "\n".join(lines) + "\n"


@pytest.fixture
def burckhardt_car(tmp_path, monkeypatch):
    """The example car on Burckhardt tyres: the law registered (the recipe's second step, for
    the test only) and named by the folder's tyres.yaml (the third)."""
    monkeypatch.setitem(tyre_law.TYRE_LAWS, "burckhardt", BurckhardtTyre)
    folder = tmp_path / "car"
    shutil.copytree(EXAMPLE, folder, ignore=shutil.ignore_patterns("logs", "*.py"))
    (folder / "tyres.yaml").write_text(_tyre_file())
    return folder


def test_the_law_peaks_where_its_closed_form_says():
    t = BurckhardtTyre("dry", 0.254, **DRY_ASPHALT)
    s = np.linspace(0.0, 1.0, 100001)
    assert s[np.argmax(t.mu(s))] == pytest.approx(t.peak_slip, abs=2e-5)
    assert t.peak_slip == pytest.approx(0.170, abs=5e-4)
    assert t.peak_mu == pytest.approx(1.170, abs=5e-4)
    # the floats of one wheel are the arrays' law
    for kappa, alpha in ((0.0, 0.0), (0.05, 0.0), (-0.3, 0.04), (0.12, -0.1)):
        f = t.forces(800.0, kappa, alpha)
        assert t.wheel_forces(800.0, kappa, alpha) == pytest.approx(
            (float(f.fx), float(f.fy), 0.0), rel=1e-12, abs=1e-9)


def test_a_tyres_file_picks_the_law_and_its_errors_name_the_field(burckhardt_car):
    vehicle = load_vehicle(burckhardt_car)
    assert isinstance(vehicle.tyre, BurckhardtTyre) and vehicle.tyre.c2 == 23.99
    (burckhardt_car / "tyres.yaml").write_text(_tyre_file(c2="steep"))
    with pytest.raises(InputError) as e:
        load_vehicle(burckhardt_car)
    assert e.value.field == "c2" and e.value.line == 6 and e.value.file.endswith("tyres.yaml")
    (burckhardt_car / "tyres.yaml").write_text(_tyre_file().replace("burckhardt", "brush"))
    with pytest.raises(InputError, match="unknown tyre model 'brush'"):
        load_vehicle(burckhardt_car)


@pytest.mark.slow
def test_the_launch_runs_on_the_new_law_at_its_peak(burckhardt_car):
    pytest.importorskip("exudyn")
    vehicle = load_vehicle(burckhardt_car)
    result = simulate(vehicle, LaunchOptions(speed=3.0, launch_time=1.2, n_modes=10,
                                             mesh=MeshOptions(order=1, elements_per_member=2)))
    assert result.completed, result.events
    s, rec = result.summary(), result.record
    law = rec.manoeuvre.tyre.tyre
    assert isinstance(law, BurckhardtTyre)
    # the controller's target: the law's own peak, s* = ln(c1 c2 / c3) / c2 (to its scan)
    assert s["kappa_peak"] == pytest.approx(law.peak_slip, abs=1e-3)
    assert s["steady_rear_slip_ratio"] == pytest.approx(law.peak_slip, rel=0.05)
    # the acceleration the law's peak force at the transferred rear load gives (the fixed
    # point of traction_limit), and Newton's law on the tyres' forces
    expected = traction_limit(law, rec.extra["axles"], rec.extra["wheels"], s["kappa_peak"])
    a = s["steady_acceleration_m_per_s2"]
    assert a == pytest.approx(expected["acceleration_m_per_s2"], rel=0.03)
    ds = result.dataset
    keep = np.r_[True, np.diff(ds["time"].values) > 1e-12]
    w = keep & rec.manoeuvre.steady_window(ds["time"].values)
    fx = ds["tyre_fx"].values[w].sum(axis=1).mean()
    assert fx == pytest.approx(ds.attrs["vehicle_mass_kg"] * a, rel=0.02)

