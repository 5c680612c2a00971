"""The mode viewer in a real browser (tests/browser_pages.py): the modal folder's page loads with
no JavaScript error and draws; Play animates the shape, the phase slider runs in degrees, the
chassis fills its plot."""

import time

import pytest

from browser_pages import (changed, click, errors, filled, keep, open_page, shot, view,
                           wait_for)

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")


def test_mode_page_draws_and_animates(browser, report_folders):
    page = report_folders / "modes" / "report.html"
    assert page.stat().st_size < 15e6
    open_page(browser, page)
    assert errors(browser) == []
    plot = browser.find_element("id", "modes")
    still = shot(plot)
    assert still.std() > 0.05                      # something drawn, not a blank canvas
    wide, tall = filled(still, "blue")
    assert wide > 0.35 and tall > 0.35, (wide, tall)   # the chassis fills its plot
    controls = browser.find_element("id", "modes-player")
    phase = controls.find_element("css selector", "input[type=range]")
    assert (phase.get_attribute("min"), phase.get_attribute("max")) == ("0", "360")
    assert "\u00b0" in controls.find_element("css selector", ".now").text
    ticks = [t.text for t in controls.find_elements("css selector", ".ticks span")]
    assert ticks == ["0\u00b0", "90\u00b0", "180\u00b0", "270\u00b0", "360\u00b0"]
    view(browser, plot)
    keep(browser, "report-modes.png")
    controls.find_element("css selector", "button.play").click()
    wait_for(browser, "return 60 <= arguments[0]._cfPhase && arguments[0]._cfPhase <= 300", plot)
    controls.find_element("css selector", "button.pause").click()
    time.sleep(0.5)
    moved = shot(plot)
    assert changed(still, moved) > 0.002, "the mode animation did not change the picture"
    click(browser, phase, 0.25)                   # a quarter of the way: 90 degrees
    wait_for(browser, "return Math.abs(arguments[0]._cfPhase - 90) < 10", plot)
    assert errors(browser) == []
