"""Ctrl-C on a Dask run (issue 27 item 4): one line, exit code 130, no traceback from the
workers or the nanny, no "port in use" noise, and no worker process left behind."""

import shutil
import signal
import subprocess
import sys
import time
from pathlib import Path

import psutil
import pytest

from paths import EXAMPLE

pytestmark = pytest.mark.slow
CHASSISFE = Path(sys.executable).with_name("chassisfe")


def test_ctrl_c_on_a_dask_batch_is_one_line_and_leaves_no_worker(tmp_path):
    exe = str(CHASSISFE) if CHASSISFE.exists() else shutil.which("chassisfe")
    p = subprocess.Popen([exe, "loads", str(EXAMPLE), "--manoeuvres", "bump", "--set",
                          "bump.ramp_time=0.5", "--out", str(tmp_path / "out")],
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                         preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    t0, workers = time.time(), []
    while time.time() - t0 < 180 and p.poll() is None:      # until the workers run
        workers = psutil.Process(p.pid).children(recursive=True)
        if len(workers) >= 3:
            break
        time.sleep(0.5)
    assert len(workers) >= 3, "the cluster did not start"
    time.sleep(2.0)
    workers = psutil.Process(p.pid).children(recursive=True)
    p.send_signal(signal.SIGINT)
    _, err = p.communicate(timeout=60)
    assert p.returncode == 130, err
    lines = [line for line in err.splitlines() if line.strip()]
    assert lines[-1] == "interrupted: nothing written", err
    for noise in ("Traceback", "Task exception was never retrieved", "already in use",
                  "distributed."):
        assert noise not in err, err
    time.sleep(2.0)
    alive = [w.pid for w in workers if w.is_running() and w.status() != psutil.STATUS_ZOMBIE]
    assert not alive
    assert not (tmp_path / "out").exists()
