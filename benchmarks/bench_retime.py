#!/usr/bin/env python
"""spacedyn.retime side by side with toppra on the same path, limits and dynamics.

    python benchmarks/bench_retime.py               # 3 robots x 3 paths of 5 waypoints, 200 grid intervals
    python benchmarks/bench_retime.py --paths 1     # a quicker run

Robots: the Panda (its file's effort, velocity and acceleration limits), the PUMA 560 and the
Canadarm2 under the Moon's gravity (their files give position ranges only, so the drives below are
given with ``Robot.with_limits``: stated in the table's notes, the same for both tools). Each path is a
natural cubic spline through 5 random waypoints inside the joint ranges, parametrised by chord length
(toppra's ``SplineInterpolator`` with ``bc_type="natural"`` on the same knots is the same spline).

toppra: ``TOPPRA`` with its default solver (``seidel``), ``JointTorqueConstraint`` (inverse dynamics =
``spacedyn.inverse_dynamics``, one state per call, as toppra calls it), ``JointVelocityConstraint`` and
``JointAccelerationConstraint``, on the same grid of 200 intervals as spacedyn (the waypoints included);
rest to rest. Both results are checked at 10x finer sampling than the grid (the trajectory's own
derivatives, torques by ``spacedyn.check_task``), and the largest overshoot of any limit is printed.
Times are ``timing.best_time`` of the whole call (the dynamics along the path included). Nothing is
asserted: the table prints the numbers, the ratios and whether each holds every limit.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from timing import best_time, fmt_time  # noqa: E402  (benchmarks/timing.py)

import spacedyn as sd  # noqa: E402
from spacedyn.model.parts import limit_value  # noqa: E402

#: drives given to the arms whose files have none [N m], [rad/s], [rad/s^2]
PUMA_DRIVES = dict(effort=[97.6, 186.4, 89.4, 24.2, 20.1, 21.3], velocity=[8.0, 10.0, 10.0, 5.0, 5.0, 5.0],
                   acceleration=[20.0] * 6)
CANADARM_DRIVES = dict(effort=[30000, 30000, 30000, 30000, 10000, 10000, 10000], velocity=[np.radians(4.0)] * 7)


def robots():
    panda = sd.load_robot("panda")
    puma = sd.load_robot("puma560").with_limits(**PUMA_DRIVES)
    arm = sd.load_robot("canadarm2").with_limits(**CANADARM_DRIVES).with_gravity("moon")
    return {"Panda": panda, "PUMA 560": puma, "Canadarm2 (Moon)": arm}


def random_path(robot, rng, k=5, share=0.6):
    lo = np.array([limit_value(robot, i, "lower") for i in range(robot.dof)])
    hi = np.array([limit_value(robot, i, "upper") for i in range(robot.dof)])
    mid, half = 0.5 * (lo + hi), 0.5 * share * (hi - lo)
    half = np.minimum(half, 1.2)
    return mid + half * (2 * rng.random((k, robot.dof)) - 1)


def limits(robot):
    return {kind: np.array([limit_value(robot, i, kind) or np.inf for i in range(robot.dof)])
            for kind in ("effort", "velocity", "acceleration")}


def toppra_retime(robot, pts, grid):
    import toppra as ta
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    lim = limits(robot)
    knots = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(pts, axis=0), axis=1))])
    path = ta.SplineInterpolator(knots, pts, bc_type="natural")
    cons = [constraint.JointVelocityConstraint(np.stack([-lim["velocity"], lim["velocity"]], axis=1))]
    if np.isfinite(lim["acceleration"]).any():
        cons.append(constraint.JointAccelerationConstraint(np.stack([-lim["acceleration"], lim["acceleration"]], 1)))
    cons.append(constraint.JointTorqueConstraint(lambda q, qd, qdd: sd.inverse_dynamics(robot, q, qd, qdd),
                                                 np.stack([-lim["effort"], lim["effort"]], axis=1),
                                                 np.zeros(robot.dof)))
    instance = algo.TOPPRA(cons, path, gridpoints=grid, solver_wrapper="seidel")
    return instance.compute_trajectory(0, 0)


def overshoot(robot, q, qd, qdd):
    """The largest ratio |value| / limit over efforts, rates and accelerations (<= 1: holds them)."""
    tau = np.atleast_2d(sd.inverse_dynamics(robot, q, qd, qdd))
    lim = limits(robot)
    return max(float((np.abs(tau) / lim["effort"]).max()), float((np.abs(qd) / lim["velocity"]).max()),
               float((np.abs(qdd) / lim["acceleration"]).max()))


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--paths", type=int, default=3, help="paths per robot (default 3)")
    parser.add_argument("--grid", type=int, default=200, help="grid intervals (default 200)")
    args = parser.parse_args()
    rng = np.random.default_rng(2026)
    print(f"| robot | path | spacedyn [s] | toppra [s] | duration ratio | spacedyn max/limit | toppra max/limit "
          f"| spacedyn time | toppra time | speed-up |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, robot in robots().items():
        for k in range(args.paths):
            pts = random_path(robot, rng)
            fast = sd.retime(robot, pts, grid=args.grid)
            grid = fast.s
            traj = toppra_retime(robot, pts, grid)
            fine = np.linspace(0, fast.duration, 10 * len(grid))
            m = fast.sample(fine)
            ours = overshoot(robot, m.q, m.qd, m.qdd)
            tf = np.linspace(0, traj.duration, 10 * len(grid))
            theirs = overshoot(robot, traj(tf), traj(tf, 1), traj(tf, 2))
            t_ours = best_time(lambda: sd.retime(robot, pts, grid=args.grid), repeats=5, budget=2.0)
            t_theirs = best_time(lambda: toppra_retime(robot, pts, grid), repeats=5, budget=2.0)
            print(f"| {name} | {k + 1} | {fast.duration:.4f} | {traj.duration:.4f} | "
                  f"{fast.duration / traj.duration:.4f} | {ours:.4f}{' (holds)' if ours <= 1 + 1e-9 else ' OVER'} | "
                  f"{theirs:.4f}{' (holds)' if theirs <= 1 + 1e-9 else ' OVER'} | {fmt_time(t_ours)} | "
                  f"{fmt_time(t_theirs)} | {t_theirs / t_ours:.2f}x |")
    print("\nduration ratio = spacedyn / toppra (above 1: spacedyn slower); max/limit: the largest |value| / limit "
          "over every effort, rate and acceleration at 10x the grid's sampling; speed-up = toppra time / "
          "spacedyn time.")
    print(f"PUMA 560 drives given: {PUMA_DRIVES}; Canadarm2 drives given: effort {CANADARM_DRIVES['effort']} N m, "
          "4 deg/s per joint.")


if __name__ == "__main__":
    main()
