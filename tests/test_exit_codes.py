"""Exit codes a script can trust, and options checked before anything starts (issue 27, items
2 and 3; issue 26, item 3).

- Bad ``loads``/``optimise`` options (the manoeuvre registry's fields and values, ``--workers``,
  ``--scheduler``, ``--state``, ``--modes``): one line naming the option, exit code 2, nothing
  written, before the vehicle is read or a Dask worker starts.
- A failed manoeuvre task: the folder written with the tasks that succeeded, the failed ones
  marked in summary.json, exit code 3.
- An infeasible ``optimise``: said on the console, no ``optimised`` variant unless
  ``--accept-infeasible``, exit code 4.
- The registry: every manoeuvre by name in ``loads`` (a short instance of each through
  ``chassisfe loads`` on Dask, slow) and ``optimise --refresh-manoeuvres``; a worker killed
  under a task is recorded.
"""

from __future__ import annotations

import json
import socket
import threading
import time

import pytest

from cli_runner import run_cli
from paths import EXAMPLE

from chassisfe.analyses.loads import batch as loads_batch, study as loads
from chassisfe.manoeuvres import registry
from chassisfe.analyses.cluster import max_workers, parse_scheduler
from chassisfe.analyses.loads.study import TaskResult, make_tasks
from chassisfe.errors import InputError

ALL = ("bump", "turn", "braking", "launch", "skidpad", "turn-braking")
COARSE = ["--order", "1", "--elements", "2"]
#: a short instance of every manoeuvre (SI; coarse multibody chassis, 10 modes); measured on 2
#: busy cores: 15-30 s per task, the six on two workers in ~1.5 min
SHORT = ["--mbd-elements", "2", "--modes", "10", "--set", "hold_time=0.1",
         "--set", "bump.ramp_time=0.5", "--set", "bump.pad=0.02", "--set", "bump.after=0.15",
         "--set", "turn.ramp_time=0.5", "--set", "turn.speed=8", "--set", "turn.radius=15",
         "--set", "turn.angle=0.17", "--set", "turn.steer_time=0.3",
         "--set", "braking.speed=5", "--set", "braking.ramp_time=0.8",
         "--set", "braking.end_speed=3", "--set", "launch.ramp_time=0.6",
         "--set", "launch.launch_time=0.2", "--set", "skidpad.ramp_time=1.5",
         "--set", "skidpad.angle=0.35", "--set", "turn-braking.ramp_time=1.5",
         "--set", "turn-braking.corner_time=0.2", "--set", "turn-braking.brake_time=0.2"]


def _one_line(result, option=None):
    """The one line ``error: --option ...`` of a result (or of a text)."""
    text = getattr(result, "output", result).strip()
    assert len(text.splitlines()) == 1 and text.startswith("error:"), text
    assert "Traceback" not in text and "\u256d" not in text, text
    if option:
        assert f" {option}" in text, text
    return text


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


# --- options checked before anything starts ----------------------------------------------

BAD_LOADS = [
    (["--manoeuvres", "bump", "--sweep", "nosuchfield=1"], "--sweep nosuchfield"),
    (["--manoeuvres", "bump", "--set", "bump.height=abc"], "--set bump.height"),
    (["--manoeuvres", "bump", "--set", "nosuch.height=1"], "--set nosuch.height"),
    (["--manoeuvres", "bump", "--set", "bump.nosuch=1"], "--set bump.nosuch"),
    (["--manoeuvres", "bump", "--set", "bump.height=nan"], "--set bump.height"),
    (["--manoeuvres", "bump", "--set", "bump.height=-0.01"], "--set bump.height"),
    (["--manoeuvres", "bump", "--sweep", "speed=8,-1"], "--sweep speed"),
    (["--manoeuvres", "bump", "--set", "braking.decel=5"], "--set braking.decel"),
    (["--manoeuvres", "braking", "--set", "braking.bias=2"], "--set braking.bias"),
    (["--manoeuvres", "turn", "--set", "turn.direction=up"], "--set turn.direction"),
    # what resolve(vehicle) fills in is not the user's to set
    (["--manoeuvres", "skidpad", "--set", "skidpad.rack_travel=0.01"],
     "--set skidpad.rack_travel"),
    (["--manoeuvres", "bump", "--set", "bump.mesh=3"], "--set bump.mesh"),
    (["--manoeuvres", "bump,nosuch"], "--manoeuvres"),
    (["--sweep", "speed=8,11"], "--sweep"),
    (["--manoeuvres", "bump", "--workers", "0"], "--workers"),
    (["--manoeuvres", "bump", "--workers", "-1"], "--workers"),
    (["--manoeuvres", "bump", "--workers", "10000"], "--workers"),
    (["--manoeuvres", "bump", "--scheduler", "nonsense"], "--scheduler"),
    (["--manoeuvres", "bump", "--scheduler", "http://host:8786"], "--scheduler"),
    (["--manoeuvres", "bump", "--scheduler", "tcp://host:99999"], "--scheduler"),
    (["--state", "a:0,0,1", "--state", "a:1,0,1"], "--state"),
    (["--state", "a:nan,0,1"], "--state"),
    (["--manoeuvres", "bump", "--modes", "0"], "--modes"),
    (["--manoeuvres", "bump", "--mbd-elements", "0"], "--mbd-elements"),
]


@pytest.mark.parametrize("args,option", BAD_LOADS, ids=[" ".join(a) for a, _ in BAD_LOADS])
def test_bad_loads_option_is_one_line_and_nothing_starts(tmp_path, monkeypatch, args, option):
    def never(*a, **k):
        raise AssertionError("read or built before the options were checked")
    # the reader itself: the command imports it when it runs (tests/test_startup.py)
    monkeypatch.setattr("chassisfe.io.vehicle_folder.load_vehicle", never)
    out = tmp_path / "out"
    result = run_cli(["loads", str(EXAMPLE), "--out", str(out), *args], code=2)
    _one_line(result, option)
    assert not out.exists() and not list(tmp_path.iterdir())


def test_vehicle_dependent_option_is_refused_before_the_quasi_static_states(tmp_path,
                                                                          monkeypatch):
    """A radius the rack cannot steer, a corner the car does not have: after the vehicle is
    read, before anything is solved."""
    def never(*a, **k):
        raise AssertionError("solved before the tasks were checked")
    monkeypatch.setattr("chassisfe.analyses.loads.quasi_static.run", never)
    for args, what in ((["--manoeuvres", "skidpad", "--set", "skidpad.radius=1"], "rack"),
                       (["--manoeuvres", "bump", "--set", "bump.corners=XX"], "corners")):
        out = tmp_path / "out"
        result = run_cli(["loads", str(EXAMPLE), "--out", str(out), *args], code=2)
        lines = result.output.strip().splitlines()
        assert lines[0].strip().startswith("reading the vehicle"), result.output
        text = _one_line(lines[-1])
        assert len(lines) == 2 and what in text and args[1] in text, result.output
        assert not out.exists()


def test_a_dead_scheduler_is_one_line_within_10_s(tmp_path):
    port = _free_port()                       # nothing listens there
    t0 = time.perf_counter()
    result = run_cli(["loads", str(EXAMPLE), "--out", str(tmp_path / "o"), "--manoeuvres",
                      "bump", "--scheduler", f"tcp://127.0.0.1:{port}"], code=2)
    assert time.perf_counter() - t0 < 10.0
    assert f"127.0.0.1:{port}" in _one_line(result, "--scheduler")
    assert not (tmp_path / "o").exists()


def test_something_not_a_scheduler_is_one_line_within_10_s(tmp_path):
    """A port that accepts connections and answers nothing Dask understands."""
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen(4)
    port = server.getsockname()[1]
    stop = threading.Event()

    def serve():
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            conn.sendall(b"HTTP/1.0 200 OK\r\n\r\nhello\n" * 64)
    thread = threading.Thread(target=serve, daemon=True)
    thread.start()
    try:
        t0 = time.perf_counter()
        result = run_cli(["optimise", str(EXAMPLE), "--out", str(tmp_path / "o"),
                          "--scheduler", f"127.0.0.1:{port}"], code=2)
        assert time.perf_counter() - t0 < 10.0
        assert "not a Dask scheduler" in _one_line(result, "--scheduler")
    finally:
        stop.set()
        thread.join()
        server.close()
    assert not (tmp_path / "o").exists()


def test_optimise_checks_workers_and_its_manoeuvres(tmp_path):
    for args, option in ((["--workers", "0"], "--workers"),
                         (["--workers", str(max_workers() + 1)], "--workers"),
                         (["--refresh-loads", "--refresh-manoeuvres", "bump,nosuch"],
                          "--refresh-manoeuvres")):
        out = tmp_path / "o"
        _one_line(run_cli(["optimise", str(EXAMPLE), "--out", str(out), *args], code=2),
                  option)
        assert not out.exists()


def test_scheduler_addresses():
    assert parse_scheduler("tcp://10.0.0.5:8786") == ("tcp://10.0.0.5:8786", "10.0.0.5", 8786)
    assert parse_scheduler(" localhost:8786 ")[0] == "tcp://localhost:8786"
    assert parse_scheduler("tls://[::1]:8786")[0] == "tls://[::1]:8786"
    for bad in ("", "nonsense", "tcp://", "tcp://host", "tcp://host:0", "tcp://host:x",
                "udp://host:1", "tcp://host:1/path"):
        with pytest.raises(InputError) as exc:
            parse_scheduler(bad)
        assert exc.value.field == "--scheduler"


# --- the registry --------------------------------------------------------------------------

def test_every_manoeuvre_of_the_registry_by_name():
    assert tuple(registry.MANOEUVRES) == ALL
    assert loads.MANOEUVRES is registry.MANOEUVRES            # one registry
    for name in ALL:
        spec = registry.lookup(name)
        options = spec.make()
        assert isinstance(options, spec.options)
        assert registry.settable(spec.fields())
    assert registry.lookup("turn_braking").name == "turn-braking"
    # the loads' turn: connector tyres, a 2 s ramp, the rigid kinematics
    turn = registry.lookup("turn").make()
    assert (turn.tyre, turn.ramp_time, turn.kinematics) == ("connector", 2.0, "rigid")
    # angles in radians everywhere (the skidpad's 70 deg), a given speed is driven
    assert registry.lookup("skidpad").make().angle == pytest.approx(1.2217, abs=1e-4)
    assert not registry.lookup("skidpad").make(speed=8.0).auto_speed
    assert registry.lookup("bump").make(corners="LF+RF").corners == ("LF", "RF")


def test_tasks_of_several_manoeuvres():
    tasks = make_tasks(["bump", "skidpad"], {"speed": [8, 10]},
                       {"bump.height": 0.03, "angle": 0.5}, {"n_modes": 10})
    assert [t.label for t in tasks] == ["bump speed=8.0", "bump speed=10.0",
                                        "skidpad speed=8.0", "skidpad speed=10.0"]
    bump, skid = dict(tasks[0].overrides), dict(tasks[2].overrides)
    assert bump["height"] == 0.03 and "angle" not in bump           # the skidpad's field
    assert skid["angle"] == 0.5 and "height" not in skid and skid["n_modes"] == 10
    # a sweep over one manoeuvre's field multiplies its tasks only
    tasks = make_tasks(["bump", "turn"], {"bump.height": [0.02, 0.03]})
    assert [t.label for t in tasks] == ["bump height=0.02", "bump height=0.03", "turn"]
    # the combination of fields, checked per task (end speed above the speed)
    with pytest.raises(InputError, match="end_speed"):
        make_tasks(["braking"], {"speed": [10.0, 1.5]})


# --- exit codes ----------------------------------------------------------------------------

OPTIMISE_QUICK = ["--generations", "0", "--maxiter", "3", "--no-check",
                  "--discrete-seconds", "2"]


def test_a_failed_task_writes_the_rest_and_exits_3(tmp_path, monkeypatch):
    """One task fails in its worker (stood in for by the batch here; on Dask:
    tests/test_distill.py): the folder holds the quasi-static cases, summary.json marks the
    failed task, the console says so, exit code 3."""
    def batch(vehicle, tasks, n_workers=2, scheduler=None, progress=None, started=None):
        out = [TaskResult(t, None, "SolverError: the manoeuvre failed", restarts=1)
               for t in tasks]
        for k, r in enumerate(out):
            progress(r, k + 1, len(out))
        return out
    monkeypatch.setattr(loads, "run_batch", batch)
    monkeypatch.setattr(loads, "start_batch", lambda *a, **k: None)    # no cluster to warm
    out = tmp_path / "out"
    result = run_cli(["loads", str(EXAMPLE), "--out", str(out), *COARSE, "--manoeuvres",
                      "bump"], code=3)
    assert "FAILED" in result.output and "exit code 3" in result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["failed_tasks"] == ["bump"] and summary["worker_restarts"] == 1
    (task,) = summary["manoeuvres"]
    assert task["status"] == "failed" and "manoeuvre failed" in task["error"]
    assert (out / "loadcases.yaml").is_file() and summary["ranking"]
    assert not [p for p in tmp_path.iterdir() if p.name != "out"]   # no staging left


@pytest.mark.slow            # ~8 s: the quasi-static cases of the hand-made car first
def test_a_failed_task_stops_the_refresh_loop_with_exit_3(tmp_path, monkeypatch):
    def batch(vehicle, tasks, n_workers=2, scheduler=None, progress=None):
        return [TaskResult(t, None, "SolverError: the manoeuvre failed") for t in tasks]
    monkeypatch.setattr(loads_batch, "run_batch", batch)     # looked up there by design/esl.py
    out = tmp_path / "out"
    result = run_cli(["optimise", str(EXAMPLE), "--out", str(out), "--refresh-loads",
                      "--refresh-manoeuvres", "bump,skidpad", *OPTIMISE_QUICK], code=3)
    text = result.output.strip().splitlines()[-1]
    assert text.startswith("error: --refresh-manoeuvres: bump") and "failed" in text, text
    assert not out.exists() and not list(tmp_path.iterdir())


def _infeasible_design(tmp_path):
    text = (EXAMPLE / "design.yaml").read_text()
    design = tmp_path / "design.yaml"
    design.write_text(text.replace("twist_stiffness: {fraction_of_initial: 1.0}",
                                   "twist_stiffness: {fraction_of_initial: 10.0}"))
    return design


@pytest.mark.slow            # ~10 s: the quasi-static cases, a few SLSQP iterations
def test_an_infeasible_optimise_exits_4_without_the_variant(tmp_path):
    design = _infeasible_design(tmp_path)
    out = tmp_path / "out"
    result = run_cli(["optimise", str(EXAMPLE), "--design", str(design), "--out", str(out),
                      *OPTIMISE_QUICK], code=4)
    assert "infeasible" in result.output and "twist" in result.output
    summary = json.loads((out / "summary.json").read_text())
    assert summary["feasible"] is False and summary["optimised_variant"] is None
    assert "twist" in summary["violations"]
    assert not (out / "vehicle").exists()
    accepted = tmp_path / "accepted"
    result = run_cli(["optimise", str(EXAMPLE), "--design", str(design), "--out",
                      str(accepted), *OPTIMISE_QUICK, "--accept-infeasible"], code=0)
    assert "infeasible" in result.output
    assert (accepted / "vehicle" / "vehicle.yaml").is_file()


# --- on Dask (slow) ------------------------------------------------------------------------

@pytest.mark.slow
def test_every_manoeuvre_runs_through_loads_on_dask(tmp_path):
    """``chassisfe loads --manoeuvres bump,turn,braking,launch,skidpad,turn-braking``: each a
    short instance on two Dask workers, each completed and distilled into load cases that
    balance the chassis (the chassis's balance is the command's invariant), exit code 0."""
    pytest.importorskip("exudyn")
    out = tmp_path / "out"
    result = run_cli(["loads", str(EXAMPLE), "--out", str(out), *COARSE, "--workers", "2",
                      "--manoeuvres", ",".join(ALL), *SHORT], code=0)
    summary = json.loads((out / "summary.json").read_text())
    assert [t["manoeuvre"] for t in summary["manoeuvres"]] == list(ALL), result.output
    assert summary["failed_tasks"] == [] and summary["worker_restarts"] == 0
    for task in summary["manoeuvres"]:
        assert task["status"] == "ok" and task["completed"], task
        assert task["check"]["max_force_unbalance"] < 1e-4, task
    text = (out / "loadcases.yaml").read_text()
    for name in ALL:
        assert f"label: {name}" in text or f"name: {name} t=" in text, name


@pytest.mark.slow
def test_a_worker_killed_under_a_task_is_recorded(tmp_path):
    """A Dask worker killed while it runs a task: the scheduler runs the task again on the
    other worker (the vehicle is broadcast to both), and the result (and so summary.json)
    records the restart."""
    pytest.importorskip("exudyn")
    import os
    import signal

    from dask.distributed import Client, LocalCluster

    from chassisfe.io.vehicle_folder import load_vehicle

    vehicle = load_vehicle(EXAMPLE)
    (task,) = make_tasks(["bump"], None, {"ramp_time": 0.5, "hold_time": 0.1, "pad": 0.02,
                                          "after": 0.15},
                         loads.model_overrides(None, 10))
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                      dashboard_address=None) as cluster, Client(cluster) as watcher:
        killed = []

        def kill_once():
            t_end = time.time() + 120
            while time.time() < t_end and not killed:
                busy = [w for w, keys in watcher.processing().items()     # not a warm-up
                        if any(str(k).startswith("task-") for k in keys)]
                if busy:
                    time.sleep(2.0)                 # inside the run
                    pids = watcher.run(os.getpid)
                    os.kill(pids[busy[0]], signal.SIGKILL)
                    killed.append(busy[0])
                time.sleep(0.2)
        thread = threading.Thread(target=kill_once, daemon=True)
        thread.start()
        (result,) = loads.run_batch(vehicle, [task], scheduler=cluster.scheduler_address)
        thread.join()
    assert killed
    assert result.restarts == 1 and result.ok, (result.error, result.restarts)
