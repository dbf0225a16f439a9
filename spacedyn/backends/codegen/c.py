"""Print a :class:`~spacedyn.backends.codegen.program.Program` as C99: one header and one source.

No allocation, no globals, no dependency beyond libm; every function is straight-line code on
``double`` arrays whose dimensions the header defines. Compiles cleanly with
``gcc -std=c99 -pedantic -Wall -Wextra -Werror``.
"""

from __future__ import annotations

import re

from spacedyn.backends.codegen.common import (
    BINARY_OPERATORS,
    comment_block,
    comment_text,
    header_lines,
    literal,
    operand,
    renamed_lines,
    safe_identifiers,
)
from spacedyn.backends.codegen.program import CodegenError
from spacedyn.core.scalars import REST_BAND

#: Names a parameter's struct field may not have: C and C++ keywords, <iso646.h> operators, and the
#: macros and identifiers of the C99/C11 standard library (and POSIX's usual ones) that are, or may
#: be, object-like macros in the translation unit that includes the header.
C_KEYWORDS = frozenset("""
auto break case char const continue default do double else enum extern float for goto if inline int long
register restrict return short signed sizeof static struct switch typedef union unsigned void volatile while
_Bool _Complex _Imaginary _Alignas _Alignof _Atomic _Generic _Noreturn _Static_assert _Thread_local
bool true false complex imaginary NULL errno isnan isinf isfinite isnormal signbit fpclassify INFINITY NAN
HUGE_VAL HUGE_VALF HUGE_VALL FP_NAN FP_INFINITE FP_ZERO FP_NORMAL FP_SUBNORMAL MATH_ERRNO MATH_ERREXCEPT
math_errhandling isgreater isgreaterequal isless islessequal islessgreater isunordered
alignas alignof and and_eq asm atomic_bool bitand bitor catch char8_t char16_t char32_t class compl concept
const_cast consteval constexpr constinit co_await co_return co_yield decltype delete dynamic_cast explicit export
friend mutable namespace new noexcept noreturn not not_eq nullptr operator or or_eq private protected public
reinterpret_cast requires static_assert static_cast template this thread_local throw try typeid typename using
virtual wchar_t xor xor_eq typeof typeof_unqual
I offsetof assert stdin stdout stderr EOF BUFSIZ EDOM ERANGE EILSEQ CLOCKS_PER_SEC RAND_MAX MB_CUR_MAX
EXIT_SUCCESS EXIT_FAILURE L_tmpnam TMP_MAX FILENAME_MAX FOPEN_MAX SEEK_SET SEEK_CUR SEEK_END setjmp longjmp
va_arg va_start va_end va_copy unix linux i386 main environ
""".split())
#: Macro-like names (no lowercase letter and an underscore: ``FP_ILOGB0``, ``M_PI``, ``PANDA_DOF``),
#: errno's ``E2BIG``-like names and reserved names (``_X``, ``__x``, ``x__y``).
_MACRO_LIKE = re.compile(r"^[^a-z]*_[^a-z]*$|^E[0-9A-Z]|^_|__")


def _refused(name: str) -> bool:
    return name in C_KEYWORDS or bool(_MACRO_LIKE.search(name))


def fields(program) -> dict:
    """Parameter name -> struct field: the robot file's name when it is a safe C identifier,
    else ``p_`` and an ASCII spelling (``μ`` -> ``p_u03bc``, ``errno`` -> ``p_errno``)."""
    return safe_identifiers(program.parameters, _refused, limit=60)


def _check_names(program):
    if not re.fullmatch(r"[a-z][a-z0-9_]*", program.prefix):  # pragma: no cover - identifier() makes it so
        raise CodegenError(f"internal: the prefix {program.prefix!r} is not a C identifier")


class _Names:
    def __init__(self, program):
        self.fields = fields(program)
        self.p = program.prefix
        self.P = program.prefix.upper()
        self.dof = f"{self.P}_DOF"
        self.params_type = f"{self.p}_params"


def _arg(group, names, const=True):
    size = {"q": names.dof, "qd": names.dof, "qdd": names.dof, "f_ext": "6"}[group]
    return f"{'const ' if const else ''}double {group}[{size}]"


def _output_arg(function, names):
    size = {"tau": names.dof, "M": f"{names.dof} * {names.dof}", "V": names.dof, "G": names.dof,
            "F": names.dof, "T": "16", "J": f"6 * {names.dof}", "Y": f"{names.dof} * 10 * {names.dof}"}[function.output]
    return f"double {function.output}[{size}]"


def _prototype(name, inputs, function, program, names, static=False):
    args = ([f"const {names.params_type} *p"] if program.parameters else []) + \
        [_arg(g, names) for g in inputs] + [_output_arg(function, names)]
    return f"{'static ' if static else ''}void {name}({', '.join(args)})"


def _statements(function, program, names, inputs):
    """The body of one function: unused-argument casts, the operations, the output stores."""
    used = function.used_inputs()
    lines = []
    for group in inputs:
        if group not in used:
            lines.append(f"    (void){group};")
    if program.parameters and "p" not in used:
        lines.append("    (void)p;")
    param_names = [names.fields[k] for k in program.parameters]

    def ref(r):
        kind = r[0]
        if kind == "c":
            return operand(r[1])
        if kind == "in":
            return f"p->{param_names[r[2]]}" if r[1] == "p" else f"{r[1]}[{r[2]}]"
        return f"t{r[1]}"

    for o in function.body:
        if o.op in BINARY_OPERATORS:
            expr = f"{ref(o.args[0])} {BINARY_OPERATORS[o.op]} {ref(o.args[1])}"
        elif o.op == "neg":
            expr = f"-{ref(o.args[0])}"
        elif o.op == "pow":
            expr = f"pow({ref(o.args[0])}, {ref(o.args[1])})"
        elif o.op == "sign":
            expr = f"{names.p}_sign({ref(o.args[0])})"
        else:
            expr = f"{o.op}({ref(o.args[0])})"
        lines.append(f"    const double t{o.dest} = {expr};")
    out = function.output
    for k, r in enumerate(function.outputs):
        lines.append(f"    {out}[{k}] = {ref(r)};")
    return lines


def _signatures(program, names):
    n = names.dof
    p = f"const {names.params_type} *p, " if program.parameters else ""
    return [
        f"void {names.p}_tau({p}const double q[{n}], const double qd[{n}], const double qdd[{n}],",
        f"    const double f_ext[6], double tau[{n}]);   f_ext may be NULL: no wrench",
        f"void {names.p}_M({p}const double q[{n}], double M[{n} * {n}]);",
        f"void {names.p}_V({p}const double q[{n}], const double qd[{n}], double V[{n}]);",
        f"void {names.p}_G({p}const double q[{n}], double G[{n}]);",
        f"void {names.p}_F({p}const double qd[{n}], double F[{n}]);",
        f"void {names.p}_pose({p}const double q[{n}], double T[16]);",
        f"void {names.p}_J({p}const double q[{n}], double J[6 * {n}]);",
    ]


def _layout(program, names):
    lines = [f"C: {names.dof} = {program.dof}; matrices are row-major arrays: M[i * {names.dof} + j],",
             f"T[4 * i + j], J[{names.dof} * i + j] (row i, column j, from 0). The inputs are only read,",
             "the outputs only written; no allocation, no global state (thread-safe), libm only (-lm)."]
    if program.parameters:
        renamed = renamed_lines(names.fields, "These struct fields")
        lines.append(f"Parameters: a {names.params_type} struct (fields named as in the robot file"
                     + (", but for those below" if renamed else "")
                     + f"); {names.P}_PARAMS_DEFAULT initialises one with the defaults.")
        lines += renamed
    return lines


def emit(program) -> dict:
    """``{PREFIX_dynamics.h: text, PREFIX_dynamics.c: text}``."""
    _check_names(program)
    names = _Names(program)
    header = comment_block(header_lines(program, "C99", _signatures(program, names), _layout(program, names)),
                           " *")
    header = "/*\n" + header + " */\n"
    guard = f"{names.P}_DYNAMICS_H"
    h = [header, f"#ifndef {guard}", f"#define {guard}", "",
         "/* Number of joints n. */", f"#define {names.dof} {program.dof}", ""]
    if program.parameters:
        h += ["/* Parameters kept as inputs (SI units, as in the robot file). */",
              f"typedef struct {names.params_type} {{"]
        h += [f"    double {names.fields[name]};   /* "
              + comment_text((f"{name}, " if names.fields[name] != name else "") + f"default {literal(v)}") + " */"
              for name, v in program.parameters.items()]
        h += [f"}} {names.params_type};", "",
              f"/* Initialiser with the default values: {names.params_type} p = {names.P}_PARAMS_DEFAULT; */",
              f"#define {names.P}_PARAMS_DEFAULT {{ "
              + ", ".join(literal(v) for v in program.parameters.values()) + " }", ""]
    h += ["#ifdef __cplusplus", 'extern "C" {', "#endif", ""]
    docs = {"tau": "Joint torques/forces tau [N m or N] = M qdd + V + G + F + J^T f_ext.\n"
                   "   f_ext: wrench the end-effector exerts on the environment (base axes, about the tool\n"
                   "   origin) [N, N m], or NULL for none.",
            "M": f"Mass matrix M(q), row-major, symmetric: M[i * {names.dof} + j].",
            "V": "Centrifugal and Coriolis torques V(q, qd) [N m or N].",
            "G": "Gravity torques G(q) [N m or N].",
            "F": "Joint friction F(qd) = viscous qd + coulomb sign(qd) [N m or N],\n"
                 f"   sign(qd) = 0 for |qd| <= {literal(REST_BAND)} (the rest band).",
            "pose": "Tool pose T(0,T), 4x4 homogeneous, row-major: T[4 * i + j].",
            "J": f"Tool-origin geometric Jacobian, rows [linear; angular], base axes: J[{names.dof} * i + j].",
            "Y": f"Dynamic regressor, tau - F = Y pi, row-major: Y[10 * {names.dof} * i + k]; pi per link XX, XY,\n"
                 "   XZ, YY, YZ, ZZ (inertia about the link frame origin), MX, MY, MZ, M (spacedyn.numeric.regressor)."}
    functions = program.functions
    extra = ("Y",) if "Y" in functions else ()
    for key in ("tau", "M", "V", "G", "F", "pose", "J") + extra:
        function = functions[key]
        inputs = ("q", "qd", "qdd", "f_ext") if key == "tau" else function.inputs
        h.append("/* " + "\n   ".join(comment_text(line.strip()) for line in docs[key].splitlines()) + " */")
        h.append(_prototype(f"{names.p}_{key}", inputs, function, program, names) + ";")
        h.append("")
    h += ["#ifdef __cplusplus", "}", "#endif", "", f"#endif /* {guard} */", ""]

    c = [header, "#include <math.h>", "#include <stddef.h>", "", f'#include "{names.p}_dynamics.h"', ""]
    if any(f.uses("sign") for f in functions.values()):
        band = literal(REST_BAND)
        c += [f"/* sign(x) for Coulomb friction: -1, 0 or 1, 0 for |x| <= {band} (the rest band [rad/s or m/s]). */",
              f"static double {names.p}_sign(double x)", "{",
              f"    return (double)((x > {band}) - (x < -{band}));", "}", ""]
    for key in ("tau", "tau_f"):
        function = functions[key]
        c.append(_prototype(f"{names.p}_{key}_body", function.inputs, function, program, names, static=True))
        c.append("{")
        c += _statements(function, program, names, function.inputs)
        c += ["}", ""]
    pass_p = "p, " if program.parameters else ""
    c.append(_prototype(f"{names.p}_tau", ("q", "qd", "qdd", "f_ext"), functions["tau"], program, names))
    c += ["{",
          "    if (f_ext == NULL) {",
          f"        {names.p}_tau_body({pass_p}q, qd, qdd, tau);",
          "    } else {",
          f"        {names.p}_tau_f_body({pass_p}q, qd, qdd, f_ext, tau);",
          "    }",
          "}", ""]
    for key in ("M", "V", "G", "F", "pose", "J") + extra:
        function = functions[key]
        c.append(_prototype(f"{names.p}_{key}", function.inputs, function, program, names))
        c.append("{")
        c += _statements(function, program, names, function.inputs)
        c += ["}", ""]
    return {f"{names.p}_dynamics.h": "\n".join(h), f"{names.p}_dynamics.c": "\n".join(c)}
