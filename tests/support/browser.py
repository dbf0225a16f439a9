"""Real-browser helpers for the tests, the designer benchmark and the screenshot of notebook 08.

Headless Chromium from the system packages (Debian's ``chromium``), driven with Playwright (its
driver comes in its wheel: no browser download). JupyterLab and Voila run on free 127.0.0.1 ports
with throw-away configuration folders, and every process they start is stopped on exit.

Run as a script: ``python tests/support/browser.py screenshot notebooks/images/designer.png`` opens the
designer app (Voila) at 1600 x 1000 and saves a picture of it for notebook 08 (``make screenshots``).
"""

from __future__ import annotations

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
import urllib.error
import urllib.request
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[2]
DESIGNER_NOTEBOOK = ROOT / "notebooks" / "08_design_your_arm.ipynb"
APP_NOTEBOOK = ROOT / "app" / "designer.ipynb"
CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
# --headless is passed by Playwright; the rest keeps Chromium from calling out (no network here) and
# from using a GPU it does not have (WebGL runs on SwiftShader).
CHROMIUM_ARGS = ["--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync",
                 "--disable-default-apps", "--disable-extensions", "--metrics-recording-only",
                 "--no-default-browser-check", "--use-angle=swiftshader", "--enable-unsafe-swiftshader"]


def browser_problem() -> str | None:
    """Why no browser test can run here, or None."""
    try:
        import playwright.sync_api  # noqa: F401
    except ImportError:
        return "playwright is not installed (pip install playwright; no browser download is needed)"
    if not os.path.exists(CHROMIUM):
        return "Chromium is not installed (apt-get install -y chromium)"
    return None


def require_browser() -> None:
    """Skip the calling test when no browser test can run here; on CI (``CI`` set) fail it instead."""
    import pytest

    problem = browser_problem()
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


def arm_pixels(png: bytes) -> tuple[int, float]:
    """(number of pixels in the joints' orange, spread of the image's grey levels)."""
    from PIL import Image

    rgb = np.asarray(Image.open(io.BytesIO(png)).convert("RGB")).astype(int)
    r, g, b = rgb[..., 0], rgb[..., 1], rgb[..., 2]
    orange = (r > 150) & (g > 60) & (g < 200) & (b < 110) & (r - b > 90)
    return int(orange.sum()), float(rgb.mean(axis=2).std())


def free_port() -> int:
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


def descendants(pid: int) -> set:
    table, out, todo = _children(), set(), [pid]
    while todo:
        for child in table.get(todo.pop(), []):
            if child not in out:
                out.add(child)
                todo.append(child)
    return out


def alive(pid: int) -> bool:
    try:
        state = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()[0]
    except OSError:
        return False
    return state != "Z"


def _get(url, timeout=5.0, data=None):
    request = urllib.request.Request(url, data=data, method="POST" if data is not None else "GET")
    with urllib.request.urlopen(request, timeout=timeout) as response:
        return response.status, response.read()


class Server:
    """A JupyterLab or Voila process; ``url`` opens the notebook; ``left`` lists the processes that
    outlived it (filled on exit)."""

    def __init__(self, url, process, log, remember):
        self.url, self.process, self.log, self.remember = url, process, log, remember
        self.left = []


@contextlib.contextmanager
def _serve(command, ready_url, url, folder, env_extra=None):
    env = dict(os.environ, JUPYTER_CONFIG_DIR=str(folder / "config"), IPYTHONDIR=str(folder / "ipython"),
               JUPYTERLAB_SETTINGS_DIR=str(folder / "settings"), JUPYTERLAB_WORKSPACES_DIR=str(folder / "workspaces"),
               JUPYTER_RUNTIME_DIR=str(folder / "runtime"), PYTHONPATH=str(ROOT), **(env_extra or {}))
    log_path = folder / "server.log"
    log = open(log_path, "wb")
    process = subprocess.Popen(command, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, env=env,
                               start_new_session=True, cwd=folder)
    seen = set()
    server = Server(url, process, log_path, lambda: seen.update(descendants(process.pid)))
    try:
        deadline = time.monotonic() + 90
        while True:
            if process.poll() is not None:
                raise RuntimeError("the server exited: " + log_path.read_text()[-2000:])
            try:
                if _get(ready_url)[0] == 200:
                    break
            except urllib.error.HTTPError:
                break  # it answers (a redirect or 404 of a ready server)
            except OSError:
                pass
            if time.monotonic() > deadline:
                raise RuntimeError("the server did not answer in 90 s")
            time.sleep(0.3)
        yield server
    finally:
        seen.update(descendants(process.pid))
        os.killpg(process.pid, signal.SIGTERM)
        try:
            process.wait(20)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGKILL)
            process.wait()
        log.close()
        deadline = time.monotonic() + 10
        while time.monotonic() < deadline and any(alive(pid) for pid in seen):
            time.sleep(0.2)
        server.left = [pid for pid in seen if alive(pid)]
        for pid in server.left:
            with contextlib.suppress(ProcessLookupError):
                os.kill(pid, signal.SIGKILL)


@contextlib.contextmanager
def jupyterlab(folder: Path, notebook: Path = DESIGNER_NOTEBOOK):
    """JupyterLab serving a copy of ``notebook`` (and the images beside it) from ``folder``."""
    root = folder / "notebooks"
    root.mkdir(parents=True, exist_ok=True)
    shutil.copy(notebook, root / notebook.name)
    if (notebook.parent / "images").is_dir():
        shutil.copytree(notebook.parent / "images", root / "images", dirs_exist_ok=True)
    port, token = free_port(), os.urandom(12).hex()
    command = [sys.executable, "-m", "jupyterlab", "--no-browser", f"--port={port}", "--ServerApp.port_retries=0",
               "--ServerApp.ip=127.0.0.1", f"--IdentityProvider.token={token}", "--allow-root",
               f"--ServerApp.root_dir={root}", "--LabApp.expose_app_in_browser=True", "--LabApp.news_url=",
               "--LabApp.check_for_updates_class=jupyterlab.NeverCheckForUpdate"]
    base = f"http://127.0.0.1:{port}"
    with _serve(command, f"{base}/api/status?token={token}", f"{base}/lab/tree/{notebook.name}?token={token}",
                folder) as server:
        yield server


@contextlib.contextmanager
def voila(folder: Path, notebook: Path = APP_NOTEBOOK):
    """Voila serving ``notebook`` as an app (no code cells)."""
    folder.mkdir(parents=True, exist_ok=True)
    port = free_port()
    command = [sys.executable, "-m", "voila", str(notebook), "--no-browser", f"--port={port}",
               "--Voila.ip=127.0.0.1", "--VoilaConfiguration.show_tracebacks=True"]
    base = f"http://127.0.0.1:{port}"
    with _serve(command, f"{base}/api/status", base + "/", folder) as server:
        yield server


def run_all_cells(page, url: str, done_text: str, timeout_ms: int = 180_000) -> None:
    """Open the notebook at ``url`` in JupyterLab, run every cell, wait for ``done_text`` in an output."""
    page.goto(url)
    page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')",
                           timeout=90_000)
    page.wait_for_function(
        "() => { const w = window.jupyterapp.shell.currentWidget;"
        " return w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel"
        " && w.sessionContext.session.kernel.connectionStatus === 'connected'; }", timeout=90_000)
    page.evaluate("() => window.jupyterapp.commands.execute('notebook:run-all-cells')")
    page.wait_for_function("(text) => [...document.querySelectorAll('.jp-OutputArea-output')]"
                           ".some(e => e.textContent.includes(text))", arg=done_text, timeout=timeout_ms)


# Times are absolute (performance.timeOrigin + now) so that the page and the meshcat frame compare.
_WATCH_TEXT = """(selector) => {
  window.__changes = [];
  const target = document.querySelector(selector);
  new MutationObserver(() => window.__changes.push(performance.timeOrigin + performance.now()))
    .observe(target, {childList: true, characterData: true, subtree: true});
}"""
#: in the meshcat frame: the times at which the scene's transforms change (checked every animation frame)
WATCH_POSE = """() => {
  window.__poses = [];
  let last = null;
  const tick = () => {
    let sum = 0;
    viewer.scene.traverse(o => { const e = o.matrixWorld.elements; sum += e[12] * 1.3 + e[13] * 1.7 + e[14] * 1.9 + e[0]; });
    if (last !== null && Math.abs(sum - last) > 1e-9) window.__poses.push(performance.timeOrigin + performance.now());
    last = sum;
    requestAnimationFrame(tick);
  };
  tick();
}"""


def slider_latencies(page, slider: str, text: str, steps: int, view_frame=None, settle_ms: int = 150):
    """Press ArrowRight ``steps`` times on the slider ``slider`` (a CSS class selector), one step at a time,
    and time each until the text at ``text`` changes (and, with ``view_frame``, the meshcat scene moves).
    Returns (text latencies [ms], pose latencies [ms] or [])."""
    handle = page.locator(f"{slider} .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    page.evaluate(_WATCH_TEXT, text)
    if view_frame is not None:
        view_frame.evaluate(WATCH_POSE)
    texts, poses = [], []
    for _ in range(steps):
        before_text = page.evaluate("() => window.__changes.length")
        before_pose = view_frame.evaluate("() => window.__poses.length") if view_frame is not None else 0
        start = page.evaluate("() => performance.timeOrigin + performance.now()")
        page.keyboard.press("ArrowRight")
        page.wait_for_function("(n) => window.__changes.length > n", arg=before_text, timeout=30_000)
        texts.append(page.evaluate("(n) => window.__changes[n]", before_text) - start)
        if view_frame is not None:
            view_frame.wait_for_function("(n) => window.__poses.length > n", arg=before_pose, timeout=30_000)
            poses.append(view_frame.evaluate("(n) => window.__poses[n]", before_pose) - start)
        page.wait_for_timeout(settle_ms)
    return texts, poses


def meshcat_frame(page):
    """The meshcat viewer's frame inside the page (the designer's 3D view), once its scene is up."""
    for _ in range(300):
        for frame in page.frames:
            if "/static/" in frame.url and frame != page.main_frame:
                try:
                    if frame.evaluate("() => typeof viewer !== 'undefined' && viewer.scene.children.length > 0"):
                        return frame
                except Exception:  # noqa: BLE001 - the frame is still loading
                    pass
        page.wait_for_timeout(100)
    raise RuntimeError("no meshcat viewer frame on the page")


def screenshot(path: Path) -> None:
    """The designer of the app (a fresh 2R arm, as notebook 08 opens it) at 1600 px wide, saved to ``path``.
    (The window is tall enough for the whole designer: what lies below a window is not drawn.)"""
    with tempfile.TemporaryDirectory() as tmp, voila(Path(tmp)) as server, chromium((1600, 2100)) as browser:
        page = browser.new_page()
        page.goto(server.url, timeout=120_000)
        page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=120_000)
        meshcat_frame(page)
        page.wait_for_function("() => !document.querySelector('.spacedyn-closed-form').textContent"
                               ".includes('deriving')", timeout=120_000)
        page.wait_for_timeout(2500)  # the scene and MathJax settle
        page.locator(".spacedyn-designer").first.screenshot(path=str(path))


if __name__ == "__main__":
    if len(sys.argv) != 3 or sys.argv[1] != "screenshot":
        sys.exit("usage: python tests/support/browser.py screenshot OUT.png")
    screenshot(Path(sys.argv[2]))
    print(f"wrote {sys.argv[2]}")
