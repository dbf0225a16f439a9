"""Real-browser tests: headless Chromium from the system packages, driven with Playwright.

(1) The static page of ArmView.to_html draws the arm (a screenshot, checked pixel by pixel).
(2) JupyterLab on a free local port: open the designer notebook, run it, move a slider with the
keyboard, and see a torque value on the page change. Every process started here is stopped.

No browser is downloaded: Playwright's driver comes in its wheel and launches /usr/bin/chromium
(Debian's ``chromium`` package). Without it the tests are skipped, except under CI=true, where
they fail.
"""

import contextlib
import io
import os
import shutil
import signal
import socket
import subprocess
import sys
import tempfile
import time
import urllib.request
from pathlib import Path

import numpy as np
import pytest

import spacedyn as sd

ROOT = Path(__file__).resolve().parent.parent
NOTEBOOK = ROOT / "notebooks" / "08_design_your_arm.ipynb"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
# --headless is passed by Playwright; the rest keeps Chromium from calling out (no network here) and
# from using a GPU it does not have (WebGL runs on SwiftShader).
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-default-apps", "--disable-extensions", "--metrics-recording-only",
                 "--no-default-browser-check", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]


def _require_browser():
    problem = None
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        problem = "playwright is not installed (pip install playwright; no browser download is needed)"
    if problem is None and not os.path.exists(CHROMIUM):
        problem = "Chromium is not installed (apt-get install -y chromium)"
    if problem:
        if os.environ.get("CI"):
            pytest.fail(problem)
        pytest.skip(problem)


@contextlib.contextmanager
def chromium(viewport=(900, 700)):
    """A fresh headless Chromium (its own temporary profile), closed on exit whatever happens."""
    from playwright.sync_api import sync_playwright

    profile = tempfile.mkdtemp(prefix="spacedyn-chromium-")
    try:
        with sync_playwright() as p:
            context = p.chromium.launch_persistent_context(
                profile, executable_path=CHROMIUM, headless=True, args=CHROMIUM_ARGS,
                viewport={"width": viewport[0], "height": viewport[1]})
            try:
                yield context
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def _arm_pixels(png: bytes) -> tuple[int, float]:
    """(number of pixels in the joints' orange, spread of the image's grey levels)."""
    from PIL import Image

    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    orange = (r > 150) & (g > 60) & (g < 200) & (b < 110) & (r - b > 90)
    return int(orange.sum()), float(rgb.mean(axis=2).std())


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


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _children() -> dict:
    table = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            table.setdefault(int(fields[1]), []).append(int(entry.name))
    return table


def _descendants(pid: int) -> set:
    table, out, todo = _children(), set(), [pid]
    while todo:
        for child in table.get(todo.pop(), []):
            if child not in out:
                out.add(child)
                todo.append(child)
    return out


def _alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _get(url, timeout=5.0, data=None):
    request = urllib.request.Request(url, data=data, method="POST" if data is not None else "GET")
    with urllib.request.urlopen(request, timeout=timeout) as response:
        return response.status, response.read()


@pytest.fixture
def jupyterlab(tmp_path):
    """JupyterLab on a free 127.0.0.1 port serving a copy of the designer notebook; stopped afterwards,
    with its kernels and whatever they started (the kernel's meshcat server)."""
    _require_browser()
    folder = tmp_path / "notebooks"
    folder.mkdir()
    shutil.copy(NOTEBOOK, folder / NOTEBOOK.name)
    port, token = _free_port(), os.urandom(12).hex()
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(tmp_path / "config"), IPYTHONDIR=str(tmp_path / "ipython"),
               JUPYTERLAB_SETTINGS_DIR=str(tmp_path / "settings"),
               JUPYTERLAB_WORKSPACES_DIR=str(tmp_path / "workspaces"), JUPYTER_RUNTIME_DIR=str(tmp_path / "runtime"),
               PYTHONPATH=str(ROOT))
    log = open(tmp_path / "jupyterlab.log", "wb")
    server = subprocess.Popen(
        [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}", "--ServerApp.port_retries=0",
         "--ServerApp.ip=127.0.0.1", f"--IdentityProvider.token={token}", "--allow-root", f"--ServerApp.root_dir={folder}",
         "--LabApp.expose_app_in_browser=True", "--LabApp.news_url=", "--LabApp.check_for_updates_class="
         "jupyterlab.NeverCheckForUpdate"],
        stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env, start_new_session=True)
    base = f"http://127.0.0.1:{port}"
    seen = set()
    try:
        deadline = time.monotonic() + 60
        while True:
            if server.poll() is not None:
                raise RuntimeError("JupyterLab exited: " + (tmp_path / "jupyterlab.log").read_text()[-2000:])
            try:
                if _get(f"{base}/api/status?token={token}")[0] == 200:
                    break
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("JupyterLab did not answer in 60 s")
            time.sleep(0.3)
        yield {"url": f"{base}/lab/tree/{NOTEBOOK.name}?token={token}", "remember": lambda: seen.update(
            _descendants(server.pid))}
    finally:
        seen.update(_descendants(server.pid))
        with contextlib.suppress(OSError):
            _get(f"{base}/api/shutdown?token={token}", data=b"")  # stops its kernels too
        try:
            server.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGTERM)
            try:
                server.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(server.pid, signal.SIGKILL)
                server.wait()
        log.close()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(_alive(pid) for pid in seen):
            time.sleep(0.2)
        left = [pid for pid in seen if _alive(pid)]
        for pid in left:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)
        assert not left, f"processes outlived JupyterLab: {left}"


def test_the_designer_notebook_runs_in_jupyterlab_and_a_slider_changes_a_torque(jupyterlab, tmp_path):
    _require_browser()
    with chromium((1400, 1000)) as browser:
        page = browser.new_page()
        page.goto(jupyterlab["url"])
        page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')",
                               timeout=60_000)
        page.wait_for_function(
            "() => { const w = window.jupyterapp.shell.currentWidget;"
            " return w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel"
            " && w.sessionContext.session.kernel.connectionStatus === 'connected'; }", timeout=60_000)
        page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
        # the notebook's last cell has run when its output is on the page
        page.wait_for_function("() => [...document.querySelectorAll('.jp-OutputArea-output')]"
                               ".some(e => e.textContent.includes('static page: panda.html'))", timeout=120_000)
        tau = page.locator(".spacedyn-tau[data-joint='1']").first
        tau.wait_for(timeout=30_000)
        jupyterlab["remember"]()  # the kernel and its meshcat server, to check they stop with JupyterLab
        errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
        assert "Error" not in " ".join(errors.all_text_contents())
        before = tau.text_content()
        handle = page.locator(".spacedyn-q1 .noUi-handle").first
        handle.scroll_into_view_if_needed()
        handle.focus()
        for _ in range(40):
            page.keyboard.press("ArrowRight")
        page.wait_for_function("([sel, old]) => document.querySelector(sel).textContent !== old",
                               arg=[".spacedyn-tau[data-joint='1']", before], timeout=30_000)
        after = tau.text_content()
        page.screenshot(path=str(tmp_path / "jupyterlab.png"))
    assert after != before
    assert float(after) == pytest.approx(float(after))  # a number, as the designer prints it
