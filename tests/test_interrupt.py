"""Ctrl-C and output folders: a SIGINT sent from the test at a chosen moment (the signal is
raised in this process, where the command runs) leaves the old folder or the new one, never a
mix, and a manoeuvre stopped in its ramp keeps its partial histories, marked as such, with
exit code 130."""

from __future__ import annotations

import json
import os
import signal
from pathlib import Path

import pytest
from typer.testing import CliRunner

from chassisfe.cli import app
from chassisfe.io import outdir
from chassisfe.manoeuvres import bump as bump_module
from chassisfe.manoeuvres import runner
from paths import EXAMPLE


def _sigint():
    os.kill(os.getpid(), signal.SIGINT)


@pytest.fixture(autouse=True)
def _sigint_raises_keyboardinterrupt():
    """A shell starts a background job with SIGINT ignored, and Python then installs no
    KeyboardInterrupt handler: give these tests the interactive default, then restore."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    yield
    signal.signal(signal.SIGINT, previous)


def test_interrupt_while_staging_keeps_the_old_folder(tmp_path):
    out = tmp_path / "r"
    out.mkdir()
    (out / "old.txt").write_text("old")
    with pytest.raises(KeyboardInterrupt):
        with outdir.staged_output(out) as stage:
            (stage / "new.txt").write_text("new")
            _sigint()
    assert sorted(p.name for p in out.iterdir()) == ["old.txt"]
    assert [p.name for p in tmp_path.iterdir()] == ["r"]          # no staging left


def test_interrupt_during_the_swap_gives_the_whole_new_folder(tmp_path, monkeypatch):
    """SIGINT and SIGTERM are held off across the two renames: the signal arrives after."""
    out = tmp_path / "r"
    out.mkdir()
    (out / "mode_25.vtk").write_text("old")
    real = Path.rename
    sent = []

    def rename(self, target):
        if not sent:                       # the first rename of the swap
            sent.append(1)
            _sigint()
        return real(self, target)
    monkeypatch.setattr(Path, "rename", rename)
    with pytest.raises(KeyboardInterrupt):
        with outdir.staged_output(out) as stage:
            (stage / "mode_01.vtk").write_text("new")
    assert sent
    assert sorted(p.name for p in out.iterdir()) == ["mode_01.vtk"]  # replaced, not merged
    assert [p.name for p in tmp_path.iterdir()] == ["r"]


def test_stale_staging_is_cleaned_and_bad_targets_refused(tmp_path):
    (tmp_path / ".r.staging-abc").mkdir()
    with outdir.staged_output(tmp_path / "r") as stage:
        (stage / "a").write_text("x")
    assert sorted(p.name for p in tmp_path.iterdir()) == ["r"]
    (tmp_path / "f").write_text("a file")
    for bad in ("", str(tmp_path / "f")):
        res = CliRunner().invoke(app, ["modal", str(EXAMPLE), "--out", bad])
        assert res.exit_code == 2 and "--out" in res.output


def test_interrupted_modal_swap_leaves_a_whole_folder(tmp_path, monkeypatch):
    out = tmp_path / "m"
    first = CliRunner().invoke(app, ["modal", str(EXAMPLE), "--modes", "8", "--out", str(out)])
    assert first.exit_code == 0
    real, sent = Path.rename, []

    def rename(self, target):
        if not sent and str(target) == str(out) or (not sent and ".old-" in str(target)):
            sent.append(1)
            _sigint()
        return real(self, target)
    monkeypatch.setattr(Path, "rename", rename)
    res = CliRunner().invoke(app, ["modal", str(EXAMPLE), "--modes", "4", "--out", str(out)])
    assert sent and res.exit_code == 130
    names = {p.name for p in out.iterdir()}
    assert "mode_05_torsion.vtk" not in names and not any("mode_08" in n for n in names)
    assert json.loads((out / "summary.json").read_text())      # the new folder, whole


@pytest.mark.slow
def test_bump_interrupted_in_the_settle_writes_nothing(tmp_path, monkeypatch):
    pytest.importorskip("exudyn")
    real = runner.settle

    def settle(*args, **kwargs):
        _sigint()
        return real(*args, **kwargs)
    monkeypatch.setattr(runner, "settle", settle)
    out = tmp_path / "b"
    res = CliRunner().invoke(app, ["bump", str(EXAMPLE), "--ramp", "0.3", "--hold", "0.1",
                                   "--order", "1", "--elements", "2", "--modes", "10",
                                   "--out", str(out)])
    assert res.exit_code == 130, res.output
    assert not out.exists() and list(tmp_path.iterdir()) == []


@pytest.mark.slow
def test_bump_interrupted_in_the_ramp_keeps_the_partial_history(tmp_path, monkeypatch):
    pytest.importorskip("exudyn")
    real = bump_module.speed_ramp

    def ramp(t0, x0, speed, ramp_time):
        x = real(t0, x0, speed, ramp_time)
        sent = []

        def drive(t):
            if t > t0 + 0.1 and not sent:
                sent.append(1)
                _sigint()
            return x(t)
        return drive
    monkeypatch.setattr(bump_module, "speed_ramp", ramp)
    out = tmp_path / "b"
    res = CliRunner().invoke(app, ["bump", str(EXAMPLE), "--ramp", "0.3", "--hold", "0.1",
                                   "--order", "1", "--elements", "2", "--modes", "10",
                                   "--out", str(out)])
    assert res.exit_code == 130, res.output
    s = json.loads((out / "summary.json").read_text())
    assert s["completed"] is False and s["stop"] == "interrupted"
    kinds = [e["kind"] for e in s["events"]]
    assert "interrupted" in kinds and "diverged" not in kinds
    assert 1.0 < s["gravity_step_s"] + s["simulated_s"] < 1.3      # stopped early in the ramp
    assert (out / "history.nc").exists()
