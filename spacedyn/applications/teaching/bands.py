"""How far a number (or a constant factor) is from the expected one, in coarse words that never give
the expected value away: the direction (too large, too small, the wrong sign) and one of a few fixed
bands of the relative size, never a difference, a ratio or an exact percentage.

The bands, relative to the size of the expected value: within 5 % ("close: check your rounding"),
5 % to 25 %, a quarter to a half, more than half (too large: up to twice; too small: down to half),
more than twice / less than half, and an order of magnitude or more. Their bounds are the only numbers
in a numeric message (:data:`BAND_NUMBERS`); a band says the expected value lies in an interval at
least a fifth as wide as itself, so neither one entry's words nor several entries' words together
let the expected value be computed from the answer. An expected value within round-off of zero (or
within the check's tolerance, ``atol``) is treated as zero: its answer is only too large or too small.
"""

from __future__ import annotations

import math

#: the band bounds in a message, in percent: the only numbers a numeric message ever shows
BAND_NUMBERS = (5, 25)
CLOSE, SOME = BAND_NUMBERS[0] / 100, BAND_NUMBERS[1] / 100
#: an expected value this close to zero, relative to the largest expected number, is zero (round-off)
ROUND_OFF_ZERO = 1e-12
#: the relative spread within which an answer "looks like" the expected one in other angle units
UNIT_SLACK = 1e-2


def _band(m: float) -> str:
    """The band of ``m`` = |answer| / |expected| (m > 0, m != 1), after 'too large' or 'too small'."""
    if m > 1:
        if m <= 1 + CLOSE:
            return ", but close (within 5 %): check your rounding and the values you used"
        if m <= 1 + SOME:
            return ", by 5 % to 25 %"
        if m <= 1.5:
            return ", by a quarter to a half"
        if m <= 2:
            return ", by more than half (at most twice what it should be)"
        if m <= 10:
            return ", more than twice what it should be"
        return ", by an order of magnitude or more"
    if m >= 1 - CLOSE:
        return ", but close (within 5 %): check your rounding and the values you used"
    if m >= 1 - SOME:
        return ", by 5 % to 25 %"
    if m >= 0.5:
        return ", by a quarter to a half"
    if m >= 0.1:
        return ", less than half what it should be"
    return ", by an order of magnitude or more"


def number_words(answer: float, expected: float, zero: float = 0.0, same: float = 0.0) -> str:
    """How the real number ``answer`` differs from ``expected`` (a predicate after its name): 'is too
    large, by a quarter to a half', 'has the wrong sign', 'is zero, which it should not be', ...

    ``zero``: an expected value of at most this size is zero (round-off, or within the tolerance);
    ``same``: a magnitude within this of the expected one is "the same size" (the check's tolerance).
    Never a figure from which the expected value follows.
    """
    if abs(expected) <= zero:
        return "is too large" if answer > expected else "is too small"
    if answer == 0 or abs(answer) <= ROUND_OFF_ZERO * abs(expected):
        return "is zero, which it should not be"
    m = abs(answer) / abs(expected)
    larger = m > 1
    in_size = " in magnitude" if expected < 0 else ""
    if (answer > 0) != (expected > 0):
        if abs(abs(answer) - abs(expected)) <= max(same, 1e-9 * abs(expected)):
            return "has the wrong sign"
        if abs(m - 1) <= CLOSE:
            return "has the wrong sign, and its magnitude is a little off (within 5 %)"
        return f"has the wrong sign and is too {'large' if larger else 'small'} in magnitude{_band(m)}"
    return f"is too {'large' if larger else 'small'}{in_size}{_band(m)}"


def factor_words(r: float) -> str:
    """How an expression that is ``r`` times the expected one differs: 'has the wrong sign', 'is a
    factor 2 too large', 'is too small by a constant factor, by a quarter to a half', ...

    Only a factor 2 (or a half) is named: it is the signature of the typical slips of these derivations
    (the 1/2 of a centre of mass at mid-link, the 2 of a Coriolis term 2 qd_j qd_k, the 1/2 of a kinetic
    energy), so naming it names the slip; any other factor is only "a constant factor", in a band.
    """
    m = abs(r)
    lead = "has the wrong sign and " if r < 0 else ""
    if abs(m - 1) <= 1e-9:
        return "has the wrong sign"
    direction = "too large" if m > 1 else "too small"
    if abs(m - 2) <= 1e-9 * m or abs(m - 0.5) <= 1e-9:
        return f"{lead}is a factor 2 {direction}"
    band = _band(m)
    if band.startswith(", but close"):
        band = ", but close (within 5 %; a rounded number?)"
    return f"{lead}is {direction} by a constant factor{band}"


def angle_units(unit: str | None) -> tuple[str, float] | None:
    """(the other unit's name, answer-to-expected factor) if ``unit`` is an angle unit (rad, deg, and
    their rates: rad/s, deg/s^2, ...): the factor turns an answer given in the other unit into ``unit``."""
    if not unit:
        return None
    text = unit.strip()
    for mine, other, factor in (("deg", "radians", 180 / math.pi), ("rad", "degrees", math.pi / 180)):
        if text == mine or text.startswith(mine + "/") or text in (mine + "rees", mine + "ians"):
            return other, factor
    return None


def looks_like_other_unit(answers: list[float], expected: list[float], unit: str | None,
                          atol: float | None) -> str | None:
    """'this looks like radians: give it in deg' (or degrees for rad) when every answer, turned from
    the other angle unit into ``unit``, agrees with the expected value (within ``atol`` or 1 %)."""
    units = angle_units(unit)
    if units is None or not expected or max(abs(e) for e in expected) == 0:
        return None
    other, factor = units
    for a, e in zip(answers, expected):
        if abs(a * factor - e) > max(atol or 0.0, UNIT_SLACK * abs(e)):
            return None
    return f"this looks like {other}: give it in {unit.strip()}"
