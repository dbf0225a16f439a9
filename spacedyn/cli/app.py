"""The ``spacedyn`` command line: check a robot file, compute torques, derive the model, generate code.

    spacedyn check robots/panda.yaml
    spacedyn torques puma560 --q 0,-pi/4,pi/4,0,0,0 --qd 0.5,0,0,0,0,0
    spacedyn torques panda --trajectory motion.csv -o tau.csv --plot tau.png
    spacedyn derive planar_2r --latex
    spacedyn generate robots/panda.yaml --lang c -o build/panda

A mistake in the input (a robot file, a number, a count) is reported as one line on stderr
with exit code 1, never as a traceback. Work that takes more than a second says so on stderr.
"""

from __future__ import annotations

import argparse
import csv
import difflib
import errno
import io
import math
import os
import re
import stat
import sys
import threading
import time
import warnings
from pathlib import Path

import numpy as np

PROG = "spacedyn"
WRENCH = ("f_x", "f_y", "f_z", "n_x", "n_y", "n_z")
#: ``derive`` refuses robots with more joints than this unless --force (the Panda takes ~40 s and
#: its V alone expands to ~400,000 operations)
DERIVE_MAX_DOF = 6
DERIVE_MAX_OPS = 2000

# Limits, checked before the work they bound, so that every input gets an answer in bounded time and memory.
#: user text (a value, a cell, a column name) echoed in a message is cut to this many characters
ECHO_LIMIT = 60
#: a path in a message is shown whole up to this many characters, else its start and its end
PATH_ECHO_LIMIT = 160
#: longest single value of --q, --qd, --qdd, --f-ext or of a CSV cell [characters]
MAX_VALUE_TEXT = 200
#: most random states of ``check --states`` (1,000,000 take a few seconds for a 7-joint arm)
MAX_STATES = 1_000_000
#: largest ``check --seed``
MAX_SEED = 2**64 - 1
#: the M(q) check runs in batches of about this many bytes of mass matrices
CHECK_CHUNK_BYTES = 32 * 1024 * 1024
#: largest trajectory file [bytes]: 1,000,000 rows of a 7-joint arm at 17 significant digits are ~450 MB
TRAJECTORY_MAX_BYTES = 512 * 1024 * 1024
#: most values (data rows x columns) of a trajectory: 32 million doubles are 256 MB; 1,000,000 rows of a
#: 7-joint arm with t and the wrench are 28 million
TRAJECTORY_MAX_VALUES = 32_000_000
#: most columns of a trajectory (a 200-joint arm with t and the wrench needs 607)
MAX_TRAJECTORY_COLUMNS = 10_000
#: longest header line of a trajectory [characters]
MAX_HEADER_CHARS = 1024 * 1024
#: the rows are parsed in blocks of about this many characters
TRAJECTORY_BLOCK_CHARS = 4 * 1024 * 1024
#: tau is computed, and written, in batches of about this many values
TORQUE_CHUNK_VALUES = 2 * 1024 * 1024
CSV_WRITE_CHUNK_VALUES = 1024 * 1024
#: a plot of more rows draws the minimum and maximum of each joint over this many runs of rows
PLOT_BINS = 2000


class UserError(Exception):
    """A mistake on the command line or in an input file: printed as one line, exit code 1."""


# ------------------------------------------------------------------------------------------------
# Small helpers
# ------------------------------------------------------------------------------------------------

def clip(text, limit: int = ECHO_LIMIT) -> str:
    """``text`` cut to ``limit`` characters with an ellipsis (user text echoed in a message)."""
    text = str(text)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def quoted(text, limit: int = ECHO_LIMIT) -> str:
    """``repr(text)``, cut to ``limit`` characters with an ellipsis and the full length."""
    text = str(text)
    if len(text) <= limit:
        return repr(text)
    return f"{clip(text, limit)!r} ({len(text):,} characters)"


def shown_path(path) -> str:
    """A path for a message: whole up to PATH_ECHO_LIMIT characters, else its start and its end."""
    text = str(path)
    if len(text) <= PATH_ECHO_LIMIT:
        return text
    tail = PATH_ECHO_LIMIT // 3
    return f"{text[:PATH_ECHO_LIMIT - tail - 3]}...{text[-tail:]}"


def _clip_message(message: str) -> str:
    """The last guard before a message is printed: one line, no quoted text or word of unbounded length."""
    message = " ".join(str(message).split("\n"))
    message = re.sub(r"'([^'\n]{%d,})'" % (ECHO_LIMIT + 20,), lambda m: quoted(m.group(1)), message)
    message = re.sub(r"\S{%d,}" % (PATH_ECHO_LIMIT + 1,), lambda m: shown_path(m.group(0)), message)
    return message if len(message) <= 2000 else message[:1997] + "..."


def _relabel(exc: Exception, path) -> UserError:
    """An InputFileError/OutputFileError as a UserError, with a long path shortened."""
    text, label = str(exc), str(path)
    if text.startswith(label):
        text = shown_path(label) + text[len(label):]
    return UserError(text)


def _progress_delay() -> float:
    """SPACEDYN_PROGRESS_DELAY in seconds: 0 shows every step, inf never; anything invalid means 1."""
    text = os.environ.get("SPACEDYN_PROGRESS_DELAY")
    if text is None:
        return 1.0
    try:
        value = float(text)
    except ValueError:
        return 1.0
    return value if value >= 0 else 1.0  # NaN and negative values are invalid


class Progress:
    """Say on stderr what is running if it takes more than ``delay`` seconds, then how long it took.

    ``delay`` defaults to SPACEDYN_PROGRESS_DELAY (1 s): 0 shows every step, ``inf`` (or any delay
    beyond what a timer can wait) never shows one; NaN, a negative or unreadable value means 1 s.
    """

    def __init__(self, message: str, delay: float | None = None, stream=None):
        self.message = message
        if delay is None:  # SPACEDYN_PROGRESS_DELAY=0 shows every step (the tests use it)
            delay = _progress_delay()
        try:
            delay = float(delay)
        except (TypeError, ValueError):
            delay = 1.0
        self.delay = 1.0 if math.isnan(delay) or delay < 0 else delay
        self.stream = stream or sys.stderr
        self.shown = False
        self._lock = threading.Lock()
        self._timer = None
        self._active = False

    def _show(self):
        with self._lock:
            if self._active and not self.shown:
                self.shown = True
                try:
                    print(f"{PROG}: {self.message} ...", file=self.stream, flush=True)
                except (OSError, ValueError):  # stderr closed: nothing to say it on
                    pass

    def __enter__(self):
        self.start = time.perf_counter()
        self._active = True
        if self.delay <= 0:
            self._show()
        elif self.delay < min(threading.TIMEOUT_MAX, 1e7):  # inf (or ~4 months): never shown
            self._timer = threading.Timer(self.delay, self._show)
            self._timer.daemon = True
            self._timer.start()
        return self

    def __exit__(self, kind, value, tb):
        with self._lock:
            self._active = False
            if self._timer is not None:
                self._timer.cancel()
                self._timer = None
        if self.shown and kind is None:
            try:
                print(f"{PROG}: {self.message}: done in {time.perf_counter() - self.start:.1f} s",
                      file=self.stream, flush=True)
            except (OSError, ValueError):
                pass
        return False


def _robot_inputs(name) -> list:
    """The paths a robot argument may read: the path as given, and the shipped file of that name."""
    from spacedyn.model.load import ROBOTS_DIR

    paths = [str(name)]
    text = str(name)
    if text and "/" not in text and "\0" not in text and len(text) < 256:
        shipped = ROBOTS_DIR / f"{text}.yaml"
        if shipped.is_file():
            paths.append(str(shipped))
    return paths


def load(path: str, quiet_warnings: bool = False):
    """The robot, with the library's warnings as one stderr line each (or returned, for ``check``)."""
    from spacedyn.model.load import load_robot

    with Progress(f"reading the robot {clip(path)}"), warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        robot = load_robot(path)
    notes = [str(w.message) for w in caught if issubclass(w.category, UserWarning)]
    if not quiet_warnings:
        for note in notes:
            print(f"{PROG}: warning: {_clip_message(note)}", file=sys.stderr)
    return robot, notes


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


def _fmt(x: float, width: int = 0) -> str:
    text = f"{x + 0.0:.6g}"
    return text.rjust(width) if width else text


def _table(header, rows) -> str:
    widths = [max(len(str(r[k])) for r in [header] + rows) for k in range(len(header))]
    line = lambda cells: "  ".join(str(c).ljust(w) for c, w in zip(cells, widths)).rstrip()  # noqa: E731
    return "\n".join([line(header), line(["-" * w for w in widths])] + [line(r) for r in rows])


def _unit(robot, i: int) -> str:
    return "N m" if robot.joint_types[i] == "revolute" else "N"


def _value(robot, expr) -> float:
    return float(robot.evaluate(expr))


def _random_states(rng, revolute, count: int):
    """q uniform in [-pi, pi] (revolute) or [-0.5, 0.5] m (prismatic), (count, n)."""
    n = len(revolute)
    return np.where(revolute, rng.uniform(-np.pi, np.pi, (count, n)), rng.uniform(-0.5, 0.5, (count, n)))


def random_configurations(robot, count: int, seed: int = 0):
    """q uniform in [-pi, pi] (revolute) or [-0.5, 0.5] m (prismatic), (count, n)."""
    revolute = np.array([t == "revolute" for t in robot.joint_types])
    return _random_states(np.random.default_rng(seed), revolute, count)


def _base_origin(robot) -> np.ndarray:
    """The origin of frame {0} [m] where poses are given: the mount's position, or zero."""
    from spacedyn.algorithms.kinematics import frame_poses

    return np.asarray(frame_poses(robot, np.zeros(robot.dof))[0][:3, 3], dtype=float)


def _body_columns(robot, body, label: str, warns: list) -> tuple:
    """A link's or the payload's mass [kg], its table columns (mass, com [m], principal moments
    [kg m^2], triangle) and whether its moments satisfy the triangle inequality (a warning if not)."""
    mass = _value(robot, body.mass)
    com = [_value(robot, c) for c in body.com]
    tensor = np.array([[_value(robot, body.inertia[r, c]) for c in range(3)] for r in range(3)])
    a, b, c = moments = np.linalg.eigvalsh(tensor)
    ok = bool(c <= a + b + 1e-9 * max(1.0, float(np.abs(tensor).max())))
    if not ok:
        warns.append(f"{label}: principal moments {a:.4g}, {b:.4g}, {c:.4g} kg m^2 break the triangle "
                     "inequality (no real body has them; accepted as given)")
    return mass, [_fmt(mass), "[" + ", ".join(_fmt(x) for x in com) + "]", ", ".join(_fmt(m) for m in moments),
                  "ok" if ok else "BREAKS"], ok


def _check_chunk(n: int) -> int:
    """States per batch of the M(q) check: about CHECK_CHUNK_BYTES of mass matrices at a time."""
    return int(max(1, min(10_000, CHECK_CHUNK_BYTES // (8 * max(1, n) ** 2))))


# ------------------------------------------------------------------------------------------------
# spacedyn check
# ------------------------------------------------------------------------------------------------

def cmd_check(args) -> int:
    from spacedyn.algorithms.kinematics import forward_kinematics
    from spacedyn.numeric.fixed import mass_matrix

    if args.states < 1:
        raise UserError(f"--states must be at least 1, got {args.states}")
    if args.states > MAX_STATES:
        raise UserError(f"--states must be at most {MAX_STATES:,}, got {clip(f'{args.states:,}', 30)} "
                        "(a million random states already take seconds)")
    if not 0 <= args.seed <= MAX_SEED:
        raise UserError(f"--seed must be a whole number from 0 to 2**64 - 1, got {clip(args.seed, 30)}")
    robot, notes = load(args.robot, quiet_warnings=True)
    n = robot.dof
    print(f"{robot.origin}: {robot.name}" + (f" - {robot.description}" if robot.description else ""))
    with Progress(f"evaluating the {n} links of {robot.name}"):
        gravity = ", ".join(_fmt(_value(robot, g)) for g in robot.gravity)
        revolute = sum(t == "revolute" for t in robot.joint_types)
        params = ", ".join(f"{k} = {v:g}" for k, v in robot.parameters.items()) or "none"
        rows, failures, warns = [], [], []
        total = 0.0
        triangle_ok = True
        for i, link in enumerate(robot.links, start=1):
            mass, body, ok = _body_columns(robot, link, f"link {i}", warns)
            total += mass
            triangle_ok &= ok
            rows.append([str(i), link.joint, _fmt(_value(robot, link.a)), _fmt(_value(robot, link.alpha)),
                         _fmt(_value(robot, link.d)), _fmt(_value(robot, link.theta)), *body])
        if robot.tool is not None:
            t = robot.tool
            rows.append(["tool", "fixed", _fmt(_value(robot, t.a)), _fmt(_value(robot, t.alpha)),
                         _fmt(_value(robot, t.d)), _fmt(_value(robot, t.theta)), "", "", "", ""])
        payload_mass = 0.0
        if robot.payload is not None:
            payload_mass, body, ok = _body_columns(robot, robot.payload, "payload", warns)
            triangle_ok &= ok
            rows.append(["payload", "in {T}", "", "", "", "", *body])
    print(f"{n} joints ({revolute} revolute, {n - revolute} prismatic); gravity [{gravity}] m/s^2; "
          f"parameters: {params}\n")
    print(_table(["joint", "type", "a(i-1) [m]", "alpha(i-1) [rad]", "d(i) [m]", "theta(i) [rad]", "mass [kg]",
                  "com [m]", "principal moments [kg m^2]", "triangle"], rows))

    states = args.states
    is_revolute = np.array([t == "revolute" for t in robot.joint_types])
    rng = np.random.default_rng(args.seed)
    chunk = _check_chunk(n)
    reached, asym, smallest, largest, cond, worst_q = 0.0, 0.0, math.inf, 0.0, 0.0, None
    origin = _base_origin(robot)
    with Progress(f"checking M(q) at {states:,} random states"), np.errstate(all="ignore"):
        bound = sum(math.hypot(_value(robot, link.a), _value(robot, link.d)) for link in robot.links)
        if robot.tool is not None:
            bound += math.hypot(_value(robot, robot.tool.a), _value(robot, robot.tool.d))
        done = 0
        while done < states:  # in batches: memory grows with the batch, not with --states
            count = min(chunk, states - done)
            q = _random_states(rng, is_revolute, count)
            at_rest = np.where(is_revolute, q, 0.0)  # prismatic joints at 0
            tool = forward_kinematics(robot, at_rest)[:, :3, 3] - origin  # from {0}'s origin, mounted or not
            reached = max(reached, float(np.linalg.norm(tool, axis=1).max()))
            M = mass_matrix(robot, q)
            asym = max(asym, float(np.abs(M - np.swapaxes(M, 1, 2)).max()))
            eig = np.linalg.eigvalsh(M)
            del M
            low = eig[:, 0]
            k = int(np.argmin(low))
            if worst_q is None or low[k] < smallest:
                smallest, worst_q = float(low[k]), q[k].copy()
            largest = max(largest, float(np.abs(eig).max()))
            if cond < math.inf:
                cond = max(cond, float((eig[:, -1] / low).max())) if low.min() > 0 else math.inf
            done += count
    scale = max(1.0, largest)
    carried = f" and {_fmt(payload_mass)} kg of payload" if robot.payload is not None else ""
    print(f"\ntotal mass: {_fmt(total + payload_mass)} kg ({_fmt(total)} kg of links{carried})")
    base = getattr(robot, "base", None)
    if base is not None:
        print(f"base: free-floating spacecraft of {_fmt(_value(robot, base.mass))} kg (the checks below are of the "
              "arm on a base held at rest; see spacedyn.floating for the free-floating system)")
    mount = getattr(robot, "mount", None)
    if mount is not None:
        print(f"base: fixed, frame {{0}} mounted at xyz [{', '.join(_fmt(_value(robot, v)) for v in mount.xyz)}] m, "
              f"rpy [{', '.join(_fmt(_value(robot, v)) for v in mount.rpy)}] rad in the world frame (poses, the "
              "Jacobian and gravity in world axes)")
    prismatic = ", prismatic joints at q = 0" if revolute < n else ""
    print(f"reach: at most {_fmt(bound)} m from the base origin (the sum of the DH offsets |(a, d)|); "
          f"{_fmt(reached)} m the farthest tool position over {states} random states{prismatic}")

    print("\nphysical checks:")
    print("  [ok]   masses and friction >= 0, inertia tensors symmetric positive semi-definite (checked on loading)")
    if triangle_ok:
        bodies = "every link and the payload" if robot.payload is not None else "every link"
        print(f"  [ok]   triangle inequality of the principal moments of inertia, {bodies}")
    for w in warns:
        print(f"  [warn] triangle inequality: {w}")
    for note in notes:
        if "triangle inequality" not in note:
            print(f"  [warn] {note}")
    if smallest > 1e-12 * scale and asym <= 1e-9 * scale:
        print(f"  [ok]   M(q) symmetric positive definite at {states} random states (smallest eigenvalue "
              f"{smallest:.4g}, largest condition number {cond:.3g})")
    else:
        qtext = ", ".join(f"{x:.4g}" for x in worst_q)
        with np.errstate(all="ignore"):
            mode = np.linalg.eigh(mass_matrix(robot, worst_q))[1][:, 0]  # the motion that meets no inertia
        joint = int(np.argmax(np.abs(mode))) + 1 if np.isfinite(mode).all() else None
        who = f"joint {joint}" if joint is not None else "a joint"
        failures.append(f"M(q) is not positive definite: eigenvalue {smallest:.4g} at q = [{qtext}] ({who} moves "
                        "no mass or inertia: give the links it carries a mass or an inertia about its axis)")
        print(f"  [FAIL] {failures[-1]}")
    count = len(warns) + len([x for x in notes if "triangle inequality" not in x])
    if failures:
        print(f"\nresult: {len(failures)} check{'s' if len(failures) > 1 else ''} failed")
        print(f"{PROG}: {robot.origin}: {failures[0]}", file=sys.stderr)
        return 1
    print("\nresult: OK" + (f" ({count} warning{'s' if count > 1 else ''})" if count else ""))
    return 0


# ------------------------------------------------------------------------------------------------
# spacedyn torques
# ------------------------------------------------------------------------------------------------

def _csv_record(line: str, path, number: int) -> list:
    """One CSV record from one line, with the csv module's errors (NUL, a field over its size limit) as a
    UserError naming the line."""
    try:
        return next(csv.reader([line]), [])
    except csv.Error as exc:
        if "field larger than field limit" in str(exc):
            raise UserError(f"{shown_path(path)}, line {number}: a value is longer than "
                            f"{csv.field_size_limit():,} characters") from None
        raise UserError(f"{shown_path(path)}, line {number}: not valid CSV ({exc})") from None


def _blank(record) -> bool:
    return not any(cell.strip() for cell in record)


class _Layout:
    """The columns of a trajectory file: where each needed quantity is, checked against the robot."""

    def __init__(self, path, robot, names: list, header_line: int):
        n = robot.dof
        self.path, self.names = path, names
        where = f"{shown_path(path)}, line {header_line}"
        if len(names) > MAX_TRAJECTORY_COLUMNS:
            raise UserError(f"{where}: the header has {len(names):,} columns; at most {MAX_TRAJECTORY_COLUMNS:,} "
                            "are read")
        groups = {s: [f"{s}{i}" for i in range(1, n + 1)] for s in ("q", "qd", "qdd")}
        seen = set()
        for name in names:
            if name in seen:
                raise UserError(f"{where}: the column {quoted(name)} appears twice")
            seen.add(name)
        self.time_name = next((c for c in ("t", "time") if c in seen), None)
        # q is needed; qd and qdd are optional, each whole or not at all (from a spline of q then, over t)
        present = {s: [c for c in cols if c in seen] for s, cols in groups.items()}
        self.has = {s: len(present[s]) == n for s in groups}
        for stem in ("q", "qd", "qdd"):
            missing = [c for c in groups[stem] if c not in seen]
            if missing and (stem == "q" or present[stem]):
                listed = ", ".join(missing[:8]) + (f" and {len(missing) - 8} more" if len(missing) > 8 else "")
                raise UserError(f"{shown_path(path)}: missing column{'s' if len(missing) > 1 else ''} {listed} "
                                f"({clip(robot.name)} has {n} joints: the header needs q1..q{n}, and qd1..qd{n}, "
                                f"qdd1..qdd{n} all or none)")
        if not (self.has["qd"] and self.has["qdd"]) and self.time_name is None:
            raise UserError(f"{shown_path(path)}: without every rate and acceleration column the file needs a t "
                            "column [s]: the missing ones come from a smoothing spline of q over t")
        required = [c for stem in ("q", "qd", "qdd") if self.has[stem] for c in groups[stem]]
        wrench = [c for c in WRENCH if c in seen]
        if wrench and len(wrench) != 6:
            raise UserError(f"{shown_path(path)}: the wrench needs all six columns {', '.join(WRENCH)}; found only "
                            f"{', '.join(wrench)}")
        known = {c for cols in groups.values() for c in cols} | set(WRENCH) | {"t", "time"}
        ignored = [name for name in names if name not in known]
        for name in ignored[:5]:
            hint = difflib.get_close_matches(name, sorted(known), n=1) if len(name) <= 100 else []
            guess = f" (did you mean {hint[0]!r}?)" if hint else ""
            print(f"{PROG}: warning: {shown_path(path)}: column {quoted(name)} ignored{guess}", file=sys.stderr)
        if len(ignored) > 5:
            print(f"{PROG}: warning: {shown_path(path)}: {len(ignored) - 5:,} more unknown columns ignored",
                  file=sys.stderr)
        index = {name: k for k, name in enumerate(names)}
        used = required + (list(WRENCH) if wrench else []) + ([self.time_name] if self.time_name else [])
        self.used = used                                  # the table's columns, in this order
        self.order = np.array([index[name] for name in used])   # ... their positions in the file
        self.ignored = [index[name] for name in ignored]
        self.n, self.wrench = n, bool(wrench)


def _data_lines(text: str, start: int, first_line: int, size: int):
    """(number of the first line, lines) of the text after ``start``, about ``size`` characters at a time."""
    pos, line, end_text = start, first_line, len(text)
    while pos < end_text:
        end = text.rfind("\n", pos, pos + size) if pos + size < end_text else end_text
        if end < pos:  # a line longer than the block: up to its end
            end = text.find("\n", pos)
            end = end_text if end < 0 else end
        lines = text[pos:end].split("\n")
        if end == end_text and lines[-1] == "":  # the newline that ends the file ends the last line
            lines.pop()
        yield line, lines
        line += len(lines)
        pos = end + 1


def _parse_block_slowly(layout: _Layout, lines: list, first_line: int, out: np.ndarray) -> int:
    """Parse ``lines`` with the csv module and Python's float, checking every cell; fill ``out``; the row
    count. Raises the UserError of the first mistake, naming its line and column."""
    path, names, width = shown_path(layout.path), layout.names, len(layout.names)
    reader = csv.reader(lines)
    rows = 0
    order = layout.order.tolist()
    wanted = set(order)
    while True:
        number = first_line + reader.line_num  # the line this record starts on
        try:
            record = next(reader)
        except StopIteration:
            break
        except csv.Error as exc:
            if "field larger than field limit" in str(exc):
                raise UserError(f"{path}, line {number}: a value is longer than {csv.field_size_limit():,} "
                                "characters") from None
            raise UserError(f"{path}, line {number}: not valid CSV ({exc})") from None
        if first_line + reader.line_num - 1 > number:
            raise UserError(f'{path}, line {number}: a quote (") is not closed on its line')
        if _blank(record):
            continue
        if len(record) != width:
            raise UserError(f"{path}, line {number}: {len(record)} values for {width} columns")
        values = []
        for k, cell in enumerate(record):
            if k not in wanted:
                values.append(0.0)
                continue
            try:
                value = float(cell) if len(cell) <= MAX_VALUE_TEXT else None
            except ValueError:
                value = None
            if value is None:
                raise UserError(f"{path}, line {number}, column {clip(names[k])}: {quoted(cell.strip())} is not a "
                                "number")
            if not math.isfinite(value):
                raise UserError(f"{path}, line {number}, column {clip(names[k])}: {quoted(cell.strip())} is not "
                                "finite")
            values.append(value)
        if rows >= len(out):
            raise _TooManyRows()
        out[rows] = [values[k] for k in order]
        rows += 1
    return rows


class _TooManyRows(Exception):
    pass


def _parse_block(layout: _Layout, lines: list, first_line: int, out: np.ndarray) -> int:
    """Parse one block of data lines into ``out`` (rows, used columns): numpy's C parser, then the careful
    Python parser for the exact message when numpy stops or a value is not finite."""
    width = len(layout.names)
    converters = {k: (lambda _text: 0.0) for k in layout.ignored} or None
    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            block = np.loadtxt(lines, delimiter=",", dtype=float, comments=None, quotechar='"', ndmin=2,
                               converters=converters, encoding=None)
    except (ValueError, TypeError, IndexError, OverflowError, MemoryError):
        block = None
    if block is not None and block.shape[0] == 0:
        return _parse_block_slowly(layout, lines, first_line, out)  # blank lines only (or numpy skipped some)
    if block is not None and block.shape[1] == width and block.shape[0] <= len(out):
        used = block[:, layout.order]
        if np.isfinite(used).all():
            out[:len(used)] = used
            return len(used)
    if block is not None and block.shape[0] > len(out):
        raise _TooManyRows()
    return _parse_block_slowly(layout, lines, first_line, out)


def read_trajectory(path: str, robot):
    """(t or None, time column name or None, q, qd, qdd, f_ext or None) from a CSV file with a header row.

    Read with safeio (a regular file of at most TRAJECTORY_MAX_BYTES, UTF-8 with or without a BOM), the
    header checked, then the rows parsed in blocks by numpy into one table of at most
    TRAJECTORY_MAX_VALUES values (rows x columns); a block numpy refuses is parsed again cell by cell for
    a message naming the line and the column.
    """
    from spacedyn.core.safeio import InputFileError, read_text

    n = robot.dof
    label = shown_path(path)
    with Progress(f"reading {label}"):
        try:
            text = read_text(path, TRAJECTORY_MAX_BYTES, what="trajectory file", encoding="utf-8-sig")
        except InputFileError as exc:
            raise _relabel(exc, path) from None
    with Progress(f"parsing {label}"):
        if "\r" in text:
            text = text.replace("\r\n", "\n").replace("\r", "\n")
        pos, line, header = 0, 0, None
        while pos < len(text):  # the header: the first line that is not blank
            end = text.find("\n", pos)
            end = len(text) if end < 0 else end
            line += 1
            if end - pos > MAX_HEADER_CHARS:
                raise UserError(f"{label}, line {line}: the header is longer than {MAX_HEADER_CHARS:,} characters")
            record = _csv_record(text[pos:end], path, line)
            pos = end + 1
            if not _blank(record):
                header = record
                break
        if header is None:
            raise UserError(f"{label}: the file is empty; expected a header row q1..q{n}, qd1..qd{n}, qdd1..qdd{n}")
        layout = _Layout(path, robot, [h.strip() for h in header], line)
        width = len(layout.names)
        max_rows = max(1, TRAJECTORY_MAX_VALUES // width)
        upper = min(text.count("\n", pos) + 1, max_rows + 1)
        table = np.empty((upper, len(layout.used)))
        rows = 0
        try:
            for first, lines in _data_lines(text, pos, line + 1, TRAJECTORY_BLOCK_CHARS):
                rows += _parse_block(layout, lines, first, table[rows:max_rows])
        except _TooManyRows:
            raise UserError(f"{label}: more than {max_rows:,} data rows of {width} columns; at most "
                            f"{TRAJECTORY_MAX_VALUES:,} values (rows x columns) are read: split the file") from None
        del text
        if not rows:
            raise UserError(f"{label}: no data rows after the header")
        table = table[:rows]
    columns, k = {}, 0
    for stem in ("q", "qd", "qdd"):
        if layout.has[stem]:
            columns[stem], k = table[:, k:k + n], k + n
    f_ext = table[:, k:k + 6] if layout.wrench else None
    t = table[:, -1] if layout.time_name else None
    q, qd, qdd = columns["q"], columns.get("qd"), columns.get("qdd")
    if qd is None or qdd is None:
        from spacedyn.applications.trajectory import from_samples

        with Progress(f"rates and accelerations of {label} from a smoothing spline of q"):
            try:
                motion = from_samples(t, q, qd=qd, qdd=qdd)
            except ValueError as exc:
                raise UserError(f"{label}: {_clip_message(exc)}") from None
        print(f"{PROG}: note: {label}: {motion.description}", file=sys.stderr)
        qd, qdd = np.array(motion.qd), np.array(motion.qdd)
    return t, layout.time_name, q, qd, qdd, f_ext


def _check_ancestors(folder: Path, text: str):
    """Refuse an output whose folder (or a folder above it) exists but is a file."""
    try:
        while not os.path.lexists(folder) and folder != folder.parent:
            folder = folder.parent
        blocked = os.path.lexists(folder) and not folder.is_dir()
    except (OSError, ValueError):
        return
    if blocked:
        raise UserError(f"{shown_path(text)}: cannot write there: {shown_path(folder)} is not a folder")


def _check_destination(path, inputs, option: str):
    """Refuse, before any work, an output that is an input, a folder, a special file, or that ends with '/'."""
    from spacedyn.core.safeio import OutputFileError, check_output

    text = str(path)
    if not text:
        raise UserError(f"{option}: the path is empty")
    if text.endswith(("/", os.sep)):
        raise UserError(f"{option} {shown_path(text)}: ends with '/' (a folder); give a file name")
    if "\0" in text:
        raise UserError(f"{option} {quoted(text)}: a path cannot contain a NUL character")
    try:
        checked = check_output(path, [p for p in inputs if p])
    except OutputFileError as exc:
        raise _relabel(exc, path) from None
    except (OSError, ValueError) as exc:
        raise UserError(f"{shown_path(text)}: cannot write the file ({getattr(exc, 'strerror', None) or exc})") \
            from None
    _check_ancestors(checked.parent, text)
    try:
        info = os.stat(checked)
    except OSError:
        return checked
    if not stat.S_ISREG(info.st_mode):
        raise UserError(f"{shown_path(text)}: exists and is not a regular file (a device, a pipe or a socket); "
                        "give the path of a file" + (" (or '-o -' for standard output)" if option == "-o" else ""))
    return checked


def _plot_format(path) -> str:
    """The image format of ``--plot PATH`` from its extension, checked before any work."""
    try:
        from matplotlib.backend_bases import FigureCanvasBase
    except ImportError:
        raise UserError("--plot needs matplotlib (pip install matplotlib)") from None
    formats = sorted(FigureCanvasBase.get_supported_filetypes())
    suffix = Path(str(path)).suffix.lower().lstrip(".")
    if suffix not in formats:
        what = f"the extension {quoted('.' + suffix)} is not an image format matplotlib writes" if suffix else \
            "the file name has no extension to give the image format"
        raise UserError(f"--plot {shown_path(path)}: {what}; use one of {', '.join(formats)} (e.g. tau.png)")
    return suffix


def write_csv(path, header, table, inputs=()):
    """Write the rows of ``table`` as CSV (``%.12g``) to ``path``, atomically, or to stdout for None or '-'."""
    from spacedyn.core.safeio import OutputFileError, write_atomic

    table = np.asarray(table, dtype=float)
    if table.ndim == 1:
        table = table[None, :]
    to_stdout = path is None or path == "-"
    where = "standard output" if to_stdout else shown_path(path)
    step = max(1, CSV_WRITE_CHUNK_VALUES // max(1, table.shape[1]))
    with Progress(f"writing {len(table):,} rows to {where}"):
        head = ",".join(header) + "\n"
        chunks = []
        if to_stdout:
            sys.stdout.write(head)
        else:
            chunks.append(head.encode())
        for start in range(0, len(table), step):
            buffer = io.BytesIO()
            np.savetxt(buffer, table[start:start + step], fmt="%.12g", delimiter=",")
            if to_stdout:
                sys.stdout.write(buffer.getvalue().decode())
            else:
                chunks.append(buffer.getvalue())
        if to_stdout:
            sys.stdout.flush()
            return None
        data = b"".join(chunks)
        del chunks
        try:
            return write_atomic(path, data, inputs=[p for p in inputs if p])
        except OutputFileError as exc:
            raise _relabel(exc, path) from None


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
    from spacedyn.core.safeio import OutputFileError, write_atomic

    image_format = image_format or _plot_format(path)
    with Progress(f"drawing the plot of {len(tau):,} rows"):
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        from spacedyn.applications.plotting import plot_torques

        units = set(_unit(robot, i) for i in range(robot.dof))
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
        try:
            return write_atomic(path, buffer.getvalue(), inputs=[p for p in inputs if p])
        except OutputFileError as exc:
            raise _relabel(exc, path) from None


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


def cmd_torques(args) -> int:
    from spacedyn.algorithms.kinematics import jacobian
    from spacedyn.numeric.fixed import (
        coriolis_centrifugal,
        friction_torques,
        gravity_torques,
        inverse_dynamics,
        mass_matrix,
    )

    inputs = _robot_inputs(args.robot)
    if args.trajectory is not None:
        if not args.trajectory:
            raise UserError("--trajectory: the path is empty")
        given = [o for o, v in (("--q", args.q), ("--qd", args.qd), ("--qdd", args.qdd), ("--f-ext", args.f_ext))
                 if v is not None]
        if given:
            raise UserError(f"give either --trajectory or {', '.join(given)}, not both")
        inputs.append(args.trajectory)
        output = args.output if args.output not in (None, "-") else None
        if output is not None:
            _check_destination(output, inputs, "-o")
        image_format = None
        if args.plot is not None:
            if args.plot == "-":
                raise UserError("--plot needs a file name (an image is not written to standard output)")
            image_format = _plot_format(args.plot)
            _check_destination(args.plot, inputs + ([output] if output else []), "--plot")
            if output is not None and (os.path.abspath(args.plot) == os.path.abspath(output)):
                raise UserError(f"--plot {shown_path(args.plot)} is also the -o output; give two different files")
    elif args.plot is not None:
        raise UserError("--plot needs --trajectory (a plot of one state is a bar, not a curve)")
    elif args.output not in (None, "-"):
        _check_destination(args.output, inputs, "-o")

    from spacedyn.cli import task as cli_task

    gravity = cli_task.gravity_names(args, several=False)
    robot, _ = load(args.robot)
    robot = cli_task.with_one_gravity(cli_task.customized(robot, args), gravity)
    n = robot.dof
    if robot.base is not None:
        print(f"{PROG}: note: {robot.name} has a free-floating base: these are the joint torques with the "
              "spacecraft held at rest; for the spacecraft moving too use spacedyn.floating "
              "(floating_inverse_dynamics, prescribed_joint_motion)", file=sys.stderr)
    if args.trajectory is not None:
        t, time_name, q, qd, qdd, f_ext = read_trajectory(args.trajectory, robot)
        with Progress(f"computing tau at {len(q):,} states ({robot.name}, {n} joints)"):
            try:
                tau = _trajectory_torques(robot, q, qd, qdd, f_ext)
            except UserError as exc:
                raise UserError(f"{shown_path(args.trajectory)}: {exc}") from None
        del q, qd, qdd, f_ext
        header = ([time_name] if t is not None else []) + [f"tau{i}" for i in range(1, n + 1)]
        rows = np.column_stack(([t] if t is not None else []) + [tau])
        write_csv(output, header, rows, inputs)
        if output is not None:
            print(f"{PROG}: wrote {len(rows):,} row{'s' if len(rows) != 1 else ''} of tau to {shown_path(output)}",
                  file=sys.stderr)
        del rows
        if args.plot is not None:
            x = t if t is not None else np.arange(len(tau))
            written = plot_torques_png(args.plot, x, f"{time_name} [s]" if t is not None else "sample", tau, robot,
                                       inputs=inputs + ([output] if output else []), image_format=image_format)
            print(f"{PROG}: wrote the plot to {shown_path(written)}", file=sys.stderr)
        return 0

    if args.q is None:
        raise UserError(f"give the joint positions with --q (comma-separated, {n} values) or a --trajectory file")
    what = f"{clip(robot.name)} ({n} joints)"
    q = np.array(numbers(args.q, "--q", n, what))
    qd = np.array(numbers(args.qd, "--qd", n, what)) if args.qd is not None else np.zeros(n)
    qdd = np.array(numbers(args.qdd, "--qdd", n, what)) if args.qdd is not None else np.zeros(n)
    f_ext = np.array(numbers(args.f_ext, "--f-ext", 6, "the wrench [fx, fy, fz, mx, my, mz]")) \
        if args.f_ext is not None else None
    revolute = np.array([t == "revolute" for t in robot.joint_types])
    if args.deg:
        q, qd, qdd = (np.where(revolute, np.radians(x), x) for x in (q, qd, qdd))
    else:
        cli_task.warn_degrees(q, revolute, "--q")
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
    vec = lambda x: "[" + ", ".join(_fmt(v) for v in x) + "]"  # noqa: E731
    scale = 1e-12 * max(1.0, float(np.abs(tau).max()))
    clean = lambda x: _fmt(0.0 if abs(x) < scale else x)  # noqa: E731  (round-off of exact zeros)
    print(f"{robot.name}: q = {vec(q)}, qd = {vec(qd)}, qdd = {vec(qdd)}, "
          f"f_ext = {vec(f_ext) if f_ext is not None else 'none'}")
    print("(SI units: rad, rad/s, rad/s^2 for revolute joints, m, m/s, m/s^2 for prismatic ones)\n")
    header = ["joint", "tau"] + list(parts) + ["unit"]
    rows = [[str(i + 1), clean(tau[i])] + [clean(v[i]) for v in parts.values()] + [_unit(robot, i)]
            for i in range(n)]
    print(_table(header, rows))
    print("\ntau = " + " + ".join(parts))
    return 0


# ------------------------------------------------------------------------------------------------
# spacedyn derive
# ------------------------------------------------------------------------------------------------

def cmd_derive(args) -> int:
    import sympy as sp

    from spacedyn.algorithms.symbolic import derive

    if args.max_ops < 0:
        raise UserError(f"--max-ops must be at least 0, got {clip(args.max_ops, 30)}")
    robot, _ = load(args.robot)
    n = robot.dof
    if n > DERIVE_MAX_DOF and not args.force:
        raise UserError(
            f"{robot.name} has {n} joints: its closed-form M, V, G expand to hundreds of thousands of operations "
            f"(the Panda's V alone ~400,000; deriving takes about a minute), far too large to read. Use "
            f"'{PROG} generate' for compact code, or --force to derive and print anyway")
    with Progress(f"deriving the closed-form model of {robot.name}"):
        model = derive(robot, fold=args.fold)
    terms = {"M": model.M, "V": model.V, "G": model.G}
    if any(x != 0 for x in model.F):
        terms["F"] = model.F
    entries = {name: _derive_entries(name, matrix) for name, matrix in terms.items()}
    sizes = {name: [sp.count_ops(expr) for _, _, expr in rows] for name, rows in entries.items()}
    joint_names = {s.name for s in (*model.q, *model.qd, *model.qdd)}
    symbols = sorted({s.name for m in terms.values() for s in m.free_symbols} - joint_names)
    kept = "parameters folded in" if args.fold or not symbols else f"parameters as symbols: {', '.join(symbols)}"
    print(f"{robot.name}: tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext; joint variables q1..q{n}, "
          f"qd1..qd{n}, qdd1..qdd{n}; {kept}")
    too_big = [] if args.force else [name for name in terms if sum(sizes[name]) > args.max_ops]
    if too_big:
        names = ", ".join(too_big)
        each = " each" if len(too_big) > 1 else ""
        print(f"\n{names}: too large to print (over --max-ops {args.max_ops} operations{each}):\n")
        rows = []
        for name in too_big:
            counts = sizes[name]
            largest = int(np.argmax(counts))
            matrix = terms[name]
            shown = f"{matrix.rows} x {matrix.cols}" + (", upper triangle" if name == "M" else "")
            rows.append([name, shown, str(sum(counts)), f"{entries[name][largest][0]}: {counts[largest]}"])
        print(_table(["term", "shape", "operations", "largest entry"], rows))
        print(f"\nuse --force to print them anyway, or '{PROG} generate {args.robot} --lang c -o DIR' for "
              "compact code (shared subexpressions)")
    for name in terms:
        if name in too_big:
            continue
        print()
        if name == "M":
            print("M is symmetric (M[j,i] = M[i,j]): its upper triangle, row by row")
        for label, latex_label, expr in entries[name]:
            if args.latex:
                print(f"{latex_label} = {model.latex(expr)}")
            else:
                print(f"{label} = {sp.sstr(expr)}")
    return 0


def _derive_entries(name, matrix) -> list:
    """(text label, LaTeX label, entry) of each entry ``derive`` prints: the upper triangle of the
    symmetric M, every entry of a vector; indices count from 1."""
    if matrix.cols == 1:
        return [(f"{name}[{i + 1}]", f"{name}_{{{i + 1}}}", matrix[i, 0]) for i in range(matrix.rows)]
    return [(f"{name}[{i + 1},{j + 1}]", f"{name}_{{{i + 1},{j + 1}}}", matrix[i, j])
            for i in range(matrix.rows) for j in range(i, matrix.cols)]


# ------------------------------------------------------------------------------------------------
# spacedyn generate
# ------------------------------------------------------------------------------------------------

def cmd_generate(args) -> int:
    from spacedyn.backends.codegen import generate
    from spacedyn.core.safeio import OutputFileError

    text = str(args.output)
    if not text:
        raise UserError("-o: the path is empty (give the output folder)")
    if "\0" in text:
        raise UserError(f"-o {quoted(text)}: a path cannot contain a NUL character")
    _check_ancestors(Path(text).parent, text)
    robot, _ = load(args.robot)
    parameters = None
    if args.parameters:
        parameters = True if args.parameters.strip().lower() == "all" else \
            [p for p in re.split(r"[,\s]+", args.parameters) if p]
    with Progress(f"generating {args.lang} code for {robot.name}"):
        code = generate(robot, args.lang, parameters=parameters or False, prefix=args.prefix,
                        regressor=args.regressor)
    with Progress(f"writing {shown_path(args.output)}"):
        try:  # the generated files never replace the robot file they come from
            paths = code.write(args.output, inputs=_robot_inputs(args.robot))
        except OutputFileError as exc:
            raise _relabel(exc, args.output) from None
        except (FileExistsError, NotADirectoryError) as exc:
            if exc.errno is not None:  # from the system (not the generator's own refusal): name the reason
                raise UserError(f"{shown_path(args.output)}: cannot write ({exc.strerror or exc})") from None
            raise UserError(str(exc)) from None
        except OSError as exc:
            raise UserError(f"{shown_path(args.output)}: cannot write ({exc.strerror or exc})") from None
    ops = code.operations
    kept = code.program.parameters
    print(f"{robot.name}: {args.lang} code in {shown_path(args.output)}"
          + (f"; parameters kept as inputs: {', '.join(kept)}" if kept else "; every parameter folded in"))
    for path in paths:
        print(f"  {shown_path(path)}  ({len(code.files[path.name].splitlines())} lines)")
    print("operations after sharing and folding: " + ", ".join(
        f"{'tau with f_ext' if k == 'tau_f' else k} {v}" for k, v in ops.items()))
    return 0


# ------------------------------------------------------------------------------------------------
# The parser
# ------------------------------------------------------------------------------------------------

class _Parser(argparse.ArgumentParser):
    """argparse, with a usage mistake reported as one line and exit code 1."""

    def error(self, message):
        raise UserError(f"{_clip_message(message)} (see '{self.prog} --help')")


_FORMATTER = argparse.RawDescriptionHelpFormatter
_ROBOT_HELP = "robot file (YAML), or the name of a shipped robot (e.g. puma560)"


def build_parser() -> argparse.ArgumentParser:
    from spacedyn.cli import task as cli_task
    from spacedyn.core.version import __version__
    from spacedyn.model.load import shipped_robots

    parser = _Parser(prog=PROG, formatter_class=_FORMATTER,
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

    p = sub.add_parser("check", formatter_class=_FORMATTER, help="validate a robot file and check its physics",
                       description="Validate a robot file, print its joints, masses, total mass and reach, and "
                                   "check its physics: the triangle inequality of every link's principal moments "
                                   "of inertia and M(q) symmetric positive definite at random states. Exit code "
                                   "0 when every check passes (warnings allowed), 1 otherwise.",
                       epilog="examples:\n  spacedyn check robots/panda.yaml\n  spacedyn check puma560 --states 5000")
    p.add_argument("robot", help=_ROBOT_HELP)
    p.add_argument("--states", type=int, default=1000, help="random states for the M(q) check (default 1000)")
    p.add_argument("--seed", type=int, default=0, help="seed of the random states (default 0)")
    p.set_defaults(handler=cmd_check)

    p = sub.add_parser("torques", formatter_class=_FORMATTER, help="joint torques for one state or a trajectory",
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
    p.add_argument("robot", help=_ROBOT_HELP)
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
    cli_task.add_site_options(p)
    p.set_defaults(handler=cmd_torques)

    p = sub.add_parser("derive", formatter_class=_FORMATTER, help="print the closed-form M, V, G",
                       description="Derive and print the closed-form mass matrix M(q), centrifugal/Coriolis "
                                   "torques V(q, qd) and gravity torques G(q) (and F(qd) when the robot has "
                                   "friction), one entry a line (M[1,1] = ..., the upper triangle of the "
                                   "symmetric M; V[1] = ..., G[1] = ...), every named parameter a symbol "
                                   "(a gravity preset's g too) and the file's decimals as exact fractions "
                                   "(0.4 is 2/5). Size guard: robots with more than "
                                   f"{DERIVE_MAX_DOF} joints are refused, and a term (M, V, G or F) of more than "
                                   "--max-ops operations is summarised while the others are printed, unless "
                                   "--force.",
                       epilog="examples:\n  spacedyn derive planar_2r\n  spacedyn derive planar_2r --latex\n"
                              "  spacedyn derive puma560 --fold --force > puma560_model.txt")
    p.add_argument("robot", help=_ROBOT_HELP)
    p.add_argument("--latex", action="store_true", help="print LaTeX instead of text (M_{1,1} = ...)")
    p.add_argument("--fold", action="store_true", help="substitute the parameters' values")
    p.add_argument("--force", action="store_true", help="derive and print whatever the size")
    p.add_argument("--max-ops", type=int, default=DERIVE_MAX_OPS,
                   help="summarise a term (M, V, G or F) of more than this many operations instead of printing it "
                        f"(default {DERIVE_MAX_OPS})")
    p.set_defaults(handler=cmd_derive)

    p = sub.add_parser("generate", formatter_class=_FORMATTER, help="write dynamics functions in Python, C or Octave",
                       description="Generate tau(q, qd, qdd[, f_ext]), M(q), V(q, qd), G(q), F(qd), the tool pose "
                                   "and the Jacobian as Python (numpy), C99 (a header and a source, libm only) or "
                                   "MATLAB/Octave (.m files) into a folder. The files are written to a temporary "
                                   "folder and moved in, so an error never leaves half-written output; files "
                                   "that spacedyn did not generate are never overwritten.",
                       epilog="examples:\n"
                              "  spacedyn generate robots/panda.yaml --lang c -o build/panda\n"
                              "  spacedyn generate planar_2r --lang octave -o matlab/ --parameters m2,L2\n"
                              "  spacedyn generate puma560 --lang python -o src/ --prefix puma")
    p.add_argument("robot", help=_ROBOT_HELP)
    p.add_argument("--lang", required=True, choices=("python", "c", "octave"), help="language")
    p.add_argument("-o", "--output", required=True, metavar="DIR", help="output folder (created if missing)")
    p.add_argument("--parameters", metavar="NAMES", help="named parameters to keep as function inputs: "
                                                         "comma-separated names, or 'all' (default: fold every "
                                                         "value in)")
    p.add_argument("--prefix", help="name of the functions and files (default: the robot's name)")
    p.add_argument("--regressor", action="store_true",
                   help="also write Y(q, qd, qdd), the dynamic regressor: tau - F = Y pi (n x 10n; pi per link "
                        "XX XY XZ YY YZ ZZ MX MY MZ M, inertia about the link frame origin)")
    p.set_defaults(handler=cmd_generate)
    cli_task.register(sub, _FORMATTER, _ROBOT_HELP)
    from spacedyn.cli import urdf as cli_urdf

    cli_urdf.register(sub, _FORMATTER, _ROBOT_HELP)

    from spacedyn.cli import identify as cli_identify

    cli_identify.register(sub, _FORMATTER, _ROBOT_HELP)
    return parser


_VALUE_OPTIONS = ("--q", "--qd", "--qdd", "--f-ext")


def _join_negative_values(argv: list) -> list:
    """``--q -0.5,1`` -> ``--q=-0.5,1``: argparse would take a value starting with '-' for an option."""
    out, k = [], 0
    while k < len(argv):
        arg = argv[k]
        if arg in _VALUE_OPTIONS and k + 1 < len(argv) and argv[k + 1].startswith("-") and \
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
    2 an internal error, reported in one line; SPACEDYN_DEBUG=1 shows its traceback)."""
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
        args = parser.parse_args(_join_negative_values(argv))
        if getattr(args, "handler", None) is None:
            parser.print_help(sys.stderr)
            print(f"\n{PROG}: error: give a command (check, torques, derive, generate, check-task, max-payload, "
                  "import-urdf, export-urdf, excitation or identify)", file=sys.stderr)
            return 1
        code = args.handler(args)
        sys.stdout.flush()
        return code
    except (RobotFileError, UserError, CodegenError, InputFileError, OutputFileError) as exc:
        print(f"{PROG}: {_clip_message(exc)}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:
        print(f"{PROG}: interrupted", file=sys.stderr)
        return 130
    except OSError as exc:
        if exc.errno in (errno.EPIPE, errno.ENOSPC, errno.EIO, errno.EBADF, errno.EDQUOT, errno.EFBIG):
            return _stdout_failed(exc)
        if os.environ.get("SPACEDYN_DEBUG"):
            raise
        print(f"{PROG}: {_clip_message(exc)}", file=sys.stderr)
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
        print(f"{PROG}: internal error: {type(exc).__name__}: {_clip_message(exc)} (please report it; "
              "SPACEDYN_DEBUG=1 shows the traceback)", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
