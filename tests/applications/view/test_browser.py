"""Real-browser test of the static page: ArmView.to_html drawn by headless Chromium, checked pixel by
pixel. (The designer in JupyterLab and Voila: tests/test_browser_designer.py.)

No browser is downloaded: Playwright's driver comes in its wheel and launches /usr/bin/chromium
(Debian's ``chromium`` package). Without it the tests are skipped, except under CI=true, where
they fail.
"""

import io

import numpy as np
from support.browser import arm_pixels as _arm_pixels
from support.browser import chromium
from support.browser import require_browser as _require_browser

import spacedyn as sd


def _load(page, url):
    page.goto(url)
    page.wait_for_selector("canvas", timeout=30_000)
    page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene.children.length > 0",
                           timeout=30_000)
    page.wait_for_timeout(1500)  # let the scene commands (fetched data: URLs) land and render


def _rgb(png: bytes) -> np.ndarray:
    from PIL import Image

    return np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)


def _orange_box(rgb) -> tuple[float, float]:
    """Width and height of the box around the joints' orange and the payload's gold, as fractions of the image."""
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    ys, xs = np.nonzero((r > 150) & (g > 60) & (g < 200) & (b < 110) & (r - b > 90))
    if len(xs) == 0:
        return 0.0, 0.0
    return (xs.max() - xs.min()) / rgb.shape[1], (ys.max() - ys.min()) / rgb.shape[0]


def _floor_pixels(rgb) -> int:
    """Pixels of the bottom sixth of the image that are well darker than their row's background (floor lines)."""
    strip = rgb[-rgb.shape[0] // 6:].mean(axis=2)
    return int((strip < np.median(strip, axis=1, keepdims=True) - 25).sum())


def test_the_static_page_draws_the_arm(tmp_path):
    _require_browser()
    from spacedyn.view import ArmView

    robot = sd.load_robot("panda")
    arm = ArmView(robot, [0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.6], server=False, payload=1.0).to_html(tmp_path / "arm.html")
    empty = ArmView(robot, server=False)
    empty.root.delete()  # the same page without the arm: the reference for "blank"
    blank = empty.to_html(tmp_path / "blank.html")
    shots = {}
    with chromium((640, 480)) as browser:
        page = browser.new_page()
        for name, path in (("arm", arm), ("blank", blank)):
            _load(page, path.as_uri())
            shots[name] = page.screenshot()
    for name, shot in shots.items():
        (tmp_path / f"{name}.png").write_bytes(shot)
    orange, spread = _arm_pixels(shots["arm"])
    blank_orange, blank_spread = _arm_pixels(shots["blank"])
    assert spread > 5, "the page is a uniform colour: nothing was rendered"
    assert orange > 300 and orange > 10 * blank_orange, \
        f"the arm's joints are not in the screenshot ({orange} orange pixels, {blank_orange} without the arm)"


def test_the_camera_fits_the_arm_face_on_for_a_planar_one_and_no_floor_in_orbit(tmp_path):
    """At 800 x 600: the arm is large, a planar arm is seen face-on (both links long, not a line), the floor
    is drawn under gravity and not in orbit, the spacecraft shows, and the canvas fills the page."""
    _require_browser()
    from spacedyn.view import ArmView

    views = {"planar_2r": ArmView(sd.load_robot("planar_2r"), [0.5, 0.8], server=False, payload=1.0),
             "panda": ArmView(sd.load_robot("panda"), [0.3, -0.5, 0.2, -1.8, 0.1, 1.5, 0.6], server=False),
             "canadarm2_on_spacecraft": ArmView(sd.load_robot("canadarm2_on_spacecraft"),
                                                np.radians([0, 0, -20, 110, -90, 0, 0]), server=False)}
    shots, canvas = {}, {}
    with chromium((800, 600)) as browser:
        page = browser.new_page()
        for name, view in views.items():
            _load(page, view.to_html(tmp_path / f"{name}.html").as_uri())
            canvas[name] = page.evaluate("() => { const c = document.querySelector('canvas');"
                                         " return [c.clientWidth, c.clientHeight]; }")
            # the orbit centre is the origin, and fit's "target" resets it after a pan
            target = page.evaluate("() => { const before = viewer.controls.target.toArray();"
                                   " viewer.controls.target.set(1, 2, 3); viewer.handle_command({type: 'set_property',"
                                   " path: '/Cameras/default', property: 'target', value: [0, 0, 0]});"
                                   " return [before, viewer.controls.target.toArray()]; }")
            assert target == [[0, 0, 0], [0, 0, 0]], target
            shots[name] = _rgb(page.screenshot(path=str(tmp_path / f"{name}.png")))
    for name, rgb in shots.items():
        assert canvas[name][0] >= 600 and canvas[name][1] >= 450, (name, canvas[name])
        assert rgb.mean(axis=2).std() > 5, f"{name}: nothing was rendered"
        width, height = _orange_box(rgb)
        assert max(width, height) > 0.4 and width * height > 0.1, \
            f"{name}: the arm's joints span only {width:.0%} x {height:.0%} of the view"
    width, height = _orange_box(shots["planar_2r"])
    assert width > 0.3 and height > 0.4, f"the planar arm is not face-on: {width:.0%} x {height:.0%}"
    assert views["planar_2r"].floor and views["panda"].floor and not views["canadarm2_on_spacecraft"].floor
    assert _floor_pixels(shots["panda"]) > 300, "no floor under the Panda"
    assert _floor_pixels(shots["canadarm2_on_spacecraft"]) < 20, "a floor in orbit"
    r, g, b = (shots["canadarm2_on_spacecraft"][..., k] for k in range(3))
    assert ((b > r + 40) & (b > 90) & (r < 110)).sum() > 2000, "the spacecraft does not show"


def test_the_notebook_view_is_large_and_its_animation_has_controls(tmp_path):
    """The iframe of jupyter_cell (notebook 09's live view, from the kernel's meshcat server) in a
    1000 px wide page: its canvas is at least 600 x 450 px, not blank, and the controls panel with the
    animation's play and pause is open."""
    _require_browser()
    from spacedyn.view import ArmView

    robot = sd.load_robot("canadarm2_on_spacecraft")
    view = ArmView(robot)  # the process's live meshcat server
    q = np.linspace(np.zeros(7), np.radians([60, 0, -75, 60, 15, 0, 0]), 11)
    view.animate(np.linspace(0, 2, 11), q, loop=True)
    cell = tmp_path / "cell.html"
    cell.write_text(f"<!DOCTYPE html><html><body style='margin: 0'>{view.jupyter_cell(controls=True).data}</body></html>")
    with chromium((1000, 700)) as browser:
        page = browser.new_page()
        page.goto(cell.as_uri())
        frame = page.frame_locator("iframe")
        frame.locator("canvas").wait_for(timeout=30_000)
        inner = page.frames[1]
        inner.wait_for_function("() => viewer.animator.actions.length > 0", timeout=30_000)
        inner.wait_for_timeout(1000)
        size = inner.evaluate("() => { const c = document.querySelector('canvas'); return [c.clientWidth, c.clientHeight]; }")
        controls = inner.evaluate("() => [viewer.gui.closed, [...document.querySelectorAll('.property-name')]"
                                  ".map(e => e.textContent)]")
        looping = inner.evaluate("() => viewer.animator.actions.every(a => a.repetitions >= 1000)")
        rgb = _rgb(page.screenshot(path=str(tmp_path / "cell.png")))
    view.close()
    assert size[0] >= 600 and size[1] >= 450, size
    assert rgb.mean(axis=2).std() > 5 and _orange_box(rgb)[1] > 0.2, "the live view is blank"
    assert controls[0] is False and {"play", "pause", "reset"} <= set(controls[1]), controls
    assert looping
