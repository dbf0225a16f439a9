"""The source paper's validation case, named once for the notebooks and the tests.

White, Assad-Uz-Zaman and Islam (UW-Green Bay) validate their tool on a planar 2R arm with
L1 = 0.5 m and L2 = 0.48 m (``robots/planar_2r.yaml``): its kinematics in three configurations
(their Fig. 5; the first, both joints at 0, puts the tool at [0.98, 0, 0] m), and its joint torques
while each joint turns from 0 to 180 degrees with the other held (their Fig. 6; zero gravity
torque at 90 degrees, where the weights act through the joints).
"""

from __future__ import annotations

import math

__all__ = ["ROBOT", "FIG5_CONFIGURATIONS", "FIG6_SWEEP_DEG", "tool_at_zero"]

#: the validation arm, a shipped robot file
ROBOT = "planar_2r"

#: Fig. 5: label -> joint angles (q1, q2) [rad]; the first is the paper's stated case
FIG5_CONFIGURATIONS = {
    "q = (0°, 0°)": (0.0, 0.0),
    "q = (30°, 60°)": (math.radians(30.0), math.radians(60.0)),
    "q = (90°, -90°)": (math.radians(90.0), math.radians(-90.0)),
}

#: Fig. 6: the swept joint turns from 0 to 180 degrees, the other joint held at 0
FIG6_SWEEP_DEG = (0.0, 180.0)


def tool_at_zero(L1: float = 0.5, L2: float = 0.48) -> tuple:
    """The tool origin [m] with both joints at 0: [L1 + L2, 0, 0], [0.98, 0, 0] for the paper's arm."""
    return (L1 + L2, 0.0, 0.0)
