"""The compiled backend: the recorded tapes as C, compiled once, called for one state or a batch.

Every numeric function of :mod:`spacedyn.numeric.fixed` and :mod:`spacedyn.floating` is traced onto a
:class:`~spacedyn.core.tape.Tape` (the shared Newton-Euler recursion). The Python backend compiles that
tape into straight-line Python; this backend prints the *same* tape as C (the operations of the C
code generator, :mod:`spacedyn.backends.codegen.c`), wraps it in a small CPython extension (one function,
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
import importlib.machinery
import importlib.util
import math
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig
import tempfile
import threading
import time
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from spacedyn.backends.codegen.c import _BINARY
from spacedyn.backends.codegen.common import operand

#: Bumped when the generated wrapper's calling convention changes (part of every cache key).
ABI = 2
FLAGS = ("-O2", "-shared", "-fPIC", "-ffp-contract=off", "-fno-math-errno")
DEFAULT_COMPILE_AFTER = 0.2    # seconds spent on the Python tape before a function is compiled

_NOT_FAST = -1
_SINGULAR = 100
_ZERO_QUATERNION = 101


@dataclass
class KernelSpec:
    """What to compile: the recorded ``outputs`` of ``tape`` as a function of named inputs.

    ``inputs``: ((public name, width), ...) in call order. ``stems``: tape input stem -> public
    name (the tape's ``q0``, ``qd3``, ``w5`` ...). ``quaternion``: the public name of a pose (7,)
    whose last four entries, normalised, are the tape's ``o`` inputs. ``post``: ``plain`` (the
    outputs are the result, shape ``out_shape``), ``sym`` (the outputs are the lower triangle of a
    ``size`` x ``size`` symmetric matrix, column by column) or ``solve`` (the lower triangle, then a
    bias b; the result is M^-1 (r - b) with r the concatenation of ``rhs``: (public name or None
    for zeros, width) pairs).
    """

    name: str
    tape: object
    outputs: list
    inputs: tuple
    stems: dict
    out_shape: tuple
    post: str = "plain"
    size: int = 0
    rhs: tuple = ()
    quaternion: str | None = None
    rate: int | None = None     # solve: the result is the free-floating simulator's state rate (n joints)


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
    global _USE
    _STATE["forced"] = name
    _STATE["toolchain"] = None
    _USE = requested() != "python"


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


def _find_toolchain() -> Toolchain:
    text = os.environ.get("CC")
    if text:
        command = shlex.split(text)
        if not command or shutil.which(command[0]) is None:
            return Toolchain(reason=f"the compiler CC={text!r} was not found")
    else:
        found = shutil.which("cc") or shutil.which("gcc")
        if found is None:
            return Toolchain(reason="no C compiler (cc or gcc) on the PATH; set CC to use one")
        command = [found]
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
    global _USE
    with _LOCK:
        if _STATE["toolchain"] is None:
            _USE = requested() != "python"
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
    Python tape is used, empty for the compiled backend.
    """
    chain = toolchain()
    info = {
        "backend": "compiled" if chain.usable else "python",
        "reason": chain.reason,
        "compiler": " ".join(chain.command) + (f" ({chain.identity})" if chain.identity else ""),
        "flags": " ".join(FLAGS),
        "cache_dir": str(cache_dir()),
        "compile_after_s": compile_after(),
    }
    if robot is not None:
        slots = robot.__dict__.get("_kernels", {})
        info["functions"] = {key: ("compiled" if slot.function is not None else "python")
                             for key, slot in sorted(slots.items())}
    return info


# --------------------------------------------------------------------------------------------
# C source
# --------------------------------------------------------------------------------------------

_STEM = re.compile(r"^([a-z_]+?)(\d+)$")
_MODULE_NAME = "@MODULE@"


def _c_source(spec: KernelSpec) -> str:
    """The extension module's source for one kernel (module name left as a placeholder)."""
    tape = spec.tape
    index = {name: k for k, (name, _) in enumerate(spec.inputs)}
    widths = [w for _, w in spec.inputs]
    names: dict = {}
    body = []

    def ref(x):
        if not hasattr(x, "index"):
            return operand(float(x))
        op, arg, _ = tape.ops[x.index]
        if op == "input":
            stem, k = _STEM.match(arg).groups()
            if stem == "o":
                return f"o[{k}]"
            source = spec.stems[stem]
            name, offset = (source, 0) if isinstance(source, str) else source
            return f"x{index[name]}[{offset + int(k)}]"
        return names[x.index]

    for k in tape.live(spec.outputs):
        op, a, b = tape.ops[k]
        if op == "input":
            continue
        if op in _BINARY:
            expr = f"{ref(a)} {_BINARY[op]} {ref(b)}"
        elif op == "neg":
            expr = f"-{ref(a)}"
        elif op == "sign":
            expr = f"sd_sign({ref(a)})"
        elif op in ("sin", "cos"):
            expr = f"{op}({ref(a)})"
        else:  # pragma: no cover - the recursion records only these
            raise ValueError(f"internal: operation {op!r} has no C form here")
        names[k] = f"t{len(names)}"
        body.append(f"        const double {names[k]} = {expr};")

    size = spec.size
    stores = []
    if spec.post == "plain":
        out_size = len(spec.outputs)
        stores = [f"        y[{i}] = {ref(v)};" for i, v in enumerate(spec.outputs)]
    elif spec.post == "sym":
        out_size = size * size
        position = 0
        for j in range(size):
            for i in range(j, size):
                value = ref(spec.outputs[position])
                stores.append(f"        y[{i * size + j}] = {value};")
                if i != j:
                    stores.append(f"        y[{j * size + i}] = {value};")
                position += 1
    else:  # solve: A lower triangle (row-major), b = rhs - bias
        out_size = size if spec.rate is None else 13 + 2 * spec.rate + 2
        position = 0
        for j in range(size):
            for i in range(j, size):
                stores.append(f"        A[{i * size + j}] = {ref(spec.outputs[position])};")
                position += 1
        offset = 0
        for name, width in spec.rhs:
            for c in range(width):
                bias = ref(spec.outputs[position])
                applied = f"x{index[name]}[{c}]" if name is not None else "0.0"
                stores.append(f"        {'y' if spec.rate is None else 'nu'}[{offset}] = {applied} - ({bias});")
                offset += 1
                position += 1

    lines = ["#define PY_SSIZE_T_CLEAN", "#include <Python.h>", "#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION",
             "#include <numpy/arrayobject.h>", "#include <math.h>", "",
             "static double sd_sign(double x) { return (double)((x > 0.0) - (x < 0.0)); }", ""]
    if spec.post == "solve":
        lines += _CHOLESKY.splitlines() + [""]
    lines += [f"/* {spec.name}: {len(body)} operations per state. */",
              "static int kernel(Py_ssize_t count, const double **in, double *out)", "{",
              "    Py_ssize_t k;", "    int i;", "    (void)i;",
              "    for (k = 0; k < count; ++k) {"]
    for g, w in enumerate(widths):
        lines.append(f"        const double *x{g} = in[{g}] + k * {w};")
    lines.append(f"        double *y = out + k * {out_size};")
    for g, w in enumerate(widths):
        lines.append(f"        for (i = 0; i < {w}; ++i) if (!isfinite(x{g}[i])) return {g + 1};")
    if spec.quaternion is not None:
        p = f"x{index[spec.quaternion]}"
        lines += [f"        const double norm = sqrt(0.0 + {p}[3] * {p}[3] + {p}[4] * {p}[4] + {p}[5] * {p}[5]"
                  f" + {p}[6] * {p}[6]);",
                  f"        if (!(norm > 0.0)) return {_ZERO_QUATERNION};",
                  f"        const double o[4] = {{{p}[3] / norm, {p}[4] / norm, {p}[5] / norm, {p}[6] / norm}};"]
    if spec.post == "solve":
        lines.append(f"        double A[{size * size}];")
    if spec.rate is not None:
        lines.append(f"        double nu[{size}];")
    lines += body + stores
    if spec.post == "solve" and spec.rate is None:
        lines.append(f"        if (sd_cholesky_solve({size}, A, y)) return {_SINGULAR};")
    elif spec.post == "solve":
        lines += _rate_lines(spec.rate, index)
    lines += ["    }", "    return 0;", "}", ""]
    out_ndim = len(spec.out_shape)
    nin = len(widths)
    dims = ", ".join(str(d) for d in spec.out_shape)
    lines += [
        "/* run(*inputs) -> a new float64 array, or an int status: -1 for inputs that are not C-contiguous",
        "   float64 arrays of the right shapes (the caller converts them), 1 + k for a non-finite input k,",
        f"   {_SINGULAR} for a mass matrix that is not positive definite, {_ZERO_QUATERNION} for a zero quaternion. */",
        "static PyObject *run(PyObject *self, PyObject *const *args, Py_ssize_t nargs)",
        "{",
        f"    static const npy_intp width[{nin}] = {{{', '.join(map(str, widths))}}};",
        f"    static const npy_intp shape[{out_ndim}] = {{{dims}}};",
        f"    const double *in[{nin}];",
        f"    npy_intp count = 1, dims[{out_ndim + 1}];",
        "    int lead = 0, g, status;",
        "    PyArrayObject *out;",
        "    (void)self;",
        f"    if (nargs != {nin}) {{",
        f'        PyErr_SetString(PyExc_TypeError, "expected {nin} arrays");',
        "        return NULL;",
        "    }",
        f"    for (g = 0; g < {nin}; ++g) {{",
        "        PyArrayObject *a;",
        "        int nd;",
        "        if (!PyArray_CheckExact(args[g])) return PyLong_FromLong(-1);",
        "        a = (PyArrayObject *)args[g];",
        "        nd = PyArray_NDIM(a);",
        "        if (PyArray_TYPE(a) != NPY_DOUBLE || !PyArray_ISCARRAY_RO(a)) return PyLong_FromLong(-1);",
        "        if (g == 0) {",
        "            if (nd != 1 && nd != 2) return PyLong_FromLong(-1);",
        "            lead = nd - 1;",
        "            count = lead ? PyArray_DIM(a, 0) : 1;",
        "        } else if (nd != lead + 1 || (lead && PyArray_DIM(a, 0) != count)) {",
        "            return PyLong_FromLong(-1);",
        "        }",
        "        if (PyArray_DIM(a, nd - 1) != width[g]) return PyLong_FromLong(-1);",
        "        in[g] = (const double *)PyArray_DATA(a);",
        "    }",
        "    dims[0] = count;",
        f"    for (g = 0; g < {out_ndim}; ++g) dims[lead + g] = shape[g];",
        f"    out = (PyArrayObject *)PyArray_SimpleNew(lead + {out_ndim}, dims, NPY_DOUBLE);",
        "    if (out == NULL) return NULL;",
        "    if (count > 64) {",
        "        Py_BEGIN_ALLOW_THREADS",
        "        status = kernel(count, in, (double *)PyArray_DATA(out));",
        "        Py_END_ALLOW_THREADS",
        "    } else {",
        "        status = kernel(count, in, (double *)PyArray_DATA(out));",
        "    }",
        "    if (status != 0) {",
        "        Py_DECREF(out);",
        "        return PyLong_FromLong(status);",
        "    }",
        "    return (PyObject *)out;",
        "}",
        "",
        "static PyMethodDef methods[] = {",
        '    {"run", (PyCFunction)(void (*)(void))run, METH_FASTCALL, "run(*inputs) -> array or status"},',
        "    {NULL, NULL, 0, NULL}",
        "};",
        f'static struct PyModuleDef module = {{PyModuleDef_HEAD_INIT, "{_MODULE_NAME}", NULL, -1, methods}};',
        "",
        f"PyMODINIT_FUNC PyInit_{_MODULE_NAME}(void)",
        "{",
        "    PyObject *m;",
        "    import_array();",
        "    m = PyModule_Create(&module);",
        '    if (m != NULL && PyModule_AddStringConstant(m, "KEY", "@KEY@") < 0) { Py_DECREF(m); return NULL; }',
        "    return m;",
        "}",
        "",
    ]
    return "\n".join(lines)


def _rate_lines(n, index):
    """The state rate of :func:`spacedyn.floating.simulate_floating` (torque-driven) from nu_dot.

    State Y = [pose (7), twist (6), q (n), qd (n), work, base work]; its rate is [v_b, the quaternion
    rate 1/2 (omega_b, 0) * quat, nu_dot[:6], qd, nu_dot[6:], tau . qd, base_wrench . twist]."""
    Y, tau, wb = f"x{index['y']}", f"x{index['tau']}", f"x{index['base_wrench']}"
    qd = 13 + n
    lines = [f"        if (sd_cholesky_solve({6 + n}, A, nu)) return {_SINGULAR};",
             f"        y[0] = {Y}[7]; y[1] = {Y}[8]; y[2] = {Y}[9];",
             f"        y[3] = 0.5 * ({Y}[6] * {Y}[10] + ({Y}[11] * {Y}[5] - {Y}[12] * {Y}[4]));",
             f"        y[4] = 0.5 * ({Y}[6] * {Y}[11] + ({Y}[12] * {Y}[3] - {Y}[10] * {Y}[5]));",
             f"        y[5] = 0.5 * ({Y}[6] * {Y}[12] + ({Y}[10] * {Y}[4] - {Y}[11] * {Y}[3]));",
             f"        y[6] = -0.5 * ({Y}[10] * {Y}[3] + {Y}[11] * {Y}[4] + {Y}[12] * {Y}[5]);",
             "        for (i = 0; i < 6; ++i) y[7 + i] = nu[i];",
             f"        for (i = 0; i < {n}; ++i) {{ y[13 + i] = {Y}[{qd} + i]; y[{qd} + i] = nu[6 + i]; }}",
             "        {",
             "            double power = 0.0, base_power = 0.0;",
             f"            for (i = 0; i < {n}; ++i) power += {tau}[i] * {Y}[{qd} + i];",
             f"            for (i = 0; i < 6; ++i) base_power += {wb}[i] * {Y}[7 + i];",
             f"            y[{qd + n}] = power;",
             f"            y[{qd + n + 1}] = base_power;",
             "        }"]
    return lines


_CHOLESKY = """\
/* Solve A x = b for a symmetric positive definite A (row-major, lower triangle read and overwritten
   by its Cholesky factor L); b is overwritten by x. Returns 1 if A is not positive definite. */
static int sd_cholesky_solve(int n, double *A, double *b)
{
    int i, j, k;
    for (j = 0; j < n; ++j) {
        double s = A[j * n + j];
        for (k = 0; k < j; ++k) s -= A[j * n + k] * A[j * n + k];
        if (!(s > 0.0)) return 1;
        s = sqrt(s);
        A[j * n + j] = s;
        for (i = j + 1; i < n; ++i) {
            double t = A[i * n + j];
            for (k = 0; k < j; ++k) t -= A[i * n + k] * A[j * n + k];
            A[i * n + j] = t / s;
        }
    }
    for (i = 0; i < n; ++i) {
        double t = b[i];
        for (k = 0; k < i; ++k) t -= A[i * n + k] * b[k];
        b[i] = t / A[i * n + i];
    }
    for (i = n - 1; i >= 0; --i) {
        double t = b[i];
        for (k = i + 1; k < n; ++k) t -= A[k * n + i] * b[k];
        b[i] = t / A[i * n + i];
    }
    return 0;
}"""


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


_TRAILER = b"SPACEDYN-SHA256:"


def _sealed(path: Path) -> bool:
    """True if the file at ``path`` ends with the sha256 of the rest (written by :func:`_seal`).

    Checked before the dynamic loader sees the file: a truncated or damaged ELF file can crash the
    process in ``dlopen`` (a bus error), which no exception handler catches."""
    try:
        data = path.read_bytes()
    except OSError:
        return False
    size = len(_TRAILER) + 32
    return (len(data) > size and data[-size:-32] == _TRAILER
            and hashlib.sha256(data[:-size]).digest() == data[-32:])


def _seal(path: Path) -> None:
    """Append the trailer :func:`_sealed` checks (the dynamic loader ignores bytes after the ELF data)."""
    data = path.read_bytes()
    with open(path, "ab") as handle:
        handle.write(_TRAILER + hashlib.sha256(data).digest())


def _load(path: Path, module: str, key: str):
    """The kernel function of the module at ``path``, or None if it does not load or is not ours."""
    if not _sealed(path):
        return None
    try:
        loader = importlib.machinery.ExtensionFileLoader(module, str(path))
        spec = importlib.util.spec_from_file_location(module, str(path), loader=loader)
        mod = importlib.util.module_from_spec(spec)
        loader.exec_module(mod)
    except (ImportError, OSError):
        return None
    if getattr(mod, "KEY", None) != key:
        return None
    return mod.run


def _build(source: str, key: str, chain: Toolchain):
    """Compile ``source`` into the cache (atomically) and return its kernel function."""
    module = f"_spacedyn_{key[:24]}"
    folder = cache_dir()
    final = folder / f"{module}{importlib.machinery.EXTENSION_SUFFIXES[0]}"
    if final.is_file():
        function = _load(final, module, key)
        if function is not None:
            return function
    folder.mkdir(parents=True, exist_ok=True, mode=0o700)
    text = source.replace(_MODULE_NAME, module).replace("@KEY@", key)
    work = Path(tempfile.mkdtemp(prefix=f".{module}.", dir=folder))
    try:
        c_file = work / f"{module}.c"
        c_file.write_text(text, encoding="ascii")
        # The temporary build is named after the module (Python needs PyInit_<name>), inside a unique folder.
        built = work / final.name
        includes = [f"-I{folder}" for folder in chain.include.split(os.pathsep)]
        command = chain.command + list(FLAGS) + includes + [c_file.name, "-o", built.name, "-lm"]
        try:
            run = subprocess.run(command, capture_output=True, text=True, timeout=600, cwd=work)
        except (OSError, subprocess.SubprocessError) as exc:
            _fail(f"the compiler failed to run: {exc}")
            return None
        if run.returncode != 0:
            message = (run.stderr or run.stdout).strip().splitlines()
            _fail(f"the C compiler failed ({' '.join(command[:1])}): {message[0] if message else run.returncode}")
            return None
        _seal(built)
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
    key = _key(_c_source(spec), chain)
    return cache_dir() / f"_spacedyn_{key[:24]}{importlib.machinery.EXTENSION_SUFFIXES[0]}"


# --------------------------------------------------------------------------------------------
# Calling
# --------------------------------------------------------------------------------------------

class _Slot:
    """One function of one robot: its compiled kernel once there is one, and the time spent without it."""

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


def _slot(robot, key) -> _Slot:
    slots = robot.__dict__.get("_kernels")
    if slots is None:
        slots = robot.__dict__.setdefault("_kernels", {})
    slot = slots.get(key)
    if slot is None:
        slot = slots.setdefault(key, _Slot())
    return slot


def _ensure(robot, key, make_spec, slot: _Slot, force: bool) -> None:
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
            spec = make_spec(robot, key)
            if spec is None:
                slot.checked = True
                return
            slot.spec = spec
            slot.out_shape = tuple(spec.out_shape)
            slot.names = tuple(name for name, _ in spec.inputs)
            slot.widths = tuple(width for _, width in spec.inputs)
            slot.source = _c_source(spec)
            slot.key = _key(slot.source, chain)
        function = _MODULES.get(slot.key)
        if function is None:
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


_NO_SLOTS: dict = {}
_USE = True             # False once the python backend is chosen (the hot path checks only this)


def call(robot, key, args, make_spec):
    """The kernel ``key`` of ``robot`` on ``args`` (numpy arrays or anything array-like), or None.

    None means: use the Python tape (the backend is python, the kernel is not compiled yet, the
    inputs are symbolic, or M is not positive definite for a solve). ``make_spec(robot, key)``
    records the :class:`KernelSpec` when the kernel is first needed.
    """
    slot = robot.__dict__.get("_kernels", _NO_SLOTS).get(key)
    if slot is not None and _USE:
        function = slot.function
        if function is not None:
            out = function(*args)               # the hot path: float64 arrays straight to C
            if type(out) is not int:
                return out
    return _call(robot, key, args, make_spec)


def _call(robot, key, args, make_spec):
    if not toolchain().usable:
        if not getattr(robot, "is_symbolic", False):
            _slot(robot, key)          # for backend_info(robot): this function runs on the Python tape
        return None
    slot = robot.__dict__.get("_kernels", _NO_SLOTS).get(key)
    if slot is None or not slot.checked:
        if getattr(robot, "is_symbolic", False):
            return None
        slot = _slot(robot, key)
        _ensure(robot, key, make_spec, slot, force=compile_after() == 0)
    function = slot.function
    if function is None:
        if slot.spec is not None and slot.spent >= compile_after() and toolchain().usable:
            if compile_after() == 0:
                _ensure(robot, key, make_spec, slot, force=True)
                function = slot.function
            else:
                _compile_in_background(slot)
        if function is None:
            return None
    status = function(*args)
    if type(status) is not int:
        return status
    one_state = np.ndim(args[0]) == 1
    if status == _NOT_FAST:
        arrays = _normalise(robot, slot.names, args, slot.widths)
        if arrays is None:
            return None
        one_state = arrays[0].ndim == 1
        status = function(*arrays)
        if type(status) is not int:
            return status
    if status == _SINGULAR:
        return None            # the Python path decides (np.linalg.solve)
    if status == _ZERO_QUATERNION:
        raise ValueError("pose: the orientation quaternion is zero" if one_state
                         else "pose: an orientation quaternion is zero")
    if 1 <= status <= len(slot.names):
        raise ValueError(f"{slot.names[status - 1]} holds non-finite values")
    raise RuntimeError(f"internal: the compiled {key} returned status {status}")  # pragma: no cover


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


def warm(robot, key, make_spec) -> bool:
    """Compile ``key`` for ``robot`` now (a simulation: the loop that pays), unless compiling is off
    (``SPACEDYN_COMPILE_AFTER=inf``, or no compiler). True if the kernel is compiled code."""
    if getattr(robot, "is_symbolic", False) or not toolchain().usable:
        return False
    slot = _slot(robot, key)
    _ensure(robot, key, make_spec, slot, force=math.isfinite(compile_after()))
    return slot.function is not None


def spend(robot, key, seconds):
    """Add time spent on the Python tape for ``key`` (it decides when compiling pays)."""
    slots = robot.__dict__.get("_kernels")
    slot = slots.get(key) if slots is not None else None
    if slot is not None:
        slot.spent += seconds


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
    return time.perf_counter()


__all__ = ["KernelSpec", "backend_info", "cache_dir", "call", "set_backend"]
