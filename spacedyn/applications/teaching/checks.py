"""The checks: :func:`check` (an answer against the expected one) and :func:`choice` (a
multiple-choice answer), each returning a :class:`Check` and never raising for a wrong, missing or
malformed answer."""

from __future__ import annotations

import numpy as np
import sympy as sp

from spacedyn.algorithms.symbolic import latex
from spacedyn.applications.teaching.bands import looks_like_other_unit
from spacedyn.applications.teaching.comparing import JOINT, Context
from spacedyn.applications.teaching.differences import diagnose, join_words, numbers_equal
from spacedyn.applications.teaching.limits import MAX_REVEAL_CHARS, MAX_SHOWN
from spacedyn.applications.teaching.reading import (
    ENTRIES,
    Blank,
    Unreadable,
    axes_hint,
    is_blank,
    position_name,
    quoted_text,
    quoted_value,
    read_answer,
    shape_hint,
)
from spacedyn.applications.teaching.verdict import RIGHT, UNANSWERED, WRONG, Check
from spacedyn.core.expressions import as_matrix


def _revealed(want: sp.Matrix) -> tuple[str, str]:
    expected = want[0, 0] if want.shape == (1, 1) else want
    text = sp.sstr(expected if want.shape == (1, 1) or want.cols > 1 else list(want))
    if len(text) > MAX_REVEAL_CHARS:
        text = text[: MAX_REVEAL_CHARS - 3] + "..."
    return text, latex(sp.ImmutableMatrix(want) if want.shape != (1, 1) else expected)


def check(answer, expected, name: str = "your answer", *, atol: float | None = None, unit: str | None = None,
          reveal: bool = False, variables=None, entries: str | None = None) -> Check:
    """Compare a learner's answer with the expected one and say where and how it differs.

    ``answer`` and ``expected`` are sympy expressions, numbers, matrices,
    arrays or lists (a flat list is a column; a row or a column of the right
    length is accepted for a vector). Expressions are equal if their difference
    is zero in canonical form (or, failing that, at random points); numbers up
    to round-off, or within ``atol`` (in ``unit``, e.g. ``unit="N m"``).

    Never the expected answer unless ``reveal=True``: a wrong entry is named
    (component x/y/z of a 3-vector, component 2 of another vector, joint 2 of a
    joint-space vector, or (row, col)) and split into its parts, the
    coefficient of each qdd_j, of each qd_j*qd_k, of g (the gravity part), of
    each wrench component f_x ... n_z, friction and the terms in q only; each
    wrong part is described by the kind of its difference (missing, should not
    be there, the wrong sign, a factor off, the functions its differing terms
    involve: only a factor 2 is named). A number is described by its direction and a coarse band
    ("too large, by a quarter to a half", "has the wrong sign", "too small, but close (within 5 %)"),
    never by a difference, a ratio or a percentage from which the expected value follows; an expected
    number within round-off of zero (or within ``atol``) counts as zero. With an angle ``unit`` ("rad",
    "deg", "deg/s", ...) an answer that is the expected one in the other unit is named as such
    ("this looks like radians: give it in deg"). ``variables`` (sympy symbols) replaces the rates and accelerations
    qd1.., qdd1.. as the motion variables the split uses. ``answer=None`` is
    "not answered yet" with a hint of the expected shape. A malformed answer
    (text, a wrong shape, NaN) is feedback, never an exception.

    ``entries`` says what the entries of a vector are: ``"joints"`` for a joint-space vector (torques,
    a column of M, G: named joint 1, joint 2, ..., counted from 1), ``"xyz"`` for a Cartesian
    3-vector (component x, y, z), None (default) by its length (x, y, z for 3 entries, else counted
    from 1). Anything else is a ValueError (a mistake in the exercise, not in the answer).
    """
    if entries not in ENTRIES:
        raise ValueError(f"entries={entries!r}; use 'joints' (a joint-space vector), 'xyz' (a Cartesian "
                         "3-vector) or None (by its length)")
    want = as_matrix(expected)
    if entries == "xyz" and 1 in want.shape and len(want) != 3:
        raise ValueError(f"entries='xyz' but the expected answer has {len(want)} entries, not 3")
    shown = _revealed(want) if reveal else None

    def verdict(ok: bool, message: str, status: str) -> Check:
        if shown is not None:
            message += f"\n  expected: {shown[0]}"
        return Check(ok, message, status, name, shown[1] if shown else None)

    if is_blank(answer):
        return verdict(False, f"not answered yet: {name} should be {shape_hint(want, unit, entries)}; put it in place of None "
                              "and run the cell again.", UNANSWERED)
    try:
        got = read_answer(answer, entries)
    except Blank as exc:
        where = f"{exc.args[0]} of {name} is" if exc.args and exc.args[0] else f"{name} is"
        return verdict(False, f"not answered yet: {where} still None; {name} should be {shape_hint(want, unit, entries)}.",
                       UNANSWERED)
    except Unreadable as exc:
        where = f": {exc.args[1]}" if len(exc.args) > 1 else ""
        return verdict(False, f"not quite: {name}{where} {exc.args[0]}.", WRONG)

    problem = _shape_problem(got.shape, want.shape, entries)
    if problem:
        return verdict(False, f"not quite: {name} {problem}.", WRONG)
    if got.shape != want.shape:
        got = got.reshape(*want.shape)  # a row for a column, or the other way round
    got = _same_names(got, want)
    ctx = Context(got, want, variables, unit, atol)
    wrong = [i for i in range(len(want)) if not _equal(got[i], want[i], ctx)]
    if not wrong:
        return verdict(True, f"right: {name} is correct.", RIGHT)
    message = _message(name, got, want, wrong, ctx, hide=not reveal, entries=entries)
    units = _other_angle_unit(got, want, unit, atol)
    return verdict(False, message + (f"\n  hint: {units}" if units else ""), WRONG)


def matches(answer, expected, *, atol: float | None = None, variables=None, entries: str | None = None,
            **_ignored) -> bool:
    """Whether ``answer`` equals ``expected`` as :func:`check` decides it (numbers within ``atol`` or
    round-off, expressions exactly or at random points), without building any feedback; False for a
    missing or malformed answer, never an exception. The other options of :func:`check` (``name``,
    ``unit``, ``reveal``) may be passed and are ignored, so that one dict of options serves both."""
    try:
        want = as_matrix(expected)
        got = read_answer(answer, entries)
    except Exception:  # noqa: BLE001 - blank, unreadable or an expected value that is no matrix
        return False
    if _shape_problem(got.shape, want.shape, entries):
        return False
    if got.shape != want.shape:
        got = got.reshape(*want.shape)
    got = _same_names(got, want)
    try:
        ctx = Context(got, want, variables, None, atol)
    except Exception:  # noqa: BLE001
        return False
    return all(_equal(got[i], want[i], ctx) for i in range(len(want)))


def _other_angle_unit(got: sp.Matrix, want: sp.Matrix, unit: str | None, atol: float | None) -> str | None:
    """The generic diagnosis of an angle given in the other unit (degrees for rad, radians for deg)."""
    if not all(e.is_number for e in (*got, *want)):
        return None
    try:
        answers = [float(sp.N(e)) for e in got]
        expected = [float(sp.N(e)) for e in want]
    except (TypeError, ValueError):
        return None
    return looks_like_other_unit(answers, expected, unit, atol)


def _shape_problem(got, want, entries=None) -> str | None:
    if got == want:
        return None
    n_got, n_want = got[0] * got[1], want[0] * want[1]
    vector_got, vector_want = 1 in got, 1 in want
    if vector_got and vector_want:
        if n_got == n_want:
            return None
        if n_want == 1:
            return f"has {n_got} components; expected a single value"
        if n_got == 1:
            return f"is a single value; expected a {n_want}-vector" + axes_hint(n_want, entries)
        return f"has {n_got} components; expected {n_want}" + axes_hint(n_want, entries)
    transposed = " (transposed?)" if got == (want[1], want[0]) else ""
    return f"is {got[0]} x {got[1]}; expected {want[0]} x {want[1]}{transposed}"


def _same_names(got: sp.Matrix, want: sp.Matrix) -> sp.Matrix:
    """The learner's symbols replaced by the expected ones of the same name (sp.Symbol('q1') for a real q1)."""
    by_name = {s.name: s for e in want for s in e.free_symbols if isinstance(s, sp.Symbol)}
    mine = {s for e in got for s in e.free_symbols if isinstance(s, sp.Symbol)}
    swap = {s: by_name[s.name] for s in mine if s.name in by_name and by_name[s.name] != s}
    return got.xreplace(swap) if swap else got


def _equal(a, e, ctx) -> bool:
    try:
        if a.is_number and e.is_number:
            return numbers_equal(a, e, ctx)
        return ctx.same(a, e)
    except Exception:  # noqa: BLE001 - never raise for an answer: unknown is not right
        return False


def _message(name: str, got: sp.Matrix, want: sp.Matrix, wrong: list[int], ctx, hide: bool = True,
             entries: str | None = None) -> str:
    scalar = want.shape == (1, 1)
    vector = 1 in want.shape
    lines: list[str] = []
    described = list(wrong)
    if not scalar:  # two components exchanged
        for i in list(described):
            for j in described:
                if j > i and _equal(got[i], want[j], ctx) and _equal(got[j], want[i], ctx):
                    a, b = position_name(i, want.shape, entries), position_name(j, want.shape, entries)
                    kind = "joints" if entries == "joints" else "components"
                    lines.append(f"{kind} {a.split(' ', 1)[1]} and {b.split(' ', 1)[1]} are swapped" if vector
                                 else f"{a} and {b} are swapped")
                    described = [k for k in described if k not in (i, j)]
                    break
        if want.rows == want.cols and want.rows > 1 and len(wrong) > 1 and \
                all(_equal(got.T[k], want[k], ctx) for k in range(len(want))):
            lines, described = ["is the transpose of the expected matrix"], []
    for index in described[:MAX_SHOWN]:
        try:
            parts, text = diagnose(got[index], want[index], ctx)
        except Exception:  # noqa: BLE001 - never raise for an answer
            parts, text = False, "differs"
        subject = name if scalar else position_name(index, want.shape, entries)
        lines.append(f"{subject}: {text}" if parts else f"{subject} {text}")
    if len(described) > MAX_SHOWN:
        lines.append(f"... and {len(described) - MAX_SHOWN} more")
    foreign = sorted(s.name for s in ctx.answer_symbols - ctx.expected_symbols)
    if foreign:
        lines.append(f"note: your answer uses {join_words(foreign)}, which the expected answer does not "
                     "(a typo, or a symbol of your own?)")
    if scalar and lines and lines[0].startswith(name):
        message = f"not quite: {lines[0]}." + "".join(f"\n  {line}" for line in lines[1:])
    else:
        kind = ("joints" if entries == "joints" else "components") if vector else "entries"
        count = f"{len(wrong)} of {len(want)} {kind}"
        head = f"not quite: {name}" + ("" if lines and lines[0].startswith("is the transpose") else
                                      f" differs in {count}:")
        if lines and lines[0].startswith("is the transpose"):
            message = f"{head} {lines[0]}." + "".join(f"\n  {line}" for line in lines[1:])
        else:
            message = head + "".join(f"\n  {line}" for line in lines)
    return _hide(message, want) if hide else message


def _hide(message: str, want: sp.Matrix) -> str:
    """Guard: the text of an expected entry (a function expression) never appears in the feedback."""
    for e in sorted(set(want), key=lambda x: -len(sp.sstr(x))):
        text = sp.sstr(e)
        if e.has(sp.Function) and len(text) >= 6 and text in message:
            angles = sorted(s.name for s in e.free_symbols if JOINT.match(s.name)) or ["the angles"]
            message = message.replace(text, f"a function of {join_words(angles)}")
    return message


# --- multiple choice ---------------------------------------------------------------------------------

_NO_OPTION = object()


def _option(answer, options: dict):
    """The key of ``options`` the answer names (the key itself, its text, case and spaces ignored)."""
    if isinstance(answer, (bool, np.bool_)) and not any(isinstance(k, bool) for k in options):
        return _NO_OPTION
    if isinstance(answer, np.generic):
        answer = answer.item()
    try:
        if answer in options:
            return next(k for k in options if k == answer)
    except TypeError:  # unhashable
        return _NO_OPTION
    if isinstance(answer, str):
        wanted = answer.strip().casefold()
        for key, text in options.items():
            if str(key).strip().casefold() == wanted or str(text).strip().casefold() == wanted:
                return key
    return _NO_OPTION


def choice(answer, correct, options: dict, explanations: dict | None = None, *,
           name: str = "your choice", reveal: bool = False) -> Check:
    """Feedback on a multiple-choice answer: ``options`` maps each key to its text.

    ``None`` is "not answered yet" (listing the options); an answer that is no
    option is feedback listing them; a wrong option gets its explanation from
    ``explanations`` (if given), never the right option (unless ``reveal=True``);
    the right one gets "right" and its own explanation.
    """
    if not options or correct not in options:
        raise ValueError(f"correct={correct!r} is not one of the options {list(options)!r}")
    explanations = explanations or {}
    listing = "; ".join(f"{key!r}: {text}" for key, text in options.items())

    def because(key) -> str:
        return f" {explanations[key]}" if key in explanations else ""

    def verdict(ok, message, status):
        if reveal:
            message += f"\n  the right choice: {correct!r} ({options[correct]}).{because(correct)}"
        return Check(ok, message, status, name)

    if is_blank(answer):
        return verdict(False, f"not answered yet: choose one of the options ({listing}).", UNANSWERED)
    key = _option(answer, options)
    if key is _NO_OPTION:
        return verdict(False, f"not quite: {quoted_text(answer) if isinstance(answer, str) else quoted_value(answer)} "
                              f"is not one of the options; choose one of {listing}.", WRONG)
    if key == correct:
        return verdict(True, f"right: {key!r} ({options[key]}).{because(key)}", RIGHT)
    return verdict(False, f"not quite: {key!r} ({options[key]}) is not the right choice.{because(key)}", WRONG)
