"""A team's own car through the whole design chain (issue 24, item 6 and "Must show"): the
walk-through of docs/own-car.md ("From the table to the reserve factors") run as written, its
``out/deck`` in a temporary folder: make_inputs -> new -> check -> study -> loads -> strength
--loads -> optimise -> a short bump -> a short turn -> a short braking on the slip tyre ``new``
wrote on examples/deck_table's inputs, and the
same commands from check on for examples/pushrod_arb. Every command exits 0 and writes its
outputs; every load case balances the chassis's own inertia, by hand (Newton and Euler with
the mass, centre and inertia of the tubes' geometry) and by the code's balance, to 1e-6 of its
largest pickup load; a tube that carries an off-frame pickup responds to that pickup's load;
the manoeuvres' recorded loads balance the chassis's m a; and examples/deck_table is exactly
what ``chassisfe new`` writes from its generator's two files."""

from __future__ import annotations

import csv
import json
import re
import shlex
import subprocess
import sys
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from chassis_balance import case_residuals, newton_residual, tube_inertia
from cli_runner import run_cli

from chassisfe.assembly.chassis import build_chassis
from chassisfe.assembly.loads import BALANCE_TOLERANCE, balance, balanced
from chassisfe.io.loadcases_file import load_loadcases, loadcases_text
from chassisfe.io.vehicle_folder import load_vehicle
from paths import ROOT

DOC = ROOT / "docs" / "own-car.md"
SECTION = "## From the table to the reserve factors"
DECK = ROOT / "examples" / "deck_table"
PUSHROD = ROOT / "examples" / "pushrod_arb"
OUT = "out/deck"                 # the walk-through's output folder, a temporary one here
CAR = f"{OUT}/car"               # the folder new writes (examples/pushrod_arb: the example)
NOT_WRITTEN_BY_NEW = {"README.md", "make_inputs.py"}
OUTPUTS = {                      # what each command must write
    "new": ("vehicle.yaml", "suspension.yaml", "design.yaml", "tyres.yaml", "frame.inp",
            "hardpoints.csv"),
    "check": ("picture.png", "pickups.csv", "roll_stiffness.csv"),
    "study": ("report.html", "variants.csv", "summary.json"),
    "twist": ("twist.csv", "twist.nc", "summary.json", "report.html"),
    "modal": ("modes.csv", "modal.nc", "summary.json", "report.html"),
    "kinematics": ("kinematics.csv", "steering.csv", "summary.json"),
    "export-ccx": ("modal.inp", "twist.inp"),
    "loads": ("loadcases.yaml", "envelope.csv", "summary.json", "report.html"),
    "strength": ("strength.csv", "summary.json", "report.html"),
    "optimise": ("summary.json", "gauges.csv", "vehicle/vehicle.yaml"),
    "bump": ("history.nc", "summary.json", "fig_6_10_front_pickups.png",
             "fig_6_11_rear_pickups.png", "report.html"),
    "turn": ("history.nc", "summary.json", "report.html"),
    "braking": ("history.nc", "summary.json", "braking_tyres.png"),
}


def doc_commands() -> list[str]:
    """The command lines of the walk-through's ```bash blocks, in order."""
    text = DOC.read_text(encoding="utf-8")
    start = text.index(SECTION)
    end = text.find("\n## ", start + 1)
    blocks = re.findall(r"```bash\n(.*?)```", text[start:end if end > 0 else None], re.S)
    assert blocks, f"{DOC}: no ```bash block under {SECTION!r}"
    return [line.strip() for block in blocks for line in block.replace("\\\n", " ").splitlines()
            if line.strip() and not line.strip().startswith("#")]


def _argv(line: str, out: Path, car: Path | None) -> list[str]:
    words = shlex.split(line)
    if car is not None:
        words = [str(car) if w == CAR else w for w in words]
    words = [w.replace(OUT, str(out)) for w in words]
    return [str(ROOT / w) if w.startswith("examples/") else w for w in words]


def run_line(line: str, out: Path, car: Path | None = None) -> tuple[str, Path | None, float]:
    """Run one documented command as written (``chassisfe`` in this process, ``python`` this
    interpreter); returns its name, its output folder and its time (s)."""
    argv = _argv(line, out, car)
    t0 = time.perf_counter()
    if argv[0] == "python":
        subprocess.run([sys.executable, *argv[1:]], check=True, cwd=ROOT)
        return "python", None, time.perf_counter() - t0
    assert argv[0] == "chassisfe", f"{DOC}: a command the test does not know: {line}"
    run_cli(argv[1:])
    name = argv[1]
    target = argv[argv.index("--out") + 1] if "--out" in argv else argv[2]
    return name, Path(target), time.perf_counter() - t0


class Chain:
    """One car's run of the walk-through: its folder, the outputs and times per command."""

    def __init__(self, name: str, folder: Path, out: Path):
        self.name, self.folder, self.out = name, folder, out
        self.outputs: dict[str, Path] = {}
        self.seconds: dict[str, float] = {}

    def run(self, lines):
        for line in lines:
            name, target, seconds = run_line(line, self.out,
                                             None if self.name == "deck_table" else self.folder)
            self.seconds[name] = seconds
            if target is not None:
                self.outputs[name] = target
        print(f"\n{self.name}: " + ", ".join(f"{k} {v:.1f} s" for k, v in self.seconds.items())
              + f"; total {sum(self.seconds.values()):.1f} s")
        return self


@pytest.fixture(scope="module")
def deck_chain(tmp_path_factory):
    """The walk-through as written, ``out/deck`` a temporary folder."""
    pytest.importorskip("exudyn")
    out = tmp_path_factory.mktemp("deck_table")
    return Chain("deck_table", out / "car", out).run(doc_commands())


@pytest.fixture(scope="module")
def pushrod_chain(tmp_path_factory):
    """The walk-through from check on, on examples/pushrod_arb."""
    pytest.importorskip("exudyn")
    out = tmp_path_factory.mktemp("pushrod_arb")
    lines = [x for x in doc_commands() if not x.startswith(("python ", "chassisfe new "))]
    return Chain("pushrod_arb", PUSHROD, out).run(lines)


@pytest.fixture(scope="module", params=["deck_table", "pushrod_arb"])
def chain(request):
    return request.getfixturevalue("deck_chain" if request.param == "deck_table"
                                   else "pushrod_chain")


# --- the example folder is what new writes -----------------------------------------------------

def test_the_example_folder_is_exactly_what_new_writes(tmp_path):
    """examples/deck_table: make_inputs.py's two files through ``chassisfe new``, with no hand
    edit: every file new writes equals the committed one, and the folder holds nothing else
    but the generator and its README."""
    subprocess.run([sys.executable, str(DECK / "make_inputs.py"), str(tmp_path)], check=True)
    folder = tmp_path / "deck_table"
    run_cli(["new", str(folder), "--abaqus", str(tmp_path / "frame.inp"), "--units", "mm",
             "--hardpoints", str(tmp_path / "hardpoints.csv")])
    written = sorted(p.name for p in folder.iterdir())
    assert sorted(set(OUTPUTS["new"])) == written
    committed = sorted(p.name for p in DECK.iterdir() if p.name != "__pycache__")
    assert sorted(set(committed) - NOT_WRITTEN_BY_NEW) == written
    for name in written:
        assert (DECK / name).read_bytes() == (folder / name).read_bytes(), \
            f"examples/deck_table/{name} is not what chassisfe new writes: see its README"


def test_the_example_has_the_layouts_the_issue_asks_for():
    """Pickups off the frame's nodes both ways, a rod on a wishbone, an anti-roll bar."""
    v = load_vehicle(DECK)
    how = [a.kind for c in v.suspension.corners for a in c.attachments.values()]
    assert how.count("tube") >= 8 and how.count("bracket") >= 4 and len(how) == 20
    layouts = {c.axle: c.layout for c in v.suspension.corners}
    assert layouts["front"].rod_on == "upper_wishbone"
    assert layouts["rear"].rod_on == "lower_wishbone"
    assert v.suspension.axles["rear"].anti_roll_bar.kind == "U"
    assert v.frame.xyz[:, 0].min() < -1.0 < 0.0 < v.frame.xyz[:, 0].max()   # origin: front axle


# --- the chain ---------------------------------------------------------------------------------

slow = pytest.mark.slow


@slow
def test_every_command_exits_0_and_writes_its_outputs(chain):
    """(run_cli asserts exit 0.) Each command's folder holds its outputs."""
    expected = set(OUTPUTS) - ({"new"} if chain.name != "deck_table" else set())
    assert set(chain.outputs) == expected
    for name, folder in chain.outputs.items():
        missing = [f for f in OUTPUTS[name] if not (folder / f).is_file()]
        assert not missing, (name, missing)
    vehicle = load_vehicle(chain.outputs["optimise"] / "vehicle")
    assert "optimised" in vehicle.variants


def _cases(chain):
    vehicle = load_vehicle(chain.folder)
    cases = load_loadcases(chain.outputs["loads"] / "loadcases.yaml",
                           vehicle.chassis_node_names())
    return vehicle, cases, build_chassis(vehicle).model


@slow
def test_every_load_case_balances_the_chassis(chain):
    """Per case of the loadcases.yaml loads wrote: sum of the pickup forces = m_c (a - g) and
    their moment about the centre of mass = I alpha + omega x I omega, by hand and by
    assembly.loads.balance, to 1e-6 of the largest pickup load; every off-frame pickup is
    in every case under its own name, and carries load."""
    vehicle, cases, chassis = _cases(chain)
    off = {n for c in vehicle.suspension.corners for n in c.off_frame_points()}
    for case in cases:
        assert off <= set(case.loads), case.name
        loaded = [n for n in off if np.linalg.norm(case.loads[n][:3]) > 1.0]
        assert len(loaded) >= len(off) // 2, (case.name, sorted(off - set(loaded)))
    worst = _check_balance(chain, vehicle, cases, chassis)
    print(f"\n{chain.name}: {len(cases)} cases, worst residual by hand {worst[0]:.1e} (force), "
          f"{worst[1]:.1e} (moment), by the code {worst[2]:.1e} of the largest pickup load")


def _check_balance(chain, vehicle, cases, chassis, hand_moment=BALANCE_TOLERANCE
                   ) -> list[float]:
    """The hand and the code's balance of every case (the tests below), to 1e-6 of the
    largest pickup load (the moment by hand to ``hand_moment``); the worst shares."""
    m_c, centre, inertia = tube_inertia(vehicle)
    assert np.isclose(m_c, chassis.structural_mass(), rtol=1e-9)
    assert np.allclose(centre, chassis.centre_of_mass(), atol=1e-9)
    size = float(np.ptp(chassis.xyz, axis=0).max())
    worst = [0.0, 0.0, 0.0]
    for case in cases:
        force, moment, largest = case_residuals(
            case, lambda n: chassis.xyz[chassis.node(n)], m_c, centre, inertia)
        shares = (np.linalg.norm(force) / largest, np.linalg.norm(moment) / (largest * size))
        assert shares[0] < BALANCE_TOLERANCE and shares[1] < hand_moment, (case.name, shares)
        code = balance(chassis, case, centre)
        assert code.holds(), (case.name, code.describe())
        worst = [max(worst[0], shares[0]), max(worst[1], shares[1]),
                 max(worst[2], code.force_share, code.moment_share)]
    return worst


@slow
def test_distilled_bump_cases_balance_and_strength_reads_them(chain):
    """``loads --manoeuvres bump`` (a short one: 0.3 s ramp, 2-node beams x 2 per member, 6
    modes): the distilled instants, with the chassis's angular velocity and accelerations of
    up to 80 rad/s^2, balance as the quasi-static cases, no nodal moment exceeds what the
    largest force could make across the frame (with 1 element per member the rack's two
    redundant mounts took +-7.8e11 N m on examples/pushrod_arb, balanced, and strength gave
    RF 7e-11), and ``strength --loads`` reads the file. The
    moment by hand to 1e-4 only: it is all the slender rods' I alpha against the FE's
    consistent mass (measured 6e-5 at 81 rad/s^2 on deck_table; the loads balance the FE
    chassis's own inertia, which strength relieves, to 5e-9: the code's balance, 1e-6)."""
    out = chain.out / "loads-bump"
    run_cli(["loads", str(chain.folder), "--manoeuvres", "bump", "--set", "ramp_time=0.3",
             "--set", "hold_time=0.2", "--set", "after=0.2", "--mbd-elements", "2",
             "--modes", "6", "--workers", "1", "--out", str(out)])
    vehicle = load_vehicle(chain.folder)
    cases = load_loadcases(out / "loadcases.yaml", vehicle.chassis_node_names())
    distilled = [c for c in cases if c.source.get("kind") != "quasi-static"]
    assert distilled and any(np.any(c.angular_velocity) for c in distilled)
    chassis = build_chassis(vehicle).model
    worst = _check_balance(chain, vehicle, distilled, chassis, 1e-4)
    size = float(np.ptp(chassis.xyz, axis=0).max())
    for c in distilled:
        force = max(np.linalg.norm(np.asarray(v)[:3]) for v in c.loads.values())
        moment = max(np.linalg.norm(np.asarray(v)[3:]) for v in c.loads.values())
        assert moment < force * size, (c.name, moment, force)
    run_cli(["strength", str(chain.folder), "--loads", str(out / "loadcases.yaml"), "--out",
             str(chain.out / "strength-bump")])
    s = json.loads((chain.out / "strength-bump" / "summary.json").read_text())
    largest = max(np.linalg.norm(np.asarray(v)[:3]) for c in distilled for v in c.loads.values())
    print(f"\n{chain.name}: {len(distilled)} bump instants, worst residual by hand "
          f"{worst[0]:.1e} (force), {worst[1]:.1e} (moment), by the code {worst[2]:.1e}; "
          f"largest pickup load {largest:.0f} N, minimum RF {s['minimum_reserve_factor']:.3f} "
          f"({s['critical_member']}, {s['critical_case']})")


@slow
def test_a_tube_carrying_an_off_frame_pickup_responds_to_its_load(chain, tmp_path):
    """The tied pickup with the largest load of any case, and the tube it is tied to: a
    loadcases.yaml with that case, the case with the pickup's load doubled, and the pickup's
    load alone (each balanced by the chassis's acceleration); ``strength --loads`` on it. The
    pickup alone stresses its tube to a real share of the case's stress, doubling it raises
    the tube's peak von Mises stress by that much again at most (the stresses add) and by 30 %
    or more here, and its reserve factor falls with it (before the pickups' loads were lost,
    the tube's reserve factor did not move)."""
    vehicle, cases, chassis = _cases(chain)
    centre = chassis.centre_of_mass()
    tied = {n: how for c in vehicle.suspension.corners
            for n, (_, how) in c.off_frame_points().items() if how.kind == "tube"}
    _, case, pickup = max(((np.linalg.norm(c.loads[n][:3]), c, n) for c in cases for n in tied),
                          key=lambda t: t[0])
    how = tied[pickup]

    def scaled(k):
        loads = dict(case.loads)
        loads[pickup] = tuple(k * np.asarray(loads[pickup], float))
        return balanced(chassis, replace(case, name="doubled", loads=loads), centre)[0]

    alone = balanced(chassis, replace(case, name="alone", loads={pickup: case.loads[pickup]},
                                      acceleration=(0.0, 0.0, 0.0),
                                      angular_acceleration=(0.0, 0.0, 0.0),
                                      angular_velocity=(0.0, 0.0, 0.0),
                                      gravity=(0.0, 0.0, 0.0)), centre)[0]
    file = tmp_path / "loadcases.yaml"
    file.write_text(loadcases_text([case, scaled(2.0), alone]))
    run_cli(["strength", str(chain.folder), "--loads", str(file), "--out", str(tmp_path / "s")])
    with open(tmp_path / "s" / "strength.csv", newline="") as f:
        rows = {r["case"]: r for r in csv.DictReader(f)
                if r["member"] in (f"{how.a}-{how.b}", f"{how.b}-{how.a}")}
    vm = {k: float(rows[k]["von_mises_mpa"]) for k in (case.name, "doubled", "alone")}
    rf = {k: float(rows[k]["reserve_factor"]) for k in (case.name, "doubled")}
    print(f"\n{chain.name}: {pickup} in {case.name!r} ({np.linalg.norm(case.loads[pickup][:3]):.0f}"
          f" N) on tube {how.a}-{how.b}: von Mises {vm[case.name]:.1f} MPa, doubled "
          f"{vm['doubled']:.1f}, alone {vm['alone']:.1f}; RF {rf[case.name]:.3f} -> "
          f"{rf['doubled']:.3f}")
    assert vm["alone"] > 0.3 * vm[case.name]
    assert vm["doubled"] <= (vm[case.name] + vm["alone"]) * (1 + 1e-6)
    assert vm["doubled"] > 1.3 * vm[case.name]
    assert rf["doubled"] < rf[case.name] / 1.3


@slow
def test_the_optimised_car_meets_its_targets(chain):
    s = json.loads((chain.outputs["optimise"] / "summary.json").read_text())
    assert s["discrete"]["mass_kg"] < s["initial"]["mass_kg"]
    assert s["discrete"]["min_reserve_factor"] >= 1.0 - 1e-9
    assert s["discrete"]["twist_nm_per_deg"] >= s["initial"]["twist_nm_per_deg"] * (1 - 1e-6)


@slow
@pytest.mark.parametrize("manoeuvre", ["bump", "turn", "braking"])
def test_the_manoeuvres_recorded_loads_balance_the_chassis(chain, manoeuvre):
    """Pickups (off-frame ones under their own names), occupants, the drive and gravity give
    the chassis its m a at every sample (tests/test_own_car_manoeuvre.py's check, from the
    command's history.nc): 1e-3 of the largest pickup load. What is left is the bump's Newton
    tolerance (relative 1e-5): on the deck car 0.74 N of 1.29 kN (5.7e-4) in the last steps
    before its bump, 1.6e-3 N with a tolerance of 1e-8; a lost or doubled pickup load is
    10-1000 N. (1e-4 passed while the rear's yaw fight, docs/multibody.md, made the largest
    load 6.3 kN.)"""
    import xarray as xr

    folder = chain.outputs[manoeuvre]
    assert json.loads((folder / "summary.json").read_text())["completed"]
    vehicle = load_vehicle(chain.folder)
    with xr.open_dataset(folder / "history.nc") as ds:
        residual = newton_residual(ds.load(), tube_inertia(vehicle)[0], (0.0, 0.0, 9.80665))
        largest = float(np.abs(ds["pickup_force"].values).max())
    share = float(np.abs(residual).max()) / largest
    print(f"\n{chain.name} {manoeuvre}: largest pickup load {largest:.0f} N, Newton residual "
          f"{share:.1e} of it")
    assert share < 1e-3


@slow
def test_braking_on_the_starter_tyre_holds_its_target(chain):
    """The tyres.yaml new writes (or the example's) carries the braking: the 0.8 g the
    walk-through asks within 3 %, from within 5 % of its 8 m/s, no event (no lock, no
    friction limit, speed and deceleration reached), and Newton's law along the car: the
    tyres' longitudinal forces are -m a over the steady window (2 %)."""
    import xarray as xr

    folder = chain.outputs["braking"]
    s = json.loads((folder / "summary.json").read_text())
    assert s["completed"] and not s["events"], s["events"]
    assert s["steady_deceleration_g"] == pytest.approx(0.8, rel=0.03)
    assert s["speed_at_brake_start_m_per_s"] == pytest.approx(8.0, rel=0.05)
    lo, hi = s["steady_window_s"]
    with xr.open_dataset(folder / "history.nc") as ds:
        t = ds["time"].values
        w = (t >= lo) & (t <= hi) & np.r_[True, np.diff(t) > 1e-12]
        fx = float(ds["tyre_fx"].values[w].sum(axis=1).mean())
        mass = float(ds.attrs["vehicle_mass_kg"])
    assert fx == pytest.approx(-mass * s["steady_deceleration_m_per_s2"], rel=0.02)


@slow
def test_the_walkthrough_says_what_the_commands_print(deck_chain):
    """docs/own-car.md quotes the deck car's minimum reserve factor and its tube: the numbers
    of the run as written."""
    chain = deck_chain
    text = DOC.read_text(encoding="utf-8")
    section = text[text.index(SECTION):]
    found = re.search(r"minimum reserve factor (\d+\.\d+), tube (N\d+-N\d+)", section)
    assert found, "the walk-through no longer quotes strength's minimum"
    s = json.loads((chain.outputs["strength"] / "summary.json").read_text())
    assert f"{s['minimum_reserve_factor']:.2f}" == found.group(1)
    assert s["critical_member"] == found.group(2)


def test_a_sections_table_beside_a_deck_only_adds_keys(tmp_path):
    """What optimise writes for a deck car's variant (a metric size's key in
    sections_optimised.csv) reads back; a table redefining a deck section is refused."""
    import shutil

    from chassisfe.errors import InputError

    folder = tmp_path / "car"
    shutil.copytree(DECK, folder, ignore=shutil.ignore_patterns("*.py", "__pycache__"))
    table = folder / "extra.csv"
    table.write_text("key,shape,dim1,dim2,units\nt25.400x2.400,tube,25.4,2.4,mm\n")
    spec = folder / "vehicle.yaml"
    spec.write_text(spec.read_text() + "sections: extra.csv\nvariants:\n  thick:\n    resize:\n"
                    '      - {group: BULKHEADS, to: "t25.400x2.400"}\n')
    v = load_vehicle(folder).with_variant("thick")
    assert {v.frame.sections[m.section].dims for m in v.frame.members
            if m.group == "BULKHEADS"} == {(0.0254, 0.0024)}
    deck_key = next(iter(load_vehicle(DECK).frame.sections))
    table.write_text(f"key,shape,dim1,dim2,units\n{deck_key},tube,25.4,2.4,mm\n")
    with pytest.raises(InputError, match="redefines the deck's section"):
        load_vehicle(folder)
