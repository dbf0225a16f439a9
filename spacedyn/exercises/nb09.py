"""Notebook 09 (the free-floating arm): which way and how far the spacecraft turns when joint 1 turns
(09.1), and whether the same joint path run twice as slowly turns it more, less or the same (09.2)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.algorithms.floating_base import IDENTITY_POSE
from spacedyn.applications import trajectory
from spacedyn.applications.simulate_floating import simulate_floating
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.numeric.floating import floating_frame_poses

__all__ = ["Q_START_DEG", "Q_END_DEG", "DURATION", "JOINT_1_TURN_DEG", "JOINT_1_DURATION"]

#: notebook 09's joint motion: from this folded pose to the stretched one [deg] in DURATION [s]
Q_START_DEG = (0.0, 0.0, -20.0, 110.0, -90.0, 0.0, 0.0)
Q_END_DEG = (60.0, 0.0, -75.0, 60.0, 15.0, 0.0, 0.0)
DURATION = 90.0
#: exercise 09.1: joint 1 alone turns by this much [deg] from Q_START_DEG, in this time [s]
JOINT_1_TURN_DEG, JOINT_1_DURATION = 30.0, 30.0


@lru_cache(maxsize=None)
def _craft():

    return load_robot("canadarm2_on_spacecraft")


def _run(q_start_deg, q_end_deg, duration):
    """The spacecraft's final pose after the rest-to-rest quintic of the joints, free floating from rest."""

    motion = trajectory.quintic(np.radians(q_start_deg), np.radians(q_end_deg), duration)

    run = simulate_floating(_craft(), (0.0, duration), joints=motion, t_eval=[0.0, duration],
                            rtol=1e-10, atol=1e-10)
    return run


@lru_cache(maxsize=None)
def spacecraft_turn_about_joint_1() -> float:
    """The spacecraft's turn [deg] about joint 1's axis (positive: the way joint 1 turns) when joint 1
    alone turns by JOINT_1_TURN_DEG from Q_START_DEG."""
    from scipy.spatial.transform import Rotation


    end = list(Q_START_DEG)
    end[0] += JOINT_1_TURN_DEG
    run = _run(Q_START_DEG, tuple(end), JOINT_1_DURATION)
    axis = floating_frame_poses(_craft(), IDENTITY_POSE, np.radians(Q_START_DEG))[2][:3, 2]   # z of {1}
    turn = Rotation.from_quat(run.base_quaternion[-1]).as_rotvec()
    return float(np.degrees(turn @ axis))


def _which_turn() -> str:
    phi = spacecraft_turn_about_joint_1()
    if abs(phi) < 0.01:
        return "a"
    if phi > 0:
        return "b"
    if phi > -1.0:
        return "c"
    return "d" if phi >= -JOINT_1_TURN_DEG else "e"


@lru_cache(maxsize=None)
def final_attitudes():
    """(final quaternion of the notebook's 90 s motion, of the same path in 180 s) [x, y, z, w]."""
    fast = _run(Q_START_DEG, Q_END_DEG, DURATION)
    slow = _run(Q_START_DEG, Q_END_DEG, 2 * DURATION)
    return tuple(fast.base_quaternion[-1]), tuple(slow.base_quaternion[-1])


def _slower() -> str:
    from scipy.spatial.transform import Rotation

    fast, slow = (Rotation.from_quat(q) for q in final_attitudes())
    if np.degrees((fast.inv() * slow).magnitude()) < 1e-3:
        return "same"
    return "larger" if slow.magnitude() > fast.magnitude() else "smaller"


register(Exercise(
    key="09.1",
    title="Which way, and how far, does the spacecraft turn when joint 1 turns?",
    expected=_which_turn,
    options={
        "a": "it does not turn: no external torque acts on the spacecraft",
        "b": "it turns the same way as joint 1",
        "c": "it turns the opposite way, but hardly: well under a degree",
        "d": "it turns the opposite way, by a large part of the 30 degrees, but less than 30 degrees",
        "e": "it turns the opposite way, by more than 30 degrees",
    },
    explanations={
        "a": "Nothing outside pushes, but the arm pushes on the spacecraft at the shoulder: joint 1's motor turns "
             "the arm one way and the spacecraft the other, and their angular momenta must add up to zero.",
        "b": "The total angular momentum stays zero: if the arm turns one way, something must turn the other way, "
             "and the only other body is the spacecraft.",
        "c": "That is what a spacecraft far heavier than the arm would do (section 8). Compare the arm's inertia "
             "about joint 1's axis with the spacecraft's (section 3 prints both).",
        "d": "Angular momentum about the axis stays zero, roughly I_sc phi + I_arm (phi + 30 deg) = 0: the spacecraft "
             "turns back by 30 deg I_arm / (I_arm + I_sc), most of the 30 deg when the arm's inertia is several times "
             "the spacecraft's, and the arm turns only the rest in space.",
        "e": "Then the arm too would turn backwards in space (the joint angle is the difference of the two turns): "
             "both would turn the same way, and their angular momenta could not cancel.",
    },
    solution=r"""
**d.** No external moment acts, so the angular momentum of spacecraft and arm stays zero. About joint 1's
axis, roughly, $I_{sc}\,\varphi + I_{arm}\,(\varphi + \Delta q_1) = 0$: the spacecraft turns by
$\varphi = -\Delta q_1\, I_{arm} / (I_{arm} + I_{sc})$, the opposite way and by less than $\Delta q_1$, and the
arm turns by $\varphi + \Delta q_1$ in space. With the arm's inertia about the shoulder several times the
spacecraft's (section 3: about 15 000 kg m² about joint 1's axis, against the spacecraft's 5222 kg m² about
its $z$ axis, the same direction), the spacecraft takes most of the turn: $30° \cdot 15342 / (15342 + 5222)
\approx 22°$ by this estimate; the simulation gives a little less, about 21° (the arm's inertia changes as it
turns, and the spacecraft also shifts and tilts a little).
""",
    mistakes=(
        Mistake(answer=lambda: "a", words=("not the right choice", "angular momenta")),
        Mistake(answer=lambda: "b", words=("not the right choice", "the other way")),
        Mistake(answer=lambda: "c", words=("far heavier",)),
        Mistake(answer=lambda: "e", words=("could not cancel",)),
    ),
))

register(Exercise(
    key="09.2",
    title="The same joint path twice as slowly: a larger, smaller or the same attitude change?",
    expected=_slower,
    options={
        "larger": "a larger attitude change: the spacecraft has twice the time to turn",
        "smaller": "a smaller attitude change: the joints push more gently",
        "same": "the same attitude change",
    },
    explanations={
        "larger": "Twice the time, yes, but at zero momentum the spacecraft's rate is J_bm(q) qd: half the joint "
                  "rate gives half the spacecraft's rate, for twice as long.",
        "smaller": "The joints do push more gently, and the spacecraft turns half as fast, but for twice as long.",
        "same": "At zero momentum the spacecraft's motion is J_bm(q) dq along the joint path, whatever the speed.",
    },
    solution=r"""
**The same.** At zero momentum, $\nu_b = J_{bm}(q)\,\dot q$: the spacecraft's displacement is
$\int J_{bm}(q)\,dq$ along the joint path, whatever the speed. Halving the speed halves $\dot q$ and doubles
the time, so the attitude change is unchanged. It does depend on the **path**: moving the joints one after
another instead of together to the same end pose leaves the spacecraft at a different attitude.
""",
    mistakes=(
        Mistake(answer=lambda: "larger", words=("not the right choice", "half the spacecraft's rate")),
        Mistake(answer=lambda: "smaller", words=("twice as long",)),
    ),
))
