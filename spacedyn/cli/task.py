"""``spacedyn check-task`` and ``spacedyn max-payload``: can the arm do the task, and with what payload?

    spacedyn check-task panda --waypoints "0,0,0,-1.5,0,1.5,0; 1,-0.5,0,-2,0,1.8,0.7" --duration 3 --payload 2
    spacedyn check-task planar_2r --trajectory motion.csv --gravity earth,moon --plot task.png
    spacedyn max-payload planar_2r --waypoints "0,0; 1.57,0.5" --payload-com 0.05,0,0

The motion is ``--trajectory FILE.csv`` (read by :mod:`spacedyn.cli.motion_csv`, with a t column) or
``--waypoints`` [``--duration``]; ``--gravity``, ``--payload`` and ``--payload-com`` say what changed on site
(:mod:`spacedyn.cli.options`). Exit codes of check-task: 0 the task is feasible, 3 it is not (a limit is
exceeded), 1 a mistake in the input.
"""

from __future__ import annotations

import io

import numpy as np

from spacedyn.cli.files import check_destination, plot_format, write_file
from spacedyn.cli.motion_csv import read_trajectory
from spacedyn.cli.options import (
    FORMATTER,
    ROBOT_HELP,
    add_site_options,
    customized,
    gravity_names,
    load,
    numbers,
    payload_com,
    revolute_mask,
    robot_inputs,
    warn_degrees,
)
from spacedyn.cli.output import Progress, UserError, note, shown_path

#: exit code of ``check-task`` when the task is not feasible (1 stays for input errors)
NOT_FEASIBLE = 3
#: most points of --waypoints
MAX_WAYPOINTS = 1000
#: samples of a --waypoints motion, spread over its segments (at least 20 a segment)
MOTION_SAMPLES = 400


# ------------------------------------------------------------------------------------------------
# The motion
# ------------------------------------------------------------------------------------------------

def add_motion_options(p) -> None:
    """``--trajectory`` or ``--waypoints`` [``--duration``] [``--deg``]: the motion of a task."""
    p.add_argument("--trajectory", metavar="FILE.csv", help="CSV file: t and q1..qn (qd, qdd optional, as for "
                                                           "'spacedyn torques')")
    p.add_argument("--waypoints", metavar="'Q1,...; Q1,...'", help="joint-space waypoints separated by ';' "
                                                                  "[rad or m]: the arm stops at each (quintic)")
    p.add_argument("--duration", metavar="S", help="with --waypoints: the total time [s], split by distance "
                                                   "(default: the fastest within the file's velocity and "
                                                   "acceleration limits)")
    p.add_argument("--deg", action="store_true", help="revolute values of --waypoints in degrees, and the report's "
                                                      "revolute positions, rates and accelerations in degrees")


def motion_from_args(robot, args):
    """A Motion from --trajectory or --waypoints [--duration], with the robot's rate limits for the fastest."""
    from spacedyn.applications import trajectory

    if (args.trajectory is None) == (args.waypoints is None):
        raise UserError("give the motion with --trajectory FILE.csv or --waypoints 'Q1,...; Q1,...' (one of them)")
    if args.trajectory is not None:
        if args.duration is not None or args.deg:
            raise UserError("--duration and --deg go with --waypoints, not --trajectory")
        recorded = read_trajectory(args.trajectory, robot)
        if recorded.t is None:
            raise UserError(f"{recorded.label}: a task needs a t column [s]")
        try:
            motion = trajectory.Motion(recorded.t, recorded.q, recorded.qd, recorded.qdd,
                                       description=f"{len(recorded):,} rows of {recorded.label}")
        except ValueError as exc:
            raise UserError(f"{recorded.label}: {exc}") from None
        return motion, recorded.f_ext
    rows = [r for r in args.waypoints.split(";") if r.strip()]
    if len(rows) < 2:
        raise UserError("--waypoints needs at least two joint-space points separated by ';'")
    if len(rows) > MAX_WAYPOINTS:
        raise UserError(f"--waypoints has {len(rows):,} points; at most {MAX_WAYPOINTS:,}")
    n = robot.dof
    points = np.array([numbers(r.replace(";", ""), f"--waypoints point {k}", n, f"{robot.name} ({n} joints)")
                       for k, r in enumerate(rows, start=1)])
    revolute = revolute_mask(robot)
    if args.deg:
        points = np.where(revolute, np.radians(points), points)
    else:
        warn_degrees(points, revolute, "--waypoints")
    try:
        if args.duration is not None:
            total = numbers(args.duration, "--duration", 1, "the duration [s]")[0]
            if not total > 0:
                raise UserError(f"--duration must be > 0 s, got {total:g}")
            distance = np.abs(np.diff(points, axis=0)).max(axis=1)
            weights = distance if distance.sum() > 0 else np.ones(len(distance))
            durations = total * weights / weights.sum()
            return trajectory.waypoints(points, np.maximum(durations, 1e-6),
                                        samples_per_segment=_samples(len(rows))), None
        vmax, amax = _rate_limits(robot)
        return trajectory.waypoints(points, vmax=vmax, amax=amax, samples_per_segment=_samples(len(rows))), None
    except ValueError as exc:
        raise UserError(f"--waypoints: {exc}") from None


def _samples(points: int) -> int:
    """Samples per segment of a motion through ``points`` waypoints."""
    return max(20, MOTION_SAMPLES // max(1, points - 1))


def _rate_limits(robot):
    """Each joint's velocity and acceleration limits, for the fastest motion; an error names a joint without."""
    vmax, amax = [], []
    for i, link in enumerate(robot.links, start=1):
        limits = link.limits
        velocity = None if limits is None or limits.velocity is None else float(robot.evaluate(limits.velocity))
        acceleration = None if limits is None or limits.acceleration is None else \
            float(robot.evaluate(limits.acceleration))
        if velocity is None and acceleration is None:
            raise UserError(f"joint {i} has no velocity or acceleration limit in {robot.origin}: give --duration, "
                            "or the limits in the robot file")
        vmax.append(velocity)
        amax.append(acceleration)
    # a limit that some joints lack: only the others bound the motion (the trajectory needs finite values)
    unbounded = 1e12
    return tuple(None if all(v is None for v in values) else np.array([unbounded if v is None else v for v in values])
                 for values in (vmax, amax))


# ------------------------------------------------------------------------------------------------
# The commands
# ------------------------------------------------------------------------------------------------

def _prepare(args, several_gravities: bool, payload: bool = True):
    """The outputs checked, then (robot, motion, f_ext or None, gravity presets or None, inputs, image
    format of --plot or None); ``payload``: apply --payload / --payload-com to the robot."""
    inputs = robot_inputs(args.robot)
    if args.trajectory:
        inputs.append(args.trajectory)
    image_format = None
    if getattr(args, "plot", None) is not None:
        image_format = plot_format(args.plot)
        check_destination(args.plot, inputs, "--plot")
    names = gravity_names(args, several_gravities)
    robot, _ = load(args.robot)
    if robot.base is not None:
        raise UserError(f"{robot.name} has a free-floating base: a task on it moves the spacecraft too; use "
                        "spacedyn.floating (simulate_floating, prescribed_joint_motion) from Python")
    if payload:
        robot = customized(robot, args)
    motion, f_ext = motion_from_args(robot, args)
    return robot, motion, f_ext, names, inputs, image_format


def cmd_check_task(args) -> int:
    """``spacedyn check-task ROBOT MOTION [options]``: the report; 0 feasible, NOT_FEASIBLE (3) if not."""
    from spacedyn.applications.task import check_task

    robot, motion, f_ext, names, inputs, image_format = _prepare(args, several_gravities=True)
    with Progress(f"checking the task ({len(motion.t):,} samples, {robot.name})"):
        gravity = None if names is None else (names if len(names) > 1 else names[0])
        report = check_task(robot, motion, f_ext=f_ext, gravity=gravity, angles="deg" if args.deg else "rad")
    print(report)
    reports = list(report.reports.values()) if hasattr(report, "reports") else [report]
    if args.plot is not None:
        written = _write_plot(args.plot, reports, inputs, image_format)
        note(f"wrote the plot to {shown_path(written)}")
    return 0 if report.feasible else NOT_FEASIBLE


def cmd_max_payload(args) -> int:
    """``spacedyn max-payload ROBOT MOTION [--payload-com X,Y,Z] [--point-mass] [--gravity ...]``: the
    heaviest payload, with the centre of mass and inertia it assumed."""
    from spacedyn.applications.task import max_payload

    robot, motion, f_ext, names, _, _ = _prepare(args, several_gravities=True, payload=False)
    com = payload_com(args)
    shape = np.zeros((3, 3)) if args.point_mass else None
    with Progress(f"finding the heaviest payload ({len(motion.t):,} samples, {robot.name})"):
        gravity = None if names is None else (names if len(names) > 1 else names[0])
        best = max_payload(robot, motion, com=com, shape=shape, f_ext=f_ext, gravity=gravity,
                           angles="deg" if args.deg else "rad")
    results = best if isinstance(best, dict) else {"": best}
    print(f"{robot.name}, {motion.description}")
    print(next(iter(results.values())).assumed)
    for label, result in results.items():
        print(f"{label + ': ' if label else ''}{result.reason}")
    return 0


def _write_plot(path, reports, inputs, image_format):
    """tau(t) against the limit band, one panel per gravity, rendered in memory and written atomically."""
    with Progress("drawing the plot"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, axes = plt.subplots(len(reports), 1, figsize=(8, 3.2 + 2.6 * len(reports)), sharex=True, squeeze=False)
        buffer = io.BytesIO()
        try:
            for report, ax in zip(reports, axes[:, 0]):
                report.plot(ax=ax)
            fig.tight_layout()
            fig.savefig(buffer, format=image_format, dpi=120)
        finally:
            plt.close(fig)
    return write_file(path, buffer.getvalue(), inputs)


def register(sub) -> None:
    """Add check-task and max-payload to the command line's subparsers."""
    p = sub.add_parser("check-task", formatter_class=FORMATTER, help="can the arm do a motion within its limits?",
                       description="Peak joint torques along a motion against the robot file's effort limits "
                                   "(with the margin, when and where it is worst, and the share of gravity, "
                                   "inertia and friction), peak rates and the position range against theirs, and "
                                   f"a verdict. Exit code 0: feasible; {NOT_FEASIBLE}: a limit is exceeded; 1: a "
                                   "mistake in the input.",
                       epilog="examples:\n"
                              "  spacedyn check-task planar_2r --waypoints '0,0; 1.57,0.5' --duration 2\n"
                              "  spacedyn check-task planar_2r --waypoints '0,0; 90,30' --deg --payload 1.5 "
                              "--gravity earth,moon\n"
                              "  spacedyn check-task panda --trajectory motion.csv --plot task.png")
    p.add_argument("robot", help=ROBOT_HELP)
    add_motion_options(p)
    add_site_options(p, several_gravities=True)
    p.add_argument("--plot", metavar="TASK.png", help="draw tau(t) of every joint against its limit band")
    p.set_defaults(handler=cmd_check_task)

    p = sub.add_parser("max-payload", formatter_class=FORMATTER, help="the heaviest payload a motion allows",
                       description="The heaviest payload, in place of the file's, for which every joint stays inside "
                                   "its effort limit along the motion, and the joint and instant that limit it "
                                   "(exact: tau is affine in the payload mass). The payload keeps the centre of "
                                   "mass and inertia per kg of the file's payload unless --payload-com or "
                                   "--point-mass say otherwise; the output says which it assumed.",
                       epilog="examples:\n"
                              "  spacedyn max-payload planar_2r --waypoints '0,0; 1.57,0.5' --duration 2\n"
                              "  spacedyn max-payload panda --trajectory motion.csv --payload-com 0,0,0.1 "
                              "--gravity earth,moon")
    p.add_argument("robot", help=ROBOT_HELP)
    add_motion_options(p)
    p.add_argument("--gravity", metavar="PRESET[,PRESET...]", help="gravity preset(s), along the file's direction")
    p.add_argument("--payload-com", dest="payload_com", metavar="X,Y,Z",
                   help="the payload's centre of mass in the tool frame [m] (default: the file's payload's, or "
                        "the tool origin if it has none)")
    p.add_argument("--point-mass", dest="point_mass", action="store_true",
                   help="a point payload (default: the inertia per kg of the file's payload, if it has one)")
    p.set_defaults(handler=cmd_max_payload, payload=None)
