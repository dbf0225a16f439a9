"""The designer in a real browser: notebook 08 in JupyterLab, and the Voila app.

In JupyterLab: moving a slider changes the torque text within the budget, the 3D view is at least
600 px wide and not blank, an edit that starts a derivation leaves the sliders responsive (the
slider's update arrives while the closed form is still being derived), a refused edit's message
appears right under its field (the Voila app: tests/test_browser_app.py). Every process started
here (JupyterLab, its kernel, the kernels' meshcat servers and
derivation workers) is stopped afterwards.
"""

import statistics

import pytest
from support.browser import arm_pixels, chromium, jupyterlab, meshcat_frame, run_all_cells, slider_latencies
from support.browser import require_browser as _require_browser

#: a slider step to the torque text, median, in a browser on the 2-core CI machine [ms]; the goal is 50
BUDGET_MS = 400


@pytest.fixture(scope="module")
def lab(tmp_path_factory):
    _require_browser()
    folder = tmp_path_factory.mktemp("lab")
    with jupyterlab(folder) as server, chromium((1600, 1000)) as browser:
        page = browser.new_page()
        run_all_cells(page, server.url, "static page: panda.html")
        page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=30_000)
        server.remember()
        yield page, folder
    assert not server.left, f"processes outlived JupyterLab: {server.left}"


def test_no_cell_failed(lab):
    page, _ = lab
    errors = page.locator(".jp-OutputArea-output[data-mime-type='application/vnd.jupyter.stderr']")
    assert "Error" not in " ".join(errors.all_text_contents())


def test_a_slider_changes_the_torque_text_within_the_budget(lab):
    page, _ = lab
    texts, _ = slider_latencies(page, ".spacedyn-q1", ".spacedyn-torques", steps=8)
    assert statistics.median(texts) < BUDGET_MS, f"slider to torque text: {texts} ms"
    value = page.locator(".spacedyn-tau[data-joint='1']").first.text_content()
    assert float(value) == pytest.approx(float(value))


def test_the_3d_view_is_large_and_not_blank(lab):
    page, folder = lab
    frame = meshcat_frame(page)
    element = frame.frame_element()
    box = element.bounding_box()
    assert box["width"] >= 600 and box["height"] >= 450, box
    element.scroll_into_view_if_needed()
    page.wait_for_timeout(1000)
    shot = element.screenshot()
    (folder / "view.png").write_bytes(shot)
    orange, spread = arm_pixels(shot)
    assert spread > 5 and orange > 200, f"the arm is not visible in the 3D view ({orange} orange pixels)"


def test_a_derivation_does_not_hold_the_sliders(lab):
    """An edit starts a derivation ("deriving ..."); a slider step right after must update the torques
    before the closed form arrives (a derivation in the kernel's thread would make it wait)."""
    page, _ = lab
    page.evaluate("""() => { window.__arrived = [];
      const panel = document.querySelector('.spacedyn-closed-form');
      let deriving = panel.textContent.includes('deriving');
      new MutationObserver(() => { const now = panel.textContent.includes('deriving');
        if (deriving && !now) window.__arrived.push(performance.timeOrigin + performance.now());
        deriving = now; })
        .observe(panel, {childList: true, subtree: true, characterData: true}); }""")
    page.locator(".spacedyn-designer .lm-TabBar-tab", has_text="payload & gravity").first.click()
    params = page.locator(".spacedyn-designer .widget-gridbox").filter(has_text="parameter").last
    field = params.locator("input").nth(1).element_handle()
    handle = page.locator(".spacedyn-q2 .noUi-handle").first
    handle.scroll_into_view_if_needed()
    page.evaluate(_WATCH_TORQUES)
    outcomes = []
    for value in ("0.52", "0.53", "0.54"):  # each a new arm: a new derivation
        arrived, moved = page.evaluate("() => [window.__arrived.length, window.__torques.length]")
        handle.focus()
        # the edit (committed as Enter would), then at once a slider step, the focus staying on the slider
        field.evaluate("(input, v) => { input.value = v; input.dispatchEvent(new Event('change', {bubbles: true})); }",
                       value)
        page.keyboard.press("ArrowRight")
        page.wait_for_function("([a, m]) => window.__arrived.length > a && window.__torques.length > m",
                               arg=[arrived, moved], timeout=120_000)
        outcomes.append(page.evaluate("([a, m]) => window.__arrived[a] - window.__torques[window.__torques.length - 1]",
                                      [arrived, moved]))
    # a derivation in the kernel's own thread would make the slider step wait for it (all < 0)
    assert min(outcomes) > 0, f"closed form arrived {outcomes} ms after the slider's update: it held the slider"


_WATCH_TORQUES = """() => { window.__torques = [];
  new MutationObserver(() => window.__torques.push(performance.timeOrigin + performance.now()))
    .observe(document.querySelector('.spacedyn-torques'), {childList: true, subtree: true, characterData: true}); }"""


def test_a_refused_edit_is_explained_under_its_field(lab):
    page, _ = lab
    page.locator(".spacedyn-designer .lm-TabBar-tab", has_text="mass & inertia").first.click()
    grid = page.locator(".spacedyn-designer .widget-gridbox").filter(has_text="com x").first
    field = grid.locator("input").first  # link 1's mass
    field.fill("-2")
    field.press("Enter")
    error = page.locator(".spacedyn-error", has_text="link 1: mass must be >= 0 kg (got -2)").first
    error.wait_for(timeout=30_000)
    below = error.bounding_box()["y"] - field.bounding_box()["y"]
    assert 0 < below < 250, f"the message is {below} px from the field"
    field.fill("m1")
    field.press("Enter")
    error.wait_for(state="hidden", timeout=30_000)
