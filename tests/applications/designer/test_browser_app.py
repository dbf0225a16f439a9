"""The designer as an app: Voila serves app/designer.ipynb without code cells, and its sliders work.

(A module of its own: Playwright's sync API runs one browser session at a time, and the JupyterLab
tests keep theirs open for the whole module.)
"""

import statistics

from support.browser import chromium, slider_latencies, voila
from support.browser import require_browser as _require_browser

from applications.designer.test_browser_designer import BUDGET_MS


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
