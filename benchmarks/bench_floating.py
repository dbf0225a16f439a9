#!/usr/bin/env python
"""Time spacedyn's free-floating dynamics against Pinocchio's free-flyer model.

    python benchmarks/bench_floating.py             # 10,000 states
    python benchmarks/bench_floating.py --batch 1000

For the 7-DoF Canadarm2 on a spacecraft (``robots/canadarm2_on_spacecraft.yaml``) it times:

* free-floating inverse dynamics, the generalized force [F_b; N_b; tau] (6 + 7) for N states:
  ``spacedyn.floating.floating_inverse_dynamics`` on the (N, ...) batch against ``pin.rnea`` on
  the free-flyer model (``tests/pinocchio_floating.py``) in a Python loop over the same states;
* the full mass matrix (``floating_mass_matrix`` vs ``pin.crba``) and forward dynamics
  (``floating_forward_dynamics`` vs ``pin.aba``), the same way;
* one state of each.

Pinocchio's states are converted to its own coordinates (free-flyer configuration, local
velocity and acceleration) before timing; only the library calls are timed. Both sides are
checked to agree (1e-9 relative) first. Every time is the best of several repeats after a
warm-up; spacedyn's first call (trace and compile) is printed apart. Ratio = Pinocchio time /
spacedyn time: above 1 means spacedyn is faster. Nothing is asserted; the table is markdown.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

# Compile every function at its first call (that first call is timed apart below); see spacedyn.compiled.
os.environ.setdefault("SPACEDYN_COMPILE_AFTER", "0")

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(ROOT / "benchmarks"))

import pinocchio as pin  # noqa: E402
import pinocchio_floating as pf  # noqa: E402  (tests/pinocchio_floating.py: the free-flyer reference)
from timing import best_time, close, cpu_name, fmt_time  # noqa: E402  (benchmarks/timing.py)

import spacedyn as sd  # noqa: E402
from spacedyn import floating as fl  # noqa: E402

ROBOT = "canadarm2_on_spacecraft"


def states(robot, count, seed):
    rng = np.random.default_rng(seed)
    n = robot.dof
    pose = np.concatenate([rng.normal(0, 2.0, (count, 3)), rng.normal(size=(count, 4))], axis=1)
    pose[:, 3:] /= np.linalg.norm(pose[:, 3:], axis=1, keepdims=True)
    return dict(pose=pose, q=rng.uniform(-np.pi, np.pi, (count, n)), twist=rng.uniform(-0.2, 0.2, (count, 6)),
                qd=rng.uniform(-0.5, 0.5, (count, n)), twist_dot=rng.uniform(-0.5, 0.5, (count, 6)),
                qdd=rng.uniform(-1, 1, (count, n)), tau=rng.uniform(-500, 500, (count, n)))


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--batch", type=int, default=10_000, help="states in the batch (default 10,000)")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)

    robot = sd.load_robot(ROBOT)
    ref = pf.build_floating(robot)
    model, data = ref.model, ref.data
    S = states(robot, args.batch, args.seed)
    N = args.batch
    # Pinocchio's coordinates of the same states (not timed)
    Qp = [ref.configuration(S["pose"][i], S["q"][i]) for i in range(N)]
    Vp = [ref.velocity(S["pose"][i], S["twist"][i], S["qd"][i]) for i in range(N)]
    Ap = [ref.acceleration(S["pose"][i], S["twist"][i], S["qd"][i], S["twist_dot"][i], S["qdd"][i]) for i in range(N)]
    Tp = [ref.force_to_pinocchio(S["pose"][i], np.r_[np.zeros(6), S["tau"][i]]) for i in range(N)]
    one = {k: v[0] for k, v in S.items()}

    compile_times = {}
    for what, call in (
            ("inverse dynamics", lambda: fl.floating_inverse_dynamics(robot, *(one[k] for k in (
                "pose", "q", "twist", "qd", "twist_dot", "qdd")))),
            ("mass matrix", lambda: fl.floating_mass_matrix(robot, one["pose"], one["q"])),
            ("forward dynamics", lambda: fl.floating_forward_dynamics(robot, one["pose"], one["q"], one["twist"],
                                                                      one["qd"], one["tau"]))):
        start = time.perf_counter()
        call()
        compile_times[what] = time.perf_counter() - start

    problems = []
    for i in range(5):
        row = {k: v[i] for k, v in S.items()}
        motion = [row[k] for k in ("pose", "q", "twist", "qd", "twist_dot", "qdd")]
        pairs = {
            "ID vs rnea": (fl.floating_inverse_dynamics(robot, *motion), ref.inverse_dynamics(*motion)),
            "H vs crba": (fl.floating_mass_matrix(robot, row["pose"], row["q"]),
                          ref.mass_matrix(row["pose"], row["q"])),
            "FD vs aba": (fl.floating_forward_dynamics(robot, *motion[:4], row["tau"]),
                          ref.forward_dynamics(*motion[:4], row["tau"])),
        }
        for what, (ours, other) in pairs.items():
            if not close(ours, other):
                problems.append(f"{what} disagree at state {i}")
    keys = ("pose", "q", "twist", "qd", "twist_dot", "qdd")
    checked = min(50, args.batch)
    batch_id = fl.floating_inverse_dynamics(robot, *(S[k][:checked] for k in keys))
    if not close(batch_id, np.stack([ref.inverse_dynamics(*(S[k][i] for k in keys)) for i in range(checked)])):
        problems.append("batch ID disagrees with rnea")
    if problems:
        print("NOT TIMED: the libraries disagree:\n  " + "\n  ".join(problems))
        return 1

    def pin_loop(function, *columns):
        def run():
            for items in zip(*columns):
                function(model, data, *items)
        return run

    motion = [S[k] for k in ("pose", "q", "twist", "qd", "twist_dot", "qdd")]
    first = [m[0] for m in motion]          # the arguments of one state, prepared like Pinocchio's
    rows = []
    cases = [
        ("inverse dynamics", "pin.rnea",
         lambda: fl.floating_inverse_dynamics(robot, *first),
         lambda: pin.rnea(model, data, Qp[0], Vp[0], Ap[0]),
         lambda: fl.floating_inverse_dynamics(robot, *motion),
         pin_loop(pin.rnea, Qp, Vp, Ap)),
        ("mass matrix", "pin.crba",
         lambda: fl.floating_mass_matrix(robot, S["pose"][0], S["q"][0]),
         lambda: pin.crba(model, data, Qp[0]),
         lambda: fl.floating_mass_matrix(robot, S["pose"], S["q"]),
         pin_loop(pin.crba, Qp)),
        ("forward dynamics", "pin.aba",
         lambda: fl.floating_forward_dynamics(robot, S["pose"][0], S["q"][0], S["twist"][0], S["qd"][0], S["tau"][0]),
         lambda: pin.aba(model, data, Qp[0], Vp[0], Tp[0]),
         lambda: fl.floating_forward_dynamics(robot, S["pose"], S["q"], S["twist"], S["qd"], S["tau"]),
         pin_loop(pin.aba, Qp, Vp, Tp)),
    ]
    for quantity, pin_name, ours_one, pin_one, ours_batch, pin_batch in cases:
        for count, ours, other in ((1, ours_one, pin_one), (N, ours_batch, pin_batch)):
            t_ours, t_pin = best_time(ours), best_time(other)
            rows.append((quantity, pin_name, count, t_ours, t_pin))

    simulation = bench_simulation(robot)

    info = sd.backend_info()
    backend = (f"spacedyn backend: compiled ({info['compiler']}, {info['flags']})" if info["backend"] == "compiled"
               else f"spacedyn backend: python ({info['reason']})")
    versions = (f"Python {platform.python_version()}, numpy {np.__version__}, Pinocchio {pin.__version__}, "
                f"spacedyn {sd.__version__}, {cpu_name()} ({os.cpu_count()} cores); {backend}")
    print(f"# Free-floating dynamics: {ROBOT} ({robot.dof} joints + 6 base DoF)\n")
    print(versions + "\n")
    print("| quantity | states | spacedyn | per state | Pinocchio | Pinocchio / spacedyn | goal |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | --- |")
    for quantity, pin_name, count, t_ours, t_pin in rows:
        ratio = t_pin / t_ours
        goal = (f"no slower than Pinocchio: {'met' if ratio >= 1 else 'NOT met'}" if count == 1 else
                f">= 2x the Pinocchio loop: {'met' if ratio >= 2 else 'NOT met'}")
        print(f"| {quantity} vs {pin_name} | {count:,} | {fmt_time(t_ours)} | {fmt_time(t_ours / count)} | "
              f"{fmt_time(t_pin)} | {ratio:.2f}x | {goal} |")
    print("\nFirst call (trace + compile, or load the cached module; one state), not included above: "
          + ", ".join(f"{k} {fmt_time(v)}" for k, v in compile_times.items()))
    print(simulation)
    return 0


def bench_simulation(robot):
    """README's 10 s example (50 sin(t) N m on every joint) on the compiled backend and on the Python tape."""
    from spacedyn.backends import compiled

    def run():
        return fl.simulate_floating(robot, (0, 10), q0=np.zeros(robot.dof),
                                    torques=lambda t, q, qd: 50 * np.sin(t) * np.ones(robot.dof))

    times, finals = {}, {}
    for backend in ("compiled", "python"):
        compiled.set_backend(backend)
        try:
            run()                                            # first run: trace and compile (or load)
            times[backend] = min(_timed(run) for _ in range(7))
            result = run()
            finals[backend] = np.concatenate([result.pose[-1], result.q[-1], result.qd[-1]])
        finally:
            compiled.set_backend(None)
    difference = float(np.abs(finals["compiled"] - finals["python"]).max())
    speedup = times["python"] / times["compiled"]
    return (f"\n`simulate_floating` of README's 10 s example (DOP853, rtol 1e-10, atol 1e-12): compiled "
            f"{fmt_time(times['compiled'])}, Python tape {fmt_time(times['python'])} ({speedup:.1f}x); final state "
            f"max |difference| {difference:.1e}. (The goal, 10x the release before the compiled backend, is measured "
            "against that release: its simulator's own Python code was slower too; see README.)")


def _timed(function):
    start = time.perf_counter()
    function()
    return time.perf_counter() - start


if __name__ == "__main__":
    sys.exit(main())
