"""Notebook 04 (mass matrix, Coriolis and gravity terms): a column of M by the unit-acceleration run.

The usual feedback of :func:`spacedyn.teaching.check`, plus the typical mistake named
(``Mistake.says``) when the answer is one of them.
"""

from __future__ import annotations

import warnings
from functools import lru_cache

import numpy as np

from spacedyn.algorithms.newton_euler import newton_euler
from spacedyn.core.errors import RobotFileWarning
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import mass_matrix

__all__ = ["Q_EX", "COLUMN"]

#: the PUMA 560 pose of exercise 04.1 [rad]: (0, 30, -20, 10, 25, 0) degrees
Q_EX = tuple(np.radians([0.0, 30.0, -20.0, 10.0, 25.0, 0.0]))
#: the column of M asked for (joint 2, the shoulder), counted from 1
COLUMN = 2


@lru_cache(maxsize=None)
def _puma():

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)   # link 1 carries only Izz, as published
        return load_robot("puma560")


def _unit_run(robot, joint: int) -> np.ndarray:
    """tau of one Newton-Euler run at Q_EX, at rest, with qdd = e_joint (counted from 1)."""

    unit = np.zeros(robot.dof)
    unit[joint - 1] = 1.0
    return np.asarray(newton_euler(robot, np.array(Q_EX), np.zeros(robot.dof), unit).tau, dtype=float)


def _column_2() -> np.ndarray:

    return mass_matrix(_puma(), np.array(Q_EX))[:, COLUMN - 1]


def _with_gravity() -> np.ndarray:
    return _unit_run(_puma(), COLUMN)                                     # gravity left on: M e_2 + G


def _column_3() -> np.ndarray:
    return _unit_run(_puma().with_gravity("zero"), COLUMN + 1)           # qdd[2] = 1: numpy counts from 0


_OPTIONS_1 = {"name": "column 2 of M", "unit": "kg m^2", "atol": 1e-6, "entries": "joints"}

register(Exercise(
    key="04.1",
    title="Column 2 of the PUMA 560's mass matrix from one unit-acceleration run",
    expected=_column_2,
    solution=r"""
With the arm at rest ($\dot q = 0$) the velocity terms vanish, with gravity switched off $G = 0$, and
with no wrench and no friction (the PUMA file has none) the recursion returns
$\tau = M(q)\,\ddot q$. For $\ddot q = e_2$ (1 rad/s² at joint 2, zero elsewhere) that is
$M(q)\,e_2$, the second column of $M$:

```python
weightless_puma = puma.with_gravity("zero")
answer = sd.newton_euler(weightless_puma, q_ex, np.zeros(6), [0, 1, 0, 0, 0, 0]).tau
```

Joint 2 is index 1 in Python. Left with gravity on, the run would return $M e_2 + G(q)$. The second
entry, $M_{22}$, is the inertia the shoulder feels; the others are the torques that an acceleration of
the shoulder asks of the other joints (equal to row 2, since $M$ is symmetric).
`sd.mass_matrix(puma, q_ex)[:, 1]` gives the same numbers by the library's numeric path, which never
runs a unit-acceleration recursion.
""",
    check_options=_OPTIONS_1,
    mistakes=(
        Mistake(answer=_with_gravity, words=("joint 2", "gravity"),
                says="your answer is column 2 plus the gravity torques G(q): switch gravity off "
                     "(puma.with_gravity(\"zero\")) so that only M qdd is left"),
        Mistake(answer=_column_3, words=("column 3",),
                says="that is column 3 of M: qdd = e_2 puts 1 rad/s^2 on joint 2, which is index 1 in Python "
                     "(numpy counts from 0)"),
    ),
))
