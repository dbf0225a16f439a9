"""Notebook 13 (an arm from its URDF): where the UR5's flange tool0 is at q = 0 in the world (13.1), and
how many joints the Panda's chain to its hand's tool centre point has (13.2). Both need example-robot-data
(the ``notebooks`` extra)."""

from __future__ import annotations

import warnings
from dataclasses import replace
from functools import lru_cache

import numpy as np

from spacedyn.algorithms.kinematics import forward_kinematics
from spacedyn.applications.urdf import example_robot_urdf, from_urdf
from spacedyn.core.errors import RobotFileWarning
from spacedyn.exercises import Exercise, Mistake, register

__all__ = ["UR5_TIP", "PANDA_TIP"]

#: the chains' ends the notebook reads
UR5_TIP = "tool0"
PANDA_TIP = "panda_hand_tcp"


@lru_cache(maxsize=None)
def _read(name: str, tip: str):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)  # what the URDF holds and spacedyn does not keep: shown in the notebook
        return from_urdf(example_robot_urdf(name), tip_link=tip)


def _flange(robot) -> np.ndarray:
    return np.asarray(forward_kinematics(robot, np.zeros(robot.dof)), dtype=float)[:3, 3]


def _in_world() -> np.ndarray:
    return _flange(_read("ur5", UR5_TIP))


def _in_frame_0() -> np.ndarray:
    return _flange(replace(_read("ur5", UR5_TIP), mount=None))


def _frame_6() -> np.ndarray:
    return _flange(replace(_read("ur5", UR5_TIP), tool=None))


_OPTIONS_1 = {"name": "the position of tool0", "unit": "m", "atol": 1e-6, "entries": "xyz"}

register(Exercise(
    key="13.1",
    title="Where is the UR5's flange tool0 at q = 0, in the URDF's world frame?",
    expected=_in_world,
    solution=r"""
`sd.forward_kinematics(arm, np.zeros(6))[:3, 3]`: the pose of the chain's tip link, `tool0`, in the
world of the URDF (its root link `world`), because the robot holds the whole chain: the **mount** (row
`W`: frame {0} 0.089 m above the world, turned half a revolution about z), the six DH rows, and the
**tool frame** (row `T`: `tool0` beyond frame {6}). At $q = 0$ the UR5 lies stretched out:
$x \approx 0.817$ m (the two long links, 0.425 + 0.392 m), $y \approx 0.191$ m (the shoulder and wrist
offsets), $z \approx -0.005$ m (the shoulder height minus the wrist's drop). The mount's half turn is
why x and y have the URDF's signs and not the opposite ones of frame {0}.
""",
    check_options=_OPTIONS_1,
    mistakes=(
        Mistake(answer=_in_frame_0, words=("frame {0}, the DH base frame", "mount"),
                says="this is the position in frame {0}, the DH base frame: the mount (row W) places frame"
                     " {0} in the URDF's world, raised and turned about z"),
        Mistake(answer=_frame_6, words=("frame {6}", "tool frame"),
                says="this is the origin of frame {6}, the last joint's DH frame: tool0 is the tool frame "
                     "(row T) beyond it"),
    ),
))


def _panda_joints() -> int:
    return _read("panda", PANDA_TIP).dof


_OPTIONS_2 = {"name": "the number of joints", "atol": 0.0}

register(Exercise(
    key="13.2",
    title="How many joints has the Panda read up to its hand's tool centre point?",
    expected=_panda_joints,
    solution=r"""
**Seven**, `panda_joint1` to `panda_joint7`:

```python
panda = sd.from_urdf(sd.urdf.example_robot_urdf("panda"), tip_link="panda_hand_tcp")
answer = panda.dof
```

Without `tip_link` the reader stops: past `panda_hand` the moving joints branch into the two
fingers, and a serial DH chain has one end. With the tool centre point as the tip, the chain's moving
joints are the seven revolute ones. The fixed joints (`panda_joint8`, `panda_hand_joint`,
`panda_hand_tcp_joint`) carry no $q$: their links are merged into link 7's body, and the last one's
origin becomes the tool frame. The two prismatic finger joints are off the chain: frozen at $q = 0$
and their links merged into the hand (the warning says so), so their mass still counts in the
dynamics.
""",
    check_options=_OPTIONS_2,
    mistakes=(
        Mistake(answer=lambda: 9, words=("finger joints are off the chain",),
                says="the two finger joints are off the chain to the tool centre point: they are frozen, "
                     "not joints of the robot"),
        Mistake(answer=lambda: 12, words=("counts the fixed joints",),
                says="that counts the fixed joints too: a fixed joint has no q; its link joins a body or "
                     "becomes the tool frame"),
        Mistake(answer=lambda: 8, words=("panda_joint8 is a fixed joint",),
                says='panda_joint8 is a fixed joint: it has no q'),
    ),
))
