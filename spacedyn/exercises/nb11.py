"""Notebook 11 (motion and control): whether a stale model's tracking error is larger on Earth or on the
Moon (11.1), and the holding error it leaves on Mars, from e_end = (Kp M_model)^-1 (G - G_model) (11.2)."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.applications import trajectory
from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import gravity_torques, mass_matrix

__all__ = ["KP", "KD", "PAYLOAD_KG", "Q_END_DEG", "DURATION", "peak_errors"]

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


def _stale_error(world: str) -> np.ndarray:
    """The tracking error [rad] (samples, joints) of the loaded arm under a computed-torque controller
    whose model is the bare arm, both under the gravity ``world``."""
    from spacedyn.applications.simulate import computed_torque, simulate

    model = _under(_arm(), world)
    robot = _under(_arm().with_payload(PAYLOAD_KG), world)
    move = trajectory.quintic([0.0, 0.0], np.radians(Q_END_DEG), DURATION)
    controller = computed_torque(model, move, KP, KD)
    run = simulate(robot, (0.0, RUN), q0=move.q[0], qd0=move.qd[0], torques=controller,
                   t_eval=np.linspace(0.0, RUN, 301))
    return controller.reference_at(run.t)[0] - run.q


@lru_cache(maxsize=None)
def peak_errors() -> tuple:
    """(peak |error| on Earth, on the Moon) [rad] with the stale model."""
    return float(np.abs(_stale_error("earth")).max()), float(np.abs(_stale_error("moon")).max())


def _larger() -> str:
    earth, moon = peak_errors()
    if abs(earth - moon) <= 1e-3 * max(earth, moon):
        return "same"
    return "earth" if earth > moon else "moon"


def _holding(world: str = "mars", true_mass_matrix: bool = False, flip: bool = False) -> np.ndarray:
    """(Kp M)^-1 (G - G_model) [rad] at the reference's end pose, M the model's (or the true arm's)."""

    model = _under(_arm(), world)
    robot = _under(_arm().with_payload(PAYLOAD_KG), world)
    q = np.radians(Q_END_DEG)
    missing = gravity_torques(robot, q) - gravity_torques(model, q)
    M = mass_matrix(robot if true_mass_matrix else model, q)
    return np.linalg.solve(KP * M, -missing if flip else missing)


def _holding_mars_deg() -> np.ndarray:
    """11.2's expected answer [deg]. Joint 1's error is exactly zero (at q2 = 90 deg the model's M_12 = M_22
    and the missing weight loads both joints alike); the solve leaves round-off (about 1e-16 deg) there,
    which is set to the exact 0 so that the revealed answer and the feedback say what the solution says."""
    error = np.degrees(_holding("mars"))
    return np.where(np.abs(error) <= 1e-12 * np.abs(error).max(), 0.0, error)


register(Exercise(
    key="11.1",
    title="Is the stale model's tracking error larger on Earth or on the Moon?",
    expected=_larger,
    options={"earth": "larger on Earth", "moon": "larger on the Moon", "same": "the same on both worlds"},
    explanations={
        "earth": "The payload's weight, which the model misses, scales with gravity; its inertia does not. On Earth "
                 "the missing weight dominates, during the move and while holding.",
        "moon": "Which of the missing terms changes with gravity? The missing weight is six times smaller on the "
                "Moon; the missing inertia is the same on both worlds. Then look at the holding phase after 2 s.",
        "same": "The missing inertia is the same on both worlds, but the missing weight is not: it scales with the "
                "gravity.",
    },
    solution=r"""
**Larger on Earth.** The model misses two things about the payload: its **weight**, $m_p\,g$ at the tool,
and its **inertia**, the torque $m_p\,a$ it takes to accelerate it. The weight scales with the gravity: on
the Moon it is $1.62 / 9.81 \approx 1/6$ of Earth's. The inertia does not depend on gravity at all: the same
motion needs the same $(M - \hat M)\,\ddot q$ on both worlds. So on the Moon the error during the move is
mostly the inertia part, and once the arm holds still it settles at about a sixth of Earth's offset; on
Earth the missing weight dominates, during the move and after it. The stale model's error is larger on
Earth, here about two and a half times at its peak (less than the factor of 6 in weight, because the
inertia part is the same). So a wrong payload mass shows most clearly on Earth, in the offset while
holding; in weak gravity the same mistake shows up mostly while the arm accelerates, and updating the
model is what removes it on both worlds.
""",
    mistakes=(
        Mistake(answer=lambda: "moon", words=("not the right choice", "changes with gravity")),
        Mistake(answer=lambda: "same", words=("not the right choice", "scales with the gravity")),
    ),
))

_OPTIONS_2 = {"name": "the holding error", "unit": "deg", "atol": 0.01, "entries": "joints"}

register(Exercise(
    key="11.2",
    title="The holding error a stale model leaves on Mars",
    expected=_holding_mars_deg,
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
