"""Bad command lines: one line ``error: --option: ...``, exit code 2, nothing written;
messages printed literally; a frame of disconnected parts named (issue 12, inputs)."""

import shutil
from pathlib import Path

import pytest
from typer.testing import CliRunner

from chassisfe.cli import app

DATA = Path(__file__).parent / "data"
BOX = str(DATA / "box_vehicle")
NODES = ["--nodes", str(DATA / "appendix_b" / "nodes.inp"), "--lines",
         str(DATA / "appendix_b" / "lines.inp")]
runner = CliRunner()

# (arguments, the option the line names)
CASES = [
    (["modal", BOX, "--modes", "abc"], "--modes"),
    (["modal", BOX, "--modes", "0"], "--modes"),
    (["modal", BOX, "--modes", "-3"], "--modes"),
    (["modal", BOX, "--modes", "100000"], "--modes"),
    (["modal", BOX, "--modes", "1.5"], "--modes"),
    (["modal", BOX, "--modes"], "--modes"),
    (["modal", BOX, "--order", "0"], "--order"),
    (["modal", BOX, "--order", "3"], "--order"),
    (["modal", BOX, "--order", "x"], "--order"),
    (["modal", BOX, "--elements", "0"], "--elements"),
    (["modal", BOX, "--elements", "65"], "--elements"),
    (["modal", BOX, "--elements", "-1"], "--elements"),
    (["modal", BOX, "--bogus"], "--bogus"),
    (["modal", *NODES, "--units", "furlong"], "units"),
    (["modal", NODES[0], NODES[1]], None),
    (["modal", BOX, "--variant", "nope"], None),
    (["twist"], "EXAMPLE"),
    (["twist", BOX, "--twist-force", "abc"], "--twist-force"),
    (["twist", BOX, "--twist-force", "-5"], "--twist-force"),
    (["twist", BOX, "--twist-force", "1,inf"], "--twist-force"),
    (["twist", BOX, "--twist-force", "1,nan"], "--twist-force"),
    (["twist", BOX, "--twist-force", "1:0:1"], "--twist-force"),
    (["twist", BOX, "--order", "5"], "--order"),
    (["twist", BOX, "--elements", "1000"], "--elements"),
    (["twist", BOX, "--out"], "--out"),
    (["twist", BOX, "--suspension", "rigid"], "--suspension"),
    (["study", BOX, "--modes", "0"], "--modes"),
    (["study", BOX, "--modes", "x"], "--modes"),
    (["study", BOX, "--variants", "base,stiff"], "--variants"),
    (["kinematics"], "EXAMPLE"),
    (["kinematics", BOX, "--points", "1"], "--points"),
    (["kinematics", BOX, "--points", "1000000"], "--points"),
    (["kinematics", BOX, "--points", "x"], "--points"),
    (["kinematics", BOX, "--travel-mm", "0"], "--travel-mm"),
    (["kinematics", BOX, "--travel-mm", "nan"], "--travel-mm"),
    (["kinematics", BOX, "--travel-mm", "1e300"], "--travel-mm"),
    (["kinematics", BOX, "--rack-mm", "-1"], "--rack-mm"),
    (["export-ccx", BOX, "--modes", "0"], "--modes"),
    (["export-ccx", BOX, "--elements", "0"], "--elements"),
    (["export-ccx", BOX, "--elements", "100"], "--elements"),
    (["panel-study", "--modes", "0"], "--modes"),
    (["panel-study", "--modes", "x"], "--modes"),
    (["panel-study", "--edges", "pinned"], "--edges"),
    (["panel-study", "--length-mm", "-3"], "--length-mm"),
    (["panel-study", "--element-size-mm", "0"], "--element-size-mm"),
    (["laminate-strains", "--step", "0"], "--step"),
    (["laminate-strains", "--nx", "abc"], "--nx"),
    (["laminate"], "LAYUP"),
    (["laminate", "[/b]"], "layup"),
    (["laminate", "[0]_99999"], "layup"),
    (["laminate", "[45]", "--ply", "[/b]"], "layup"),
    (["laminate", "[45]", "--ply-thickness", "x"], "--ply-thickness"),
    (["laminate", "[45]", "--ply-thickness", "0"], None),
    (["bump", BOX, "--modes", "0"], "--modes"),
    (["bump", BOX, "--variant", "stiff"], "--variant"),
    (["braking", BOX, "--variant", "stiff"], "--variant"),
    (["loads", BOX, "--variant", "stiff"], "--variant"),
    (["bump", BOX, "--order", "4"], "--order"),
    (["bump", BOX, "--elements", "0"], "--elements"),
    (["turn", BOX, "--modes", "x"], "--modes"),
]


def _one_line_error(result, option):
    text = result.output.strip()
    assert result.exit_code == 2, text
    assert len(text.splitlines()) == 1 and text.startswith("error:"), text
    assert "Traceback" not in text and "Usage:" not in text and "\u256d" not in text, text
    if option:
        assert f" {option}:" in text, text
    return text


@pytest.mark.parametrize("args,option", CASES, ids=[" ".join(a[:1] + a[2:] if len(a) > 1
                                                           and a[1] == BOX else a)
                                                  for a, _ in CASES])
def test_bad_option_is_one_line(tmp_path, args, option):
    out = tmp_path / "out"
    needs_out = args[0] not in ("laminate",) and "--out" not in args
    result = runner.invoke(app, args + (["--out", str(out)] if needs_out else []))
    _one_line_error(result, option)
    assert not out.exists() and not list(tmp_path.iterdir())


@pytest.mark.parametrize("text", ["[/b]", "[bold]x[/]", "[c12.7]", "[link=x]y"])
def test_messages_are_printed_literally(text):
    result = runner.invoke(app, ["laminate", "[45]", "--ply", text])
    assert text in _one_line_error(result, "layup")


def test_markup_in_a_layup_and_out_path_is_printed_literally(tmp_path):
    result = runner.invoke(app, ["laminate", "[c12.7/0]_S"])
    assert result.exit_code == 0 and "[c12.7/0]_S" in result.output, result.output
    out = tmp_path / "[bold]x[/b]"
    result = runner.invoke(app, ["laminate-strains", "--out", str(out), "--step", "30"])
    assert result.exit_code == 0, result.output
    assert "[bold]x[/b]" in " ".join(result.output.split()).replace(" ", "") or \
        "[bold]x[/b]" in result.output.replace("\n", "")


def _disjoint(tmp_path) -> Path:
    folder = tmp_path / "disjoint"
    shutil.copytree(DATA / "box_vehicle", folder)
    lines = folder / "lines.inp"
    lines.write_text("\n".join(row for row in lines.read_text().splitlines()
                               if not row.startswith(("FH,1,MH", "FH,2,MH", "FH,3,MH",
                                                      "FH,4,MH"))) + "\n")
    return folder


@pytest.mark.parametrize("command", ["twist", "modal", "export-ccx"])
def test_disconnected_frame_is_named(tmp_path, command):
    out = tmp_path / "out"
    result = runner.invoke(app, [command, str(_disjoint(tmp_path)), "--out", str(out)])
    text = result.output.strip().splitlines()[-1]
    assert result.exit_code == 2, result.output
    assert "2 disconnected parts" in text, text
    assert "FB1, FB2, FB3, FB4, FH1, FH2, FH3, FH4" in text
    assert "MH1, MH2, MH3, MH4, RB1, RB2, RB3, RB4" in text
    assert ":" not in text.split("part 1:")[1].split(";")[0].replace(",", "")  # user nodes only
    assert not out.exists()
