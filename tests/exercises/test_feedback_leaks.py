"""No feedback lets the expected value be computed (issue 21): every numeric exercise, and the engine on
synthetic scalars, vectors and matrices, is fed a range of wrong answers, and each message is searched for
a figure from which the expected value follows.

A message leaks if, for a wrong entry with answer a and expected e, some number x of the message gives e
as x, a - x, a + x, a * x, a / x, a / (1 +- x/100) or a * (1 +- x/100), within 1e-3 relative. Only the
fixed band bounds of the band words (``BAND_NUMBERS``, in "within 5 %" and "by 5 % to 25 %") and the
names of entries and parts (joint 2, component 3, entry (1, 2), link 2, column 2, frame {3}, equation (5),
"1 of 2 joints", "and 5 more") are not searched; digits inside identifiers and exponents (qd2, x0, e_2, L2,
qd^2) are names, not figures.
"""

from __future__ import annotations

import re

import numpy as np
import pytest

from spacedyn.applications.teaching import BAND_NUMBERS, check
from spacedyn.exercises import check_exercise, exercises

_FIVE, _TWENTY_FIVE = BAND_NUMBERS
_BAND_PHRASES = (f"by {_FIVE} % to {_TWENTY_FIVE} %", f"within {_FIVE} %")
_NAMES = re.compile(r"\b(?:joints?|components?|rows?|columns?|links?|frames?) \d+(?: and \d+)?|"
                    r"\bentry \(\d+, \d+\)|\{\d+\}|\bequations? \(\d+\)|"
                    r"\b\d+ of \d+ (?:joints|components|entries)\b|\band \d+ more\b")
_NUMBER = re.compile(r"(?<![\w.^])[-+]?(?:\d+(?:\.\d*)?|\.\d+)(?:[eE][-+]?\d+)?(?![\w])")


def numbers_in(message: str) -> list[float]:
    """The figures of a message: every number, but the band bounds of the band words and entry names."""
    text = message
    for phrase in _BAND_PHRASES:
        text = text.replace(phrase, " ")
    text = _NAMES.sub(" ", text)
    return [float(m.group()) for m in _NUMBER.finditer(text)]


def leaks(message: str, answer, expected) -> list[str]:
    """How the expected value follows from the message and the answer ([] if it does not)."""
    a = np.asarray(answer, dtype=float).reshape(-1)
    e = np.asarray(expected, dtype=float).reshape(-1)
    found = []
    for x in numbers_in(message):
        for ai, ei in zip(a, e):
            if abs(ai - ei) <= 1e-9 * max(abs(ei), 1e-300):
                continue                                   # a right entry: nothing to recover
            candidates = {"x": x, "a - x": ai - x, "a + x": ai + x, "a * x": ai * x}
            if x:
                candidates["a / x"] = ai / x
            for sign in (1, -1):
                if 1 + sign * x / 100:
                    candidates[f"a / (1 {'+-'[sign < 0]} x/100)"] = ai / (1 + sign * x / 100)
                candidates[f"a * (1 {'+-'[sign < 0]} x/100)"] = ai * (1 + sign * x / 100)
            tolerance = 1e-3 * (abs(ei) if ei else max(abs(ai), 1e-12))
            found += [f"{name} with x = {x:g}, a = {ai:g} gives e = {ei:g}"
                      for name, value in candidates.items() if abs(value - ei) <= tolerance]
    return found


def wrong_answers(expected, atol: float | None) -> list[np.ndarray]:
    """A range of wrong answers: scaled, offset, zero, one entry changed, and in the other angle unit."""
    e = np.asarray(expected, dtype=float)
    scale = float(np.abs(e).max()) or 1.0
    small = max(3 * (atol or 0.0), 2e-3 * scale)
    answers = [e * f for f in (0.1, 0.5, 0.8, 0.97, 1.03, 1.3, 2.0, 10.0, -1.0, -0.6)]
    answers += [e + small, e - small, e + 2 * scale, e - 0.4 * scale, np.zeros_like(e), np.degrees(e), np.radians(e)]
    flat = e.reshape(-1)
    for i in range(min(flat.size, 4)):
        for f, offset in ((1.3, 0.0), (0.5, 0.0), (1.0, 0.2 * scale)):
            one = flat.copy()
            one[i] = one[i] * f + offset
            answers.append(one.reshape(e.shape))
    return answers


def test_the_detector_catches_the_old_messages():
    """Today's wordings (before issue 21) are caught: a difference, a percentage, a factor."""
    e = 19.33
    assert leaks("not quite: tau_1 is 7.15 N m too large (37 %).", e + 7.15, e)
    assert leaks("not quite: tau_1 is 7.15 N m too large.", e + 7.15, e)
    assert leaks("not quite: tau_1 is 37 % too large.", e * 1.37, e)
    assert leaks("not quite: tau_1 is 3.7 N m too small (16 %).", e - 3.7, e)
    assert leaks("not quite: tau_1 is a factor 2.3 too large.", e * 2.3, e)
    assert leaks("not quite: q2 is 30 deg too large (50 %; a factor 3/2 too large).", 90.0, 60.0)
    assert leaks("not quite: G differs in 1 of 2 joints:\n  joint 2 is 1.22 N m too small (33.3 %)",
                 [20.6, 3.66 - 1.22], [20.6, 3.66])
    assert leaks("component 2 is 1.63 deg too large (98.3 %)", [0.0, -0.029], [0.0, -1.659])
    assert leaks("the expected value is 19.33", 1.0, e)
    assert not leaks("not quite: tau_1 is too large, by 5 % to 25 %.", e * 1.05, e)   # the band bounds are words
    assert not leaks("not quite: tau differs in 2 of 2 joints:\n  joint 2 is too small", [2.0, 1.0], [2.0, 2.0])


NUMERIC = {}
for _key, _exercise in exercises().items():
    if _exercise.options is None:
        try:
            np.asarray(_exercise.expected(), dtype=float)
        except (TypeError, ValueError):
            continue
        NUMERIC[_key] = _exercise


def test_the_numeric_exercises_are_found():
    assert {"00.1", "04.1", "05.1", "05.2", "06.1", "06.2", "07.1", "10.2", "11.2"} <= set(NUMERIC)


@pytest.mark.parametrize("key", list(NUMERIC))
def test_no_numeric_exercise_gives_its_expected_value_away(key):
    exercise = NUMERIC[key]
    expected = np.asarray(exercise.expected(), dtype=float)
    atol = exercise.check_options.get("atol")
    answers = wrong_answers(expected, atol) + [np.asarray(m.answer(), dtype=float) for m in exercise.mistakes
                                               if _numeric(m.answer())]
    checked = 0
    for answer in answers:
        verdict = check_exercise(key, answer.tolist() if answer.ndim else float(answer))
        if verdict.ok:
            continue
        assert not leaks(verdict.message, answer, expected), (verdict.message, leaks(verdict.message, answer, expected))
        assert "expected:" not in verdict.message and "solution:" not in verdict.message
        checked += 1
    assert checked >= 15


def _numeric(value) -> bool:
    try:
        np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        return False
    return True


@pytest.mark.parametrize("expected, options", [
    (19.33, {"unit": "N m", "atol": 0.01}),
    (-1.66, {"unit": "deg", "atol": 0.01}),
    (0.0123, {"unit": "m"}),
    (6.895, {"unit": "N m", "atol": 2e-3}),
    ([7.75e-17, -1.66], {"unit": "deg", "atol": 0.01, "entries": "joints"}),
    ([3.2, -0.7, 0.0], {"unit": "m", "entries": "xyz"}),
    ([20.61, 3.66], {"unit": "N m", "atol": 1e-6, "entries": "joints"}),
    ([[0.0137, -4.0e-4, 9.1e-4], [-4.0e-4, 0.0141, 2.2e-4], [9.1e-4, 2.2e-4, 8.3e-4]], {"unit": "kg m^2", "atol": 1e-7}),
    ([0.524, 0.785], {"unit": "rad", "atol": 1e-4}),
])
def test_the_engine_never_gives_a_number_away(expected, options):
    want = np.asarray(expected, dtype=float)
    for answer in wrong_answers(want, options.get("atol")):
        verdict = check(answer.tolist() if answer.ndim else float(answer), expected, "x", **options)
        if verdict.ok:
            continue
        assert not leaks(verdict.message, answer, want), (verdict.message, leaks(verdict.message, answer, want))


def test_reveal_still_shows_the_expected_value():
    """The detector finds the expected value once it is asked for (reveal=True): the one way to see it."""
    verdict = check(19.33 * 1.3, 19.33, "tau_1", unit="N m", atol=0.01, reveal=True)
    assert leaks(verdict.message, 19.33 * 1.3, 19.33)


def test_the_band_words_hold_no_number_but_the_band_bounds():
    """Every wording a number or a constant factor can get, over ratios from -100 to 100: its only numbers
    are the band bounds (and the 2 of 'a factor 2', the one factor named, for expressions only)."""
    from spacedyn.applications.teaching import factor_words, number_words

    ratios = np.concatenate([-np.logspace(-3, 2, 400), np.logspace(-3, 2, 400), [0.0, -1.0, 1.0, 2.0, 0.5]])
    numbers, factors = set(), set()
    for r in ratios:
        for expected in (19.33, -1.66):
            numbers.add(number_words(r * expected, expected, same=1e-9))
        numbers.add(number_words(r, 0.0, zero=1e-12))
        if r:
            factors.add(factor_words(r))
    found = {float(m.group()) for text in numbers for m in _NUMBER.finditer(text)}
    assert found == set(map(float, BAND_NUMBERS)), found
    found = {float(m.group()) for text in factors for m in _NUMBER.finditer(text)}
    assert found == {*map(float, BAND_NUMBERS), 2.0}, found
    assert {"is too large", "is too small", "is zero, which it should not be", "has the wrong sign"} <= numbers
    # 11 bands (6 too large, 5 too small) for a positive, a negative (in magnitude) and a wrong-sign answer (its
    # two close bands as one), the wrong sign alone, too large / too small (expected zero), and zero
    assert len(numbers) == 11 + 11 + 10 + 1 + 2 + 1
