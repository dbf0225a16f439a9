"""The C text of one compiled kernel: a recorded tape as a CPython extension module.

:func:`c_source` prints the operations of a :class:`KernelSpec`'s tape (the operator map of the C code
generator, :data:`spacedyn.backends.codegen.common.BINARY_OPERATORS`) as straight-line C inside a loop
over the states of a batch, with the checks (non-finite inputs, a zero quaternion), the post-processing
(a symmetric matrix from its lower triangle; a Cholesky solve; the free-floating simulator's state rate)
and the ``METH_FASTCALL`` wrapper on numpy arrays. Building, caching and calling the module are
:mod:`spacedyn.backends.compiled`'s. Units are those of the recorded function (SI throughout).
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from spacedyn.backends.codegen.common import BINARY_OPERATORS, literal, operand
from spacedyn.core.scalars import REST_BAND

#: The status a kernel returns instead of an array: inputs it does not take as they are (lists, other
#: dtypes, broadcasting: the caller converts them), a mass matrix that is not positive definite, a zero
#: quaternion. ``1 + k`` means input k holds non-finite values.
NOT_FAST = -1
SINGULAR = 100
ZERO_QUATERNION = 101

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


_STEM = re.compile(r"^([a-z_]+?)(\d+)$")
MODULE_NAME = "@MODULE@"


def c_source(spec: KernelSpec) -> str:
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
        if op in BINARY_OPERATORS:
            expr = f"{ref(a)} {BINARY_OPERATORS[op]} {ref(b)}"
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

    band = literal(REST_BAND)
    lines = ["#define PY_SSIZE_T_CLEAN", "#include <Python.h>", "#define NPY_NO_DEPRECATED_API NPY_1_7_API_VERSION",
             "#include <numpy/arrayobject.h>", "#include <math.h>", "",
             f"/* sign(x) with the friction model's rest band: 0 for |x| <= {band}, as the tape's sign. */",
             f"static double sd_sign(double x) {{ return (double)((x > {band}) - (x < -{band})); }}", ""]
    if spec.post == "solve":
        lines += CHOLESKY.splitlines() + [""]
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
                  f"        if (!(norm > 0.0)) return {ZERO_QUATERNION};",
                  f"        const double o[4] = {{{p}[3] / norm, {p}[4] / norm, {p}[5] / norm, {p}[6] / norm}};"]
    if spec.post == "solve":
        lines.append(f"        double A[{size * size}];")
    if spec.rate is not None:
        lines.append(f"        double nu[{size}];")
    lines += body + stores
    if spec.post == "solve" and spec.rate is None:
        lines.append(f"        if (sd_cholesky_solve({size}, A, y)) return {SINGULAR};")
    elif spec.post == "solve":
        lines += rate_lines(spec.rate, index)
    lines += ["    }", "    return 0;", "}", ""]
    out_ndim = len(spec.out_shape)
    nin = len(widths)
    dims = ", ".join(str(d) for d in spec.out_shape)
    lines += [
        "/* run(*inputs) -> a new float64 array, or an int status: -1 for inputs that are not C-contiguous",
        "   float64 arrays of the right shapes (the caller converts them), 1 + k for a non-finite input k,",
        f"   {SINGULAR} for a mass matrix that is not positive definite, {ZERO_QUATERNION} for a zero quaternion. */",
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
        f'static struct PyModuleDef module = {{PyModuleDef_HEAD_INIT, "{MODULE_NAME}", NULL, -1, methods}};',
        "",
        f"PyMODINIT_FUNC PyInit_{MODULE_NAME}(void)",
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


def rate_lines(n, index):
    """The state rate of :func:`spacedyn.floating.simulate_floating` (torque-driven) from nu_dot.

    State Y = [pose (7), twist (6), q (n), qd (n), work, base work]; its rate is [v_b, the quaternion
    rate 1/2 (omega_b, 0) * quat, nu_dot[:6], qd, nu_dot[6:], tau . qd, base_wrench . twist]."""
    Y, tau, wb = f"x{index['y']}", f"x{index['tau']}", f"x{index['base_wrench']}"
    qd = 13 + n
    lines = [f"        if (sd_cholesky_solve({6 + n}, A, nu)) return {SINGULAR};",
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


CHOLESKY = """\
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

