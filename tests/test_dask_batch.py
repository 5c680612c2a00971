"""The loads batch on Dask (issue 28 item 5, analyses/loads/batch.py): the workers warmed while
the command works (a task finds exudyn, the manoeuvres and xarray's lazy modules imported), a
reduced chassis that several tasks share built once per batch (one warm-up build, every task
a cache hit; without the warm-up the first tasks of both workers build it), and the same
results on 1 and 2 workers."""

import logging

import numpy as np
import pytest

from chassisfe.analyses.cluster import StartingClient
from chassisfe.analyses.loads import study
from chassisfe.analyses.loads.batch import CACHE_HIT, CACHE_LOGGER, _CacheHits, _model_key
from chassisfe.analyses.loads.study import make_tasks, run_batch, start_batch
from chassisfe.errors import InputError
from chassisfe.fe.mesh import MeshOptions
from chassisfe.io.vehicle_folder import load_vehicle

from paths import EXAMPLE

TINY = dict(ramp_time=0.2, hold_time=0.1, pad=0.02, after=0.05)
MODEL = study.model_overrides(MeshOptions(order=1, elements_per_member=2), 6)


@pytest.fixture(scope="module")
def vehicle():
    return load_vehicle(EXAMPLE)


@pytest.fixture(scope="module")
def tasks():
    """Three bumps of three heights: one reduced chassis for the three."""
    return make_tasks(["bump"], {"height": [0.02, 0.022, 0.024]}, TINY, MODEL)


# --- fast ------------------------------------------------------------------------------------

def test_the_cache_hit_counter_counts_hits_and_passes_the_rest_on(caplog):
    log = logging.getLogger(CACHE_LOGGER)
    with caplog.at_level(logging.WARNING), _CacheHits() as hits:
        log.info("%s %s", CACHE_HIT, "/x.npz")
        log.info("something else")
        log.warning("chassis reduction cache unreadable: rebuilding")
    assert hits.hits == 1
    assert [r.getMessage() for r in caplog.records] == [
        "chassis reduction cache unreadable: rebuilding"]       # not the INFO lines
    assert log.propagate and log.level == logging.NOTSET        # restored


def test_tasks_of_one_reduced_chassis_share_a_model_key_and_others_do_not(vehicle, tasks):
    keys = {_model_key(vehicle, t) for t in tasks}
    assert len(keys) == 1 and None not in keys
    other = make_tasks(["bump"], {"height": [0.02]}, TINY,
                       study.model_overrides(MeshOptions(order=1, elements_per_member=2), 7))
    assert _model_key(vehicle, other[0]) not in keys


def test_a_start_that_fails_raises_in_join_not_in_its_thread(capsys):
    import socket

    with socket.socket() as s:                 # a port where nothing listens
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    starting = StartingClient(scheduler=f"tcp://127.0.0.1:{port}")
    with pytest.raises(InputError, match="no Dask scheduler answers"):
        starting.join()
    starting.close()
    assert "Traceback" not in capsys.readouterr().err


# --- slow: real clusters ---------------------------------------------------------------------

@pytest.fixture(scope="module")
def fresh_cache(tmp_path_factory):
    """An empty reduction cache folder for each batch (the workers inherit it)."""
    import os

    def make(name):
        os.environ["CHASSISFE_CACHE_DIR"] = str(tmp_path_factory.mktemp(name))
    old = os.environ.get("CHASSISFE_CACHE_DIR")
    yield make
    os.environ["CHASSISFE_CACHE_DIR"] = old or ""


@pytest.fixture(scope="module")
def warm_two(vehicle, tasks, fresh_cache):
    fresh_cache("cache-warm")
    batch = start_batch(vehicle, tasks, n_workers=2)
    return run_batch(vehicle, tasks, 2, started=batch), batch.timings()


@pytest.mark.slow            # ~30 s: a 2-worker cluster, three short bumps
def test_workers_are_warm_and_the_shared_reduction_is_built_once(warm_two):
    results, timings = warm_two
    assert all(r.ok for r in results), [r.error for r in results]
    assert len(timings["warm_workers"]) == 2
    assert [r.cold_imports for r in results] == [()] * 3        # every heavy module loaded
    (warm,) = timings["warm_reductions"]
    assert warm["built"] and not warm["error"]                  # the one build, empty cache
    assert [r.cache_hits for r in results] == [1, 1, 1]         # every task loaded it


@pytest.mark.slow            # ~30 s
def test_without_the_warm_up_the_first_tasks_are_cold_and_build(vehicle, tasks, fresh_cache):
    """The control of the test above: its counters do see a cold worker and a build."""
    fresh_cache("cache-cold")
    batch = start_batch(vehicle, tasks, n_workers=2, warm=False)
    results = run_batch(vehicle, tasks, 2, started=batch)
    assert all(r.ok for r in results), [r.error for r in results]
    assert sum(1 for r in results if r.cold_imports) >= 1
    assert sum(1 for r in results if r.cache_hits == 0) >= 1     # at least one task built
    assert batch.timings()["warm_reductions"] == []


@pytest.mark.slow            # ~25 s: a 1-worker cluster
def test_one_and_two_workers_give_the_same_cases(vehicle, tasks, warm_two):
    two, _ = warm_two
    one = run_batch(vehicle, tasks, 1)
    assert len({r.worker for r in one}) == 1 and len({r.worker for r in two}) == 2
    for a, b in zip(one, two):
        assert a.task == b.task and len(a.distilled.cases) == len(b.distilled.cases)
        for ca, cb in zip(a.distilled.cases, b.distilled.cases):
            assert ca.case.name == cb.case.name and ca.time_s == cb.time_s
            assert ca.case.loads.keys() == cb.case.loads.keys()
            for node in ca.case.loads:
                np.testing.assert_array_equal(ca.case.loads[node], cb.case.loads[node])
