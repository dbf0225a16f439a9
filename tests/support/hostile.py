"""Helpers for the hostile-input tests: run the command line in a child process and measure it.

``run_cli`` returns the exit code, stdout, stderr, the wall time and the child's peak resident
memory (from ``wait4``), so that a test can assert "one line on stderr, no traceback, within
N seconds and M MB". ``snapshot`` records every file under a folder (content hash, mode, link
target) so that a test can assert that nothing changed and no canary file appeared.
"""

from __future__ import annotations

import hashlib
import os
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass
from pathlib import Path


@dataclass
class Run:
    code: int
    stdout: str
    stderr: str
    seconds: float
    peak_mb: float

    def one_line_error(self) -> str:
        """The single stderr line of a refused input (asserts there is exactly one, without a traceback)."""
        lines = [line for line in self.stderr.splitlines() if line.strip()]
        assert "Traceback" not in self.stderr, self.stderr[-3000:]
        assert len(lines) == 1, f"expected one stderr line, got {len(lines)}:\n{self.stderr[-3000:]}"
        assert lines[0].startswith("spacedyn: "), lines[0]
        return lines[0]


def run_cli(args, cwd=None, timeout: float = 60, env=None) -> Run:
    """Run ``python -m spacedyn ARGS`` with its output in temporary files; measure its time and its own peak
    resident memory (``os.wait4``). A run over ``timeout`` seconds is killed and fails the test."""
    environment = dict(os.environ)
    environment.update(env or {})
    out_path = Path(cwd or ".").resolve()
    start = time.perf_counter()
    with open(os.devnull, "rb") as devnull, _Capture() as out, _Capture() as err:
        peak_file = Path(tempfile.gettempdir()) / f"spacedyn-peak-{os.getpid()}-{time.monotonic_ns()}"
        environment["SPACEDYN_TEST_PEAK_FILE"] = str(peak_file)
        proc = subprocess.Popen([sys.executable, "-c", _MEASURED, *map(str, args)], cwd=cwd, env=environment,
                                stdout=out.handle, stderr=err.handle, stdin=devnull, start_new_session=True)
        deadline = start + timeout
        while True:
            pid, status, usage = os.wait4(proc.pid, os.WNOHANG)
            if pid:
                break
            if time.perf_counter() > deadline:
                os.killpg(proc.pid, signal.SIGKILL)
                os.wait4(proc.pid, 0)
                raise AssertionError(f"spacedyn {' '.join(map(str, args))} ran over {timeout} s in {out_path}; "
                                     f"stderr:\n{err.text()[-2000:]}")
            time.sleep(0.02)
        seconds = time.perf_counter() - start
        try:
            peak_mb = int(peak_file.read_text()) / 1024.0
            peak_file.unlink()
        except (OSError, ValueError):
            peak_mb = usage.ru_maxrss / 1024.0  # killed before atexit: the kernel's figure (an upper bound)
        return Run(os.waitstatus_to_exitcode(status), out.text(), err.text(), seconds, peak_mb)


# The child's own peak memory: its VmHWM at exit. (wait4's ru_maxrss would include the forked test
# process's memory, which Linux carries over into the child's high-water mark across exec.)
_MEASURED = """
import atexit, os, runpy, sys

def _peak():
    with open('/proc/self/status') as status:
        kb = next(line.split()[1] for line in status if line.startswith('VmHWM:'))
    with open(os.environ['SPACEDYN_TEST_PEAK_FILE'], 'w') as out:
        out.write(kb)

atexit.register(_peak)
sys.argv = ['spacedyn', *sys.argv[1:]]
runpy.run_module('spacedyn', run_name='__main__', alter_sys=True)
"""


class _Capture:
    """A temporary file to capture a child's output without a pipe that could fill up."""

    def __enter__(self):
        self.handle = tempfile.TemporaryFile()
        return self

    def text(self) -> str:
        self.handle.seek(0)
        return self.handle.read().decode("utf-8", errors="replace")

    def __exit__(self, *exc):
        self.handle.close()
        return False


def snapshot(folder) -> dict:
    """path -> (sha256 or link target, mode) for everything under ``folder``."""
    out = {}
    root = Path(folder)
    for path in sorted(root.rglob("*")):
        rel = str(path.relative_to(root))
        if path.is_symlink():
            out[rel] = ("link", os.readlink(path))
        elif path.is_file():
            out[rel] = (hashlib.sha256(path.read_bytes()).hexdigest(), path.stat().st_mode)
        elif path.is_dir():
            out[rel] = ("dir", path.stat().st_mode)
        else:
            out[rel] = ("special", path.stat().st_mode)
    return out
