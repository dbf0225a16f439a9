"""The inputs every command shares: the robot argument, comma-separated numbers, the seed, degrees, and the
on-site options ``--gravity`` and ``--payload`` / ``--payload-com`` (what changed where the arm works).

Each check runs before the work it guards and raises :class:`spacedyn.cli.output.UserError` with the
message the user sees.
"""

from __future__ import annotations

import argparse
import math
import warnings

import numpy as np

from spacedyn.cli.output import Progress, UserError, clip, clip_message, note, print_warnings, quoted, warn

#: how each command's help is laid out (the examples keep their lines)
FORMATTER = argparse.RawDescriptionHelpFormatter
#: the help of every command's ROBOT argument
ROBOT_HELP = "robot file (YAML), or the name of a shipped robot (e.g. puma560)"
#: longest single value of --q, --qd, --qdd, --f-ext or of a CSV cell [characters]
MAX_VALUE_TEXT = 200
#: largest ``--seed`` (numpy's generators take any whole number from 0 to 2**64 - 1)
MAX_SEED = 2**64 - 1


# ------------------------------------------------------------------------------------------------
# The robot
# ------------------------------------------------------------------------------------------------

def robot_inputs(name) -> list:
    """The paths a robot argument may read: the path as given, and the shipped file of that name (an
    output must never replace either)."""
    from spacedyn.model.load import ROBOTS_DIR

    paths = [str(name)]
    text = str(name)
    if text and "/" not in text and "\0" not in text and len(text) < 256:
        shipped = ROBOTS_DIR / f"{text}.yaml"
        if shipped.is_file():
            paths.append(str(shipped))
    return paths


def load(path: str, quiet_warnings: bool = False):
    """(robot, warnings): the robot, with the library's warnings as one stderr line each (or only
    returned, with ``quiet_warnings``, for ``check`` to list them)."""
    from spacedyn.model.load import load_robot

    with Progress(f"reading the robot {clip(path)}"), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = load_robot(path)
    notes = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
    if not quiet_warnings:
        for text in notes:
            warn(clip_message(text))
    return robot, notes


def revolute_mask(robot) -> np.ndarray:
    """(n,) booleans: which joints are revolute (their values are angles)."""
    return np.array([t == "revolute" for t in robot.joint_types], dtype=bool)


# ------------------------------------------------------------------------------------------------
# Values
# ------------------------------------------------------------------------------------------------

def numbers(text: str, option: str, count: int | None = None, what: str = "") -> list:
    """Comma-separated numbers or constant expressions (``pi/2``) -> floats, with the count checked."""
    from spacedyn.core.expressions import ExpressionError, parse_expression

    items = [item.strip() for item in text.replace(";", ",").split(",")]
    if items and items[-1] == "" and len(items) > 1:
        items = items[:-1]
    if count is not None and len(items) > count + 10:  # far too many: say so before parsing them all
        raise UserError(f"{option} has {len(items):,} values; {what} needs {count}")
    values = []
    for k, item in enumerate(items, start=1):
        if not item:
            raise UserError(f"{option}: value {k} is empty (write the numbers separated by commas, e.g. 0.1,-0.2)")
        if len(item) > MAX_VALUE_TEXT:
            raise UserError(f"{option}: value {k} {quoted(item)} is too long (at most {MAX_VALUE_TEXT} characters: "
                            "a number or a constant such as pi/2)")
        try:
            value = float(parse_expression(item, {}))
        except ExpressionError as exc:
            if "unknown name" in str(exc) or "not a valid expression" in str(exc) or "not allowed" in str(exc):
                raise UserError(f"{option}: value {k} {quoted(item)} is not a number (nor a constant such as "
                                "pi/2)") from None
            raise UserError(f"{option}: value {k} {quoted(item)}: {exc}") from None
        except (TypeError, ValueError, ArithmeticError, RecursionError):
            raise UserError(f"{option}: value {k} {quoted(item)} is not a number (nor a constant such as pi/2)") \
                from None
        if not math.isfinite(value):
            raise UserError(f"{option}: value {k} {quoted(item)} is not finite")
        values.append(value)
    if count is not None and len(values) != count:
        raise UserError(f"{option} has {len(values)} value{'s' if len(values) != 1 else ''}; {what} needs {count}")
    return values


def check_seed(seed: int) -> None:
    """Refuse a ``--seed`` that numpy's generators do not take."""
    if not 0 <= seed <= MAX_SEED:
        raise UserError(f"--seed must be a whole number from 0 to 2**64 - 1, got {clip(seed, 30)}")


def warn_degrees(values, revolute, where: str, remedy: str = "add --deg for degrees") -> None:
    """One warning naming every revolute joint whose value is more than a full turn (it looks like degrees;
    angles are in rad): ``values`` (n,) or (K, n), ``revolute`` (n,) booleans; ``where`` the option or file."""
    values = np.atleast_2d(np.asarray(values, dtype=float))
    if not values.size or not np.asarray(revolute).any():
        return
    rows = np.abs(values).argmax(axis=0)
    worst = values[rows, np.arange(values.shape[1])]  # each joint's value of largest magnitude, with its sign
    joints = [k for k in range(values.shape[1]) if revolute[k] and abs(worst[k]) > 2 * np.pi + 1e-9]
    if not joints:
        return
    listed = ", ".join(f"joint {k + 1} = {worst[k]:.4g}" for k in joints[:6]) + (", ..." if len(joints) > 6 else "")
    turn = "is more than a full turn" if len(joints) == 1 else "are more than a full turn"
    warn(f"{where}: {listed} rad {turn}: degrees? (angles are in rad; {remedy})")


# ------------------------------------------------------------------------------------------------
# What changed on site: --gravity, --payload, --payload-com
# ------------------------------------------------------------------------------------------------

def add_site_options(p, several_gravities: bool = False) -> None:
    """``--gravity`` (one preset, or several for a comparison) and ``--payload`` / ``--payload-com``."""
    from spacedyn.model.gravity import GRAVITY_PRESETS

    names = ", ".join(GRAVITY_PRESETS)
    p.add_argument("--gravity", metavar="PRESET" + ("[,PRESET...]" if several_gravities else ""),
                   help=f"gravity preset ({names}), along the robot file's own gravity direction"
                        + ("; several separated by commas give one table" if several_gravities else ""))
    p.add_argument("--payload", metavar="KG", help="a payload [kg] fixed to the tool frame, replacing the file's")
    p.add_argument("--payload-com", dest="payload_com", metavar="X,Y,Z",
                   help="the payload's centre of mass in the tool frame [m], a point mass there (default: the "
                        "file's payload's centre of mass and inertia per kg, or the tool origin)")


def gravity_names(args, several: bool) -> list | None:
    """The presets of ``--gravity``, checked; None when the option is not given."""
    from spacedyn.model.gravity import GRAVITY_PRESETS

    if args.gravity is None:
        return None
    names = [g.strip().lower() for g in args.gravity.split(",") if g.strip()]
    if not names:
        raise UserError("--gravity: give a preset name, e.g. --gravity moon")
    if len(names) > 1 and not several:
        raise UserError("--gravity takes one preset here (check-task compares several)")
    for name in names:
        if name not in GRAVITY_PRESETS:
            raise UserError(f"--gravity: unknown preset {name[:60]!r}; use one of {', '.join(GRAVITY_PRESETS)}")
    if len(set(names)) != len(names):
        raise UserError("--gravity: a preset is named twice")
    return names


def payload_com(args) -> list | None:
    """``--payload-com`` as [x, y, z] [m] in the tool frame; None when not given."""
    if not args.payload_com:
        return None
    return numbers(args.payload_com, "--payload-com", 3, "the centre of mass [x, y, z]")


def customized(robot, args):
    """The robot with ``--payload`` / ``--payload-com`` applied (the gravity is applied by the caller).

    ``--payload KG`` alone keeps the centre of mass and the inertia per kg of the file's payload (a point
    mass at the tool origin if the file has none); with ``--payload-com`` it is a point mass there. One
    note on stderr says which."""
    if args.payload_com is not None and args.payload is None:
        raise UserError("--payload-com needs --payload (the payload's mass [kg])")
    if args.payload is None:
        return robot
    mass = numbers(args.payload, "--payload", 1, "the payload mass [kg]")[0]
    if mass < 0:
        raise UserError(f"--payload must be >= 0 kg, got {mass:g}")
    com = payload_com(args)
    own_com, own_shape = robot.payload_per_kg()
    where = lambda c: "[" + ", ".join(f"{x:.4g}" for x in np.asarray(c) + 0.0) + "] m"  # noqa: E731
    if com is not None:
        dropped = "; the file's payload inertia is not used" if own_shape.any() else ""
        note(f"--payload {mass:g} kg: a point mass at {where(com)} in the tool frame (--payload-com){dropped}")
        return _checked(lambda: robot.with_payload(mass, com=com))
    if robot.payload is None:
        note(f"--payload {mass:g} kg: a point mass at the tool origin (the file has no payload; give --payload-com "
             "for another centre of mass)")
    else:
        inertia = "its inertia per kg" if own_shape.any() else "a point mass, as the file's"
        note(f"--payload {mass:g} kg: the file's payload centre of mass {where(own_com)} in the tool frame and "
             f"{inertia} kept (--payload-com for another centre of mass)")
    return _checked(lambda: robot.with_payload_mass(mass))


def _checked(make):
    """``make()``, its warnings (a payload that looks wrong) one stderr line each."""
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = make()
    print_warnings(caught)
    return robot


def with_one_gravity(robot, names):
    """The robot under the first preset of ``names`` (from :func:`gravity_names`), or as it is for None."""
    return robot if not names else robot.with_gravity(names[0])

