"""Headless Chromium for the browser tests (Debian's ``chromium`` and ``chromium-driver``,
installed by .ci/run): one launcher, so every page test runs the same browser."""

from __future__ import annotations

import contextlib
import shutil
import tempfile

import pytest

CHROMIUM = shutil.which("chromium")
DRIVER = shutil.which("chromedriver")
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--no-first-run")


@contextlib.contextmanager
def chromium(*extra: str, window: tuple[int, int] | None = None):
    """A selenium driver on headless Chromium (FLAGS plus ``extra``) with its browser log
    kept, in a profile of its own that is removed afterwards; the test skips when the
    browser is not installed."""
    webdriver = pytest.importorskip("selenium.webdriver")
    if not (CHROMIUM and DRIVER):
        pytest.skip("chromium and chromium-driver not installed (apt-get install -y chromium "
                    "chromium-driver)")
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    options = Options()
    for flag in FLAGS + extra:
        options.add_argument(flag)
    profile = tempfile.mkdtemp(prefix="chassisfe-chromium-")
    options.add_argument(f"--user-data-dir={profile}")
    options.binary_location = CHROMIUM
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    driver = webdriver.Chrome(service=Service(DRIVER), options=options)
    try:
        if window is not None:
            driver.set_window_size(*window)
        yield driver
    finally:
        driver.quit()
        shutil.rmtree(profile, ignore_errors=True)
