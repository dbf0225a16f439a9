"""Headless tour of spacedyn: ``python -m spacedyn.cli.demo``.

Reproduces the source's 2R validation (tool positions in its Fig. 5 configurations, gravity
torques zero with the arm vertical), prints the closed-form M, V, G of the arm (one entry per
line), the torques of the PUMA 560 and the Panda at one state under several gravities, and
answers the source's question for the 2R arm with a new payload: can its joints still do the
task on Earth and on the Moon, and how heavy a payload could they take?
"""

from __future__ import annotations

import warnings

import numpy as np
import sympy as sp

from spacedyn.algorithms.kinematics import forward_kinematics
from spacedyn.algorithms.symbolic import derive
from spacedyn.applications import paper, trajectory
from spacedyn.applications.task import check_task, max_payload
from spacedyn.core.errors import RobotFileWarning
from spacedyn.model.load import load_robot
from spacedyn.numeric.fixed import gravity_torques


def main() -> None:
    """Print the tour on stdout (the 2R validation, the closed form, real arms, the task verdict)."""
    arm = load_robot("planar_2r")
    print(arm, end="\n\n")
    print("Kinematic validation (tool position in the base frame, m):")
    for label, q in paper.FIG5_CONFIGURATIONS.items():
        position = forward_kinematics(arm, q)[:3, 3]
        print(f"  {label:16s} -> [{', '.join(f'{x:.4f}' for x in position + 0.0)}]")
    vertical = gravity_torques(arm, [np.pi / 2, 0])
    print(f"\nGravity torques with the arm vertical (q = [90, 0] deg): "
          f"[{vertical[0]:.2e}, {vertical[1]:.2e}] N m")

    model = derive(arm)
    print("\nClosed form tau = M(q) qdd + V(q, qd) + G(q), every parameter a symbol:")
    for name in ("M", "V", "G"):
        matrix = getattr(model, name)
        for index in range(len(matrix)):
            r, c = divmod(index, matrix.cols)
            if name == "M" and c < r:
                continue  # symmetric: the upper triangle
            where = f"{r + 1},{c + 1}" if matrix.cols > 1 else f"{r + 1}"
            print(f"  {name}[{where}] = {sp.sstr(matrix[index])}")

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)  # PUMA link 1 carries only Izz, as published
        for name in ("puma560", "panda"):
            robot = load_robot(name)
            q = np.linspace(-0.5, 0.5, robot.dof)
            print(f"\n{name}: gravity torques at q = linspace(-0.5, 0.5) [N m]")
            for preset in ("earth", "moon", "mars", "orbit"):
                tau = gravity_torques(robot.with_gravity(preset), q)
                print(f"  {preset:6s} [{', '.join(f'{round(t, 3) + 0.0:8.3f}' for t in tau)}]")

    carrying = arm.with_payload(1.0, com=[0.05, 0, 0])
    move = trajectory.quintic([0, 0], [np.pi / 2, 0.5], vmax=1.5, amax=3.0)
    print(f"\nThe 2R arm with a new 1 kg payload, {move.description}:")
    print(check_task(carrying, move, gravity=["earth", "moon"]))
    for label, best in max_payload(arm, move, com=[0.05, 0, 0], gravity=["earth", "moon"]).items():
        print(f"  heaviest payload on {label}: {best}")


if __name__ == "__main__":
    main()
