"""Notebook 11 (motion and control): what is left of a stale model's tracking error without gravity, while
moving and while holding (11.1), the holding error it leaves on Mars, from
e_end = (Kp M_model)^-1 (G - G_model) (11.2), and the fastest timing of a path with a payload (11.3)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.applications import trajectory
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import gravity_torques, mass_matrix

__all__ = ["KP", "KD", "PAYLOAD_KG", "Q_END_DEG", "DURATION", "stale_error", "holding_error", "RETIME_PAYLOAD_KG",
           "fastest_move"]

#: notebook 11's computed-torque gains [1/s^2, 1/s], the payload the model misses [kg], and the reference:
#: a rest-to-rest quintic from (0, 0) to Q_END_DEG [deg] in DURATION [s], simulated for 3 s
KP, KD = 400.0, 40.0
PAYLOAD_KG = 0.5
Q_END_DEG = (90.0, 90.0)
DURATION = 2.0
RUN = 3.0


@lru_cache(maxsize=None)
def _arm():

    return load_robot("planar_2r")


def _under(robot, world: str):
    """``robot`` under the gravity ``world``; "earth" is the robot file's own (9.81 m/s^2 along -y0)."""
    return robot if world == "earth" else robot.with_gravity(world)


@lru_cache(maxsize=None)
def stale_error(world: str) -> np.ndarray:
    """The tracking error q_ref - q [rad] (301 samples over RUN = 3 s, joints) of the arm carrying PAYLOAD_KG
    at its tool under a computed-torque controller whose model is the bare arm, both under the gravity
    ``world`` (a preset name; "earth" is the robot file's own, 9.81 m/s^2 along -y0)."""
    from spacedyn.applications.simulate import computed_torque, simulate

    model = _under(_arm(), world)
    robot = _under(_arm().with_payload(PAYLOAD_KG), world)
    move = trajectory.quintic([0.0, 0.0], np.radians(Q_END_DEG), DURATION)
    controller = computed_torque(model, move, KP, KD)
    run = simulate(robot, (0.0, RUN), q0=move.q[0], qd0=move.qd[0], torques=controller,
                   t_eval=np.linspace(0.0, RUN, 301))
    error = controller.reference_at(run.t)[0] - run.q
    error.setflags(write=False)                     # cached: shared by every caller
    return error


def _what_is_left() -> str:
    """Zero gravity: is there an error while moving (the first DURATION s), and an offset while holding?"""
    error = np.abs(stale_error("zero"))
    moving = error[:201].max()                      # t = 0 ... 2 s
    holding = error[-1].max()                       # t = 3 s, a second after the move
    earth_holding = np.abs(stale_error("earth")[-1]).max()
    moves, holds = moving > 1e-3, holding > 1e-2 * earth_holding
    return {(False, False): "none", (True, False): "moving", (False, True): "holding", (True, True): "both"}[
        (moves, holds)]


def _holding(world: str = "mars", true_mass_matrix: bool = False, flip: bool = False) -> np.ndarray:
    """(Kp M)^-1 (G - G_model) [rad] at the reference's end pose, M the model's (or the true arm's)."""

    model = _under(_arm(), world)
    robot = _under(_arm().with_payload(PAYLOAD_KG), world)
    q = np.radians(Q_END_DEG)
    missing = gravity_torques(robot, q) - gravity_torques(model, q)
    M = mass_matrix(robot if true_mass_matrix else model, q)
    return np.linalg.solve(KP * M, -missing if flip else missing)


def holding_error(world: str = "mars") -> np.ndarray:
    """e_end = (Kp M_model)^-1 (G - G_model) [deg] at the reference's end pose Q_END_DEG under ``world``.
    Joint 1's entry is exactly zero by physics (at q2 = 90 deg, M_model[0, 1] = M_model[1, 1] and the
    missing weight loads both joints alike), so its round-off is set to 0."""
    e = np.degrees(_holding(world))
    e[0] = 0.0 if abs(e[0]) < 1e-9 * np.abs(e).max() else e[0]
    return e


register(Exercise(
    key="11.1",
    title="Without gravity, what is left of the stale model's tracking error?",
    expected=_what_is_left,
    options={
        "none": "no error at all: without gravity the model misses nothing",
        "moving": "an error while the arm moves, none left once it holds still",
        "holding": "no error while the arm moves, an offset once it holds still",
        "both": "an error while the arm moves and an offset once it holds still, as on the Moon",
    },
    explanations={
        "none": "Without gravity the payload weighs nothing, but it still has its mass: accelerating it takes a "
                "torque, and the model does not know about it.",
        "moving": "The missing weight is zero, so nothing is left to drive the error once the arm holds still; "
                  "the missing inertia is the same as on Earth and drives it while the arm accelerates.",
        "holding": "Holding still, only the missing weight drives the error, and there is none. While the arm "
                   "accelerates, what does the model miss?",
        "both": "The holding offset comes from the missing weight alone: how much weight does the payload have "
                "without gravity?",
    },
    solution=r"""
**An error while the arm moves, none left once it holds still.** The model misses two things about the
payload: its **weight**, $m_p\,g$ at the tool, and its **inertia**, the torque $(M - \hat M)\,\ddot q$ it takes to
accelerate it. Without gravity the weight is zero, so $e_{end} = (K_p\,\hat M)^{-1}\,(G - \hat G) = 0$: once the
arm holds still, the error dies out. The inertia does not depend on gravity: while the arm accelerates and
decelerates, it drives the error equation as on Earth and on the Moon, and the error during the move is
of the order of the Moon's. That is what the Earth and Moon runs of section 5 show: the holding offset
scales with gravity, while the error during the move has a part, the inertia's, that no gravity changes.
""",
    mistakes=(
        Mistake(answer=lambda: "none", words=("not the right choice", "still has its mass")),
        Mistake(answer=lambda: "holding", words=("not the right choice", "what does the model miss")),
        Mistake(answer=lambda: "both", words=("not the right choice", "without gravity")),
    ),
))

_OPTIONS_2 = {"name": "the holding error", "unit": "deg", "atol": 0.01, "entries": "joints"}

register(Exercise(
    key="11.2",
    title="The holding error a stale model leaves on Mars",
    expected=holding_error,
    solution=r"""
Holding still ($\dot q = \ddot q = 0$) only the missing weight drives the error equation, and the error
settles where the feedback $\hat M K_p\,e$ makes up for it:

$$e_{end} = (K_p\,\hat M)^{-1}\,\bigl(G - \hat G\bigr),$$

with $\hat M$, $\hat G$ the model's (the bare arm's) and $G$ the loaded arm's, all under Mars gravity:

```python
mars_model, mars_arm = arm.with_gravity("mars"), loaded.with_gravity("mars")
q_hold = np.radians([90.0, 90.0])
missing = sd.gravity_torques(mars_arm, q_hold) - sd.gravity_torques(mars_model, q_hold)
answer = np.degrees(np.linalg.solve(KP * sd.mass_matrix(mars_model, q_hold), missing))
```

Joint 1's error is zero: at $q_2 = 90°$, $\hat M_{12} = \hat M_{22}$, and the missing weight loads both joints
alike (link 1 is vertical, so the payload's lever arm is $L_2$ about both), so $\hat M^{-1}$ sends it all to
joint 2. The simulated arm settles a little off this value, because it holds a little away from the
reference pose, where the formula is evaluated.
""",
    check_options=_OPTIONS_2,
    mistakes=(
        Mistake(answer=lambda: _holding("mars"), words=("joint 2", "looks like radians")),   # named generically
        Mistake(answer=lambda: np.degrees(_holding("mars", flip=True)), words=("wrong sign",),
                says="the sign: the missing weight pulls the arm below the reference, so the error q_ref - q of "
                     "joint 2 is negative"),
        Mistake(answer=lambda: np.degrees(_holding("mars", true_mass_matrix=True)), words=("the model's",),
                says="the feedback acts through the controller's model, so the mass matrix is the model's (the "
                     "bare arm's), not the loaded arm's"),
        Mistake(answer=lambda: np.degrees(_holding("earth")), words=("too large in magnitude", "on Earth"),
                says="that is the holding error on Earth; the exercise is on Mars"),
    ),
))

#: exercise 11.3: the payload [kg] at the tool origin for the fastest move from (0, 0) to Q_END_DEG
RETIME_PAYLOAD_KG = 1.0


def _path() -> np.ndarray:
    return np.radians([[0.0, 0.0], Q_END_DEG])


def fastest_move(world: str = "earth", payload: bool = True) -> float:
    """The fastest duration [s] of the straight joint-space path from (0, 0) to Q_END_DEG, at rest at both
    ends, within the planar arm's effort, velocity and acceleration limits, carrying RETIME_PAYLOAD_KG at
    its tool (:func:`spacedyn.retime`, its default grid)."""
    from spacedyn.applications.retime import retime

    robot = _arm().with_payload(RETIME_PAYLOAD_KG) if payload else _arm()
    return float(retime(_under(robot, world), _path()).duration)


def _uniform() -> float:
    """The rest-to-rest quintic of DURATION s slowed (or sped up) uniformly to just meet the limits [s]."""
    from spacedyn.applications.task import check_task

    move = trajectory.quintic([0.0, 0.0], np.radians(Q_END_DEG), DURATION)
    return float(check_task(_arm().with_payload(RETIME_PAYLOAD_KG), move).uniform_duration)


_OPTIONS_3 = {"name": "the fastest duration", "unit": "s", "atol": 0.004}

register(Exercise(
    key="11.3",
    title="The fastest move with a 1 kg payload",
    expected=fastest_move,
    solution=r"""
Keep the path, choose its timing: `sd.retime` finds the fastest $s(t)$ within every limit, with the
loaded arm's full dynamics (the payload's weight and inertia included), at rest at both ends:

```python
loaded = arm.with_payload(1.0)
path = np.radians([[0.0, 0.0], [90.0, 90.0]])
answer = sd.retime(loaded, path).duration
```

The profile is bang-bang: joint 1's rate limit holds it in the middle, its effort and acceleration
limits at the start and the end. Slowing the quintic uniformly is slower, because its rate is at its
peak only at one instant; the time-optimal profile rides on the limit for most of the way.
""",
    check_options=_OPTIONS_3,
    mistakes=(
        Mistake(answer=lambda: fastest_move(payload=False), words=("too small", "bare arm"),
                says="that is the bare arm's; the payload's weight and inertia slow it down"),
        Mistake(answer=lambda: fastest_move("zero"), words=("gravity",),
                says="that leaves gravity out: the arm lifts the payload on the way"),
        Mistake(answer=_uniform, words=("too large", "slowed uniformly"),
                says="that is the quintic slowed uniformly; keep the path but let retime choose its timing"),
    ),
))
