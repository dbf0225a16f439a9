"""Notebook 12 (identification): the torques of a point mass glued to the 2R arm's tip from the
regressor and changed standard parameters (12.1), and how many base parameters the 2R arm has in zero
gravity (12.2)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.inertial import parameter_names
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import inverse_dynamics
from spacedyn.numeric.regressor import base_parameters, regressor

__all__ = ["STATE", "POINT_MASS"]

#: the state of the notebook's section 1: q [rad], qd [rad/s], qdd [rad/s^2]
STATE = ((0.3, -0.7), (0.4, 1.1), (-0.5, 0.9))
#: the point mass glued at the tip of link 2 (the tool frame's origin, x_2 = L2) [kg]
POINT_MASS = 0.5


@lru_cache(maxsize=None)
def _arm():
    return load_robot("planar_2r")


def _tip_torques() -> np.ndarray:
    return np.asarray(inverse_dynamics(_arm().with_payload(POINT_MASS), *STATE), dtype=float)


def _with(changes: dict) -> np.ndarray:
    """Y pi with the standard parameters of the file changed by ``changes`` (name -> added value)."""
    arm = _arm()
    pi = arm.standard_parameters()
    names = parameter_names(arm)
    for name, added in changes.items():
        pi[names.index(name)] += added
    return np.asarray(regressor(arm, *STATE) @ pi, dtype=float)


def _length() -> float:
    return float(_arm().parameters["L2"])


def _mass_only():
    return _with({"M2": POINT_MASS})


def _no_inertia():
    return _with({"M2": POINT_MASS, "MX2": POINT_MASS * _length()})


def _unchanged():
    return _with({})


_OPTIONS_1 = {"name": "tau with the point mass", "unit": "N m", "atol": 1e-6, "entries": "joints"}

register(Exercise(
    key="12.1",
    title="The torques of the 2R arm with a point mass at its tip, from the regressor alone",
    expected=_tip_torques,
    solution=r"""
A point mass $m$ at $x_2 = L_2$ on link 2's x axis changes three kinds of link 2's standard parameters, all
about the origin of frame {2}: the mass, $M_2 \mathrel{+}= m$; the first moment,
$MX_2 \mathrel{+}= m L_2$; and the inertia about the origin (parallel axes),
$YY_2 \mathrel{+}= m L_2^2$, $ZZ_2 \mathrel{+}= m L_2^2$. The torques are then $\tau = Y(q, \dot q, \ddot q)\,\pi$
with the same $Y$:

```python
pi_new = arm.standard_parameters().copy()
names = sd.parameter_names(arm)
L2 = arm.parameters["L2"]
for name, added in (("M2", 0.5), ("MX2", 0.5 * L2), ("YY2", 0.5 * L2**2), ("ZZ2", 0.5 * L2**2)):
    pi_new[names.index(name)] += added
answer = sd.regressor(arm, q, qd, qdd) @ pi_new
```

`sd.inverse_dynamics(arm.with_payload(0.5), q, qd, qdd)` gives the same torques by the recursion. Only
$ZZ_2$ of the two inertias acts here (the arm turns about z); $YY_2$ would for a spatial arm.
""",
    check_options=_OPTIONS_1,
    mistakes=(
        Mistake(answer=_unchanged, words=("without the point mass",),
                says='these are the torques of the arm without the point mass: change pi before multiplying'),
        Mistake(answer=_mass_only, words=("only the mass M2 changed", "first moment"),
                says="only the mass M2 changed: a mass away from the frame's origin also adds to the first"
                     " moment MX2 (mass times its x) and to the inertia about the origin (ZZ2)"),
        Mistake(answer=_no_inertia, words=("parallel-axis theorem",),
                says="mass and first moment are right; the inertia about frame {2}'s origin grows too: by "
                     "the parallel-axis theorem, mass times the square of its distance, in ZZ2 (and YY2)"),
    ),
))


def _base_count() -> int:
    return len(base_parameters(_arm().with_gravity("zero"), symbolic=False).names)


_OPTIONS_2 = {"name": "the number of base parameters", "atol": 0.0}

register(Exercise(
    key="12.2",
    title="How many base parameters has the 2R arm in zero gravity?",
    expected=_base_count,
    solution=r"""
**Four**: $ZZ_{1R} = ZZ_1 + L_1^2 M_2$, $ZZ_2$, $MX_2$ and $MY_2$
(`sd.base_parameters(arm.with_gravity("zero"))`). With gravity there are six: $MX_{1R}$ and $MY_1$
act on the torques only through the weight, $\tau_1 \ni g\,(MX_{1R} \cos q_1 - MY_1 \sin q_1)$.
Link 1 turns about a fixed axis, so in zero gravity its first moments never change a torque (the
force they need is carried by the bearing). An arm in orbit cannot tell where its first link's centre of mass is from its
joint torques, and needs no such knowledge to be controlled: what the torques cannot see, they do not
depend on.
""",
    check_options=_OPTIONS_2,
    mistakes=(
        Mistake(answer=lambda: 6, words=("count with gravity",),
                says='that is the count with gravity: which parameters act on the torques only through the weight?'),
        Mistake(answer=lambda: 20, words=("all the standard parameters",),
                says="those are all the standard parameters (ten a link): some never act on the torques, "
                     "others only in fixed combinations"),
        Mistake(answer=lambda: 8, words=("structure and its gravity",),
                says="that is how many standard parameters the file makes non-zero: the count depends on "
                     "the arm's structure and its gravity, not on the values"),
    ),
))
