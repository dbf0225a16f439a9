"""Notebook 08 (design your arm): with the designer's task on the 2R arm, which limit a growing payload
reaches first on Earth (08.1), and how the heaviest payload on Earth compares with the Moon's (08.2)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.applications.designer.model import ArmModel
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.gravity import GRAVITY_PRESETS

__all__ = ["WAYPOINTS", "heaviest_payload"]

#: the task of notebook 08's "Can the drives do the task?" cell: joint angles [rad], one waypoint a row
WAYPOINTS = ((0.0, 0.0), (1.2, -0.8), (0.3, 0.9))


@lru_cache(maxsize=None)
def heaviest_payload(world: str):
    """The :class:`~spacedyn.applications.task.PayloadLimit` of the 2R arm (its robot file's limits, no
    payload) on the designer's task through WAYPOINTS, under the gravity preset ``world`` ("earth",
    "moon", ...) in the file's direction (-y0), as the designer's task tab computes it."""
    arm = ArmModel("planar_2r")
    if not arm.set_gravity(world):
        raise ValueError(f"gravity {world!r}: {arm.error}")
    arm.waypoints = np.array(WAYPOINTS, dtype=float)
    return arm.check()[1]


def _first_limit() -> str:
    return {1: "a", 2: "b"}[heaviest_payload("earth").joint]


def _earth_against_moon() -> str:
    ratio = heaviest_payload("earth").mass / heaviest_payload("moon").mass
    weight_ratio = GRAVITY_PRESETS["moon"] / GRAVITY_PRESETS["earth"]
    if ratio > 1.1:
        return "d"
    if ratio >= 0.9:
        return "c"
    if abs(ratio / weight_ratio - 1.0) < 0.15:
        return "a"
    if ratio > weight_ratio:
        return "b"
    raise ValueError(f"Earth's heaviest payload is {ratio:.3f} of the Moon's: below the ratio of the gravities, "
                     "which the options do not cover")


register(Exercise(
    key="08.1",
    title="On Earth, which limit does a growing payload reach first?",
    expected=_first_limit,
    options={
        "a": "joint 1's effort limit (40 N m)",
        "b": "joint 2's effort limit (20 N m)",
        "c": "a velocity or acceleration limit: a heavier arm cannot move as fast",
    },
    explanations={
        "a": "Per kilogram of payload joint 1 needs about twice joint 2's torque (the payload is about twice as far "
             "from it), which its twice as strong drive just makes up for; what tips it is the arm itself: joint 1 "
             "moves both links, joint 2 only link 2, so joint 1 has less of its drive left for the payload.",
        "b": "Joint 2 has the weaker drive, but compare what each joint must move: joint 1 moves link 1, link 2 and "
             "the payload, joint 2 only link 2 and the payload, and the payload is farther from joint 1. What limits "
             "is each joint's whole torque, the arm's own share included, against its own drive.",
        "c": "The designer times each move as fast as the velocity and acceleration limits allow, from those "
             "limits alone: a payload changes the torques the motion needs, not the motion, so only an effort "
             "limit can be reached.",
    },
    solution=r"""
**a: joint 1's effort limit.** The task's motion is timed by the velocity and acceleration limits alone, so
a payload never changes it: it only adds torque, and only an effort limit can be reached. The limit comes
while the first move accelerates, with the arm nearly stretched: the payload is then about
$L_1 + L_2 = 0.98$ m from joint 1 and $L_2 = 0.48$ m from joint 2, so per kilogram joint 1 needs about twice
joint 2's torque, and its drive (40 N m) is twice joint 2's (20 N m): per kilogram, the two use about the same
share of their drives. What tips it is the arm itself: joint 1 moves and lifts both links, joint 2 only
link 2, so the arm's own torque takes about twice the share of joint 1's drive, and joint 1 has less left
for the payload. The designer's task tab (and `ArmModel.check()`) names the joint and the instant.
""",
    mistakes=(
        Mistake(answer=lambda: "b", words=("not the right choice", "its own drive")),
        Mistake(answer=lambda: "c", words=("not the right choice", "not the motion")),
    ),
))

register(Exercise(
    key="08.2",
    title="The heaviest payload on Earth, against the Moon's",
    expected=_earth_against_moon,
    options={
        "a": "about a sixth of the Moon's: the ratio of the gravities, 1.62 / 9.81",
        "b": "less than the Moon's, but clearly more than a sixth of it",
        "c": "about the same: the limit is reached while the arm accelerates, and inertia does not depend on gravity",
        "d": "more than the Moon's",
    },
    explanations={
        "a": "That would hold if the torque at the limit were all the payload's weight. Split it: the payload's "
             "weight scales with gravity, but the torque to accelerate the payload does not.",
        "b": "At the limiting instant the torque is partly weight, which scales with gravity, and partly the "
             "inertia of the accelerating arm and payload, which does not.",
        "c": "The inertia part is the same on both worlds, but the weight of the links and of the payload is six "
             "times larger on Earth, and joint 1 lifts them at that instant: that share of the drive is gone.",
        "d": "At the limiting instant joint 1 lifts the links and the payload against gravity: a stronger "
             "gravity only adds to its torque.",
    },
    solution=r"""
**b.** At the limiting instant (joint 1, while the first move accelerates) the torque splits into the
weight of the links and the payload, $G(q)$, which scales with $g$, and the torque that accelerates them,
$M(q)\ddot q + V(q, \dot q)$, which does not. Per kilogram of payload, joint 1 needs $b = b_g + b_a$ with
$b_g \propto g$, against what is left of its drive, $E - a$, after the arm's own torque $a$:
$m_{max} = (E - a)/b$. On Earth $b_g$ is six times larger, so $b$ grows, but by less than six times because
$b_a$ stays; and the arm's own weight takes more of the drive. The heaviest payload falls, to about
two fifths of the Moon's here, not to a sixth. Set the gravity to Earth in the designer's
*payload & gravity* tab (or run `ArmModel("planar_2r")` with these waypoints and `check()`) to read it.
""",
    mistakes=(
        Mistake(answer=lambda: "a", words=("not the right choice", "does not")),
        Mistake(answer=lambda: "c", words=("not the right choice", "six times larger")),
        Mistake(answer=lambda: "d", words=("not the right choice", "against gravity")),
    ),
))
