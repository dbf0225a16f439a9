"""Reading a learner's answer: a sympy Matrix, or why it cannot be read (:class:`Unreadable`) or
that it is not given yet (:class:`Blank`); how entries are named and what an answer should look like."""

from __future__ import annotations

import math
import numbers

import numpy as np
import sympy as sp

from spacedyn.applications.teaching.limits import MAX_SHOWN_CHARS
from spacedyn.core.expressions import ExpressionError, as_expr


class Unreadable(Exception):
    """The answer cannot be read as numbers or expressions; the text says why (a predicate)."""


class Blank(Exception):
    """The answer, or one of its entries, is still None (or ...)."""


def is_blank(value) -> bool:
    """Whether ``value`` is not given yet: None or ``...``."""
    return value is None or value is Ellipsis


def quoted_text(text) -> str:
    """``text`` quoted as in Python, shortened to MAX_SHOWN_CHARS characters."""
    text = str(text)
    return repr(text) if len(text) <= MAX_SHOWN_CHARS else repr(text[: MAX_SHOWN_CHARS - 3]) + "..."


def quoted_value(value) -> str:
    """The ``repr`` of ``value``, shortened to MAX_SHOWN_CHARS characters."""
    text = repr(value)
    return text if len(text) <= MAX_SHOWN_CHARS else text[: MAX_SHOWN_CHARS - 3] + "..."


def _scalar(value) -> sp.Expr:
    """One entry as a sympy expression, or Unreadable with the reason, or Blank."""
    if is_blank(value):
        raise Blank()
    if isinstance(value, (bool, np.bool_)):
        raise Unreadable(f"is {bool(value)}, a yes/no value, not a number or an expression")
    if isinstance(value, (str, bytes)):
        raise Unreadable(f"is text ({quoted_text(value)}), not a formula: write it with the notebook's symbols, "
                         "without quotes")
    if isinstance(value, sp.MatrixBase) and value.shape == (1, 1):
        value = value[0, 0]
    if isinstance(value, sp.Basic):
        if isinstance(value, sp.Equality):
            raise Unreadable("is an equation (sp.Eq): give only its right-hand side")
        if not isinstance(value, sp.Expr):
            raise Unreadable(f"is a sympy {type(value).__name__}, not an expression")
        if value.has(sp.nan):
            raise Unreadable("is nan (not a number: a 0/0 somewhere?)")
        if value.has(sp.zoo, sp.oo, -sp.oo):
            raise Unreadable("is infinite (a division by zero?)")
        return value
    if isinstance(value, numbers.Number):
        if isinstance(value, numbers.Complex) and not isinstance(value, numbers.Real):
            if value.imag != 0:
                raise Unreadable(f"is the complex number {value}, not a real number")
            value = value.real
        value = float(value) if not isinstance(value, numbers.Integral) else int(value)
        if isinstance(value, float) and math.isnan(value):
            raise Unreadable("is nan (not a number: a 0/0 or a missing value?)")
        if isinstance(value, float) and math.isinf(value):
            raise Unreadable("is infinite (a division by zero?)")
        try:
            return as_expr(value)
        except (ExpressionError, TypeError, ValueError) as exc:
            raise Unreadable(f"cannot be used: {exc}") from None
    if callable(value):
        raise Unreadable("is a function, not a value (did you forget to call it?)")
    raise Unreadable(f"is a {type(value).__name__}, not a number or a sympy expression")


def _row(value) -> list:
    if isinstance(value, sp.MatrixBase):
        return list(value)
    if isinstance(value, np.ndarray):
        if value.ndim > 1:
            raise Unreadable("is nested too deeply (a list of matrices?)")
        return value.reshape(-1).tolist()
    if isinstance(value, (list, tuple)):
        return list(value)
    return [value]


def read_answer(value, names: str | None = None) -> sp.Matrix:
    """The answer as a sympy Matrix (a flat list is a column), or Unreadable / Blank with the position."""
    if isinstance(value, dict):
        raise Unreadable("is a dict; give a number, an expression, a list or an sp.Matrix")
    if isinstance(value, (set, frozenset)):
        raise Unreadable("is a set, which has no order; give a list or an sp.Matrix")
    if isinstance(value, sp.MatrixBase):
        rows = [list(value.row(r)) for r in range(value.rows)]
    elif isinstance(value, np.ndarray):
        if value.ndim > 2:
            raise Unreadable(f"is an array of shape {value.shape}; give a vector or a matrix")
        rows = [[value.item()]] if value.ndim == 0 else (
            [[v] for v in value.tolist()] if value.ndim == 1 else value.tolist())
    elif isinstance(value, (list, tuple)):
        if not value:
            raise Unreadable("is empty")
        if any(isinstance(v, (list, tuple, np.ndarray, sp.MatrixBase)) for v in value):
            rows = [_row(v) for v in value]
            lengths = sorted({len(r) for r in rows})
            if len(lengths) > 1:
                raise Unreadable(f"has rows of different lengths ({', '.join(map(str, lengths))})")
            if lengths == [0]:
                raise Unreadable("is empty")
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
            except Blank:
                blanks += 1
                entries.append(None)
            except Unreadable as exc:
                raise Unreadable(f"{exc}", position_name(r * shape[1] + c, shape, names)) from None
    if blanks:
        first = entries.index(None)
        raise Blank(position_name(first, shape, names) if blanks < len(entries) else "")
    return sp.Matrix(shape[0], shape[1], entries)


#: what the entries of a vector are (``check(..., entries=...)``): None, by its length (x, y, z for a
#: 3-vector, else counted from 1); "xyz", Cartesian components; "joints", one per joint (joint 1, ...)
ENTRIES = (None, "xyz", "joints")


def position_name(index: int, shape, entries: str | None = None) -> str:
    """How a person names entry ``index`` (from 0) of a matrix of ``shape``: component x, component 2,
    joint 2 (``entries="joints"``: a joint-space vector), entry (1, 2)."""
    rows, cols = shape
    if rows * cols == 1:
        return "the value"
    if cols == 1 or rows == 1:
        n = rows * cols
        if entries == "joints":
            return f"joint {index + 1}"
        return f"component {'xyz'[index] if n == 3 else index + 1}"
    return f"entry ({index // cols + 1}, {index % cols + 1})"


def axes_hint(n: int, entries: str | None) -> str:
    """" (x, y, z)" for a Cartesian 3-vector, " (one per joint)" for a joint-space vector, else ""."""
    if entries == "joints":
        return " (one per joint)"
    return " (x, y, z)" if n == 3 else ""


def shape_hint(want: sp.Matrix, unit: str | None, entries: str | None = None) -> str:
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
        axes = axes_hint(n, entries)
        layout = f"sp.Matrix([{', '.join(['...'] * n)}])" if not numeric else f"a list of {n}"
        return f"a {n}-vector{axes} of {kind}s{unit_text}, e.g. {layout}"
    return (f"a {rows} x {cols} matrix of {kind}s{unit_text}, "
            f"e.g. sp.Matrix([[...], ...]) with {rows} rows of {cols}")
