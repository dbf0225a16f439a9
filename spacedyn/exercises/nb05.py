"""Notebook 05 (the source paper's validation on the 2R arm): where joint 2's gravity torque vanishes
for another held q1, and the torque of joint 1 halfway through the paper's Fig. 6 move of joint 2."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.applications import trajectory
from spacedyn.applications.paper import FIG6_SWEEP_DEG, ROBOT
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import gravity_torques, inverse_dynamics

__all__ = ["HELD_Q1_DEG", "MOVE_DURATION"]

#: exercise 05.1: joint 1 held at this angle [deg] while joint 2 is swept at rest
HELD_Q1_DEG = 30.0
#: the duration [s] of notebook 05's Fig. 6 moves (a rest-to-rest quintic of one joint, 0 -> 180 deg)
MOVE_DURATION = 3.0


@lru_cache(maxsize=None)
def _robot():

    return load_robot(ROBOT)


def _tau_2_at_rest(q2_deg: float) -> float:

    return float(gravity_torques(_robot(), np.radians([HELD_Q1_DEG, q2_deg]))[1])


def _zero_angle() -> float:
    """The q2 [deg] in the Fig. 6 sweep range where joint 2's gravity torque vanishes (q1 held)."""
    from scipy.optimize import brentq

    low, high = FIG6_SWEEP_DEG
    return brentq(_tau_2_at_rest, low, high, xtol=1e-12)


def _midpoint():
    """The state halfway through the quintic move of joint 2 from 0 to 180 deg, joint 1 held at 0."""

    move = trajectory.quintic(np.radians([0.0, FIG6_SWEEP_DEG[0]]), np.radians([0.0, FIG6_SWEEP_DEG[1]]),
                              MOVE_DURATION)
    state = move.sample(MOVE_DURATION / 2)
    return state.q, state.qd, state.qdd


def _tau_1_midpoint() -> float:

    return float(inverse_dynamics(_robot(), *_midpoint())[0])


def _gravity_only() -> float:

    return float(gravity_torques(_robot(), _midpoint()[0])[0])


def _centrifugal_sign_flipped() -> float:
    return 2 * _gravity_only() - _tau_1_midpoint()


def _constant_rate() -> float:

    q = _midpoint()[0]
    return float(inverse_dynamics(_robot(), q, [0.0, 2.0], [0.0, 0.0])[0])


_OPTIONS_1 = {"name": "q2", "unit": "deg", "atol": 0.5}
_OPTIONS_2 = {"name": "tau_1 at the midpoint", "unit": "N m", "atol": 2e-3}

register(Exercise(
    key="05.1",
    title="Where joint 2's gravity torque vanishes when joint 1 is held at 30 degrees",
    expected=_zero_angle,
    solution=r"""
Joint 2 carries only link 2. Its weight $m_2 g$ acts at link 2's centre, and its moment about joint 2 is
the weight times the **horizontal** distance from the joint, $\tfrac{L_2}{2}\cos(q_1 + q_2)$:
$G_2 = m_2 g \tfrac{L_2}{2}\cos(q_1 + q_2)$, because link 2's angle from the horizontal is $q_1 + q_2$
($q_2$ is measured from link 1). It vanishes when link 2 is vertical, $q_1 + q_2 = 90°$, so with
$q_1 = 30°$ at $q_2 = 90° - 30° = 60°$. The paper's 90° is the case $q_1 = 0$.
""",
    check_options=_OPTIONS_1,
    mistakes=(
        Mistake(answer=lambda: 90.0, words=("too large", "measured from link 1"),
                says="90 deg makes link 2 vertical only when link 1 is horizontal; q2 is measured from link 1, "
                     "so link 2's angle from the horizontal is q1 + q2"),
        Mistake(answer=lambda: 90.0 + HELD_Q1_DEG, words=("too large", "past the vertical"),
                says="then link 2 points past the vertical; what must be 90 deg for link 2 to be vertical, "
                     "q2 alone or q1 + q2?"),
        Mistake(answer=lambda: float(np.radians(_zero_angle())), words=("looks like radians", "in deg")),
    ),
))

register(Exercise(
    key="05.2",
    title="The torque of joint 1 halfway through the Fig. 6 move of joint 2",
    expected=_tau_1_midpoint,
    solution=r"""
Halfway through the rest-to-rest quintic, $q = (0°, 90°)$: link 1 horizontal, link 2 straight up. There
$\ddot q = 0$ (the quintic's acceleration changes sign at the midpoint) and joint 2 turns at its fastest,
$\dot q_2 = \tfrac{15}{8}\,\tfrac{\pi}{T}$ = 1.963 rad/s for $T$ = 3 s, with $\dot q_1 = 0$. So
$\tau_1 = V_1 + G_1$ with

* $G_1 = g\,(m_1 \tfrac{L_1}{2} + m_2 L_1)$: link 1's weight at its centre, link 2's weight straight above the
  elbow, at $L_1$ from joint 1;
* $V_1 = -m_2 L_1 \tfrac{L_2}{2}\sin q_2\,\dot q_2^2$: the centrifugal pull $m_2 \tfrac{L_2}{2}\dot q_2^2$ of
  link 2's centre, outward along link 2 (straight up), has the lever arm $L_1$ about joint 1 and would turn
  link 1 the positive way, so the motor must supply the opposite torque.

$\tau_1 = 9.81\,(0.25 + 0.5) - 0.12 \cdot 1.963^2 \approx 7.358 - 0.463 = 6.895$ N m.
`sd.inverse_dynamics(robot, q, qd, qdd)` at the midpoint state gives the same.
""",
    check_options=_OPTIONS_2,
    mistakes=(
        Mistake(answer=_gravity_only, words=("too large", "gravity torque alone"),
                says="that is the gravity torque alone; at the midpoint joint 2 turns at its fastest, and "
                     "link 2's centrifugal pull has a lever arm about joint 1"),
        Mistake(answer=_centrifugal_sign_flipped, words=("too large", "wrong sign"),
                says="the centrifugal term has the wrong sign: the pull on link 2 would turn link 1 the positive "
                     "way, so the motor must supply the opposite torque"),
        Mistake(answer=_constant_rate, words=("close", "15/8"),
                says="that is the torque at a constant 2 rad/s; along the quintic, the rate at the midpoint is "
                     "15/8 of the average rate (180 deg in the move's duration)"),
    ),
))
