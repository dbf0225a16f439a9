"""Notebook 01's exercises: write the modified-DH table of a sketched arm.

The answer is a table, one row ``[a, alpha, d, theta]`` per joint and a last row for the tool
frame {T}, numbers in m and rad. It is checked the way a table is used: :func:`compare_tables`
builds a robot from the learner's rows (:func:`spacedyn.load_robot` of a mapping) and compares its
tool pose with the sketch's at random configurations, so any table that puts the tool where the
sketch does passes. A wrong table is located frame by frame (the first frame {k} that is not where
the sketch puts it, and whether its axis, origin or turn about its axis differs); a malformed one
(a missing row, text, degrees for radians, ...) is feedback, never an exception.
"""

from __future__ import annotations

import math
import numbers
import warnings

import numpy as np
import sympy as sp

from spacedyn.applications.teaching import RIGHT, UNANSWERED, WRONG, Check
from spacedyn.exercises import Exercise, Mistake, register

__all__ = ["THREE_R", "ELBOW", "reference_rows", "sketch_robot", "table_robot", "compare_tables", "draw_sketch"]

SAMPLES = 5           # random configurations the tool poses are compared at
TOLERANCE = 1e-9      # m, and for the entries of the rotation
_COLUMNS = ("a", "alpha", "d", "theta")

#: Exercise 01.1, a planar 3R arm: joint axes parallel (out of the page), link lengths [m]; at
#: q = 0 the arm lies stretched along x0; the tool frame sits at the end of link 3, x_T along it.
THREE_R = {"name": "planar_3r_sketch", "lengths": {"L1": 0.4, "L2": 0.3, "L3": 0.2},
           "rows": [[0, 0, 0, 0], ["L1", 0, 0, 0], ["L2", 0, 0, 0], ["L3", 0, 0, 0]]}

#: Exercise 01.2, an elbow arm: joint 1 vertical (z0 up) on a base plate, joints 2 and 3 horizontal
#: and parallel, the shoulder (joint 2) h above the plate; at q = 0 the arm points along x0 and the
#: axes of joints 2 and 3 point along -y0, so positive q2, q3 raise the arm.
ELBOW = {"name": "elbow_sketch", "lengths": {"h": 0.3, "L2": 0.4, "L3": 0.3},
         "rows": [[0, 0, "h", 0], [0, "pi/2", 0, 0], ["L2", 0, 0, 0], ["L3", 0, 0, 0]]}


def _value(entry, lengths: dict) -> float:
    """A sketch's entry (a number, or text such as ``"L1"`` or ``"pi/2"`` read by the robot-file whitelist)."""
    if isinstance(entry, str):
        from spacedyn.core.expressions import parse_expression

        symbols = {name: sp.Symbol(name, real=True) for name in lengths}
        expr = parse_expression(entry, symbols)
        return float(expr.xreplace({symbols[k]: sp.Float(v) for k, v in lengths.items()}))
    return float(entry)


def reference_rows(sketch: dict) -> list:
    """The sketch's table as numbers [m, rad]: one row [a, alpha, d, theta] per joint, then the tool."""
    return [[_value(e, sketch["lengths"]) for e in row] for row in sketch["rows"]]


def table_robot(rows, name: str = "your_table"):
    """A robot (revolute joints, massless, zero gravity) from rows [a, alpha, d, theta]: joints, then {T}."""
    from spacedyn.model.load import load_robot

    *joints, tool = rows
    mapping = {
        "name": name,
        "gravity": "zero",
        "joints": [{"type": "revolute", **dict(zip(_COLUMNS, row)), "mass": 0, "com": [0, 0, 0]}
                   for row in joints],
        "tool": dict(zip(_COLUMNS, tool)),
    }
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return load_robot(mapping)


def sketch_robot(sketch: dict):
    """The sketched arm as a robot (its reference table)."""
    return table_robot(reference_rows(sketch), sketch["name"])


# --- reading the learner's table ---------------------------------------------------------------------

class _Problem(Exception):
    """The table cannot be used; args[0] is the feedback, args[1] the status."""


def _row_name(k: int, n: int) -> str:
    return "the tool row (row T)" if k == n else f"row {k + 1}"


def _entry(value, where: str) -> float:
    if value is None or value is Ellipsis:
        raise _Problem(f"not answered yet: {where} is still None; fill in every entry.", UNANSWERED)
    if isinstance(value, (bool, np.bool_)):
        raise _Problem(f"not quite: {where} is {bool(value)}, a yes/no value, not a number.", WRONG)
    if isinstance(value, (str, bytes)):
        text = value if len(value) <= 20 else value[:17] + "..."
        raise _Problem(f"not quite: {where} is text ({text!r}); write numbers in m and rad, "
                       "e.g. 0.4 or np.pi / 2, without quotes.", WRONG)
    if isinstance(value, sp.Basic):
        if not isinstance(value, sp.Expr):
            raise _Problem(f"not quite: {where} is a sympy {type(value).__name__}, not a number.", WRONG)
        if value.free_symbols:
            names = ", ".join(sorted(s.name for s in value.free_symbols))
            raise _Problem(f"not quite: {where} contains {names}; put in the values of the sketch "
                           "(numbers in m and rad).", WRONG)
        try:
            number = complex(value)
        except (TypeError, ValueError):
            raise _Problem(f"not quite: {where} is not a number.", WRONG) from None
    elif isinstance(value, numbers.Number):
        number = complex(value)
    elif callable(value):
        raise _Problem(f"not quite: {where} is a function, not a number (did you forget to call it?).", WRONG)
    else:
        raise _Problem(f"not quite: {where} is a {type(value).__name__}, not a number.", WRONG)
    if number.imag:
        raise _Problem(f"not quite: {where} is a complex number.", WRONG)
    if not math.isfinite(number.real):
        raise _Problem(f"not quite: {where} is {number.real} (not a finite number).", WRONG)
    return float(number.real)


def _read(answer, n: int) -> list:
    """The learner's table as n + 1 rows of 4 floats, or _Problem with the feedback."""
    shape = (f"{n + 1} rows [a, alpha, d, theta] (numbers in m and rad): one per joint, "
             "then the tool row T")
    if answer is None or answer is Ellipsis:
        raise _Problem(f"not answered yet: give the table as a list of {shape}; put it in place of None "
                       "and run the cell again.", UNANSWERED)
    if isinstance(answer, sp.MatrixBase):
        answer = answer.tolist()
    elif isinstance(answer, np.ndarray):
        answer = answer.tolist()
    if isinstance(answer, dict):
        raise _Problem(f"not quite: your table is a dict; give a list of {shape}.", WRONG)
    if not isinstance(answer, (list, tuple)):
        raise _Problem(f"not quite: your table is of type {type(answer).__name__}; give a list of {shape}.", WRONG)
    if len(answer) == n and all(isinstance(r, (list, tuple, np.ndarray)) for r in answer):
        raise _Problem(f"not quite: your table has {n} rows, one per joint; add the tool row T "
                       f"(it places {{T}} in {{{n}}}), {n + 1} rows in all.", WRONG)
    if len(answer) != n + 1:
        raise _Problem(f"not quite: your table has {len(answer)} rows; it needs {shape}.", WRONG)
    rows = []
    for k, row in enumerate(answer):
        name = _row_name(k, n)
        if isinstance(row, (sp.MatrixBase, np.ndarray)):
            row = list(row)
        if not isinstance(row, (list, tuple)):
            raise _Problem(f"not quite: {name} is not a list [a, alpha, d, theta].", WRONG)
        if len(row) != 4:
            raise _Problem(f"not quite: {name} has {len(row)} entries; a row holds 4: [a, alpha, d, theta].",
                           WRONG)
        rows.append([_entry(v, f"{c} in {name}") for v, c in zip(row, _COLUMNS)])
    return rows


# --- comparing ---------------------------------------------------------------------------------------

def _configurations(n: int) -> np.ndarray:
    return np.random.default_rng(20250101).uniform(-math.pi, math.pi, size=(SAMPLES, n))


def _poses(robot, qs) -> list:
    from spacedyn.algorithms.kinematics import frame_poses

    return [frame_poses(robot, q) for q in qs]


def _frame_difference(mine: list, want: list, j: int) -> str | None:
    """How frame j differs over the samples: None, or a clause naming what (its axis, origin, turn)."""
    za = np.array([p[j][:3, 2] for p in mine])
    ze = np.array([p[j][:3, 2] for p in want])
    if not np.allclose(za, ze, atol=1e-7):
        if np.allclose(za, -ze, atol=1e-7):
            return "its z axis (the joint axis) points the opposite way"
        return "its z axis is not along the sketch's joint axis"
    oa = np.array([p[j][:3, 3] for p in mine])
    oe = np.array([p[j][:3, 3] for p in want])
    if not np.allclose(oa, oe, atol=1e-7):
        along = np.einsum("ij,ij->i", oa - oe, ze)
        if np.allclose(oa - oe, along[:, None] * ze, atol=1e-7):
            return "its origin is shifted along its z axis"
        return "its origin is not where the sketch puts it"
    xa = np.array([p[j][:3, 0] for p in mine])
    xe = np.array([p[j][:3, 0] for p in want])
    if not np.allclose(xa, xe, atol=1e-7):
        return "it is turned about its z axis"
    return None


_ADVICE = {
    "its z axis (the joint axis) points the opposite way": "the sign of alpha_{prev}",
    "its z axis is not along the sketch's joint axis": "alpha_{prev}",
    "its origin is shifted along its z axis": "d_{k}",
    "its origin is not where the sketch puts it": "a_{prev} (and d_{k})",
    "it is turned about its z axis": "theta_{k}",
}


def _diagnose(rows: list, want_rows: list, mine: list, want: list) -> list:
    n = len(rows) - 1
    lines = []
    degrees = [(k, c, v) for k, row in enumerate(rows) for c, v in zip(_COLUMNS, row)
               if c in ("alpha", "theta") and abs(v) > 2 * math.pi + 1e-9]
    if degrees:
        k, c, v = degrees[0]
        lines.append(f"angles are in radians: {c} = {v:g} in {_row_name(k, n)} looks like degrees "
                     "(np.radians turns degrees into radians; a right angle is np.pi / 2)")
    a_mine = np.array([r[0] for r in rows])
    a_want = np.array([r[0] for r in want_rows])
    if not np.allclose(a_mine, a_want) and np.allclose(a_mine[:-1], a_want[1:]) and abs(a_mine[-1]) < 1e-12:
        lines.append("your link lengths sit one row too high: in modified DH row i holds a_(i-1), the length "
                     "of the link *before* joint i (row 1 starts at the base), and the tool row holds the "
                     "length of the last link")
    for j in range(1, n + 2):
        what = _frame_difference(mine, want, j)
        if what is None:
            continue
        label = "{T}" if j == n + 1 else "{" + str(j) + "}"
        if j == 1:
            before = "frame {0} is where the sketch puts it"
        else:
            listed = ", ".join("{" + str(i) + "}" for i in range(j)) if j <= 3 else f"{{0}} ... {{{j - 1}}}"
            before = f"frames {listed} are where the sketch puts them"
        advice = _ADVICE[what].format(prev=j - 1, k="T" if j == n + 1 else j)
        lines.append(f"{before}; frame {label} is not: {what}. Look at {_row_name(j - 1, n)}: {advice}")
        break
    return lines


def _number_latex(v: float) -> str:
    """0.3 as 0.3, an angle that is a multiple of pi/12 as one (pi/2 as \\frac{\\pi}{2})."""
    twelfths = v / (math.pi / 12)
    if v and abs(twelfths - round(twelfths)) < 1e-9:
        return sp.latex(sp.Rational(round(twelfths), 12) * sp.pi)
    return f"{v:g}"


def _latex(rows: list, n: int) -> str:
    body = r" \\ ".join(
        (r"T" if k == n else str(k + 1)) + " & " + " & ".join(_number_latex(v) for v in row)
        for k, row in enumerate(rows))
    return (r"\begin{array}{c|cccc} i & a_{i-1} & \alpha_{i-1} & d_i & \theta_i \\ \hline " + body +
            r"\end{array}")


def compare_tables(answer, expected, reveal: bool = False, name: str = "your table") -> Check:
    """Feedback on a DH table ``answer`` against the reference rows ``expected`` (both lists of
    [a, alpha, d, theta], joints then the tool row), by the tool pose at random configurations."""
    n = len(expected) - 1

    def verdict(ok: bool, message: str, status: str) -> Check:
        shown = None
        if reveal:
            message += "\n  expected: " + "; ".join(
                f"{_row_name(k, n)}: [{', '.join(f'{v:g}' for v in row)}]" for k, row in enumerate(expected))
            shown = _latex(expected, n)
        return Check(ok, message, status, name, shown)

    try:
        rows = _read(answer, n)
    except _Problem as problem:
        return verdict(False, problem.args[0], problem.args[1])
    try:
        mine_robot = table_robot(rows)
    except Exception as exc:  # noqa: BLE001 - a table the loader refuses is feedback
        reason = str(exc).removeprefix("<mapping>: ")
        return verdict(False, f"not quite: your table cannot be used as a robot: {reason[:200]}.", WRONG)
    want_robot = table_robot(expected, "sketch")
    qs = _configurations(n)
    mine, want = _poses(mine_robot, qs), _poses(want_robot, qs)
    tool_a = np.array([p[-1] for p in mine])
    tool_e = np.array([p[-1] for p in want])
    position_ok = np.allclose(tool_a[:, :3, 3], tool_e[:, :3, 3], atol=TOLERANCE)
    rotation_ok = np.allclose(tool_a[:, :3, :3], tool_e[:, :3, :3], atol=TOLERANCE)
    if position_ok and rotation_ok:
        differ = [("{" + str(j) + "}") for j in range(1, n + 1) if _frame_difference(mine, want, j)]
        frames = f"frame {differ[0]} differs" if len(differ) == 1 else f"frames {', '.join(differ)} differ"
        note = (f" (your {frames} from the sketch's, but the tool comes out the same: a valid table for this "
                "arm)") if differ else ""
        return verdict(True, f"right: your table puts the tool where the sketch does, position and orientation, "
                             f"at {SAMPLES} random configurations{note}.", RIGHT)
    if position_ok:
        head = ("not quite: your tool is at the right place but turned (its orientation differs) at random "
                "configurations")
    elif rotation_ok:
        head = ("not quite: your tool is turned the right way but is not at the right place at random "
                "configurations")
    else:
        head = "not quite: your tool is neither at the right place nor turned the right way at random configurations"
    lines = _diagnose(rows, expected, mine, want)
    return verdict(False, head + "." + "".join(f"\n  {line}." for line in lines), WRONG)


# --- the sketches ------------------------------------------------------------------------------------

def draw_sketch(sketch: dict):
    """Draw the sketched arm, frames labelled {0} ... {T} (x red, y green), with its lengths.

    A planar arm: from above (the x0-y0 plane) at q = 0 and at a second configuration. A spatial arm:
    from the side (the x0-z0 plane) at q = 0, and in 3D at a second configuration with the joint
    axes z_i in blue. Returns the figure.
    """
    import matplotlib.pyplot as plt

    from spacedyn.applications.plotting import draw_arm

    robot = sketch_robot(sketch)
    n = robot.dof
    planar = all(abs(_value(row[1], sketch["lengths"])) < 1e-12 for row in sketch["rows"])
    zero = np.zeros(n)
    other = np.radians([30.0, 45.0, -60.0][:n] if planar else [35.0, 30.0, 45.0][:n])
    plane = "xy" if planar else "xz"
    pick = (0, 1) if planar else (0, 2)
    fig = plt.figure(figsize=(8, 3.8) if planar else (9, 4.2))
    first = fig.add_subplot(1, 2, 1)
    second = fig.add_subplot(1, 2, 2, **({} if planar else {"projection": "3d"}))
    points = np.array([pose[:3, 3] for q in (zero, other) for pose in _poses(robot, [q])[0]])
    low, high = points.min(axis=0), points.max(axis=0)
    centre, half = (low + high) / 2, max((high - low).max() / 2, 0.1) * 1.2

    draw_arm(robot, zero, ax=first, plane=plane)
    first.set_xlim(centre[pick[0]] - half, centre[pick[0]] + half)
    first.set_ylim(centre[pick[1]] - half, centre[pick[1]] + half)
    first.set_title("q = 0" + ("" if planar else ", seen from the side"), fontsize=9)
    _name_lengths(first, robot, zero, sketch["lengths"], pick)
    if not planar:  # the horizontal joint axes, seen end on (the page is the x0-z0 plane, -y0 toward you)
        across = []
        for j, pose in enumerate(_poses(robot, [zero])[0][1:-1], start=1):
            if abs(pose[1, 2]) > 0.5:
                where = pose[:3, 3][list(pick)]
                across.append((j, "out of" if pose[1, 2] < 0 else "into"))
                first.plot(*where, "o", ms=13, mfc="none", mec="b", zorder=4)
                first.text(where[0] + 0.06, where[1] + 0.09, f"$z_{j}$", color="b", fontsize=9, ha="center")
        for k, toward in enumerate(sorted({t for _, t in across})):
            names = ", ".join(f"$z_{j}$" for j, t in across if t == toward)
            first.text(0.03, 0.97 - 0.07 * k, f"blue circles: {names} point {toward} the page",
                       transform=first.transAxes, color="b", fontsize=8, va="top")

    draw_arm(robot, other, ax=second, plane="xy" if planar else "3d")
    if planar:
        second.set_xlim(centre[0] - half, centre[0] + half)
        second.set_ylim(centre[1] - half, centre[1] + half)
    else:  # the joint axes z_i, what the twists alpha turn
        reach = np.abs(points).max()
        for pose in _poses(robot, [other])[0][1:-1]:
            tip = pose[:3, 3] + 0.2 * reach * pose[:3, 2]
            second.plot(*zip(pose[:3, 3], tip), "-", color="b", lw=1.5, zorder=5)
        for axis, (lo, hi) in zip("xyz", zip(centre - half, centre + half)):
            getattr(second, f"set_{axis}lim")(lo, hi)
            second.locator_params(axis=axis, nbins=4)
        second.set_box_aspect((1, 1, 1), zoom=0.9)
        second.view_init(elev=18, azim=-50)
    degrees = ", ".join(f"{v:.0f}°" for v in np.degrees(other) + 0.0)
    second.set_title(f"q = ({degrees})" + ("" if planar else ", joint axes z in blue"), fontsize=9)
    fig.tight_layout()
    return fig


def _name_lengths(ax, robot, q, lengths: dict, pick) -> None:
    """Write the sketch's lengths (L1 = 0.4 m, ...) next to the segments between distinct frame origins."""
    origins = [pose[:3, 3][list(pick)] for pose in _poses(robot, [q])[0]]
    segments = [(a, b) for a, b in zip(origins, origins[1:]) if np.linalg.norm(b - a) > 1e-9]
    if len(segments) != len(lengths):
        return
    across = 0  # segments along the page, written below them, every other one lower (short links)
    for (a, b), (name, value) in zip(segments, lengths.items()):
        middle, text = (a + b) / 2, f"{name} = {value:g} m"
        if abs((b - a)[1]) > abs((b - a)[0]):  # an upright segment: the text beside it
            ax.text(middle[0] + 0.03, middle[1], text, fontsize=8, ha="left", va="center", color="C1")
        else:
            ax.text(middle[0], middle[1] - 0.04 - 0.06 * (across % 2), text, fontsize=8, ha="center", va="top",
                    color="C1")
            across += 1


# --- the exercises -----------------------------------------------------------------------------------

def _shift_up(rows):
    """The standard-DH habit: a_i written in row i (lengths one row too high, tool row a = 0)."""
    out = [list(r) for r in rows]
    for k in range(len(out) - 1):
        out[k][0] = out[k + 1][0]
    out[-1][0] = 0.0
    return out


def _with(rows, k, column, value):
    out = [list(r) for r in rows]
    out[k][_COLUMNS.index(column)] = value
    return out


register(Exercise(
    key="01.1",
    title="The DH table of a planar 3R arm",
    expected=lambda: reference_rows(THREE_R),
    solution=r"""
All three joint axes are parallel (out of the page), so every twist $\alpha_{i-1}$ and every offset
$d_i$ is zero, and at $q = 0$ the arm is stretched along $\hat X_0$, so every $\theta_i$ offset is zero.
What is left are the lengths, **one row down**: row $i$ holds $a_{i-1}$, the distance from axis $i-1$
to axis $i$. Joint 1 is at the origin of $\{0\}$, so $a_0 = 0$; $a_1 = L_1$, $a_2 = L_2$; the tool row
places $\{T\}$ at the end of link 3, $a_3 = L_3$:

| row | $a_{i-1}$ | $\alpha_{i-1}$ | $d_i$ | $\theta_i$ |
|---|---|---|---|---|
| 1 | 0 | 0 | 0 | 0 |
| 2 | 0.4 | 0 | 0 | 0 |
| 3 | 0.3 | 0 | 0 | 0 |
| T | 0.2 | 0 | 0 | 0 |

`answer = [[0, 0, 0, 0], [0.4, 0, 0, 0], [0.3, 0, 0, 0], [0.2, 0, 0, 0]]`
""",
    compare=compare_tables,
    mistakes=(
        Mistake(answer=lambda: _shift_up(reference_rows(THREE_R)),
                words=("one row too high", "frame {1} is not", "row 1")),
        Mistake(answer=lambda: reference_rows(THREE_R)[:3], words=("3 rows", "tool row")),
        Mistake(answer=lambda: _with(reference_rows(THREE_R), 2, "theta", math.pi / 2),
                words=("frame {3} is not", "turned about its z axis", "theta_3")),
        Mistake(answer=lambda: _with(reference_rows(THREE_R), 1, "a", "L1"), words=("text",)),
    ),
))

register(Exercise(
    key="01.2",
    title="The DH table of an elbow arm (a twist and an offset)",
    expected=lambda: reference_rows(ELBOW),
    solution=r"""
Row by row, each frame placed from the one before:

- **row 1** (joint 1, vertical): $\hat Z_1 = \hat Z_0$, so $a_0 = 0$, $\alpha_0 = 0$; the origin of
  $\{1\}$ goes where the common normal to axis 2 meets axis 1, at the shoulder, $h$ up
  $\hat Z_1$: $d_1 = h = 0.3$ m.
- **row 2** (joint 2, horizontal): axes 1 and 2 intersect, so $a_1 = 0$; $\hat Z_2$ is $\hat Z_1$
  turned about $\hat X_1$ until it points along $-\hat Y_0$. A turn by $\alpha$ about $\hat X$ takes
  $\hat Z$ to $(0, -\sin\alpha, \cos\alpha)$, so $\alpha_1 = +\pi/2$ ($-\pi/2$ would make positive
  $q_2$ lower the arm); $d_2 = 0$.
- **row 3** (joint 3, parallel to joint 2): $a_2 = L_2 = 0.4$ m along $\hat X_2$, no twist, no offset.
- **row T**: the tool $L_3 = 0.3$ m along $\hat X_3$: $a_3 = 0.3$.

All $\theta$ offsets are 0 because at $q = 0$ every $\hat X_i$ already points along the arm.

`answer = [[0, 0, 0.3, 0], [0, np.pi / 2, 0, 0], [0.4, 0, 0, 0], [0.3, 0, 0, 0]]`
""",
    compare=compare_tables,
    mistakes=(
        Mistake(answer=lambda: _with(reference_rows(ELBOW), 1, "alpha", -math.pi / 2),
                words=("frame {2} is not", "opposite way", "sign of alpha_1")),
        Mistake(answer=lambda: _with(reference_rows(ELBOW), 1, "alpha", 90),
                words=("radians", "looks like degrees")),
        Mistake(answer=lambda: _with(_with(reference_rows(ELBOW), 0, "d", 0.0), 1, "d", 0.3),
                words=("frame {1} is not", "shifted along its z axis", "d_1")),
        Mistake(answer=lambda: _with(_with(reference_rows(ELBOW), 1, "a", 0.4), 2, "a", 0.0),
                words=("frame {2} is not", "origin is not where", "a_1")),
    ),
))
