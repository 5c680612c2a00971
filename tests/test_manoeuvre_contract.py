"""The manoeuvre and tyre contracts (manoeuvres/runner.py, manoeuvres/tyres/models.py): the
smallest manoeuvre
(the thesis's speed step, Table 6.2) on the one runner, errors in user functions reported as
such, the tyre registry's defaults, and strict vehicle and tyre files."""

from __future__ import annotations

import math
import shutil
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest

from chassisfe.manoeuvres.simulate import simulate
from chassisfe.manoeuvres.turn import TurnOptions
from chassisfe.errors import InputError, UserFunctionError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.tyre_file import parse_tyre
from chassisfe.io.vehicle_folder import load_vehicle
from chassisfe.manoeuvres import speed_step
from chassisfe.manoeuvres.tyres.models import TYRES
from chassisfe.model.tyre import PACEJKA_205_60R15

EXAMPLE = Path(__file__).parents[1] / "examples" / "fsae2012"
COARSE = dict(n_modes=10, mesh=MeshOptions(order=1, elements_per_member=2))


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.mark.slow
def test_speed_step_on_the_one_runner(vehicle):
    pytest.importorskip("exudyn")
    m = speed_step.SpeedStep(speed=3.0, ramp_time=0.5, hold_time=0.2, **COARSE)
    r = simulate(vehicle, m)
    s = r.summary()
    assert s["completed"] and s["manoeuvre"] == "speed step"
    assert [p["phase"] for p in s["phases"]] == ["ramp", "hold"]
    # the drive is the chassis frame's x (Table 6.2): the speed held is the one asked for
    assert s["final_speed_m_per_s"] == pytest.approx(3.0, rel=2e-3)
    assert r.dataset["time"].values[-1] == pytest.approx(1.7)
    for name, var in r.dataset.data_vars.items():
        assert var.attrs.get("units") and var.attrs.get("description"), name
    # Eqs. 6.2/6.3 from the centre of mass: the settle of every manoeuvre is checked alike
    assert max(abs(e) for e in s["settle"]["relative_error"].values()) < 2e-3


@pytest.mark.slow
def test_an_exception_in_a_user_function_is_that_error_not_divergence(vehicle, monkeypatch):
    pytest.importorskip("exudyn")

    def broken_ramp(t0, x0, speed, ramp_time):
        def x(t):
            if t > t0 + 0.1:
                raise ZeroDivisionError("a bad drive profile")
            return x0
        return x
    monkeypatch.setattr(speed_step, "speed_ramp", broken_ramp)
    with pytest.raises(UserFunctionError) as info:
        simulate(vehicle, speed_step.SpeedStep(speed=3.0, ramp_time=0.5, hold_time=0.1,
                                               **COARSE))
    text = str(info.value)
    assert "ZeroDivisionError" in text and "a bad drive profile" in text and "\n" not in text


def test_tyre_registry_gives_each_tyre_its_defaults():
    assert set(TYRES) == {"connector", "rolling", "slip"}
    for name, cls in TYRES.items():
        o = TurnOptions(tyre=name).resolved()
        d = cls.defaults
        assert o.angle == pytest.approx(math.radians(d.angle_deg))
        assert (o.steer_time, o.turn_step, o.ramp_step) == (d.steer_time, d.turn_step,
                                                            d.ramp_step)
    assert TurnOptions(tyre="rolling", angle=0.5).resolved().angle == 0.5   # a given value
    slip = replace(TurnOptions(tyre="rolling"), tyre="slip").resolved()     # the new defaults
    assert slip.ramp_step == TYRES["slip"].defaults.ramp_step
    for bad, field in ((dict(tyre="bias-ply"), "tyre"), (dict(direction="up"), "direction"),
                       (dict(kinematics="exact"), "kinematics"), (dict(mu=0.0), "mu"),
                       (dict(tyre="rolling", angle=math.radians(85)), "angle"),
                       (dict(radius=float("nan")), "radius"), (dict(n_modes=0), "n_modes")):
        with pytest.raises(InputError) as info:
            TurnOptions(**bad)
        assert info.value.field == field


def test_example_tyre_file_is_the_book_set_at_an_fsae_load(vehicle):
    """tyres.yaml holds Pacejka's Table A3.1 set, LFZO = 600/4000 and the symmetric terms off
    (what the slip tyre used before the set became a vehicle input)."""
    book = PACEJKA_205_60R15.scaled(LFZO=600.0 / 4000.0).symmetric()
    assert dict(vehicle.tyre.coefficients) == dict(book.coefficients)
    assert dict(vehicle.tyre.scaling) == dict(book.scaling)
    assert vehicle.tyre.fz0 == 4000.0 and vehicle.tyre.r0 == 0.254


@pytest.mark.parametrize("text, where, message", [
    ("FNOMIN: 4000\nUNLOADED_RADIUS: 0.25\ncoefficients: {PCX9: 1}\n", ":3:",
     "unknown Magic Formula name 'PCX9'"),
    ("FNOMIN: 4000\nUNLOADED_RADIUS: 0.25\ncoefficients:\n  PCX1: one\n", ":4:",
     "must be a finite number"),
    ("FNOMIN: -1\nUNLOADED_RADIUS: 0.25\ncoefficients: {}\n", ":1:", "must be positive"),
    ("FNOMIN: 4000\nUNLOADED_RADIUS: 0.25\ncoefficients: {}\nwidth: 7\n", ":4:",
     "unknown key"),
    ("FNOMIN: 4000\nUNLOADED_RADIUS: 0.25\n", ":1:", "missing field coefficients"),
])
def test_bad_tyre_file_is_one_line(text, where, message):
    with pytest.raises(InputError) as info:
        parse_tyre(text, "t.yaml")
    s = str(info.value)
    assert s.startswith("t.yaml" + where) and message in s and "\n" not in s


@pytest.mark.parametrize("line, field, message", [
    ("    modulus_sclae: 10", "variants.rigid.modulus_sclae", "unknown key"),
    ("    modulus_scale: ten", "variants.rigid.modulus_scale", "not a number"),
])
def test_vehicle_yaml_refuses_unknown_keys_and_bad_numbers(tmp_path, line, field, message):
    folder = tmp_path / "car"
    shutil.copytree(EXAMPLE, folder)
    spec = folder / "vehicle.yaml"
    lines = spec.read_text().splitlines()
    k = next(i for i, s in enumerate(lines) if s.strip() == "modulus_scale: 10")
    lines[k] = line
    spec.write_text("\n".join(lines) + "\n")
    with pytest.raises(InputError) as info:
        load_vehicle(folder)
    s = str(info.value)
    assert s.startswith(f"{spec}:{k + 1}: {field}: ") and message in s and "\n" not in s


def test_the_smallest_manoeuvre_is_small():
    """Adding a manoeuvre is its phases and its summary: the speed step is one short file."""
    lines = Path(speed_step.__file__).read_text().splitlines()
    assert len(lines) <= 65
    assert np.all([hasattr(speed_step.SpeedStep, m) for m in
                   ("prepare", "phases", "variables", "events", "attributes", "summary")])
