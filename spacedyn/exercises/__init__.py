"""The teaching notebooks' exercises: each knows its expected answer, its solution and typical mistakes.

A notebook cell asks, the learner fills ``answer = None`` in, and the next cell calls

    check_exercise("01.2", answer)                # feedback shown, never raised; never the answer
    check_exercise("01.2", answer, reveal=True)   # ... and the expected answer with its solution

The expected answer is computed by the library when asked (so it always agrees with what the
notebook shows), the feedback comes from :func:`spacedyn.teaching.check` (which part is wrong and
how) or :func:`spacedyn.teaching.choice`. ``tests/test_exercises.py`` runs every exercise with its
reference solution, with no answer and with each typical mistake, and asserts the diagnosis.

Exercises are registered per notebook in the modules of this package (``nb01``, ``nb02``, ...).
"""

from __future__ import annotations

import importlib
import pkgutil
from dataclasses import dataclass, field
from typing import Any, Callable

__all__ = ["Exercise", "Mistake", "register", "check_exercise", "exercises", "get", "hinted"]


@dataclass(frozen=True)
class Mistake:
    """A typical wrong answer (built lazily) and the words its feedback must contain."""

    answer: Callable[[], Any]
    words: tuple


@dataclass(frozen=True)
class Exercise:
    """One exercise: ``key`` ("01.2": notebook 01, exercise 2), a short ``title``, ``expected()`` the
    reference answer, ``solution`` (markdown with LaTeX: how to get it, shown only with ``reveal``),
    ``options`` for a multiple choice (option -> text) with ``explanations`` for wrong options,
    ``check_options`` passed to :func:`spacedyn.teaching.check` (``name``, ``atol``, ``unit``, ...), and
    ``mistakes`` the typical wrong answers that the tests diagnose."""

    key: str
    title: str
    expected: Callable[[], Any]
    solution: str
    options: dict | None = None
    explanations: dict | None = None
    check_options: dict = field(default_factory=dict)
    mistakes: tuple = ()
    compare: Callable[[Any, Any], Any] | None = None  # a custom check(answer, expected) -> Check

    def check(self, answer, reveal: bool = False):
        """Feedback on ``answer`` (a :class:`spacedyn.teaching.Check`), never an exception."""
        from dataclasses import replace

        from spacedyn.applications.teaching import check, choice

        if self.options is not None:
            verdict = choice(answer, self.expected(), self.options, self.explanations, reveal=reveal)
        elif self.compare is not None:
            verdict = self.compare(answer, self.expected(), reveal=reveal)
        else:
            verdict = check(answer, self.expected(), reveal=reveal, **self.check_options)
        if reveal:  # the worked solution too, as the exercise asked for it
            verdict = replace(verdict, message=f"{verdict.message}\nsolution: {self.solution.strip()}")
        return verdict


def hinted(check_options: dict, hints):
    """A ``compare`` for :class:`Exercise`: :func:`check` with ``check_options``, and when the answer
    equals one of ``hints`` (pairs of a zero-argument function giving a typical wrong answer and the
    hint for it) the hint is added to the feedback. A hint never contains the expected answer."""
    from spacedyn.applications.teaching import Check, check

    def compare(answer, expected, reveal: bool = False):
        verdict = check(answer, expected, **check_options)
        if verdict.status == "wrong":
            for wrong_answer, hint in hints:
                if check(answer, wrong_answer(), **check_options).ok:
                    verdict = Check(False, f"{verdict.message}\n  hint: {hint}", "wrong", verdict.name)
                    break
        if reveal:
            shown = check(answer, expected, reveal=True, **check_options)
            verdict = Check(verdict.ok, verdict.message + "\n  expected: " + shown.message.split("\n  expected: ", 1)[1],
                            verdict.status, verdict.name, shown.expected_latex)
        return verdict

    return compare


_REGISTRY: dict = {}


def register(exercise: Exercise) -> Exercise:
    """Add an exercise (its key must be new)."""
    if exercise.key in _REGISTRY:
        raise ValueError(f"exercise {exercise.key} is registered twice")
    _REGISTRY[exercise.key] = exercise
    return exercise


def _load() -> None:
    for module in pkgutil.iter_modules(__path__):
        if module.name.startswith("nb"):
            importlib.import_module(f"{__name__}.{module.name}")


def exercises() -> dict:
    """key -> :class:`Exercise`, every notebook's, in key order."""
    _load()
    return dict(sorted(_REGISTRY.items()))


def get(key: str) -> Exercise:
    """The exercise ``key``; a KeyError lists the known keys."""
    known = exercises()
    if key not in known:
        raise KeyError(f"no exercise {key!r}; known: {', '.join(known) or 'none'}")
    return known[key]


def check_exercise(key: str, answer, reveal: bool = False):
    """Feedback on the learner's ``answer`` to exercise ``key`` (shown in Jupyter, never raised)."""
    return get(key).check(answer, reveal=reveal)
