"""Run CalculiX (``ccx -i job``) and read its ``.dat`` file.

ccx exits 0 when it meets an unknown keyword: it only prints a WARNING and skips the card
(seen with ccx 2.20). So the runner reads the log and refuses any ERROR and any WARNING that the
caller did not expect.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import time
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from ..errors import SolverError

INSTALL_HINT = "apt-get install -y calculix-ccx"
# ccx's own material for MASS elements has no elastic constants; it says so every time.
EXPECTED_WARNINGS = ("were assigned to material MASS",)


class CalculixError(SolverError):
    """ccx failed, or reported an ERROR or an unexpected WARNING (``line`` is the message)."""

    def __init__(self, message: str, line: str = "", log: Path | None = None):
        self.line, self.log = line, log
        super().__init__(message)


class CalculixNotFound(CalculixError):
    """The ``ccx`` binary is not on PATH."""


@dataclass(frozen=True)
class CcxRun:
    """Files of one finished ccx job, its log text and the warnings it was allowed."""

    inp: Path
    dat: Path
    frd: Path
    log: Path
    log_text: str
    seconds: float
    warnings: tuple[str, ...] = ()


@dataclass(frozen=True)
class DatResults:
    """What a ``.dat`` file holds: eigenfrequencies (Hz, in mode order, one array per
    ``*FREQUENCY`` step) and, per printed static step (in order, ``times`` its step-end
    total time), node number -> (u1, u2, u3) and -> (RF1, RF2, RF3), and element number ->
    (n_points, 6) integration-point stresses sxx, syy, szz, sxy, sxz, syz (global axes, the
    ``*EL PRINT`` S table) where printed."""

    frequency_steps: tuple[np.ndarray, ...]
    times: tuple[float, ...]
    displacements: tuple[dict[int, tuple[float, float, float]], ...]
    forces: tuple[dict[int, tuple[float, float, float]], ...]
    stresses: tuple[dict[int, np.ndarray], ...] = ()

    @property
    def frequencies(self) -> np.ndarray:
        """Frequencies (Hz) of the first ``*FREQUENCY`` step; empty if there is none."""
        return self.frequency_steps[0] if self.frequency_steps else np.zeros(0)


def ccx_executable(executable: str = "ccx") -> str:
    """Full path of the ccx binary, or CalculixNotFound with the install command."""
    found = shutil.which(executable)
    if found is None:
        raise CalculixNotFound(f"CalculiX binary {executable!r} not found on PATH; install "
                               f"it with `{INSTALL_HINT}`")
    return found


def run_ccx(inp_path: str | Path, timeout: float = 300.0,
            allowed_warnings: Iterable[str] = EXPECTED_WARNINGS,
            executable: str = "ccx") -> CcxRun:
    """Run ``ccx -i job`` in the deck's folder with one OpenMP thread (two were slower on
    these small beam models) and check its log. ``allowed_warnings`` are substrings of the
    warnings to tolerate; any other WARNING and every ERROR raise CalculixError."""
    binary = ccx_executable(executable)
    inp = Path(inp_path).resolve()
    if inp.suffix != ".inp" or not inp.is_file():
        raise CalculixError(f"no CalculiX deck at {inp} (expected an existing job.inp)")
    job, folder = inp.stem, inp.parent
    dat, frd, log = (folder / f"{job}{ext}" for ext in (".dat", ".frd", ".log"))
    for stale in (dat, frd):  # a failed run must not leave the previous results behind
        stale.unlink(missing_ok=True)
    env = dict(os.environ, OMP_NUM_THREADS="1")
    start = time.perf_counter()
    try:
        proc = subprocess.run([binary, "-i", job], cwd=folder, env=env, capture_output=True,
                              text=True, timeout=timeout)
    except subprocess.TimeoutExpired:
        raise CalculixError(f"ccx did not finish {inp.name} within {timeout:g} s") from None
    seconds = time.perf_counter() - start
    text = proc.stdout + proc.stderr
    log.write_text(text)
    allowed = check_log(text, proc.returncode, allowed_warnings, log)
    if not dat.is_file():
        raise CalculixError(f"ccx wrote no {dat.name} (see {log})", log=log)
    return CcxRun(inp, dat, frd, log, text, seconds, allowed)


def log_messages(text: str, kind: str) -> list[str]:
    """Each ``*WARNING``/``*ERROR`` message of a ccx log with its indented continuation
    lines joined into one line (ccx wraps messages over several lines)."""
    lines, out = text.splitlines(), []
    for i, line in enumerate(lines):
        if f"*{kind}" not in line:
            continue
        parts = [line.strip()]
        for nxt in lines[i + 1:]:
            if not nxt.strip() or not nxt.startswith(" ") or "*WARNING" in nxt \
                    or "*ERROR" in nxt:
                break
            parts.append(nxt.strip())
        out.append(" ".join(parts))
    return out


def check_log(text: str, returncode: int, allowed_warnings: Iterable[str] = EXPECTED_WARNINGS,
              log: Path | None = None) -> tuple[str, ...]:
    """Raise CalculixError for an ERROR, an unexpected WARNING, a non-zero exit or a job
    that did not finish; return the allowed warnings."""
    errors = log_messages(text, "ERROR")
    if errors:
        line = " | ".join(errors[:3])
        raise CalculixError(f"ccx reported: {line}", line, log)
    patterns = tuple(allowed_warnings)
    warnings = log_messages(text, "WARNING")
    unexpected = [w for w in warnings if not any(p in w for p in patterns)]
    if unexpected:
        # ccx splits one complaint over several WARNING lines (the card comes second)
        line = " | ".join(unexpected[:3])
        raise CalculixError(f"ccx warned (a skipped card gives wrong results silently): "
                            f"{line}", line, log)
    if returncode != 0:
        raise CalculixError(f"ccx exited with code {returncode} (see {log})", "", log)
    if "Job finished" not in text:
        raise CalculixError(f"ccx stopped before 'Job finished' (see {log})", "", log)
    return tuple(warnings)


_TABLE = re.compile(r"^\s*(displacements|forces)\s*\([^)]*\)\s*for set\s+(\S+)\s+and time\s+(\S+)")
_STRESS = re.compile(r"^\s*stresses\s*\(elem, integ\.pnt\.,sxx,syy,szz,sxy,sxz,syz\)\s*for set"
                     r"\s+(\S+)\s+and time\s+(\S+)")


def _real(text: str) -> float:
    """A Fortran real; ccx drops the E of three-digit exponents (1.234567-100)."""
    return float(re.sub(r"(?<=\d)([+-]\d{3})$", r"E\1", text))


def parse_dat(text: str) -> DatResults:
    """Eigenvalue tables (the FREQUENCY column in cycles/time) and *NODE PRINT tables of a
    ccx 2.20 ``.dat`` file. Tables of the same time are merged (several print sets)."""
    lines = text.splitlines()
    freq_steps: list[np.ndarray] = []
    by_time: dict[float, dict] = {}
    i = 0
    while i < len(lines):
        line = lines[i]
        if "E I G E N V A L U E   O U T P U T" in line:
            i, freqs = _eigen_rows(lines, i + 1)
            freq_steps.append(np.array(freqs))
            continue
        head = _TABLE.match(line)
        if head:
            kind, t = head.group(1), _real(head.group(3))
            i, rows = _node_rows(lines, i + 1)
            _at(by_time, t)[kind].update(rows)
            continue
        head = _STRESS.match(line)
        if head:
            i, stresses = _stress_rows(lines, i + 1)
            _at(by_time, _real(head.group(2)))["stresses"].update(stresses)
            continue
        i += 1
    times = tuple(by_time)
    return DatResults(tuple(freq_steps), times,
                      tuple(by_time[t]["displacements"] for t in times),
                      tuple(by_time[t]["forces"] for t in times),
                      tuple(by_time[t]["stresses"] for t in times))


def _at(by_time: dict, t: float) -> dict:
    return by_time.setdefault(t, {"displacements": {}, "forces": {}, "stresses": {}})


def _stress_rows(lines: list[str], i: int) -> tuple[int, dict[int, np.ndarray]]:
    """Rows ``element point sxx syy szz sxy sxz syz`` up to the blank line ending the table;
    points in ccx's order (row k of the array is point k + 1)."""
    rows: dict[int, list] = {}
    started = False
    while i < len(lines):
        parts = lines[i].split()
        if not parts:
            if started:
                break
        elif len(parts) == 8 and parts[0].isdigit() and parts[1].isdigit():
            rows.setdefault(int(parts[0]), []).append([_real(p) for p in parts[2:]])
            started = True
        else:
            break
        i += 1
    return i, {e: np.array(v) for e, v in rows.items()}


def _eigen_rows(lines: list[str], i: int) -> tuple[int, list[float]]:
    """Rows ``mode eigenvalue omega f imag`` after the header, up to the next table."""
    freqs, started = [], False
    while i < len(lines):
        parts = lines[i].split()
        if len(parts) == 5 and parts[0].isdigit():
            freqs.append(_real(parts[3]))
            started = True
        elif started and parts:
            break
        i += 1
    return i, freqs


def _node_rows(lines: list[str], i: int) -> tuple[int, dict[int, tuple[float, float, float]]]:
    """Rows ``node v1 v2 v3`` up to the blank line that ends the table."""
    rows: dict[int, tuple[float, float, float]] = {}
    started = False
    while i < len(lines):
        parts = lines[i].split()
        if not parts:
            if started:
                break
        elif parts[0].isdigit() and len(parts) == 4:
            v1, v2, v3 = (_real(p) for p in parts[1:])
            rows[int(parts[0])] = (v1, v2, v3)
            started = True
        else:
            break
        i += 1
    return i, rows


def read_dat(path: str | Path) -> DatResults:
    """Parse a ccx ``.dat`` file (see parse_dat)."""
    return parse_dat(Path(path).read_text())
