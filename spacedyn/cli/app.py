"""The ``spacedyn`` command line: the parser, which registers every command, and :func:`main`.

    spacedyn check robots/panda.yaml
    spacedyn torques puma560 --q 0,-pi/4,pi/4,0,0,0 --qd 0.5,0,0,0,0,0
    spacedyn torques panda --trajectory motion.csv -o tau.csv --plot tau.png
    spacedyn derive planar_2r --latex
    spacedyn generate robots/panda.yaml --lang c -o build/panda

A mistake in the input (a robot file, a number, a count) is reported as one line on stderr
with exit code 1, never as a traceback. Work that takes more than a second says so on stderr.

The commands live one group a module (:mod:`~spacedyn.cli.check`, :mod:`~spacedyn.cli.torques`,
:mod:`~spacedyn.cli.closed_form`, :mod:`~spacedyn.cli.task`, :mod:`~spacedyn.cli.urdf`,
:mod:`~spacedyn.cli.identify`), each with a ``register(subparsers)``; they share
:mod:`~spacedyn.cli.output`, :mod:`~spacedyn.cli.options`, :mod:`~spacedyn.cli.files` and
:mod:`~spacedyn.cli.motion_csv`, which import no command.
"""

from __future__ import annotations

import argparse
import errno
import os
import re
import sys

from spacedyn.cli import check, closed_form, designer_app, identify, retime, task, torques, urdf
from spacedyn.cli.options import FORMATTER
from spacedyn.cli.output import PROG, UserError, clip_message

#: the command groups, in the order ``spacedyn --help`` lists their commands
COMMANDS = (check, torques, closed_form, task, retime, urdf, identify, designer_app)
#: the options whose value may start with '-' (a negative number)
VALUE_OPTIONS = ("--q", "--qd", "--qdd", "--f-ext")


class _Parser(argparse.ArgumentParser):
    """argparse, with a usage mistake reported as one line and exit code 1."""

    def error(self, message):
        """Raise the usage mistake as a UserError (one line, exit code 1) instead of exiting with 2."""
        raise UserError(f"{clip_message(message)} (see '{self.prog} --help')")


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``spacedyn``, with every command's subparser."""
    from spacedyn.core.version import __version__
    from spacedyn.model.load import shipped_robots

    parser = _Parser(prog=PROG, formatter_class=FORMATTER,
                     description="Dynamics of serial robot arms from modified-DH robot files.",
                     epilog="examples:\n"
                            "  spacedyn check robots/panda.yaml\n"
                            "  spacedyn torques puma560 --q 0,-pi/4,pi/4,0,0,0\n"
                            "  spacedyn derive planar_2r\n"
                            "  spacedyn generate robots/panda.yaml --lang c -o build/panda\n\n"
                            f"shipped robots: {', '.join(shipped_robots())}\n"
                            "run 'spacedyn COMMAND --help' for each command's options.")
    parser.add_argument("--version", action="version", version=f"{PROG} {__version__}")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    for group in COMMANDS:
        group.register(sub)
    return parser


def join_negative_values(argv: list) -> list:
    """``--q -0.5,1`` -> ``--q=-0.5,1``: argparse would take a value starting with '-' for an option."""
    out, k = [], 0
    while k < len(argv):
        arg = argv[k]
        if arg in VALUE_OPTIONS and k + 1 < len(argv) and argv[k + 1].startswith("-") and \
                re.match(r"^-[\d.(pPeE]", argv[k + 1]):
            out.append(f"{arg}={argv[k + 1]}")
            k += 2
            continue
        out.append(arg)
        k += 1
    return out


def _stdout_failed(exc: OSError) -> int:
    """Standard output cannot be written (a full disk, a closed pipe): say so once, and stop writing to it."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass
    if isinstance(exc, BrokenPipeError):  # e.g. spacedyn derive ... | head
        return 0
    print(f"{PROG}: cannot write to standard output ({exc.strerror or exc})", file=sys.stderr)
    return 1


def main(argv=None) -> int:
    """Run the command line; returns the exit code (0 success, 1 a user mistake or a failed check,
    2 an internal error, 3 check-task's infeasible task, 4 identify's estimate that is not physical, reported in one line; SPACEDYN_DEBUG=1 shows its traceback)."""
    from spacedyn.backends.codegen.program import CodegenError
    from spacedyn.core.errors import RobotFileError
    from spacedyn.core.safeio import InputFileError, OutputFileError

    argv = list(sys.argv[1:] if argv is None else argv)
    for stream in (sys.stdout, sys.stderr):  # a path or a value in bytes that are not UTF-8 must not crash a print
        try:
            stream.reconfigure(errors="backslashreplace")
        except (AttributeError, ValueError, OSError):
            pass
    try:
        parser = build_parser()
        args = parser.parse_args(join_negative_values(argv))
        if getattr(args, "handler", None) is None:
            parser.print_help(sys.stderr)
            print(f"\n{PROG}: error: give a command (check, torques, derive, generate, check-task, max-payload, "
                  "import-urdf, export-urdf, excitation, identify, retime or app)", file=sys.stderr)
            return 1
        code = args.handler(args)
        sys.stdout.flush()
        return code
    except (RobotFileError, UserError, CodegenError, InputFileError, OutputFileError) as exc:
        print(f"{PROG}: {clip_message(exc)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        if exc.errno in (errno.EPIPE, errno.ENOSPC, errno.EIO, errno.EBADF, errno.EDQUOT, errno.EFBIG):
            return _stdout_failed(exc)
        if os.environ.get("SPACEDYN_DEBUG"):
            raise
        print(f"{PROG}: {clip_message(exc)}", file=sys.stderr)
        return 1
    except MemoryError:
        print(f"{PROG}: out of memory (the input is too large for this machine)", file=sys.stderr)
        return 1
    except RecursionError:
        print(f"{PROG}: the input is nested too deeply", file=sys.stderr)
        return 1
    except Exception as exc:  # noqa: BLE001 - a bug: still one line, with the way to see the traceback
        if os.environ.get("SPACEDYN_DEBUG"):
            raise
        print(f"{PROG}: internal error: {type(exc).__name__}: {clip_message(exc)} (please report it; "
              "SPACEDYN_DEBUG=1 shows the traceback)", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
