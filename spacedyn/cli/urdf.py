"""``spacedyn import-urdf`` and ``spacedyn export-urdf``: robot files from and to URDF.

    spacedyn import-urdf ur5_robot.urdf --tip-link tool0 -o ur5.yaml
    spacedyn export-urdf puma560 -o puma560.urdf

import-urdf writes the robot file of :func:`spacedyn.from_urdf` (its ``source:`` cites the URDF and
the chain's links); export-urdf writes :func:`spacedyn.to_urdf`'s URDF. Both write atomically and
refuse an output that is their input.
"""

from __future__ import annotations

import warnings

from pathlib import Path

from spacedyn.cli.files import check_destination, with_provenance
from spacedyn.cli.options import FORMATTER, ROBOT_HELP, load, robot_inputs
from spacedyn.cli.output import PROG, clip_message, print_warnings, relabel, shown_path


def cmd_import_urdf(args) -> int:
    """``spacedyn import-urdf URDF -o ARM.yaml [--base-link L] [--tip-link L] [--gravity G]``."""
    from spacedyn.applications.urdf import from_urdf
    from spacedyn.core.safeio import OutputFileError
    from spacedyn.model.save import save_robot

    check_destination(args.output, [args.urdf], "-o")
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = from_urdf(args.urdf, base_link=args.base_link, tip_link=args.tip_link, gravity=args.gravity)
    print_warnings(caught)
    made = f"written by {PROG} import-urdf from {Path(args.urdf).name}"
    robot = with_provenance(robot, made)
    try:
        path = save_robot(robot, args.output)
    except OutputFileError as exc:
        raise relabel(exc, args.output) from None
    print(f"{robot.name}: {clip_message(robot.description)} -> {shown_path(path)}")
    return 0


def cmd_export_urdf(args) -> int:
    """``spacedyn export-urdf ROBOT -o ARM.urdf``."""
    from spacedyn.applications.urdf import to_urdf
    from spacedyn.core.safeio import OutputFileError

    robot, _ = load(args.robot)
    check_destination(args.output, robot_inputs(args.robot), "-o")
    try:
        to_urdf(robot, args.output)
    except OutputFileError as exc:
        raise relabel(exc, args.output) from None
    print(f"{robot.name}: {robot.dof} joints -> {shown_path(args.output)}")
    return 0


def register(sub) -> None:
    """Add import-urdf and export-urdf to the command line's subparsers."""
    p = sub.add_parser("import-urdf", formatter_class=FORMATTER, help="a robot file from a URDF's serial chain",
                       description="The serial chain of a URDF between two links as a modified-DH robot file "
                                   "with the same dynamics: fixed joints merged, inertias re-expressed about "
                                   "each centre of mass in the DH frames, limits and names kept, the first "
                                   "joint's placement as the fixed base's mount and the tip link as the tool "
                                   "frame. Meshes are not read.",
                       epilog="examples:\n"
                              "  spacedyn import-urdf ur5_robot.urdf -o ur5.yaml\n"
                              "  spacedyn import-urdf panda.urdf --tip-link panda_hand_tcp -o panda_urdf.yaml")
    p.add_argument("urdf", help="the URDF file")
    p.add_argument("--base-link", dest="base_link", metavar="LINK", help="the chain's base (default: the root link)")
    p.add_argument("--tip-link", dest="tip_link", metavar="LINK",
                   help="the chain's end, its frame the tool frame (default: the child of the last moving "
                        "joint, when the moving joints form one chain)")
    p.add_argument("--gravity", default=None, metavar="PRESET",
                   help="gravity preset along -z of the base link (default: the gravity of a URDF written by "
                        "spacedyn, kept in its <spacedyn> element; else earth, as URDF has none)")
    p.add_argument("-o", "--output", required=True, metavar="ARM.yaml", help="the robot file to write")
    p.set_defaults(handler=cmd_import_urdf)

    p = sub.add_parser("export-urdf", formatter_class=FORMATTER, help="a URDF of a robot file",
                       description="A URDF that ROS, Pinocchio and MuJoCo load with the robot's dynamics: link i's "
                                   "frame is DH frame {i}, joints about z, inertials, limits, simple shapes, the "
                                   "tool frame as a fixed link 'tool', the payload as a fixed link 'payload', and the "
                                   "whole robot file in a <spacedyn> element other readers ignore, so that "
                                   "import-urdf gives the same robot back.",
                       epilog="examples:\n  spacedyn export-urdf puma560 -o puma560.urdf")
    p.add_argument("robot", help=ROBOT_HELP)
    p.add_argument("-o", "--output", required=True, metavar="ARM.urdf", help="the URDF file to write")
    p.set_defaults(handler=cmd_export_urdf)
