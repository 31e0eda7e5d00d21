"""The explorer notebook in a real browser: JupyterLab, headless Chromium, every control driven.

Runs every cell of a copy of notebooks/06_explorer.ipynb, in a 1280 x 900 and in a
1000 x 800 window, and drives each control as a reader would: the m, c and k
sliders with the mouse; u0, v0, t_end, the harmonics and the slider ends with
the keyboard (to exact values); the force, method and step drop-downs. After
each, the live figure's pixels and the readout must have changed; where the
new value is known exactly, the readout must be the one the package computes
for the widgets' values. It checks the units in every label and in the
readout, that the controls that do not apply are disabled and the method list
offers only the methods that fit the force, the step warning at m = 0.5 kg,
k = 45 N/m, h = 0.1 s with 50 harmonics (and none at the start), and that the
layout holds: a control column of fixed width whose sliders show their values,
a readout that wraps beside it, and a figure inside the output area, beside the
controls where the output area is wide enough (in the 1000 x 800 window once the
file browser is closed) and above them otherwise, in view while a slider is
dragged. A last test opens the explorer, runs it and saves it as a reader
would: the saved file is the committed one, byte for byte (git status stays
clean), and Run All leaves the view at the explorer.
Screenshots go to build/browser/. Run with ``make browser-test``.
"""
from __future__ import annotations

import difflib
import hashlib
import re
import shutil
from pathlib import Path

import pytest

from backpack import Suspension
from backpack.views.explorer import (DRIVE_METHODS, DRIVES, LABELS, RECORD_STEP, SLIDER_RANGES, STEPS,
                                     Explorer, controls, format_readout, view_data)

ROOT = Path(__file__).resolve().parents[2]

NOTEBOOK = "06_explorer.ipynb"
#: generous waits: two shared cores start a kernel, import numpy/scipy/matplotlib and run RK4
KERNEL_TIMEOUT = 120_000  # ms
UPDATE_TIMEOUT = 60_000  # ms

#: JavaScript: a fingerprint of the live figure's pixels. `slot` names a stored copy
#: to count changed pixels against (0 if there is none yet); `keep` replaces it.
SNAPSHOT = """({slot, keep}) => {
  const canvases = [...document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')];
  const canvas = canvases.reduce((a, b) => (b.width * b.height > a.width * a.height ? b : a));
  const data = canvas.getContext('2d').getImageData(0, 0, canvas.width, canvas.height).data;
  window.__explorer = window.__explorer || {};
  const before = window.__explorer[slot];
  let inked = 0, changed = 0;
  for (let i = 0; i < data.length; i += 4) {
    if (data[i] < 250 || data[i + 1] < 250 || data[i + 2] < 250) inked++;
    if (before && before.length === data.length &&
        (data[i] !== before[i] || data[i + 1] !== before[i + 1] || data[i + 2] !== before[i + 2])) changed++;
  }
  if (keep) window.__explorer[slot] = data.slice();
  return {width: canvas.width, height: canvas.height, inked: inked, changed: changed};
}"""
#: JavaScript: the smallest channel value over a (2r+1)^2 block of the figure's pixels around (x, y)
#: (white everywhere in the block gives ~255)
PIXEL_MIN = """({x, y, r}) => {
  const canvases = [...document.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')];
  const canvas = canvases.reduce((a, b) => (b.width * b.height > a.width * a.height ? b : a));
  const data = canvas.getContext('2d').getImageData(x - r, y - r, 2 * r + 1, 2 * r + 1).data;
  let low = 255;
  for (let i = 0; i < data.length; i += 4) low = Math.min(low, data[i], data[i + 1], data[i + 2]);
  return low;
}"""
#: JavaScript: the kernel's status as the notebook sees it
KERNEL_STATUS = """() => { const w = window.jupyterapp.shell.currentWidget;
  const k = w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel;
  return k ? k.status : 'none'; }"""

ENVELOPE_SETTLING = re.compile(r"settling time\s+([0-9.]+(?:e[+-]?\d+)?) s \(2 % envelope")
STIFFNESS = re.compile(r"\bk = ([0-9.]+) N/m")
#: the windows the explorer must fit: a desktop, and a laptop
WINDOWS = ((1280, 900), (1000, 800))
#: JavaScript: boxes of the layout's parts, in CSS pixels
LAYOUT = """() => {
  const box = (el) => { const r = el.getBoundingClientRect();
    return {left: r.left, right: r.right, top: r.top, bottom: r.bottom, width: r.width}; };
  const output = document.querySelector('.jp-OutputArea-output .explorer-readout').closest('.jp-OutputArea-output');
  const canvases = [...output.querySelectorAll('.jupyter-matplotlib-canvas-div canvas')];
  const canvas = canvases.reduce((a, b) => (b.width * b.height > a.width * a.height ? b : a));
  const values = [...output.querySelectorAll('.explorer-controls .widget-hslider .widget-readout')].map((el) => ({
    text: el.innerText.trim(), ...box(el), fits: el.scrollWidth <= el.clientWidth + 1,
    shown: getComputedStyle(el).display !== 'none' && getComputedStyle(el).visibility !== 'hidden'}));
  const view = output.closest('.jp-WindowedPanel-outer') || document.documentElement;
  return {output: box(output), column: box(output.querySelector('.explorer-controls')),
          readout: box(output.querySelector('.explorer-readout')), canvas: box(canvas), values: values,
          explorer: box(output.querySelector('.explorer')), view: box(view),
          window: window.innerWidth};
}"""
#: the explorer's width from which the figure stands beside the control column (the notebook's
#: container query, cell explorer-04); narrower, it stands above the controls
BESIDE_FROM = 760
#: JavaScript: whether the control with class `cls` is disabled (its input, select or slider)
DISABLED = """(cls) => { const el = document.querySelector('.' + cls);
  return el.classList.contains('mod-disabled') || !!el.querySelector('[disabled]'); }"""
#: JavaScript: the options of the method list, or of another drop-down's
OPTIONS = """(name) =>
  [...document.querySelector('.explorer-control-' + name + ' select').options].map((o) => o.textContent)"""


def _digest(path):
    return hashlib.sha256(path.read_bytes()).hexdigest()


def _kernel_idle(page):
    page.wait_for_function(f"() => ({KERNEL_STATUS})() === 'idle'", timeout=KERNEL_TIMEOUT)


def _settle(page, readout, polls=240):
    """Wait until the kernel is idle and neither the readout nor the figure's pixels change for half a second.

    Slider moves reach the kernel as a stream of messages and the kernel goes
    idle between them, so one idle reading is not the end of an update; the
    page has settled when two readings half a second apart agree (an update
    takes 30-160 ms in the kernel, `make bench`'s case 5).
    """
    last = None
    for _ in range(polls):
        shot = page.evaluate(SNAPSHOT, {"slot": "poll", "keep": True})
        state = (page.evaluate(KERNEL_STATUS), readout.inner_text())
        # a drawn figure inks far more than 10^5 pixels (the design map alone about that);
        # the first reading has no copy to compare with, hence `last`
        if last == state and state[0] == "idle" and shot["inked"] > 100_000 and shot["changed"] == 0:
            return shot
        last = state
        page.wait_for_timeout(500)
    raise AssertionError(f"the page never settled; last state {last}, last canvas {shot}")


def _marker_pixel(c, k):
    """Where the Explorer draws the current-design marker for (c, k), in canvas pixels from the top left."""
    ex = Explorer(c=c, k=k)
    x, y = ex.axes["map"].transData.transform(ex.map_marker.get_xydata()[0])
    return round(float(x)), round(ex.figure.bbox.height - float(y))


def _control(page, kind, label):
    """The widget of class `kind` (e.g. 'widget-hslider') whose description is `label`."""
    return page.locator(f".{kind}").filter(has=page.locator(".widget-label", has_text=re.compile(f"^{re.escape(label)}$")))


def _readout_lines(text):
    return [line.rstrip() for line in text.strip().splitlines()]


def _changed(page, readout, action, what, redraws=True):
    """Do `action`, wait for the readout to change and the page to settle; return the new readout text.

    Asserts that the readout changed, that it reports no rejected value, and
    that the live figure's pixels changed (counted against the last settled
    canvas, kept in the 'step' slot).
    """
    old = readout.inner_text()
    action()
    try:
        page.wait_for_function(
            "(old) => { const el = document.querySelector('.explorer-readout'); return el && el.innerText !== old; }",
            arg=old, timeout=UPDATE_TIMEOUT)
    except Exception as exc:
        page.screenshot(path=str(ROOT / "build" / "browser" / "explorer_failed.png"))
        raise AssertionError(f"{what}: the readout did not change within {UPDATE_TIMEOUT} ms "
                             f"(screenshot explorer_failed.png)") from exc
    _settle(page, readout)
    shot = page.evaluate(SNAPSHOT, {"slot": "step", "keep": True})
    text = readout.inner_text()
    assert not text.startswith("not updated"), f"{what}: the explorer rejected the value:\n{text}"
    # a few hundred pixels at least: a redrawn curve, not a cursor or a focus ring
    if redraws:
        assert shot["changed"] > 300, f"{what}: the figure did not change ({shot['changed']} pixels)"
    return text


def _keys(page, label, key, times):
    def action():
        _control(page, "widget-hslider", label).locator(".noUi-handle").focus()
        for _ in range(times):
            page.keyboard.press(key)
    return action


def _drag(page, label, dx):
    def action():
        handle = _control(page, "widget-hslider", label).locator(".noUi-handle")
        # the widget can be taller than the window: hovering scrolls the handle into view and waits
        # until it stands still, and only then is its place read
        handle.hover()
        box = handle.bounding_box()
        x, y = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
        page.mouse.move(x, y)
        page.mouse.down()
        page.mouse.move(x + dx, y, steps=12)
        # the reader watches the curves while the slider is held
        _in_view(page, f"dragging {label}")
        page.mouse.up()
    return action


def _check_layout(page, what):
    """The control column keeps its width, every slider shows its value, nothing leaves the output area."""
    box = page.evaluate(LAYOUT)
    right = box["output"]["right"] + 1
    assert abs(box["column"]["width"] - 330) <= 1, f"{what}: the control column is {box['column']['width']} px wide"
    assert len(box["values"]) == len(SLIDER_RANGES) + 2  # m, k, u0, v0, t_end; c; harmonics
    for value in box["values"]:
        assert value["shown"] and value["text"] and value["fits"], f"{what}: a slider's value is hidden: {value}"
        assert box["column"]["left"] <= value["left"] and value["right"] <= box["column"]["right"] + 1, \
            f"{what}: a slider's value leaves the control column: {value}"
    # beside the controls, or below them where the output area is too narrow for both
    beside = box["readout"]["left"] >= box["column"]["right"] - 1
    below = box["readout"]["top"] >= box["column"]["bottom"] - 1 and box["readout"]["left"] >= box["output"]["left"] - 1
    assert (beside or below) and box["readout"]["right"] <= right and box["readout"]["width"] >= 300, \
        f"{what}: the readout does not wrap inside the output area: {box}"
    assert box["canvas"]["right"] <= right and box["canvas"]["right"] <= box["window"], \
        f"{what}: the figure leaves the output area: {box}"
    # the figure beside the controls where the output area is wide enough, else above them
    width = box["explorer"]["width"]
    if width >= BESIDE_FROM:
        assert box["canvas"]["left"] >= box["column"]["right"] - 1 and box["canvas"]["top"] < box["column"]["bottom"], \
            f"{what}: the figure is not beside the controls in a {width:.0f} px wide explorer: {box}"
    else:
        assert box["canvas"]["bottom"] <= box["column"]["top"] + 1, \
            f"{what}: the figure is not above the controls in a {width:.0f} px wide explorer: {box}"
    return box


def _in_view(page, what, part="canvas", share=0.9):
    """At least `share` of the figure's (or another part's) height lies inside the notebook's visible area."""
    box = page.evaluate(LAYOUT)
    seen = min(box[part]["bottom"], box["view"]["bottom"]) - max(box[part]["top"], box["view"]["top"])
    height = box[part]["bottom"] - box[part]["top"]
    assert height > 0 and seen >= share * height, \
        f"{what}: only {max(seen, 0):.0f} of the {part}'s {height:.0f} px are in view: {box}"


def _open_explorer(page, base_url, token, name):
    # a workspace of its own, reset: JupyterLab restores no tab of an earlier test
    page.goto(f"{base_url}/lab/workspaces/{Path(name).stem}/tree/{name}?reset&token={token}")
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
                           " && window.jupyterapp.shell.currentWidget.sessionContext", timeout=KERNEL_TIMEOUT)
    _kernel_idle(page)
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    readout = page.locator(".explorer-readout")
    # run-all follows the running cell down to the end of the notebook, where JupyterLab no longer
    # renders the widget: wait until every code cell has run, then bring the widget back into view
    page.wait_for_function("""() => { const cells = window.jupyterapp.shell.currentWidget.content.widgets;
      return cells.every((c) => c.model.type !== 'code' || c.model.executionCount !== null); }""",
                           timeout=KERNEL_TIMEOUT)
    readout.wait_for(state="attached", timeout=KERNEL_TIMEOUT)
    widget = page.locator(".jp-OutputArea-output").filter(has=readout)
    widget.evaluate("(el) => el.scrollIntoView({block: 'start'})")
    readout.wait_for(state="visible", timeout=KERNEL_TIMEOUT)
    return readout, widget


def _select(page, name, label):
    return lambda: page.locator(f".explorer-control-{name} select").select_option(label=label)


@pytest.mark.parametrize("width, height", WINDOWS, ids=lambda v: str(v))
def test_every_control_updates_the_live_figure(jupyterlab, browser_page, build_dir, width, height):
    base_url, token, notebooks = jupyterlab
    committed = ROOT / "notebooks" / NOTEBOOK
    committed_digest = _digest(committed)
    # one copy per window: its own kernel, no outputs saved by an earlier run
    name = f"{Path(NOTEBOOK).stem}_{width}x{height}.ipynb"
    shutil.copy2(committed, notebooks / name)
    size = f"{width}x{height}"
    page = browser_page
    page.set_viewport_size({"width": width, "height": height})
    errors = []
    page.on("pageerror", lambda exc: errors.append(str(exc)))

    readout, widget = _open_explorer(page, base_url, token, name)
    before = _settle(page, readout)  # all cells run, the figure drawn
    page.evaluate(SNAPSHOT, {"slot": "step", "keep": True})
    assert page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']").count() == 0, \
        "a cell wrote to stderr (an error or warning) when run in JupyterLab"
    # the notebook's parameters, which the widgets start from
    design = dict(m=3.5, c=2.0, k=5.0, harmonics=50, u0=0.0, v0=1.0, t_end=40.0, method="rk4", h=0.02)
    assert _readout_lines(readout.inner_text()) == _readout_lines(format_readout(view_data(**design).readout))
    text = readout.inner_text()
    assert "zeta = 0.239 (underdamped)" in text and "step warning" not in text  # the paper's design is resolved
    # units: every label as the package names it, and in the readout
    for control, label in LABELS.items():
        assert page.locator(f".explorer-control-{control} .widget-label").inner_text().strip() == label, control
    for unit in ("kg", "N s/m", "N/m", " m,", "m/s", " s", "Hz", "rad/s", "m/s\u00b2", " N"):
        assert unit in text, f"no {unit!r} in the readout"
    # the Explorer figure is 10 x 6 in at 100 dpi (times the screen's pixel ratio)
    assert before["width"] >= 1000 and before["height"] >= 600
    _check_layout(page, f"{size}, at the start")
    page.screenshot(path=str(build_dir / f"explorer_{size}_start.png"))

    def expect(what, **change):
        """The readout is the package's for the widgets' values, `change` applied."""
        design.update(change)
        want = _readout_lines(format_readout(view_data(**design).readout))
        assert _readout_lines(readout.inner_text()) == want, f"{what}: readout is not the package's for {design}"

    # the mouse: m and c, then k, whose drag is checked in detail
    # short drags (the c slider spans three decades): the design stays underdamped for the k checks
    for control, dx in (("m", 15), ("c", 10)):
        old = readout.inner_text()
        text = _changed(page, readout, _drag(page, LABELS[control], dx), control)
        value = float(re.search(rf"\b{control} = ([0-9.]+)", text).group(1))
        assert value > float(re.search(rf"\b{control} = ([0-9.]+)", old).group(1)), f"{control} did not grow: {text}"
    page.evaluate(SNAPSHOT, {"slot": "start", "keep": True})
    text_before = readout.inner_text()
    _changed(page, readout, _drag(page, LABELS["k"], 60), "k")
    slider_value = page.locator(".explorer-control-k .widget-readout")
    after = page.evaluate(SNAPSHOT, {"slot": "start", "keep": False})
    text_after = readout.inner_text()

    k_before = float(STIFFNESS.search(text_before).group(1))
    k_after = float(STIFFNESS.search(text_after).group(1))
    # the readout shows k to 3 digits, the slider to 2 decimals
    assert abs(k_after - float(slider_value.inner_text())) <= 0.05
    assert k_after > k_before + 1.0, f"the drag moved k only from {k_before} to {k_after}"
    # the envelope time 2 m ln 50 / c, which k does not enter while underdamped, stays
    assert "(underdamped)" in text_before and "(underdamped)" in text_after
    assert ENVELOPE_SETTLING.search(text_after).group(1) == ENVELOPE_SETTLING.search(text_before).group(1), \
        f"the k drag changed the envelope time:\n{text_before}\n->\n{text_after}"
    # the curves moved: thousands of pixels of the same-size canvas changed
    assert after["width"] == before["width"] and after["changed"] > 2000
    # and the canvas shows the design of the readout, not one from the middle of the drag: the
    # marker's white face sits where the final (c, k) goes, and has left the starting design
    assert (after["width"], after["height"]) == (1000, 600), "figure not at 100 dpi; pixel checks need it"
    c = float(re.search(r"\bc = ([0-9.]+)", text_after).group(1))
    x, y = _marker_pixel(c, float(slider_value.inner_text()))
    # r = 1: a 3 x 3 block well inside the marker's 11-pixel face, which the slider's
    # 2-decimal value places to within a fraction of a pixel
    assert page.evaluate(PIXEL_MIN, {"x": x, "y": y, "r": 1}) > 230, "no marker at the final design"
    x0, y0 = _marker_pixel(c, k_before)
    assert page.evaluate(PIXEL_MIN, {"x": x0, "y": y0, "r": 1}) < 200, "the marker stayed at the start"
    page.screenshot(path=str(build_dir / f"explorer_{size}_dragged.png"))

    # the keyboard: each arrow press moves a slider by its step, Home and End to its ends, so the
    # new value is exact; m, c and k are set exactly first, from wherever the drags left them
    step = {control: s for control, (_, _, s) in SLIDER_RANGES.items()}
    _changed(page, readout, _keys(page, LABELS["m"], "Home", 1), "m to its minimum")
    _changed(page, readout, _keys(page, LABELS["k"], "End", 1), "k to its maximum")
    design.update(m=SLIDER_RANGES["m"][0], k=SLIDER_RANGES["k"][1],
                  c=float(page.locator(".explorer-control-c .widget-readout").inner_text()))
    # the c slider shows 3 digits of its value: compare the readout's lines that do not involve c
    lines = _readout_lines(readout.inner_text())
    assert lines[0].startswith("design         m = 0.5 kg,") and lines[0].endswith("k = 45 N/m")
    _changed(page, readout, _keys(page, LABELS["c"], "Home", 1), "c to its minimum")
    expect("c", c=0.02)
    _changed(page, readout, _keys(page, LABELS["u0"], "ArrowRight", round(1.0 / step["u0"])), "u0")
    expect("u0", u0=1.0)
    _changed(page, readout, _keys(page, LABELS["v0"], "ArrowRight", round(1.0 / step["v0"])), "v0")
    expect("v0", v0=2.0)
    # a record shorter than the transient's settling: not measurable, and said so (never "inf")
    _changed(page, readout, _keys(page, LABELS["t_end"], "ArrowLeft", round(30.0 / step["t_end"])), "t_end")
    expect("t_end", t_end=10.0)
    assert "not measurable on the record" in readout.inner_text() and "inf" not in readout.inner_text()
    _changed(page, readout, _keys(page, LABELS["c"], "End", 1), "c to its maximum")
    expect("c", c=50.0)
    # the stiffest overdamped corner: RK4 is unstable at the coarser steps, which are not offered
    stable = controls("series", "rk4", Suspension(design["m"], design["c"], design["k"])).steps
    assert len(stable) < len(STEPS) and page.evaluate(OPTIONS, "h") == [f"{h:g}" for h in stable]
    _changed(page, readout, _keys(page, LABELS["c"], "Home", 1), "c to its minimum")
    expect("c", c=0.02)
    assert page.evaluate(OPTIONS, "h") == [f"{h:g}" for h in STEPS]

    # the step warning: m = 0.5 kg, k = 45 N/m, h = 0.1 s, 50 harmonics (99 rad/s, h omega > pi)
    _changed(page, readout, _keys(page, LABELS["t_end"], "ArrowRight", round(30.0 / step["t_end"])), "t_end back")
    expect("t_end", t_end=40.0)
    _changed(page, readout, _select(page, "h", "0.1"), "h")
    expect("h", h=0.1)
    warning = _readout_lines(readout.inner_text())[-1]
    assert warning.startswith("step warning   h = 0.1 s does not resolve the force: its highest harmonic, 99 rad/s")
    # the long message wraps inside the readout; the controls keep their place and show their values
    _check_layout(page, f"{size}, with the step warning")
    page.screenshot(path=str(build_dir / f"explorer_{size}_warning.png"))
    # fewer harmonics resolve it on the package's one criterion (RK4's steady error at most 0.1 %):
    # 2 harmonics, highest 3 rad/s, off by 0.03 % at this design (5 harmonics would still be off by 5 %)
    _changed(page, readout, _keys(page, LABELS["harmonics"], "ArrowLeft", 48), "harmonics")
    expect("harmonics", harmonics=2)
    assert "step warning" not in readout.inner_text()

    # the force: the exact wave offers its own methods, and harmonics and h no longer apply
    assert page.evaluate(OPTIONS, "method") == list(DRIVE_METHODS["series"])
    assert not page.evaluate(DISABLED, "explorer-control-harmonics") and not page.evaluate(DISABLED, "explorer-control-h")
    _changed(page, readout, _select(page, "drive", DRIVES["exact"]), "the exact wave")
    expect("the exact wave", harmonics=None, method=DRIVE_METHODS["exact"][0], h=RECORD_STEP)
    assert page.evaluate(OPTIONS, "method") == list(DRIVE_METHODS["exact"])
    assert page.evaluate(DISABLED, "explorer-control-harmonics") and page.evaluate(DISABLED, "explorer-control-h")
    assert "not updated" not in readout.inner_text()  # no combination the package rejects can be chosen
    # DOP853 at rtol 1e-10 draws the closed form's curves to the pixel: only the readout changes
    _changed(page, readout, _select(page, "method", "scipy"), "method scipy", redraws=False)
    expect("method scipy", method="scipy")
    page.screenshot(path=str(build_dir / f"explorer_{size}_exact.png"))
    # back to the series: scipy fits it too and stays; h applies again only with rk4
    _changed(page, readout, _select(page, "drive", DRIVES["series"]), "the series")
    expect("the series", harmonics=2)
    assert page.evaluate(OPTIONS, "method") == list(DRIVE_METHODS["series"])
    assert not page.evaluate(DISABLED, "explorer-control-harmonics") and page.evaluate(DISABLED, "explorer-control-h")
    _changed(page, readout, _select(page, "method", "rk4"), "method rk4")
    expect("method rk4", method="rk4", h=0.1)
    assert not page.evaluate(DISABLED, "explorer-control-h")

    _check_layout(page, f"{size}, at the end")
    if page.evaluate("() => !window.jupyterapp.shell.leftCollapsed"):
        # the file browser closed, the output area widens: the figure moves beside the controls
        page.evaluate("() => window.jupyterapp.commands.execute('application:toggle-left-area')")
        page.wait_for_function("() => window.jupyterapp.shell.leftCollapsed")
        page.wait_for_timeout(1000)
        box = _check_layout(page, f"{size}, the file browser closed")
        assert box["explorer"]["width"] >= BESIDE_FROM, f"{size}: the explorer is {box['explorer']['width']} px wide"
        _changed(page, readout, _drag(page, LABELS["k"], -30), "k, the file browser closed")
        page.screenshot(path=str(build_dir / f"explorer_{size}_beside.png"))
    widget.scroll_into_view_if_needed()
    page.screenshot(path=str(build_dir / f"explorer_{size}.png"))
    widget.screenshot(path=str(build_dir / f"explorer_{size}_widget.png"))
    # the kernel is this test's: stop it, so that the next window's test has the cores to itself
    page.evaluate("() => window.jupyterapp.shell.currentWidget.sessionContext.shutdown()")
    assert not errors, f"the page raised: {errors}"
    assert _digest(committed) == committed_digest, "the committed notebook was modified"


def test_opening_running_and_saving_leaves_the_notebook_as_committed(jupyterlab, browser_page, build_dir):
    base_url, token, notebooks = jupyterlab
    committed = ROOT / "notebooks" / NOTEBOOK
    name = f"{Path(NOTEBOOK).stem}_saved.ipynb"
    copy = notebooks / name
    shutil.copy2(committed, copy)
    page = browser_page
    page.set_viewport_size({"width": 1000, "height": 800})
    page.goto(f"{base_url}/lab/workspaces/{Path(name).stem}/tree/{name}?reset&token={token}")
    page.wait_for_function("() => window.jupyterapp && window.jupyterapp.shell.currentWidget"
                           " && window.jupyterapp.shell.currentWidget.sessionContext", timeout=KERNEL_TIMEOUT)
    _kernel_idle(page)
    page.wait_for_timeout(3000)  # the kernel's info has reached the notebook's metadata
    dirty = "() => window.jupyterapp.shell.currentWidget.context.model.dirty"
    assert not page.evaluate(dirty), "opening the notebook changed it: JupyterLab would save the change"
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function("""() => { const cells = window.jupyterapp.shell.currentWidget.content.widgets;
      return cells.every((c) => c.model.type !== 'code' || c.model.executionCount !== null); }""",
                           timeout=KERNEL_TIMEOUT)
    readout = page.locator(".explorer-readout")
    readout.wait_for(state="visible", timeout=KERNEL_TIMEOUT)
    _settle(page, readout)
    page.wait_for_timeout(2000)
    page.screenshot(path=str(build_dir / "explorer_after_run_all.png"))
    # Run All leaves the view at the explorer, not at the notebook's last cell
    _in_view(page, "after Run All", part="explorer", share=0.5)
    box = page.evaluate(LAYOUT)
    assert abs(box["explorer"]["top"] - box["view"]["top"]) < 80, f"Run All left the view elsewhere: {box}"
    # save as a reader would (Ctrl+S): the file on disk is the committed one, byte for byte
    page.evaluate("() => window.jupyterapp.commands.execute('docmanager:save')")
    page.wait_for_function(f"() => !({dirty})()", timeout=UPDATE_TIMEOUT)
    page.wait_for_timeout(1000)
    saved, want = copy.read_text(), committed.read_text()
    if saved != want:
        diff = "".join(difflib.unified_diff(want.splitlines(True), saved.splitlines(True), "committed", "saved", n=1))
        (build_dir / "explorer_saved.diff").write_text(diff)
        raise AssertionError("opening, running and saving the explorer changed it (build/browser/explorer_saved.diff):\n"
                             + diff[:3000])
    page.evaluate("() => window.jupyterapp.shell.currentWidget.sessionContext.shutdown()")
