"""Real-browser test of the static page: ArmView.to_html drawn by headless Chromium, checked pixel by
pixel. (The designer in JupyterLab and Voila: tests/test_browser_designer.py.)

No browser is downloaded: Playwright's driver comes in its wheel and launches /usr/bin/chromium
(Debian's ``chromium`` package). Without it the tests are skipped, except under CI=true, where
they fail.
"""

import os

import pytest

import spacedyn as sd
from browser import arm_pixels as _arm_pixels
from browser import browser_problem, chromium


def _require_browser():
    problem = browser_problem()
    if problem:
        if os.environ.get("CI"):
            pytest.fail(problem)
        pytest.skip(problem)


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
            page.goto(path.as_uri())
            page.wait_for_selector("canvas", timeout=30_000)
            page.wait_for_function("() => typeof viewer !== 'undefined' && viewer.scene.children.length > 0",
                                   timeout=30_000)
            page.wait_for_timeout(1500)  # let the scene commands (fetched data: URLs) land and render
            shots[name] = page.screenshot()
    for name, shot in shots.items():
        (tmp_path / f"{name}.png").write_bytes(shot)
    orange, spread = _arm_pixels(shots["arm"])
    blank_orange, blank_spread = _arm_pixels(shots["blank"])
    assert spread > 5, "the page is a uniform colour: nothing was rendered"
    assert orange > 300 and orange > 10 * blank_orange, \
        f"the arm's joints are not in the screenshot ({orange} orange pixels, {blank_orange} without the arm)"
