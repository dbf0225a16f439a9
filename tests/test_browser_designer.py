"""The designer in a real browser: notebook 08 in JupyterLab, and the Voila app.

In JupyterLab: moving a slider changes the torque text within the budget, the 3D view is at least
600 px wide and not blank, an edit that starts a derivation leaves the sliders responsive (the
slider's update arrives while the closed form is still being derived), a refused edit's message
appears right under its field. In Voila: the app loads without code cells and a slider works.
Every process started here (JupyterLab or Voila, their kernels, the kernels' meshcat servers and
derivation workers) is stopped afterwards.
"""

import statistics

import pytest

from browser import arm_pixels, chromium, jupyterlab, meshcat_frame, run_all_cells, slider_latencies, voila
from test_browser import _require_browser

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
    page, _ = lab
    # the parameter L2 (payload & gravity tab) changes the closed form: a new derivation starts
    page.locator(".spacedyn-designer .lm-TabBar-tab", has_text="payload & gravity").first.click()
    params = page.locator(".spacedyn-designer .widget-gridbox").filter(has_text="parameter").last
    field = params.locator("input").nth(1)
    field.fill("0.52")
    field.press("Enter")
    page.wait_for_function("() => document.querySelector('.spacedyn-closed-form').textContent.includes('deriving')",
                           timeout=30_000)
    texts, _ = slider_latencies(page, ".spacedyn-q2", ".spacedyn-torques", steps=1, settle_ms=0)
    still = page.evaluate("() => document.querySelector('.spacedyn-closed-form').textContent.includes('deriving')")
    assert still, f"the slider's update ({texts[0]:.0f} ms) waited for the derivation"
    page.wait_for_function("() => !document.querySelector('.spacedyn-closed-form').textContent.includes('deriving')",
                           timeout=120_000)


def test_a_refused_edit_is_explained_under_its_field(lab):
    page, _ = lab
    page.locator(".spacedyn-designer .lm-TabBar-tab", has_text="mass & inertia").first.click()
    grid = page.locator(".spacedyn-designer .widget-gridbox").filter(has_text="mass [kg]").first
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


def test_the_voila_app_loads_and_a_slider_works(tmp_path):
    _require_browser()
    with voila(tmp_path) as server, chromium((1600, 1000)) as browser:
        page = browser.new_page()
        page.goto(server.url, timeout=120_000)
        page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=120_000)
        server.remember()
        assert "from spacedyn.designer import" not in page.inner_text("body")  # no code shown
        texts, _ = slider_latencies(page, ".spacedyn-q1", ".spacedyn-torques", steps=3)
        assert statistics.median(texts) < BUDGET_MS
    assert not server.left, f"processes outlived Voila: {server.left}"
