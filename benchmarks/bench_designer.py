"""Responsiveness of the arm designer, in a real browser and in Python.

In the browser (headless Chromium on the Voila app, as a trainer uses it): a slider step (ArrowRight
on the slider's handle) until the torque text on the page changes, and until the meshcat scene in the
3D view moves, for the 2R arm and for the Panda (loaded from the file tab). Goal: 50 ms median.
Needs Chromium (apt) and the test extra (playwright).

In Python (the kernel's share of that time), on the Panda: slider changes and DH edits.

One slider change = setting a slider's value, after which every output is up to date: the torques
(compiled inverse dynamics), the gravity part, the tool pose, the torque table, the bar chart and the
sweep chart (PNG encoded into their widgets), the 3D view (sent to a real meshcat server on
127.0.0.1). Goal: under 50 ms. A DH edit = setting a DH field's text, after which the new arm is
validated (load_robot), compiled, redrawn in 3D and every output updated. Goal: under 200 ms.

Two kinds of slider changes are timed: a drag (a slider stepped across its range, as a hand moves it)
and jumps (a random slider set to a random value, which also moves the charts' y ranges).
Run: ``.venv/bin/python benchmarks/bench_designer.py``. Timings are printed, never asserted.
"""

from __future__ import annotations

import platform
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

import spacedyn as sd
from spacedyn.designer import ArmDesigner
from spacedyn.view import shutdown_server

CHANGES = 100


def timed(action) -> float:
    start = time.perf_counter()
    action()
    return time.perf_counter() - start


def report(label, seconds, goal_ms):
    median, worst = statistics.median(seconds) * 1e3, max(seconds) * 1e3
    verdict = "met" if worst < goal_ms else ("median met" if median < goal_ms else "not met")
    print(f"{label:<46} median {median:7.1f} ms   worst {worst:7.1f} ms   goal < {goal_ms} ms: {verdict}")


def browser() -> None:
    """Slider-to-text and slider-to-3D-pose latencies in Chromium on the Voila app."""
    sys.path.insert(0, str(Path(__file__).resolve().parent.parent / "tests"))
    from support.browser import browser_problem, chromium, meshcat_frame, slider_latencies, voila

    problem = browser_problem()
    if problem:
        print(f"in the browser: not measured ({problem})")
        return
    steps = 30
    with tempfile.TemporaryDirectory() as tmp, voila(Path(tmp)) as server, chromium((1600, 1000)) as chrome:
        page = chrome.new_page()
        page.goto(server.url, timeout=120_000)
        page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=120_000)
        frame = meshcat_frame(page)
        page.wait_for_timeout(3000)  # the closed form derived in the background has arrived
        page.locator(".lm-TabBar-tab", has_text="payload & gravity").first.click()
        switches = []
        for preset in ("mars", "moon", "earth") * 3:
            start = time.perf_counter()
            page.locator("select").filter(has_text="moon").first.select_option(index=list(sd.GRAVITY_PRESETS).index(preset))
            page.wait_for_function("(p) => document.querySelector('.spacedyn-status').textContent.includes(p)",
                                   arg=preset, timeout=30_000)
            switches.append(time.perf_counter() - start)
            page.wait_for_timeout(1500)  # the rest of the update (sweep, 3D scene) lands before the next choice
        report("browser, planar_2r: gravity preset to status line", switches, 200)
        for name, slider in (("planar_2r", ".spacedyn-q1"), ("panda", ".spacedyn-q2")):
            if name == "panda":
                page.locator(".lm-TabBar-tab", has_text="file").first.click()
                page.locator("select").filter(has_text="panda").first.select_option("panda")
                start = time.perf_counter()
                page.locator("button", has_text="start from it").first.click()
                page.locator(".spacedyn-tau[data-joint='7']").first.wait_for(timeout=60_000)
                print(f"browser: the Panda loaded, its 7 torques shown in {time.perf_counter() - start:.2f} s")
                frame = meshcat_frame(page)
                page.wait_for_timeout(1000)
            texts, poses = slider_latencies(page, slider, ".spacedyn-torques", steps, view_frame=frame)
            report(f"browser, {name}: slider step to torque text", [t / 1e3 for t in texts], 50)
            report(f"browser, {name}: slider step to 3D pose", [t / 1e3 for t in poses], 50)


def main() -> None:
    print(f"Python {platform.python_version()}, numpy {np.__version__}, spacedyn {sd.__version__}, "
          f"{platform.machine()}, {sys.platform}")
    start = time.perf_counter()
    designer = ArmDesigner("panda")
    print(f"designer built for panda (7 joints), meshcat server started: {time.perf_counter() - start:.2f} s"
          f"  [3D view: {designer.view.url if designer.view else 'none'}]")

    slider = designer.sliders["q"][1]
    for value in np.linspace(-0.5, 0.5, 10):  # warm up
        slider.value = float(value)
    drag = [timed(lambda v=v: setattr(slider, "value", float(v)))
            for v in np.linspace(slider.min, slider.max, CHANGES)]
    report(f"{CHANGES} slider changes, q2 dragged over its range", drag, 50)

    rng = np.random.default_rng(0)
    jumps = []
    for k in range(CHANGES):
        kind = ("q", "qd", "qdd")[k % 3]
        widget = designer.sliders[kind][int(rng.integers(7))]
        jumps.append(timed(lambda w=widget, v=float(rng.uniform(widget.min, widget.max)): setattr(w, "value", v)))
    report(f"{CHANGES} slider changes, random slider, random value", jumps, 50)
    print(f"  charts drawn in full (background, x axis) during these: bars {designer.bar_chart.full_draws}, "
          f"sweep {designer.sweep_chart.full_draws} (once per layout)")

    field = designer.fields["joints[3].a"]
    edits = []
    for k in range(20):
        edits.append(timed(lambda v=0.0825 + 0.001 * (k % 2): setattr(field, "value", repr(v))))
        assert designer.error is None, designer.error
    report("20 DH edits (joint 4's a), arm rebuilt", edits, 200)
    mass = designer.fields["joints[6].mass"]
    edits = [timed(lambda v=0.7 + 0.01 * k: setattr(mass, "value", repr(v))) for k in range(20)]
    report("20 mass edits (link 7), arm rebuilt", edits, 200)
    invalid = [timed(lambda: setattr(mass, "value", "-1")), timed(lambda: setattr(mass, "value", "0.7"))]
    print(f"an invalid edit refused and the fix applied: {invalid[0] * 1e3:.1f} ms, {invalid[1] * 1e3:.1f} ms")
    designer.close()
    shutdown_server()
    browser()


if __name__ == "__main__":
    main()
