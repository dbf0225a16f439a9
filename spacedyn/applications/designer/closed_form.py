"""The designer's symbolic panel: M, V, G of the current arm, derived away from the kernel's main thread.

:func:`closed_form_html` writes the closed form one entry per line, each long
entry broken over several lines (no formula wider than its panel).
:class:`BackgroundDeriver` runs :func:`spacedyn.derive` in a worker process, so a
derivation never delays a slider: a new request cancels the one in progress
(the worker process is stopped and a fresh one takes the new arm), and the result of a
cancelled request is never shown.
"""

from __future__ import annotations

import contextlib
import html
import json
import os
import subprocess
import sys
import threading

import sympy as sp

__all__ = ["BackgroundDeriver", "closed_form_html", "entry_lines"]

#: an entry's LaTeX is broken into lines of about this many characters of LaTeX source
LINE_CHARS = 90
#: the command of the worker process (reads requests on stdin, answers on stdout: see :func:`main`)
WORKER = (sys.executable, "-m", "spacedyn.applications.designer.closed_form")


def entry_lines(model, expr, width: int = LINE_CHARS) -> list:
    """The LaTeX of ``expr`` as lines of about ``width`` characters: a sum is broken between its terms
    (each line after the first starts with its sign), anything else is one line."""
    whole = model.latex(expr)
    if len(whole) <= width or not isinstance(expr, sp.Add):
        return [whole]
    lines, current = [], ""
    for k, term in enumerate(expr.as_ordered_terms()):
        text = model.latex(term)
        if k and not text.startswith("-"):
            text = "+ " + text
        if current and len(current) + len(text) > width:
            lines.append(current)
            current = text
        else:
            current = f"{current} {text}".strip()
    lines.append(current)
    return lines


def _entry(model, name: str, expr) -> str:
    lines = entry_lines(model, expr)
    body = r" \\ &\quad ".join(lines)
    return rf"$$\begin{{aligned}} {name} &= {body} \end{{aligned}}$$"


def closed_form_html(model) -> str:
    """HTML (MathJax) of M, V, G of ``model`` (a :class:`spacedyn.SymbolicModel`): M's entries on and
    below the diagonal (M is symmetric), then V and G, one entry per line, with the parameters' values."""
    n = len(model.q)
    robot = model.robot
    parts = [f"<p><b>tau = M(q) qdd + V(q, qd) + G(q) + F(qd)</b> for <b>{html.escape(robot.name)}</b>; "
             "parameters: " + (html.escape(", ".join(f"{k} = {v:g}" for k, v in robot.parameters.items()))
                               or "none") + "</p>"]
    parts.append("<p><b>M(q)</b> [kg m^2, kg m or kg], symmetric: M<sub>ji</sub> = M<sub>ij</sub></p>")
    parts += [_entry(model, f"M_{{{i + 1}{j + 1}}}", model.M[i, j]) for i in range(n) for j in range(i + 1)]
    parts.append("<p><b>V(q, qd)</b> [N m or N]: Coriolis and centrifugal</p>")
    parts += [_entry(model, f"V_{{{i + 1}}}", model.V[i]) for i in range(n)]
    parts.append("<p><b>G(q)</b> [N m or N]: gravity</p>")
    parts += [_entry(model, f"G_{{{i + 1}}}", model.G[i]) for i in range(n)]
    return "\n".join(parts)


def derive_html(mapping: dict) -> str:
    """Load the robot ``mapping`` (a robot file as a mapping), derive it and return :func:`closed_form_html`.
    What the worker process runs."""
    import warnings

    from spacedyn.algorithms.symbolic import derive
    from spacedyn.model.load import load_robot

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        robot = load_robot(mapping)
    return closed_form_html(derive(robot))


def main() -> None:  # pragma: no cover - runs in the worker process
    """The worker: read one JSON request per line on stdin ({"job", "mapping"}), answer one JSON line
    ({"job", "status", "text"}) on stdout, until stdin closes."""
    import json
    import sys
    import warnings

    warnings.simplefilter("ignore")
    out = sys.stdout
    sys.stdout = sys.stderr  # nothing but answers on the pipe
    for line in sys.stdin:
        request = json.loads(line)
        try:
            answer = {"status": "ok", "text": derive_html(request["mapping"])}
        except Exception as exc:  # noqa: BLE001 - reported to the panel, never raised in the kernel
            answer = {"status": "error", "text": f"{type(exc).__name__}: {exc}"}
        out.write(json.dumps({"job": request["job"], **answer}) + "\n")
        out.flush()


class BackgroundDeriver:
    """Derive closed forms in one worker process; ``on_result(job, status, text)`` is called (from a
    listener thread) for the latest request only. ``submit(mapping)`` returns the request's number;
    a request made while another runs stops the worker and starts a fresh one for the new arm."""

    def __init__(self, on_result):
        self.on_result = on_result
        self._lock = threading.Lock()
        self._job = 0
        self._busy = False
        self._process = None
        self._done = threading.Event()
        self._done.set()

    def _start(self) -> None:
        # A fresh interpreter (not multiprocessing): it never re-runs the user's script or notebook.
        process = subprocess.Popen(list(WORKER), stdin=subprocess.PIPE,
                                   stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True, bufsize=1,
                                   env={**os.environ, "PYTHONPATH": os.pathsep.join(p for p in sys.path if p)})
        self._process = process
        threading.Thread(target=self._listen, args=(process,), daemon=True, name="spacedyn-derive").start()

    def _listen(self, process) -> None:
        # The listener owns the worker's stdout and closes it itself: closing it from _stop while this
        # thread reads it raised "I/O operation on closed file" in this thread when an edit cancelled a job.
        with process.stdout:
            for line in process.stdout:
                answer = json.loads(line)
                with self._lock:
                    current = answer["job"] == self._job and process is self._process
                    if current:
                        self._busy = False
                if current:
                    self._answer(answer["job"], answer["status"], answer["text"])
        with self._lock:  # the worker ended: if it still owed the latest answer, say so
            owed = process is self._process and self._busy
            if owed:
                self._busy, self._process = False, None
        if owed:
            self._answer(self._job, "error", f"the derivation stopped (exit code {process.wait()})")

    def _answer(self, job, status, text) -> None:
        try:
            self.on_result(job, status, text)
        finally:
            self._done.set()

    def submit(self, mapping: dict) -> int:
        """Ask for the closed form of the robot ``mapping``; returns the request's number."""
        with self._lock:
            self._job += 1
            job = self._job
            if self._busy or self._process is None or self._process.poll() is not None:
                self._stop()
                self._start()
            self._busy = True
            self._done.clear()
            try:
                self._process.stdin.write(json.dumps({"job": job, "mapping": mapping}) + "\n")
                self._process.stdin.flush()
            except OSError:
                pass  # the worker died at once: the listener reports it
        return job

    def cancel(self) -> None:
        """Forget the request in progress (its result will not be shown) and stop the work on it."""
        with self._lock:
            self._job += 1
            if self._busy:
                self._stop()
            self._busy = False
            self._done.set()

    @property
    def busy(self) -> bool:
        return self._busy

    def wait(self, timeout: float | None = None) -> bool:
        """Block until the latest request is answered (for scripts and tests); False on timeout."""
        return self._done.wait(timeout)

    def _stop(self) -> None:
        process, self._process = self._process, None
        if process is None:
            return
        if process.poll() is None:
            process.kill()  # a derivation holds no resource worth a graceful stop
        process.wait()
        with contextlib.suppress(OSError):
            process.stdin.close()  # stdout: its listener reads it to the end (the worker is gone) and closes it

    def close(self) -> None:
        """Stop the worker process."""
        with self._lock:
            self._job += 1
            self._stop()
            self._busy = False
            self._done.set()


if __name__ == "__main__":  # pragma: no cover
    main()
