"""The teaching notebooks' exercises: each knows its expected answer, its solution and typical mistakes.

A notebook cell asks, the learner fills ``answer = None`` in, and the next cell calls

    check_exercise("01.2", answer)                # feedback shown, never raised; never the answer
    check_exercise("01.2", answer, reveal=True)   # ... and the expected answer with its solution

The expected answer is computed by the library when asked (so it always agrees with what the
notebook shows), the feedback comes from :func:`spacedyn.teaching.check` (which part is wrong and
how; for a number its direction and a coarse band, never by how much) or
:func:`spacedyn.teaching.choice`, and names the typical mistake an answer matches (``Mistake.says``).
``tests/exercises/`` runs every exercise with its reference solution, with no answer and with each
typical mistake, asserts the diagnosis, and feeds each numeric exercise a range of wrong values to
assert that no message lets the expected value be computed.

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
    """A typical wrong answer of an exercise: ``answer()`` builds it (lazily), ``words`` are what its
    feedback must contain (the tests assert them), and ``says`` names the mistake in words ("this is the
    torque of the arm's own weight only: the payload is missing"). When a learner's answer matches
    ``answer()`` (within the exercise's tolerance), the feedback adds ``says`` as a hint. ``says`` never
    contains the expected answer, nor a figure from which it follows."""

    answer: Callable[[], Any]
    words: tuple = ()
    says: str | None = None


@dataclass(frozen=True)
class Exercise:
    """One exercise: ``key`` ("01.2": notebook 01, exercise 2), a short ``title``, ``expected()`` the
    reference answer, ``solution`` (markdown with LaTeX: how to get it, shown only with ``reveal``),
    ``options`` for a multiple choice (option -> text) with ``explanations`` for wrong options,
    ``check_options`` passed to :func:`spacedyn.teaching.check` (``name``, ``atol``, ``unit``, ...), and
    ``mistakes`` the typical wrong answers: the tests diagnose each, and a learner's answer that matches
    one gets its ``says``. ``compare`` replaces :func:`spacedyn.teaching.check` by a check of its own
    (``compare(answer, expected, reveal=False) -> Check``)."""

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
        """Feedback on ``answer`` (a :class:`spacedyn.teaching.Check`), never an exception: the verdict,
        where and how the answer differs, the typical mistake it matches named (``Mistake.says``); with
        ``reveal``, the expected answer and the worked solution too."""
        from dataclasses import replace

        from spacedyn.applications.teaching import check, choice

        if self.options is not None:
            verdict = choice(answer, self.expected(), self.options, self.explanations, reveal=reveal)
        elif self.compare is not None:
            verdict = self.compare(answer, self.expected(), reveal=reveal)
        else:
            verdict = check(answer, self.expected(), reveal=reveal, **self.check_options)
        if verdict.status == "wrong":
            says = self.named_mistake(answer)
            if says and says not in verdict.message:
                verdict = _with_hint(verdict, says)
        if reveal:  # the worked solution too, as the exercise asked for it
            verdict = replace(verdict, message=f"{verdict.message}\nsolution: {self.solution.strip()}")
        return verdict

    def named_mistake(self, answer) -> str | None:
        """The ``says`` of the first typical mistake that ``answer`` matches (as this exercise compares
        answers: its tolerance, its options or its own ``compare``), else None; never an exception."""
        for mistake in self.mistakes:
            if mistake.says and self._agrees(answer, mistake):
                return mistake.says
        return None

    def _agrees(self, answer, mistake: Mistake) -> bool:
        from spacedyn.applications.teaching import choice, matches

        try:
            wrong = mistake.answer()
            if self.options is not None:
                return wrong in self.options and choice(answer, wrong, self.options).ok
            if self.compare is not None:
                return repr(answer) == repr(wrong) or bool(self.compare(answer, wrong).ok)
            return matches(answer, wrong, **self.check_options)
        except Exception:  # noqa: BLE001 - a mistake that cannot be compared is not matched
            return False


def _with_hint(verdict, hint: str):
    """``verdict`` with the line "hint: ``hint``" after its diagnosis (before a revealed expected answer)."""
    from spacedyn.applications.teaching import Check

    message, marker, shown = verdict.message.partition("\n  expected: ")
    return Check(verdict.ok, f"{message}\n  hint: {hint}{marker}{shown}", verdict.status, verdict.name,
                 verdict.expected_latex)


def hinted(check_options: dict, hints):
    """A ``compare`` for :class:`Exercise`: :func:`check` with ``check_options``, and when the answer
    matches one of ``hints`` (pairs of a zero-argument function giving a typical wrong answer and the
    hint for it) the hint is added to the feedback. A hint never contains the expected answer.

    Kept for existing exercises; a new one gives its typical mistakes their words directly,
    ``Mistake(answer, words, says="...")``, which does the same without a ``compare``."""
    from spacedyn.applications.teaching import check, matches

    def compare(answer, expected, reveal: bool = False):
        verdict = check(answer, expected, reveal=reveal, **check_options)
        if verdict.status == "wrong":
            for wrong_answer, hint in hints:
                try:
                    agrees = matches(answer, wrong_answer(), **check_options)
                except Exception:  # noqa: BLE001 - a hint that cannot be compared is not given
                    agrees = False
                if agrees:
                    return _with_hint(verdict, hint)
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
