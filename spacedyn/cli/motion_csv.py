"""The one reader of motion CSV files: ``torques --trajectory``, ``check-task`` / ``max-payload --trajectory``
and ``identify --log`` read their files here, with one set of rules and one set of messages.

The rules:

- the file is a regular file of at most TRAJECTORY_MAX_BYTES, UTF-8 with or without a BOM, with LF, CRLF
  or CR line ends; cells may be quoted, but a quote closes on its line;
- the first line that is not blank is the header: at most MAX_HEADER_CHARS characters and
  MAX_TRAJECTORY_COLUMNS columns, each name once (surrounding spaces ignored);
- q1..qn are required; qd1..qdn and qdd1..qddn each all or none; tau1..taun required for a log of measured
  torques (``identify``), unknown columns otherwise; the wrench f_x, f_y, f_z, n_x, n_y, n_z all six or
  none; a time column t [s], required when a rate or an acceleration column is missing (the
  command computes them from q over t); any other column is ignored with a warning (and a close match);
- SI units: rad, rad/s, rad/s^2 for revolute joints, m, m/s, m/s^2 for prismatic ones, N m or N, N and
  N m for the wrench; there is no degree option for a file, and a revolute position above a full turn
  gets a warning ("degrees?");
- blank lines (or lines of empty cells) are skipped; every other row has one value per column, each a
  finite number of at most MAX_VALUE_TEXT characters; at most TRAJECTORY_MAX_VALUES values (rows x
  columns) and at least one row.

The rows are parsed in blocks by numpy's C parser; a block it refuses is parsed again cell by cell for a
message naming the line and the column.
"""

from __future__ import annotations

import csv
import difflib
import math
import warnings
from dataclasses import dataclass

import numpy as np

from spacedyn.cli.options import MAX_VALUE_TEXT, revolute_mask, warn_degrees
from spacedyn.cli.output import Progress, UserError, clip, clip_message, note, quoted, relabel, shown_path, warn

#: the wrench columns: what the end-effector exerts on the environment [N, N m], base axes, moment about the
#: tool origin
WRENCH = ("f_x", "f_y", "f_z", "n_x", "n_y", "n_z")
#: the time column [s]
TIME = "t"
#: largest motion file [bytes]: 1,000,000 rows of a 7-joint arm at 17 significant digits are ~450 MB
TRAJECTORY_MAX_BYTES = 512 * 1024 * 1024
#: most values (data rows x columns) of a motion file: 32 million doubles are 256 MB; 1,000,000 rows of a
#: 7-joint arm with t and the wrench are 28 million
TRAJECTORY_MAX_VALUES = 32_000_000
#: most columns of a motion file (a 200-joint arm with t and the wrench needs 607)
MAX_TRAJECTORY_COLUMNS = 10_000
#: longest header line [characters]
MAX_HEADER_CHARS = 1024 * 1024
#: the rows are parsed in blocks of about this many characters
TRAJECTORY_BLOCK_CHARS = 4 * 1024 * 1024
#: how ``torques`` and ``check-task`` compute missing rates and accelerations
SPLINE = "a smoothing spline of q over t"


@dataclass
class MotionTable:
    """The columns of a motion file, each (rows,) or (rows, n) [SI units]; None where the file has none."""

    label: str          # the file's path, as messages show it
    t: np.ndarray | None
    q: np.ndarray
    qd: np.ndarray | None
    qdd: np.ndarray | None
    f_ext: np.ndarray | None
    tau: np.ndarray | None

    def __len__(self) -> int:
        return len(self.q)


class _TooManyRows(Exception):
    pass


def _blank(record) -> bool:
    return not any(cell.strip() for cell in record)


def _csv_record(line: str, label: str, number: int) -> list:
    """One CSV record from one line, with the csv module's errors (NUL, a field over its size limit) as a
    UserError naming the line."""
    try:
        return next(csv.reader([line]), [])
    except csv.Error as exc:
        raise _csv_error(exc, label, number) from None


def _csv_error(exc: csv.Error, label: str, number: int) -> UserError:
    if "field larger than field limit" in str(exc):
        return UserError(f"{label}, line {number}: a value is longer than {csv.field_size_limit():,} characters")
    return UserError(f"{label}, line {number}: not valid CSV ({exc})")


class _Layout:
    """The columns of a motion file: where each needed quantity is, checked against the robot."""

    def __init__(self, label: str, robot, names: list, header_line: int, tau: bool, rates_from: str):
        n = robot.dof
        self.label, self.names = label, names
        if len(names) > MAX_TRAJECTORY_COLUMNS:
            raise UserError(f"{label}, line {header_line}: the header has {len(names):,} columns; at most "
                            f"{MAX_TRAJECTORY_COLUMNS:,} are read")
        stems = ("q", "qd", "qdd") + (("tau",) if tau else ())
        required = ("q", "tau")
        groups = {s: [f"{s}{i}" for i in range(1, n + 1)] for s in stems}
        seen = set()
        for name in names:
            if name in seen:
                raise UserError(f"{label}, line {header_line}: the column {quoted(name)} appears twice")
            seen.add(name)
        self.timed = TIME in seen
        present = {s: [c for c in cols if c in seen] for s, cols in groups.items()}
        self.has = {s: len(present[s]) == n for s in stems}
        needs = f"q1..q{n}" + (f" and tau1..tau{n}" if tau else "")
        for stem in ("q", "tau", "qd", "qdd"):
            if stem not in groups:
                continue
            missing = [c for c in groups[stem] if c not in seen]
            if missing and (stem in required or present[stem]):
                listed = ", ".join(missing[:8]) + (f" and {len(missing) - 8} more" if len(missing) > 8 else "")
                raise UserError(f"{label}: missing column{'s' if len(missing) > 1 else ''} {listed} "
                                f"({clip(robot.name)} has {n} joints: the header needs {needs}, and qd1..qd{n}, "
                                f"qdd1..qdd{n} all or none)")
        if not (self.has["qd"] and self.has["qdd"]) and not self.timed:
            named = " (a column 'time' is not read: name it t)" if "time" in seen else ""
            raise UserError(f"{label}: without every rate and acceleration column the file needs a t column [s]: "
                            f"the missing ones come from {rates_from}{named}")
        wrench = [c for c in WRENCH if c in seen]
        if wrench and len(wrench) != 6:
            raise UserError(f"{label}: the wrench needs all six columns {', '.join(WRENCH)}; found only "
                            f"{', '.join(wrench)}")
        known = {c for cols in groups.values() for c in cols} | set(WRENCH) | {TIME}
        ignored = [name for name in names if name not in known]
        for name in ignored[:5]:
            hint = [TIME] if name.lower() == "time" else \
                difflib.get_close_matches(name, sorted(known), n=1) if len(name) <= 100 else []
            guess = f" (did you mean {hint[0]!r}?)" if hint else ""
            warn(f"{label}: column {quoted(name)} ignored{guess}")
        if len(ignored) > 5:
            warn(f"{label}: {len(ignored) - 5:,} more unknown columns ignored")
        index = {name: k for k, name in enumerate(names)}
        self.stems = [s for s in stems if self.has[s]]            # the table's blocks of n columns, in order
        used = [c for s in self.stems for c in groups[s]] + (list(WRENCH) if wrench else []) + \
            ([TIME] if self.timed else [])
        self.used = used                                          # the table's columns, in this order
        self.order = np.array([index[name] for name in used])     # ... their positions in the file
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
    label, names, width = layout.label, layout.names, len(layout.names)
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
            raise _csv_error(exc, label, number) from None
        if first_line + reader.line_num - 1 > number:
            raise UserError(f'{label}, line {number}: a quote (") is not closed on its line')
        if _blank(record):
            continue
        if len(record) != width:
            raise UserError(f"{label}, line {number}: {len(record)} values for {width} columns")
        values = []
        for k, cell in enumerate(record):
            if k not in wanted:
                values.append(0.0)
                continue
            try:
                # Python reads 1_0 as 10: a digit separator in data is a typo, never a number
                value = float(cell) if len(cell) <= MAX_VALUE_TEXT and "_" not in cell else None
            except ValueError:
                value = None
            if value is None:
                raise UserError(f"{label}, line {number}, column {clip(names[k])}: {quoted(cell.strip())} is not a "
                                "number")
            if not math.isfinite(value):
                raise UserError(f"{label}, line {number}, column {clip(names[k])}: {quoted(cell.strip())} is not "
                                "finite")
            values.append(value)
        if rows >= len(out):
            raise _TooManyRows()
        out[rows] = [values[k] for k in order]
        rows += 1
    return rows


def _parse_block(layout: _Layout, lines: list, first_line: int, out: np.ndarray) -> int:
    """Parse one block of data lines into ``out`` (rows, used columns): numpy's C parser, then the careful
    Python parser for the exact message when numpy stops or a value is not finite."""
    width = len(layout.names)
    if any("_" in line for line in lines):  # numpy reads 1_0 as 10 too: the careful parser refuses it
        return _parse_block_slowly(layout, lines, first_line, out)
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


def _header(text: str, label: str):
    """(header cells, its line number, where the data start) of the text; None for a file of blank lines."""
    pos, line = 0, 0
    while pos < len(text):  # the header: the first line that is not blank
        end = text.find("\n", pos)
        end = len(text) if end < 0 else end
        line += 1
        if end - pos > MAX_HEADER_CHARS:
            raise UserError(f"{label}, line {line}: the header is longer than {MAX_HEADER_CHARS:,} characters")
        record = _csv_record(text[pos:end], label, line)
        pos = end + 1
        if not _blank(record):
            return [cell.strip() for cell in record], line, pos
    return None


def read_motion(path: str, robot, option: str = "--trajectory", tau: bool = False,
                rates_from: str = SPLINE) -> MotionTable:
    """The columns of the motion file at ``path`` for ``robot``, by the rules of this module.

    ``option`` names the file in messages (``--trajectory``, ``--log``); ``tau=True`` requires tau1..taun
    (a log of measured torques); ``rates_from`` says how the command computes missing rates and
    accelerations. Missing ones are None here (see :func:`with_rates`).
    """
    from spacedyn.core.safeio import InputFileError, read_text

    if not path:
        raise UserError(f"{option}: the path is empty")
    n = robot.dof
    label = shown_path(path)
    what = "log file" if tau else "trajectory file"
    with Progress(f"reading {label}"):
        try:
            text = read_text(path, TRAJECTORY_MAX_BYTES, what=what, encoding="utf-8-sig")
        except InputFileError as exc:
            raise relabel(exc, path) from None
    with Progress(f"parsing {label}"):
        if "\r" in text:
            text = text.replace("\r\n", "\n").replace("\r", "\n")
        found = _header(text, label)
        if found is None:
            raise UserError(f"{label}: the file is empty; expected a header row q1..q{n}, qd1..qd{n}, qdd1..qdd{n}"
                            + (f", tau1..tau{n}" if tau else ""))
        header, line, pos = found
        layout = _Layout(label, robot, header, line, tau, rates_from)
        width = len(layout.names)
        max_rows = max(1, TRAJECTORY_MAX_VALUES // width)
        table = np.empty((min(text.count("\n", pos) + 1, max_rows + 1), len(layout.used)))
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
    columns = {}
    for k, stem in enumerate(layout.stems):
        columns[stem] = table[:, k * n:(k + 1) * n]
    k = len(layout.stems) * n
    warn_degrees(columns["q"], revolute_mask(robot), label, "a motion file has no --deg: write its angles in rad")
    return MotionTable(label=label, t=table[:, -1] if layout.timed else None, q=columns["q"], qd=columns.get("qd"),
                       qdd=columns.get("qdd"), f_ext=table[:, k:k + 6] if layout.wrench else None,
                       tau=columns.get("tau"))


def with_rates(motion: MotionTable) -> MotionTable:
    """``motion`` with its missing rates and accelerations from a smoothing spline of q over t (said on
    stderr); ``motion`` itself when it has both."""
    if motion.qd is not None and motion.qdd is not None:
        return motion
    from spacedyn.applications.trajectory import from_samples

    with Progress(f"rates and accelerations of {motion.label} from a smoothing spline of q"):
        try:
            smooth = from_samples(motion.t, motion.q, qd=motion.qd, qdd=motion.qdd)
        except ValueError as exc:
            raise UserError(f"{motion.label}: {clip_message(exc)}") from None
    note(f"note: {motion.label}: {smooth.description}")
    motion.qd, motion.qdd = np.array(smooth.qd), np.array(smooth.qdd)
    return motion


def read_trajectory(path: str, robot) -> MotionTable:
    """The motion of ``--trajectory`` (``torques``, ``check-task``, ``max-payload``): :func:`read_motion`,
    the missing rates and accelerations from a smoothing spline (:func:`with_rates`)."""
    return with_rates(read_motion(path, robot))
