"""Short, bounded texts for error messages: a value from a file is quoted in a few dozen characters, never whole."""

from __future__ import annotations

import reprlib
from typing import Mapping

from spacedyn.model.bounds import MAX_VALUE

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 60
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 4
_REPR.maxlevel = 2


def brief(value) -> str:
    """A short repr for messages: a value from a file may be huge or an alias bomb, never print it whole."""
    return _REPR.repr(value)


def named(value) -> str:
    """A name from a file for a message: the (short) text itself, or what was given instead of a name."""
    return brief(value) if isinstance(value, str) else f"(got {kind_of(value)}, not a name)"


def clip(text: str, limit: int = 60) -> str:
    """``text`` cut to at most ``limit`` characters, "..." where it was cut."""
    return text if len(text) <= limit else text[:limit - 3] + "..."


def too_large(value: float) -> str:
    """The message for a number beyond MAX_VALUE in SI units."""
    return (f"{value:.3g} is beyond the accepted range (magnitude at most {MAX_VALUE:.0e} in SI units: m, rad, "
            "kg, kg m^2, m/s^2); a typo or a unit slip?")


def join_field(field: str, key) -> str:
    """The path of ``key`` inside ``field`` ("joints[0]" and "mass" give "joints[0].mass")."""
    return f"{field}.{key}" if field else str(key)


def kind_of(value) -> str:
    """What ``value`` is, in words, for a message (never the whole value)."""
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"the boolean {value}"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, str):
        return f"the text {brief(value)}"
    return f"{type(value).__name__} {brief(value)}"
