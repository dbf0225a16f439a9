"""Notebook 07 (generated code): the gravity torques of the 2R arm with a payload whose mass m_p stays an
input of the generated functions, evaluated for another container than the robot file's."""

from __future__ import annotations

from functools import lru_cache

import numpy as np

from spacedyn.exercises import Exercise, Mistake, register
from spacedyn.model.load import load_robot
from spacedyn.model.save import robot_to_mapping
from spacedyn.numeric.fixed import gravity_torques

__all__ = ["payload_arm", "M_P_DEFAULT", "M_P_EXERCISE", "Q_EX_DEG"]

#: the payload's mass in the robot file [kg], and the container of the exercise [kg]
M_P_DEFAULT, M_P_EXERCISE = 1.5, 2.5
#: the pose of the exercise [deg]
Q_EX_DEG = (30.0, 45.0)


def payload_arm():
    """planar_2r with a point payload at the tool whose mass is the named parameter m_p (1.5 kg), built
    as notebook 07 builds it: the robot file's content with a ``payload:`` block."""

    spec = robot_to_mapping(load_robot("planar_2r"))
    spec["parameters"]["m_p"] = M_P_DEFAULT
    spec["payload"] = {"mass": "m_p"}
    return load_robot(spec)


@lru_cache(maxsize=None)
def _arm():
    return payload_arm()


def _G(robot) -> np.ndarray:

    return gravity_torques(robot, np.radians(Q_EX_DEG))


def _expected() -> np.ndarray:
    return _G(_arm().with_parameters(m_p=M_P_EXERCISE))


def _default_mass() -> np.ndarray:
    return _G(_arm())                                           # the file's 1.5 kg, folded in


def _pose_in_degrees() -> np.ndarray:
    return gravity_torques(_arm().with_parameters(m_p=M_P_EXERCISE), np.array(Q_EX_DEG))   # 30 and 45 taken as rad


def _rod_shortcut() -> np.ndarray:

    robot = load_robot("planar_2r")
    return _G(robot.with_parameters(m2=robot.parameters["m2"] + M_P_EXERCISE))   # the container spread on link 2


_OPTIONS = {"name": "G at q_ex", "unit": "N m", "atol": 1e-6, "entries": "joints"}

register(Exercise(
    key="07.1",
    title="Generated gravity torques with the payload's mass kept as an input",
    expected=_expected,
    solution=r"""
`parameters=["m_p"]` keeps the payload's mass an input of every generated function, with the robot
file's 1.5 kg as its default; in Python it is the keyword `params`:

```python
code_p = sd.generate(arm_p, "python", parameters=["m_p"])
gen_p = code_p.load_python()
answer = gen_p.G(q_ex, params={"m_p": 2.5})
```

The header of that file says `Parameters kept as inputs (defaults): m_p = 1.5`. The payload at the tool
adds its weight $m_p g$ times its horizontal distance from each joint:
$m_p g L_2 \cos(q_1 + q_2)$ to $G_2$ and $m_p g\,(L_1 \cos q_1 + L_2 \cos(q_1 + q_2))$ to $G_1$. The closed
form says the same: in `sd.derive(arm_p)` the payload's mass stays the symbol $m_p$, and
$G_2 = \tfrac{1}{2} L_2 g m_2 \cos(q_1 + q_2) + L_2 g m_p \cos(q_1 + q_2)$, affine in $m_p$. The same payload
given in code, `robot.with_payload(2.5)`, gives the same torques; the rod shortcut
`robot.with_parameters(m2=3.5)` puts the container at mid-link and gets $G_2$ too small.
""",
    check_options=_OPTIONS,
    mistakes=(
        Mistake(answer=_default_mass, words=("too small", "the robot file's payload mass"),
                says="that is G with the robot file's payload mass: keep m_p as an input (parameters=[\"m_p\"]) "
                     "and pass the container's mass as params={\"m_p\": ...}"),
        Mistake(answer=_rod_shortcut, words=("joint 2", "too small", "mid-link"),
                says="that is link 2 made heavier: it puts the container's weight at mid-link, L2/2, but the "
                     "container sits at the tool, at L2"),
        Mistake(answer=_pose_in_degrees, words=("taken as radians", "q_ex"),
                says="that is G at q = (30, 45) taken as radians: the generated functions take q in rad, so pass "
                     "q_ex (np.radians([30, 45]))"),
    ),
))
