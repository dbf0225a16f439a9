"""The compiled backend: the recorded tapes as C, compiled once, called for one state or a batch.

Every numeric function of :mod:`spacedyn.numeric` is traced onto a :class:`~spacedyn.core.tape.Tape` (the
shared Newton-Euler recursion) and called through :func:`spacedyn.backends.dispatch.run`. The Python
backend compiles that tape into straight-line Python; this backend prints the *same* tape as C
(:mod:`spacedyn.backends.csource`, the operations of the C code generator), wraps it in a small CPython extension (one function,
``METH_FASTCALL`` on numpy arrays; not ctypes, whose per-call cost here is 4-5 us) with a C loop
over the states of a batch, and compiles it with the system C compiler. Both backends run the same operations in the same order (``-ffp-contract=off``:
no fused multiply-adds), so they agree to rounding (1e-12 and better).

Choices:

* Compiler: ``$CC`` (split like a shell word list) or ``cc`` / ``gcc`` on the PATH, with
  ``-O2 -shared -fPIC -ffp-contract=off`` and the headers of the running Python and of numpy (its C
  API checks the inputs and makes the output array: a fraction of a microsecond per call). No compiler, no
  ``Python.h``, a failed compile or ``SPACEDYN_BACKEND=python`` -> the Python tape (the fallback),
  with the reason in :func:`backend_info`. ``SPACEDYN_BACKEND=compiled`` makes a missing compiler
  an error instead.
* Cache: ``$SPACEDYN_CACHE_DIR``, else ``$XDG_CACHE_HOME/spacedyn``, else ``~/.cache/spacedyn``. One
  module per function and robot, named by the sha256 of (C source, spacedyn version, compiler,
  flags, Python ABI): a new spacedyn version, another robot or another compiler compiles anew. A
  build goes to a unique temporary name, is loaded and checked from there, and is then renamed over
  the cached name (``os.replace``, atomic): two processes compiling at once both succeed, and a
  reader never sees a partial file. A cached module that does not load or carries another key
  (corrupt, truncated) is rebuilt.
* Trust: a cached module is a shared library, loaded and run. The cache directory must be a directory
  owned by this user and writable by no one else (not group- or other-writable); otherwise (another
  owner, mode 0777, a regular file at that path) nothing is loaded from it or written to it: the
  Python tape is used, with one warning naming the directory and why, and :func:`backend_info` gives
  the reason (``SPACEDYN_BACKEND=compiled`` makes it an error). The Python tape rather than a private
  fallback directory: a cache the user pointed at and cannot trust is a thing to fix, not to work
  around in a place they did not choose. Every module is sealed with an HMAC-SHA256 under a per-user
  key (32 random bytes in ``$XDG_CONFIG_HOME/spacedyn/cache-key``, else ``~/.config/spacedyn/cache-key``;
  folder 0700, file 0600, made on first use; never inside the cache, which ``SPACEDYN_CACHE_DIR`` may
  put anywhere). A module whose seal does not verify is never handed to the dynamic loader; a
  verified one is loaded from a private copy, so the file cannot be swapped between check and load.
* When: a function whose module is already cached is compiled code from its first call. One that
  is not cached runs on the Python tape until that robot's function has spent
  ``$SPACEDYN_COMPILE_AFTER`` seconds there (default 0.2 s, about the time one compile takes; 0:
  compile at the first call; ``inf``: never, the Python tape only), then compiles in a background
  thread (the calls meanwhile stay on the tape; the compiler runs outside the module's lock). The simulators
  (:func:`spacedyn.simulate`, :func:`spacedyn.floating.simulate_floating`) compile their kernel at
  the start: they are the loops this pays for. So a loop, a simulation or a large batch gets C at
  once, while a designer or a sweep that builds a new robot for each edit never waits for a
  compiler on a robot it uses a few times. (The test suite sets ``inf`` except where it tests
  this backend.)
* Forward dynamics: M (composite-rigid-body method, :mod:`spacedyn.algorithms.crba`) and the bias on one tape,
  then a Cholesky solve in C, per state; the Python tape solves with ``numpy.linalg.solve``. If
  Cholesky finds M not positive definite, the Python path decides (and raises as before).
* Inputs: float64 C-contiguous arrays (one state (w,) or a batch (N, w)) go straight to C; any
  other input (lists, other dtypes, broadcasting, sympy) goes through the same checks as the Python
  backend first. Non-finite inputs are detected in C and reported by the input's name.
"""

from __future__ import annotations

import hashlib
import hmac
import importlib.machinery
import importlib.util
import math
import os
import shlex
import shutil
import stat
import subprocess
import sys
import sysconfig
import tempfile
import threading
import time
import warnings
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from spacedyn.backends.csource import MODULE_NAME, NOT_FAST, SINGULAR, ZERO_QUATERNION, KernelSpec, c_source

#: Bumped when the generated wrapper's calling convention changes (part of every cache key).
ABI = 2
FLAGS = ("-O2", "-shared", "-fPIC", "-ffp-contract=off", "-fno-math-errno")
DEFAULT_COMPILE_AFTER = 0.2    # seconds spent on the Python tape before a function is compiled

# --------------------------------------------------------------------------------------------
# Settings and the toolchain
# --------------------------------------------------------------------------------------------

_LOCK = threading.RLock()
_STATE: dict = {"forced": None, "toolchain": None}
_MODULES: dict = {}            # cache key -> loaded kernel function (shared by identical robots)


def set_backend(name: str | None) -> None:
    """Choose the backend for this process: ``"auto"`` (compiled when possible), ``"compiled"``,
    ``"python"``, or None to follow ``$SPACEDYN_BACKEND`` again (default ``auto``)."""
    if name not in (None, "auto", "compiled", "python"):
        raise ValueError(f"unknown backend {name!r}; use 'auto', 'compiled' or 'python'")
    global ENABLED
    _STATE["forced"] = name
    _STATE["toolchain"] = None
    ENABLED = requested() != "python"


def requested() -> str:
    name = _STATE["forced"] or os.environ.get("SPACEDYN_BACKEND", "auto").strip().lower() or "auto"
    if name not in ("auto", "compiled", "python"):
        raise ValueError(f"SPACEDYN_BACKEND={name!r}; use auto, compiled or python")
    return name


def cache_dir() -> Path:
    """Where compiled modules are kept (see the module documentation)."""
    explicit = os.environ.get("SPACEDYN_CACHE_DIR")
    if explicit:
        return Path(explicit)
    xdg = os.environ.get("XDG_CACHE_HOME")
    return (Path(xdg) if xdg else Path.home() / ".cache") / "spacedyn"


def key_path() -> Path:
    """The per-user key [32 bytes] that seals cached modules (see the module documentation)."""
    xdg = os.environ.get("XDG_CONFIG_HOME")
    return (Path(xdg) if xdg else Path.home() / ".config") / "spacedyn" / "cache-key"


def _untrusted(path: Path, what: str, private: bool) -> str:
    """Why ``path`` (an existing directory or key file) cannot be trusted, or "" if it can.

    ``private``: no access at all for group and others (the key), else only not writable by them (the cache)."""
    try:
        info = os.lstat(path) if private else os.stat(path)
    except FileNotFoundError:
        return ""
    except OSError as exc:
        return f"the {what} {path} cannot be examined ({exc.strerror})"
    wanted, kind = (stat.S_ISREG, "a regular file") if private else (stat.S_ISDIR, "a directory")
    if not wanted(info.st_mode):
        return f"the {what} {path} is not {kind}"
    if hasattr(os, "getuid") and info.st_uid != os.getuid():
        return f"the {what} {path} belongs to another user (uid {info.st_uid}, not {os.getuid()})"
    mask = 0o077 if private else 0o022
    if info.st_mode & mask:
        return (f"the {what} {path} is {'readable or writable' if private else 'writable'} by others "
                f"(mode {stat.S_IMODE(info.st_mode):04o})")
    return ""


_WARNED: set = set()


def cache_problem() -> str:
    """Why the cache cannot be used now ("" if it can): see "Trust" in the module documentation."""
    return _untrusted(cache_dir(), "compiled-module cache", private=False) or \
        _untrusted(key_path(), "cache key", private=True)


def _refuse(problem: str) -> None:
    """The cache cannot be trusted: the Python tape, with one warning per reason (an error if compiled is required)."""
    if requested() == "compiled":
        raise RuntimeError(f"SPACEDYN_BACKEND=compiled but {problem}")
    with _LOCK:
        if problem in _WARNED:
            return
        _WARNED.add(problem)
    warnings.warn(f"spacedyn: {problem}; compiled modules are not loaded from it or written to it, the Python tape "
                  f"is used (make it yours and chmod go-w it, or set SPACEDYN_CACHE_DIR)", RuntimeWarning,
                  stacklevel=4)


def _secret() -> bytes | None:
    """The per-user sealing key, made on first use (None, after one warning, if it cannot be made or trusted)."""
    path = key_path()
    problem = _untrusted(path, "cache key", private=True)
    known = _STATE.get("secret")
    if not problem and known and known[0] == path:
        return known[1]
    if not problem:
        try:
            fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
            with os.fdopen(fd, "rb") as handle:
                data = handle.read()
            if len(data) == 32:
                _STATE["secret"] = (path, data)
                return data
            problem = f"the cache key {path} is not 32 bytes long (delete it: a new one is made)"
        except FileNotFoundError:
            try:
                path.parent.mkdir(parents=True, exist_ok=True, mode=0o700)
                problem = _untrusted(path.parent, "cache key folder", private=False)
                if not problem:
                    fd, temporary = tempfile.mkstemp(prefix=".cache-key.", dir=path.parent)   # mode 0600
                    try:
                        os.write(fd, os.urandom(32))
                        os.fsync(fd)
                        os.close(fd)
                        try:
                            os.link(temporary, path)           # atomic, never over another process's key
                        except FileExistsError:
                            pass
                    finally:
                        os.unlink(temporary)
                    return _secret()
            except OSError as exc:
                problem = f"the cache key {path} cannot be made ({exc.strerror or exc})"
        except OSError as exc:
            problem = f"the cache key {path} cannot be read ({exc.strerror or exc})"
    _refuse(problem)
    return None


def compile_after() -> float:
    text = os.environ.get("SPACEDYN_COMPILE_AFTER")
    if text is None:
        return DEFAULT_COMPILE_AFTER
    try:
        value = float(text)
    except ValueError:
        return DEFAULT_COMPILE_AFTER
    return value if value >= 0 else DEFAULT_COMPILE_AFTER   # inf: never compile (the Python tape)


@dataclass
class Toolchain:
    """The compiler found (or why there is none)."""

    command: list = field(default_factory=list)
    identity: str = ""
    include: str = ""
    reason: str = ""        # empty when usable

    @property
    def usable(self) -> bool:
        return not self.reason


def find_compiler() -> tuple:
    """The system C compiler: ``(command, "")`` with ``command`` the argument list that runs it (``$CC``
    split like a shell word list, else ``cc`` or ``gcc`` found on the PATH), or ``([], why)`` when there
    is none, ``why`` naming what is missing. Looked up anew at every call (no cache)."""
    text = os.environ.get("CC")
    if text:
        command = shlex.split(text)
        if not command or shutil.which(command[0]) is None:
            return [], f"the compiler CC={text!r} was not found"
        return command, ""
    found = shutil.which("cc") or shutil.which("gcc")
    if found is None:
        return [], "no C compiler (cc or gcc) on the PATH; install one (gcc, clang) or set CC to use one"
    return [found], ""


def run_compiler(command: list, cwd) -> tuple:
    """Run the compiler command line ``command`` in the folder ``cwd`` (at most 10 minutes):
    ``(True, messages)`` when it succeeded, ``(False, why)`` when it failed or could not run; ``messages``
    is what it printed (its warnings; "" for a clean compile), ``why`` its first error line."""
    try:
        run = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=cwd)
    except (OSError, subprocess.SubprocessError) as exc:
        return False, f"the compiler failed to run: {exc}"
    printed = (run.stderr or run.stdout).strip()
    if run.returncode != 0:
        lines = printed.splitlines()
        return False, f"the C compiler failed ({' '.join(command[:1])}): {lines[0] if lines else run.returncode}"
    return True, printed


def _find_toolchain() -> Toolchain:
    command, reason = find_compiler()
    if reason:
        return Toolchain(reason=reason)
    include = sysconfig.get_paths().get("include", "")
    if not include or not (Path(include) / "Python.h").is_file():
        return Toolchain(command=command, reason=f"Python.h was not found (looked in {include!r}; install "
                                                 "the Python development headers)")
    numpy_include = np.get_include()
    if not (Path(numpy_include) / "numpy" / "arrayobject.h").is_file():
        return Toolchain(command=command, reason=f"numpy's C headers were not found (looked in {numpy_include!r})")
    include = f"{include}{os.pathsep}{numpy_include}"
    try:
        run = subprocess.run(command + ["--version"], capture_output=True, text=True, timeout=30)
        identity = (run.stdout or run.stderr).splitlines()[0] if (run.stdout or run.stderr) else command[0]
    except (OSError, subprocess.SubprocessError) as exc:
        return Toolchain(command=command, reason=f"the compiler {command[0]} does not run: {exc}")
    return Toolchain(command=command, identity=identity, include=include)


def toolchain() -> Toolchain:
    global ENABLED
    with _LOCK:
        if _STATE["toolchain"] is None:
            ENABLED = requested() != "python"
            if requested() == "python":
                _STATE["toolchain"] = Toolchain(reason="SPACEDYN_BACKEND=python (or set_backend('python'))")
            else:
                _STATE["toolchain"] = _find_toolchain()
                if not _STATE["toolchain"].usable and requested() == "compiled":
                    raise RuntimeError(f"SPACEDYN_BACKEND=compiled but {_STATE['toolchain'].reason}")
        return _STATE["toolchain"]


def _fail(reason: str) -> None:
    """A compile failed: every later function uses the Python tape, and backend_info says why."""
    with _LOCK:
        if requested() == "compiled":
            raise RuntimeError(f"SPACEDYN_BACKEND=compiled but {reason}")
        chain = _STATE["toolchain"] or Toolchain()
        _STATE["toolchain"] = Toolchain(command=chain.command, identity=chain.identity, include=chain.include,
                                        reason=reason)


def backend_info(robot=None) -> dict:
    """Which backend computes the numeric dynamics, and why.

    Returns ``{"backend": "compiled" | "python", "reason": str, "compiler": str, "flags": str,
    "cache_dir": str, "compile_after_s": float}``; with a ``robot``, also ``"functions"``: the
    robot's functions used so far, each ``"compiled"`` or ``"python"``. ``backend`` is what a
    function gets once compiled code pays (see the module documentation); ``reason`` says why the
    Python tape is used (no compiler, a cache that cannot be trusted), empty for the compiled backend.
    """
    chain = toolchain()
    problem = "" if not chain.usable else cache_problem()
    info = {
        "backend": "compiled" if chain.usable and not problem else "python",
        "reason": chain.reason or problem,
        "compiler": " ".join(chain.command) + (f" ({chain.identity})" if chain.identity else ""),
        "flags": " ".join(FLAGS),
        "cache_dir": str(cache_dir()),
        "compile_after_s": compile_after(),
    }
    if robot is not None:
        slots = robot.cache.kernels
        info["functions"] = {key: ("compiled" if slot.function is not None else "python")
                             for key, slot in sorted(slots.items())}
    return info


# --------------------------------------------------------------------------------------------
# C source
# --------------------------------------------------------------------------------------------

# --------------------------------------------------------------------------------------------
# Building and loading
# --------------------------------------------------------------------------------------------

def _key(source: str, chain: Toolchain) -> str:
    from spacedyn.core.version import __version__

    text = "\n".join([f"spacedyn {__version__}", f"abi {ABI}", f"numpy {np.__version__}", chain.identity,
                      " ".join(chain.command),
                      " ".join(FLAGS), sys.implementation.cache_tag or "", importlib.machinery.EXTENSION_SUFFIXES[0],
                      source])
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


_TRAILER = b"SPACEDYN-HMAC-SHA256:"


def _mac(secret: bytes, key: str, data: bytes) -> bytes:
    return hmac.new(secret, key.encode("ascii") + b"\0" + data, hashlib.sha256).digest()


def _unsealed(data: bytes, key: str, secret: bytes) -> bytes | None:
    """The module's bytes if ``data`` ends with their HMAC under this user's key and the cache key ``key``
    (written by :func:`_seal`), else None.

    Checked before the dynamic loader sees the file: a planted module (whoever wrote it does not hold
    the key) is never run, and a truncated or damaged ELF file, which can crash the process in
    ``dlopen`` (a bus error), is never loaded."""
    size = len(_TRAILER) + 32
    if len(data) <= size or data[-size:-32] != _TRAILER:
        return None
    return data if hmac.compare_digest(_mac(secret, key, data[:-size]), data[-32:]) else None


def _seal(path: Path, key: str, secret: bytes) -> None:
    """Append the trailer :func:`_unsealed` checks (the dynamic loader ignores bytes after the ELF data)."""
    data = path.read_bytes()
    with open(path, "ab") as handle:
        handle.write(_TRAILER + _mac(secret, key, data))


def _load(path: Path, module: str, key: str):
    """The kernel function of the module at ``path``, or None if it is not sealed by this user, does not
    load or is not ours. Loaded from a private copy of the bytes whose seal was checked."""
    secret = _secret()
    if secret is None:
        return None
    try:
        data = _unsealed(path.read_bytes(), key, secret)
    except OSError:
        return None
    if data is None:
        return None
    private = Path(tempfile.mkdtemp(prefix="spacedyn-load-"))       # mode 0700, ours
    try:
        copy = private / path.name
        copy.write_bytes(data)
        loader = importlib.machinery.ExtensionFileLoader(module, str(copy))
        spec = importlib.util.spec_from_file_location(module, str(copy), loader=loader)
        mod = importlib.util.module_from_spec(spec)
        loader.exec_module(mod)
    except (ImportError, OSError):
        return None
    finally:
        shutil.rmtree(private, ignore_errors=True)
    if getattr(mod, "KEY", None) != key:
        return None
    return mod.run


def _build(source: str, key: str, chain: Toolchain):
    """Compile ``source`` into the cache (atomically) and return its kernel function."""
    module = f"_spacedyn_{key[:24]}"
    folder = cache_dir()
    problem = cache_problem()
    if problem:
        _refuse(problem)
        return None
    final = folder / f"{module}{importlib.machinery.EXTENSION_SUFFIXES[0]}"
    if final.is_file():
        function = _load(final, module, key)
        if function is not None:
            return function
    secret = _secret()
    if secret is None:
        return None
    try:
        folder.mkdir(parents=True, exist_ok=True, mode=0o700)
    except OSError as exc:
        _refuse(f"the compiled-module cache {folder} cannot be made ({exc.strerror or exc})")
        return None
    problem = cache_problem()
    if problem:
        _refuse(problem)
        return None
    text = source.replace(MODULE_NAME, module).replace("@KEY@", key)
    work = Path(tempfile.mkdtemp(prefix=f".{module}.", dir=folder))
    try:
        c_file = work / f"{module}.c"
        c_file.write_text(text, encoding="ascii")
        # The temporary build is named after the module (Python needs PyInit_<name>), inside a unique folder.
        built = work / final.name
        includes = [f"-I{folder}" for folder in chain.include.split(os.pathsep)]
        command = chain.command + list(FLAGS) + includes + [c_file.name, "-o", built.name, "-lm"]
        compiled, why = run_compiler(command, work)
        if not compiled:
            _fail(why)
            return None
        _seal(built, key, secret)
        function = _load(built, module, key)   # loaded from the unique path, before it replaces the cached one
        if function is None:
            _fail(f"the compiled module {built.name} does not load")
            return None
        os.replace(built, final)
        return function
    finally:
        shutil.rmtree(work, ignore_errors=True)


def cached_path(spec: KernelSpec) -> Path | None:
    """The cache file of ``spec``'s module (None without a usable compiler); for tests and tools."""
    chain = toolchain()
    if not chain.usable:
        return None
    key = _key(c_source(spec), chain)
    return cache_dir() / f"_spacedyn_{key[:24]}{importlib.machinery.EXTENSION_SUFFIXES[0]}"


# --------------------------------------------------------------------------------------------
# Calling
# --------------------------------------------------------------------------------------------

class Slot:
    """One function of one robot (held in ``robot.cache.kernels``): its compiled kernel once there is
    one, and the time [s] spent on the Python tape without it."""

    __slots__ = ("function", "spent", "spec", "source", "key", "out_shape", "names", "widths", "checked",
                 "building")

    def __init__(self):
        self.function = None
        self.building = False
        self.spent = 0.0
        self.spec = None
        self.source = None
        self.key = None
        self.out_shape = ()
        self.names = ()
        self.widths = ()
        self.checked = False


def slot(robot, name) -> Slot:
    """The :class:`Slot` of the function ``name`` of ``robot`` (made on first use)."""
    slots = robot.cache.kernels
    found = slots.get(name)
    if found is None:
        found = slots.setdefault(name, Slot())
    return found


def _ensure(robot, make_spec, slot: Slot, force: bool) -> None:
    """Load the kernel if cached (first call), or compile it once it pays (``force``)."""
    chain = toolchain()
    if not chain.usable:
        return
    if not force and not math.isfinite(compile_after()):
        slot.checked = True     # never compile: the Python tape, without even looking for a cached module
        return
    with _LOCK:
        if slot.function is not None:
            return
        if slot.spec is None:
            spec = make_spec()
            if spec is None:
                slot.checked = True
                return
            slot.spec = spec
            slot.out_shape = tuple(spec.out_shape)
            slot.names = tuple(name for name, _ in spec.inputs)
            slot.widths = tuple(width for _, width in spec.inputs)
            slot.source = c_source(spec)
            slot.key = _key(slot.source, chain)
        function = _MODULES.get(slot.key)
        problem = "" if function is not None else cache_problem()
        if problem:
            _refuse(problem)
            slot.spec = None              # no compile either: the Python tape
        elif function is None:
            module = f"_spacedyn_{slot.key[:24]}"
            final = cache_dir() / f"{module}{importlib.machinery.EXTENSION_SUFFIXES[0]}"
            if final.is_file():
                function = _load(final, module, slot.key)
            if function is None and force:
                function = _build(slot.source, slot.key, chain)
            if function is not None:
                _MODULES[slot.key] = function
        if function is not None:
            slot.function = function
            slot.spec = None              # the tape is no longer needed
        slot.checked = True


#: False once the python backend is chosen (:func:`set_backend`, ``SPACEDYN_BACKEND=python``): the one
#: flag the hot path of :func:`spacedyn.backends.dispatch.run` reads besides the robot's slot.
ENABLED = True


def call(robot, name, args, make_spec):
    """The compiled function ``name`` of ``robot`` on ``args`` (numpy arrays or anything array-like), or None.

    None means: use the Python tape (the backend is python, the kernel is not compiled yet, the
    inputs are symbolic, or M is not positive definite for a solve). ``make_spec()`` records the
    :class:`KernelSpec` when the kernel is first needed. The result's units and frames are those of
    the function's (see :mod:`spacedyn.numeric`). The hot path (a compiled kernel on float64 arrays) is
    :func:`spacedyn.backends.dispatch.run`'s; this is everything else.
    """
    if not toolchain().usable:
        if not getattr(robot, "is_symbolic", False):
            slot(robot, name)          # for backend_info(robot): this function runs on the Python tape
        return None
    found = robot.cache.kernels.get(name)
    if found is None or not found.checked:
        if getattr(robot, "is_symbolic", False):
            return None
        found = slot(robot, name)
        _ensure(robot, make_spec, found, force=compile_after() == 0)
    function = found.function
    if function is None:
        if found.spec is not None and found.spent >= compile_after() and toolchain().usable:
            if compile_after() == 0:
                _ensure(robot, make_spec, found, force=True)
                function = found.function
            else:
                _compile_in_background(found)
        if function is None:
            return None
    status = function(*args)
    if type(status) is not int:
        return status
    one_state = np.ndim(args[0]) == 1
    if status == NOT_FAST:
        arrays = _normalise(robot, found.names, args, found.widths)
        if arrays is None:
            return None
        one_state = arrays[0].ndim == 1
        status = function(*arrays)
        if type(status) is not int:
            return status
    if status == SINGULAR:
        return None            # the Python path decides (np.linalg.solve)
    if status == ZERO_QUATERNION:
        raise ValueError("pose: the orientation quaternion is zero" if one_state
                         else "pose: an orientation quaternion is zero")
    if 1 <= status <= len(found.names):
        raise ValueError(f"{found.names[status - 1]} holds non-finite values")
    raise RuntimeError(f"internal: the compiled {name} returned status {status}")  # pragma: no cover


def _compile_in_background(slot) -> None:
    """Compile a kernel that has paid for itself in a thread: the caller (a slider of the designer, a
    user's loop) goes on on the Python tape and switches to the compiled code when it is ready."""
    with _LOCK:
        if slot.building or slot.function is not None:
            return
        slot.building = True
        source, key = slot.source, slot.key

    def build():
        try:
            function = _MODULES.get(key) or _build(source, key, toolchain())  # gcc runs outside the lock
        except Exception:  # noqa: BLE001 - a failed compile leaves the Python tape in place
            function = None
        with _LOCK:
            if function is not None:
                _MODULES[key] = function
                slot.function, slot.spec = function, None
            slot.building = False
            slot.spent = -math.inf if function is None else slot.spent  # do not try again

    threading.Thread(target=build, daemon=True, name="spacedyn-compile").start()


def warm(robot, name, make_spec) -> bool:
    """Compile the function ``name`` for ``robot`` now (a simulation: the loop that pays), unless compiling
    is off (``SPACEDYN_COMPILE_AFTER=inf``, or no compiler). True if the kernel is compiled code."""
    if getattr(robot, "is_symbolic", False) or not toolchain().usable:
        return False
    found = slot(robot, name)
    _ensure(robot, make_spec, found, force=math.isfinite(compile_after()))
    return found.function is not None


def spend(robot, name, seconds):
    """Add ``seconds`` [s] spent on the Python tape for the function ``name`` (it decides when compiling pays)."""
    found = robot.cache.kernels.get(name)
    if found is not None:
        found.spent += seconds


def _normalise(robot, names, args, widths):
    """The inputs checked as the Python backend checks them, as contiguous float64 (N, w) or (w,)."""
    from spacedyn.core.scalars import prepare

    mode, _ = prepare(robot, dict(zip(names, args)), dict(zip(names, widths)))
    if mode.symbolic:
        return None
    lead = () if mode.batch is None else (mode.batch,)
    return [np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=float), lead + (w,)))
            for a, w in zip(args, widths)]


def timer():
    """A monotonic clock [s] (``time.perf_counter``) for :func:`spend`."""
    return time.perf_counter()


__all__ = ["ENABLED", "KernelSpec", "Slot", "backend_info", "cache_dir", "cache_problem", "call", "find_compiler",
           "key_path", "run_compiler", "set_backend", "slot", "spend", "timer", "warm"]
