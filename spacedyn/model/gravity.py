"""Gravity presets [m/s^2] (Earth, Moon, Mars, orbit, zero) and the parameter a preset stands on."""

from __future__ import annotations

import sympy as sp

from spacedyn.core.expressions import as_expr

#: Gravitational acceleration presets [m/s^2], acting along -z of the base frame unless a direction is given.
#: A preset other than zero is ``g * direction`` with ``g`` a parameter whose default is the preset's value
#: (see :func:`gravity_symbol_name`), so that derived formulas read ``g``.
GRAVITY_PRESETS = {
    "earth": 9.80665,
    "moon": 1.62,
    "mars": 3.71,
    "orbit": 9.80665e-6,  # residual micro-gravity on an orbiting station, about 1e-6 g
    "zero": 0.0,
}


def gravity_symbol_name(taken) -> str:
    """The name of the parameter a gravity preset stands on: ``g``, or ``g_0``, ``g_1``, ... when the
    robot already has a parameter ``g`` (of its own, for gravity or for anything else)."""
    name, k = "g", 0
    while name in taken:
        name, k = f"g_{k}", k + 1
    return name


def unit_vector(vector) -> tuple:
    """``vector / |vector|``, exactly where it can be: decimals are read as the numbers they write
    (``[0, -1.0, 0]`` is ``(0, -1, 0)``, ``[1, 1, 0]`` is ``(sqrt(2)/2, sqrt(2)/2, 0)``)."""
    from spacedyn.core.exact import exact

    vector = [exact(as_expr(c)) for c in vector]
    norm = sp.sqrt(sum(c ** 2 for c in vector))
    return tuple(sp.Integer(0) if c == 0 else c / norm for c in vector)
