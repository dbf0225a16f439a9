"""Comparing expressions: their size, a canonical form, and :class:`Context`, what one check knows
(the motion variables, the angles, the random points) to tell whether two entries are equal.

The kinds of symbols are told by their names: q1.. joint angles, qd1.. rates, qdd1.. accelerations,
f_x .. n_z wrench components, friction coefficients (b, fv, mu_c, ...)."""

from __future__ import annotations

import math
import re

import numpy as np
import sympy as sp

from spacedyn.algorithms.symbolic import expand_reduced, tidy
from spacedyn.applications.teaching.limits import MAX_OPS, MAX_TERMS, POINTS, REL_SYMBOLIC
from spacedyn.core.expressions import as_expr, as_matrix

#: joint angles, rates, accelerations, wrench components and friction coefficients, by name
JOINT = re.compile(r"^q\d+$")
RATE = re.compile(r"^qd\d+$")
ACCELERATION = re.compile(r"^qdd\d+$")
FRICTION = re.compile(r"^(b|c|fv|fc|F_?v|F_?c|mu|mu_?v|mu_?c|viscous|coulomb)_?\d*$")
WRENCH = ("f_x", "f_y", "f_z", "n_x", "n_y", "n_z")


# --- comparing ---------------------------------------------------------------------------------------

def op_count(expr) -> int:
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


def canonical_form(expr):
    """Exact canonical form: trig sums expanded, a polynomial in sin/cos of the angles with
    sin^2 = 1 - cos^2, fully expanded (as symbolic.tidy, but never re-combined by trigsimp)."""
    return expand_reduced(sp.expand_trig(expr.replace(sp.tan, lambda x: sp.sin(x) / sp.cos(x))))


def nice_form(expr):
    """A short form of an expression for naming its functions (trig sums combined when small)."""
    if op_count(expr) > MAX_OPS:
        return expr
    try:
        return tidy(expr)
    except Exception:  # noqa: BLE001
        return expr


def is_zero(expr) -> bool:
    """Whether ``expr`` is zero as it stands (no simplification); False when sympy cannot tell."""
    try:
        return bool(expr == 0 or expr.is_zero)
    except Exception:  # noqa: BLE001
        return False


class Context:
    """What one check knows: the symbols, which are motion variables, angles, and random points."""

    def __init__(self, got: sp.Matrix, want: sp.Matrix, variables, unit, atol):
        self.unit, self.atol = unit, atol
        symbols = set().union(*(e.free_symbols for e in (*got, *want)))
        self.answer_symbols = set().union(*(e.free_symbols for e in got))
        self.expected_symbols = set().union(*(e.free_symbols for e in want))
        if variables is None:
            motion = {s for s in symbols if RATE.match(s.name) or ACCELERATION.match(s.name)}
        else:
            motion = set(as_matrix(list(variables)) if not isinstance(variables, sp.MatrixBase) else variables)
            if not all(isinstance(s, sp.Symbol) for s in motion):
                raise TypeError("variables must be sympy symbols")
        self.motion = motion
        self.gravity = {s for s in symbols if s.name == "g"}
        self.wrench = {s for s in symbols if s.name in WRENCH}
        self.generators = sorted(motion | self.gravity | self.wrench, key=sp.default_sort_key)
        in_functions = set()
        for e in (*got, *want):
            for f in e.atoms(sp.Function):
                in_functions |= f.free_symbols
        self.angles = sorted(({s for s in symbols if JOINT.match(s.name)} | in_functions) - set(self.generators),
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
        # the size of the problem, from the expected numbers alone (an expected entry far below it is zero)
        self.expected_scale = max((abs(complex(sp.N(e))) for e in want if e.is_number), default=0.0)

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
            if is_zero(difference):
                return True
            if op_count(difference) <= MAX_OPS and is_zero(canonical_form(difference)):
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
                if not names and op_count(a) + op_count(e) < 200:
                    names = sp.cancel(a / e).free_symbols - set(self.angles) - self.motion
                return ("parameters", sorted(s.name for s in names))
        return None
