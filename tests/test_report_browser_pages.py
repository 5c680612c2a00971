"""The study, loads and strength pages in a real browser (tests/browser_pages.py): no
JavaScript error, their plots draw, the study compares like for like. The first paint, the
time to interactive and to every plot drawn of every page are printed and written to
open-times.json (not asserted: a shared machine's timings say little)."""

import os

import pytest

from browser_pages import PAGES, errors, keep, open_page, shot, view

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")


def test_study_page_compares_like_for_like(browser, report_folders):
    page = report_folders / "study" / "report.html"
    open_page(browser, page)
    assert errors(browser) == []
    text = browser.find_element("tag name", "body").text
    assert "Tables 5.2, 5.6" in text and "ours vs thesis" in text and "Like for like" in text
    assert "through the suspension" in text and "on rigid spiders" in text
    assert "plots only" in text                        # the thesis's twist figures
    plots = browser.execute_script("return Array.from(document.querySelectorAll("
                                   "'.js-plotly-plot')).map(e => e.id)")
    assert "modes" in plots and any(p.startswith("twist") for p in plots)
    options = browser.execute_script("return document.getElementById('modes-select')"
                                     ".options.length")
    assert options == 4 * 8                 # 2 variants, free-free and on the suspension
    twist = browser.find_element("css selector", "[id^=twist]")
    view(browser, twist)
    keep(browser, "report-study.png")


def test_loads_and_strength_pages_draw(browser, report_folders):
    for name, plot in (("loads", "loads-map"), ("strength", "strength-map")):
        open_page(browser, report_folders / name / "report.html")
        assert errors(browser) == []
        element = browser.find_element("id", plot)
        assert shot(element).std() > 0.05
        view(browser, element)
        keep(browser, f"report-{name}.png")




def test_open_times(browser, report_folders):
    """First paint, the time to interactive (the plots within a screen of the view drawn and
    painted: the player draws the others as the reader scrolls to them) and to every plot
    drawn (the others asked for at interactive) of every page, printed (-s shows them) and
    written to open-times.json in the test's folder, not asserted: a fresh navigation each
    (the browser's cache warm after the other tests)."""
    import json

    results = {"load average": os.getloadavg()[0]}
    for name in PAGES:
        page = report_folders / name / "report.html"
        times = open_page(browser, page)
        shown = ", ".join(f"{k} {v:.2f} s" if v is not None else f"{k} -"
                          for k, v in times.items())
        print(f"\n{name} ({page.stat().st_size / 1e6:.2f} MB): {shown}")
        assert all(v is not None for v in times.values())
        results[name] = {"size_mb": round(page.stat().st_size / 1e6, 3), **times}
    (report_folders / "open-times.json").write_text(json.dumps(results, indent=1))
    print(f"\n{report_folders / 'open-times.json'} (load average {results['load average']:.2f})")
