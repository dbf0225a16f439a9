"""``spacedyn torques``: the joint torques of one state (and their parts M qdd, V, G, F, J^T f_ext), or of
every row of a motion file as CSV, with a plot.

    spacedyn torques puma560 --q 0,-pi/4,pi/4,0,0,0 --qd 0.5,0,0,0,0,0
    spacedyn torques panda --trajectory motion.csv -o tau.csv --plot tau.png
"""

from __future__ import annotations

import io
import os
import warnings

import numpy as np

from spacedyn.cli.files import check_destination, plot_format, write_csv, write_file
from spacedyn.cli.motion_csv import read_trajectory
from spacedyn.cli.options import (
    FORMATTER,
    ROBOT_HELP,
    add_site_options,
    customized,
    gravity_names,
    load,
    numbers,
    revolute_mask,
    robot_inputs,
    warn_degrees,
    with_one_gravity,
)
from spacedyn.cli.output import Progress, UserError, clip, fmt, joint_unit, note, shown_path, text_table

#: tau is computed in batches of about this many values
TORQUE_CHUNK_VALUES = 2 * 1024 * 1024
#: a plot of more rows draws the minimum and maximum of each joint over this many runs of rows
PLOT_BINS = 2000


def _compute(function, *args):
    """A numeric result, with overflow and invalid operations (huge inputs) as a UserError."""
    try:
        with np.errstate(all="ignore"):
            return function(*args)
    except (OverflowError, ZeroDivisionError, FloatingPointError) as exc:
        raise UserError(f"the values are too large: computing the torques overflows ({exc})") from None
    except ValueError as exc:
        if "math domain error" in str(exc):
            raise UserError("the values are too large: computing the torques overflows") from None
        raise


def _trajectory_torques(robot, q, qd, qdd, f_ext):
    """tau (rows, n) of every row, in batches; a UserError naming the first row whose torques overflow."""
    from spacedyn.numeric.fixed import inverse_dynamics

    count, n = q.shape
    tau = np.empty((count, n))
    step = max(1, TORQUE_CHUNK_VALUES // max(1, 4 * n))
    for start in range(0, count, step):
        stop = start + step
        tau[start:stop] = _compute(inverse_dynamics, robot, q[start:stop], qd[start:stop], qdd[start:stop],
                                   None if f_ext is None else f_ext[start:stop])
    bad = ~np.isfinite(tau).all(axis=1)
    if bad.any():
        row = int(np.argmax(bad)) + 1
        raise UserError(f"data row {row:,}: the torques overflow to infinity (its values are too large)")
    return tau


def _envelope(x, tau, bins: int = PLOT_BINS):
    """At most about 2 * ``bins`` points to draw: the minimum and the maximum of each joint in each of ``bins``
    runs of rows (peaks are kept: a figure cannot show more points than it has pixels); every row if fewer."""
    count = len(x)
    if count <= 4 * bins:
        return x, tau
    if not np.all(np.diff(x) >= 0):  # not sorted (no t column is always sorted): every k-th row
        step = -(-count // (2 * bins))
        return x[::step], tau[::step]
    starts = np.linspace(0, count, bins + 1).astype(int)
    ends = starts[1:] - 1
    starts = starts[:-1]
    low = np.minimum.reduceat(tau, starts, axis=0)
    high = np.maximum.reduceat(tau, starts, axis=0)
    xs = np.column_stack([x[starts], x[ends]]).ravel()
    values = np.stack([low, high], axis=1).reshape(-1, tau.shape[1])
    return xs, values


def plot_torques_png(path, x, xlabel, tau, robot, inputs=(), image_format: str | None = None):
    """Draw tau against x and write the image to ``path`` atomically (rendered in memory first)."""
    image_format = image_format or plot_format(path)
    with Progress(f"drawing the plot of {len(tau):,} rows"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from spacedyn.applications.plotting import plot_torques

        units = set(joint_unit(robot, i) for i in range(robot.dof))
        fig, ax = plt.subplots(figsize=(7, 4))
        buffer = io.BytesIO()
        x, tau = _envelope(np.asarray(x, dtype=float), np.asarray(tau, dtype=float))
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                plot_torques(x, tau, xlabel, ax=ax, unit=" or ".join(sorted(units)),
                             title=f"{clip(robot.name)}: joint torques")
                fig.tight_layout()
                fig.savefig(buffer, format=image_format, dpi=120)
        except Exception as exc:  # noqa: BLE001 - e.g. pgf needs LaTeX: one line, whatever the backend raised
            reason = (str(exc).strip().splitlines() or [type(exc).__name__])[0]
            raise UserError(f"--plot {shown_path(path)}: cannot draw the plot as {image_format} "
                            f"({clip(reason, 120)})") from None
        finally:
            plt.close(fig)
    with Progress(f"writing the plot to {shown_path(path)}"):
        return write_file(path, buffer.getvalue(), inputs)


def _check_outputs(args, inputs: list):
    """Refuse, before any work, options that do not go together and outputs that cannot be written:
    (-o path or None for stdout, the plot's image format or None)."""
    if args.trajectory is None:
        if args.plot is not None:
            raise UserError("--plot needs --trajectory (a plot of one state is a bar, not a curve)")
        if args.output not in (None, "-"):
            check_destination(args.output, inputs, "-o")
        return args.output, None
    if not args.trajectory:
        raise UserError("--trajectory: the path is empty")
    given = [o for o, v in (("--q", args.q), ("--qd", args.qd), ("--qdd", args.qdd), ("--f-ext", args.f_ext))
             if v is not None]
    if given:
        raise UserError(f"give either --trajectory or {', '.join(given)}, not both")
    if args.deg:
        raise UserError("--deg goes with --q, --qd, --qdd, not --trajectory (a motion file's angles are in rad)")
    inputs.append(args.trajectory)
    output = args.output if args.output not in (None, "-") else None
    if output is not None:
        check_destination(output, inputs, "-o")
    image_format = None
    if args.plot is not None:
        if args.plot == "-":
            raise UserError("--plot needs a file name (an image is not written to standard output)")
        image_format = plot_format(args.plot)
        check_destination(args.plot, inputs + ([output] if output else []), "--plot")
        if output is not None and (os.path.abspath(args.plot) == os.path.abspath(output)):
            raise UserError(f"--plot {shown_path(args.plot)} is also the -o output; give two different files")
    return output, image_format


def _torques_of_trajectory(args, robot, inputs: list, output, image_format) -> int:
    """tau of every row of ``--trajectory`` as CSV (with t when the file has it), and the plot."""
    n = robot.dof
    motion = read_trajectory(args.trajectory, robot)
    t = motion.t
    with Progress(f"computing tau at {len(motion):,} states ({robot.name}, {n} joints)"):
        try:
            tau = _trajectory_torques(robot, motion.q, motion.qd, motion.qdd, motion.f_ext)
        except UserError as exc:
            raise UserError(f"{shown_path(args.trajectory)}: {exc}") from None
    del motion
    header = (["t"] if t is not None else []) + [f"tau{i}" for i in range(1, n + 1)]
    rows = np.column_stack(([t] if t is not None else []) + [tau])
    write_csv(output, header, rows, inputs)
    if output is not None:
        note(f"wrote {len(rows):,} row{'s' if len(rows) != 1 else ''} of tau to {shown_path(output)}")
    del rows
    if args.plot is not None:
        x = t if t is not None else np.arange(len(tau))
        written = plot_torques_png(args.plot, x, "t [s]" if t is not None else "sample", tau, robot,
                                   inputs=inputs + ([output] if output else []), image_format=image_format)
        note(f"wrote the plot to {shown_path(written)}")
    return 0


def _torques_of_one_state(args, robot, inputs: list) -> int:
    """tau of ``--q``, ``--qd``, ``--qdd``, ``--f-ext`` and its parts, as a table (and CSV with -o)."""
    from spacedyn.algorithms.kinematics import jacobian
    from spacedyn.numeric.fixed import (
        coriolis_centrifugal,
        friction_torques,
        gravity_torques,
        inverse_dynamics,
        mass_matrix,
    )

    n = robot.dof
    if args.q is None:
        raise UserError(f"give the joint positions with --q (comma-separated, {n} values) or a --trajectory file")
    what = f"{clip(robot.name)} ({n} joints)"
    q = np.array(numbers(args.q, "--q", n, what))
    qd = np.array(numbers(args.qd, "--qd", n, what)) if args.qd is not None else np.zeros(n)
    qdd = np.array(numbers(args.qdd, "--qdd", n, what)) if args.qdd is not None else np.zeros(n)
    f_ext = np.array(numbers(args.f_ext, "--f-ext", 6, "the wrench [fx, fy, fz, mx, my, mz]")) \
        if args.f_ext is not None else None
    revolute = revolute_mask(robot)
    if args.deg:
        q, qd, qdd = (np.where(revolute, np.radians(x), x) for x in (q, qd, qdd))
    else:
        warn_degrees(q, revolute, "--q")
    with Progress(f"computing tau and its parts ({robot.name}, {n} joints; the first call compiles the model)"):
        tau = _compute(inverse_dynamics, robot, q, qd, qdd, f_ext)
        parts = {"M qdd": _compute(lambda: mass_matrix(robot, q) @ qdd),
                 "V": _compute(coriolis_centrifugal, robot, q, qd),
                 "G": _compute(gravity_torques, robot, q), "F": _compute(friction_torques, robot, qd)}
        if f_ext is not None:
            parts["J^T f_ext"] = _compute(lambda: jacobian(robot, q).T @ f_ext)
    if not all(np.isfinite(v).all() for v in [tau, *parts.values()]):
        raise UserError("the values of --q, --qd, --qdd or --f-ext are too large: the torques overflow to infinity")
    if args.output:
        write_csv(args.output, [f"tau{i}" for i in range(1, n + 1)], [tau], inputs)

    def vec(x):
        """A vector as printed: [a, b, ...]."""
        return "[" + ", ".join(fmt(v) for v in x) + "]"

    scale = 1e-12 * max(1.0, float(np.abs(tau).max()))

    def clean(x):
        """A torque as printed, with the round-off of an exact zero shown as 0."""
        return fmt(0.0 if abs(x) < scale else x)

    shown = (lambda x: np.where(revolute, np.degrees(x), x)) if args.deg else (lambda x: x)  # noqa: E731
    print(f"{robot.name}: q = {vec(shown(q))}, qd = {vec(shown(qd))}, qdd = {vec(shown(qdd))}, "
          f"f_ext = {vec(f_ext) if f_ext is not None else 'none'}")
    angles = "deg, deg/s, deg/s^2" if args.deg else "rad, rad/s, rad/s^2"
    print(f"({angles} for revolute joints, m, m/s, m/s^2 for prismatic ones; f_ext in N and N m)\n")
    header = ["joint", "tau"] + list(parts) + ["unit"]
    rows = [[str(i + 1), clean(tau[i])] + [clean(v[i]) for v in parts.values()] + [joint_unit(robot, i)]
            for i in range(n)]
    print(text_table(header, rows))
    print("\ntau = " + " + ".join(parts))
    return 0


def cmd_torques(args) -> int:
    """``spacedyn torques ROBOT (--q ... | --trajectory FILE.csv) [options]``: 0, or 1 for a mistake."""
    inputs = robot_inputs(args.robot)
    output, image_format = _check_outputs(args, inputs)
    gravity = gravity_names(args, several=False)
    robot, _ = load(args.robot)
    robot = with_one_gravity(customized(robot, args), gravity)
    if robot.base is not None:
        note(f"note: {robot.name} has a free-floating base: these are the joint torques with the spacecraft held "
             "at rest; for the spacecraft moving too use spacedyn.floating (floating_inverse_dynamics, "
             "prescribed_joint_motion)")
    if args.trajectory is not None:
        return _torques_of_trajectory(args, robot, inputs, output, image_format)
    return _torques_of_one_state(args, robot, inputs)


def register(sub) -> None:
    """Add ``torques`` to the command line's subparsers."""
    p = sub.add_parser("torques", formatter_class=FORMATTER, help="joint torques for one state or a trajectory",
                       description="Joint torques tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext for one "
                                   "state (--q, --qd, --qdd, --f-ext: comma-separated values, constants such as "
                                   "pi/2 allowed; qd and qdd default to 0) or for every row of a CSV file "
                                   "(--trajectory) with a header naming the columns q1..qn, qd1..qdn, qdd1..qddn, "
                                   "optionally t (s) and the wrench f_x, f_y, f_z, n_x, n_y, n_z. f_ext is the "
                                   "wrench the end-effector exerts on the environment [N, N m], base axes, "
                                   "moment about the tool origin.",
                       epilog="examples:\n"
                              "  spacedyn torques planar_2r --q 0.3,0.2 --qd 0.1,-0.4 --qdd 1,2\n"
                              "  spacedyn torques puma560 --q 0,-pi/4,pi/4,0,0,0 --f-ext 0,0,-20,0,0,0\n"
                              "  spacedyn torques panda --trajectory motion.csv -o tau.csv --plot tau.png")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--q", metavar="Q1,Q2,...", help="joint positions [rad or m]")
    p.add_argument("--qd", metavar="QD1,...", help="joint rates [rad/s or m/s] (default 0)")
    p.add_argument("--qdd", metavar="QDD1,...", help="joint accelerations [rad/s^2 or m/s^2] (default 0)")
    p.add_argument("--f-ext", dest="f_ext", metavar="FX,FY,FZ,MX,MY,MZ",
                   help="wrench the end-effector exerts on the environment [N, N m] (default none)")
    p.add_argument("--deg", action="store_true", help="revolute values of --q, --qd, --qdd in degrees")
    p.add_argument("--trajectory", metavar="FILE.csv", help="CSV file of states, one per row")
    p.add_argument("-o", "--output", metavar="TAU.csv", help="write tau as CSV here (default for a trajectory: "
                                                             "standard output)")
    p.add_argument("--plot", metavar="PLOT.png", help="with --trajectory: plot tau against t (or the row)")
    add_site_options(p)
    p.set_defaults(handler=cmd_torques)
