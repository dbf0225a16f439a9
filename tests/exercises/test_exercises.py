"""Every notebook exercise: its reference solution is right, no answer is 'not answered yet', and
each typical mistake is diagnosed with the promised words, without giving the expected answer away."""

from __future__ import annotations

import pytest

from spacedyn.exercises import check_exercise, exercises

EXERCISES = exercises()


def test_every_teaching_notebook_has_an_exercise():
    notebooks = {key.split(".")[0] for key in EXERCISES}
    teaching = {"00", "01", "02", "03", "04", "05", "06", "07", "09", "10", "11"}  # 08 is the designer
    assert teaching <= notebooks, sorted(teaching - notebooks)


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
