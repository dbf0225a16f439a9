"""3-vector and 3x3 algebra on tuples of scalars.

A scalar may be a Python number, a numpy array (one value per state of a
batch), a sympy expression or a recorded variable of :mod:`spacedyn.core.tape`: the
same formulas then serve numeric, batched, symbolic and compiled evaluation.
Vectors are 3-tuples; matrices are 3-tuples of rows.
"""

from __future__ import annotations


def add(a, b):
    """a + b for 3-vectors as tuples of any scalar (float, numpy batch, sympy, tape)."""
    return (a[0] + b[0], a[1] + b[1], a[2] + b[2])


def sub(a, b):
    """a - b for 3-vectors as tuples of any scalar (float, numpy batch, sympy, tape)."""
    return (a[0] - b[0], a[1] - b[1], a[2] - b[2])


def scale(s, a):
    """s a (a scalar times a 3-vector) for 3-vectors as tuples of any scalar (float, numpy batch, sympy, tape)."""
    return (s * a[0], s * a[1], s * a[2])


def dot(a, b):
    """a . b for 3-vectors as tuples of any scalar (float, numpy batch, sympy, tape)."""
    return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]


def cross(a, b):
    """a x b for 3-vectors as tuples of any scalar (float, numpy batch, sympy, tape)."""
    return (a[1] * b[2] - a[2] * b[1],
            a[2] * b[0] - a[0] * b[2],
            a[0] * b[1] - a[1] * b[0])


def mat_vec(m, v):
    """m @ v."""
    return (dot(m[0], v), dot(m[1], v), dot(m[2], v))


def mat_t_vec(m, v):
    """m.T @ v."""
    return (m[0][0] * v[0] + m[1][0] * v[1] + m[2][0] * v[2],
            m[0][1] * v[0] + m[1][1] * v[1] + m[2][1] * v[2],
            m[0][2] * v[0] + m[1][2] * v[1] + m[2][2] * v[2])


def mat_mat(a, b):
    """a @ b."""
    cols = tuple(zip(*b))
    return tuple(tuple(dot(row, col) for col in cols) for row in a)


def z_axis(s):
    """s * [0, 0, 1]."""
    return (0, 0, s)


ZERO = (0, 0, 0)
IDENTITY = ((1, 0, 0), (0, 1, 0), (0, 0, 1))
