import os
import shutil

import pytest


@pytest.fixture(autouse=True, scope="session")
def _own_reduction_cache(tmp_path_factory):
    """The multibody builds of the tests cache their reduced chassis in a folder of this
    session (mbd/cache.py), never in the user's cache; tests of the cache set their own."""
    old = os.environ.get("CHASSISFE_CACHE_DIR")
    os.environ["CHASSISFE_CACHE_DIR"] = str(tmp_path_factory.mktemp("reduction-cache"))
    yield
    if old is None:
        os.environ.pop("CHASSISFE_CACHE_DIR", None)
    else:
        os.environ["CHASSISFE_CACHE_DIR"] = old


@pytest.fixture(scope="session")
def browser():
    """One headless Chromium for the report's browser tests (tests/browser_pages.py)."""
    from browser_pages import FLAGS, SIZES
    from headless import chromium

    with chromium(*FLAGS, window=SIZES[0]) as driver:
        yield driver


@pytest.fixture(scope="session")
def report_folders(tmp_path_factory):
    """The report folders the browser tests open, built once a session
    (``browser_pages.build_folders``)."""
    from browser_pages import build_folders

    return build_folders(tmp_path_factory.mktemp("report"))


def pytest_collection_modifyitems(config, items):
    # the fast lane (-m "not slow") must not need ccx: every ccx test is also slow
    unmarked = [item.nodeid for item in items
                if "ccx" in item.keywords and "slow" not in item.keywords]
    if unmarked:
        raise pytest.UsageError("ccx tests without the slow marker: " + ", ".join(unmarked))
    if shutil.which("ccx"):
        return
    skip = pytest.mark.skip(reason="CalculiX ccx not installed (apt-get install -y calculix-ccx)")
    for item in items:
        if "ccx" in item.keywords:
            item.add_marker(skip)
