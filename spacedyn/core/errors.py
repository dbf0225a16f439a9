"""Errors and warnings raised for robot descriptions."""

from __future__ import annotations

import re

_JOINT = re.compile(r"^joints\[(\d+)\]")


def human_field(field: str) -> str:
    """A field path with the joint counted as people count it: ``joints[1].mass`` ->
    ``joints[1] (joint 2).mass`` (the list index stays, so the file is easy to search)."""
    return _JOINT.sub(lambda m: f"{m.group(0)} (joint {int(m.group(1)) + 1})", field)


class RobotFileError(ValueError):
    """A robot description is malformed.

    The message always names the file (or ``<mapping>`` for an in-memory
    description), the field path inside it (``joints[2] (joint 3).inertia.xy``; ``field``
    holds the bare path ``joints[2].inertia.xy``) and the
    reason, so that a user can fix the input without reading a traceback.
    """

    def __init__(self, source: str, field: str, reason: str, line: int | None = None):
        self.source = source
        self.field = field
        self.reason = reason
        self.line = line
        where = source if line is None else f"{source}, line {line}"
        super().__init__(f"{where}: {human_field(field)}: {reason}" if field else f"{where}: {reason}")


class RobotFileWarning(UserWarning):
    """A robot description is accepted but looks physically suspicious."""
