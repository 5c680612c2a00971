"""``chassisfe new``: a starting vehicle folder from a frame and a hardpoint table."""

import numpy as np
import pytest
import yaml
from cli_runner import run_cli as _run

from chassisfe.io.design_file import load_design
from chassisfe.io.vehicle_folder import load_vehicle
from paths import EXAMPLE, ROOT

CAR = ROOT / "examples" / "pushrod_arb"


def test_new_folder_from_node_line_files_loads_and_checks(tmp_path):
    """The fsae2012 frame's Appendix B files (in) with the pushrod_arb table (mm, the same
    frame): the folder loads, its corners are the table's, check passes."""
    folder = tmp_path / "mycar"
    _run(["new", str(folder), "--nodes", str(EXAMPLE / "nodes.inp"), "--lines",
          str(EXAMPLE / "lines.inp"), "--units", "in", "--hardpoints",
          str(CAR / "hardpoints.csv")])
    assert sorted(p.name for p in folder.iterdir()) == ["design.yaml", "hardpoints.csv",
                                                        "lines.inp", "nodes.inp",
                                                        "suspension.yaml", "tyres.yaml",
                                                        "vehicle.yaml"]
    v = load_vehicle(folder)
    ref = load_vehicle(CAR)
    # the placeholder tyre: the example's published set, on the table's tyre radius
    assert dict(v.tyre.coefficients) == dict(load_vehicle(EXAMPLE).tyre.coefficients)
    assert v.tyre.r0 == pytest.approx(np.mean([a.tyre.radius for a in v.suspension.axles.values()]))
    for c in ref.suspension.corners:
        assert np.allclose(v.suspension.corner(c.name).point("WHEEL_CENTRE"),
                           c.point("WHEEL_CENTRE"), atol=1e-9)
        assert np.allclose(v.corners[c.name].wheel_centre, c.point("WHEEL_CENTRE"),
                           atol=1e-6)
    assert v.suspension.axles["front"].anti_roll_bar.kind == "U"
    assert v.suspension.rack is not None and len(v.stations) >= 2
    _run(["check", str(folder), "--out", str(tmp_path / "c")])


def test_new_refuses_a_folder_that_is_not_empty_unless_forced(tmp_path):
    folder = tmp_path / "mycar"
    folder.mkdir()
    (folder / "notes.txt").write_text("mine")
    args = ["new", str(folder), "--abaqus", str(CAR / "frame.inp"), "--units", "mm",
            "--hardpoints", str(CAR / "hardpoints.csv")]
    result = _run(args, 2)
    assert "exists and is not empty: give --force" in result.output
    assert (folder / "notes.txt").read_text() == "mine"
    _run(args + ["--force"])
    assert not (folder / "notes.txt").exists() and (folder / "frame.inp").exists()
    assert load_vehicle(folder).frame.names[0] == "N1"


def test_new_writes_nothing_when_the_table_is_bad(tmp_path):
    bad = tmp_path / "hp.csv"
    bad.write_text("name,x,y,z\nfront.UBJ,1,2,3\n")
    folder = tmp_path / "mycar"
    result = _run(["new", str(folder), "--abaqus", str(CAR / "frame.inp"), "--units", "mm",
                   "--hardpoints", str(bad)], 2)
    assert f"{bad}:1: units: the unit is not given" in result.output
    assert not folder.exists() and not list(tmp_path.glob(".mycar*"))


def test_new_from_a_deck_writes_allowables_and_a_design_the_chain_reads(tmp_path):
    """A deck's *MATERIAL has no strengths: new gives a steel the FSAE rules' allowables
    (F.3.4.2), so strength runs on the folder as written (it stopped with 'material ... has no
    yield strength'), and writes a design.yaml that reads against the frame, each group held
    to the largest F.3.4.1 size it meets now (the fsae2012 example's hand-made rules)."""
    folder = tmp_path / "mycar"
    result = _run(["new", str(folder), "--abaqus", str(CAR / "frame.inp"), "--units", "mm",
                   "--hardpoints", str(CAR / "hardpoints.csv")])
    assert "allowables.STEEL4130: the FSAE rules' steel" in result.output
    v = load_vehicle(folder)
    steel = v.frame.materials["STEEL4130"]
    assert (steel.yield_strength, steel.welded_yield) == (305e6, 180e6)
    assert "F.3.4.2" in steel.allowables_source
    spec = load_design(folder / "design.yaml", v.frame, [])
    rules = {g.name: g.rule for g in spec.groups}
    hand = yaml.safe_load((EXAMPLE / "design.yaml").read_text())["groups"]
    for name, group in hand.items():       # the deck's ELSETs are <group>_<section key>
        if name in ("REAR_RAILS", "REAR_SIDE", "FB_BRACE"):
            continue                        # split by section; FB_BRACE: C here, none there
        mine = [r for k, r in rules.items() if k.rsplit("_", 1)[0] == name]
        assert mine == [group.get("rule")], name
    assert {s.od for s in spec.catalogue} >= {m.dims[0] for m in v.frame.sections.values()}
    _run(["strength", str(folder), "--out", str(tmp_path / "s")])


def test_no_allowables_are_guessed_for_a_material_that_is_not_steel():
    from dataclasses import replace

    from chassisfe.io.starter_design import starter_allowables

    frame = load_vehicle(CAR).frame
    alu = replace(frame.materials["STEEL4130"], E=69e9, rho=2700.0, yield_strength=None,
                  welded_yield=None, ultimate_strength=None, welded_ultimate=None)
    out, notes = starter_allowables(frame.replace(materials={"STEEL4130": alu}))
    assert out == {} and "none written for STEEL4130" in notes[0]
