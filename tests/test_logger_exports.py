"""The exports teams have (issue 29, items 1 and 2; docs/testdata.md): a MoTeC i2 CSV export, an
AiM Race Studio CSV, a European Excel CSV (';' and decimal commas) and a tab-separated file,
each a fixture in tests/data/logs/ written in its tool's header layout (made-up values) with
channels the map does not name in units such as C, degC, #, lambda, L, Nm, us. With the
channel map's quantities only the mapped channels are converted; the others are listed as
ignored; a mapped channel whose unit is not of its quantity's kind is the one error, naming
file, line and channel."""

from __future__ import annotations

import math
import shutil

import numpy as np
import pytest

from chassisfe.errors import InputError
from chassisfe.io.channel_map import load_channel_map
from chassisfe.io.logger_csv import read_log
from chassisfe.units import to_si

from paths import DATA

LOGS = DATA / "logs"
G = 9.80665


def test_motec_export_reads_only_the_mapped_channels():
    q = {"Damper Pos FL": "spring_dl", "Ground Speed": "speed", "G Force Vert": "acceleration",
         "Gyro Pitch Rate": "angular_rate", "SG Floor": "strain"}
    lg = read_log(LOGS / "motec_i2.csv", quantities=q)
    assert lg.format == "motec" and lg.metadata["Device"] == "M150"
    assert lg.time[0] == pytest.approx(12.0) and lg.sample_rate == pytest.approx(100.0)
    assert set(lg.channels) == set(q)
    assert lg.channels["Damper Pos FL"].values[0] == pytest.approx(0.010)        # mm
    assert lg.channels["Ground Speed"].values[0] == pytest.approx(10.0)          # km/h
    assert lg.channels["G Force Vert"].values[0] == pytest.approx(-G)            # G
    assert lg.channels["Gyro Pitch Rate"].values[0] == pytest.approx(12 * math.pi / 180)
    assert lg.channels["SG Floor"].si_units == "1"
    # every other channel left out, with its unit as written (temperatures, counts, ratios)
    assert lg.ignored["Water Temp"] == "C" and lg.ignored["Oil Temp"] == "degC"
    assert lg.ignored["Gear"] == "#" and lg.ignored["Lambda 1"] == "lambda"
    assert {"Fuel Used", "Engine Torque", "Inj Time", "Oil Pres", "Damper Pos FR"} <= set(
        lg.ignored)


def test_aim_export_reads_only_the_mapped_channels():
    q = {"Damper FL": "spring_dl", "GPS Speed": "speed", "VerticalAcc": "acceleration",
         "RollRate": "angular_rate"}
    lg = read_log(LOGS / "aim_race_studio.csv", quantities=q)
    assert lg.format == "aim" and lg.metadata["Racer"] == "A Driver"
    assert np.allclose(np.diff(lg.time), 0.02)
    assert np.allclose(lg.channels["GPS Speed"].values, 20.0)                    # 72 km/h
    assert lg.channels["VerticalAcc"].values[0] == pytest.approx(-G)             # g
    assert lg.channels["Damper FL"].values[-1] == pytest.approx(0.012)
    assert set(lg.ignored) == {"GPS Nsat", "Water Temp", "Oil Temp", "Lambda", "RPM", "Gear",
                               "InlineAcc", "LateralAcc", "Damper RL", "Brake Press F"}


def test_every_unit_of_the_exports_is_read():
    """Without a map every channel is converted to SI: the units pint reads, after the
    loggers' own spellings (C and degC are Celsius, G and g the standard gravity)."""
    lg = read_log(LOGS / "motec_i2.csv")
    assert not lg.ignored
    ch = lg.channels
    assert ch["Water Temp"].values[0] == pytest.approx(358.15) and ch["Water Temp"].si_units == "K"
    assert ch["Oil Temp"].values[0] == pytest.approx(371.65)
    assert ch["Gear"].values[0] == 3 and ch["Lambda 1"].values[0] == pytest.approx(0.98)
    assert ch["Fuel Used"].values[0] == pytest.approx(1.25e-3)                    # L -> m^3
    assert ch["Engine Torque"].values[0] == pytest.approx(42.0)                    # Nm
    assert ch["Inj Time"].values[0] == pytest.approx(3.2e-3)                       # us
    assert ch["Oil Pres"].values[0] == pytest.approx(412e3)                        # kPa
    assert ch["Engine RPM"].values[0] == pytest.approx(9500 * 2 * math.pi / 60)
    assert ch["Throttle Pos"].values[0] == pytest.approx(0.625)                    # %
    aim = read_log(LOGS / "aim_race_studio.csv").channels
    assert aim["Brake Press F"].values[0] == pytest.approx(2.5e5)                  # bar
    assert aim["GPS Nsat"].values[0] == 11
    for unit, si in [("us", 1e-6), ("ms", 1e-3), ("psi", 6894.757293168), ("lbf", 4.448221615),
                     ("kph", 1 / 3.6), ("mph", 0.44704), ("°/s", math.pi / 180), ("µε", 1e-6),
                     ("ue", 1e-6), ("mV/V", 1e-3), ("in", 0.0254), ("m/s/s", 1.0),
                     # in capitals as some exports write them: not pint's megamolar for MM
                     ("MM", 1e-3), ("KM/H", 1 / 3.6), ("KPA", 1e3), ("LA", 1.0), ("N", 1.0),
                     ("MPa", 1e6), ("deg C", 274.15)]:
        assert to_si([1.0], unit)[0][0] == pytest.approx(si), unit


def test_semicolon_and_decimal_comma():
    lg = read_log(LOGS / "excel_semicolon_decimal_comma.csv",
                  quantities={"Federweg VL": "spring_dl", "Geschwindigkeit": "speed"})
    assert lg.format == "plain" and np.allclose(lg.time[:3], [0.0, 0.01, 0.02])
    assert lg.channels["Federweg VL"].values[1] == pytest.approx(0.0105)
    assert lg.channels["Geschwindigkeit"].values[1] == pytest.approx(36.05 / 3.6)
    assert lg.ignored == {"Öltemperatur": "°C", "Gang": "#"}


def test_tab_separated_with_a_units_row():
    lg = read_log(LOGS / "plain_tab.tsv", quantities={"damper_fl": "spring_dl",
                                                     "yaw_rate": "angular_rate"})
    assert np.allclose(np.diff(lg.time), 0.005)
    assert lg.channels["damper_fl"].values[1] == pytest.approx(0.0052)
    assert lg.channels["yaw_rate"].values[1] == pytest.approx(2 * math.pi / 180)
    assert lg.ignored == {"speed": "m/s", "coolant": "C"}


def test_an_incompatible_unit_on_a_mapped_channel_is_the_one_error(tmp_path):
    with pytest.raises(InputError, match=r"motec_i2.csv:17: Water Temp: unit 'C' is not a unit "
                                         "of length, which a spring_dl channel needs"):
        read_log(LOGS / "motec_i2.csv", quantities={"Water Temp": "spring_dl"})
    with pytest.raises(InputError, match=r"aim_race_studio.csv:16: Gear: unit '#' is not a "
                                         "unit of speed"):
        read_log(LOGS / "aim_race_studio.csv", quantities={"Gear": "speed"})
    with pytest.raises(InputError, match=r"excel_semicolon_decimal_comma.csv:1: Gang: unit "
                                         "'#' is not a unit of angular rate"):
        read_log(LOGS / "excel_semicolon_decimal_comma.csv", quantities={"Gang": "angular_rate"})
    # an unknown unit on an unmapped channel is no error; on a mapped one it is
    p = tmp_path / "odd.csv"
    shutil.copy(LOGS / "plain_tab.tsv", p)
    p.write_text(p.read_text().replace("\tC\t", "\tbananas\t"))
    assert read_log(p, quantities={"damper_fl": "spring_dl"}).ignored["coolant"] == "bananas"
    with pytest.raises(InputError, match=r"odd.csv:2: coolant: unknown unit 'bananas'"):
        read_log(p, quantities={"coolant": "spring_dl"})


def test_channel_map_units_must_fit_the_quantity(tmp_path):
    m = tmp_path / "map.yaml"
    m.write_text("channels:\n  Damper: {quantity: spring_dl, corner: LF, units: degC}\n")
    with pytest.raises(InputError, match=r"map.yaml:2: channels.Damper.units: unit 'degC' is "
                                         "not a unit of length"):
        load_channel_map(m)
    m.write_text("tolerance: {nrmse: 0.1}\nchannels:\n"
                 "  Damper: {quantity: spring_dl, corner: LF, units: in, "
                 "tolerance: {r2: 0.9}}\n")
    spec = load_channel_map(m).channels[0]
    assert spec.units == "in" and dict(spec.tolerance) == {"nrmse": 0.1, "r2": 0.9}
    m.write_text("channels:\n  Damper: {quantity: spring_dl, corner: LF, "
                 "tolerance: {r2: 1.5}}\n")
    with pytest.raises(InputError, match=r"map.yaml:2: channels.Damper.tolerance.r2"):
        load_channel_map(m)
