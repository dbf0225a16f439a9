"""The arm designer's responsiveness in a real browser: JupyterLab's notebook 08 against the Voila app.

Headless Chromium (Playwright, tests/support/browser.py) opens, in one browser, the Voila app
(app/designer.ipynb) and JupyterLab on a copy of notebook 08 with only its designer cell run (the
same 2R arm as the app). A slider step is ArrowRight pressed on the q1 slider's handle, as a user
steps it; its latency runs from the key press to the change of the torque text in the page (a
MutationObserver on the torque table). The two pages are measured in alternating rounds, so that
the load of a shared machine falls on both alike. Goal: JupyterLab under 50 ms median.

Each step is also split where the time goes, from the page's WebSocket traffic (timestamps taken in
the page, on the same clock): key press -> the slider's comm message sent to the kernel ("send"),
-> the message updating the torque text received from the kernel ("kernel", which includes the
network), -> the text changed in the page ("render"); and the number of kernel messages per step.

Run: ``.venv/bin/python benchmarks/bench_designer_browser.py [--steps 20] [--rounds 3] [--all-cells]
[--compare ../other-checkout]`` (``--all-cells``: run every cell of notebook 08 first, as
tests/applications/designer does; the arm is then the 3-joint one the notebook ends with;
``--compare``: also serve the app and notebook 08 from another checkout, say the main branch, and
measure them in the same rounds: a before/after on the same load). Timings are printed, never asserted.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib.util
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))

from support.browser import (  # noqa: E402
    WATCH_POSE,
    browser_problem,
    chromium,
    meshcat_frame,
    run_all_cells,
    voila,
)

GOAL_MS = 50
TORQUES = ".spacedyn-torques"
SLIDER = ".spacedyn-q1"

# Installed before any page script: every WebSocket of the page (the kernel's, meshcat's) records what it
# sends and receives, with the page's clock, before the page's own handlers see it.
_RECORD_SOCKETS = """(() => {
  const now = () => performance.timeOrigin + performance.now();
  const text = (data) => typeof data === 'string' ? data
      : data instanceof ArrayBuffer ? new TextDecoder('utf-8', {fatal: false}).decode(data) : '';
  const kind = (s) => { const m = s.match(/"msg_type":\\s*"(\\w+)"/); return m ? m[1] : '?'; };
  const what = (s) => { const m = s.match(/"(?:method|execution_state)":\\s*"(\\w+)"(?:,\\s*"state":\\s*\\{"(\\w+)")?/);
                         return m ? m.slice(1).filter(x => x).join(' ') : ''; };
  window.__sockets = [];
  const Native = window.WebSocket;
  class Recorded extends Native {
    constructor(...args) {
      super(...args);
      const url = String(args[0]);
      this.addEventListener('message', (e) => {
        const s = text(e.data);
        window.__sockets.push({t: now(), dir: 'in', url, type: kind(s), what: what(s), torque: s.includes('spacedyn-tau'),
                               size: s.length || (e.data.size || 0)});
      });
    }
    send(data) {
      const s = text(data);
      window.__sockets.push({t: now(), dir: 'out', url: this.url, type: kind(s), what: what(s), torque: false, size: s.length});
      return super.send(data);
    }
  }
  window.WebSocket = Recorded;
})();"""

# The torque text's changes, timed by a MutationObserver; a wait for the next change is a promise it resolves
# (Playwright's wait_for_function would poll on every animation frame, making the page draw frames it
# otherwise would not: in JupyterLab that alone slowed each step).
_WATCH = """(selector) => {
  window.__changes = [];
  window.__waiting = [];
  new MutationObserver(() => { window.__changes.push(performance.timeOrigin + performance.now());
                               window.__waiting.splice(0).forEach(resolve => resolve()); })
    .observe(document.querySelector(selector), {childList: true, characterData: true, subtree: true});
}"""
_NEXT_CHANGE = """(n) => window.__changes.length > n || new Promise(resolve => window.__waiting.push(resolve))"""


def _kernel_socket(url: str) -> bool:
    return "/api/kernels/" in url and "/channels" in url


def step_latencies(page, steps: int, settle_ms: int = 300, raf_wait: bool = False) -> list[dict]:
    """Press ArrowRight ``steps`` times on the q1 slider; per step: total, send, kernel, render [ms], the
    number of kernel messages received until the next step, and "view": the time until the 3D scene moved.
    ``raf_wait``: wait with Playwright's wait_for_function (polling on every animation frame) instead."""
    page.bring_to_front()
    frame = meshcat_frame(page)
    frame.evaluate(WATCH_POSE)
    handle = page.locator(f"{SLIDER} .noUi-handle").first
    handle.scroll_into_view_if_needed()
    handle.focus()
    page.evaluate(_WATCH, TORQUES)
    page.wait_for_timeout(300)
    out = []
    for _ in range(steps):
        seen_changes, seen_msgs = page.evaluate("() => [window.__changes.length, window.__sockets.length]")
        seen_poses = frame.evaluate("() => window.__poses.length")
        start = page.evaluate("() => performance.timeOrigin + performance.now()")
        page.keyboard.press("ArrowRight")
        if raf_wait:
            page.wait_for_function("(n) => window.__changes.length > n", arg=seen_changes, timeout=30_000)
        else:
            page.evaluate(_NEXT_CHANGE, seen_changes)
        page.wait_for_timeout(settle_ms)
        changed = page.evaluate("(n) => window.__changes[n]", seen_changes)
        moved = frame.evaluate("(n) => window.__poses[n]", seen_poses)
        msgs = [m for m in page.evaluate("(n) => window.__sockets.slice(n)", seen_msgs) if _kernel_socket(m["url"])]
        sent = next((m["t"] for m in msgs if m["dir"] == "out" and m["type"] == "comm_msg"), None)
        torque = next((m["t"] for m in msgs if m["dir"] == "in" and m["torque"]), None)
        received = [m for m in msgs if m["dir"] == "in"]
        out.append({"total": changed - start, "view": None if moved is None else moved - start,
                    "send": None if sent is None else sent - start,
                    "kernel": None if sent is None or torque is None else torque - sent,
                    "render": None if torque is None else changed - torque,
                    "messages": len(received),
                    "types": sorted({m["type"] for m in received}),
                    "bytes": sum(m["size"] for m in received),
                    "timeline": [(round(m["t"] - start, 1), m["dir"], m["type"], m["what"], m["size"]) for m in msgs]})
    return out


def open_app(browser, server):
    page = browser.new_page()
    page.add_init_script(_RECORD_SOCKETS)
    page.goto(server.url, timeout=120_000)
    page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=120_000)
    meshcat_frame(page)
    return page


def open_lab(browser, server, all_cells: bool):
    page = browser.new_page()
    page.add_init_script(_RECORD_SOCKETS)
    if all_cells:
        run_all_cells(page, server.url, "static page: panda.html")
    else:
        page.goto(server.url)
        page.wait_for_function("() => window.jupyterapp && document.querySelector('.jp-Notebook .jp-Cell')",
                               timeout=90_000)
        page.wait_for_function(
            "() => { const w = window.jupyterapp.shell.currentWidget;"
            " return w && w.sessionContext && w.sessionContext.session && w.sessionContext.session.kernel"
            " && w.sessionContext.session.kernel.connectionStatus === 'connected'; }", timeout=90_000)
        # run the designer cell only (the first code cell that builds an ArmDesigner)
        page.evaluate("""async () => {
          const panel = window.jupyterapp.shell.currentWidget;
          const cells = panel.content.widgets;
          const index = cells.findIndex(c => c.model.type === 'code'
                                              && c.model.sharedModel.getSource().includes('ArmDesigner('));
          panel.content.activeCellIndex = index;
          await window.jupyterapp.commands.execute('notebook:run-cell');
        }""")
    page.locator(".spacedyn-tau[data-joint='1']").first.wait_for(timeout=120_000)
    meshcat_frame(page)
    return page


def summary(label: str, steps: list[dict], width: int = 12) -> float:
    def med(key):
        values = [s[key] for s in steps if s[key] is not None]
        return statistics.median(values) if values else float("nan")

    totals = [s["total"] for s in steps]
    median = statistics.median(totals)
    types = sorted({t for s in steps for t in s["types"]})
    print(f"{label:<{width}} median {median:6.1f} ms  worst {max(totals):6.1f} ms  (3D view moved: {med('view'):5.1f})"
          f"   split (medians): send {med('send'):5.1f}"
          f"  kernel {med('kernel'):5.1f}  render {med('render'):5.1f} ms;  kernel messages per step "
          f"{statistics.median(s['messages'] for s in steps):g} ({statistics.median(s['bytes'] for s in steps) / 1e3:.0f} kB: "
          f"{', '.join(types)})")
    return median


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=20, help="slider steps per round and page")
    parser.add_argument("--rounds", type=int, default=3, help="alternating rounds (app, JupyterLab)")
    parser.add_argument("--all-cells", action="store_true", help="run every cell of notebook 08, not only the designer's")
    parser.add_argument("--raf-wait", action="store_true",
                        help="also measure with a wait polling every animation frame (as tests/support/browser.py did)")
    parser.add_argument("--compare", type=Path, help="another checkout whose app and notebook 08 are measured too")
    parser.add_argument("--json", type=Path, help="also write every step's numbers to this file")
    args = parser.parse_args()
    problem = browser_problem()
    if problem:
        sys.exit(f"not measured: {problem}")
    checkouts = {"": sys.modules[voila.__module__]}
    if args.compare:
        spec = importlib.util.spec_from_file_location("compared_browser", args.compare / "tests/support/browser.py")
        checkouts[f" ({args.compare.name})"] = importlib.util.module_from_spec(spec)
        spec.loader.exec_module(checkouts[f" ({args.compare.name})"])
    waits = ["", " raf-wait"] if args.raf_wait else [""]
    names = [f"{kind}{suffix}{wait}" for suffix in checkouts for wait in waits for kind in ("app", "lab")]
    results = {name: [] for name in names}
    width = max(len(name) for name in names) + 9
    with tempfile.TemporaryDirectory() as tmp, contextlib.ExitStack() as stack:
        tmp = Path(tmp)
        start = time.perf_counter()
        servers = {}
        for k, (suffix, module) in enumerate(checkouts.items()):
            servers["app" + suffix] = stack.enter_context(module.voila(tmp / f"voila{k}"))
            servers["lab" + suffix] = stack.enter_context(module.jupyterlab(tmp / f"lab{k}"))
            for wait in waits[1:]:
                servers[f"app{suffix}{wait}"], servers[f"lab{suffix}{wait}"] = servers["app" + suffix], servers["lab" + suffix]
        browser = stack.enter_context(chromium((1600, 1000)))
        pages = {}
        for name in names:
            base = name.removesuffix(" raf-wait")
            if base not in pages:
                pages[base] = (open_app(browser, servers[base]) if name.startswith("app")
                               else open_lab(browser, servers[base], args.all_cells))
            pages[name] = pages[base]
        pages[names[0]].wait_for_timeout(3000)  # the closed forms derived in the background have arrived
        print(f"servers up, {len(set(pages.values()))} designers shown in {time.perf_counter() - start:.0f} s; "
              f"{args.rounds} rounds of {args.steps} steps of q1 each")
        for k in range(args.rounds):
            for name in names:
                steps = step_latencies(pages[name], args.steps, raf_wait=name.endswith("raf-wait"))
                results[name] += steps
                summary(f"round {k + 1} {name}", steps, width)
    print(f"over all {args.rounds * args.steps} steps each (goal: JupyterLab under {GOAL_MS} ms median):")
    medians = {name: summary(name, results[name], width) for name in names}
    for suffix in (f"{suffix}{wait}" for suffix in checkouts for wait in waits):
        lab = medians["lab" + suffix]
        print(f"JupyterLab / app{suffix}: {lab / medians['app' + suffix]:.2f}; JupyterLab median "
              f"{'under' if lab < GOAL_MS else 'over'} {GOAL_MS} ms")
    if args.json:
        args.json.write_text(json.dumps(results, indent=1))


if __name__ == "__main__":
    main()
