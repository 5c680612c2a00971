"""The bump's page in a real browser (tests/browser_pages.py): the history plots open on the
bump's strike with the whole run one click away, the time slider is linear in time and moves
the car and the plots' time line, one legend per subplot, the deformation factor changes the
car and scales the elastic field of the whole frame (100x -> 500x moves most of its drawn
points); a page of an older history."""

import time

import numpy as np
import pytest

from browser_pages import changed, click, errors, filled, keep, open_page, shot, view, wait_for

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")


def _hist(driver, expression: str):
    return driver.execute_script("const h = document.getElementById('play-hist');"
                                 f"return {expression};")


def test_bump_playback_window_slider_legends_and_factor(browser, report_folders):
    page = report_folders / "bump" / "report.html"
    assert page.stat().st_size < 15e6
    assert (report_folders / "bump" / "paraview" / "chassis.pvd").exists()
    open_page(browser, page)
    assert errors(browser) == []
    plot = browser.find_element("id", "play")
    first = shot(plot)
    assert first.std() > 0.05
    wide, tall = filled(first, "red")
    assert wide > 0.3 and tall > 0.15, (wide, tall)     # the car fills its plot
    data = browser.execute_script("return JSON.parse(document.getElementById('play-data')"
                                  ".textContent)")
    event, whole = data["views"]
    assert event["name"] == "event" and whole["name"] == "whole"
    # the plots open on the bump's strike: a small part of the run, the whole a click away
    shown = _hist(browser, "h._fullLayout.xaxis.range")
    assert np.allclose(shown, [event["t0"], event["t1"]], atol=1e-6)
    assert event["t1"] - event["t0"] < 0.5 * (whole["t1"] - whole["t0"])
    # the slider is linear in time: a range over the window's times, its ticks placed by time
    values = np.array(browser.execute_script("return arguments[0]._cfControls.state.values",
                                             plot))
    assert values[0] <= event["t0"] + 0.05 and values[-1] >= event["t1"] - 0.05
    rail = browser.find_element("css selector", "#play-player input[type=range]")
    assert np.isclose(float(rail.get_attribute("min")), values[0])
    assert np.isclose(float(rail.get_attribute("max")), values[-1])
    ticks = browser.execute_script(
        "return Array.from(document.querySelectorAll('#play-player .ticks span'))"
        ".map(e => [Number(e.textContent), parseFloat(e.style.left)])")
    assert len(ticks) >= 3
    for value, left in ticks:
        assert abs(left - 100 * (value - values[0]) / (values[-1] - values[0])) < 0.01
    # one legend per subplot: the traces of each row in that row's legend, none overlapping
    rows = _hist(browser, "h._fullData.map(t => [t.xaxis, t.yaxis, t.legend || 'legend'])")
    legend_of = {}
    for _, y, legend in rows:
        legend_of.setdefault(y, set()).add(legend)
    assert all(len(v) == 1 for v in legend_of.values()), legend_of
    assert len({next(iter(v)) for v in legend_of.values()}) == len(legend_of)
    line0 = _hist(browser, "h.layout.shapes[0].x0")
    view(browser, plot)
    click(browser, rail, 0.75)
    time.sleep(1.5)
    later = shot(plot)
    assert changed(first, later) > 0.002, "the time slider did not move the car"
    line1 = _hist(browser, "h.layout.shapes[0].x0")
    assert line1 > line0, "the history plots' time line did not follow the slider"
    t = browser.execute_script("return arguments[0]._cfTime", plot)
    wanted = values[0] + 0.75 * (values[-1] - values[0])        # the time under the click
    assert abs(t - wanted) <= np.abs(values - wanted).min() + 0.03 * (values[-1] - values[0])
    buttons = {b.get_attribute("data-scale"): b
               for b in browser.find_elements("css selector", "#play-scales button")}
    buttons["500" if data["scale"] != 500 else "1"].click()   # another factor
    time.sleep(2.0)
    scaled = shot(plot)
    assert changed(later, scaled) > 0.0005, "the deformation factor changed nothing"
    view(browser, plot)
    keep(browser, "report-bump.png")
    browser.find_element("css selector", "#play-views button[data-view=whole]").click()
    time.sleep(1.5)
    shown = _hist(browser, "h._fullLayout.xaxis.range")
    assert np.allclose(shown, [whole["t0"], whole["t1"]], atol=1e-6)
    values = browser.execute_script("return arguments[0]._cfControls.state.values", plot)
    assert values[-1] - values[0] > 0.9 * (whole["t1"] - whole["t0"])
    assert errors(browser) == []


FRAME_POINTS = """const d = arguments[0], tr = d.data[0], s = d._fullLayout.scene;
const span = Math.max(...['xaxis', 'yaxis', 'zaxis'].map(k => s[k].range[1] - s[k].range[0]));
return [tr.name, tr.x, tr.y, tr.z, span / d.getBoundingClientRect().width];"""


def _frame_at(driver, plot, scale: int):
    """The drawn frame's points (n, 3; NaN at the gaps between members) at factor ``scale``,
    and a pixel's length (m): the scene's largest extent over the plot's width."""
    driver.find_element("css selector", f"#play-scales button[data-scale='{scale}']").click()
    wait_for(driver, f"return document.getElementById('play-scale-now').textContent"
                  f".includes('{scale}x')", plot)
    time.sleep(0.3)
    name, *xyz, pixel = driver.execute_script(FRAME_POINTS, plot)
    assert name.startswith("frame")
    return np.array([[np.nan if v is None else v for v in c] for c in xyz], float).T, pixel


def test_bump_deformation_factor_scales_the_whole_frame(browser, report_folders):
    """The factor scales the elastic field of the whole frame (issue 30, item 3), not only
    at the recorded bulkheads and pickups: from 100x to 500x most of the drawn frame's points
    (every member's ends and middle) move by more than a pixel, and the displacement from
    1x grows with the factor (499/99 times as far at 500x as at 100x)."""
    import json

    open_page(browser, report_folders / "bump" / "report.html")
    plot = browser.find_element("id", "play")
    view(browser, plot)
    n = browser.execute_script("return arguments[0]._cfControls.state.values.length", plot)
    browser.execute_script(f"arguments[0]._cfControls.show({n // 2})", plot)  # mid-strike
    one, _ = _frame_at(browser, plot, 1)
    hundred, pixel = _frame_at(browser, plot, 100)
    five, _ = _frame_at(browser, plot, 500)
    drawn = ~np.isnan(one[:, 0])
    members = len(json.loads((report_folders / "bump" / "geometry.json").read_text())["frame"]
                  ["members"])
    assert drawn.sum() >= 2 * members                 # every member drawn
    moved = np.linalg.norm(five[drawn] - hundred[drawn], axis=1)
    share = float(np.mean(moved > pixel))
    print(f"\n100x -> 500x: {100 * share:.1f} % of the frame's {drawn.sum()} drawn points "
          f"move more than a pixel ({1e3 * pixel:.2f} mm); largest {1e3 * moved.max():.1f} mm")
    assert share > 0.5, share
    grow = (five - one)[drawn], (hundred - one)[drawn]      # (500 - 1) e and (100 - 1) e
    assert np.allclose(grow[0], 499 / 99 * grow[1], atol=1e-3 * np.abs(grow[0]).max())
    assert errors(browser) == []


def test_bump_page_of_an_older_history(browser, report_folders, tmp_path):
    """A history.nc written before frame_mode_shape existed still makes a page: the frame
    carried rigidly, said so, the recorded nodes deformed."""
    import shutil

    import xarray as xr

    from chassisfe.report.interactive import build_report

    old = tmp_path / "old-bump"
    shutil.copytree(report_folders / "bump", old)
    ds = xr.load_dataset(old / "history.nc").drop_vars(["frame_mode_shape", "frame_node_xyz",
                                                        "frame_node"])
    ds.to_netcdf(old / "history.nc")
    page = build_report(old)
    assert "has no frame_mode_shape" in page.read_text()
    open_page(browser, page)
    assert errors(browser) == []
    plot = browser.find_element("id", "play")
    view(browser, plot)
    hundred, _ = _frame_at(browser, plot, 100)
    five, _ = _frame_at(browser, plot, 500)
    drawn = ~np.isnan(hundred[:, 0])
    assert np.array_equal(hundred[drawn], five[drawn])     # rigid: the factor moves it not
