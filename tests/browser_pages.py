"""What the browser tests of the report share (headless Chromium driven by selenium, Debian's
``chromium`` and ``chromium-driver``, installed by .ci/run): the report folders they open, built
once a session (tests/conftest.py, ``report_folders``), and how a page is opened, waited for,
looked at and clicked. With CHASSISFE_SCREENSHOTS=1 :func:`keep` writes the screenshots
docs/report-*.png (a test run does not change the repository)."""

import io
import os
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.cli import app
from paths import EXAMPLE, ROOT

# on top of headless.FLAGS: WebGL on the CPU (SwiftShader) without a GPU, which Chromium asks
# for by name
FLAGS = ("--hide-scrollbars", "--enable-unsafe-swiftshader", "--window-size=1400,1000")
SIZES = ((1400, 1000), (1000, 800))
runner = CliRunner()
SCREENSHOTS = os.environ.get("CHASSISFE_SCREENSHOTS") == "1"
PAGES = ("modes", "study", "bump", "loads", "strength")


def keep(driver, name: str) -> None:
    """The window's screenshot for the docs, only when asked for (CHASSISFE_SCREENSHOTS=1)."""
    if SCREENSHOTS:
        (ROOT / "docs" / name).write_bytes(driver.get_screenshot_as_png())


def ok(args):
    result = runner.invoke(app, [str(a) for a in args])
    assert result.exit_code == 0, result.output
    return result


def build_folders(out: Path) -> Path:
    """The report folders the browser tests open: a modal folder (panels and suspension
    parts), a study, a short bump, a loads and a strength folder."""
    ok(["modal", EXAMPLE, "--variant", "semimonocoque", "--with-suspension",
        "--no-occupants", "--modes", "8", "--out", out / "modes"])
    ok(["study", EXAMPLE, "--variants", "base,semimonocoque", "--modes", "8", "--out",
        out / "study"])
    ok(["bump", EXAMPLE, "--ramp", "0.5", "--hold", "0.3", "--after", "0.15", "--order", "1",
        "--elements", "2", "--modes", "8", "--out", out / "bump"])
    ok(["loads", EXAMPLE, "--out", out / "loads"])
    ok(["strength", EXAMPLE, "--loads", out / "loads" / "loadcases.yaml", "--out",
        out / "strength"])
    return out


def open_page(driver, page: Path) -> dict:
    """Open ``page``, wait until the plots near the view are drawn, then have the player draw
    the others (it draws them as the reader scrolls to them) and wait for them; the page's
    timings (s)."""
    driver.get_log("browser")                      # drop what came before
    driver.get(page.as_uri())
    marks = "return performance.getEntriesByName('chassisfe-interactive').length > 0"
    deadline = time.time() + 90
    while not driver.execute_script(marks):
        if time.time() > deadline:
            pytest.fail(f"{page}: the plots near the view did not draw")
        time.sleep(0.05)
    paint, ready = driver.execute_script(
        "const get = n => { const e = performance.getEntriesByName(n)[0];"
        "  return e ? e.startTime / 1e3 : null; };"
        "return [get('first-contentful-paint'), get('chassisfe-interactive')];")
    driver.execute_script("window.chassisfe.drawAll()")
    while not driver.execute_script("return !!window.chassisfe.ready"):
        if time.time() > deadline:
            pytest.fail(f"{page}: the plots did not draw")
        time.sleep(0.1)
    every = driver.execute_script(
        "const e = performance.getEntriesByName('chassisfe-all-drawn')[0];"
        "return e ? e.startTime / 1e3 : null;")
    time.sleep(0.5)
    return {"first paint": paint, "interactive (the plots near the view drawn)": ready,
            "all drawn (the rest asked for then)": every}


def errors(driver) -> list:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def view(driver, element) -> None:
    driver.execute_script("arguments[0].scrollIntoView({block: 'start'})", element)
    time.sleep(0.4)


def shot(element) -> np.ndarray:
    from matplotlib.image import imread

    view(element.parent, element)
    return imread(io.BytesIO(element.screenshot_as_png), format="png")[..., :3]


def changed(a: np.ndarray, b: np.ndarray) -> float:
    """Share of pixels that differ between two screenshots."""
    h, w = min(a.shape[0], b.shape[0]), min(a.shape[1], b.shape[1])
    return float(np.mean(np.abs(a[:h, :w] - b[:h, :w]).max(axis=2) > 0.02))


def filled(picture: np.ndarray, colour: str) -> tuple[float, float]:
    """The width and height shares of the plot the model's coloured lines span (``colour``:
    the chassis's blue or the recorded nodes' red)."""
    r, g, b = picture[..., 0], picture[..., 1], picture[..., 2]
    mask = (b > r + 0.2) & (b > 0.4) if colour == "blue" else (r > 0.5) & (g < 0.35) & (
        b < 0.35)
    ys, xs = np.nonzero(mask)
    h, w = mask.shape
    return (xs.max() - xs.min()) / w, (ys.max() - ys.min()) / h


def click(driver, element, share: float = 0.5) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    width = element.size["width"]
    ActionChains(driver).move_to_element_with_offset(
        element, int((share - 0.5) * width), 0).click().perform()


def wait_for(driver, script: str, element, seconds: float = 20) -> None:
    deadline = time.time() + seconds               # software WebGL: frames can be slow
    while time.time() < deadline:
        if driver.execute_script(script, element):
            return
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {script}")
