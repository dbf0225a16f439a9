"""``spacedyn identify``: the arm's (or only its payload's) inertial parameters from a log of measured torques;
``spacedyn excitation``: the motion to run on the arm for that log.

    spacedyn identify panda --log measured.csv --payload-only
    spacedyn identify puma560 --log measured.csv --friction --consistent -o puma560_identified.yaml

The log is a motion CSV file (:mod:`spacedyn.cli.motion_csv`) with tau1..taun: q1..qn and tau1..taun,
and qd1..qdn, qdd1..qddn (each all or none) or a column t [s] to compute them from q (Savitzky-Golay
filter, --window seconds).
"""

from __future__ import annotations

import sys
import warnings
from dataclasses import replace
from pathlib import Path

import numpy as np

from spacedyn.cli.files import check_destination, with_provenance, write_csv
from spacedyn.cli.motion_csv import WRENCH, read_motion
from spacedyn.cli.options import FORMATTER, ROBOT_HELP, check_seed, load, robot_inputs
from spacedyn.cli.output import PROG, UserError, note, shown_path, text_table, warn

#: largest --rate [Hz]: the samples of an excitation file
MAX_RATE = 10_000.0
#: most samples of an excitation file (--period x --rate)
MAX_SAMPLES = 2_000_000
#: exit code of ``identify -o`` when the estimate is not physical, so there is no robot file to write (1 stays for
#: mistakes in the input, 3 for check-task's infeasible task)
NOT_PHYSICAL = 4
#: longest --window [s]
MAX_WINDOW = 60.0
#: how ``identify`` computes missing rates and accelerations
FILTER = "a Savitzky-Golay filter of q over t (--window)"


def read_log(path: str, robot):
    """(t or None, q, qd or None, qdd or None, tau) of ``--log``: the motion CSV reader's rules, with tau1..taun
    required; no wrench columns (the torques must be the arm's own) and at least two rows."""
    log = read_motion(path, robot, option="--log", tau=True, rates_from=FILTER)
    if log.f_ext is not None:
        raise UserError(f"{log.label}: identify takes no wrench columns ({', '.join(WRENCH)}): the measured "
                        "torques must be the arm's own, with nothing pushing on the end-effector")
    if len(log) < 2:
        raise UserError(f"{log.label}: fewer than two data rows")
    return log.t, log.q, log.qd, log.qdd, log.tau


def _rates(q, qd, qdd, t, window):
    """(q, qd, qdd) with the missing rates and accelerations from :func:`differentiate` of q over t."""
    from spacedyn.applications.identification import differentiate

    _, qd_filtered, qdd_filtered = differentiate(t, q, window)
    return q, qd_filtered if qd is None else qd, qdd_filtered if qdd is None else qdd


def cmd_identify(args) -> int:
    """``spacedyn identify ROBOT --log MEASURED.csv [options]``: the fitted parameters (and -o the robot file)."""
    from spacedyn.applications import identification as idf
    from spacedyn.applications.identified import keep_parameters
    from spacedyn.core.errors import RobotFileError, human_field
    from spacedyn.model.save import save_robot

    if args.window is not None and not 0 < args.window <= MAX_WINDOW:
        raise UserError(f"--window must be in (0, {MAX_WINDOW:g}] s (the filter window for rates from positions), "
                        f"got {args.window:g}")
    if args.output:
        check_destination(args.output, robot_inputs(args.robot) + [args.log], "-o")
    robot, _ = load(args.robot)
    t, q, qd, qdd, tau = read_log(args.log, robot)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", idf.IdentificationWarning)
        try:
            if args.payload_only:
                if qd is None and qdd is None and t is not None:
                    motion = (t, q)  # identify_payload differentiates, and checks what the filter costs
                else:
                    if qd is None or qdd is None:
                        q, qd, qdd = _rates(q, qd, qdd, t, args.window)
                    motion = (q, qd, qdd)
                result = idf.identify_payload(robot, motion, tau, consistent=args.consistent, window=args.window)
            else:
                result = idf.identify(robot, q, qd, qdd, tau, t=t, friction=args.friction,
                                      consistent=args.consistent, window=args.window)
        except ValueError as exc:
            raise UserError(f"{shown_path(args.log)}: {exc}") from None  # the data of the log are at fault
    for w in caught:
        warn(str(w.message))
    if args.payload_only:
        print(f"payload of {robot.name} (tool frame {{T}}), from {len(q)} samples:")
    else:
        print(f"base parameters of {robot.name} ({len(result.names)}), from {len(q)} samples "
              "(SI units: kg, kg m, kg m^2, N m s/rad, N m):")
    print(result.table())
    if not args.payload_only and robot.payload is not None:
        print(f"note: the file's payload ({robot.evaluate(robot.payload.mass):g} kg) is fitted as part of link "
              f"{robot.dof} (the arm's torques cannot tell the two apart); "
              + ("the written file carries it in that link" if args.output else
                 "--payload-only fits the payload alone, the arm as in the file"))
    if args.output:
        try:
            updated = result.updated_robot()
        except RobotFileError as exc:  # the estimate is at fault, not the robot file it was made from
            what = "payload" if args.payload_only else "parameters"
            print(f"{PROG}: the identified {what} {'is' if args.payload_only else 'are'} not physical "
                  f"({human_field(exc.field)}: {exc.reason}): the data do not determine "
                  f"{'it' if args.payload_only else 'them'}; use --consistent or a richer motion ({PROG} "
                  f"excitation); nothing written to {shown_path(args.output)}", file=sys.stderr)
            return NOT_PHYSICAL
        updated, kept, replaced = keep_parameters(robot, updated)
        what = "the payload identified" if args.payload_only else "identified"
        made = (f"{what} by {PROG} identify{' --payload-only' if args.payload_only else ''} from "
                f"{Path(args.log).name} ({len(q)} samples) with the robot file {Path(robot.origin).name}")
        updated = with_provenance(replace(updated, source=robot.source), made)  # the file's source, then how
        path = save_robot(updated, args.output)
        print(f"wrote {shown_path(path)}")
        if kept or replaced:
            said = [f"parameters {', '.join(kept)} kept with their identified values"] if kept else []
            if replaced:
                said.append(f"the fields over {', '.join(replaced)} that no longer give the identified values are "
                            "written as numbers")
            note(f"{shown_path(path)}: " + "; ".join(said))
    return 0


def cmd_excitation(args) -> int:
    """``spacedyn excitation ROBOT [options]``: the motion as CSV, and the share of each joint's range."""
    from spacedyn.applications import identification as idf
    from spacedyn.numeric.regressor import joint_range

    if not 0 < args.period <= 3600:
        raise UserError(f"--period must be in (0, 3600] s, got {args.period:g}")
    if not 1 <= args.harmonics <= 20:
        raise UserError(f"--harmonics must be from 1 to 20, got {args.harmonics}")
    if not 0 < args.rate <= MAX_RATE:
        raise UserError(f"--rate must be in (0, {MAX_RATE:g}] Hz, got {args.rate:g}")
    check_seed(args.seed)
    count = int(round(args.period * args.rate)) + 1
    if count > MAX_SAMPLES:
        raise UserError(f"--period x --rate gives {count:,} samples, more than {MAX_SAMPLES:,}; lower --rate")
    if args.output not in (None, "-"):
        check_destination(args.output, robot_inputs(args.robot), "-o")
    robot, _ = load(args.robot)
    fourier = idf.excitation_trajectory(robot, period=args.period, harmonics=args.harmonics,
                                        friction=args.friction, payload=args.payload, seed=args.seed)
    motion = fourier.sample(np.linspace(0.0, args.period, count))
    n = robot.dof
    header = ["t"] + [f"{x}{i}" for x in ("q", "qd", "qdd") for i in range(1, n + 1)]
    samples = np.column_stack([motion.t, motion.q, motion.qd, motion.qdd])
    to_stdout = args.output in (None, "-")
    report = sys.stderr if to_stdout else sys.stdout
    path = write_csv(args.output, header, samples, inputs=[args.robot])
    lower, upper = joint_range(robot)
    rows = []
    for i, link in enumerate(robot.links):
        unit = "rad" if link.is_revolute else "m"
        lo, hi = motion.q[:, i].min(), motion.q[:, i].max()
        given = link.limits is not None and link.limits.lower is not None and link.limits.upper is not None
        rows.append([str(i + 1), f"[{lo:+.3f}, {hi:+.3f}] {unit}",
                     f"[{lower[i]:+.3f}, {upper[i]:+.3f}] {unit}" + ("" if given else " (none in the file)"),
                     f"{100 * (hi - lo) / (upper[i] - lower[i]):.0f} %",
                     f"{np.abs(motion.qd[:, i]).max():.3g} {unit}/s",
                     f"{np.abs(motion.qdd[:, i]).max():.3g} {unit}/s^2"])
    print(f"{robot.name}: {fourier.description}; {count:,} samples at {args.rate:g} Hz\n", file=report)
    print(text_table(["joint", "q range", "limits", "share", "|qd| max", "|qdd| max"], rows), file=report)
    shown = "excite.csv" if path is None else shown_path(path)
    if path is not None:
        print(f"\nwrote {shown}: t, q1..q{n}, qd1..qd{n}, qdd1..qdd{n}", file=report)
    only = " --payload-only" if args.payload else ""
    print(f"\nnext: check the drives' effort along it, run it on the arm, log q1..q{n} and tau1..tau{n} (qd, qdd "
          f"too if the drives give them), then identify:\n"
          f"  {PROG} check-task {args.robot} --trajectory {shown}\n"
          f"  {PROG} identify {args.robot} --log measured.csv{only}", file=report)
    return 0


def register(sub) -> None:
    """Add ``identify`` and ``excitation`` to the command line's subparsers."""
    p = sub.add_parser("identify", formatter_class=FORMATTER, help="inertial parameters from measured torques",
                       description="Least-squares identification from a CSV log with a header: q1..qn and "
                                   "tau1..taun [N m or N], and qd1..qdn, qdd1..qddn, or t [s] to compute them "
                                   "(Savitzky-Golay filter). Prints the base parameters (or, with "
                                   "--payload-only, the payload's mass, centre of mass and inertia in the tool "
                                   "frame, the arm known) with their standard deviations and the condition "
                                   "number; -o writes the robot file with the identified values (atomically). Exit "
                                   f"code 0 on success, 1 for a mistake in the input, {NOT_PHYSICAL} when the "
                                   "estimate is not physical (a negative mass, an inertia breaking the triangle "
                                   "inequality), so that -o has nothing to write: nothing is written.",
                       epilog="examples:\n"
                              "  spacedyn identify panda --log measured.csv --payload-only\n"
                              "  spacedyn identify puma560 --log measured.csv --friction --consistent -o new.yaml")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--log", required=True, metavar="MEASURED.csv", help="the measured motion and torques")
    p.add_argument("--payload-only", dest="payload_only", action="store_true",
                   help="identify only the payload (the arm as in the robot file)")
    p.add_argument("--friction", action="store_const", const=True, default=None,
                   help="also fit viscous and Coulomb friction per joint (the default when the robot file "
                        "has friction)")
    p.add_argument("--no-friction", dest="friction", action="store_const", const=False,
                   help="hold the file's friction fixed (its torques subtracted before the fit)")
    p.add_argument("--consistent", action="store_true",
                   help="keep the result physically consistent (positive masses, triangle inequality)")
    p.add_argument("--window", type=float, default=None, metavar="S",
                   help=f"filter window [s] for rates from positions, in (0, {MAX_WINDOW:g}] (default 0.05)")
    p.add_argument("-o", "--output", metavar="ROBOT.yaml", help="write the updated robot file here")
    p.set_defaults(handler=cmd_identify)

    p = sub.add_parser("excitation", formatter_class=FORMATTER, help="a motion to run on the arm for identify",
                       description="A finite Fourier series motion for identification: periodic, at rest at both "
                                   "ends, inside 90 % of the joint limits (or +/- pi rad, +/- 1 m where the file "
                                   "gives none) and of the velocity and acceleration limits, its coefficients "
                                   "chosen to keep the base regressor well conditioned. Writes t [s], q, qd, qdd "
                                   "[rad, rad/s, rad/s^2 or m, m/s, m/s^2] as CSV at --rate, and prints what "
                                   "share of each joint's range it uses.",
                       epilog="examples:\n"
                              "  spacedyn excitation panda --payload -o excite.csv\n"
                              "  spacedyn excitation puma560 --period 20 --harmonics 5 --rate 500 -o excite.csv")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("--period", type=float, default=10.0, metavar="S", help="duration of one period [s] (default 10)")
    p.add_argument("--harmonics", type=int, default=5, metavar="K", help="harmonics per joint (default 5)")
    p.add_argument("--rate", type=float, default=100.0, metavar="HZ", help="samples per second (default 100)")
    p.add_argument("--friction", action="store_true", help="condition the friction parameters too")
    p.add_argument("--payload", action="store_true",
                   help="condition the payload's ten parameters too (for identify --payload-only)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random starting coefficients (default 0)")
    p.add_argument("-o", "--output", metavar="MOTION.csv", help="write the motion here (default: standard output)")
    p.set_defaults(handler=cmd_excitation)
