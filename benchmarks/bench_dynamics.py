#!/usr/bin/env python
"""Time spacedyn's numeric dynamics against Pinocchio and the Robotics Toolbox for Python.

    python benchmarks/bench_dynamics.py            # full run, derive() of every arm included
    python benchmarks/bench_dynamics.py --quick    # skips derive() of puma560 and panda

For the Panda and the PUMA 560 it times, on this machine, side by side:

* inverse dynamics, one state and a batch of N states (default 10,000): spacedyn's
  ``inverse_dynamics`` on the (N, n) batch, ``pin.rnea`` in a Python loop over the same
  states, and RTB's ``DHRobot.rne`` on the same (N, n) batch;
* the mass matrix (``mass_matrix`` vs ``pin.crba`` vs RTB ``inertia``);
* forward dynamics (``forward_dynamics`` vs ``pin.aba`` vs RTB ``accel``);

and ``spacedyn.derive(robot)`` for planar_2r, puma560 and panda.

Both reference models are built from the robot file's own modified-DH rows (Pinocchio by
``spacedyn/reference.py``, RTB here with ``RevoluteMDH``/``PrismaticMDH`` links carrying
m, r, I and the robot's gravity), and all three libraries are checked to agree before
anything is timed. Every time is the best of several repeats after a warm-up (spacedyn's
first call traces and compiles the robot; that cost is printed separately). Ratios are
"other time / spacedyn time": above 1 means spacedyn is faster. The table is markdown.

RTB is optional: ``pip install -e '.[bench]'`` (or ``pip install roboticstoolbox-python``).
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
import warnings
from pathlib import Path

# Compile every function at its first call (that first call is timed apart below); see spacedyn.compiled.
os.environ.setdefault("SPACEDYN_COMPILE_AFTER", "0")

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import pinocchio as pin  # noqa: E402
from timing import best_time, close, cpu_name, fmt_ratio, fmt_time  # noqa: E402  (benchmarks/timing.py)

import spacedyn as sd  # noqa: E402
from spacedyn import reference as pm  # noqa: E402  (the DH -> Pinocchio builder)

try:
    import roboticstoolbox as rtb
    from spatialmath import SE3 as RtbSE3
    RTB_ERROR = None
except Exception as exc:  # ImportError, or a broken install
    rtb = None
    RTB_ERROR = f"{type(exc).__name__}: {exc}"

ROBOTS = ("panda", "puma560")
# (robot, every inertial quantity a symbol?); the goal: puma560 fully symbolic in under 10 s
DERIVE = (("planar_2r", False), ("puma560", False), ("puma560", True), ("panda", False))
DERIVE_QUICK = (("planar_2r", False),)


# --------------------------------------------------------------------------------------------
# Models
# --------------------------------------------------------------------------------------------

def load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)  # puma560's published link 1 inertia (Izz only)
        return sd.load_robot(name)


def rtb_model(robot):
    """An RTB DHRobot with the same modified-DH rows, inertial parameters, tool and gravity."""
    links = []
    for row in pm.dh_rows(robot):
        dynamics = dict(m=row.mass, r=row.com, I=row.inertia, Jm=0.0, B=0.0, Tc=[0.0, 0.0], G=1.0)
        if row.revolute:
            links.append(rtb.RevoluteMDH(d=row.d, a=row.a, alpha=row.alpha, offset=row.theta, **dynamics))
        else:
            links.append(rtb.PrismaticMDH(theta=row.theta, a=row.a, alpha=row.alpha, offset=row.d, **dynamics))
    tool = pm.tool_row(robot)
    kwargs = {}
    if tool is not None:
        kwargs["tool"] = RtbSE3(pm.dh_placement(tool[0], tool[1], tool[3], tool[2]).homogeneous)
    model = rtb.DHRobot(links, name=robot.name, gravity=pm.gravity_vector(robot), **kwargs)
    return model


# --------------------------------------------------------------------------------------------
# Agreement before timing
# --------------------------------------------------------------------------------------------

def check_agreement(name, robot, ref, rtb_robot, Q, QD, QDD, TAU):
    """Every compared quantity agrees for the first few states (and for RTB's batch calls)."""
    problems = []
    model, data = ref.model, ref.data
    k = min(5, len(Q))
    for i in range(k):
        q, qd, qdd, tau = Q[i], QD[i], QDD[i], TAU[i]
        pairs = {
            "ID vs pin.rnea": (sd.inverse_dynamics(robot, q, qd, qdd), pin.rnea(model, data, q, qd, qdd)),
            "M vs pin.crba": (sd.mass_matrix(robot, q), ref.mass_matrix(q)),
            "FD vs pin.aba": (sd.forward_dynamics(robot, q, qd, tau), pin.aba(model, data, q, qd, tau)),
        }
        if rtb_robot is not None:
            pairs["ID vs RTB rne"] = (sd.inverse_dynamics(robot, q, qd, qdd), rtb_robot.rne(q, qd, qdd))
            pairs["M vs RTB inertia"] = (sd.mass_matrix(robot, q), rtb_robot.inertia(q))
            pairs["FD vs RTB accel"] = (sd.forward_dynamics(robot, q, qd, tau), rtb_robot.accel(q, qd, tau))
        for what, (ours, other) in pairs.items():
            if not close(ours, other):
                problems.append(f"{name}: {what} disagree at state {i}: max |diff| = "
                                f"{np.max(np.abs(np.asarray(ours) - np.asarray(other))):.3g}")
    if rtb_robot is not None:
        s = slice(0, 50)
        batch = {
            "batch ID vs RTB rne": (sd.inverse_dynamics(robot, Q[s], QD[s], QDD[s]), rtb_robot.rne(Q[s], QD[s], QDD[s])),
            "batch M vs RTB inertia": (sd.mass_matrix(robot, Q[s]), rtb_robot.inertia(Q[s])),
            "batch FD vs RTB accel": (sd.forward_dynamics(robot, Q[s], QD[s], TAU[s]),
                                      rtb_robot.accel(Q[s], QD[s], TAU[s])),
        }
        for what, (ours, other) in batch.items():
            if not close(ours, other):
                problems.append(f"{name}: {what} disagree (shapes {np.shape(ours)}, {np.shape(other)})")
    return problems


# --------------------------------------------------------------------------------------------
# The benchmark
# --------------------------------------------------------------------------------------------

def bench_robot(name, batch, seed):
    robot = load(name)
    n = robot.dof
    ref = pm.build(robot)
    model, data = ref.model, ref.data
    rtb_robot = rtb_model(robot) if rtb is not None else None

    rng = np.random.default_rng(seed)
    Q = rng.uniform(-np.pi, np.pi, (batch, n))
    QD = rng.uniform(-2.0, 2.0, (batch, n))
    QDD = rng.uniform(-5.0, 5.0, (batch, n))
    TAU = rng.uniform(-20.0, 20.0, (batch, n))
    q, qd, qdd, tau = Q[0], QD[0], QDD[0], TAU[0]

    # First calls: tracing and compiling the robot's functions (not part of the timings below).
    compile_times = {}
    for what, call in (("inverse_dynamics", lambda: sd.inverse_dynamics(robot, q, qd, qdd)),
                       ("mass_matrix", lambda: sd.mass_matrix(robot, q)),
                       ("forward_dynamics", lambda: sd.forward_dynamics(robot, q, qd, tau))):
        start = time.perf_counter()
        call()
        compile_times[what] = time.perf_counter() - start

    problems = check_agreement(name, robot, ref, rtb_robot, Q, QD, QDD, TAU)
    if problems:
        return None, compile_times, problems

    def pin_loop(function, *columns):
        def run():
            for row in zip(*columns):
                function(model, data, *row)
        return run

    rows = []

    def add(quantity, states, ours, pinocchio, other):
        rows.append(dict(robot=name, quantity=quantity, states=states, ours=best_time(ours),
                         pin=best_time(pinocchio), rtb=None if other is None or rtb_robot is None else best_time(other)))

    add("inverse dynamics", 1,
        lambda: sd.inverse_dynamics(robot, q, qd, qdd),
        lambda: pin.rnea(model, data, q, qd, qdd),
        lambda: rtb_robot.rne(q, qd, qdd))
    add("inverse dynamics", batch,
        lambda: sd.inverse_dynamics(robot, Q, QD, QDD),
        pin_loop(pin.rnea, Q, QD, QDD),
        lambda: rtb_robot.rne(Q, QD, QDD))
    add("mass matrix", 1,
        lambda: sd.mass_matrix(robot, q),
        lambda: pin.crba(model, data, q),
        lambda: rtb_robot.inertia(q))
    add("mass matrix", batch,
        lambda: sd.mass_matrix(robot, Q),
        pin_loop(pin.crba, Q),
        lambda: rtb_robot.inertia(Q))
    add("forward dynamics", 1,
        lambda: sd.forward_dynamics(robot, q, qd, tau),
        lambda: pin.aba(model, data, q, qd, tau),
        lambda: rtb_robot.accel(q, qd, tau))
    add("forward dynamics", batch,
        lambda: sd.forward_dynamics(robot, Q, QD, TAU),
        pin_loop(pin.aba, Q, QD, TAU),
        lambda: rtb_robot.accel(Q, QD, TAU))
    return rows, compile_times, []


def goal_text(row, batch):
    """The goals set for spacedyn, next to the rows they concern."""
    ratio = row["pin"] / row["ours"]
    if row["quantity"] in ("mass matrix", "forward dynamics"):
        if row["states"] == 1 and row["robot"] == "panda":
            return f"one state no slower than Pinocchio: {'met' if ratio >= 1 else 'NOT met'}"
        if row["states"] > 1:
            return f">= 2x the Pinocchio loop: {'met' if ratio >= 2 else 'NOT met'}"
        return ""
    if row["robot"] != "panda" or row["quantity"] != "inverse dynamics":
        return ""
    if row["states"] == 1:
        return f"one state no slower than pin.rnea: {'met' if ratio >= 1 else 'NOT met'}"
    if row["states"] == 1:
        ok = row["ours"] < 100e-6
        return f"one state < 100 us: {'met' if ok else 'NOT met'}"
    goals = []
    ratio = row["pin"] / row["ours"]
    goals.append(f">= 2x pin.rnea loop: {'met' if ratio >= 2 else 'NOT met'}")
    if row["rtb"] is not None:
        goals.append(f"faster than RTB rne: {'met' if row['rtb'] > row['ours'] else 'NOT met'}")
    else:
        goals.append("faster than RTB rne: not measured (RTB missing)")
    if batch != 10_000:
        goals.append("(the goals are set for a batch of 10,000)")
    return "; ".join(goals)


def markdown_table(rows, batch):
    header = ("| robot | quantity | states | spacedyn | per state | Pinocchio | Pinocchio / spacedyn "
              "| RTB | RTB / spacedyn | goal |")
    lines = [header, "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | --- |"]
    for row in rows:
        lines.append("| {robot} | {quantity} | {states:,} | {ours} | {per} | {pin} | {pin_ratio} | {rtb} | "
                     "{rtb_ratio} | {goal} |".format(
                         robot=row["robot"], quantity=row["quantity"], states=row["states"],
                         ours=fmt_time(row["ours"]), per=fmt_time(row["ours"] / row["states"]),
                         pin=fmt_time(row["pin"]), pin_ratio=fmt_ratio(row["pin"], row["ours"]),
                         rtb=fmt_time(row["rtb"]), rtb_ratio=fmt_ratio(row["rtb"], row["ours"]),
                         goal=goal_text(row, batch)))
    return "\n".join(lines)


def bench_derive(cases):
    lines = ["| robot | joints | symbols | spacedyn.derive(robot) | goal |", "| --- | ---: | --- | ---: | --- |"]
    for name, inertial in cases:
        robot = load(name)
        if inertial:
            robot = robot.symbolic(inertial=True)
        label = "every inertial quantity" if inertial else "named parameters"
        print(f"  derive({name}, {label}) ...", file=sys.stderr, flush=True)
        start = time.perf_counter()
        sd.derive(robot)
        elapsed = time.perf_counter() - start
        goal = f"< 10 s: {'met' if elapsed < 10 else 'NOT met'}" if (name, inertial) == ("puma560", True) else ""
        lines.append(f"| {name} | {robot.dof} | {label} | {fmt_time(elapsed)} | {goal} |")
    return "\n".join(lines)


def environment():
    import sympy

    cpu = cpu_name()
    info = sd.backend_info()
    backend = (f"spacedyn backend: compiled ({info['compiler']}, {info['flags']})" if info["backend"] == "compiled"
               else f"spacedyn backend: python ({info['reason']})")
    parts = [f"CPU: {cpu} ({os.cpu_count()} cores)", f"Python {platform.python_version()}", f"numpy {np.__version__}",
             f"sympy {sympy.__version__}", f"Pinocchio {pin.__version__}", f"spacedyn {sd.__version__}", backend]
    parts.append(f"roboticstoolbox {rtb.__version__}" if rtb is not None else "roboticstoolbox: not installed")
    return ", ".join(parts)


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="skip derive() of puma560 and panda")
    parser.add_argument("--batch", type=int, default=10_000, help="states in a batch (default 10000)")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-derive", action="store_true", help="skip derive() entirely")
    args = parser.parse_args(argv)

    print(f"# spacedyn dynamics benchmark\n\n{environment()}\n")
    if rtb is None:
        print(f"Robotics Toolbox for Python is missing ({RTB_ERROR}); its columns read n/a. "
              "Install it with: pip install -e '.[bench]'\n")

    all_rows, compile_lines, failures = [], [], []
    for name in ROBOTS:
        print(f"  timing {name} ...", file=sys.stderr, flush=True)
        rows, compile_times, problems = bench_robot(name, args.batch, args.seed)
        failures.extend(problems)
        if rows:
            all_rows.extend(rows)
        compile_lines.append(f"- {name}: " + ", ".join(f"{k} {fmt_time(v)}" for k, v in compile_times.items()))

    if failures:
        print("The libraries disagree; nothing was timed for these robots:")
        for line in failures:
            print(f"- {line}")
        print()
    if all_rows:
        print(f"Times are the best of several repeats after a warm-up; a batch row is the whole batch of "
              f"{args.batch:,} states (spacedyn and RTB on the (N, n) array, Pinocchio in a Python loop). "
              "Ratio = other / spacedyn (above 1: spacedyn is faster).\n")
        print(markdown_table(all_rows, args.batch))
        print("\nFirst call (trace + compile, or load the cached module; one state), not included above:")
        print("\n".join(compile_lines))
    if not args.no_derive:
        names = DERIVE_QUICK if args.quick else DERIVE
        print("\nSymbolic derivation (one run each" + (", --quick: larger arms skipped" if args.quick else "")
              + "):\n")
        print(bench_derive(names))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
