"""Equations shown as mathematics: :func:`equation` (LaTeX) and :func:`show` (in Jupyter)."""

from __future__ import annotations

from spacedyn.algorithms.symbolic import latex


def equation(lhs: str, expr) -> str:
    """LaTeX ``lhs = expr`` (rates as dotted q)."""
    return f"{lhs} = {latex(expr)}"


def show(lhs: str, expr):
    """Display ``lhs = expr`` as mathematics in Jupyter (returns the IPython Math object)."""
    from IPython.display import Math

    return Math(equation(lhs, expr))
