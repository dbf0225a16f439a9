"""``spacedyn retime``: the fastest timing of a motion's path within every drive limit of the robot file.

    spacedyn retime panda motion.csv -o fast.csv
    spacedyn retime canadarm2 motion.csv -o fast.csv --gravity moon --margin 10% --payload 500

The motion file is read as ``check-task --trajectory`` reads it (:mod:`spacedyn.cli.motion_csv`, with a t
column; missing rates from a smoothing spline); its positions define the path, its timing is discarded.
The output has the columns t, q1..qn, qd1..qdn, qdd1..qddn [s, SI units], sampled at ``--samples``
equally spaced times of the retimed motion (exact between the grid points), and can be checked with
``spacedyn check-task ROBOT --trajectory FAST.csv``.
"""

from __future__ import annotations

import numpy as np

from spacedyn.cli.files import check_destination, write_csv
from spacedyn.cli.motion_csv import read_trajectory
from spacedyn.cli.options import FORMATTER, ROBOT_HELP, add_site_options, customized, gravity_names, load, robot_inputs
from spacedyn.cli.output import Progress, UserError, clip_message, note, shown_path

#: most samples written
MAX_SAMPLES = 1_000_000


def _margin(text: str) -> float:
    """``--margin`` as a fraction: "10%" or "0.1" -> 0.1; in [0, 1)."""
    raw = text.strip()
    try:
        value = float(raw[:-1]) / 100 if raw.endswith("%") else float(raw)
    except ValueError:
        raise UserError(f"--margin: {raw[:40]!r} is not a number; give a percentage (10%) or a fraction "
                        "(0.1)") from None
    if not (np.isfinite(value) and 0 <= value < 1):
        raise UserError(f"--margin must be between 0 % and 100 % (the share of each limit kept free), got {raw[:40]}")
    return value


def cmd_retime(args) -> int:
    """``spacedyn retime ROBOT MOTION.csv -o FAST.csv``: 0 written; 1 a mistake in the input or no timing."""
    from spacedyn.applications.retime import retime

    margin = _margin(args.margin)
    if isinstance(args.samples, int) and not 2 <= args.samples <= MAX_SAMPLES:
        raise UserError(f"--samples must be between 2 and {MAX_SAMPLES:,}, got {args.samples}")
    if args.output not in (None, "-"):
        check_destination(args.output, robot_inputs(args.robot) + [args.motion], "-o")
    robot, _ = load(args.robot)
    names = gravity_names(args, several=False)
    robot = customized(robot, args)
    if names:
        robot = robot.with_gravity(names[0])
    motion = read_trajectory(args.motion, robot)
    if motion.t is None:
        raise UserError(f"{shown_path(args.motion)}: retime needs a t column [s] (the path's order of samples)")
    f_ext = None
    if motion.f_ext is not None:
        if np.ptp(motion.f_ext, axis=0).max() > 0:
            raise UserError(f"{shown_path(args.motion)}: the wrench columns f_x..n_z vary along the motion; retime "
                            "takes one constant wrench (the same value on every row)")
        f_ext = motion.f_ext[0]
    with Progress(f"retiming {len(motion):,} samples ({robot.name})"):
        try:
            fast = retime(robot, motion, f_ext=f_ext, margin=margin)
        except ValueError as exc:
            raise UserError(f"{shown_path(args.motion)}: {clip_message(exc)}") from None
    times = np.linspace(0.0, fast.duration, args.samples)
    out = fast.sample(times)
    n = robot.dof
    header = ["t"] + [f"{x}{i}" for x in ("q", "qd", "qdd") for i in range(1, n + 1)]
    write_csv(args.output, header, np.column_stack([out.t, out.q, out.qd, out.qdd]), inputs=[args.robot, args.motion])
    given = float(motion.t[-1] - motion.t[0])
    where = "standard output" if args.output in (None, "-") else shown_path(args.output)
    note(f"{robot.name}: {shown_path(args.motion)} took {given:.4g} s; retimed within every limit"
         f"{f' less {100 * margin:g} %' if margin else ''}: {fast.duration:.4g} s, written to {where} "
         f"({args.samples:,} samples)")
    return 0


def register(sub) -> None:
    """Add ``retime`` to the command line's subparsers."""
    p = sub.add_parser("retime", formatter_class=FORMATTER, help="the fastest timing of a motion within the limits",
                       description="Keeps the motion's path (its positions) and gives it the fastest timing within "
                                   "every effort, velocity and acceleration limit of the robot file (time-optimal "
                                   "path parametrization, with the full dynamics: inertia, Coriolis, gravity, "
                                   "friction, payload). The output CSV has t, q, qd, qdd [s, SI units].",
                       epilog="examples:\n"
                              "  spacedyn retime panda motion.csv -o fast.csv\n"
                              "  spacedyn retime canadarm2 motion.csv -o fast.csv --gravity moon --margin 10%")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("motion", metavar="MOTION.csv", help="the motion whose path is retimed (columns t, q1..qn, ...)")
    p.add_argument("-o", "--output", metavar="FAST.csv", help="where to write the retimed motion (default: stdout)")
    p.add_argument("--margin", default="0%", metavar="PERCENT",
                   help="the share of every limit kept free, e.g. 10%% (default 0%%)")
    p.add_argument("--samples", type=int, default=1001, help="samples written, equally spaced in time (default 1001)")
    add_site_options(p)
    p.set_defaults(handler=cmd_retime)
