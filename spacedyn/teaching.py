"""Feedback for learners: :func:`check`, :func:`choice`, :func:`show`.

The public module ``spacedyn.teaching``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.teaching import (
    MAX_ITEMS,
    MAX_OPS,
    MAX_REVEAL_CHARS,
    MAX_SHOWN,
    MAX_SHOWN_CHARS,
    MAX_TERMS,
    POINTS,
    REL_NUMBER,
    REL_SYMBOLIC,
    VERDICTS,
    Check,
    check,
    choice,
    equation,
    show,
)

__all__ = [
    "VERDICTS", "MAX_OPS", "MAX_TERMS", "MAX_SHOWN", "MAX_ITEMS", "MAX_SHOWN_CHARS", "MAX_REVEAL_CHARS",
    "POINTS", "REL_SYMBOLIC", "REL_NUMBER", "equation", "show", "Check", "check", "choice"
]
