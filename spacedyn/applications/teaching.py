"""Helpers for the notebooks: equations shown as mathematics, and feedback on exercises.

:func:`check` compares a learner's answer with the expected one and returns a
:class:`Check`: a verdict (``status`` "right", "wrong" or "unanswered") and a
message that says *where* and *how* the answer differs without giving the
expected answer away (unless ``reveal=True``). An expression in the joint
variables is split into its parts (the coefficient of each qdd_j, of each
qd_j*qd_k, the gravity part, each wrench component, friction, the terms in q
only), and each wrong part is described by the kind of its difference: missing,
superfluous, the wrong sign, a constant factor off, or which functions its
differing terms involve. Numbers are compared by how much and in which unit.
:func:`choice` gives the same kind of feedback on a multiple-choice question.

Nothing here raises for a wrong, missing or malformed answer (text, a wrong
shape, NaN, ...): all of that is feedback. Sympy work is bounded: canonical
expansion (as :func:`spacedyn.algorithms.symbolic.tidy`) instead of ``simplify``, large
entries compared numerically only, and numeric evaluation at random points as
the fallback for equality.
"""

from __future__ import annotations

import html
import math
import numbers
import re
from dataclasses import dataclass
from fractions import Fraction

import numpy as np
import sympy as sp

from spacedyn.algorithms.symbolic import latex, tidy
from spacedyn.core.expressions import ExpressionError, as_expr, as_matrix

RIGHT, WRONG, UNANSWERED = "right", "wrong", "unanswered"
VERDICTS = {RIGHT: "right", WRONG: "not quite", UNANSWERED: "not answered yet"}

MAX_OPS = 3000          # entries (or differences) larger than this are compared numerically, not split by term
MAX_TERMS = 20000       # nor those whose expansion could have more terms than this ((a + b)**40, cos(90*q1))
MAX_SHOWN = 4           # differing entries described one by one, the rest counted
MAX_ITEMS = 3           # differing parts (or terms) of one entry described, the rest counted
MAX_SHOWN_CHARS = 40    # of a learner's text quoted in a message
MAX_REVEAL_CHARS = 4000
POINTS = 3              # random points of the numeric fallback
REL_SYMBOLIC = 1e-10    # expressions that agree this closely at every random point are equal
REL_NUMBER = 1e-13      # numbers (without atol) equal up to round-off, relative to the largest entry

_JOINT = re.compile(r"^q\d+$")
_RATE = re.compile(r"^qd\d+$")
_ACCELERATION = re.compile(r"^qdd\d+$")
_FRICTION = re.compile(r"^(b|c|fv|fc|F_?v|F_?c|mu|mu_?v|mu_?c|viscous|coulomb)_?\d*$")
_WRENCH = ("f_x", "f_y", "f_z", "n_x", "n_y", "n_z")


# --- mathematics -------------------------------------------------------------------------------------

def equation(lhs: str, expr) -> str:
    """LaTeX ``lhs = expr`` (rates as dotted q)."""
    return f"{lhs} = {latex(expr)}"


def show(lhs: str, expr):
    """Display ``lhs = expr`` as mathematics in Jupyter (returns the IPython Math object)."""
    from IPython.display import Math

    return Math(equation(lhs, expr))


# --- the verdict -------------------------------------------------------------------------------------

_STYLE = {  # border and text colour, background
    RIGHT: ("#2e7d32", "#e8f5e9"),
    WRONG: ("#c62828", "#ffebee"),
    UNANSWERED: ("#757575", "#f3f3f3"),
}


@dataclass
class Check:
    """The verdict on a learner's answer.

    ``ok`` (also ``bool(check)``), ``status`` ("right", "wrong" or "unanswered"),
    ``message`` (plain text: the verdict, then where and how the answer differs),
    ``name`` and, when the expected answer was revealed, ``expected_latex``.
    In Jupyter it shows as a coloured box: green "right", red "not quite", grey
    "not answered yet"; as text (``repr``, ``str``, nbval) it is the message.
    """

    ok: bool
    message: str
    status: str | None = None
    name: str = "your answer"
    expected_latex: str | None = None

    def __post_init__(self):
        if self.status is None:
            self.status = RIGHT if self.ok else (
                UNANSWERED if self.message.startswith("not answered yet") else WRONG)
        if self.status not in VERDICTS:
            raise ValueError(f"status must be one of {', '.join(VERDICTS)}, got {self.status!r}")
        if self.ok != (self.status == RIGHT):
            raise ValueError(f"ok={self.ok} contradicts status {self.status!r}")

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return self.message

    def __bool__(self) -> bool:
        return self.ok

    def _repr_html_(self) -> str:
        colour, background = _STYLE[self.status]
        verdict = VERDICTS[self.status]
        body = self.message
        for prefix in (f"{verdict}: ", f"{verdict}."):
            if body.startswith(prefix):
                body = body[len(prefix):]
        if self.expected_latex is not None:
            body = body.split("\n  expected: ")[0]
        out = [f'<div class="spacedyn-check spacedyn-check-{self.status}" style="border-left: 0.35em solid '
               f'{colour}; background: {background}; color: #1a1a1a; padding: 0.45em 0.8em; margin: 0.25em 0; '
               f'border-radius: 0.25em; font-family: sans-serif; line-height: 1.4">',
               f'<strong style="color: {colour}">{html.escape(verdict)}</strong>',
               f'<div style="white-space: pre-wrap">{html.escape(body.strip())}</div>']
        if self.expected_latex is not None:
            out.append(f'<div>expected: $${html.escape(self.expected_latex)}$$</div>')
        out.append("</div>")
        return "".join(out)


# --- reading an answer -------------------------------------------------------------------------------

class _Unreadable(Exception):
    """The answer cannot be read as numbers or expressions; the text says why (a predicate)."""


class _Blank(Exception):
    """The answer, or one of its entries, is still None (or ...)."""


def _blank(value) -> bool:
    return value is None or value is Ellipsis


def _quote(text) -> str:
    text = str(text)
    return repr(text) if len(text) <= MAX_SHOWN_CHARS else repr(text[: MAX_SHOWN_CHARS - 3]) + "..."


def _shown(value) -> str:
    text = repr(value)
    return text if len(text) <= MAX_SHOWN_CHARS else text[: MAX_SHOWN_CHARS - 3] + "..."


def _scalar(value) -> sp.Expr:
    """One entry as a sympy expression, or _Unreadable with the reason, or _Blank."""
    if _blank(value):
        raise _Blank()
    if isinstance(value, (bool, np.bool_)):
        raise _Unreadable(f"is {bool(value)}, a yes/no value, not a number or an expression")
    if isinstance(value, (str, bytes)):
        raise _Unreadable(f"is text ({_quote(value)}), not a formula: write it with the notebook's symbols, "
                          "without quotes")
    if isinstance(value, sp.MatrixBase) and value.shape == (1, 1):
        value = value[0, 0]
    if isinstance(value, sp.Basic):
        if isinstance(value, sp.Equality):
            raise _Unreadable("is an equation (sp.Eq): give only its right-hand side")
        if not isinstance(value, sp.Expr):
            raise _Unreadable(f"is a sympy {type(value).__name__}, not an expression")
        if value.has(sp.nan):
            raise _Unreadable("is nan (not a number: a 0/0 somewhere?)")
        if value.has(sp.zoo, sp.oo, -sp.oo):
            raise _Unreadable("is infinite (a division by zero?)")
        return value
    if isinstance(value, numbers.Number):
        if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
            if value.imag != 0:
                raise _Unreadable(f"is the complex number {value}, not a real number")
            value = value.real
        value = float(value) if not isinstance(value, numbers.Integral) else int(value)
        if isinstance(value, float) and math.isnan(value):
            raise _Unreadable("is nan (not a number: a 0/0 or a missing value?)")
        if isinstance(value, float) and math.isinf(value):
            raise _Unreadable("is infinite (a division by zero?)")
        try:
            return as_expr(value)
        except (ExpressionError, TypeError, ValueError) as exc:
            raise _Unreadable(f"cannot be used: {exc}") from None
    if callable(value):
        raise _Unreadable("is a function, not a value (did you forget to call it?)")
    raise _Unreadable(f"is a {type(value).__name__}, not a number or a sympy expression")


def _row(value) -> list:
    if isinstance(value, sp.MatrixBase):
        return list(value)
    if isinstance(value, np.ndarray):
        if value.ndim > 1:
            raise _Unreadable("is nested too deeply (a list of matrices?)")
        return value.reshape(-1).tolist()
    if isinstance(value, (list, tuple)):
        return list(value)
    return [value]


def _read(value) -> sp.Matrix:
    """The answer as a sympy Matrix (a flat list is a column), or _Unreadable / _Blank with the position."""
    if isinstance(value, dict):
        raise _Unreadable("is a dict; give a number, an expression, a list or an sp.Matrix")
    if isinstance(value, (set, frozenset)):
        raise _Unreadable("is a set, which has no order; give a list or an sp.Matrix")
    if isinstance(value, sp.MatrixBase):
        rows = [list(value.row(r)) for r in range(value.rows)]
    elif isinstance(value, np.ndarray):
        if value.ndim > 2:
            raise _Unreadable(f"is an array of shape {value.shape}; give a vector or a matrix")
        rows = [[value.item()]] if value.ndim == 0 else (
            [[v] for v in value.tolist()] if value.ndim == 1 else value.tolist())
    elif isinstance(value, (list, tuple)):
        if not value:
            raise _Unreadable("is empty")
        if any(isinstance(v, (list, tuple, np.ndarray, sp.MatrixBase)) for v in value):
            rows = [_row(v) for v in value]
            lengths = sorted({len(r) for r in rows})
            if len(lengths) > 1:
                raise _Unreadable(f"has rows of different lengths ({', '.join(map(str, lengths))})")
            if lengths == [0]:
                raise _Unreadable("is empty")
        else:
            rows = [[v] for v in value]
    else:
        return sp.Matrix([[_scalar(value)]])
    shape = (len(rows), len(rows[0]) if rows else 0)
    entries, blanks = [], 0
    for r, row in enumerate(rows):
        for c, v in enumerate(row):
            try:
                entries.append(_scalar(v))
            except _Blank:
                blanks += 1
                entries.append(None)
            except _Unreadable as exc:
                raise _Unreadable(f"{exc}", _position(r * shape[1] + c, shape)) from None
    if blanks:
        first = entries.index(None)
        raise _Blank(_position(first, shape) if blanks < len(entries) else "")
    return sp.Matrix(shape[0], shape[1], entries)


def _position(index: int, shape) -> str:
    """How a person names entry ``index`` of a matrix of ``shape``: component x / 2, entry (1, 2)."""
    rows, cols = shape
    if rows * cols == 1:
        return "the value"
    if cols == 1 or rows == 1:
        n = rows * cols
        return f"component {'xyz'[index] if n == 3 else index + 1}"
    return f"entry ({index // cols + 1}, {index % cols + 1})"


def _hint(want: sp.Matrix, unit: str | None) -> str:
    """What an answer should look like (its shape and kind, never its value)."""
    numeric = all(e.is_number for e in want)
    kind = "number" if numeric else "expression"
    unit_text = f" in {unit}" if unit else ""
    rows, cols = want.shape
    if rows * cols == 1:
        return (f"a number{unit_text}" if numeric else
                "an expression (sympy, written with the notebook's symbols)")
    if cols == 1 or rows == 1:
        n = rows * cols
        axes = " (x, y, z)" if n == 3 else ""
        layout = f"sp.Matrix([{', '.join(['...'] * n)}])" if not numeric else f"a list of {n}"
        return f"a {n}-vector{axes} of {kind}s{unit_text}, e.g. {layout}"
    return (f"a {rows} x {cols} matrix of {kind}s{unit_text}, "
            f"e.g. sp.Matrix([[...], ...]) with {rows} rows of {cols}")


# --- comparing ---------------------------------------------------------------------------------------

def _ops(expr) -> int:
    """The size of an expression: its operation count, or more than MAX_OPS if expanding it could
    give more than MAX_TERMS terms (so that nothing is ever expanded beyond that)."""
    try:
        if _terms_bound(expr) > MAX_TERMS:
            return MAX_OPS + 1
        return sp.count_ops(expr)
    except Exception:  # noqa: BLE001 - exotic objects: treat as large (numeric comparison only)
        return MAX_OPS + 1


def _terms_bound(expr) -> float:
    """An upper bound of the number of terms of the expanded expression (trig sums expanded too)."""
    if expr.is_Atom:
        return 1
    if expr.is_Add:
        return sum(_terms_bound(a) for a in expr.args)
    if expr.is_Mul:
        out = 1.0
        for a in expr.args:
            out *= _terms_bound(a)
            if out > MAX_TERMS:
                return math.inf
        return out
    if expr.is_Pow:
        base = _terms_bound(expr.base)
        if expr.exp.is_Integer and base > 1:
            exponent = abs(int(expr.exp))
            return math.inf if exponent * math.log(base) > math.log(MAX_TERMS) else base ** exponent
        return base if expr.exp.is_number else math.inf
    if isinstance(expr, (sp.sin, sp.cos, sp.tan)):
        argument = expr.args[0]
        summands = len(sp.Add.make_args(argument))
        multiple = max((abs(int(c)) for c in (t.as_coeff_Mul()[0] for t in sp.Add.make_args(argument))
                        if c.is_Integer), default=1)
        if summands > 14 or multiple > 24:
            return math.inf
        return 2.0 ** summands * multiple * _terms_bound(argument)
    return sum(_terms_bound(a) for a in expr.args) or 1


def _canon(expr):
    """Exact canonical form: trig sums expanded, a polynomial in sin/cos of the angles with
    sin^2 = 1 - cos^2, fully expanded (as symbolic.tidy, but never re-combined by trigsimp)."""
    expr = sp.expand_trig(expr.replace(sp.tan, lambda x: sp.sin(x) / sp.cos(x)))
    angles = sorted({t.args[0] for t in expr.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
    if not angles:
        return sp.expand(expr)
    forward, cos_of = {}, {}
    for k, x in enumerate(angles):
        s, c = sp.Dummy(f"s{k}"), sp.Dummy(f"c{k}")
        forward[sp.sin(x)], forward[sp.cos(x)] = s, c
        cos_of[s] = c
    poly = sp.expand(expr.xreplace(forward))
    poly = poly.replace(
        lambda t: t.is_Pow and t.base in cos_of and t.exp.is_Integer and t.exp >= 2,
        lambda t: t.base ** (t.exp % 2) * (1 - cos_of[t.base] ** 2) ** (t.exp // 2))
    return sp.expand(poly).xreplace({v: k for k, v in forward.items()})


def _nice(expr):
    """A short form of an expression for naming its functions (trig sums combined when small)."""
    if _ops(expr) > MAX_OPS:
        return expr
    try:
        return tidy(expr)
    except Exception:  # noqa: BLE001
        return expr


def _is_zero(expr) -> bool:
    try:
        return bool(expr == 0 or expr.is_zero)
    except Exception:  # noqa: BLE001
        return False


class _Context:
    """What one check knows: the symbols, which are motion variables, angles, and random points."""

    def __init__(self, got: sp.Matrix, want: sp.Matrix, variables, unit, atol):
        self.unit, self.atol = unit, atol
        symbols = set().union(*(e.free_symbols for e in (*got, *want)))
        self.answer_symbols = set().union(*(e.free_symbols for e in got))
        self.expected_symbols = set().union(*(e.free_symbols for e in want))
        if variables is None:
            motion = {s for s in symbols if _RATE.match(s.name) or _ACCELERATION.match(s.name)}
        else:
            motion = set(as_matrix(list(variables)) if not isinstance(variables, sp.MatrixBase) else variables)
            if not all(isinstance(s, sp.Symbol) for s in motion):
                raise TypeError("variables must be sympy symbols")
        self.motion = motion
        self.gravity = {s for s in symbols if s.name == "g"}
        self.wrench = {s for s in symbols if s.name in _WRENCH}
        self.generators = sorted(motion | self.gravity | self.wrench, key=sp.default_sort_key)
        in_functions = set()
        for e in (*got, *want):
            for f in e.atoms(sp.Function):
                in_functions |= f.free_symbols
        self.angles = sorted(({s for s in symbols if _JOINT.match(s.name)} | in_functions) - set(self.generators),
                             key=sp.default_sort_key)
        rng = np.random.default_rng(20240611)
        ordered = sorted(symbols, key=sp.default_sort_key)
        varied = set(self.angles) | motion | self.wrench

        def draw(symbol):
            if symbol in self.angles:
                return rng.uniform(-2.5, 2.5)
            return rng.normal(0, 1.5) if symbol in varied else rng.uniform(0.5, 2.0)

        self.points = [{s: sp.Float(draw(s), 30) for s in ordered} for _ in range(POINTS)]
        # the parameters of the first point, only the motion and the angles varied: is a ratio constant in q?
        self.motion_points = [{s: sp.Float(draw(s), 30) if s in varied else self.points[0][s] for s in ordered}
                              for _ in range(POINTS)]
        numbers_ = [abs(complex(sp.N(e))) for e in (*got, *want) if e.is_number]
        self.scale = max(numbers_, default=0.0)

    # numeric values
    def at(self, expr, point) -> complex | None:
        try:
            value = complex(sp.N(as_expr(expr).xreplace(point), 30))
        except Exception:  # noqa: BLE001 - anything that does not evaluate is "unknown"
            return None
        return value if math.isfinite(value.real) and math.isfinite(value.imag) else None

    def same(self, a, e) -> bool:
        """a == e: structurally, in canonical form, else to REL_SYMBOLIC at every random point."""
        try:
            difference = a - e
            if _is_zero(difference):
                return True
            if _ops(difference) <= MAX_OPS and _is_zero(_canon(difference)):
                return True
        except Exception:  # noqa: BLE001
            pass
        for point in self.points:
            d, va, ve = self.at(a - e, point), self.at(a, point), self.at(e, point)
            if d is None or va is None or ve is None:
                return False
            if abs(d) > REL_SYMBOLIC * max(abs(va), abs(ve)):
                return False
        return True

    def ratio(self, a, e):
        """("number", r) if a = r e, ("parameters", names) if a / e is constant in q only, else None."""
        def ratios(points):
            out = []
            for point in points:
                va, ve = self.at(a, point), self.at(e, point)
                if va is None or ve is None or abs(ve) < 1e-12 * max(abs(va), 1e-300):
                    return None
                out.append(va / ve)
            return out

        def constant(values):
            return values is not None and all(abs(v - values[0]) <= 1e-8 * abs(values[0]) for v in values)

        values = ratios(self.points)
        if values is not None and all(abs(v) <= 1e-12 for v in values):
            return None  # a is zero where e is not: no ratio to speak of
        if constant(values) and abs(values[0].imag) <= 1e-9 * abs(values[0]):
            return ("number", values[0].real)
        if values is not None:
            if not (self.angles or self.motion or self.wrench) or constant(ratios(self.motion_points)):
                names = (a.free_symbols ^ e.free_symbols) - set(self.angles) - self.motion
                if not names and _ops(a) + _ops(e) < 200:
                    names = sp.cancel(a / e).free_symbols - set(self.angles) - self.motion
                return ("parameters", sorted(s.name for s in names))
        return None


# --- describing a difference -------------------------------------------------------------------------

def _fraction(x: float) -> Fraction | None:
    f = Fraction(x).limit_denominator(12)
    return f if f.numerator and abs(float(f) - x) <= 1e-9 * abs(x) and abs(f.numerator) <= 100 else None


def _factor(r: float) -> str:
    """'has the wrong sign', 'is a factor 2 too large', 'is 10 % too small', ... for answer = r * expected."""
    if abs(r + 1) <= 1e-9:
        return "has the wrong sign"
    lead = "has the wrong sign and " if r < 0 else ""
    m = abs(r)
    if abs(m - 1) < 1e-9:
        return "has the wrong sign"
    direction = "too large" if m > 1 else "too small"
    big = m if m > 1 else 1 / m
    f = _fraction(big)
    if f is not None and f.denominator <= 3 and big >= 1.5:
        return f"{lead}is a factor {f} {direction}"
    if big < 2:
        return f"{lead}is {100 * abs(m - 1):.2g} % {direction}" + (" (a rounded number?)" if big < 1.02 else "")
    return f"{lead}is a factor {big:.3g} {direction}"


def _join(items: list[str], most: int = 6) -> str:
    """'a', 'a and b', 'a, b and c'; beyond ``most`` items, 'a, b, ... and 3 more'."""
    items = list(items)
    if len(items) > most:
        items = items[: most - 1] + [f"{len(items) - most + 1} more"]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _functions(expr, ctx: _Context) -> tuple[int, list[str], list[str]]:
    """(number of terms, the functions of the angles and the bare angles in it, foreign symbols) of a nice form."""
    nice = _nice(expr)
    angles = set(ctx.angles)
    found = sorted({sp.sstr(f) for f in nice.atoms(sp.Function) if f.free_symbols & angles})
    bare = nice.xreplace({f: sp.Dummy() for f in nice.atoms(sp.Function)}).free_symbols & angles
    found += sorted(s.name for s in bare)
    missing = sorted(s.name for s in nice.free_symbols - ctx.answer_symbols - angles - ctx.motion)
    return len(sp.Add.make_args(sp.expand(nice))) if _ops(nice) < 400 else 2, found, missing


def _term_in(expr, ctx: _Context, article: str = "a") -> str:
    """'a term in cos(q2)', 'terms in cos(q1) and sin(q2)', 'a constant term' (+ symbols the answer lacks)."""
    count, found, missing = _functions(expr, ctx)
    plural = count > 1
    if found:
        text = f"{'terms' if plural else article + ' term'} in {_join(found)}"
    else:
        text = "constant terms" if plural else f"{article} constant term"
    if missing:
        text += f" with {_join(missing)} (not in your answer)"
    return text


def _by_kind(a, e, ctx: _Context) -> list[str] | None:
    """How the terms of each kind (the same functions of the angles) differ, or None if not analysable."""
    if _ops(a) + _ops(e) > MAX_OPS:
        return None
    groups_a, groups_e = {}, {}
    for expr, groups in ((_canon(a), groups_a), (_canon(e), groups_e)):
        for term in sp.Add.make_args(expr):
            coefficient, kind = term.as_independent(*ctx.angles, as_Add=False) if ctx.angles else (term, sp.S.One)
            groups[kind] = groups.get(kind, 0) + coefficient * kind
    verdicts: dict[tuple, list] = {}
    for kind in sorted(set(groups_a) | set(groups_e), key=sp.default_sort_key):
        ak, ek = groups_a.get(kind, sp.S.Zero), groups_e.get(kind, sp.S.Zero)
        if ctx.same(ak, ek):
            continue
        if ctx.same(ek, 0):
            key = ("extra",)
        elif ctx.same(ak, 0):
            key = ("missing",)
        else:
            r = ctx.ratio(ak, ek)
            key = ("factor", _factor(r[1])) if r and r[0] == "number" else (
                ("parameters", tuple(r[1])) if r else ("other",))
        verdicts.setdefault(key, []).append((ak, ek))
    if not verdicts:
        return None
    items = []
    for key, pairs in verdicts.items():
        a_sum = sum((p[0] for p in pairs), sp.S.Zero)
        e_sum = sum((p[1] for p in pairs), sp.S.Zero)
        if key[0] == "extra":
            text = _term_in(a_sum, ctx)
            items.append("has an extra " + text[2:] if text.startswith("a ") else "has extra " + text)
        elif key[0] == "missing":
            items.append(f"is missing {_term_in(e_sum, ctx)}")
        elif key[0] == "factor":
            items.append(f"{key[1]} in {_its(_term_in(e_sum, ctx))}")
        elif key[0] == "parameters":
            involving = f" involving {_join(list(key[1]))}" if key[1] else ""
            items.append(f"differs by a factor{involving} in {_its(_term_in(e_sum, ctx))}")
        else:
            items.append(f"differs by {_term_in(a_sum - e_sum, ctx)}")
    return items


def _its(text: str) -> str:
    """'a term in cos(q2)' -> 'its term in cos(q2)'."""
    for article in ("a ", "an "):
        if text.startswith(article):
            return "its " + text[len(article):]
    return "its " + text


def _compare(a, e, ctx: _Context) -> str | None:
    """A predicate saying how ``a`` differs from ``e`` ('has the wrong sign', ...), None if equal."""
    if ctx.same(a, e):
        return None
    if ctx.same(a, 0):
        return "is zero, which it should not be"
    if ctx.same(e, 0):
        return f"has {_term_in(a, ctx)} that should not be there"
    r = ctx.ratio(a, e)
    if r and r[0] == "number":
        return _factor(r[1])
    if r and r[0] == "parameters":
        return "differs by a factor" + (f" involving {_join(r[1])}" if r[1] else " in its parameters")
    items = _by_kind(a, e, ctx)
    if items:
        shown = items[:MAX_ITEMS]
        if len(items) > MAX_ITEMS:
            shown.append(f"{len(items) - MAX_ITEMS} more kinds of terms differ")
        return _join(shown) if len(shown) == 2 else "; ".join(shown)
    return f"differs by {_term_in(a - e, ctx)}"


# --- the parts of an expression ----------------------------------------------------------------------

def _split(expr, ctx: _Context) -> dict:
    """{generator monomial (1 for the terms in q only): coefficient} of the canonical form."""
    parts: dict = {}
    for term in sp.Add.make_args(_canon(expr)):
        coefficient, key = term.as_independent(*ctx.generators, as_Add=False)
        parts[key] = parts.get(key, sp.S.Zero) + coefficient
    return {k: v for k, v in parts.items() if not _is_zero(v)}


def _category(key, ctx: _Context) -> tuple:
    if key == 1:
        return (6, "")
    powers = key.as_powers_dict()
    names = [getattr(s, "name", "") for s in powers]
    if all(_ACCELERATION.match(n) for n in names) and sum(powers.values()) == 1:
        return (0, sp.default_sort_key(key))
    if all(_RATE.match(n) or s in ctx.motion for n, s in zip(names, powers)):
        return (1 if sum(powers.values()) == 2 else 2, sp.default_sort_key(key))
    if isinstance(key, sp.sign):
        return (3, sp.default_sort_key(key))
    if key in ctx.gravity:
        return (4, "")
    if key in ctx.wrench:
        return (5, _WRENCH.index(key.name))
    return (7, sp.default_sort_key(key))


def _label(key, coefficients, ctx: _Context) -> tuple[str, str, bool]:
    """(the part's name after 'your', the part as a noun with an article, plural) for a generator monomial."""
    if key == 1:
        return "terms in q only", "terms in q only", True
    if key in ctx.gravity:
        return "gravity part", "a gravity part", False
    if isinstance(key, sp.sign):
        text = f"Coulomb friction term (sign({sp.sstr(key.args[0])}))"
        return text, f"a {text}", False
    text = sp.sstr(key)
    friction = any(_FRICTION.match(s.name) for c in coefficients for s in c.free_symbols)
    if friction and key in ctx.motion and _RATE.match(key.name):
        return f"viscous friction term ({text} coefficient)", f"a viscous friction term in {text}", False
    article = "an" if text[0] in "aefhilmnorsx" else "a"
    return f"{text} coefficient", f"{article} {text} term", False


def _plural(predicate: str) -> str:
    for singular, plural in (("is ", "are "), ("has ", "have "), ("differs ", "differ ")):
        if predicate.startswith(singular):
            predicate = plural + predicate[len(singular):]
        predicate = predicate.replace(f" and {singular}", f" and {plural}").replace(f"; {singular}", f"; {plural}")
    return predicate


def _diagnose(a, e, ctx: _Context) -> tuple[bool, str]:
    """(split into parts, the diagnosis) of one differing entry: a predicate, or '; '-joined clauses."""
    if e.is_number and a.is_number:
        return False, _numeric(a, e, ctx)
    if ctx.same(a, 0):
        return False, "is zero, which it should not be"
    if e.is_number:
        symbols = sorted(s.name for s in a.free_symbols)
        if ctx.same(e, 0):
            return False, f"should be zero, but yours contains {_join(symbols)}"
        return False, f"contains {_join(symbols)}, but the expected answer is a number (put in the values)"
    if a.is_number:
        return False, ("is a number, but the expected answer is an expression: write it with the notebook's "
                       "symbols, not their values")
    if _ops(a) > MAX_OPS or _ops(e) > MAX_OPS:
        return False, "differs (it is too large to say where: compare it part by part)"
    r = ctx.ratio(a, e)
    if r and r[0] == "number":
        return False, _factor(r[1])
    pa, pe = _split(a, ctx), _split(e, ctx)
    keys = sorted(set(pa) | set(pe), key=lambda k: _category(k, ctx))
    if keys == [1] or not keys:
        return False, _compare(a, e, ctx) or "differs"
    wrong: dict[str, list] = {}
    extra, right = [], []
    for key in keys:
        ak, ek = pa.get(key, sp.S.Zero), pe.get(key, sp.S.Zero)
        name, noun, plural = _label(key, (ak, ek), ctx)
        if ctx.same(ak, ek):
            right.append((name, plural))
            continue
        if ctx.same(ek, 0):
            extra.append(f"{noun} ({_term_in(ak, ctx)})" if key == 1 else noun)
            continue
        if ctx.same(ak, 0):
            predicate = f"is missing: {_term_in(ek, ctx)}" if key == 1 else "is missing"
        else:
            predicate = _compare(ak, ek, ctx)
        wrong.setdefault(predicate, []).append((name, plural))
    clauses = []
    for predicate, names in wrong.items():
        plural = len(names) > 1 or names[0][1]
        if len(names) > 1 and all(n.endswith(" coefficient") for n, _ in names):
            subject = _join([n[: -len(" coefficient")] for n, _ in names]) + " coefficients"
        else:
            subject = _join([n for n, _ in names])
        clauses.append(f"your {subject} {_plural(predicate) if plural else predicate}")
    if extra:
        clauses.append(f"your answer has {_join(extra)} that should not be there")
    if len(clauses) > MAX_ITEMS:
        clauses = clauses[:MAX_ITEMS] + [f"{len(clauses) - MAX_ITEMS} more parts differ"]
    if right:
        if len(right) <= 4:
            clauses.append(f"your {_join([n for n, _ in right])} "
                           f"{'are' if len(right) > 1 or right[0][1] else 'is'} right")
        else:
            clauses.append(f"the other {len(right)} parts are right")
    return True, "; ".join(clauses)


def _numeric(a, e, ctx: _Context) -> str | None:
    """How a number differs from the expected number: by how much, in which unit, relatively."""
    va, ve = complex(sp.N(a, 30)), complex(sp.N(e, 30))
    d = va - ve
    unit = f" {ctx.unit}" if ctx.unit else ""
    if va.imag or ve.imag:
        return f"differs by {abs(d):.3g}{unit}"
    va, ve, d = va.real, ve.real, d.real
    if ve != 0 and abs(va + ve) <= 1e-6 * abs(ve):
        return "has the wrong sign"
    direction = "too large" if d > 0 else "too small"
    text = f"is {abs(d):.3g}{unit} {direction}"
    if ve == 0:
        return text
    text += f" ({100 * abs(d) / abs(ve):.3g} %"
    r = va / ve
    big = abs(r) if abs(r) > 1 else 1 / abs(r) if r else 0
    f = _fraction(big) if big >= 1.25 else None
    if f is not None and f.denominator <= 4 and abs(big - float(f)) <= 1e-3 * big:
        text += f"; a factor {f} {'too large' if abs(r) > 1 else 'too small'}"
    elif big >= 1.25 and abs(big - round(big)) <= 1e-3 * big:
        text += f"; a factor {round(big)} {'too large' if abs(r) > 1 else 'too small'}"
    if r < 0:
        text += "; the sign is wrong too"
    return text + ")"


def _numbers_equal(a, e, ctx: _Context) -> bool:
    try:
        d = abs(complex(sp.N(a - e, 30)))
    except (TypeError, ValueError):
        return False
    tolerance = ctx.atol if ctx.atol is not None else REL_NUMBER * ctx.scale
    return d <= tolerance


# --- the checks --------------------------------------------------------------------------------------

def _revealed(want: sp.Matrix) -> tuple[str, str]:
    expected = want[0, 0] if want.shape == (1, 1) else want
    text = sp.sstr(expected if want.shape == (1, 1) or want.cols > 1 else list(want))
    if len(text) > MAX_REVEAL_CHARS:
        text = text[: MAX_REVEAL_CHARS - 3] + "..."
    return text, latex(sp.ImmutableMatrix(want) if want.shape != (1, 1) else expected)


def check(answer, expected, name: str = "your answer", *, atol: float | None = None, unit: str | None = None,
          reveal: bool = False, variables=None) -> Check:
    """Compare a learner's answer with the expected one and say where and how it differs.

    ``answer`` and ``expected`` are sympy expressions, numbers, matrices,
    arrays or lists (a flat list is a column; a row or a column of the right
    length is accepted for a vector). Expressions are equal if their difference
    is zero in canonical form (or, failing that, at random points); numbers up
    to round-off, or within ``atol`` (in ``unit``, e.g. ``unit="N m"``).

    Never the expected answer unless ``reveal=True``: a wrong entry is named
    (component x/y/z, 2, or (row, col)) and split into its parts, the
    coefficient of each qdd_j, of each qd_j*qd_k, of g (the gravity part), of
    each wrench component f_x ... n_z, friction and the terms in q only; each
    wrong part is described by the kind of its difference (missing, should not
    be there, the wrong sign, a factor off, the functions its differing terms
    involve). ``variables`` (sympy symbols) replaces the rates and accelerations
    qd1.., qdd1.. as the motion variables the split uses. ``answer=None`` is
    "not answered yet" with a hint of the expected shape. A malformed answer
    (text, a wrong shape, NaN) is feedback, never an exception.
    """
    want = as_matrix(expected)
    shown = _revealed(want) if reveal else None

    def verdict(ok: bool, message: str, status: str) -> Check:
        if shown is not None:
            message += f"\n  expected: {shown[0]}"
        return Check(ok, message, status, name, shown[1] if shown else None)

    if _blank(answer):
        return verdict(False, f"not answered yet: {name} should be {_hint(want, unit)}; put it in place of None "
                              "and run the cell again.", UNANSWERED)
    try:
        got = _read(answer)
    except _Blank as exc:
        where = f"{exc.args[0]} of {name} is" if exc.args and exc.args[0] else f"{name} is"
        return verdict(False, f"not answered yet: {where} still None; {name} should be {_hint(want, unit)}.",
                       UNANSWERED)
    except _Unreadable as exc:
        where = f": {exc.args[1]}" if len(exc.args) > 1 else ""
        return verdict(False, f"not quite: {name}{where} {exc.args[0]}.", WRONG)

    problem = _shape_problem(got.shape, want.shape)
    if problem:
        return verdict(False, f"not quite: {name} {problem}.", WRONG)
    if got.shape != want.shape:
        got = got.reshape(*want.shape)  # a row for a column, or the other way round
    got = _same_names(got, want)
    ctx = _Context(got, want, variables, unit, atol)
    wrong = [i for i in range(len(want)) if not _equal(got[i], want[i], ctx)]
    if not wrong:
        return verdict(True, f"right: {name} is correct.", RIGHT)
    return verdict(False, _message(name, got, want, wrong, ctx, hide=not reveal), WRONG)


def _shape_problem(got, want) -> str | None:
    if got == want:
        return None
    n_got, n_want = got[0] * got[1], want[0] * want[1]
    vector_got, vector_want = 1 in got, 1 in want
    if vector_got and vector_want:
        if n_got == n_want:
            return None
        if n_want == 1:
            return f"has {n_got} components; expected a single value"
        if n_got == 1:
            return f"is a single value; expected a {n_want}-vector" + (" (x, y, z)" if n_want == 3 else "")
        return (f"has {n_got} components; expected {n_want}" + (" (x, y, z)" if n_want == 3 else ""))
    transposed = " (transposed?)" if got == (want[1], want[0]) else ""
    return f"is {got[0]} x {got[1]}; expected {want[0]} x {want[1]}{transposed}"


def _same_names(got: sp.Matrix, want: sp.Matrix) -> sp.Matrix:
    """The learner's symbols replaced by the expected ones of the same name (sp.Symbol('q1') for a real q1)."""
    by_name = {s.name: s for e in want for s in e.free_symbols if isinstance(s, sp.Symbol)}
    mine = {s for e in got for s in e.free_symbols if isinstance(s, sp.Symbol)}
    swap = {s: by_name[s.name] for s in mine if s.name in by_name and by_name[s.name] != s}
    return got.xreplace(swap) if swap else got


def _equal(a, e, ctx) -> bool:
    try:
        if a.is_number and e.is_number:
            return _numbers_equal(a, e, ctx)
        return ctx.same(a, e)
    except Exception:  # noqa: BLE001 - never raise for an answer: unknown is not right
        return False


def _message(name: str, got: sp.Matrix, want: sp.Matrix, wrong: list[int], ctx, hide: bool = True) -> str:
    scalar = want.shape == (1, 1)
    vector = 1 in want.shape
    lines: list[str] = []
    described = list(wrong)
    if not scalar:  # two components exchanged
        for i in list(described):
            for j in described:
                if j > i and _equal(got[i], want[j], ctx) and _equal(got[j], want[i], ctx):
                    a, b = _position(i, want.shape), _position(j, want.shape)
                    lines.append(f"components {a.split(' ', 1)[1]} and {b.split(' ', 1)[1]} are swapped" if vector
                                 else f"{a} and {b} are swapped")
                    described = [k for k in described if k not in (i, j)]
                    break
        if want.rows == want.cols and want.rows > 1 and len(wrong) > 1 and \
                all(_equal(got.T[k], want[k], ctx) for k in range(len(want))):
            lines, described = ["is the transpose of the expected matrix"], []
    for index in described[:MAX_SHOWN]:
        try:
            parts, text = _diagnose(got[index], want[index], ctx)
        except Exception:  # noqa: BLE001 - never raise for an answer
            parts, text = False, "differs"
        subject = name if scalar else _position(index, want.shape)
        lines.append(f"{subject}: {text}" if parts else f"{subject} {text}")
    if len(described) > MAX_SHOWN:
        lines.append(f"... and {len(described) - MAX_SHOWN} more")
    foreign = sorted(s.name for s in ctx.answer_symbols - ctx.expected_symbols)
    if foreign:
        lines.append(f"note: your answer uses {_join(foreign)}, which the expected answer does not "
                     "(a typo, or a symbol of your own?)")
    if scalar and lines and lines[0].startswith(name):
        message = f"not quite: {lines[0]}." + "".join(f"\n  {line}" for line in lines[1:])
    else:
        count = f"{len(wrong)} of {len(want)} {'components' if vector else 'entries'}"
        head = f"not quite: {name}" + ("" if lines and lines[0].startswith("is the transpose") else
                                      f" differs in {count}:")
        if lines and lines[0].startswith("is the transpose"):
            message = f"{head} {lines[0]}." + "".join(f"\n  {line}" for line in lines[1:])
        else:
            message = head + "".join(f"\n  {line}" for line in lines)
    return _hide(message, want) if hide else message


def _hide(message: str, want: sp.Matrix) -> str:
    """Guard: the text of an expected entry (a function expression) never appears in the feedback."""
    for e in sorted(set(want), key=lambda x: -len(sp.sstr(x))):
        text = sp.sstr(e)
        if e.has(sp.Function) and len(text) >= 6 and text in message:
            angles = sorted(s.name for s in e.free_symbols if _JOINT.match(s.name)) or ["the angles"]
            message = message.replace(text, f"a function of {_join(angles)}")
    return message


# --- multiple choice ---------------------------------------------------------------------------------

_NO_OPTION = object()


def _option(answer, options: dict):
    """The key of ``options`` the answer names (the key itself, its text, case and spaces ignored)."""
    if isinstance(answer, (bool, np.bool_)) and not any(isinstance(k, bool) for k in options):
        return _NO_OPTION
    if isinstance(answer, np.generic):
        answer = answer.item()
    try:
        if answer in options:
            return next(k for k in options if k == answer)
    except TypeError:  # unhashable
        return _NO_OPTION
    if isinstance(answer, str):
        wanted = answer.strip().casefold()
        for key, text in options.items():
            if str(key).strip().casefold() == wanted or str(text).strip().casefold() == wanted:
                return key
    return _NO_OPTION


def choice(answer, correct, options: dict, explanations: dict | None = None, *,
           name: str = "your choice", reveal: bool = False) -> Check:
    """Feedback on a multiple-choice answer: ``options`` maps each key to its text.

    ``None`` is "not answered yet" (listing the options); an answer that is no
    option is feedback listing them; a wrong option gets its explanation from
    ``explanations`` (if given), never the right option (unless ``reveal=True``);
    the right one gets "right" and its own explanation.
    """
    if not options or correct not in options:
        raise ValueError(f"correct={correct!r} is not one of the options {list(options)!r}")
    explanations = explanations or {}
    listing = "; ".join(f"{key!r}: {text}" for key, text in options.items())

    def because(key) -> str:
        return f" {explanations[key]}" if key in explanations else ""

    def verdict(ok, message, status):
        if reveal:
            message += f"\n  the right choice: {correct!r} ({options[correct]}).{because(correct)}"
        return Check(ok, message, status, name)

    if _blank(answer):
        return verdict(False, f"not answered yet: choose one of the options ({listing}).", UNANSWERED)
    key = _option(answer, options)
    if key is _NO_OPTION:
        return verdict(False, f"not quite: {_quote(answer) if isinstance(answer, str) else _shown(answer)} "
                              f"is not one of the options; choose one of {listing}.", WRONG)
    if key == correct:
        return verdict(True, f"right: {key!r} ({options[key]}).{because(key)}", RIGHT)
    return verdict(False, f"not quite: {key!r} ({options[key]}) is not the right choice.{because(key)}", WRONG)
