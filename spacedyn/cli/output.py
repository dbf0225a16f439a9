"""What the command line says: the one-line error, user text cut to a bounded length, progress on stderr,
warnings and notes, numbers and tables as printed.

Every command reports a mistake by raising :class:`UserError`; :func:`spacedyn.cli.app.main` prints it as
one line (``spacedyn: ...``, through :func:`clip_message`) with exit code 1. This module imports no other
module of the command line.
"""

from __future__ import annotations

import math
import os
import re
import sys
import threading
import time

PROG = "spacedyn"
#: user text (a value, a cell, a column name) echoed in a message is cut to this many characters
ECHO_LIMIT = 60
#: a path in a message is shown whole up to this many characters, else its start and its end
PATH_ECHO_LIMIT = 160
#: longest message printed [characters]
MESSAGE_LIMIT = 2000


class UserError(Exception):
    """A mistake on the command line or in an input file: printed as one line, exit code 1."""


# ------------------------------------------------------------------------------------------------
# User text in messages
# ------------------------------------------------------------------------------------------------

def clip(text, limit: int = ECHO_LIMIT) -> str:
    """``text`` cut to ``limit`` characters with an ellipsis (user text echoed in a message)."""
    text = str(text)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def quoted(text, limit: int = ECHO_LIMIT) -> str:
    """``repr(text)``, cut to ``limit`` characters with an ellipsis and the full length."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return f"{clip(text, limit)!r} ({len(text):,} characters)"


def shown_path(path) -> str:
    """A path for a message: whole up to PATH_ECHO_LIMIT characters, else its start and its end."""
    text = str(path)
    if len(text) <= PATH_ECHO_LIMIT:
        return text
    tail = PATH_ECHO_LIMIT // 3
    return f"{text[:PATH_ECHO_LIMIT - tail - 3]}...{text[-tail:]}"


def clip_message(message) -> str:
    """The last guard before a message is printed: one line, no quoted text or word of unbounded length."""
    message = " ".join(str(message).split("\n"))
    message = re.sub(r"'([^'\n]{%d,})'" % (ECHO_LIMIT + 20,), lambda m: quoted(m.group(1)), message)
    message = re.sub(r"\S{%d,}" % (PATH_ECHO_LIMIT + 1,), lambda m: shown_path(m.group(0)), message)
    return message if len(message) <= MESSAGE_LIMIT else message[:MESSAGE_LIMIT - 3] + "..."


def relabel(exc: Exception, path) -> UserError:
    """An InputFileError/OutputFileError (whose message starts with the path) as a UserError, with a long
    path shortened."""
    text, label = str(exc), str(path)
    if text.startswith(label):
        text = shown_path(label) + text[len(label):]
    return UserError(text)


def warn(text: str) -> None:
    """``spacedyn: warning: TEXT`` on stderr (the caller bounds TEXT, e.g. with :func:`clip_message`)."""
    print(f"{PROG}: warning: {text}", file=sys.stderr)


def note(text: str) -> None:
    """``spacedyn: TEXT`` on stderr: what was done besides the output (a file written, a rate computed)."""
    print(f"{PROG}: {text}", file=sys.stderr)


def print_warnings(caught) -> None:
    """The UserWarnings recorded by ``warnings.catch_warnings(record=True)``, one bounded stderr line each."""
    for w in caught:
        if issubclass(w.category, UserWarning):
            warn(clip_message(str(w.message)))


# ------------------------------------------------------------------------------------------------
# Numbers and tables
# ------------------------------------------------------------------------------------------------

def fmt(x: float, width: int = 0) -> str:
    """A number as printed in tables and messages: 6 significant digits, no negative zero."""
    text = f"{x + 0.0:.6g}"
    return text.rjust(width) if width else text


def text_table(header, rows) -> str:
    """A plain-text table: left-aligned columns two spaces apart, a rule of dashes under the header."""
    widths = [max(len(str(r[k])) for r in [header] + rows) for k in range(len(header))]

    def line(cells):
        """One row of the table, padded to the column widths."""
        return "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()

    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def joint_unit(robot, i: int) -> str:
    """The unit of joint ``i``'s (from 0) torque or force: N m (revolute) or N (prismatic)."""
    return "N m" if robot.joint_types[i] == "revolute" else "N"


# ------------------------------------------------------------------------------------------------
# Progress on stderr
# ------------------------------------------------------------------------------------------------

def progress_delay() -> float:
    """SPACEDYN_PROGRESS_DELAY in seconds: 0 shows every step, inf never; anything invalid means 1."""
    text = os.environ.get("SPACEDYN_PROGRESS_DELAY")
    if text is None:
        return 1.0
    try:
        value = float(text)
    except ValueError:
        return 1.0
    return value if value >= 0 else 1.0  # NaN and negative values are invalid


class Progress:
    """Say on stderr what is running if it takes more than ``delay`` seconds, then how long it took.

    ``delay`` defaults to SPACEDYN_PROGRESS_DELAY (1 s): 0 shows every step, ``inf`` (or any delay
    beyond what a timer can wait) never shows one; NaN, a negative or unreadable value means 1 s.
    """

    def __init__(self, message: str, delay: float | None = None, stream=None):
        self.message = message
        if delay is None:  # SPACEDYN_PROGRESS_DELAY=0 shows every step (the tests use it)
            delay = progress_delay()
        try:
            delay = float(delay)
        except (TypeError, ValueError):
            delay = 1.0
        self.delay = 1.0 if math.isnan(delay) or delay < 0 else delay
        self.stream = stream or sys.stderr
        self.shown = False
        self._lock = threading.Lock()
        self._timer = None
        self._active = False

    def _show(self):
        with self._lock:
            if self._active and not self.shown:
                self.shown = True
                try:
                    print(f"{PROG}: {self.message} ...", file=self.stream, flush=True)
                except (OSError, ValueError):  # stderr closed: nothing to say it on
                    pass

    def __enter__(self):
        self.start = time.perf_counter()
        self._active = True
        if self.delay <= 0:
            self._show()
        elif self.delay < min(threading.TIMEOUT_MAX, 1e7):  # inf (or ~4 months): never shown
            self._timer = threading.Timer(self.delay, self._show)
            self._timer.daemon = True
            self._timer.start()
        return self

    def __exit__(self, kind, value, tb):
        with self._lock:
            self._active = False
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
        if self.shown and kind is None:
            try:
                print(f"{PROG}: {self.message}: done in {time.perf_counter() - self.start:.1f} s",
                      file=self.stream, flush=True)
            except (OSError, ValueError):
                pass
        return False
