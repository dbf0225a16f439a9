"""The verdict on an answer: :class:`Check` (right, wrong or not answered yet, with the message)."""

from __future__ import annotations

import html
from dataclasses import dataclass

RIGHT, WRONG, UNANSWERED = "right", "wrong", "unanswered"
VERDICTS = {RIGHT: "right", WRONG: "not quite", UNANSWERED: "not answered yet"}

_STYLE = {  # border and text colour, background
    RIGHT: ("#2e7d32", "#e8f5e9"),
    WRONG: ("#c62828", "#ffebee"),
    UNANSWERED: ("#757575", "#f3f3f3"),
}


@dataclass
class Check:
    """The verdict on a learner's answer.

    ``ok`` (also ``bool(check)``), ``status`` ("right", "wrong" or "unanswered"),
    ``message`` (plain text: the verdict, then where and how the answer differs),
    ``name`` and, when the expected answer was revealed, ``expected_latex``.
    In Jupyter it shows as a coloured box: green "right", red "not quite", grey
    "not answered yet"; as text (``repr``, ``str``, nbval) it is the message.
    """

    ok: bool
    message: str
    status: str | None = None
    name: str = "your answer"
    expected_latex: str | None = None

    def __post_init__(self):
        if self.status is None:
            self.status = RIGHT if self.ok else (
                UNANSWERED if self.message.startswith("not answered yet") else WRONG)
        if self.status not in VERDICTS:
            raise ValueError(f"status must be one of {', '.join(VERDICTS)}, got {self.status!r}")
        if self.ok != (self.status == RIGHT):
            raise ValueError(f"ok={self.ok} contradicts status {self.status!r}")

    def __str__(self) -> str:
        return self.message

    def __repr__(self) -> str:
        return self.message

    def __bool__(self) -> bool:
        return self.ok

    def _repr_html_(self) -> str:
        colour, background = _STYLE[self.status]
        verdict = VERDICTS[self.status]
        body = self.message
        for prefix in (f"{verdict}: ", f"{verdict}."):
            if body.startswith(prefix):
                body = body[len(prefix):]
        if self.expected_latex is not None:
            body = body.split("\n  expected: ")[0]
        out = [f'<div class="spacedyn-check spacedyn-check-{self.status}" style="border-left: 0.35em solid '
               f'{colour}; background: {background}; color: #1a1a1a; padding: 0.45em 0.8em; margin: 0.25em 0; '
               f'border-radius: 0.25em; font-family: sans-serif; line-height: 1.4">',
               f'<strong style="color: {colour}">{html.escape(verdict)}</strong>',
               f'<div style="white-space: pre-wrap">{html.escape(body.strip())}</div>']
        if self.expected_latex is not None:
            out.append(f'<div>expected: $${html.escape(self.expected_latex)}$$</div>')
        out.append("</div>")
        return "".join(out)
