"""Notebook 10 (on-site customisation): which joint of the 2R arm limits the payload first on a bent
path (10.1), and by what factor Canadarm2's heaviest payload grows when its task runs twice as slowly in
zero gravity (10.2)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.applications import trajectory
from spacedyn.applications.task import max_payload
from spacedyn.applications.teaching import Check, check
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot

__all__ = ["EFFORT", "VMAX_DEG", "Q_START_DEG", "Q_END_DEG", "COM_PAYLOAD", "BOX"]

#: notebook 10's assumed Canadarm2 drives [N m] and rate limit [deg/s] (not Canadarm2's data)
EFFORT = (1000, 1000, 1000, 1000, 600, 600, 600)
VMAX_DEG = 4.0
#: its task [deg], and the payload's centre of mass in {T} [m] and box edges along x_T, y_T, z_T [m]
Q_START_DEG = (0, 0, -30, 60, -30, 0, 0)
Q_END_DEG = (60, 20, -60, 100, -40, 20, 30)
COM_PAYLOAD = (0.3, 0.0, 1.0)
BOX = (1.0, 1.0, 1.5)


def _bent_limit():
    """The heaviest payload of the 2R arm on Earth moving from (-90, 90) to (0, 90) deg in 3 s."""

    planar = load_robot("planar_2r")
    bent = trajectory.quintic(np.radians([-90, 90]), np.radians([0, 90]), 3.0)
    return max_payload(planar, bent, gravity="earth")


def _first_joint() -> int:
    return _bent_limit().joint


@lru_cache(maxsize=None)
def _factor() -> float:

    arm = load_robot("canadarm2").with_limits(effort=list(EFFORT), velocity=[np.radians(VMAX_DEG)] * 7)
    a, b, c = BOX
    shape = np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2]) / 12
    task = trajectory.quintic(np.radians(Q_START_DEG), np.radians(Q_END_DEG), vmax=np.radians(VMAX_DEG))
    slow = trajectory.quintic(np.radians(Q_START_DEG), np.radians(Q_END_DEG), 2 * task.duration)
    fast_limit = max_payload(arm, task, com=COM_PAYLOAD, shape=shape)         # zero gravity (the file's)
    slow_limit = max_payload(arm, slow, com=COM_PAYLOAD, shape=shape)
    return slow_limit.mass / fast_limit.mass


_OPTIONS_2 = {"name": "the factor", "atol": 0.2}


#: 10.2's typical answers (a factor of 4, of 2, of 8), named by their ``says`` below
_TYPICAL_FACTORS = (4.0, 2.0, 8.0)


def _hint_factor(answer, expected: float) -> str | None:
    """A nudge for a wrong factor that is none of the typical ones (those are named by their ``says``)."""
    if not isinstance(answer, (int, float, np.number)) or isinstance(answer, (bool, np.bool_)):
        return None
    if any(abs(answer - typical) <= _OPTIONS_2["atol"] for typical in _TYPICAL_FACTORS):
        return None
    if answer < 3.8:
        return ("in zero gravity every torque is inertia, M qdd + V. How do qdd and qd^2 scale when the same path "
                "takes twice as long?")
    if answer > expected:
        return "too much: every torque falls by the same factor; start from that factor."
    return None


def _compare_factor(answer, expected, reveal: bool = False) -> Check:
    verdict = check(answer, expected, reveal=reveal, **_OPTIONS_2)
    hint = _hint_factor(answer, expected) if verdict.status == "wrong" else None
    if hint is None:
        return verdict
    message, _, shown = verdict.message.partition("\n  expected: ")
    message += f"\n  hint: {hint}" + (f"\n  expected: {shown}" if shown else "")
    return Check(False, message, "wrong", verdict.name, verdict.expected_latex)


register(Exercise(
    key="10.1",
    title="Which joint of the 2R arm reaches its effort limit first on the bent path?",
    expected=_first_joint,
    options={1: "joint 1 (40 N m)", 2: "joint 2 (20 N m)"},
    explanations={
        1: "Look at the start pose. Link 1 hangs vertically through joint 1: what lever arm does joint 1 have to the "
           "payload, compared with joint 2? Then compare the two drives.",
        2: "At the start both joints see the payload at the same horizontal distance, L2, but joint 2 has half the "
           "drive.",
    },
    solution=r"""
**Joint 2.** At the start pose, link 1 hangs vertically, so its own weight passes through joint 1 and the
horizontal distance from joint 1 to the payload is just $L_2$: exactly the distance from joint 2. Both
joints must hold the same torque, $m_p g L_2$ for the payload plus $m_2 g L_2/2$ for link 2; but joint 2's
drive is 20 N m and joint 1's 40 N m, so **joint 2** runs out first, at about
$(20 - 2.35)/(9.81 \cdot 0.48) \approx 3.7$ kg held still (a little less, about 3.5 kg, because the arm is
also accelerating there). As link 1 swings up, joint 1's lever arm grows and joint 2's shrinks, but by
then joint 2 has already limited the payload. In section 8 the arm was straight: joint 1 then held the
payload at $L_1 + L_2 = 0.98$ m against joint 2's 0.48 m, and carried both links too, so joint 1 limited
first. **What limits a task is the ratio of each joint's torque to its own drive, and the torque depends
on the lever arms of the pose, not on which joint is "bigger".**
""",
    mistakes=(Mistake(answer=lambda: 1, words=("not the right choice", "lever arm")),),
))

register(Exercise(
    key="10.2",
    title="By what factor does the heaviest payload grow when the task runs twice as slowly in zero gravity?",
    expected=_factor,
    solution=r"""
Running the same path in twice the time halves every rate and quarters every acceleration, so
$M(q)\ddot q$ falls to a quarter and so does $V(q, \dot q)$, which is quadratic in the rates. In zero gravity
that is every torque: **each joint needs a quarter of the torque along the whole task**, for the arm and
for the payload alike. At the limiting joint and instant, the drive's limit $E$ is shared between the arm's
own torque $a$ and the payload's, $m\,b$ per kg: $a + m b = E$, so $m = (E - a)/b$. Twice as slow,
$a/4 + m b/4 = E$ gives $m = (4E - a)/b = 4\,(E - a)/b + 3a/b$: **more than four times**, because the arm's
own torque shrinks too and frees more of the drive for the payload. Here the factor is about 4.6. On Earth
the holding torque $G(q)$ does not change with the speed, so slowing down helps far less: the arm of
section 5 could not do the task at any speed.
""",
    check_options=_OPTIONS_2,
    compare=_compare_factor,
    mistakes=(
        Mistake(answer=lambda: _TYPICAL_FACTORS[0], words=("too small", "the arm needs to move itself"),
                says="4 is how much less torque the same payload needs. What about the torque the arm needs to "
                     "move itself, and where does the share of the drive it frees go?"),
        Mistake(answer=lambda: _TYPICAL_FACTORS[1], words=("too small", "twice as long"),
                says="2 is how much the rates fall. In zero gravity every torque is inertia, M qdd + V: how do "
                     "qdd and qd^2 scale when the same path takes twice as long?"),
        Mistake(answer=lambda: _TYPICAL_FACTORS[2], words=("too large", "start from that factor"),
                says="too much: every torque falls by the same factor; start from that factor."),
    ),
))
