"""The files the command line writes: destinations checked before any work, CSV and images written
atomically (never over an input, never through a planted link, nothing half-written left behind).

The writing itself is :func:`spacedyn.core.safeio.write_atomic`'s; this module turns its refusals into
one-line :class:`spacedyn.cli.output.UserError` messages.
"""

from __future__ import annotations

import io
import os
import stat
import sys
from pathlib import Path

import numpy as np

from spacedyn.cli.output import Progress, UserError, quoted, relabel, shown_path

#: CSV is formatted and written in batches of about this many values
CSV_WRITE_CHUNK_VALUES = 1024 * 1024


def check_ancestors(folder: Path, text: str) -> None:
    """Refuse an output whose folder (or a folder above it) exists but is a file."""
    try:
        while not os.path.lexists(folder) and folder != folder.parent:
            folder = folder.parent
        blocked = os.path.lexists(folder) and not folder.is_dir()
    except (OSError, ValueError):
        return
    if blocked:
        raise UserError(f"{shown_path(text)}: cannot write there: {shown_path(folder)} is not a folder")


def check_destination(path, inputs, option: str):
    """Refuse, before any work, an output that is an input, a folder, a special file, or that ends with '/';
    the checked path."""
    from spacedyn.core.safeio import OutputFileError, check_output

    text = str(path)
    if not text:
        raise UserError(f"{option}: the path is empty")
    if text.endswith(("/", os.sep)):
        raise UserError(f"{option} {shown_path(text)}: ends with '/' (a folder); give a file name")
    if "\0" in text:
        raise UserError(f"{option} {quoted(text)}: a path cannot contain a NUL character")
    try:
        checked = check_output(path, [p for p in inputs if p])
    except OutputFileError as exc:
        raise relabel(exc, path) from None
    except (OSError, ValueError) as exc:
        raise UserError(f"{shown_path(text)}: cannot write the file ({getattr(exc, 'strerror', None) or exc})") \
            from None
    check_ancestors(checked.parent, text)
    try:
        info = os.stat(checked)
    except OSError:
        return checked
    if not stat.S_ISREG(info.st_mode):
        raise UserError(f"{shown_path(text)}: exists and is not a regular file (a device, a pipe or a socket); "
                        "give the path of a file" + (" (or '-o -' for standard output)" if option == "-o" else ""))
    return checked


def plot_format(path) -> str:
    """The image format of ``--plot PATH`` from its extension, checked before any work."""
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise UserError("--plot needs matplotlib (pip install matplotlib)") from None
    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    suffix = Path(str(path)).suffix.lower().lstrip(".")
    if suffix not in formats:
        what = f"the extension {quoted('.' + suffix)} is not an image format matplotlib writes" if suffix else \
            "the file name has no extension to give the image format"
        raise UserError(f"--plot {shown_path(path)}: {what}; use one of {', '.join(formats)} (e.g. tau.png)")
    return suffix


def write_file(path, data: bytes, inputs=()):
    """Write ``data`` to ``path`` atomically, refusing to replace any of ``inputs``; the path written."""
    from spacedyn.core.safeio import OutputFileError, write_atomic

    try:
        return write_atomic(path, data, inputs=[p for p in inputs if p])
    except OutputFileError as exc:
        raise relabel(exc, path) from None


def write_csv(path, header, rows, inputs=()):
    """Write ``rows`` as CSV (``%.12g``) under ``header`` to ``path``, atomically, or to stdout for None or
    '-'; the path written (None for stdout)."""
    rows = np.asarray(rows, dtype=float)
    if rows.ndim == 1:
        rows = rows[None, :]
    to_stdout = path is None or path == "-"
    where = "standard output" if to_stdout else shown_path(path)
    step = max(1, CSV_WRITE_CHUNK_VALUES // max(1, rows.shape[1]))
    with Progress(f"writing {len(rows):,} rows to {where}"):
        head = ",".join(header) + "\n"
        chunks = []
        if to_stdout:
            sys.stdout.write(head)
        else:
            chunks.append(head.encode())
        for start in range(0, len(rows), step):
            buffer = io.BytesIO()
            np.savetxt(buffer, rows[start:start + step], fmt="%.12g", delimiter=",")
            if to_stdout:
                sys.stdout.write(buffer.getvalue().decode())
            else:
                chunks.append(buffer.getvalue())
        if to_stdout:
            sys.stdout.flush()
            return None
        data = b"".join(chunks)
        del chunks
        return write_file(path, data, inputs)


def with_provenance(robot, made: str):
    """``robot`` with the ``source:`` a robot file written by the command line carries: ``made`` (how
    it was made, from which file), then the source it had, as "the original source"."""
    from dataclasses import replace

    return replace(robot, source=made + (f"; the original source: {robot.source}" if robot.source else ""))
