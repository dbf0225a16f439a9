"""Headless tour of spacedyn: ``python -m spacedyn.cli.demo``.

Reproduces the source's 2R validation (tool positions in its Fig. 5 configurations, gravity
torques zero with the arm vertical), prints the closed-form M, V, G of the arm (one entry per
line), the torques of the PUMA 560 and the Panda at one state under several gravities, and
answers the source's question for the 2R arm with a new payload: it states the task (the motion, the
payload, the gravities, the limits judged), then whether its joints can still do it on Earth and on the
Moon, and how heavy a payload they could take.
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

    _task(arm)


def _task(arm) -> None:
    """The task, stated in full (motion, payload, gravities, the limits judged), then its verdict and the
    heaviest payload."""
    start, end = [0.0, 0.0], [np.pi / 2, 0.5]        # rad
    vmax, amax = 1.5, 3.0                             # rad/s, rad/s^2
    mass, com = 1.0, [0.05, 0, 0]                     # kg; m, in the tool frame {T}
    gravities = ["earth", "moon"]
    move = trajectory.quintic(start, end, vmax=vmax, amax=amax)
    degrees = lambda q: ", ".join(f"{np.degrees(x):.4g}°" for x in q)  # noqa: E731
    print("\nThe task: can the 2R arm still make its move with a new payload, on Earth and on the Moon?")
    print(f"  motion   rest to rest from q = ({degrees(start)}) to ({degrees(end)}), a quintic in "
          f"{move.duration:.4g} s: the fastest within {vmax:g} rad/s and {amax:g} rad/s^2")
    print(f"  payload  {mass:g} kg, a point mass {100 * com[0]:g} cm beyond the tool (along x of {{T}})")
    vector = lambda robot: f"[{', '.join(f'{x + 0.0:.6g}' for x in robot.gravity_vector)}] m/s^2"  # noqa: E731
    print(f"  gravity  {' and '.join(f'{name} {vector(arm.with_gravity(name))}' for name in gravities)} in the "
          f"base frame (the robot file's own: {vector(arm)})")
    print("  limits   the robot file's, judged at every sample of the motion: peak |tau|, rate, acceleration "
          "and position")
    value = lambda x: float(arm.evaluate(x))  # noqa: E731
    for joint, limit in enumerate(arm.limits, start=1):
        print(f"           joint {joint}: {value(limit.effort):g} N m, {value(limit.velocity):g} rad/s, "
              f"{value(limit.acceleration):g} rad/s^2, {np.degrees(value(limit.lower)):g}° to "
              f"{np.degrees(value(limit.upper)):g}°")
    print("\nThe verdict:")
    print(check_task(arm.with_payload(mass, com=com), move, gravity=gravities))
    print("\nThe heaviest payload the joints' torque limits allow, its centre of mass at the same point:")
    for label, best in max_payload(arm, move, com=com, gravity=gravities).items():
        print(f"  on {label}: {best}")

if __name__ == "__main__":
    main()
