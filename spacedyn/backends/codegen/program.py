"""Language-neutral straight-line programs, recorded from the shared recursion.

Each generated function (tau, M, V, G, F, the tool pose, the Jacobian) is the
Newton-Euler or kinematics code of the library run once on
:class:`spacedyn.core.tape.Var` scalars: the tape folds constants and structural
zeros, shares repeated subexpressions (hash-consing) and the live operations
that the outputs need are kept, in order. That list of operations, a
:class:`Function`, is what each language's printer writes out; no closed form
is ever expanded.

Named robot parameters that the user keeps symbolic become inputs ``p``: each
value of the evaluated chain (a sympy expression over the parameter symbols)
is lifted onto the tape node by node, so the parameter arithmetic (``m1*L1**2/12``)
is computed once at the top of each function and shared like the rest.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import sympy as sp

from spacedyn.algorithms import crba
from spacedyn.algorithms.kinematics import jacobian_columns
from spacedyn.algorithms.newton_euler import friction, torques
from spacedyn.core import tape as tp
from spacedyn.core.expressions import as_expr
from spacedyn.core.scalars import Mode
from spacedyn.model.chain import chain_frames, compose, plain_number
from spacedyn.model.robot import Robot

#: Operations a program may contain, with their arity. ``pow`` has a constant exponent.
OPERATIONS = {"add": 2, "sub": 2, "mul": 2, "div": 2, "neg": 1, "sin": 1, "cos": 1, "tan": 1,
              "sqrt": 1, "exp": 1, "pow": 2, "sign": 1}

_MODE = Mode(False, None, tp.sin, tp.cos, tp.sign)
_INPUT = re.compile(r"^(qdd|qd|q|w|p)(\d+)$")
_GROUP = {"q": "q", "qd": "qd", "qdd": "qdd", "w": "f_ext", "p": "p"}


class CodegenError(ValueError):
    """The robot cannot be turned into code as asked (the message says why and what to change)."""


# ------------------------------------------------------------------------------------------------
# The program
# ------------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Op:
    """``t[dest] = op(args)``; each arg is ``("in", group, k)``, ``("t", k)`` or ``("c", value)``."""

    dest: int
    op: str
    args: tuple


@dataclass
class Function:
    """One straight-line function: inputs, the operations in order, and the output entries.

    ``inputs`` are the argument groups in call order (``q``, ``qd``, ``qdd``,
    ``f_ext``; the parameters ``p`` are passed separately when kept). ``shape``
    is the output's shape and ``outputs`` its entries, row-major, each a ref as
    in :class:`Op`.
    """

    name: str
    inputs: tuple
    output: str
    shape: tuple
    body: list
    outputs: list
    uses_parameters: bool = False

    @property
    def operations(self) -> int:
        """Operations after constant folding, sharing and dead-code elimination."""
        return len(self.body)

    def uses(self, op: str) -> bool:
        return any(o.op == op for o in self.body)

    def used_inputs(self) -> set:
        """The input groups that some operation or output reads."""
        groups = set()
        for ref in [a for o in self.body for a in o.args] + list(self.outputs):
            if ref[0] == "in":
                groups.add(ref[1])
        return groups


#: The public functions: name -> (inputs, output name, documentation). ``tau`` is emitted from two
#: bodies, ``tau`` (no wrench) and ``tau_f`` (with ``f_ext``).
SIGNATURES = {
    "tau": (("q", "qd", "qdd", "f_ext"), "tau", "joint torques/forces tau = M qdd + V + G + F + J^T f_ext"),
    "M": (("q",), "M", "joint-space inertia (mass) matrix M(q), symmetric"),
    "V": (("q", "qd"), "V", "centrifugal and Coriolis torques V(q, qd) (tau at qdd = 0, no gravity)"),
    "G": (("q",), "G", "gravity torques G(q) (tau at rest)"),
    "F": (("qd",), "F", "joint friction F(qd) = viscous qd + coulomb sign(qd)"),
    "pose": (("q",), "T", "tool pose T(0,T) in the base frame, 4x4 homogeneous"),
    "J": (("q",), "J", "geometric Jacobian of the tool origin, rows [linear; angular], base axes"),
}
PUBLIC = tuple(SIGNATURES)


@dataclass
class Program:
    """Every function of one robot, with what the headers of the generated files say."""

    robot: Robot
    prefix: str
    dof: int
    joint_types: tuple
    parameters: dict            # kept symbolic: name -> default value, in input order
    folded: dict                # folded in: name -> value
    functions: dict             # name -> Function (tau, tau_f, M, V, G, F, pose, J)
    source: dict = field(default_factory=dict)   # label, sha256, note (see spacedyn.codegen.source_info)

    @property
    def operations(self) -> dict:
        """Operation count of each function body (``tau`` without and ``tau_f`` with f_ext)."""
        return {name: f.operations for name, f in self.functions.items()}


# ------------------------------------------------------------------------------------------------
# Recording
# ------------------------------------------------------------------------------------------------

def _record(tape, op, a, b=None):
    """Record ``op`` on the tape (hash-consed like the tape's own operations)."""
    return tape._record(op, a, b)  # noqa: SLF001  (the tape's memoising recorder, same package)


def div(a, b):
    if not isinstance(a, tp.Var) and not isinstance(b, tp.Var):
        return a / b
    if not isinstance(b, tp.Var):
        if b == 1:
            return a
        if b == -1:
            return -a
    if not isinstance(a, tp.Var) and a == 0:
        return 0
    tape = (a if isinstance(a, tp.Var) else b).tape
    return _record(tape, "div", a, b)


def _unary(op, function):
    def apply(x):
        if isinstance(x, tp.Var):
            return _record(x.tape, op, x)
        return function(x)
    apply.__name__ = op
    return apply


sqrt = _unary("sqrt", math.sqrt)
tan = _unary("tan", math.tan)
exp = _unary("exp", math.exp)


def power(x, exponent):
    """x ** exponent: integer exponents as products (and one division), half-integers with sqrt."""
    if not isinstance(x, tp.Var):
        return x ** exponent
    if float(exponent).is_integer():
        k = int(exponent)
        if k == 0:
            return 1
        result, base, m = 1, x, abs(k)
        while m:
            if m & 1:
                result = base * result
            m >>= 1
            if m:
                base = base * base
        return result if k > 0 else div(1, result)
    if float(2 * exponent).is_integer():
        return power(sqrt(x), int(2 * exponent))
    return _record(x.tape, "pow", x, float(exponent))


class _Lifter:
    """Lift sympy expressions over the parameter symbols onto a tape (memoised per expression)."""

    def __init__(self, symbols: dict, folded: dict):
        self.symbols = symbols      # sympy Symbol -> Var
        self.folded = folded        # sympy Symbol -> sympy number
        self.memo: dict = {}

    def __call__(self, value):
        if isinstance(value, (int, float)):
            return value
        expr = as_expr(value).xreplace(self.folded)
        if not expr.free_symbols:
            return plain_number(expr)
        return self.walk(expr)

    def walk(self, e):
        if e in self.memo:
            return self.memo[e]
        if not e.free_symbols:
            out = plain_number(e)
        elif e.is_Symbol:
            if e not in self.symbols:
                raise CodegenError(f"the name {e} is neither a kept nor a folded parameter")
            out = self.symbols[e]
        elif e.is_Add:
            out = 0
            for term in e.args:
                out = out + self.walk(term)
        elif e.is_Mul:
            out = 1
            for factor in e.args:
                out = out * self.walk(factor)
        elif e.is_Pow:
            base, exponent = e.args
            if exponent.free_symbols:
                if base == sp.E:
                    out = exp(self.walk(exponent))
                else:
                    raise CodegenError(f"cannot generate code for {e}: the exponent must be a number")
            else:
                out = power(self.walk(base), float(exponent))
        elif isinstance(e, sp.exp):
            out = exp(self.walk(e.args[0]))
        elif isinstance(e, (sp.sin, sp.cos, sp.tan)):
            function = {sp.sin: tp.sin, sp.cos: tp.cos, sp.tan: tan}[type(e)]
            out = function(self.walk(e.args[0]))
        else:
            raise CodegenError(f"cannot generate code for the parameter expression {e} "
                               f"({type(e).__name__} is not supported)")
        self.memo[e] = out
        return out


class _Recorder:
    """Fresh tapes with the robot's chain on them (numbers, or lifted parameter expressions)."""

    def __init__(self, robot: Robot, kept: list):
        self.robot = robot
        self.kept = kept
        self.n = robot.dof
        if kept:
            symbolic = robot.symbolic()
            self.base = symbolic.chain()
            symbols = symbolic.symbols
            values = symbolic.values
            self.kept_symbols = [symbols[name] for name in kept]
            self.folded = {s: v for s, v in values.items() if s.name not in kept}
        else:
            self.base = robot.numeric().chain()

    def tape(self):
        tape = tp.Tape()
        if not self.kept:
            return tape, self.base
        inputs = tape.inputs("p", len(self.kept))
        lift = _Lifter(dict(zip(self.kept_symbols, inputs)), self.folded)
        return tape, self.base.map(lift, symbolic=False)


def _linearise(tape, name, inputs, output, shape, values) -> Function:
    """The live operations that ``values`` need, in recording order, as a :class:`Function`."""
    temp, body = {}, []
    uses_parameters = False

    def ref(x):
        nonlocal uses_parameters
        if not isinstance(x, tp.Var):
            return ("c", float(x))
        op, arg, _ = tape.ops[x.index]
        if op == "input":
            stem, k = _INPUT.match(arg).groups()
            uses_parameters |= stem == "p"
            return ("in", _GROUP[stem], int(k))
        return ("t", temp[x.index])

    for k in tape.live(values):
        op, a, b = tape.ops[k]
        if op == "input":
            continue
        if op not in OPERATIONS:  # pragma: no cover - the recursion records only known operations
            raise CodegenError(f"internal: unknown recorded operation {op!r}")
        args = (ref(a),) if OPERATIONS[op] == 1 else (ref(a), ref(b))
        temp[k] = len(body)
        body.append(Op(len(body), op, args))
    outputs = [ref(v) for v in values]
    return Function(name=name, inputs=inputs, output=output, shape=shape, body=body, outputs=outputs,
                    uses_parameters=uses_parameters)


def _functions(recorder: _Recorder) -> dict:
    n = recorder.n
    out = {}

    def new():
        tape, chain = recorder.tape()
        return tape, chain, tape.inputs("q", n)

    for key in ("tau", "tau_f"):
        tape, chain, q = new()
        qd, qdd = tape.inputs("qd", n), tape.inputs("qdd", n)
        w = tape.inputs("w", 6) if key == "tau_f" else None
        values = torques(chain, q, qd, qdd, _MODE, f_ext=w)
        inputs = ("q", "qd", "qdd") + (("f_ext",) if w else ())
        out[key] = _linearise(tape, key, inputs, "tau", (n,), values)

    tape, chain, q = new()
    # M by composite bodies (the library's own mass_matrix): its lower triangle column by column
    entries = iter(crba.mass_matrix_lower(chain, q, _MODE))
    lower = {(i, j): next(entries) for j in range(n) for i in range(j, n)}
    values = [lower[max(i, j), min(i, j)] for i in range(n) for j in range(n)]
    out["M"] = _linearise(tape, "M", ("q",), "M", (n, n), values)

    tape, chain, q = new()
    qd = tape.inputs("qd", n)
    values = torques(chain, q, qd, [0] * n, _MODE, gravity=False, with_friction=False)
    out["V"] = _linearise(tape, "V", ("q", "qd"), "V", (n,), values)

    tape, chain, q = new()
    values = torques(chain, q, [0] * n, [0] * n, _MODE, with_friction=False)
    out["G"] = _linearise(tape, "G", ("q",), "G", (n,), values)

    tape, chain, _ = new()
    qd = tape.inputs("qd", n)
    out["F"] = _linearise(tape, "F", ("qd",), "F", (n,), friction(chain, qd, _MODE))

    tape, chain, q = new()
    rotation, origin = compose(chain_frames(chain, q, _MODE), chain.mount)[-1]
    values = [x for r in range(3) for x in (*rotation[r], origin[r])] + [0, 0, 0, 1]
    out["pose"] = _linearise(tape, "pose", ("q",), "T", (4, 4), values)

    tape, chain, q = new()
    columns = jacobian_columns(chain, q, _MODE)
    values = [col[part][k] for part in (0, 1) for k in range(3) for col in columns]
    out["J"] = _linearise(tape, "J", ("q",), "J", (6, n), values)
    return out


def _regressor_function(recorder: _Recorder) -> Function:
    """Y(q, qd, qdd): tau = Y pi with pi the links' standard parameters (see :mod:`spacedyn.numeric.regressor`)."""
    from spacedyn.algorithms.regressor import regressor_rows

    n = recorder.n
    tape, chain = recorder.tape()
    q, qd, qdd = tape.inputs("q", n), tape.inputs("qd", n), tape.inputs("qdd", n)
    rows = regressor_rows(chain, q, qd, qdd, _MODE)
    return _linearise(tape, "Y", ("q", "qd", "qdd"), "Y", (n, 10 * n), [x for row in rows for x in row])


# ------------------------------------------------------------------------------------------------
# Building a program
# ------------------------------------------------------------------------------------------------

_IDENTIFIER = re.compile(r"[^0-9a-zA-Z]+")

#: Words a prefix may not be (keywords of C, C++, Python and MATLAB/Octave, and C library names),
#: and first words of the C library's macro families (``FP_``, ``INT8_``, ``M_``, ...): a prefix is
#: prepended with ``robot_`` rather than be one of them.
_PREFIX_WORDS = frozenset("""
alignas alignof and and_eq asm assert atomic auto bitand bitor bool break case catch char char16_t char32_t
char8_t class co_await co_return co_yield compl complex concept const const_cast consteval constexpr constinit
continue decltype default delete do double dynamic_cast else enum errno explicit export extern false float for
friend goto if imaginary inline int long mutable namespace new noexcept noreturn not not_eq nullptr offsetof
operator or or_eq private protected public register reinterpret_cast requires restrict return short signed
sizeof static static_assert static_cast struct switch template this thread_local throw true try typedef typeid
typename union unsigned using virtual void volatile wchar_t while xor xor_eq stdin stdout stderr
as async await def del elif except finally from global import in is lambda nonlocal pass raise with yield none
classdef elseif end endfunction endif endfor endwhile endswitch end_try_catch end_unwind_protect function
otherwise parfor persistent spmd until unwind_protect unwind_protect_cleanup methods properties events
enumeration
""".split())
_PREFIX_FAMILIES = re.compile(
    r"^(fp|fe|lc|sig|m|e|pri|scn|int|uint|int\d+|uint\d+|intmax|uintmax|intptr|uintptr|flt|dbl|ldbl|math|huge|"
    r"char|schar|uchar|shrt|ushrt|long|ulong|llong|ullong|wchar|wint|size|ptrdiff|exit|rand|mb|atomic|cmplx|"
    r"time|clocks|seek|tmp|bufsiz|eof|filename|fopen|mtx|thrd|tss|once|bus|cld|ill|poll|segv|trap)(_|$)")


def identifier(name: str) -> str:
    """The prefix of every generated name, from a robot name: ``"KUKA LBR-iiwa"`` -> ``"kuka_lbr_iiwa"``.

    Always lowercase ASCII letters and digits in words joined by single underscores, starting with
    a letter, at most 40 characters, so ``PREFIX_tau``, ``PREFIX_DOF``, ``PREFIX_params`` and the
    file names are fresh identifiers in C, C++, Python and MATLAB/Octave: a name that would be
    empty, start with a digit, be a keyword or start like a C library macro family (``FP_``, ``M_``,
    ``INT8_``, ...) gets ``robot_`` in front (``"3R"`` -> ``robot_3r``, ``"int"`` -> ``robot_int``).
    """
    text = _IDENTIFIER.sub("_", str(name)).strip("_").lower()
    if not text:
        return "robot"
    if text[0].isdigit() or text in _PREFIX_WORDS or _PREFIX_FAMILIES.match(text):
        text = "robot_" + text
    return text[:40].rstrip("_")


def kept_parameters(robot: Robot, parameters) -> list:
    """The names kept symbolic: ``True`` (all), ``False``/``None``/empty (none) or an iterable of names."""
    from spacedyn.core.errors import RobotFileError

    known = list(robot.parameters)
    if parameters is None or parameters is False:
        return []
    if parameters is True:
        return known
    if isinstance(parameters, str):
        parameters = [p for p in re.split(r"[,\s]+", parameters) if p]
    names = list(dict.fromkeys(parameters))
    for name in names:
        if name not in robot.parameters:
            import difflib

            hint = difflib.get_close_matches(str(name), known, n=1)
            reason = "unknown parameter" + (f"; did you mean {hint[0]!r}?" if hint
                                            else f"; known: {', '.join(known) or 'none'}")
            raise RobotFileError(robot.origin, f"parameters.{name}", reason)
    return [name for name in known if name in names]  # the robot file's order


def build_program(robot: Robot, parameters=None, prefix: str | None = None, source: dict | None = None,
                  regressor: bool = False) -> Program:
    """Record every function of ``robot`` (see :func:`spacedyn.codegen.generate` for ``parameters``);
    with ``regressor=True`` also ``Y(q, qd, qdd)``, the dynamic regressor (n x 10n, row-major)."""
    kept = kept_parameters(robot, parameters)
    recorder = _Recorder(robot, kept)
    functions = _functions(recorder)
    if regressor:
        functions["Y"] = _regressor_function(recorder)
    return Program(
        robot=robot, prefix=identifier(prefix or robot.name), dof=robot.dof, joint_types=robot.joint_types,
        parameters={name: robot.parameters[name] for name in kept},
        folded={name: value for name, value in robot.parameters.items() if name not in kept},
        functions=functions, source=source or {},
    )


# ------------------------------------------------------------------------------------------------
# Helpers for the printers
# ------------------------------------------------------------------------------------------------

def last_uses(function: Function) -> dict:
    """Temporary index -> position of the last operation reading it (len(body) for outputs)."""
    last = {}
    for position, o in enumerate(function.body):
        for a in o.args:
            if a[0] == "t":
                last[a[1]] = position
    for a in function.outputs:
        if a[0] == "t":
            last[a[1]] = len(function.body)
    return last


def allocate_slots(function: Function) -> list:
    """A name index per temporary, reusing the names of dead temporaries (keeps batches' memory small)."""
    last = last_uses(function)
    slots, free, expiring, made = [], [], {}, 0
    for position, o in enumerate(function.body):
        for dead in expiring.pop(position, ()):
            free.append(slots[dead])
        if not free:
            free.append(made)
            made += 1
        slots.append(free.pop())
        expiring.setdefault(last.get(o.dest, position) + 1, []).append(o.dest)
    return slots
