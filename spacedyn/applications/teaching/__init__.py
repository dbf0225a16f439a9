"""Helpers for the notebooks: equations shown as mathematics, and feedback on exercises.

:func:`check` compares a learner's answer with the expected one and returns a
:class:`Check`: a verdict (``status`` "right", "wrong" or "unanswered") and a
message that says *where* and *how* the answer differs without giving the
expected answer away (unless ``reveal=True``). An expression in the joint
variables is split into its parts (the coefficient of each qdd_j, of each
qd_j*qd_k, the gravity part, each wrench component, friction, the terms in q
only), and each wrong part is described by the kind of its difference: missing,
superfluous, the wrong sign, a constant factor off, or which functions its
differing terms involve. Numbers are described by their direction and a coarse band only
(:mod:`~spacedyn.applications.teaching.bands`): never a difference, a ratio or a percentage from which
the expected value could be computed. :func:`matches` tells equality alone.
:func:`choice` gives the same kind of feedback on a multiple-choice question.

Nothing here raises for a wrong, missing or malformed answer (text, a wrong
shape, NaN, ...): all of that is feedback. Sympy work is bounded: canonical
expansion (as :func:`spacedyn.algorithms.symbolic.tidy`) instead of ``simplify``, large
entries compared numerically only, and numeric evaluation at random points as
the fallback for equality.

The modules, each with one job: :mod:`~spacedyn.applications.teaching.limits` (the work and text
bounds), :mod:`~spacedyn.applications.teaching.verdict` (:class:`Check`),
:mod:`~spacedyn.applications.teaching.equations`, :mod:`~spacedyn.applications.teaching.reading`
(an answer as a matrix), :mod:`~spacedyn.applications.teaching.comparing` (equality),
:mod:`~spacedyn.applications.teaching.differences` (what differs, in words),
:mod:`~spacedyn.applications.teaching.bands` (how far a number is, in coarse words) and
:mod:`~spacedyn.applications.teaching.checks` (:func:`check`, :func:`matches`, :func:`choice`).
"""

from spacedyn.applications.teaching.bands import BAND_NUMBERS, factor_words, number_words
from spacedyn.applications.teaching.checks import check, choice, matches
from spacedyn.applications.teaching.equations import equation, show
from spacedyn.applications.teaching.limits import (
    MAX_ITEMS,
    MAX_OPS,
    MAX_REVEAL_CHARS,
    MAX_SHOWN,
    MAX_SHOWN_CHARS,
    MAX_TERMS,
    POINTS,
    REL_NUMBER,
    REL_SYMBOLIC,
)
from spacedyn.applications.teaching.verdict import RIGHT, UNANSWERED, VERDICTS, WRONG, Check

__all__ = [
    "RIGHT", "WRONG", "UNANSWERED", "VERDICTS", "MAX_OPS", "MAX_TERMS", "MAX_SHOWN", "MAX_ITEMS", "MAX_SHOWN_CHARS",
    "MAX_REVEAL_CHARS", "POINTS", "REL_SYMBOLIC", "REL_NUMBER", "BAND_NUMBERS", "equation", "show", "Check", "check",
    "choice", "matches", "number_words", "factor_words"
]
