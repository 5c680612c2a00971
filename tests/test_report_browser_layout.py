"""The report's layout in a real browser (tests/browser_pages.py), at 1400x1000 and 1000x800,
from the bounding boxes of the plots' elements: no control over a label, no tick label or
legend cut by its plot, no legend on a colour bar; and the check itself."""

import itertools

import pytest

from browser_pages import PAGES, SIZES, open_page

pytestmark = pytest.mark.slow
webdriver = pytest.importorskip("selenium.webdriver")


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
def test_clean_layout(browser, report_folders, size):
    browser.set_window_size(*size)
    try:
        faults = []
        for name in PAGES:
            open_page(browser, report_folders / name / "report.html")
            boxes, width = browser.execute_script(BOXES)
            assert any(b["kind"] == "plot" for b in boxes)
            faults += [f"{name}: {f}" for f in layout_faults(boxes, width)]
        assert faults == [], "\n".join(faults)
    finally:
        browser.set_window_size(*SIZES[0])
