"""Generated dynamics functions: Python (numpy), C99 and MATLAB/Octave, from the recorded recursion.

    import spacedyn as sd
    code = sd.generate("robots/panda.yaml", "c")            # or "python", "octave"
    code.write("build/panda")                               # panda_dynamics.h, panda_dynamics.c
    lib = code.compile_c()                                  # compiled and loaded: lib.tau(q, qd, qdd)
    module = sd.generate(arm, "python").load_python()       # imported: module.M(q)
    sd.generate(arm, "python", parameters=["m2"])           # m2 stays an input of every function

Each language gets ``tau(q, qd, qdd[, f_ext])``, ``M(q)``, ``V(q, qd)``, ``G(q)``, ``F(qd)``, the
tool pose ``pose(q)`` and the Jacobian ``J(q)``. The code is the library's own Newton-Euler and
kinematics recursion recorded on a tape (:mod:`spacedyn.core.tape`) with constants and structural zeros
folded, repeated terms shared and dead ones dropped, then printed line by line: for the Panda about
900 operations for tau, where the expanded closed form of V alone has hundreds of thousands.

Text from the robot file (name, description, file path, parameter names) reaches the generated
files only inside comments, through :func:`~spacedyn.codegen.common.comment_text` (printable
ASCII, everything else escaped as ``\\uXXXX``, ``*/``, ``??``, ``%{`` and the like broken up), and
inside Python string literals written by ``ascii()``: every generated file is printable ASCII.
A kept parameter is a C struct field or a MATLAB/Octave field under its own name when that is a
plain ASCII identifier that cannot collide (not a keyword, a C library macro such as ``errno``,
``NAN``, ``M_PI``, ``FP_ILOGB0`` or a macro of the generated header); otherwise under ``p_...``
(``μ`` -> ``p_u03bc``), listed in the header. Python takes the robot file's names as they are.
"""

from __future__ import annotations

import contextlib
import os
import shutil
import stat
import tempfile
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Mapping

from spacedyn.backends.codegen import c as _c
from spacedyn.backends.codegen import load as _load
from spacedyn.backends.codegen import octave as _octave
from spacedyn.backends.codegen import python as _python
from spacedyn.backends.codegen.common import MARKER, source_info
from spacedyn.backends.codegen.load import C_FLAGS, CompiledC, CompilerError
from spacedyn.backends.codegen.program import CodegenError, Function, Program, build_program
from spacedyn.core.safeio import OutputFileError, check_output, default_mode, write_atomic

LANGUAGES = {"python": _python, "c": _c, "octave": _octave}
ALIASES = {"matlab": "octave", "numpy": "python", "c99": "c", "py": "python", "m": "octave"}

__all__ = ["C_FLAGS", "CodegenError", "CompiledC", "CompilerError", "GeneratedCode", "LANGUAGES", "Program", "Function",
           "build_program", "generate", "write_atomically"]


@dataclass
class GeneratedCode:
    """The files generated for one robot in one language.

    ``files`` maps each file name to its text; ``program`` is the recorded
    :class:`~spacedyn.backends.codegen.program.Program` (``program.operations`` gives the
    size of each function after sharing and folding). :meth:`write` puts the
    files in a folder, atomically; :meth:`load_python` imports the generated Python module and
    :meth:`compile_c` compiles the generated C and loads it, to call them from Python.
    """

    language: str
    files: dict
    program: Program
    written: list = field(default_factory=list)

    @property
    def operations(self) -> dict:
        return self.program.operations

    def write(self, directory, inputs=()) -> list:
        """Write the files into ``directory`` (created if missing); returns their paths.

        In an existing folder each file is written to a uniquely named temporary file inside it
        (so a mount point works: no rename crosses a device) and renamed over its name; if one
        fails, the files already replaced get their old content back and no temporary file stays.
        A missing folder is made as a temporary folder beside it and renamed into place whole.
        A file of the same name that spacedyn did not generate (no marker in its first lines, or
        not a regular file) is never overwritten (:class:`FileExistsError`); a link planted at a
        file's name is replaced, never written through. ``inputs``: paths that must not be
        replaced (the robot file): :class:`spacedyn.core.safeio.OutputFileError` before anything is
        written. A failure while writing raises :class:`OSError`.
        """
        self.written = write_atomically(directory, self.files, inputs=inputs)
        return self.written

    def load_python(self):
        """The generated Python (numpy) module, imported from memory (no file written): its functions
        ``tau(q, qd, qdd, f_ext=None)``, ``M(q)``, ``V``, ``G``, ``F``, ``pose``, ``J`` take and return numpy
        arrays, one state (n,) or a batch (N, n), in SI units and the base frame {0}. See
        :func:`spacedyn.backends.codegen.load.load_python`."""
        return _load.load_python(self)

    def compile_c(self):
        """The generated C compiled with the system C compiler into a shared library and loaded: a
        :class:`~spacedyn.codegen.CompiledC` with the same functions as methods on numpy arrays (SI units,
        the base frame {0}). Raises :class:`~spacedyn.codegen.CompilerError` when no C compiler is found
        (the message names what is missing) or the compile fails. See
        :func:`spacedyn.backends.codegen.load.compile_c`."""
        return _load.compile_c(self)


def _resolve(robot_or_model, parameters):
    """(robot, parameters, source info) from any accepted input."""
    from spacedyn.algorithms.symbolic import SymbolicModel
    from spacedyn.model.load import load_robot
    from spacedyn.model.robot import Robot

    if isinstance(robot_or_model, SymbolicModel):
        robot = robot_or_model.robot
        if parameters is None:
            parameters = [s.name for s in robot_or_model.parameters]
        return robot, parameters, source_info(robot)
    if isinstance(robot_or_model, Robot):
        if parameters is None:
            parameters = robot_or_model.is_symbolic
        return robot_or_model, parameters, source_info(robot_or_model)
    if isinstance(robot_or_model, Mapping):
        robot = load_robot(robot_or_model)
        return robot, parameters, source_info(robot, mapping=robot_or_model)
    if isinstance(robot_or_model, (str, os.PathLike)):
        robot = load_robot(robot_or_model)
        return robot, parameters, source_info(robot)
    raise TypeError("generate takes a Robot, a SymbolicModel (spacedyn.derive), a robot file path, a shipped "
                    f"robot's name or a mapping, not {type(robot_or_model).__name__}")


def generate(robot_or_model: Any, language: str, output_dir=None, *, parameters=None,
             prefix: str | None = None, regressor: bool = False) -> GeneratedCode:
    """Generate the dynamics functions of a robot in ``language`` ("python", "c" or "octave").

    ``robot_or_model``: a :class:`~spacedyn.Robot`, a :class:`~spacedyn.SymbolicModel`
    (from :func:`spacedyn.derive`), a robot file path, a shipped robot's name or a mapping.

    ``parameters``: which named parameters of the robot file stay inputs of the generated
    functions (a struct in C, a struct in MATLAB/Octave, ``params={...}`` in Python) so one
    file serves every payload mass or link length: ``True`` (all), a list of names, or
    ``False``/``[]`` (fold every value in). By default they are kept when the input keeps
    them symbolic (``robot.symbolic()``, or a model from ``derive(robot)``) and folded for a
    numeric robot. ``prefix`` names the functions and files (default: the robot's name).

    ``regressor=True`` adds ``Y(q, qd, qdd)``, the dynamic regressor (n x 10n, row-major: tau - F =
    Y pi, pi the links' standard parameters in the order of :mod:`spacedyn.numeric.regressor`).

    With ``output_dir`` the files are also written there (see :meth:`GeneratedCode.write`).
    Raises ValueError for an unknown language, :class:`spacedyn.RobotFileError` for an unknown
    parameter name, :class:`CodegenError` for what a language cannot express.
    """
    key = str(language).lower()
    key = ALIASES.get(key, key)
    if key not in LANGUAGES:
        raise ValueError(f"unknown language {language!r}; use one of {', '.join(LANGUAGES)}")
    robot, parameters, source = _resolve(robot_or_model, parameters)
    program = build_program(robot, parameters, prefix=prefix, source=source, regressor=regressor)
    code = GeneratedCode(language=key, files=LANGUAGES[key].emit(program), program=program)
    if output_dir is not None:
        code.write(output_dir)
    return code


def _head(path: Path, size: int = 400) -> bytes | None:
    """The first bytes of the regular file at ``path`` (through a link), without blocking; None if
    it is not a readable regular file (a folder, a FIFO, a device, a dangling link)."""
    try:
        fd = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        return os.read(fd, size)
    except OSError:
        return None
    finally:
        os.close(fd)


def _ours(path: Path) -> bool:
    head = _head(path)
    if head is None:
        return False
    return any(MARKER in line for line in head.decode("utf-8", "replace").splitlines()[:3])


def _check_name(name) -> None:
    if (not isinstance(name, str) or not name or name in (".", "..") or name.startswith(".")
            or any(c in name for c in "/\\\0") or name != os.path.basename(name)):
        raise ValueError(f"{name!r} is not a plain file name")


def _read_regular(path: Path) -> bytes | None:
    """The bytes of the regular file ``path`` itself (not through a link, without blocking), or None."""
    flags = os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_NOFOLLOW", 0) | getattr(os, "O_CLOEXEC", 0)
    try:
        fd = os.open(path, flags)
    except OSError:
        return None
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            return None
        with os.fdopen(os.dup(fd), "rb") as handle:
            return handle.read()
    finally:
        os.close(fd)


class _Old:
    """What was at a destination before it was replaced, to put it back if a later file fails."""

    def __init__(self, path: Path):
        self.path = path
        self.link = self.data = self.mode = None
        try:
            info = os.lstat(path)
        except FileNotFoundError:
            return
        if stat.S_ISLNK(info.st_mode):
            self.link = os.readlink(path)
        else:
            self.data = _read_regular(path)   # a regular file with our marker (checked before)
            self.mode = stat.S_IMODE(info.st_mode)

    def restore(self):
        if self.link is not None:
            with contextlib.suppress(OSError):
                if os.readlink(self.path) == self.link:
                    return
            temporary = self.path.with_name(f".{self.path.name}.{os.urandom(6).hex()}.tmp")
            os.symlink(self.link, temporary)
            try:
                os.replace(temporary, self.path)
            except BaseException:
                with contextlib.suppress(OSError):
                    os.unlink(temporary)
                raise
        elif self.data is not None:
            if not os.path.islink(self.path) and _read_regular(self.path) == self.data:
                return   # never replaced
            write_atomic(self.path, self.data, mode=self.mode)
        else:
            with contextlib.suppress(FileNotFoundError):
                os.unlink(self.path)


def _unwrapped(exc: OutputFileError, path: Path) -> OSError:
    """The OSError behind a write failure that :func:`spacedyn.core.safeio.write_atomic` reported."""
    cause = exc.__context__
    if isinstance(cause, OSError) and cause.errno:
        return OSError(cause.errno, cause.strerror or str(cause), str(path))
    return OSError(0, str(exc), str(path))


def write_atomically(directory, files: Mapping[str, str], inputs=()) -> list:
    """Write ``files`` (name -> text) into ``directory``; see :meth:`GeneratedCode.write`.

    Every check (plain file names, no foreign file replaced, no input replaced) comes before
    anything is written. Returns the paths written.
    """
    target = Path(directory)
    for name in files:
        _check_name(name)
    if os.path.lexists(target) and not target.is_dir():
        raise NotADirectoryError(f"{target} exists and is not a folder")
    inputs = [source for source in inputs if source is not None]
    for name in files:
        existing = target / name
        check_output(existing, inputs)
        if os.path.lexists(existing) and not _ours(existing):
            raise FileExistsError(f"{existing} exists and was not generated by spacedyn; remove it or "
                                  "choose another output folder")
    if not target.exists() and _write_new_folder(target, files):
        return [target / name for name in files]
    done = []
    try:
        for name, text in files.items():
            old = _Old(target / name)
            done.append(old)
            write_atomic(target / name, text.encode("utf-8"), inputs=inputs)
    except BaseException as exc:
        lost = []
        for old in reversed(done):   # the current file too: it may have been renamed just before
            try:
                old.restore()
            except Exception:  # noqa: BLE001 - reported with the error that started it
                lost.append(old.path.name)
        if not isinstance(exc, (OSError, OutputFileError)):
            raise                    # KeyboardInterrupt and the like: as they are, after the clean-up
        error = _unwrapped(exc, done[-1].path) if isinstance(exc, OutputFileError) else exc
        if lost:
            error = OSError(error.errno, f"{error.strerror or error}; {', '.join(lost)} could not be put back "
                                         "as it was", error.filename)
        if error is exc:
            raise
        raise error from None
    return [target / name for name in files]


def _write_new_folder(target: Path, files: Mapping[str, str]) -> bool:
    """Make ``target`` with ``files`` in it through a temporary folder beside it; False if the folder
    appeared meanwhile (the caller then writes into it)."""
    parent = Path(os.path.abspath(target)).parent
    parent.mkdir(parents=True, exist_ok=True)
    staging = Path(tempfile.mkdtemp(prefix=f".{target.name}.", suffix=".tmp", dir=parent))
    try:
        os.chmod(staging, default_mode(executable=True))  # mkdtemp makes it private; the folder should not be
        for name, text in files.items():
            fd = os.open(staging / name, os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_CLOEXEC", 0),
                         default_mode())
            with os.fdopen(fd, "wb") as handle:
                handle.write(text.encode("utf-8"))
                handle.flush()
                os.fsync(handle.fileno())
        try:
            os.rename(staging, target)
            return True
        except OSError:
            if not target.is_dir():  # not "created meanwhile by someone else": a real failure
                raise
            return False
    finally:
        if os.path.lexists(staging):
            shutil.rmtree(staging, ignore_errors=True)
