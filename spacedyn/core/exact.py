"""Exact numbers from a robot file's decimals: 0.4 is 2/5, so that derived formulas come out exact."""

from __future__ import annotations

import math
from fractions import Fraction

import sympy as sp

from spacedyn.core.expressions import as_expr

#: a decimal of more significant digits than this is a printed or computed double, not a written value
WRITTEN_DIGITS = 14


#: the largest denominator of a simple fraction that such a double may stand for (0.333333333333333 = 1/3)
SIMPLE_DENOMINATOR = 1000


def exact_number(value):
    """The exact number a robot file's decimal stands for: a sympy Rational, or a Float if none.

    A decimal of up to 14 significant digits is read as written, through Python's shortest
    ``repr`` of the double (0.4 -> 2/5, 9.80665 -> 196133/20000, 1e-6 -> 1/1000000). A longer one
    (15 to 17 digits) is the print of a double or a computed value, not a measurement: it is the
    simplest fraction p/q with q <= 1000 within half a unit of its 15th significant digit, when there
    is one (0.333333333333333 -> 1/3, 0.1 + 0.2 = 0.30000000000000004 -> 3/10); otherwise it stays a
    Float (and the derivation runs in floating point). Integers and Rationals are returned as they are.
    """
    value = as_expr(value)
    if not value.is_Float:
        return value
    x = float(value)
    if x == 0:
        return sp.Integer(0)
    text = repr(x)
    mantissa = text.lstrip("-").split("e")[0].replace(".", "").lstrip("0").rstrip("0")
    if len(mantissa) <= WRITTEN_DIGITS:
        exact = Fraction(text)
    else:
        exact = Fraction(x).limit_denominator(SIMPLE_DENOMINATOR)
        if abs(Fraction(x) - exact) > Fraction(5, 10) * Fraction(10) ** (math.floor(math.log10(abs(x))) - 14):
            return value
    return sp.Rational(exact.numerator, exact.denominator)


def exact(expr):
    """``expr`` with every Float replaced by :func:`exact_number` (a matrix entry by entry)."""
    expr = as_expr(expr)
    floats = expr.atoms(sp.Float)
    return expr.xreplace({f: exact_number(f) for f in floats}) if floats else expr
