"""The report page of a correlate folder in a real browser (headless Chromium driven by selenium,
as tests/test_report_browser_*.py): the bundled synthetic twist-rig log correlated with a
calibration; the page loads with no JavaScript error and draws one overlay plot per channel,
each with the measured curve and the simulations before and after the fit; `chassisfe report`
rebuilds the same page from the folder."""

import time

import pytest
from typer.testing import CliRunner

from chassisfe.cli import app
from headless import chromium
from paths import EXAMPLE

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")

LOGS = EXAMPLE / "logs"
CHANNELS = ("Load Cell", "SG Floor Top", "SG Floor 90", "SG Rear Top", "SG Rear 45")


@pytest.fixture(scope="module")
def browser():
    with chromium("--window-size=1280,1200") as driver:
        yield driver


def test_correlation_page_draws_the_overlays(browser, tmp_path):
    out = tmp_path / "corr"
    res = CliRunner().invoke(app, [
        "correlate", str(EXAMPLE), "--log", str(LOGS / "twist_rig_synthetic.csv"),
        "--map", str(LOGS / "twist_rig_channels.yaml"), "--fit", "tube_stiffness:FRONT_FLOOR",
        "--out", str(out)])
    assert res.exit_code == 0, res.output
    page = out / "report.html"
    first = page.read_text()
    page.unlink()
    res = CliRunner().invoke(app, ["report", str(out)])
    assert res.exit_code == 0, res.output
    assert page.read_text() == first                   # rebuilt from the folder's files
    browser.get_log("browser")
    browser.get(page.as_uri())
    deadline, drawn = time.time() + 60, []
    while time.time() < deadline:
        drawn = browser.execute_script(
            "return Array.from(document.querySelectorAll('.js-plotly-plot'))"
            ".filter(e => e._fullLayout && e.querySelector('.main-svg'))"
            ".map(e => [e.layout.yaxis.title.text, e.data.map(d => d.name),"
            " e.querySelectorAll('.scatterlayer .trace').length]);")
        if len(drawn) == len(CHANNELS):
            break
        time.sleep(0.5)
    assert len(drawn) == len(CHANNELS), drawn
    for (ytitle, names, traces), channel in zip(drawn, CHANNELS):
        assert ytitle.startswith(channel)
        assert names[0] == "measured" and names[1].startswith("simulated, before")
        assert names[2].startswith("simulated, after") and traces == 3
    assert "SG Floor Top (µε)" in [d[0] for d in drawn]
    errors = [e for e in browser.get_log("browser") if e["level"] == "SEVERE"]
    assert not errors, errors
    text = browser.find_element("tag name", "body").text
    assert "95 % interval" in text and "tube_stiffness:FRONT_FLOOR" in text
