"""The interactive report in a real browser (headless Chromium driven by selenium, Debian's
``chromium`` and ``chromium-driver``, installed by .ci/run).

The pages of a modal folder (panels and suspension parts), a study, a bump, a loads and a
strength folder load with no JavaScript error and their 3D plots draw (a screenshot's pixel
variance). The mode viewer: Play animates the shape, the phase slider runs in degrees, the
chassis fills its plot. The bump: the history plots open on the bump's strike with the whole
run one click away, the time slider is linear in time and moves the car and the plots' time
line, one legend per subplot, the deformation factor changes the car and scales the elastic
field of the whole frame (100x -> 500x moves most of its drawn points). Layout, at 1400x1000
and 1000x800, from the bounding boxes of the plots' elements: no control over a label, no
tick label or legend cut by its plot, no legend on a colour bar. The first paint, the time
to interactive and to every plot drawn of every page are printed and written to
open-times.json (not asserted: a shared machine's timings say little). With
CHASSISFE_SCREENSHOTS=1 it writes the screenshots docs/report-*.png (a test run does not
change the repository)."""

import io
import itertools
import os
import time
from pathlib import Path

import numpy as np
import pytest
from typer.testing import CliRunner

from chassisfe.cli import app
from headless import chromium
from paths import EXAMPLE, ROOT

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")

# on top of headless.FLAGS: WebGL on the CPU (SwiftShader) without a GPU, which Chromium asks
# for by name
FLAGS = ("--hide-scrollbars", "--enable-unsafe-swiftshader", "--window-size=1400,1000")
SIZES = ((1400, 1000), (1000, 800))
runner = CliRunner()
SCREENSHOTS = os.environ.get("CHASSISFE_SCREENSHOTS") == "1"


def _keep(driver, name: str) -> None:
    """The window's screenshot for the docs, only when asked for (CHASSISFE_SCREENSHOTS=1)."""
    if SCREENSHOTS:
        (ROOT / "docs" / name).write_bytes(driver.get_screenshot_as_png())


def _ok(args):
    result = runner.invoke(app, [str(a) for a in args])
    assert result.exit_code == 0, result.output
    return result


@pytest.fixture(scope="module")
def browser():
    with chromium(*FLAGS, window=SIZES[0]) as driver:
        yield driver


@pytest.fixture(scope="module")
def folders(tmp_path_factory):
    out = tmp_path_factory.mktemp("report")
    _ok(["modal", EXAMPLE, "--variant", "semimonocoque", "--with-suspension",
         "--no-occupants", "--modes", "8", "--out", out / "modes"])
    _ok(["study", EXAMPLE, "--variants", "base,semimonocoque", "--modes", "8", "--out",
         out / "study"])
    _ok(["bump", EXAMPLE, "--ramp", "0.5", "--hold", "0.3", "--after", "0.15", "--order", "1",
         "--elements", "2", "--modes", "8", "--out", out / "bump"])
    _ok(["loads", EXAMPLE, "--out", out / "loads"])
    _ok(["strength", EXAMPLE, "--loads", out / "loads" / "loadcases.yaml", "--out",
         out / "strength"])
    return out


PAGES = ("modes", "study", "bump", "loads", "strength")


def _open(driver, page: Path) -> dict:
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


def _errors(driver) -> list:
    return [e for e in driver.get_log("browser") if e["level"] == "SEVERE"]


def _view(driver, element) -> None:
    driver.execute_script("arguments[0].scrollIntoView({block: 'start'})", element)
    time.sleep(0.4)


def _shot(element) -> np.ndarray:
    from matplotlib.image import imread

    _view(element.parent, element)
    return imread(io.BytesIO(element.screenshot_as_png), format="png")[..., :3]


def _changed(a: np.ndarray, b: np.ndarray) -> float:
    """Share of pixels that differ between two screenshots."""
    h, w = min(a.shape[0], b.shape[0]), min(a.shape[1], b.shape[1])
    return float(np.mean(np.abs(a[:h, :w] - b[:h, :w]).max(axis=2) > 0.02))


def _filled(picture: np.ndarray, colour: str) -> tuple[float, float]:
    """The width and height shares of the plot the model's coloured lines span (``colour``:
    the chassis's blue or the recorded nodes' red)."""
    r, g, b = picture[..., 0], picture[..., 1], picture[..., 2]
    mask = (b > r + 0.2) & (b > 0.4) if colour == "blue" else (r > 0.5) & (g < 0.35) & (
        b < 0.35)
    ys, xs = np.nonzero(mask)
    h, w = mask.shape
    return (xs.max() - xs.min()) / w, (ys.max() - ys.min()) / h


def _click(driver, element, share: float = 0.5) -> None:
    from selenium.webdriver.common.action_chains import ActionChains

    width = element.size["width"]
    ActionChains(driver).move_to_element_with_offset(
        element, int((share - 0.5) * width), 0).click().perform()


def _wait(driver, script: str, element, seconds: float = 20) -> None:
    deadline = time.time() + seconds               # software WebGL: frames can be slow
    while time.time() < deadline:
        if driver.execute_script(script, element):
            return
        time.sleep(0.05)
    pytest.fail(f"timed out waiting for {script}")


def test_mode_page_draws_and_animates(browser, folders):
    page = folders / "modes" / "report.html"
    assert page.stat().st_size < 15e6
    _open(browser, page)
    assert _errors(browser) == []
    plot = browser.find_element("id", "modes")
    still = _shot(plot)
    assert still.std() > 0.05                      # something drawn, not a blank canvas
    wide, tall = _filled(still, "blue")
    assert wide > 0.35 and tall > 0.35, (wide, tall)   # the chassis fills its plot
    controls = browser.find_element("id", "modes-player")
    phase = controls.find_element("css selector", "input[type=range]")
    assert (phase.get_attribute("min"), phase.get_attribute("max")) == ("0", "360")
    assert "\u00b0" in controls.find_element("css selector", ".now").text
    ticks = [t.text for t in controls.find_elements("css selector", ".ticks span")]
    assert ticks == ["0\u00b0", "90\u00b0", "180\u00b0", "270\u00b0", "360\u00b0"]
    _view(browser, plot)
    _keep(browser, "report-modes.png")
    controls.find_element("css selector", "button.play").click()
    _wait(browser, "return 60 <= arguments[0]._cfPhase && arguments[0]._cfPhase <= 300", plot)
    controls.find_element("css selector", "button.pause").click()
    time.sleep(0.5)
    moved = _shot(plot)
    assert _changed(still, moved) > 0.002, "the mode animation did not change the picture"
    _click(browser, phase, 0.25)                   # a quarter of the way: 90 degrees
    _wait(browser, "return Math.abs(arguments[0]._cfPhase - 90) < 10", plot)
    assert _errors(browser) == []


def _hist(driver, expression: str):
    return driver.execute_script("const h = document.getElementById('play-hist');"
                                 f"return {expression};")


def test_bump_playback_window_slider_legends_and_factor(browser, folders):
    page = folders / "bump" / "report.html"
    assert page.stat().st_size < 15e6
    assert (folders / "bump" / "paraview" / "chassis.pvd").exists()
    _open(browser, page)
    assert _errors(browser) == []
    plot = browser.find_element("id", "play")
    first = _shot(plot)
    assert first.std() > 0.05
    wide, tall = _filled(first, "red")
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
    _view(browser, plot)
    _click(browser, rail, 0.75)
    time.sleep(1.5)
    later = _shot(plot)
    assert _changed(first, later) > 0.002, "the time slider did not move the car"
    line1 = _hist(browser, "h.layout.shapes[0].x0")
    assert line1 > line0, "the history plots' time line did not follow the slider"
    t = browser.execute_script("return arguments[0]._cfTime", plot)
    wanted = values[0] + 0.75 * (values[-1] - values[0])        # the time under the click
    assert abs(t - wanted) <= np.abs(values - wanted).min() + 0.03 * (values[-1] - values[0])
    buttons = {b.get_attribute("data-scale"): b
               for b in browser.find_elements("css selector", "#play-scales button")}
    buttons["500" if data["scale"] != 500 else "1"].click()   # another factor
    time.sleep(2.0)
    scaled = _shot(plot)
    assert _changed(later, scaled) > 0.0005, "the deformation factor changed nothing"
    _view(browser, plot)
    _keep(browser, "report-bump.png")
    browser.find_element("css selector", "#play-views button[data-view=whole]").click()
    time.sleep(1.5)
    shown = _hist(browser, "h._fullLayout.xaxis.range")
    assert np.allclose(shown, [whole["t0"], whole["t1"]], atol=1e-6)
    values = browser.execute_script("return arguments[0]._cfControls.state.values", plot)
    assert values[-1] - values[0] > 0.9 * (whole["t1"] - whole["t0"])
    assert _errors(browser) == []


FRAME_POINTS = """const d = arguments[0], tr = d.data[0], s = d._fullLayout.scene;
const span = Math.max(...['xaxis', 'yaxis', 'zaxis'].map(k => s[k].range[1] - s[k].range[0]));
return [tr.name, tr.x, tr.y, tr.z, span / d.getBoundingClientRect().width];"""


def _frame_at(driver, plot, scale: int):
    """The drawn frame's points (n, 3; NaN at the gaps between members) at factor ``scale``,
    and a pixel's length (m): the scene's largest extent over the plot's width."""
    driver.find_element("css selector", f"#play-scales button[data-scale='{scale}']").click()
    _wait(driver, f"return document.getElementById('play-scale-now').textContent"
                  f".includes('{scale}x')", plot)
    time.sleep(0.3)
    name, *xyz, pixel = driver.execute_script(FRAME_POINTS, plot)
    assert name.startswith("frame")
    return np.array([[np.nan if v is None else v for v in c] for c in xyz], float).T, pixel


def test_bump_deformation_factor_scales_the_whole_frame(browser, folders):
    """The factor scales the elastic field of the whole frame (issue 30, item 3), not only
    at the recorded bulkheads and pickups: from 100x to 500x most of the drawn frame's points
    (every member's ends and middle) move by more than a pixel, and the displacement from
    1x grows with the factor (499/99 times as far at 500x as at 100x)."""
    import json

    _open(browser, folders / "bump" / "report.html")
    plot = browser.find_element("id", "play")
    _view(browser, plot)
    n = browser.execute_script("return arguments[0]._cfControls.state.values.length", plot)
    browser.execute_script(f"arguments[0]._cfControls.show({n // 2})", plot)  # mid-strike
    one, _ = _frame_at(browser, plot, 1)
    hundred, pixel = _frame_at(browser, plot, 100)
    five, _ = _frame_at(browser, plot, 500)
    drawn = ~np.isnan(one[:, 0])
    members = len(json.loads((folders / "bump" / "geometry.json").read_text())["frame"]
                  ["members"])
    assert drawn.sum() >= 2 * members                 # every member drawn
    moved = np.linalg.norm(five[drawn] - hundred[drawn], axis=1)
    share = float(np.mean(moved > pixel))
    print(f"\n100x -> 500x: {100 * share:.1f} % of the frame's {drawn.sum()} drawn points "
          f"move more than a pixel ({1e3 * pixel:.2f} mm); largest {1e3 * moved.max():.1f} mm")
    assert share > 0.5, share
    grow = (five - one)[drawn], (hundred - one)[drawn]      # (500 - 1) e and (100 - 1) e
    assert np.allclose(grow[0], 499 / 99 * grow[1], atol=1e-3 * np.abs(grow[0]).max())
    assert _errors(browser) == []


def test_bump_page_of_an_older_history(browser, folders, tmp_path):
    """A history.nc written before frame_mode_shape existed still makes a page: the frame
    carried rigidly, said so, the recorded nodes deformed."""
    import shutil

    import xarray as xr

    from chassisfe.report.interactive import build_report

    old = tmp_path / "old-bump"
    shutil.copytree(folders / "bump", old)
    ds = xr.load_dataset(old / "history.nc").drop_vars(["frame_mode_shape", "frame_node_xyz",
                                                        "frame_node"])
    ds.to_netcdf(old / "history.nc")
    page = build_report(old)
    assert "has no frame_mode_shape" in page.read_text()
    _open(browser, page)
    assert _errors(browser) == []
    plot = browser.find_element("id", "play")
    _view(browser, plot)
    hundred, _ = _frame_at(browser, plot, 100)
    five, _ = _frame_at(browser, plot, 500)
    drawn = ~np.isnan(hundred[:, 0])
    assert np.array_equal(hundred[drawn], five[drawn])     # rigid: the factor moves it not


def test_study_page_compares_like_for_like(browser, folders):
    page = folders / "study" / "report.html"
    _open(browser, page)
    assert _errors(browser) == []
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
    _view(browser, twist)
    _keep(browser, "report-study.png")


def test_loads_and_strength_pages_draw(browser, folders):
    for name, plot in (("loads", "loads-map"), ("strength", "strength-map")):
        _open(browser, folders / name / "report.html")
        assert _errors(browser) == []
        element = browser.find_element("id", plot)
        assert _shot(element).std() > 0.05
        _view(browser, element)
        _keep(browser, f"report-{name}.png")


# ---- layout ------------------------------------------------------------------------------

BOXES = """
const out = [];
const box = (e, kind, plot) => {
  const r = e.getBoundingClientRect();
  if (r.width > 0 && r.height > 0)
    out.push({kind: kind, plot: plot, x0: r.left, y0: r.top + scrollY, x1: r.right,
              y1: r.bottom + scrollY, text: (e.textContent || '').slice(0, 40)});
};
document.querySelectorAll('.js-plotly-plot').forEach(p => {
  box(p, 'plot', p.id);
  p.querySelectorAll('g.legend').forEach(e => box(e.querySelector('.bg') || e, 'legend', p.id));
  p.querySelectorAll('g.colorbar').forEach(e => box(e, 'colorbar', p.id));
  p.querySelectorAll('.modebar').forEach(e => box(e, 'modebar', p.id));
  p.querySelectorAll('.gtitle').forEach(e => box(e, 'title', p.id));
  p.querySelectorAll('.g-xtitle, .g-ytitle').forEach(e => box(e, 'axis title', p.id));
  p.querySelectorAll('.xtick text, .ytick text').forEach(e => box(e, 'tick', p.id));
  p.querySelectorAll('.annotation').forEach(e => box(e, 'annotation', p.id));
  p.querySelectorAll('.slider-group .slider-label').forEach(e => box(e, 'slider label', p.id));
  p.querySelectorAll('.slider-group .slider-rail-rect').forEach(e => box(e, 'slider', p.id));
  p.querySelectorAll('.updatemenu-button').forEach(e => box(e, 'button', p.id));
});
document.querySelectorAll('.player').forEach(p => {
  box(p, 'player', p.id);
  p.querySelectorAll('button').forEach(e => box(e, 'button', p.id));
  p.querySelectorAll('.now').forEach(e => box(e, 'label', p.id));
  p.querySelectorAll('input[type=range]').forEach(e => box(e, 'slider', p.id));
  p.querySelectorAll('.ticks span').forEach(e => box(e, 'tick', p.id));
});
document.querySelectorAll('.controls button').forEach(e => box(e, 'button', 'controls'));
return [out, document.documentElement.clientWidth];
"""

#: pairs of element kinds that must not overlap within one plot or player
APART = [("legend", "colorbar"), ("legend", "modebar"), ("legend", "title"),
         ("colorbar", "modebar"), ("title", "modebar"), ("button", "label"),
         ("button", "slider"), ("button", "tick"), ("label", "slider"), ("label", "tick"),
         ("slider label", "slider"), ("legend", "legend"), ("tick", "tick"),
         ("button", "button"), ("annotation", "legend"), ("slider label", "button"),
         ("annotation", "modebar")]
#: what must lie inside its plot or player
INSIDE = ("legend", "colorbar", "tick", "title", "axis title", "slider label", "button",
          "label", "annotation")


def _overlap(a: dict, b: dict, tol: float = 1.0) -> bool:
    return (min(a["x1"], b["x1"]) - max(a["x0"], b["x0"]) > tol
            and min(a["y1"], b["y1"]) - max(a["y0"], b["y0"]) > tol)


def layout_faults(boxes: list[dict], page_width: float) -> list[str]:
    """What overlaps what it must not, and what sticks out of its plot (or the page)."""
    faults = []
    by_plot = {}
    for b in boxes:
        by_plot.setdefault(b["plot"], []).append(b)
    for plot, items in by_plot.items():
        frame = next((b for b in items if b["kind"] in ("plot", "player")), None)
        for b in items:
            if b["kind"] in ("plot", "player"):
                continue
            if frame is not None and b["kind"] in INSIDE and not (
                    b["x0"] >= frame["x0"] - 1 and b["x1"] <= frame["x1"] + 1
                    and b["y0"] >= frame["y0"] - 1 and b["y1"] <= frame["y1"] + 1):
                faults.append(f"{plot}: {b['kind']} {b['text']!r} cut by its plot")
            if b["x1"] > page_width + 1 or b["x0"] < -1:
                faults.append(f"{plot}: {b['kind']} {b['text']!r} off the page")
        for a, b in itertools.combinations(items, 2):
            kinds = {(a["kind"], b["kind"]), (b["kind"], a["kind"])}
            if any(k in APART for k in kinds) and _overlap(a, b):
                faults.append(f"{plot}: {a['kind']} {a['text']!r} over {b['kind']} "
                              f"{b['text']!r}")
    return faults


def test_layout_faults_are_found():
    """The check itself: a legend on a colour bar, a button over a label, a cut tick."""
    plot = {"kind": "plot", "plot": "p", "x0": 0, "y0": 0, "x1": 100, "y1": 100, "text": ""}
    legend = {"kind": "legend", "plot": "p", "x0": 80, "y0": 5, "x1": 99, "y1": 30,
              "text": "a"}
    bar = {"kind": "colorbar", "plot": "p", "x0": 85, "y0": 20, "x1": 98, "y1": 90,
           "text": "b"}
    tick = {"kind": "tick", "plot": "p", "x0": 95, "y0": 95, "x1": 110, "y1": 99,
            "text": "c"}
    faults = layout_faults([plot, legend, bar, tick], 200)
    assert len(faults) == 2
    assert any("legend 'a' over colorbar" in f for f in faults)
    assert any("tick 'c' cut" in f for f in faults)
    assert layout_faults([plot, legend], 200) == []


@pytest.mark.parametrize("size", SIZES, ids=[f"{w}x{h}" for w, h in SIZES])
def test_clean_layout(browser, folders, size):
    browser.set_window_size(*size)
    try:
        faults = []
        for name in PAGES:
            _open(browser, folders / name / "report.html")
            boxes, width = browser.execute_script(BOXES)
            assert any(b["kind"] == "plot" for b in boxes)
            faults += [f"{name}: {f}" for f in layout_faults(boxes, width)]
        assert faults == [], "\n".join(faults)
    finally:
        browser.set_window_size(*SIZES[0])


def test_open_times(browser, folders):
    """First paint, the time to interactive (the plots within a screen of the view drawn and
    painted: the player draws the others as the reader scrolls to them) and to every plot
    drawn (the others asked for at interactive) of every page, printed (-s shows them) and
    written to open-times.json in the test's folder, not asserted: a fresh navigation each
    (the browser's cache warm after the other tests)."""
    import json

    results = {"load average": os.getloadavg()[0]}
    for name in PAGES:
        page = folders / name / "report.html"
        times = _open(browser, page)
        shown = ", ".join(f"{k} {v:.2f} s" if v is not None else f"{k} -"
                          for k, v in times.items())
        print(f"\n{name} ({page.stat().st_size / 1e6:.2f} MB): {shown}")
        assert all(v is not None for v in times.values())
        results[name] = {"size_mb": round(page.stat().st_size / 1e6, 3), **times}
    (folders / "open-times.json").write_text(json.dumps(results, indent=1))
    print(f"\n{folders / 'open-times.json'} (load average {results['load average']:.2f})")
