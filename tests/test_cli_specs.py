"""The manoeuvre commands' options against their specs (issue 26, item 2; docs/cli.md): each
manoeuvre's spec is one frozen dataclass (SI inside, angles in radians), the command declares
its options again with literal defaults (``chassisfe --help`` imports no manoeuvre module,
tests/test_startup.py), so this test does the comparison:

- each option maps to its spec field with its unit conversion (deg -> rad, g -> m/s^2,
  mm -> m) and its default equals the dataclass's, or is None meaning "the spec's default";
- the command run with no options builds the spec's defaults (the dataclass built inside the
  command, caught in its ``__post_init__``, equals ``Spec()``);
- every settable field of the spec (``registry.settable``) has an option or is reachable by
  ``loads --set manoeuvre.field=value`` (listed here, checked against the registry);
- the multibody commands share one mesh and mode default (docs/cli.md), the spec's.
"""

from __future__ import annotations

import dataclasses
import math

import pytest
import typer.main
from typer.testing import CliRunner

from chassisfe.cli import app
from chassisfe.fe.mesh import MeshOptions
from chassisfe.manoeuvres.braking import BrakingOptions
from chassisfe.manoeuvres.bump import BumpOptions
from chassisfe.manoeuvres.launch import LaunchOptions
from chassisfe.manoeuvres.registry import MANOEUVRES, settable
from chassisfe.manoeuvres.simulate import ModelOptions
from chassisfe.manoeuvres.skidpad import BrakingInTurnOptions, SkidpadOptions
from chassisfe.manoeuvres.turn import TurnOptions
from chassisfe.units import STANDARD_GRAVITY as G

MM, DEG = 1e-3, math.pi / 180


def same(x):
    return x


def scale(k):
    return lambda x: None if x is None else x * k


#: the options every manoeuvre command shares and the spec fields they set
COMMON = {"--ramp": ("ramp_time", same), "--hold": ("hold_time", same),
          "--modes": ("n_modes", same), "--order": ("mesh.order", same),
          "--elements": ("mesh.elements_per_member", same)}
SPEED = {"--speed": ("speed", same)}
#: command -> (spec, registry name, {option: (field, CLI value -> spec value)})
COMMANDS = {
    "bump": (BumpOptions, "bump", {
        **COMMON, **SPEED, "--height": ("height", scale(MM)), "--length": ("length", scale(MM)),
        "--after": ("after", same),
        "--corner": ("corners", lambda c: tuple(c) if c else None)}),
    "turn": (TurnOptions, "turn", {
        **COMMON, **SPEED, "--tyre": ("tyre", same), "--mu": ("mu", same),
        "--angle": ("angle", scale(DEG)), "--direction": ("direction", same),
        "--kinematics": ("kinematics", same), "--steering": ("steering", same),
        "--steer-time": ("steer_time", same), "--turn-step": ("turn_step", same),
        # required, one of the two (no default: a turn names its radius); R = v^2 / (a g)
        "--radius": ("radius", None), "--lateral-g": ("radius", None)}),
    "braking": (BrakingOptions, "braking", {
        **COMMON, **SPEED, "--decel-g": ("decel", scale(G)), "--bias": ("bias", same),
        "--end-speed": ("end_speed", same)}),
    "launch": (LaunchOptions, "launch", {
        **COMMON, **SPEED, "--launch-time": ("launch_time", same),
        "--max-torque": ("max_torque", same)}),
    "skidpad": (SkidpadOptions, "skidpad", {
        **COMMON, "--radius": ("radius", same), "--direction": ("direction", same),
        # None: v = sqrt(margin mu_y g R), the spec's auto_speed
        "--speed": ("auto_speed", lambda v: v is None),
        "--margin": ("margin", same), "--angle": ("angle", scale(DEG))}),
    "turn-braking": (BrakingInTurnOptions, "turn-braking", {
        **COMMON, "--radius": ("radius", same), "--direction": ("direction", same),
        "--speed": ("auto_speed", lambda v: v is None), "--margin": ("margin", same),
        "--decel-g": ("decel", scale(G)), "--bias": ("bias", same),
        "--corner-time": ("corner_time", same), "--brake-time": ("brake_time", same)}),
}
#: options that are not spec fields (the run's, not the manoeuvre's)
NOT_SPEC = {"--out", "--variant", "--no-occupants"}
#: settable fields without an option: reachable by ``loads --set manoeuvre.field=value``
#: (time steps, controller and event settings, the settle's pseudo-time), or filled in by
#: ``resolve(vehicle)`` (the skidpad's rack travel)
SET_ONLY = {
    "bump": {"pad", "gravity_time", "load_steps", "bump", "chassis_damping", "fast_module",
             "all_pickups"},
    "turn": {"ramp_step", "blend", "slip_zone", "chassis_damping", "fast_module",
             "all_pickups"},
    "braking": {"onset", "brake_step", "lock_slip", "steady_delay", "ramp_step", "v_low",
                "gravity_time", "load_steps", "release_time", "chassis_damping",
                "fast_module", "all_pickups"},
    "launch": {"launch_step", "slip_tau", "steady_delay", "ramp_step", "v_low",
               "gravity_time", "load_steps", "release_time", "chassis_damping",
               "fast_module", "all_pickups"},
    "skidpad": {"speed", "steer_time", "turn_step", "steady_delay",
                "ramp_step", "v_low", "gravity_time", "load_steps", "release_time",
                "chassis_damping", "fast_module", "all_pickups"},
    "turn-braking": {"speed", "angle", "steer_time", "turn_step", "steady_delay",
                     "end_speed", "onset", "brake_step", "lock_slip",
                     "combined_limit", "ramp_step", "v_low", "gravity_time", "load_steps",
                     "release_time", "chassis_damping", "fast_module", "all_pickups"},
}
MULTIBODY = ("bump", "turn", "braking", "launch", "skidpad", "turn-braking", "correlate")


def _options(command: str) -> dict:
    cmd = typer.main.get_command(app).commands[command]
    return {max(p.opts, key=len): p for p in cmd.params
            if p.param_type_name == "option" and not p.hidden}


def _field(spec, path: str):
    value = spec
    for part in path.split("."):
        value = getattr(value, part)
    return value


CASES = [(c, o) for c, (_s, _n, m) in COMMANDS.items() for o in m]


@pytest.mark.parametrize("command, option", CASES)
def test_the_option_default_is_the_spec_default(command, option):
    spec, _name, mapping = COMMANDS[command]
    field, convert = mapping[option]
    default = _options(command)[option].default
    if convert is None:                     # a required choice, no default of its own
        assert default is None, (command, option, default)
        return
    want = _field(spec(), field)
    if default is None and want is not None and convert is same:
        return           # None: the spec's own default (the command leaves the field out;
                         # test_the_command_without_options_builds_the_spec_defaults checks it)
    got = convert(default)
    assert got == pytest.approx(want) if isinstance(want, float) else got == want, (
        f"{command} {option} {default!r} -> {got!r}, the spec's {field} is {want!r}")


@pytest.mark.parametrize("command", COMMANDS)
def test_every_option_is_mapped_and_every_field_reachable(command):
    spec, name, mapping = COMMANDS[command]
    assert set(_options(command)) == set(mapping) | NOT_SPEC, command
    fields = settable(MANOEUVRES[name].fields())
    by_option = {f.split(".")[0] for f, _c in mapping.values()}
    missing = set(fields) - by_option - SET_ONLY[command]
    assert not missing, f"{command}: fields with neither an option nor an entry in SET_ONLY " \
                        f"(give it an option, or list it as --set only): {sorted(missing)}"
    assert SET_ONLY[command] <= set(fields), sorted(SET_ONLY[command] - set(fields))
    for f in SET_ONLY[command]:                     # loads --set accepts each, as it is
        MANOEUVRES[name].value(f, getattr(spec(), f))


@pytest.mark.parametrize("command", COMMANDS)
def test_the_command_without_options_builds_the_spec_defaults(command, tmp_path, monkeypatch):
    """The spec the command builds (caught in ``__post_init__`` before the vehicle is read;
    the folder does not exist, so the command stops there) equals ``Spec()``; the turn is
    given the spec's radius, which it requires."""
    spec = COMMANDS[command][0]
    built = []
    original = spec.__post_init__

    def catch(self):
        original(self)
        if type(self) is spec:
            built.append(self)
    monkeypatch.setattr(spec, "__post_init__", catch)
    extra = ["--radius", str(spec().radius)] if command == "turn" else []
    res = CliRunner().invoke(app, [command, str(tmp_path / "no-vehicle"), *extra, "--out",
                                   str(tmp_path / "out")])
    assert res.exit_code == 2 and built, res.output
    got = built[-1]              # the command's own: its __post_init__ ends last (the turn's
    assert got == spec(), [(f.name, getattr(got, f.name), getattr(spec(), f.name))  # resolved())
                           for f in dataclasses.fields(spec)
                           if getattr(got, f.name) != getattr(spec(), f.name)]


def test_the_multibody_commands_share_the_specs_mesh_and_mode_rule():
    mesh, model = MeshOptions(), ModelOptions()
    for command in MULTIBODY:
        o = _options(command)
        assert (o["--order"].default, o["--elements"].default, o["--modes"].default) == (
            mesh.order, mesh.elements_per_member, model.n_modes), command
    o = _options("loads")
    assert (o["--mbd-order"].default, o["--mbd-elements"].default, o["--modes"].default) == (
        mesh.order, mesh.elements_per_member, model.n_modes)
