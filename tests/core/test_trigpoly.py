"""The sin/cos ring's writer: its shortcuts build and count exactly what sympy would.

The writer of :mod:`spacedyn.trigpoly` counts operations without building expressions and builds
terms without ``sp.Mul``'s flattening; both are checked here against sympy itself, on random
polynomials, so that a sympy upgrade that changes either shows up as a failure, not as a formula
that is silently longer or structured differently from the one sympy would build.
"""

import itertools
import random

import pytest
import sympy as sp
from sympy.polys.domains import QQ, RR

from spacedyn.core.trigpoly import _Writer

q = sp.symbols("q1:6", real=True)
others = list(sp.symbols("qd1 qd2 L1 g", real=True))


def random_terms(rng, k, rest, count, domain=QQ, max_degree=3):
    """count random (monom, coeff) pairs in s_1..s_k, c_1..c_k and ``rest`` other generators."""
    terms = {}
    for _ in range(count):
        monom = tuple(rng.randint(0, max_degree) if rng.random() < 0.5 else 0 for _ in range(2 * k + rest))
        value = QQ(rng.randint(-9, 9), rng.randint(1, 6)) if domain == QQ else RR(rng.uniform(-3, 3))
        if value:
            terms[monom] = value
    return list(terms.items())


def writers():
    yield _Writer(QQ, q[:3], others)
    yield _Writer(QQ, [q[0], q[1] + sp.pi / 2, q[2]], others)  # cos(q2 + pi/2) is -sin(q2): a factor with a sign
    yield _Writer(RR, q[:3], others)


def slow_expanded(writer, form):
    coeffs, scale = form
    return sp.Add(*[sp.Mul(writer._sympy(v, scale), *[f ** e for f, e in zip(writer.factors, m) if e])
                    for m, v in coeffs.items()])


def slow_combined(writer, form):
    coeffs, scale, subset = form
    factors, _, _ = writer._rest(subset)
    return sp.Add(*[sp.Mul(writer._sympy(v, scale), *[f ** e for f, e in zip(factors, rest) if e],
                           writer._function(subset, odd, m)[0]) for ((odd, m), rest), v in coeffs.items()])


@pytest.mark.parametrize("seed", range(6))
def test_terms_are_built_as_sympy_builds_them(seed):
    """Same object, same argument order (srepr), as sp.Mul and sp.Add give, expanded and combined."""
    rng = random.Random(seed)
    for writer in writers():
        terms = random_terms(rng, 3, len(others), 25, writer.domain)
        expanded = writer.expanded(terms)
        assert sp.srepr(writer.expanded_expr(expanded)) == sp.srepr(slow_expanded(writer, expanded))
        for subset in [(0, 1, 2), (1, 2), (0,)]:
            form = writer.combined(expanded, subset)
            assert sp.srepr(writer.combined_expr(form)) == sp.srepr(slow_combined(writer, form))


@pytest.mark.parametrize("seed", range(6))
def test_counts_are_sympys_counts(seed):
    """The operations counted on a form are sympy.count_ops of the expression built from it."""
    rng = random.Random(100 + seed)
    for writer in writers():
        terms = random_terms(rng, 3, len(others), 12, writer.domain, max_degree=2)
        expanded = writer.expanded(terms)
        assert writer.expanded_ops(expanded) == sp.count_ops(writer.expanded_expr(expanded))
        for subset in [(0, 1, 2), (0, 2)]:
            form, ops = writer._combine(expanded, subset)
            assert ops == sp.count_ops(writer.combined_expr(form))


@pytest.mark.parametrize("names", ["q1:5", "q8:12"])  # q10 comes before q8 in sympy's order of symbols
def test_function_counts_without_building_match_the_built_functions(names):
    """sin(m . q) and cos(m . q): the sign sympy takes out and the operations, for every canonical m
    (first non-zero entry positive) with entries up to 2 in four angles, ties in the signs included."""
    writer = _Writer(QQ, sp.symbols(names, real=True), [])
    assert writer._plain
    subset = (0, 1, 2, 3)
    for m in itertools.product((-2, -1, 0, 1, 2), repeat=4):
        if not any(m) or next(x for x in m if x) < 0:
            continue
        for odd in (False, True):
            f, ops, flipped = writer._function(subset, odd, m)
            assert writer._function_ops(subset, odd, m) == (ops, flipped), (m, odd, f)


@pytest.mark.parametrize("seed", range(8))
def test_a_bounded_combination_stops_only_when_it_cannot_win(seed):
    """With a limit, the combined form is given in full (same form, same count) or refused with a count
    that the full form does reach: the search for the shortest form loses nothing by stopping early."""
    rng = random.Random(200 + seed)
    for writer in writers():
        expanded = writer.expanded(random_terms(rng, 3, len(others), 30, writer.domain))
        full, ops = writer._combine(expanded)
        for limit in (0, ops // 2, ops - 1, ops, ops + 1, 10 * ops):
            form, count = writer._combine(expanded, limit=limit)
            if form is None:
                assert ops >= limit and count > limit
            else:
                assert (form, count) == (full, ops)


@pytest.mark.parametrize("beyond_a_byte", [False, True], ids=["packed", "exponent-beyond-a-byte"])
def test_the_expanded_form_is_the_polynomial_with_every_sine_below_degree_two(beyond_a_byte):
    """s^2 -> 1 - c^2 keeps the value, leaves no sine squared, and both bookkeepings (exponents packed
    in integers, or tuples where an exponent does not fit a byte) give the same terms in the same order."""
    rng = random.Random(int(beyond_a_byte))
    writer = _Writer(QQ, q[:3], others)
    terms = random_terms(rng, 3, len(others), 30, QQ, max_degree=4)
    if beyond_a_byte:
        terms.append(((2, 0, 1, 0, 3, 0, 0, 0, 0, 130), QQ(5, 3)))  # sin(q1)^2 sin(q3) cos(q2)^3 g^130
    coeffs, scale = writer.expanded(terms)
    assert all(e < 2 for m in coeffs for e in m[:3])
    numbers, same_scale = writer._numbers(terms)
    assert list(writer._expanded_tuples(numbers, 3).items()) == list(coeffs.items()) and same_scale == scale
    point = {x: sp.Rational(rng.randint(1, 9), 7) for x in list(q[:3]) + others}
    original = sum(writer._sympy(int(v.numerator) * (scale // int(v.denominator)), scale)
                   * sp.Mul(*[f ** e for f, e in zip(writer.factors, m)]) for m, v in terms)
    assert abs(sp.N((original - writer.expanded_expr((coeffs, scale))).subs(point), 50)) < 1e-30 * (
        1 + abs(sp.N(original.subs(point), 50)))


def test_small_sums_are_built_as_sympy_builds_them():
    """No term, one number, one product, a number and products: the same objects as sp.Add gives."""
    writer = _Writer(QQ, q[:3], others)
    zero, s1, c2g = (0,) * 10, (1,) + (0,) * 9, (0, 0, 0, 0, 1, 0, 0, 0, 0, 1)
    for coeffs in ({}, {zero: 3}, {s1: -2}, {zero: 3, s1: -2, c2g: 1}, {c2g: 5, zero: -1}):
        form = ({m: v for m, v in coeffs.items()}, 1)
        assert sp.srepr(writer.expanded_expr(form)) == sp.srepr(slow_expanded(writer, form))
