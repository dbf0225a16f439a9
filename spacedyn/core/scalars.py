"""Turning user inputs into scalars for the shared formulas, and results back into arrays.

One state ``(n,)`` becomes a list of Python floats, a batch ``(N, n)`` a list of
``N``-arrays (one per joint), and sympy input a list of sympy expressions. The
kinematics and Newton-Euler code then runs unchanged on any of them.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import sympy as sp

from spacedyn.core.expressions import as_expr, as_matrix

#: The friction model's zero-rate band [rad/s for a revolute joint, m/s for a prismatic one]: a joint
#: rate ``|qd| <= REST_BAND`` is at rest, and its Coulomb term ``coulomb * sign(qd)`` is 0 (static
#: friction, which could hold any torque up to its breakaway value, is not modelled). Why 1e-9:
#:
#: * far above the round-off of a rate that should be 0: a rate differentiated from a spline or from
#:   positions in a CSV carries about eps |q| / dt = 2.2e-16 * 3 rad / 1 ms ~ 1e-12 rad/s, and a rate
#:   printed to a file as 1e-16 is 0 that went through floating point;
#: * far below any rate a drive moves at or can resolve: a 20-bit encoder read at 1 kHz resolves
#:   2 pi / 2^20 * 1000 ~ 6e-3 rad/s, and a telescope tracking the sky turns at 7.3e-5 rad/s,
#:   so every real motion (a slow one included) still gets the full Coulomb torque.
#:
#: The same band applies everywhere the friction model runs: one state, batches, the recorded tape and
#: its compiled C, the generated Python/C/Octave code, the numpy functions of ``derive(robot).function``
#: and the regressor's Coulomb columns. The closed form ``derive(robot).F`` writes sympy's ``sign(qd)``.
REST_BAND = 1e-9


def rest_sign(x):
    """sign(x) with the zero-rate band: -1, 0 or 1, 0 for ``|x| <= REST_BAND``; a float (or int) ``x``."""
    return (x > REST_BAND) - (x < -REST_BAND)


def rest_sign_array(x):
    """:func:`rest_sign` on a numpy array (or a float): a float array of -1.0, 0.0 and 1.0."""
    x = np.asarray(x, dtype=float)
    return (x > REST_BAND).astype(float) - (x < -REST_BAND)


@dataclass(frozen=True)
class Mode:
    """How one call evaluates: symbolic or numeric, one state or a batch of ``batch`` states.

    ``sign`` is the Coulomb term's sign: numeric modes apply :data:`REST_BAND`, the symbolic one is sympy's."""

    symbolic: bool
    batch: int | None
    sin: object
    cos: object
    sign: object


SYMBOLIC = Mode(True, None, sp.sin, sp.cos, sp.sign)
SCALAR = Mode(False, None, math.sin, math.cos, rest_sign)


def batch_mode(n: int) -> Mode:
    """The :class:`Mode` of a numpy batch of ``n`` samples (numpy's sin and cos, the banded sign)."""
    return Mode(False, n, np.sin, np.cos, rest_sign_array)


def is_symbolic_input(value) -> bool:
    """Whether ``value`` (nested lists included) holds a sympy object."""
    if isinstance(value, (sp.Basic, sp.MatrixBase)):
        return True
    if isinstance(value, (list, tuple)):
        return any(is_symbolic_input(v) for v in value)
    if isinstance(value, np.ndarray) and value.dtype == object:
        return any(is_symbolic_input(v) for v in value.flat)
    return False


def prepare(robot, inputs: dict, widths: dict | None = None):
    """Check ``inputs`` (name -> value or None) and return ``(mode, columns)``.

    ``columns[name]`` is a list of ``width`` scalars (``width`` = dof unless
    given in ``widths``), or None where the input was None. Raises ValueError
    naming the input for a wrong shape or a non-finite value.
    """
    widths = widths or {}
    n = robot.dof
    if robot.is_symbolic or any(is_symbolic_input(v) for v in inputs.values() if v is not None):
        columns = {}
        for name, value in inputs.items():
            if value is None:
                columns[name] = None
                continue
            try:
                flat = list(as_matrix(value))
            except TypeError as exc:
                raise TypeError(f"{name}: {exc}") from None
            width = widths.get(name, n)
            if len(flat) != width:
                raise ValueError(f"{name} has {len(flat)} entries; this {n}-DoF robot needs {width}")
            columns[name] = [as_expr(v) for v in flat]
        return SYMBOLIC, columns

    arrays, batch = {}, None
    for name, value in inputs.items():
        if value is None:
            continue
        width = widths.get(name, n)
        try:
            arr = np.asarray(value)
            if arr.dtype.kind in "USO" and any(isinstance(v, (str, bytes)) for v in arr.flat):
                raise TypeError(f"{name} must be an array of numbers, got text (text is never evaluated)")
            arr = arr.astype(float, copy=False)
        except (TypeError, ValueError) as exc:
            if "text is never evaluated" in str(exc):
                raise
            raise ValueError(f"{name} must be an array of numbers, got {type(value).__name__}") from None
        if arr.ndim == 0 or arr.shape[-1] != width or arr.ndim > 2:
            raise ValueError(f"{name} has shape {arr.shape}; expected ({width},) for one state "
                             f"or (N, {width}) for a batch")
        if arr.ndim == 2:
            if batch is not None and arr.shape[0] != batch:
                raise ValueError(f"{name} has {arr.shape[0]} states but the other inputs have {batch}")
            batch = arr.shape[0]
        arrays[name] = arr
    if batch is None:
        # One state: plain Python floats, checked without numpy's per-call overhead (this is the hot path).
        columns = {}
        for name in inputs:
            values = arrays[name].tolist() if name in arrays else None
            if values is not None and not all(map(math.isfinite, values)):
                raise ValueError(f"{name} holds non-finite values")
            columns[name] = values
        return SCALAR, columns
    columns = {}
    for name in inputs:
        if name not in arrays:
            columns[name] = None
            continue
        if not np.isfinite(arrays[name]).all():
            raise ValueError(f"{name} holds non-finite values")
        arr = np.broadcast_to(arrays[name], (batch, arrays[name].shape[-1]))
        columns[name] = list(np.ascontiguousarray(arr.T))
    return batch_mode(batch), columns


def pack(mode: Mode, nested):
    """Scalars nested as a vector or a matrix -> numpy array (batch axis first) or sympy Matrix."""
    if mode.symbolic:
        return sp.Matrix(nested)
    if mode.batch is None:
        return np.array(nested, dtype=float)
    shape = np.shape(np.empty(_shape(nested)))
    out = np.empty((mode.batch,) + shape)
    for index in np.ndindex(*shape):
        item = nested
        for k in index:
            item = item[k]
        out[(slice(None),) + index] = item
    return out


def _shape(nested):
    shape = []
    while isinstance(nested, (list, tuple)):
        shape.append(len(nested))
        nested = nested[0]
    return tuple(shape)
