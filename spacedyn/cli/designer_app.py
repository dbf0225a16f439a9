"""``spacedyn app``: the arm designer as an app in the browser (Voila serves its notebook without code cells).

    spacedyn app                  # http://127.0.0.1:8866, opens the browser
    spacedyn app --port 9000 --no-browser

The notebook ships inside the package (``spacedyn/app/designer.ipynb``), so the command works wherever
spacedyn is installed with the notebooks extra; the server listens on this machine only (127.0.0.1).
"""

from __future__ import annotations

import importlib.util
import subprocess
import sys

from spacedyn.cli.options import FORMATTER
from spacedyn.cli.output import UserError
from spacedyn.core.resources import designer_app

DEFAULT_PORT = 8866


def voila_command(port: int, open_browser: bool) -> list:
    """The command that serves the designer app on 127.0.0.1:``port`` with this Python's Voila."""
    command = [sys.executable, "-m", "voila", str(designer_app()), "--Voila.ip=127.0.0.1", f"--port={port}"]
    return command if open_browser else command + ["--no-browser"]


def cmd_app(args) -> int:
    """``spacedyn app [--port PORT] [--no-browser]``: run Voila on the designer until it is stopped (Ctrl-C)."""
    if not 1 <= args.port <= 65535:
        raise UserError(f"--port: must be a TCP port from 1 to 65535, got {args.port}")
    if importlib.util.find_spec("voila") is None or importlib.util.find_spec("ipywidgets") is None:
        raise UserError("the designer app needs Voila and ipywidgets: pip install 'spacedyn[notebooks]'")
    if not designer_app().is_file():
        raise UserError(f"the designer app's notebook is missing ({designer_app()}): reinstall spacedyn")
    print(f"spacedyn app: the arm designer at http://127.0.0.1:{args.port}/ (Ctrl-C stops it)", flush=True)
    try:
        return subprocess.call(voila_command(args.port, not args.no_browser))
    except KeyboardInterrupt:
        return 0


def register(sub) -> None:
    """Add ``app`` to the command line's subparsers."""
    p = sub.add_parser("app", formatter_class=FORMATTER, help="the arm designer as an app in the browser (Voila)",
                       description="Serve the interactive arm designer (DH table, masses, drives, payload, gravity, "
                                   "a task and its verdict, the 3D view) as a web app without code cells, on this "
                                   "machine only (127.0.0.1). Needs the notebooks extra.",
                       epilog="examples:\n  spacedyn app\n  spacedyn app --port 9000 --no-browser")
    p.add_argument("--port", type=int, default=DEFAULT_PORT, help=f"the TCP port (default {DEFAULT_PORT})")
    p.add_argument("--no-browser", dest="no_browser", action="store_true", help="do not open a browser")
    p.set_defaults(handler=cmd_app)
