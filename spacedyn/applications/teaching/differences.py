"""Describing how an entry differs from the expected one, without giving it away: split into its
parts (the coefficient of each qdd_j, of each qd_j*qd_k, the gravity part, each wrench component,
friction, the terms in q only), each wrong part named by the kind of its difference (missing,
superfluous, the wrong sign, a constant factor off, which functions it involves); numbers by their
direction and a coarse band (:mod:`~spacedyn.applications.teaching.bands`), never by how much."""

from __future__ import annotations

import sympy as sp

from spacedyn.applications.teaching.bands import ROUND_OFF_ZERO, factor_words, number_words
from spacedyn.applications.teaching.comparing import (
    ACCELERATION,
    FRICTION,
    RATE,
    WRENCH,
    Context,
    canonical_form,
    is_zero,
    nice_form,
    op_count,
)
from spacedyn.applications.teaching.limits import MAX_ITEMS, MAX_OPS, REL_NUMBER

# --- describing a difference -------------------------------------------------------------------------

def join_words(items: list[str], most: int = 6) -> str:
    """'a', 'a and b', 'a, b and c'; beyond ``most`` items, 'a, b, ... and 3 more'."""
    items = list(items)
    if len(items) > most:
        items = items[: most - 1] + [f"{len(items) - most + 1} more"]
    return items[0] if len(items) == 1 else ", ".join(items[:-1]) + " and " + items[-1]


def _functions(expr, ctx: Context) -> tuple[int, list[str], list[str]]:
    """(number of terms, the functions of the angles and the bare angles in it, foreign symbols) of a nice form."""
    nice = nice_form(expr)
    angles = set(ctx.angles)
    found = sorted({sp.sstr(f) for f in nice.atoms(sp.Function) if f.free_symbols & angles})
    bare = nice.xreplace({f: sp.Dummy() for f in nice.atoms(sp.Function)}).free_symbols & angles
    found += sorted(s.name for s in bare)
    missing = sorted(s.name for s in nice.free_symbols - ctx.answer_symbols - angles - ctx.motion)
    return len(sp.Add.make_args(sp.expand(nice))) if op_count(nice) < 400 else 2, found, missing


def _term_in(expr, ctx: Context, article: str = "a") -> str:
    """'a term in cos(q2)', 'terms in cos(q1) and sin(q2)', 'a constant term' (+ symbols the answer lacks)."""
    count, found, missing = _functions(expr, ctx)
    plural = count > 1
    if found:
        text = f"{'terms' if plural else article + ' term'} in {join_words(found)}"
    else:
        text = "constant terms" if plural else f"{article} constant term"
    if missing:
        text += f" with {join_words(missing)} (not in your answer)"
    return text


def _by_kind(a, e, ctx: Context) -> list[str] | None:
    """How the terms of each kind (the same functions of the angles) differ, or None if not analysable."""
    if op_count(a) + op_count(e) > MAX_OPS:
        return None
    groups_a, groups_e = {}, {}
    for expr, groups in ((canonical_form(a), groups_a), (canonical_form(e), groups_e)):
        for term in sp.Add.make_args(expr):
            coefficient, kind = term.as_independent(*ctx.angles, as_Add=False) if ctx.angles else (term, sp.S.One)
            groups[kind] = groups.get(kind, 0) + coefficient * kind
    verdicts: dict[tuple, list] = {}
    for kind in sorted(set(groups_a) | set(groups_e), key=sp.default_sort_key):
        ak, ek = groups_a.get(kind, sp.S.Zero), groups_e.get(kind, sp.S.Zero)
        if ctx.same(ak, ek):
            continue
        if ctx.same(ek, 0):
            key = ("extra",)
        elif ctx.same(ak, 0):
            key = ("missing",)
        else:
            r = ctx.ratio(ak, ek)
            key = ("factor", factor_words(r[1])) if r and r[0] == "number" else (
                ("parameters", tuple(r[1])) if r else ("other",))
        verdicts.setdefault(key, []).append((ak, ek))
    if not verdicts:
        return None
    items = []
    for key, pairs in verdicts.items():
        a_sum = sum((p[0] for p in pairs), sp.S.Zero)
        e_sum = sum((p[1] for p in pairs), sp.S.Zero)
        if key[0] == "extra":
            text = _term_in(a_sum, ctx)
            items.append("has an extra " + text[2:] if text.startswith("a ") else "has extra " + text)
        elif key[0] == "missing":
            items.append(f"is missing {_term_in(e_sum, ctx)}")
        elif key[0] == "factor":
            items.append(f"{key[1]} in {_its(_term_in(e_sum, ctx))}")
        elif key[0] == "parameters":
            involving = f" involving {join_words(list(key[1]))}" if key[1] else ""
            items.append(f"differs by a factor{involving} in {_its(_term_in(e_sum, ctx))}")
        else:
            items.append(f"differs by {_term_in(a_sum - e_sum, ctx)}")
    return items


def _its(text: str) -> str:
    """'a term in cos(q2)' -> 'its term in cos(q2)'."""
    for article in ("a ", "an "):
        if text.startswith(article):
            return "its " + text[len(article):]
    return "its " + text


def _compare(a, e, ctx: Context) -> str | None:
    """A predicate saying how ``a`` differs from ``e`` ('has the wrong sign', ...), None if equal."""
    if ctx.same(a, e):
        return None
    if ctx.same(a, 0):
        return "is zero, which it should not be"
    if ctx.same(e, 0):
        return f"has {_term_in(a, ctx)} that should not be there"
    r = ctx.ratio(a, e)
    if r and r[0] == "number":
        return factor_words(r[1])
    if r and r[0] == "parameters":
        return "differs by a factor" + (f" involving {join_words(r[1])}" if r[1] else " in its parameters")
    items = _by_kind(a, e, ctx)
    if items:
        shown = items[:MAX_ITEMS]
        if len(items) > MAX_ITEMS:
            shown.append(f"{len(items) - MAX_ITEMS} more kinds of terms differ")
        return join_words(shown) if len(shown) == 2 else "; ".join(shown)
    return f"differs by {_term_in(a - e, ctx)}"


# --- the parts of an expression ----------------------------------------------------------------------

def _split(expr, ctx: Context) -> dict:
    """{generator monomial (1 for the terms in q only): coefficient} of the canonical form."""
    parts: dict = {}
    for term in sp.Add.make_args(canonical_form(expr)):
        coefficient, key = term.as_independent(*ctx.generators, as_Add=False)
        parts[key] = parts.get(key, sp.S.Zero) + coefficient
    return {k: v for k, v in parts.items() if not is_zero(v)}


def _category(key, ctx: Context) -> tuple:
    if key == 1:
        return (6, "")
    powers = key.as_powers_dict()
    names = [getattr(s, "name", "") for s in powers]
    if all(ACCELERATION.match(n) for n in names) and sum(powers.values()) == 1:
        return (0, sp.default_sort_key(key))
    if all(RATE.match(n) or s in ctx.motion for n, s in zip(names, powers)):
        return (1 if sum(powers.values()) == 2 else 2, sp.default_sort_key(key))
    if isinstance(key, sp.sign):
        return (3, sp.default_sort_key(key))
    if key in ctx.gravity:
        return (4, "")
    if key in ctx.wrench:
        return (5, WRENCH.index(key.name))
    return (7, sp.default_sort_key(key))


def _label(key, coefficients, ctx: Context) -> tuple[str, str, bool]:
    """(the part's name after 'your', the part as a noun with an article, plural) for a generator monomial."""
    if key == 1:
        return "terms in q only", "terms in q only", True
    if key in ctx.gravity:
        return "gravity part", "a gravity part", False
    if isinstance(key, sp.sign):
        text = f"Coulomb friction term (sign({sp.sstr(key.args[0])}))"
        return text, f"a {text}", False
    text = sp.sstr(key)
    friction = any(FRICTION.match(s.name) for c in coefficients for s in c.free_symbols)
    if friction and key in ctx.motion and RATE.match(key.name):
        return f"viscous friction term ({text} coefficient)", f"a viscous friction term in {text}", False
    article = "an" if text[0] in "aefhilmnorsx" else "a"
    return f"{text} coefficient", f"{article} {text} term", False


def _plural(predicate: str) -> str:
    for singular, plural in (("is ", "are "), ("has ", "have "), ("differs ", "differ ")):
        if predicate.startswith(singular):
            predicate = plural + predicate[len(singular):]
        predicate = predicate.replace(f" and {singular}", f" and {plural}").replace(f"; {singular}", f"; {plural}")
    return predicate


def diagnose(a, e, ctx: Context) -> tuple[bool, str]:
    """(split into parts, the diagnosis) of one differing entry: a predicate, or '; '-joined clauses."""
    if e.is_number and a.is_number:
        return False, _numeric(a, e, ctx)
    if ctx.same(a, 0):
        return False, "is zero, which it should not be"
    if e.is_number:
        symbols = sorted(s.name for s in a.free_symbols)
        if ctx.same(e, 0):
            return False, f"should be zero, but yours contains {join_words(symbols)}"
        return False, f"contains {join_words(symbols)}, but the expected answer is a number (put in the values)"
    if a.is_number:
        return False, ("is a number, but the expected answer is an expression: write it with the notebook's "
                       "symbols, not their values")
    if op_count(a) > MAX_OPS or op_count(e) > MAX_OPS:
        return False, "differs (it is too large to say where: compare it part by part)"
    r = ctx.ratio(a, e)
    if r and r[0] == "number":
        return False, factor_words(r[1])
    pa, pe = _split(a, ctx), _split(e, ctx)
    keys = sorted(set(pa) | set(pe), key=lambda k: _category(k, ctx))
    if keys == [1] or not keys:
        return False, _compare(a, e, ctx) or "differs"
    wrong: dict[str, list] = {}
    extra, right = [], []
    for key in keys:
        ak, ek = pa.get(key, sp.S.Zero), pe.get(key, sp.S.Zero)
        name, noun, plural = _label(key, (ak, ek), ctx)
        if ctx.same(ak, ek):
            right.append((name, plural))
            continue
        if ctx.same(ek, 0):
            extra.append(f"{noun} ({_term_in(ak, ctx)})" if key == 1 else noun)
            continue
        if ctx.same(ak, 0):
            predicate = f"is missing: {_term_in(ek, ctx)}" if key == 1 else "is missing"
        else:
            predicate = _compare(ak, ek, ctx)
        wrong.setdefault(predicate, []).append((name, plural))
    clauses = []
    for predicate, names in wrong.items():
        plural = len(names) > 1 or names[0][1]
        if len(names) > 1 and all(n.endswith(" coefficient") for n, _ in names):
            subject = join_words([n[: -len(" coefficient")] for n, _ in names]) + " coefficients"
        else:
            subject = join_words([n for n, _ in names])
        clauses.append(f"your {subject} {_plural(predicate) if plural else predicate}")
    if extra:
        clauses.append(f"your answer has {join_words(extra)} that should not be there")
    if len(clauses) > MAX_ITEMS:
        clauses = clauses[:MAX_ITEMS] + [f"{len(clauses) - MAX_ITEMS} more parts differ"]
    if right:
        if len(right) <= 4:
            clauses.append(f"your {join_words([n for n, _ in right])} "
                           f"{'are' if len(right) > 1 or right[0][1] else 'is'} right")
        else:
            clauses.append(f"the other {len(right)} parts are right")
    return True, "; ".join(clauses)


def _numeric(a, e, ctx: Context) -> str:
    """How a number differs from the expected number: its direction and a coarse band
    (:func:`~spacedyn.applications.teaching.bands.number_words`), never by how much."""
    va, ve = complex(sp.N(a, 30)), complex(sp.N(e, 30))
    if va.imag or ve.imag:
        return "differs"
    zero = max(ctx.atol or 0.0, ROUND_OFF_ZERO * ctx.expected_scale)
    return number_words(va.real, ve.real, zero=zero, same=ctx.atol or 0.0)


def numbers_equal(a, e, ctx: Context) -> bool:
    """Whether the numbers ``a`` and ``e`` agree within ``ctx.atol`` (in the check's unit), else up to
    round-off (REL_NUMBER of the largest number of the check)."""
    try:
        d = abs(complex(sp.N(a - e, 30)))
    except (TypeError, ValueError):
        return False
    tolerance = ctx.atol if ctx.atol is not None else REL_NUMBER * ctx.scale
    return d <= tolerance
