"""Every notebook exercise: its reference solution is right, no answer is 'not answered yet', and
each typical mistake is diagnosed with the promised words, without giving the expected answer away."""

from __future__ import annotations

import pytest

from spacedyn.exercises import check_exercise, exercises

EXERCISES = exercises()


def test_every_notebook_has_an_exercise_and_every_exercise_a_notebook():
    from pathlib import Path

    folder = Path(__file__).resolve().parents[2] / "notebooks"
    numbers = {path.name[:2] for path in folder.glob("[0-9][0-9]_*.ipynb")}
    notebooks = {key.split(".")[0] for key in EXERCISES}
    assert numbers == notebooks, (sorted(numbers - notebooks), sorted(notebooks - numbers))
    for path in folder.glob("[0-9][0-9]_*.ipynb"):  # and each notebook asks its own exercises
        text = path.read_text(encoding="utf-8")
        asked = {key for key in EXERCISES if key.startswith(path.name[:2] + ".")}
        assert all(f'check_exercise(\\"{key}\\"' in text for key in asked), path.name


@pytest.mark.parametrize("key", list(EXERCISES))
def test_the_reference_solution_is_right(key):
    exercise = EXERCISES[key]
    verdict = check_exercise(key, exercise.expected())
    assert verdict.ok, verdict.message


@pytest.mark.parametrize("key", list(EXERCISES))
def test_no_answer_is_not_answered_yet(key):
    verdict = check_exercise(key, None)
    assert not verdict.ok and "not answered yet" in verdict.message


@pytest.mark.parametrize("key, index", [(k, i) for k, e in EXERCISES.items() for i in range(len(e.mistakes))])
def test_typical_mistakes_are_diagnosed(key, index):
    exercise = EXERCISES[key]
    mistake = exercise.mistakes[index]
    verdict = check_exercise(key, mistake.answer())
    assert not verdict.ok
    for words in mistake.words:
        assert words in verdict.message, (words, verdict.message)


@pytest.mark.parametrize("key, index", [(k, i) for k, e in EXERCISES.items() for i in range(len(e.mistakes))])
def test_typical_mistakes_are_named(key, index):
    """A typical mistake is named in words: its ``says`` (for a multiple choice, the option's explanation;
    an angle in the other unit, by the generic 'looks like radians / degrees'); the table exercises of
    notebook 01 name theirs in their own diagnosis (the words)."""
    exercise = EXERCISES[key]
    mistake = exercise.mistakes[index]
    verdict = check_exercise(key, mistake.answer())
    if mistake.says:
        assert f"\n  hint: {mistake.says}" in verdict.message, (mistake.says, verdict.message)
        assert verdict.message.count(mistake.says) == 1
    elif exercise.options is not None:
        assert exercise.explanations[mistake.answer()] in verdict.message
    elif exercise.compare is None:
        assert "this looks like radians" in verdict.message or "this looks like degrees" in verdict.message
    else:
        assert key.startswith("01."), "give the typical mistake its says"


@pytest.mark.parametrize("key", [k for k, e in EXERCISES.items() if e.options is None and e.compare is None])
def test_every_checked_exercise_names_its_typical_mistakes(key):
    named = [m for m in EXERCISES[key].mistakes if m.says]
    assert len(named) >= len(EXERCISES[key].mistakes) - 1, "give each typical mistake its says"


@pytest.mark.parametrize("key", ["00.1", "05.2", "11.2"])
def test_a_named_mistake_with_reveal_shows_the_hint_then_the_answer_and_the_solution(key):
    exercise = EXERCISES[key]
    mistake = next(m for m in exercise.mistakes if m.says)
    verdict = check_exercise(key, mistake.answer(), reveal=True)
    hint, expected, solution = (verdict.message.index(s) for s in ("\n  hint: ", "\n  expected: ", "\nsolution: "))
    assert hint < expected < solution and verdict.expected_latex
    assert exercise.solution.strip()[:40] in verdict.message


def test_an_answer_near_a_typical_mistake_is_named_within_the_tolerance():
    exercise = EXERCISES["00.1"]
    mistake = exercise.mistakes[0]
    near = mistake.answer() + 0.5 * exercise.check_options["atol"]
    assert mistake.says in check_exercise("00.1", near).message
    assert mistake.says not in check_exercise("00.1", mistake.answer() + 0.1).message


def test_hinted_and_a_mistake_that_says_work_together_without_repeating():
    """The older ``hinted`` compare still works (other modules may use it), and a ``says`` equal to its hint
    is not added twice."""
    from spacedyn.exercises import Exercise, Mistake, hinted

    options = {"name": "x", "unit": "m", "atol": 1e-6}
    hint = "that is the half of it: the lever is the whole link"
    old = Exercise(key="99.1", title="t", expected=lambda: 2.0, solution="s", check_options=options,
                   compare=hinted(options, [(lambda: 1.0, hint)]),
                   mistakes=(Mistake(lambda: 1.0, ("too small",), hint),))
    verdict = old.check(1.0)
    assert verdict.message == f"not quite: x is too small, by a quarter to a half.\n  hint: {hint}"
    revealed = old.check(1.0, reveal=True)
    assert revealed.message.index("hint:") < revealed.message.index("expected: 2") < revealed.message.index("solution:")
    new = Exercise(key="99.2", title="t", expected=lambda: 2.0, solution="s", check_options=options,
                   mistakes=(Mistake(lambda: 1.0, ("too small",), hint),))
    assert new.check(1.0).message == verdict.message
    assert new.check(1.2).message == "not quite: x is too small, by a quarter to a half."
    assert new.check(None).status == "unanswered" and new.check(2.0).ok


@pytest.mark.parametrize("key", list(EXERCISES))
def test_reveal_shows_the_solution(key):
    exercise = EXERCISES[key]
    verdict = check_exercise(key, None, reveal=True)
    assert exercise.solution.strip()[:40] in verdict.message


@pytest.mark.parametrize("key", list(EXERCISES))
def test_every_exercise_has_a_solution_and_a_typical_mistake(key):
    exercise = EXERCISES[key]
    assert exercise.solution.strip() and exercise.title.strip()
    assert exercise.mistakes, "give at least one typical mistake and its diagnosis"
