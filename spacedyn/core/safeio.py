"""Reading untrusted input files and writing outputs without ever losing a file.

Every file spacedyn reads on a user's behalf (robot files, trajectory CSVs) goes through
:func:`read_text`: only a regular file is read (a FIFO, a device such as ``/dev/zero`` or a
folder is refused at once, without blocking), and only up to a stated size. Every file it
writes (saved robots, torque tables, plots, generated code) goes through
:func:`write_atomic`: the text goes to a new, uniquely named temporary file created in the
destination's own folder (``O_EXCL``: a link planted there is never followed), is flushed to
disk and renamed over the destination in one step, and the temporary file is removed on any
failure; a destination that is one of the command's own inputs is refused before anything is
written.
"""

from __future__ import annotations

import codecs
import contextlib
import os
import stat
import tempfile
from pathlib import Path

__all__ = ["InputFileError", "OutputFileError", "read_text", "write_atomic", "same_file", "MiB"]

MiB = 1024 * 1024


class InputFileError(OSError, ValueError):
    """An input file cannot be read as text: the message names the path and the reason.

    Both an OSError (what went wrong is a file) and a ValueError (as every bad input to spacedyn)."""

    def __str__(self) -> str:
        return self.args[0] if self.args else ""


class OutputFileError(OSError, ValueError):
    """An output cannot be written (or would replace an input): the message names the path and the reason."""

    def __str__(self) -> str:
        return self.args[0] if self.args else ""


def _file_kind(mode: int) -> str:
    if stat.S_ISDIR(mode):
        return "a folder"
    if stat.S_ISFIFO(mode):
        return "a named pipe (FIFO)"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "not a regular file"


def read_text(path, limit: int, what: str = "file", encoding: str = "utf-8") -> str:
    """The text of the regular file at ``path``, at most ``limit`` bytes.

    Raises :class:`InputFileError` (``"<path>: <reason>"``) for a missing or unreadable file, a
    FIFO, device, socket or folder (refused without reading: nothing blocks), a file over
    ``limit`` bytes (checked before and while reading, so a growing file is caught too), and
    text that is not valid in ``encoding``. ``what`` names the file in the size message.
    """
    label = str(path)
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError as exc:
        raise InputFileError(f"{label}: cannot read the file ({exc.strerror or exc})") from None
    try:
        info = os.fstat(fd)
        if not stat.S_ISREG(info.st_mode):
            raise InputFileError(f"{label}: is {_file_kind(info.st_mode)}, not a {what}; give the path of a file")
        if info.st_size > limit:
            raise InputFileError(f"{label}: the {what} has {_size(info.st_size)}; at most {_size(limit)} is read")
        # One buffer of the announced size and a byte more (to notice a file that grows): the text then
        # costs the file once as bytes and once decoded, never as a list of chunks besides.
        buffer, total = bytearray(info.st_size + 1), 0
        while True:
            if total == len(buffer):
                if total > limit:
                    raise InputFileError(f"{label}: the {what} is larger than {_size(limit)} (it grew while read)")
                buffer.extend(bytes(min(len(buffer), limit + 1 - total)))
            count = os.readv(fd, [memoryview(buffer)[total:total + MiB]])
            if not count:
                break
            total += count
    except InputFileError:
        raise
    except OSError as exc:
        raise InputFileError(f"{label}: cannot read the file ({exc.strerror or exc})") from None
    finally:
        os.close(fd)
    try:
        with memoryview(buffer) as view:
            return codecs.decode(view[:total], encoding)
    except UnicodeDecodeError as exc:
        raise InputFileError(f"{label}: the {what} is not {encoding.upper().replace('-SIG', '')} text "
                             f"(byte {exc.start + 1})") from None


def _size(nbytes: int) -> str:
    if nbytes >= MiB:
        return f"{nbytes / MiB:.1f} MiB"
    if nbytes >= 1024:
        return f"{nbytes / 1024:.0f} KiB"
    return f"{nbytes} bytes"


def same_file(a, b) -> bool:
    """True if the two paths name the same existing file (links and ``..`` resolved)."""
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def check_output(path, inputs=()) -> Path:
    """``path`` as a Path, refused (:class:`OutputFileError`) if it would replace one of ``inputs``
    or is a folder."""
    path = Path(path)
    for source in inputs:
        if source is not None and (same_file(path, source) or
                                   Path(os.path.abspath(path)) == Path(os.path.abspath(source))):
            raise OutputFileError(f"{path}: is also an input of this command ({source}); "
                                  "choose another output path, nothing was written")
    try:
        mode = os.lstat(path).st_mode
    except OSError:
        return path  # a new file (or a path whose folder is made on writing)
    if not (stat.S_ISREG(mode) or stat.S_ISLNK(mode)):
        raise OutputFileError(f"{path}: is {_file_kind(mode)}, not a regular file; give the name of a file "
                              "for the output")
    if stat.S_ISLNK(mode) and os.path.exists(path) and not os.path.isfile(path):
        target = os.stat(path).st_mode
        raise OutputFileError(f"{path}: links to {_file_kind(target)}, not a regular file; give the name of a "
                              "file for the output")
    return path


def write_atomic(path, data: str | bytes, inputs=(), mode: int | None = None) -> Path:
    """Write ``data`` to ``path`` in one step, so that the file is either the old one or the new one.

    ``inputs``: paths the output must not replace (the command's own inputs): such an output
    is refused before anything is written. The folder is created when missing. The temporary
    file is created in the destination's folder with a unique name (never a fixed one, never
    through a link), so the final rename cannot cross devices; it is removed on every failure.
    The new file gets the usual permissions (``0o666`` less the umask) unless ``mode``.
    Raises :class:`OutputFileError` naming the path and the reason.
    """
    path = check_output(path, inputs)
    raw = data.encode("utf-8") if isinstance(data, str) else bytes(data)
    tmp = None
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        with os.fdopen(fd, "wb") as handle:
            handle.write(raw)
            handle.flush()
            os.fsync(handle.fileno())
        os.chmod(tmp, default_mode() if mode is None else mode)
        os.replace(tmp, path)
        tmp = None
    except OSError as exc:
        raise OutputFileError(f"{path}: cannot write the file ({exc.strerror or exc}); nothing was written") \
            from None
    finally:
        if tmp is not None:
            with contextlib.suppress(OSError):
                os.unlink(tmp)
    return path


def default_mode(executable: bool = False) -> int:
    """The permissions a new file (or folder, ``executable=True``) gets from the process's umask."""
    umask = os.umask(0)
    os.umask(umask)
    return (0o777 if executable else 0o666) & ~umask
