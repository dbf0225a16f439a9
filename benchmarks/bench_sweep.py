#!/usr/bin/env python
"""Time spacedyn.sweep: designs per second on one process, on every local core, on a Dask cluster.

    python benchmarks/bench_sweep.py                  # 400 Panda designs, 200-sample motion
    python benchmarks/bench_sweep.py --designs 80     # a quicker run

The sweep is :func:`spacedyn.check_task` of one Panda motion (a rest-to-rest quintic through the
arm's workspace, ``--samples`` samples) on every combination of 4 gravities (earth, moon, mars, orbit)
and ``--designs / 4`` payload masses (0 to 5 kg at the flange), the Panda's published effort limits
shipped in its robot file. It runs

* serially, in this process (``executor="serial"``);
* on a local process pool, ``os.cpu_count()`` workers (``executor=None``, the default; the pool is
  started and shut down by each call, and that is timed too);
* on a Dask ``LocalCluster`` of ``--workers`` single-threaded worker processes (default: one per core),
  through a ``Client`` (``client=``); starting the cluster is printed apart, not timed with the sweep.

The three are checked to give identical results (to the bit) before the table is printed. Each time is
``timing.best_time`` (a warm-up, then the best of the repeats); ratio = serial time / this time, so above
1 means faster than one process. Nothing is asserted; the table is markdown.
"""

from __future__ import annotations

import argparse
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))
sys.path.insert(0, str(ROOT / "benchmarks"))

from timing import best_time, cpu_name, fmt_time  # noqa: E402  (benchmarks/timing.py)

import spacedyn as sd  # noqa: E402
from spacedyn.applications.sweep import sweep  # noqa: E402
from spacedyn.trajectory import quintic  # noqa: E402

GRAVITIES = ("earth", "moon", "mars", "orbit")
# Panda poses inside its published ranges (joint 4 stays in [-3.07, -0.07], joint 6 in [-0.02, 3.75])
START = np.array([0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785])
END = np.array([1.2, 0.3, -0.6, -1.2, 0.8, 2.2, -0.4])


def problem(designs: int, samples: int):
    arm = sd.load_robot("panda")
    motion = quintic(START, END, 1.5, samples=samples)
    payloads = np.linspace(0.0, 5.0, max(1, designs // len(GRAVITIES)))
    return arm, motion, {"gravity": list(GRAVITIES), "payload": payloads}


def bits(result) -> bytes:
    return b"".join(np.ascontiguousarray(a).tobytes()
                    for a in (result.worst_margin, result.joint, result.peak, result.feasible))


def environment(dask_version: str) -> str:
    return ", ".join([f"CPU: {cpu_name()}", f"{os.cpu_count()} logical cores", f"Python {platform.python_version()}",
                      f"numpy {np.__version__}", f"dask {dask_version}", f"spacedyn {sd.__version__}"])


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=400, help="designs in the sweep (default 400)")
    parser.add_argument("--samples", type=int, default=200, help="samples of the motion (default 200)")
    parser.add_argument("--workers", type=int, default=os.cpu_count() or 1,
                        help="Dask worker processes (default: one per core)")
    parser.add_argument("--repeats", type=int, default=1, help="timed runs after the warm-up (default 1)")
    args = parser.parse_args(argv)

    try:
        import dask
        from distributed import Client, LocalCluster
    except ImportError:
        dask = Client = LocalCluster = None

    arm, motion, over = problem(args.designs, args.samples)
    count = int(np.prod([len(v) for v in over.values()]))
    print(f"# spacedyn sweep benchmark\n\n{environment(dask.__version__ if dask else 'not installed')}\n")
    print(f"panda, {len(motion)}-sample motion ({motion.description}), {count} designs: "
          f"{len(over['gravity'])} gravities x {len(over['payload'])} payload masses\n")

    results, times = {}, {}

    def timed(label, **how):
        print(f"  timing {label} ...", file=sys.stderr, flush=True)
        kept = []
        times[label] = best_time(lambda: kept.append(sweep(arm, motion, over, **how)), repeats=args.repeats,
                                 budget=1e9)  # every repeat runs, however long
        results[label] = kept[-1]

    timed("serial (one process)", executor="serial")
    timed(f"process pool ({os.cpu_count()} processes)")
    workers = {"serial (one process)": 1, f"process pool ({os.cpu_count()} processes)": os.cpu_count()}
    notes = []
    if LocalCluster is None:
        notes.append("dask is not installed (pip install -e '.[dask]'): no Dask row")
    else:
        start = time.perf_counter()
        with LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                          dashboard_address=None) as cluster, Client(cluster) as client:
            notes.append(f"starting the LocalCluster ({args.workers} workers) took "
                         f"{fmt_time(time.perf_counter() - start)}, not included")
            label = f"Dask LocalCluster ({args.workers} worker processes)"
            timed(label, client=client)
            workers[label] = args.workers

    reference = bits(results["serial (one process)"])
    different = [label for label, r in results.items() if bits(r) != reference]
    if different:
        print("Results differ from the serial run (nothing to compare): " + ", ".join(different))
        return 1

    serial = times["serial (one process)"]
    print("| mode | workers | time | per design | designs/s | speed-up vs serial |")
    print("| --- | ---: | ---: | ---: | ---: | ---: |")
    for label, seconds in times.items():
        print(f"| {label} | {workers[label]} | {fmt_time(seconds)} | {fmt_time(seconds / count)} | "
              f"{count / seconds:.1f} | {serial / seconds:.2f}x |")
    print()
    best = results["serial (one process)"].best()
    print(f"All modes give identical results (to the bit). Best design: {best}")
    for note in notes:
        print(f"- {note}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
