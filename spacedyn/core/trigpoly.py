"""Fast exact expansion of the symbolic recursion in a polynomial ring.

Expanding the nested sympy output of the recursion is what makes a naive
derivation take minutes. Instead the recursion is run directly on elements of
a sparse polynomial ring (:mod:`sympy.polys.rings`) whose generators are
s_i = sin(x_i), c_i = cos(x_i) of each revolute joint angle x_i = q_i + theta_i,
the prismatic joint variables, the joint rates and accelerations and the robot's
parameters. Every product is then expanded as it is formed. At the end an entry
is written two ways, both exact and canonical:

- *expanded*: s_i^2 reduced to 1 - c_i^2 (``L2*g*m2*cos(q1)*cos(q2)/2 - ...``);
- *combined*: each monomial prod s_i^a_i c_i^b_i is a finite Fourier sum
  (product to sum), so the entry is a sum of cos(k . x) and sin(k . x) over integer
  vectors k, collected (``L2*g*m2*cos(q1 + q2)/2``); or the same in the angles of a
  group of consecutive parallel joints only, the other angles left as products
  (PUMA 560: ``sin(q5)*cos(q4)*cos(q2 + q3)``);

and :meth:`TrigRing.to_best` keeps the one with the fewest operations (as
``sympy.count_ops`` counts them, counted on the forms before any is built).
:func:`rewrite` does the same for any sympy expression (``spacedyn.tidy``). The
rewriting is exact linear algebra on the coefficients, not a search (no ``trigsimp``).
"""

from __future__ import annotations

import bisect
import math
from dataclasses import replace
from fractions import Fraction
from functools import cached_property, lru_cache

import sympy as sp
from sympy.core.add import _addsort
from sympy.core.basic import _args_sortkey
from sympy.polys.domains import QQ, RR
from sympy.polys.polyerrors import CoercionFailed, PolynomialError
from sympy.polys.rings import ring

from spacedyn.core.expressions import as_expr
from spacedyn.core.scalars import Mode

#: in floating point (RR), coefficients below this fraction of an entry's largest are round-off of 0
ROUND_OFF = 1e-12
_BYTE = 128  # exponents below this are packed one per byte (see _Writer.expanded)


class _Angle:
    """Placeholder for a revolute joint angle; ``mode.sin``/``mode.cos`` map it to s_i, c_i."""

    __slots__ = ("index",)

    def __init__(self, index):
        self.index = index

    def __add__(self, other):
        if other != 0:  # the ring chain has its theta offsets moved into the angle
            raise ValueError("offsets are folded into the angle")
        return self

    __radd__ = __add__


class TrigRing:
    """The ring for one robot chain, and the conversions to and from sympy expressions.

    The coefficients are exact rationals (QQ) when every value of the chain is a polynomial
    in the parameters with rational coefficients, else floating-point numbers (RR): a twist
    of 0.3 rad makes cos(3/10) a coefficient. A value that is not a polynomial in the
    parameters at all (sqrt(L1)) raises ValueError: the caller expands the slow way.
    """

    def __init__(self, chain, q, qd, qdd):
        self.angles = [qi + link.theta for qi, link in zip(q, chain.links) if link.revolute]
        self.s = [sp.Dummy(f"s{k}") for k in range(len(self.angles))]
        self.c = [sp.Dummy(f"c{k}") for k in range(len(self.angles))]
        values = [as_expr(v) for link in chain.links for v in _values(link)]
        values += [as_expr(v) for v in _values(chain.tool)] if chain.tool is not None else []
        values += [as_expr(v) for v in chain.gravity]
        params = set()
        for v in values:
            params |= v.free_symbols
        params = sorted(params, key=sp.default_sort_key)
        if not all(v.is_polynomial(*params) for v in values):
            raise ValueError("a value of the chain is not a polynomial in the parameters")
        prismatic = [qi for qi, link in zip(q, chain.links) if not link.revolute]
        self.gens = self.s + self.c + prismatic + list(qd) + list(qdd) + params
        self.k = len(self.angles)
        self.groups = _parallel_groups(chain)
        self._index = {g: j for j, g in enumerate(self.gens)}
        self.domain = QQ if all(_is_rational_polynomial(v) for v in values) else RR
        self.ring, *self.generators = ring(self.gens, self.domain)

    def lift(self, value):
        """A chain value (number or polynomial in the parameters) as a ring element."""
        value = as_expr(value)
        if not self.domain.is_Exact:
            value = value.evalf()
        try:
            return self.ring.from_expr(value) if value.free_symbols else self.ring(self.domain.convert(value))
        except CoercionFailed as exc:
            raise ValueError(f"{value} is not in the ring: {exc}") from None

    def gen(self, symbol):
        return self.generators[self._index[symbol]]

    def chain(self, chain):
        """The chain with every value lifted into the ring and revolute offsets folded into the angles."""
        # theta enters only through the angle x_i = q_i + theta_i of a revolute joint, which is folded into
        # its angle token (see joint_inputs); a prismatic row (and the tool) uses ct, st instead
        bare = replace(chain, links=tuple(replace(link, theta=0) for link in chain.links),
                       tool=None if chain.tool is None else replace(chain.tool, theta=0))
        return bare.map(self.lift)

    def mode(self):
        s = dict(enumerate(self.generators[: self.k]))
        c = dict(enumerate(self.generators[self.k: 2 * self.k]))
        return Mode(True, None, lambda a: s[a.index], lambda a: c[a.index], None)

    def joint_inputs(self, q, chain):
        """Ring stand-ins for q: an angle token per revolute joint, the generator per prismatic joint."""
        out, k = [], 0
        for qi, link in zip(q, chain.links):
            if link.revolute:
                out.append(_Angle(k))
                k += 1
            else:
                out.append(self.gen(qi))
        return out

    def _terms(self, poly):
        if hasattr(poly, "terms"):
            return poly.terms()
        return [((0,) * len(self.gens), self.domain.convert(poly))] if poly != 0 else []

    @cached_property
    def _writer(self):
        return _Writer(self.domain, self.angles, self.gens[2 * self.k:])

    def to_expr(self, poly):
        """The expanded form: sin^2 reduced to 1 - cos^2, float round-off dropped, as a sympy expression."""
        return self._writer.expanded_expr(self._writer.expanded(self._terms(poly)))

    def to_best(self, poly):
        """The shortest (by the operation count of ``sympy.count_ops``) of the expanded form, the form
        combined in every angle and the forms combined in a group of parallel joints; exact either way."""
        return self._writer.best(self._terms(poly), self.groups)


# ------------------------------------------------------------------------------------------------
# The two forms of a polynomial in s_i = sin(x_i), c_i = cos(x_i) and other generators
# ------------------------------------------------------------------------------------------------
# ``terms`` is a list of (monom, coeff): monom[:k] the exponents of s_1..s_k, monom[k:2k] those
# of c_1..c_k, monom[2k:] those of the other generators (``rest``); coeff in ``domain`` (a field).
# The arithmetic runs on Python numbers: rationals as integers over one common denominator, floats
# as floats (sympy's own rational and real types are much slower); other domains as they are.

class _Writer:
    """Writes polynomials in sin/cos of ``angles`` and ``rest`` generators as sympy expressions."""

    def __init__(self, domain, angles, rest):
        self.domain, self.angles, self.rest = domain, list(angles), list(rest)
        self.k = len(self.angles)
        sin = [sp.sin(x) for x in self.angles]
        cos = [sp.cos(x) for x in self.angles]
        self.factors = sin + cos + self.rest
        self.kind = "int" if domain == QQ else "float" if domain == RR else "generic"
        # sin(m . x) of plain joint symbols is counted without being built (see _function_ops)
        self._plain = all(x.is_Symbol for x in self.angles)
        self._angle_order = {j: r for r, j in enumerate(sorted(range(self.k), key=lambda j: sp.default_sort_key(
            self.angles[j])))}
        # a factor is a number times a symbol or a function (cos(q2 + pi/2) is -sin(q2)): kept apart, so a
        # term is built without sp.Mul (see _product); anything else leaves the building to sp.Mul
        split = [f.as_coeff_Mul() for f in self.factors]
        self._fast = self.kind != "generic" and all(b.is_Symbol or isinstance(b, sp.Function) for _, b in split)
        self._signs = [c for c, _ in split]
        self._bases = [b for _, b in split]
        # in a product the sign of -sin(q2) joins the coefficient's: it costs no operation of its own
        self._negates = [c == -1 for c, _ in split]
        self.factor_ops = [sp.count_ops(b if c == -1 else f) for f, (c, b) in zip(sin + cos, split)] + [0] * len(self.rest)
        self._functions: dict = {}
        self._function_counts: dict = {}
        self._rests: dict = {}
        self._powers: dict = {}
        self._rank: dict = {}
        self._reductions: dict = {}
        self._every = range(len(self.factors))
        self._monomials: dict = {}  # exponents over every factor -> _monomial

    # -- numbers ---------------------------------------------------------------------------------
    def _numbers(self, terms):
        """(terms with Python-number coefficients, their common denominator)."""
        if self.kind == "int":
            scale = 1
            for _, c in terms:
                scale = math.lcm(scale, int(c.denominator))
            return [(m, int(c.numerator) * (scale // int(c.denominator))) for m, c in terms], scale
        if self.kind == "float":
            return [(m, float(c)) for m, c in terms], 1
        return list(terms), 1

    def _integer(self, n):
        return n if self.kind != "generic" else self.domain.convert(n)

    def _clean(self, coeffs: dict) -> dict:
        if self.kind == "float" and coeffs:
            big = max(abs(v) for v in coeffs.values())
            return {m: v for m, v in coeffs.items() if abs(v) > ROUND_OFF * big}
        return {m: v for m, v in coeffs.items() if v}

    def _sympy(self, value, scale):
        if self.kind == "int":
            return sp.Rational(value, scale)
        if self.kind == "float":
            return sp.Float(value)
        return self.domain.to_sympy(value)

    def _coefficient_ops(self, value, scale, has_factors):
        """(operations of the coefficient, negative?) as sympy.count_ops counts them in a product."""
        if self.kind == "int":
            g = math.gcd(value, scale)
            p, q = abs(value) // g, scale // g
            return (p != 1 and has_factors) + (q != 1), value < 0
        if self.kind == "float":
            return (abs(value) != 1 and has_factors), value < 0
        c = self.domain.to_sympy(value)
        negative = c.as_coeff_Mul()[0] < 0
        return sp.count_ops(-c if negative else c) + (has_factors and c not in (1, -1)), negative

    @staticmethod
    def _sum_ops(counts):
        """Operations of a sum of terms given as (operations of the term, negative?)."""
        if not counts:
            return 0
        negative = sum(1 for _, neg in counts if neg)
        return sum(c for c, _ in counts) + len(counts) - 1 + (negative == len(counts))

    # -- the expanded form -----------------------------------------------------------------------
    def expanded(self, terms):
        """({monom: coeff}, scale): s^(2p + r) = s^r (1 - c^2)^p joint by joint (every s of degree <= 1)."""
        terms, scale = self._numbers(terms)
        k = self.k
        if not terms or not k or max(max(m) for m, _ in terms) >= _BYTE:
            return self._expanded_tuples(terms, k), scale
        # The reduction adds up many more terms than it keeps (they cancel), so the monomials are packed
        # into integers, one byte per exponent: a product of monomials is then a sum of integers.
        width = len(terms[0][0])
        out: dict = {}
        for monom, coeff in terms:
            key = int.from_bytes(bytes(monom), "little")
            sines = monom[:k]
            if max(sines) < 2:  # most monomials: nothing to reduce
                out[key] = out[key] + coeff if key in out else coeff
                continue
            for shift, factor in self._reduction(sines):
                at, cf = key + shift, coeff * factor
                out[at] = out[at] + cf if at in out else cf
        return self._clean({tuple(key.to_bytes(width, "little")): v for key, v in out.items()}), scale

    def _expanded_tuples(self, terms, k):
        """:meth:`expanded` on tuples, for exponents too large to pack in a byte."""
        out: dict = {}
        for monom, coeff in terms:
            sines = monom[:k]
            if not k or max(sines) < 2:
                out[monom] = out[monom] + coeff if monom in out else coeff
                continue
            cosines, rest = monom[k:2 * k], monom[2 * k:]
            for reduced, added, factor in self._reduction(sines, packed=False):
                key = reduced + tuple(c + a for c, a in zip(cosines, added)) + rest
                cf = coeff * factor
                out[key] = out[key] + cf if key in out else cf
        return self._clean(out)

    def _reduction(self, sines, packed=True):
        """s^sines as a sum of factor * s^reduced c^added (every exponent of s <= 1), cached: as
        (reduced, added, factor), or, ``packed``, as (the change of the packed monomial, factor)."""
        found = self._reductions.get(sines)
        if found is None:
            k = self.k
            expansions = [(list(sines), [0] * k, 1)]
            for j in range(k):
                p, r = divmod(sines[j], 2)
                if p == 0:
                    continue
                grown = []
                for s_, c_, f in expansions:
                    for t in range(p + 1):
                        s2, c2 = list(s_), list(c_)
                        s2[j] = r
                        c2[j] += 2 * t
                        grown.append((s2, c2, f * math.comb(p, t) * (-1) ** t))
                expansions = grown
            found = [(tuple(s_), tuple(c_), self._integer(f)) for s_, c_, f in expansions]
            before = int.from_bytes(bytes(sines), "little")
            shifts = [(int.from_bytes(bytes(s_ + c_), "little") - before, f) for s_, c_, f in found]
            found = self._reductions[sines] = (found, shifts)
        return found[1] if packed else found[0]

    def expanded_ops(self, form) -> int:
        coeffs, scale = form
        counts = []
        for monom, v in coeffs.items():
            nf = sum(1 for e in monom if e)
            ops = max(nf - 1, 0) + sum(self.factor_ops[j] + (e > 1) for j, e in enumerate(monom) if e)
            c, neg = self._coefficient_ops(v, scale, nf > 0)
            flips = sum(e for j, e in enumerate(monom) if e % 2 and self._negates[j])
            counts.append((ops + c, neg ^ (flips % 2 == 1)))
        return self._sum_ops(counts)

    def expanded_expr(self, form):
        coeffs, scale = form
        terms = [self._product(self._sympy(v, scale), self._every, m) for m, v in coeffs.items()]
        return _sum_of_distinct(terms) if self._fast else sp.Add(*terms)

    # -- building sympy terms --------------------------------------------------------------------
    # sp.Mul spends most of its time finding out what is known here already: the factors are distinct
    # powers of distinct generators and the coefficient is a number. A term is built in the canonical
    # form sp.Mul gives (the number first, the factors in sympy's order), so it is the same object.
    def _product(self, coeff, at, exponents, function=None):
        """coeff * prod(factors[at[i]] ** exponents[i]) * function, as sp.Mul builds it; ``coeff`` a number,
        ``function`` None, 1 or a sine or cosine."""
        if not self._fast or not (function is None or function == 1 or isinstance(function, sp.Function)):
            factors = [self.factors[i] ** e for i, e in zip(at, exponents) if e]
            return sp.Mul(coeff, *factors, *(() if function is None else (function,)))
        every = at is self._every
        known = self._monomials.get(exponents) if every else None
        if known is None:
            known = self._monomial(at, exponents)
            if every:
                self._monomials[exponents] = known
        factors, sign = known
        factors = list(factors)
        if sign is not sp.S.One:
            coeff *= sign
        if function is not None and function != 1:
            keys = [_args_sortkey(f) for f in factors]
            factors.insert(bisect.bisect(keys, _args_sortkey(function)), function)
        if coeff is not sp.S.One:
            factors.insert(0, coeff)
        if not factors:
            return coeff
        return sp.Mul._from_args(factors, True) if len(factors) > 1 else factors[0]

    def _monomial(self, at, exponents):
        """(the powers factors[at[i]] ** exponents[i] in sympy's order, the product of their signs)."""
        factors, sign = [], sp.S.One
        for i, e in zip(at, exponents):
            if e:
                key = (i, e)
                power = self._powers.get(key)
                if power is None:
                    power = self._powers[key] = self._bases[i] ** e
                    self._rank = {p: r for r, p in enumerate(sorted(set(self._powers.values()), key=_args_sortkey))}
                factors.append(power)
                if self._signs[i] is not sp.S.One:
                    sign *= self._signs[i] ** e
        factors.sort(key=self._rank.__getitem__)
        return tuple(factors), sign

    # -- the combined form -----------------------------------------------------------------------
    def combined(self, expanded, subset=None):
        """({((odd, m), rest): coeff}, scale, subset): the sum over canonical integer vectors m of
        cos(m . x) (odd False) or sin(m . x) (odd True), x the angles of ``subset`` (indices; default
        all), times polynomials in the other generators (the sines and cosines of the other angles
        among them, as in the expanded form). Computed from the expanded form: the same function,
        with fewer and lower-degree monomials than the raw terms."""
        return self._combine(expanded, subset)[0]

    def _combine(self, expanded, subset=None, limit=None):
        """(the combined form, its operations as sympy.count_ops counts them); (None, a count >= limit)
        as soon as the count is known to reach ``limit``.

        The form is found block by block, a block being the monomials with one ``rest`` and one parity
        of the degree in each angle of ``subset``: a monomial of degree d_j in angle j gives only
        frequencies m_j = d_j mod 2, so terms of different blocks never meet, and the operations of the
        blocks done so far bound those of the whole form from below. (In floating point, round-off is
        judged against the whole entry: every block is done first.)
        """
        coeffs, scale = expanded
        k = self.k
        subset = tuple(range(k)) if subset is None else tuple(subset)
        trig_at = [j for j in subset] + [k + j for j in subset]
        inside = set(trig_at)
        rest_at = [i for i in range(len(self.factors)) if i not in inside]
        half = len(subset)
        blocks: dict = {}
        top = 0
        for monom, coeff in coeffs.items():
            trig = tuple(monom[i] for i in trig_at)
            top = max(top, sum(trig))
            parity = tuple((trig[j] + trig[half + j]) % 2 for j in range(half))
            key = (tuple(monom[i] for i in rest_at), parity, sum(trig[:half]) % 2 == 1)
            blocks.setdefault(key, []).append((trig, coeff))
        if self.kind == "int":
            scale *= 2 ** top  # every weight is an integer over 2^(degree of its monomial in s, c)
        bounded = limit is not None and self.kind != "float"
        out, counts, partial = {}, [], 0
        for (rest, _, odd), items in sorted(blocks.items(), key=lambda block: -len(block[1])):
            bucket: dict = {}
            for trig, coeff in items:
                for m, w in self._weights(trig, top):
                    bucket[m] = bucket[m] + w * coeff if m in bucket else w * coeff
            block = {((odd, m), rest): v for m, v in bucket.items()}
            if not bounded:
                out.update(block)
                continue
            block = self._clean(block)
            out.update(block)
            for count in self._term_ops(block, scale, subset):
                counts.append(count)
                partial += count[0] + 1  # at most one more than the sum's own count
            if partial > limit:
                return None, partial
        if not bounded:
            out = self._clean(out)
            counts = list(self._term_ops(out, scale, subset))
        return (out, scale, subset), self._sum_ops(counts)

    def _weights(self, trig, top):
        """_fourier(trig) with weights in the domain's numbers: integers over 2^top, floats, or elements."""
        if self.kind == "int":
            return _fourier_scaled(trig, top)
        if self.kind == "float":
            return [(m, w.numerator / w.denominator) for m, w in _fourier(trig)]
        return [(m, self.domain.convert(w.numerator) / self.domain.convert(w.denominator)) for m, w in _fourier(trig)]

    def _term_ops(self, coeffs, scale, subset):
        """(operations, negative?) of each term of a combined form, as :meth:`_sum_ops` takes them."""
        _, rest_ops, at = self._rest(subset)
        for ((odd, m), rest), v in coeffs.items():
            f_ops, flipped = self._function_ops(subset, odd, m)
            nf = sum(1 for e in rest if e) + any(m)
            ops = max(nf - 1, 0) + f_ops + sum(rest_ops[i] + (e > 1) for i, e in enumerate(rest) if e)
            c, neg = self._coefficient_ops(v, scale, nf > 0)
            flips = sum(1 for i, e in enumerate(rest) if e % 2 and self._negates[at[i]])
            yield ops + c, neg ^ flipped ^ (flips % 2 == 1)

    def _rest(self, subset):
        """(factors, their operations, their indices) of the generators outside ``subset``'s sines and cosines."""
        cached = self._rests.get(subset)
        if cached is None:
            inside = set(subset) | {self.k + j for j in subset}
            at = [i for i in range(len(self.factors)) if i not in inside]
            cached = self._rests[subset] = ([self.factors[i] for i in at], [self.factor_ops[i] for i in at], at)
        return cached

    def _function(self, subset, odd, m):
        """(sympy factor, operations, sign flipped?) for cos(m . x) or sin(m . x); (1, 0, False) for m = 0.
        sympy writes some with a minus sign: sin(q3 - q4 - q5) is -sin(-q3 + q4 + q5), cos(q2 + pi/2) -sin(q2)."""
        key = (subset, odd, m)
        cached = self._functions.get(key)
        if cached is None:
            if any(m):
                angles = [self.angles[j] for j in subset]
                f = (sp.sin if odd else sp.cos)(sp.Add(*[mj * x for mj, x in zip(m, angles) if mj]))
                negative = f.as_coeff_Mul()[0] < 0
                cached = (f, sp.count_ops(-f if negative else f), negative)
            else:
                cached = (sp.Integer(1), 0, False)
            self._functions[key] = cached
        return cached

    def _function_ops(self, subset, odd, m):
        """(operations, sign flipped?) of :meth:`_function`, found without building the function when the
        angles are plain symbols (the argument is then sum m_j q_j): sympy takes the sign out of an argument
        with more negative than positive terms (cos(-x) = cos(x), sin(-x) = -sin(x)), and of one with as many
        of each whose first term (its angle first in sympy's order of symbols) is negative; the argument
        costs one operation per term after the first and one per |m_j| > 1."""
        if not self._plain:
            return self._function(subset, odd, m)[1:]
        key = (subset, odd, m)
        cached = self._function_counts.get(key)
        if cached is None:
            terms = [mj for mj in m if mj]
            if not terms:
                cached = (0, False)
            else:
                negative = sum(1 for mj in terms if mj < 0)
                if 2 * negative == len(terms):  # a tie: the sign of the term sympy writes first decides
                    flip = min((self._angle_order[j], mj) for mj, j in zip(m, subset) if mj)[1] < 0
                else:
                    flip = 2 * negative > len(terms)
                cached = (1 + len(terms) - 1 + sum(1 for mj in terms if abs(mj) > 1), flip and odd)
            self._function_counts[key] = cached
        return cached

    def combined_expr(self, form):
        coeffs, scale, subset = form
        _, _, at = self._rest(subset)
        terms, functions = [], {}
        for ((odd, m), rest), v in coeffs.items():
            f, _, flipped = self._function(subset, odd, m)
            functions[odd, m] = f
            c = self._sympy(v, scale)
            terms.append(self._product(-c if flipped else c, at, rest, -f if flipped else f))
        # distinct (function, rest) pairs unless an angle's offset made two frequencies one function
        distinct = self._fast and len(set(functions.values())) == len(functions)
        return _sum_of_distinct(terms) if distinct else sp.Add(*terms)

    def best(self, terms, groups=()):
        """The form with the fewest operations (sympy.count_ops, counted on the forms): expanded,
        combined in the angles of one of ``groups`` only, in those of all the groups, or in every
        angle; the first of these on a tie."""
        expanded = self.expanded(terms)
        best, ops = None, self.expanded_ops(expanded)
        candidates = [tuple(range(self.k))]
        if groups:
            candidates = [tuple(g) for g in groups] + ([tuple(sorted(set().union(*groups)))] if len(groups) > 1
                                                       else []) + candidates
        seen = set()
        for subset in candidates:
            if not subset or subset in seen:
                continue
            seen.add(subset)
            form, count = self._combine(expanded, subset, limit=ops)
            if form is not None and count < ops:
                best, ops = form, count
        return self.expanded_expr(expanded) if best is None else self.combined_expr(best)


def _sum_of_distinct(terms):
    """sp.Add(*terms) for canonical terms of distinct monomials (none zero, none a sum, no two with the
    same non-numeric part), built as sp.Add builds it (the number first, the rest in sympy's order)
    without its flattening, which takes every term apart and builds it again to find like terms."""
    numbers = [t for t in terms if t.is_Number]
    if len(numbers) > 1:
        return sp.Add(*terms)
    others = [t for t in terms if not t.is_Number]
    if len(others) + len(numbers) < 2:
        return (others + numbers)[0] if terms else sp.S.Zero
    _addsort(others)
    return sp.Add._from_args(numbers + others, is_commutative=True)


@lru_cache(maxsize=65536)
def _fourier_scaled(trig: tuple, top: int) -> tuple:
    """_fourier(trig) with each weight an integer over 2^top (top >= the degree of the monomial)."""
    return tuple((m, w.numerator * (2 ** top // w.denominator)) for m, w in _fourier(trig))


@lru_cache(maxsize=None)
def _one_angle(a: int, b: int) -> tuple:
    """sin^a cos^b = (-i)^a 2^-(a+b) sum_m N_m e^(i m x): the integers ((m, N_m), ...)."""
    out: dict = {}
    for t in range(b + 1):          # cos^b = 2^-b sum_t C(b, t) e^(i (2t - b) x)
        for u in range(a + 1):      # sin^a = (2i)^-a sum_u C(a, u) (-1)^(a - u) e^(i (2u - a) x)
            m = 2 * t - b + 2 * u - a
            out[m] = out.get(m, 0) + math.comb(b, t) * math.comb(a, u) * (-1) ** (a - u)
    return tuple((m, v) for m, v in sorted(out.items()) if v)


@lru_cache(maxsize=65536)
def _fourier(trig: tuple) -> tuple:
    """prod_j sin^a_j cos^b_j (trig = (a_1..a_k, b_1..b_k)) as ((m, w), ...) over canonical integer
    vectors m (m = 0 or its first non-zero entry positive): sum_m w_m cos(m . x) when sum a_j is even,
    sum_m w_m sin(m . x) when it is odd, w_m a Fraction over 2^(sum a_j + b_j)."""
    k = len(trig) // 2
    a, b = trig[:k], trig[k:]
    total_sin = sum(a)
    # (-i)^A sum_m N_m e^(i m.x) with N_-m = (-1)^A N_m: pairs m, -m give 2 N_m cos(m.x) (A even) or
    # 2 N_m sin(m.x) (A odd), with the sign of (-i)^A folded in: A = 0, 1 mod 4 give +, A = 2, 3 give -.
    sign = 1 if total_sin % 4 in (0, 1) else -1
    scale = 2 ** (sum(a) + sum(b))
    per = [_one_angle(a[j], b[j]) for j in range(k)]
    out = []

    def walk(j, m, num, started):
        if j == k:
            out.append((m, Fraction(sign * num * (2 if started else 1), scale)))
            return
        for mj, nj in per[j]:
            if started or mj >= 0:
                walk(j + 1, m + (mj,), num * nj, started or mj != 0)

    walk(0, (), 1, False)
    return tuple((m, w) for m, w in out if w)


# ------------------------------------------------------------------------------------------------
# Any sympy expression (spacedyn.tidy)
# ------------------------------------------------------------------------------------------------

def rewrite(expr):
    """The shorter of the expanded and the combined form of ``expr`` in sin/cos of its angles.

    Sines and cosines of integer combinations of symbols (``sin(q1 + q2)``, ``cos(2*q1)``) are
    first expanded into sines and cosines of the symbols, so that every angle is independent and
    both forms are canonical; a sine or cosine of anything else (``cos(q1 + 2/5)``) is one more angle.
    Returns None when ``expr`` is not a polynomial in those sines and cosines (``1/cos(q1)``).
    """
    expr = as_expr(expr)
    atoms = {t for t in expr.atoms(sp.sin, sp.cos) if t.args[0].free_symbols}  # sin(pi/7) is a number
    expand = {t: sp.expand_trig(t) for t in atoms if _integer_combination(t.args[0]) and not t.args[0].is_Symbol}
    if expand:
        expr = expr.xreplace(expand)
        atoms = {t for t in expr.atoms(sp.sin, sp.cos) if t.args[0].free_symbols}
    angles = sorted({t.args[0] for t in atoms}, key=sp.default_sort_key)
    k = len(angles)
    s = [sp.Dummy(f"s{j}") for j in range(k)]
    c = [sp.Dummy(f"c{j}") for j in range(k)]
    forward = {}
    for x, sj, cj in zip(angles, s, c):
        forward[sp.sin(x)] = sj
        forward[sp.cos(x)] = cj
    body = expr.xreplace(forward)
    others = sorted(body.free_symbols - set(s) - set(c), key=sp.default_sort_key)
    if k == 0:
        return sp.expand(expr)
    try:
        try:
            poly = sp.Poly(body, *s, *c, *others)
        except PolynomialError:  # sqrt(L1), 1/L1: coefficients in the other symbols, exact
            poly, others = sp.Poly(body, *s, *c), []
    except PolynomialError:  # 1/cos(x): not a polynomial in the sines and cosines
        return None
    if not poly.domain.is_Field:
        poly = poly.set_domain(poly.domain.get_field())
    return _Writer(poly.domain, angles, others).best(list(poly.as_dict(native=True).items()))


def _integer_combination(x) -> bool:
    """x = sum n_i y_i with integers n_i and symbols y_i (no constant term)."""
    parts = sp.Add.make_args(x)
    for part in parts:
        coeff, rest = part.as_coeff_Mul()
        if not (coeff.is_Integer and rest.is_Symbol):
            return False
    return True


def _parallel_groups(chain) -> list:
    """Runs of two or more consecutive revolute joints with parallel axes (alpha = 0 or pi between
    them: sin alpha exactly 0), as lists of angle indices. Their angles add up (the second link
    turns by q_i + q_(i+1) in the common plane): PUMA 560 joints 2 and 3, a planar arm's every joint."""
    groups, run, k = [], [], 0
    previous_revolute = False
    for link in chain.links:
        if link.revolute:
            if previous_revolute and as_expr(link.sa) == 0:
                run.append(k)
            else:
                if len(run) > 1:
                    groups.append(run)
                run = [k]
            k += 1
        else:
            if len(run) > 1:
                groups.append(run)
            run = []
        previous_revolute = link.revolute
    if len(run) > 1:
        groups.append(run)
    return groups


def _values(link):
    yield from (link.a, link.ca, link.sa, link.d, link.ct, link.st, link.mass, link.viscous, link.coulomb)
    yield from link.com
    for row in link.inertia:
        yield from row
    if link.payload is not None:
        mass, com, inertia = link.payload
        yield mass
        yield from com
        for row in inertia:
            yield from row


def _is_rational_polynomial(value) -> bool:
    """A polynomial in its symbols whose every constant is rational (no Float, sqrt(3), cos(3/10))."""
    try:
        return sp.Poly(value, *sorted(value.free_symbols, key=sp.default_sort_key)).domain in (sp.ZZ, sp.QQ) \
            if value.free_symbols else bool(value.is_Rational)
    except PolynomialError:
        return False
