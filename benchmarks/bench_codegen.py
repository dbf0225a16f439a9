#!/usr/bin/env python
"""Generated code: time to generate, size, and speed of the generated C and Python.

    python benchmarks/bench_codegen.py                # full run (builds the Pinocchio driver once, ~1 min)
    python benchmarks/bench_codegen.py --states 20000 --repeats 3
    python benchmarks/bench_codegen.py --native       # both C and C++ with -march=native

Prints, as markdown:

* the time ``spacedyn.generate`` takes for the PUMA 560 and the Panda, in each language;
* the size of the generated code: operations per function after folding and sharing, and lines;
* for the Panda, the time per call of the generated C ``tau`` and ``M`` in a C loop over 100,000
  states, side by side with Pinocchio's C++ ``rnea`` and ``crba`` over the same states
  (``benchmarks/pinocchio_rnea_driver.cpp``, built against the headers and the library that the
  ``pin`` wheel ships under ``cmeel.prefix``, the model built from the same modified-DH rows),
  compiled with the same compiler flags; the goal is the generated tau at least as fast as rnea;
* the generated Python module's time per batch next to ``spacedyn.inverse_dynamics``.

Both C programs write tau and M of their first states, and the two are checked to agree
before any time is printed. Ratios are "other / generated": above 1, the generated code is
faster. Nothing is asserted; timings depend on the machine. Eigen (for Pinocchio's headers) is
taken from the ``cmeel-eigen`` wheel, ``$SPACEDYN_EIGEN_INCLUDE`` or ``/usr/include/eigen3``.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.util
import os
import platform
import shutil
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "tests"))
sys.path.insert(0, str(HERE))

from timing import CHECK_RTOL, cpu_name, fmt_time  # noqa: E402  (benchmarks/timing.py)
from timing import fmt_ratio as ratio

import spacedyn as sd  # noqa: E402
from spacedyn import reference as pm  # noqa: E402  (DH rows from the raw robot fields)
from spacedyn.codegen import generate  # noqa: E402

ROBOTS = ("puma560", "panda")
LANGUAGES = ("python", "c", "octave")
BUILD = HERE / "results" / "build"        # compiled drivers are cached here (git-ignored)


def load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(name)


def best(function, repeats=5):
    function()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        times.append(time.perf_counter() - start)
    return min(times)


# --------------------------------------------------------------------------------------------
# Generation time and size
# --------------------------------------------------------------------------------------------

def bench_generation():
    lines = ["| robot | language | generate | files | lines | tau | tau with f_ext | M | V | G | pose | J |",
             "| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: | ---: |"]
    for name in ROBOTS:
        robot = load(name)
        for language in LANGUAGES:
            elapsed = best(lambda: generate(robot, language), repeats=3)
            code = generate(robot, language)
            ops = code.operations
            count = sum(len(text.splitlines()) for text in code.files.values())
            lines.append(f"| {name} | {language} | {fmt_time(elapsed)} | {len(code.files)} | {count:,} | "
                         + " | ".join(str(ops[k]) for k in ("tau", "tau_f", "M", "V", "G", "pose", "J")) + " |")
    return "\n".join(lines)


# --------------------------------------------------------------------------------------------
# C and C++ drivers
# --------------------------------------------------------------------------------------------

def cmeel_prefix() -> Path:
    import pinocchio

    path = Path(pinocchio.__file__).resolve()
    for parent in path.parents:
        if parent.name == "cmeel.prefix":
            return parent
    raise RuntimeError(f"the pin wheel's cmeel.prefix was not found above {path}")


def eigen_include(prefix: Path):
    candidates = [os.environ.get("SPACEDYN_EIGEN_INCLUDE"), prefix / "include" / "eigen3", "/usr/include/eigen3"]
    for candidate in candidates:
        if candidate and (Path(candidate) / "Eigen" / "Core").is_file():
            return Path(candidate)
    return None


def _cached_build(name, command_for, sources):
    """Compile once per (sources, flags): the Pinocchio driver takes about a minute."""
    key = hashlib.sha256(repr(command_for("OUT")).encode() + b"".join(Path(s).read_bytes() for s in sources))
    out = BUILD / f"{name}-{key.hexdigest()[:16]}"
    if out.exists():
        return out, None
    BUILD.mkdir(parents=True, exist_ok=True)
    tmp = out.with_suffix(".tmp")
    print(f"  building {name} ...", file=sys.stderr, flush=True)
    result = subprocess.run(command_for(str(tmp)), capture_output=True, text=True)
    if result.returncode != 0:
        return None, (result.stderr or result.stdout)[-3000:]
    tmp.replace(out)
    return out, None


def write_model(robot, path: Path):
    """The robot's modified-DH rows and inertias, for the Pinocchio driver (from the raw fields)."""
    lines = ["gravity " + " ".join(repr(float(g)) for g in pm.gravity_vector(robot))]
    for row in pm.dh_rows(robot):
        i = row.inertia
        values = [row.a, row.alpha, row.d, row.theta, row.mass, *row.com, i[0, 0], i[0, 1], i[0, 2], i[1, 1], i[1, 2],
                  i[2, 2]]
        lines.append(f"joint {'R' if row.revolute else 'P'} " + " ".join(repr(float(v)) for v in values))
    tool = pm.tool_row(robot)
    if tool is not None:
        lines.append("tool " + " ".join(repr(float(v)) for v in tool))
    path.write_text("\n".join(lines) + "\n")


def parse(stdout):
    return {key: float(value) for key, value in (line.split() for line in stdout.splitlines() if line.strip())}


def bench_c(robot, states_count, repeats, flags, work: Path, seed):
    n = robot.dof
    rng = np.random.default_rng(seed)
    states = np.hstack([rng.uniform(-np.pi, np.pi, (states_count, n)), rng.uniform(-2, 2, (states_count, n)),
                        rng.uniform(-5, 5, (states_count, n))])
    states_file = work / "states.bin"
    np.ascontiguousarray(states, dtype=np.float64).tofile(states_file)
    model = work / "model.txt"
    write_model(robot, model)

    code = generate(robot, "c")
    folder = work / "generated"
    code.write(folder)
    prefix = code.program.prefix
    gen = work / "codegen_driver"
    command = ["gcc", "-std=c99", *flags, f"-DSD_HEADER=\"{prefix}_dynamics.h\"", f"-DSD_TAU={prefix}_tau",
               f"-DSD_M={prefix}_M", f"-DSD_DOF={prefix.upper()}_DOF", f"-I{folder}", str(HERE / "codegen_c_driver.c"),
               str(folder / f"{prefix}_dynamics.c"), "-o", str(gen), "-lm"]
    start = time.perf_counter()
    built = subprocess.run(command, capture_output=True, text=True)
    compile_time = time.perf_counter() - start
    if built.returncode != 0:
        raise RuntimeError(f"the generated C does not build:\n{built.stderr}")
    run = subprocess.run([str(gen), str(states_file), str(states_count), str(repeats), str(work / "gen_check.txt")],
                         capture_output=True, text=True, check=True)
    ours = parse(run.stdout)
    ours["compile"] = compile_time

    prefix_dir = cmeel_prefix()
    eigen = eigen_include(prefix_dir)
    results = {"generated": ours, "problems": []}
    if eigen is None:
        results["problems"].append("Eigen headers not found (pip install cmeel-eigen, or set SPACEDYN_EIGEN_INCLUDE): "
                                   "Pinocchio's C++ driver not built")
        return results
    defines = ["-DBOOST_MPL_LIMIT_LIST_SIZE=30", "-DBOOST_MPL_LIMIT_VECTOR_SIZE=30",
               "-DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS", "-DBOOST_FUSION_INVOKE_MAX_ARITY=12"]
    source = HERE / "pinocchio_rnea_driver.cpp"
    variants = {
        # As a CMake user of pinocchio::pinocchio_default gets it: rnea/crba instantiated in the wheel's library.
        "Pinocchio (wheel's library)": ["-DPINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION"],
        # The same templates compiled into the driver with the flags above.
        "Pinocchio (headers, inlined)": [],
    }
    if "-march=native" in flags:
        # The wheel's library is built for generic x86-64: a driver with -march=native sees Eigen objects with
        # another alignment (another ABI) and crashes inside the library (boost::bad_get on the joint variant).
        del variants["Pinocchio (wheel's library)"]
        results["problems"].append("Pinocchio (wheel's library) left out with --native: the wheel's library is "
                                   "built for generic x86-64, and Eigen objects from a -march=native driver have "
                                   "another alignment (ABI); only the inlined headers are timed")
    for label, extra in variants.items():
        def command_for(out, extra=extra):
            return ["g++", "-std=c++17", *flags, *defines, *extra, f"-I{prefix_dir / 'include'}", f"-I{eigen}",
                    str(source), "-o", out, f"-L{prefix_dir / 'lib'}", "-lpinocchio_default",
                    f"-Wl,-rpath,{prefix_dir / 'lib'}"]
        binary, error = _cached_build("pinocchio_driver", command_for, [source])
        if binary is None:
            results["problems"].append(f"{label}: the driver does not build:\n{error}")
            continue
        check = work / f"pin_check_{'lib' if extra else 'headers'}.txt"
        run = subprocess.run([str(binary), str(model), str(states_file), str(states_count), str(repeats), str(check)],
                             capture_output=True, text=True)
        if run.returncode != 0:
            results["problems"].append(f"{label}: the driver failed: {run.stderr}")
            continue
        theirs = np.loadtxt(check, ndmin=2)
        mine = np.loadtxt(work / "gen_check.txt", ndmin=2)
        scale = max(1.0, float(np.abs(theirs).max()))
        if not np.allclose(mine, theirs, rtol=CHECK_RTOL, atol=CHECK_RTOL * scale):
            results["problems"].append(f"{label}: tau or M disagree with the generated C: max |diff| = "
                                       f"{np.abs(mine - theirs).max():.3g}")
            continue
        results[label] = parse(run.stdout)
    return results


# --------------------------------------------------------------------------------------------
# Python
# --------------------------------------------------------------------------------------------

def bench_python(robot, batch, seed, work: Path):
    n = robot.dof
    code = generate(robot, "python")
    folder = work / "python"
    code.write(folder)
    path = folder / f"{code.program.prefix}_dynamics.py"
    spec = importlib.util.spec_from_file_location("bench_generated", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    rng = np.random.default_rng(seed)
    Q, QD, QDD = (rng.uniform(-np.pi, np.pi, (batch, n)), rng.uniform(-2, 2, (batch, n)),
                  rng.uniform(-5, 5, (batch, n)))
    assert np.allclose(module.tau(Q, QD, QDD), sd.inverse_dynamics(robot, Q, QD, QDD), rtol=1e-12, atol=1e-12)
    q, qd, qdd = Q[0], QD[0], QDD[0]
    return [
        ("tau", batch, best(lambda: module.tau(Q, QD, QDD)), best(lambda: sd.inverse_dynamics(robot, Q, QD, QDD))),
        ("M", batch, best(lambda: module.M(Q)), best(lambda: sd.mass_matrix(robot, Q))),
        ("tau", 1, best(lambda: [module.tau(q, qd, qdd) for _ in range(1000)]) / 1000,
         best(lambda: [sd.inverse_dynamics(robot, q, qd, qdd) for _ in range(1000)]) / 1000),
        ("M", 1, best(lambda: [module.M(q) for _ in range(1000)]) / 1000,
         best(lambda: [sd.mass_matrix(robot, q) for _ in range(1000)]) / 1000),
    ]


def environment(flags):
    cpu = cpu_name()
    gcc = subprocess.run(["gcc", "--version"], capture_output=True, text=True).stdout.splitlines()[0]
    import pinocchio

    return (f"CPU: {cpu}; {gcc}; flags {' '.join(flags)}; Python {platform.python_version()}, numpy "
            f"{np.__version__}, Pinocchio {pinocchio.__version__}, spacedyn {sd.__version__}")


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--states", type=int, default=100_000, help="states in the C loops (default 100000)")
    parser.add_argument("--repeats", type=int, default=5, help="passes over the states; the best counts (default 5)")
    parser.add_argument("--batch", type=int, default=10_000, help="states in a Python batch (default 10000)")
    parser.add_argument("--native", action="store_true", help="compile both drivers with -march=native")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args(argv)
    flags = ["-O3", "-DNDEBUG"] + (["-march=native"] if args.native else [])
    if shutil.which("gcc") is None or shutil.which("g++") is None:
        print("gcc and g++ are needed for the C timings")
        return 1

    print(f"# spacedyn generated-code benchmark\n\n{environment(flags)}\n")
    print("## Generating\n")
    print("Time of `spacedyn.generate(robot, language)` (best of 3, robot already loaded; it re-reads the robot "
          "file to hash it) and size of the code: operations per function after folding and sharing.\n")
    print(bench_generation())

    robot = load("panda")
    with tempfile.TemporaryDirectory(prefix="spacedyn-bench-") as tmp:
        work = Path(tmp)
        print(f"  timing C over {args.states:,} states ...", file=sys.stderr, flush=True)
        c = bench_c(robot, args.states, args.repeats, flags, work, args.seed)
        print(f"\n## Panda, C: time per call over {args.states:,} states (best of {args.repeats} passes)\n")
        gen = c["generated"]
        print("| code | tau (rnea) | M (crba) | generated tau faster by | generated M faster by |")
        print("| --- | ---: | ---: | ---: | ---: |")
        print(f"| spacedyn generated C | {gen['tau_ns']:.0f} ns | {gen['M_ns']:.0f} ns | | |")
        goal = None
        for label in ("Pinocchio (wheel's library)", "Pinocchio (headers, inlined)"):
            if label in c:
                pin = c[label]
                print(f"| {label} | {pin['rnea_ns']:.0f} ns | {pin['crba_ns']:.0f} ns | "
                      f"{ratio(pin['rnea_ns'], gen['tau_ns'])} | {ratio(pin['crba_ns'], gen['M_ns'])} |")
                ok = gen["tau_ns"] <= pin["rnea_ns"]
                goal = ok if goal is None else goal and ok
        for problem in c["problems"]:
            print(f"\n- {problem}")
        if goal is not None:
            print(f"\nGoal, generated tau at least as fast as Pinocchio's rnea: {'met' if goal else 'NOT met'}. "
                  f"Both programs agree to {CHECK_RTOL:g} on tau and M for the first states; the generated "
                  f"C compiled in {gen['compile']:.1f} s.")

        print("  timing Python ...", file=sys.stderr, flush=True)
        rows = bench_python(robot, args.batch, args.seed, work)
    print("\n## Panda, Python: the generated module next to the library\n")
    print("| function | states | generated module | spacedyn | spacedyn / generated |")
    print("| --- | ---: | ---: | ---: | ---: |")
    for what, states, ours, lib in rows:
        label = {"tau": "tau / inverse_dynamics", "M": "M / mass_matrix"}[what]
        print(f"| {label} | {states:,} | {fmt_time(ours)} | {fmt_time(lib)} | {ratio(lib, ours)} |")
    return 0


if __name__ == "__main__":
    sys.exit(main())
