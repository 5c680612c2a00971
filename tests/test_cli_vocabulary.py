"""One CLI vocabulary (issue 30, item 6; docs/cli.md): every option of every command is in the
"CLI vocabulary" table with its command listed, no option name carries two meanings and no
meaning goes under two names, an option with a unit says it in its help, accelerations are in g,
and each renamed option's old spelling is a hidden alias that still works and warns once."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import typer.main
from typer.testing import CliRunner

from chassisfe.cli import app
from chassisfe.commands import _vocabulary
from chassisfe.commands._vocabulary import RENAMED, renamed
from chassisfe.errors import InputError

DOC = Path(__file__).resolve().parents[1] / "docs" / "cli.md"
ROOT = "chassisfe"


def _table(marker: str) -> list[list[str]]:
    """The rows (cells, backticks stripped) of the table after ``<!-- marker: ...-->``."""
    lines = DOC.read_text(encoding="utf-8").splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"<!-- {marker}:"))
    rows = []
    for line in lines[start + 3:]:
        if not line.startswith("|"):
            break
        rows.append([c.strip().strip("`") for c in line.strip().strip("|").split("|")])
    return rows


def vocabulary() -> list[dict]:
    return [{"option": o, "meaning": m, "unit": u,
             "commands": {c.strip() for c in cs.split(",")}}
            for o, m, u, cs in _table("vocabulary")]


def app_options() -> dict[tuple[str, str], object]:
    """(command, long option name) -> the Click parameter, every command and the root."""
    group = typer.main.get_command(app)
    out = {(ROOT, max(p.opts, key=len)): p for p in group.params
           if p.param_type_name == "option"}
    for name, cmd in group.commands.items():
        for p in cmd.params:
            if p.param_type_name == "option":
                out[(name, max(p.opts, key=len))] = p
    return out


def _shown(options):
    return {k: p for k, p in options.items() if not p.hidden}


def test_every_option_is_in_the_vocabulary_with_its_command():
    rows = {r["option"]: r for r in vocabulary()}
    missing = [f"{c} {o}" for (c, o) in _shown(app_options()) if o not in rows]
    unlisted = [f"{c} {o}" for (c, o) in _shown(app_options())
                if o in rows and c not in rows[o]["commands"]]
    assert not missing, f"options not in docs/cli.md's vocabulary: {missing}"
    assert not unlisted, f"commands not listed in the option's row: {unlisted}"


def test_the_vocabulary_lists_no_option_a_command_lacks():
    have = set(_shown(app_options()))
    stale = [f"{c} {r['option']}" for r in vocabulary() for c in sorted(r["commands"])
             if (c, r["option"]) not in have]
    assert not stale, f"docs/cli.md lists options the commands do not have: {stale}"


def test_one_meaning_per_name_and_one_name_per_meaning():
    rows = vocabulary()
    names = [r["option"] for r in rows]
    assert len(names) == len(set(names)), "an option with two meanings (two rows): " + str(
        sorted({n for n in names if names.count(n) > 1}))
    meanings = [" ".join(r["meaning"].lower().split()) for r in rows]
    twice = sorted({m for m in meanings if meanings.count(m) > 1})
    assert not twice, f"a meaning under two names: {twice}"


def _says(help_text: str, unit: str) -> bool:
    """``unit`` in ``help_text`` as a unit of its own (``m/s`` not inside ``m/s^2``)."""
    return re.search(rf"(?<![\w/^]){re.escape(unit)}(?![\w/^])", help_text or "") is not None


def test_an_option_with_a_unit_says_it_in_its_help():
    units = {r["option"]: r["unit"] for r in vocabulary()}
    wrong = [f"{c} {o} ({units[o]}): {p.help!r}" for (c, o), p in _shown(app_options()).items()
             if units.get(o, "-") not in ("-", "SI") and not _says(p.help, units[o])]
    assert not wrong, f"help without the table's unit: {wrong}"


def test_accelerations_are_in_g():
    """Every acceleration option shown is in g (its help says so, none says m/s^2)."""
    rows = [r for r in vocabulary() if "accel" in r["meaning"] or "decel" in r["meaning"]]
    assert {r["option"] for r in rows} >= {"--decel-g", "--lateral-g", "--state"}
    assert {r["unit"] for r in rows} == {"g"}
    for (c, o), p in _shown(app_options()).items():
        assert "m/s^2" not in (p.help or "") or o in ("--sweep", "--set"), (c, o, p.help)


def test_renamed_options_are_hidden_aliases_beside_their_new_name():
    options = app_options()
    rows = _table("renamed")
    assert {old for old, *_ in rows} == set(RENAMED)
    for old, new, commands, _why in rows:
        for c in (c.strip() for c in commands.split(",")):
            assert options[(c, old)].hidden, (c, old)
            assert not options[(c, new)].hidden, (c, new)
    hidden = {(c, o) for (c, o), p in options.items() if p.hidden}
    assert hidden == {(c.strip(), old) for old, _n, cs, _w in rows for c in cs.split(",")}


def test_renamed_warns_once_converts_and_refuses_both(monkeypatch, capsys):
    monkeypatch.setattr(_vocabulary, "_warned", set())
    assert renamed(None, 9.80665, "--lateral-g", "--accel", convert=lambda a: a / 9.80665) \
        == pytest.approx(1.0)
    assert renamed(None, 4.0, "--lateral-g", "--accel") == 4.0
    assert renamed(0.5, None, "--lateral-g", "--accel") == 0.5
    with pytest.raises(InputError, match="give --lateral-g only"):
        renamed(0.5, 4.0, "--lateral-g", "--accel")
    err = capsys.readouterr().err
    assert err.count("--accel is deprecated, use --lateral-g") == 1, err


@pytest.mark.parametrize("args, old, new", [
    (["turn", "--accel", "5"], "--accel", "--lateral-g"),
    (["launch", "--time", "1.0"], "--time", "--launch-time"),
    (["optimise", "--maxiter", "5"], "--maxiter", "--max-iterations"),
    (["strength", "--loads", "loadcases.yaml"], "--loads", "--loads-file"),
    (["twist", "--loads", "100,200"], "--loads", "--twist-force"),
])
def test_an_old_spelling_still_runs_the_command(tmp_path, monkeypatch, args, old, new):
    """The alias is accepted (no "no such option") and warned about; the command goes on to
    the missing vehicle folder, the error it would give with the new spelling."""
    monkeypatch.setattr(_vocabulary, "_warned", set())
    missing = str(tmp_path / "no-such-folder")
    res = CliRunner().invoke(app, [args[0], missing, *args[1:], "--out",
                                   str(tmp_path / "out")])
    text = " ".join(res.output.split())
    assert f"{old} is deprecated, use {new}" in text, text
    assert "no such option" not in text and res.exit_code == 2, text


def test_twist_alias_errors_name_the_spelling_given(tmp_path):
    res = CliRunner().invoke(app, ["twist", "x", "--loads", "abc"])
    assert res.exit_code == 2 and "--loads:" in " ".join(res.output.split())
    res = CliRunner().invoke(app, ["twist", "x", "--twist-force", "abc"])
    assert res.exit_code == 2 and "--twist-force:" in " ".join(res.output.split())
