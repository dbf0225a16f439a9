#!/usr/bin/env python
"""Time spacedyn's regressor against Pinocchio's computeJointTorqueRegressor, and the symbolic models.

    python benchmarks/bench_regressor.py            # everything
    python benchmarks/bench_regressor.py --quick    # skips the slow derive() runs (PUMA-like and Panda, today's route)

* Y for N Panda states (default 10,000): ``spacedyn.regressor`` on the (N, n) batch and one state at a
  time, against ``pin.computeJointTorqueRegressor`` in a Python loop (checked to agree first);
* ``derive(robot, inertial="symbols")`` (M, V, G from the ring regressor, every inertial quantity a
  standard-parameter symbol) against today's route ``derive(robot.symbolic(inertial=True))`` for a 6-joint
  arm with PUMA-like geometry and all 60 inertial quantities non-zero, and for the shipped Panda.

Ratios are "other time / spacedyn time": above 1 means the new route is faster. Timings are never
asserted in tests.
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np
import sympy as sp

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

import pinocchio as pin  # noqa: E402
from timing import best_time, cpu_name, fmt_ratio, fmt_time  # noqa: E402

import spacedyn as sd  # noqa: E402
from spacedyn import reference as pm  # noqa: E402

FROM_PINOCCHIO = [4, 5, 7, 6, 8, 9, 1, 2, 3, 0]


def load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(name)


def puma_like_full():
    """The PUMA 560 geometry with every mass, centre-of-mass coordinate and inertia entry non-zero."""
    robot = load("puma560")
    rng = np.random.default_rng(0)
    links = []
    for link in robot.links:
        a, b, c = rng.uniform(0.01, 0.1, 3)
        rot, _ = np.linalg.qr(rng.normal(size=(3, 3)))
        inertia = rot @ np.diag([b + c, a + c, a + b]) @ rot.T
        links.append(replace(link, mass=sp.Float(float(rng.uniform(1, 10))),
                             com=tuple(sp.Float(float(x)) for x in rng.uniform(-0.1, 0.1, 3)),
                             inertia=sp.ImmutableMatrix(3, 3, [sp.Float(float(x)) for x in inertia.flat])))
    return replace(robot, links=tuple(links), name="puma_like_full")


def bench_regressor(batch):
    robot = load("panda")
    ref = pm.build(robot)
    rng = np.random.default_rng(1)
    Q, QD, QDD = (rng.uniform(-np.pi, np.pi, (batch, 7)), rng.uniform(-2, 2, (batch, 7)),
                  rng.uniform(-5, 5, (batch, 7)))
    start = time.perf_counter()
    sd.regressor(robot, Q[0], QD[0], QDD[0])
    compile_time = time.perf_counter() - start
    for k in range(5):
        pin_Y = pin.computeJointTorqueRegressor(ref.model, ref.data, Q[k], QD[k], QDD[k]).reshape(7, 70)
        pin_Y = np.concatenate([pin_Y[:, 10 * i: 10 * i + 10][:, FROM_PINOCCHIO] for i in range(7)], axis=1)
        if not np.allclose(sd.regressor(robot, Q[k], QD[k], QDD[k]), pin_Y, rtol=1e-9, atol=1e-9):
            raise SystemExit("spacedyn and Pinocchio disagree on Y: not timing")

    def pin_loop():
        for k in range(batch):
            pin.computeJointTorqueRegressor(ref.model, ref.data, Q[k], QD[k], QDD[k])

    def ours_loop():
        for k in range(batch):
            sd.regressor(robot, Q[k], QD[k], QDD[k])

    t_batch = best_time(lambda: sd.regressor(robot, Q, QD, QDD), repeats=3)
    t_pin = best_time(pin_loop, repeats=3)
    t_loop = best_time(ours_loop, repeats=3)
    print(f"## Y of the Panda, {batch:,} states (first call traces and compiles: {fmt_time(compile_time)})\n")
    print("| | time | Pinocchio loop / this |")
    print("|---|---|---|")
    print(f"| spacedyn.regressor, one (N, 7) batch | {fmt_time(t_batch)} | {fmt_ratio(t_pin, t_batch)} |")
    print(f"| spacedyn.regressor, Python loop | {fmt_time(t_loop)} | {fmt_ratio(t_pin, t_loop)} |")
    print(f"| pin.computeJointTorqueRegressor, Python loop | {fmt_time(t_pin)} | 1 |\n")


def timed(function):
    """CPU time of one call [s] (derive is single-threaded: CPU time does not depend on other load)."""
    start = time.process_time()
    function()
    return time.process_time() - start


def bench_derive(quick):
    print("## derive, every inertial quantity a symbol (CPU time)\n")
    print("| robot | derive(robot, inertial=\"symbols\") | derive(robot.symbolic(inertial=True)) | ratio |")
    print("|---|---|---|---|")
    for name, robot in (("6R, PUMA-like geometry, 60 inertial symbols", puma_like_full()),
                        ("puma560 (shipped)", load("puma560")), ("panda (shipped)", load("panda"))):
        fast = timed(lambda: sd.derive(robot, inertial="symbols"))
        today = lambda: sd.derive(robot.symbolic(inertial=True))  # noqa: E731
        slow = None if quick and name != "puma560 (shipped)" else timed(today)
        ratio = fmt_ratio(slow, fast) if slow else "n/a"
        print(f"| {name} | {fast:.2f} s | {'skipped' if slow is None else f'{slow:.2f} s'} | {ratio} |")
    expanded = timed(lambda: sd.derive(load("panda"), inertial="symbols", simplify=False))
    print(f"| panda, simplify=False (expanded Y coefficients) | {expanded:.2f} s | | |")
    print()


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--batch", type=int, default=10_000)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args(argv)
    print(f"# spacedyn regressor benchmark ({cpu_name()})\n")
    bench_regressor(args.batch)
    bench_derive(args.quick)


if __name__ == "__main__":
    main()
