"""The regressor recursion: tau = Y(q, qd, qdd) pi, Y from the Newton-Euler code with unit body wrenches.

The outward iteration runs once on the bare chain; each standard parameter's unit body wrench
(:func:`spacedyn.algorithms.newton_euler.standard_wrench`) is carried inward. On tape variables it gives the
numeric Y (:mod:`spacedyn.numeric.regressor`); in the sin/cos ring the symbolic Y and the model in standard
parameters.
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from spacedyn.algorithms.newton_euler import inward, outward, standard_wrench
from spacedyn.core import vec3
from spacedyn.core.expressions import as_expr
from spacedyn.model.inertial import inertia_rows, parameter_names, tool_to_last


def _unit(k):
    return [1 if j == k else 0 for j in range(10)]


def bare_chain(chain):
    """The chain without inertial data (the wrenches come from the unit parameters)."""
    zero3 = (0, 0, 0)
    links = tuple(replace(link, mass=0, com=zero3, inertia=(zero3,) * 3, payload=None) for link in chain.links)
    return replace(chain, links=links)


def regressor_rows(chain, q, qd, qdd, mode, gravity=True, friction=False, payload=False):
    """Y as n rows of scalars (the mode's kind: floats, arrays, tape variables, ring elements), from
    the outward iteration on the bare chain, the inward iteration of unit wrenches of each link, and
    each parameter's body wrench (:func:`~spacedyn.algorithms.newton_euler.standard_wrench`, unit parameter).

    Friction columns need ``mode.sign`` (numeric: 0 within ``REST_BAND``, as ``friction``); the payload's
    columns are link n's times the {T} -> {n} map."""
    n = len(chain.links)
    bare = bare_chain(chain)
    motions, frames = outward(bare, q, qd, qdd, mode, gravity)
    width = 10 * n + 2 * n * bool(friction) + 10 * bool(payload)
    rows = [[0] * width for _ in range(n)]
    for i in range(n):
        sub = replace(bare, links=bare.links[: i + 1])
        head = [replace(m, F=vec3.ZERO, N=vec3.ZERO, payload=None) for m in motions[:i]]
        m_i = motions[i]
        # The inward iteration is linear in link i's wrench: carry the six unit wrenches (F = e_a, then
        # N = e_a, in {i}) inward once, and combine them with each parameter's wrench components.
        basis = []
        for b in range(6):
            e = tuple(1 if k == b else 0 for k in range(6))
            basis.append(inward(sub, head + [replace(m_i, F=e[:3], N=e[3:], payload=None)], frames[: i + 2])[2])
        for k in range(10):
            u = _unit(k)
            force, moment = standard_wrench(tuple(u[6:9]), inertia_rows(u), u[9], m_i.omega, m_i.omega_dot, m_i.v_dot)
            wrench = force + moment
            for j in range(i + 1):
                total = 0
                for b in range(6):
                    if not (_is_zero(wrench[b]) or _is_zero(basis[b][j])):
                        total = total + wrench[b] * basis[b][j]
                rows[j][10 * i + k] = total
    if friction:
        for j in range(n):
            rows[j][10 * n + 2 * j] = qd[j]
            rows[j][10 * n + 2 * j + 1] = mode.sign(qd[j])
    if payload:
        rotation, position = frames[-1]
        start = width - 10
        last = 10 * (n - 1)
        for k in range(10):
            a = tool_to_last(_unit(k), rotation, position)
            for j in range(n):
                total = 0
                for col, coeff in enumerate(a):
                    if not (isinstance(coeff, (int, float)) and coeff == 0):
                        total = total + rows[j][last + col] * coeff
                rows[j][start + k] = total
    return rows


def _is_zero(x) -> bool:
    return isinstance(x, (int, float)) and x == 0


def standard_symbols(robot, friction: bool = False, payload: bool = False) -> list:
    """The sympy Symbols of pi (names of :func:`parameter_names`); ValueError if a robot parameter
    that the geometry or gravity uses has one of these names."""
    names = parameter_names(robot, friction, payload)
    inertial = set()
    for link in robot.links:
        for expr in (link.mass, *link.com, *link.inertia):
            inertial |= {s.name for s in as_expr(expr).free_symbols}
    clash = (set(names) & set(robot.parameters)) & (robot.used_parameters() - inertial)
    if clash:
        raise ValueError(f"{robot.origin}: parameter {sorted(clash)[0]!r} has the name of a standard inertial "
                         "parameter; rename it to derive the model in the standard parameters")
    return [sp.Symbol(name, real=True) for name in names]


def ring_regressor(robot, fold: bool, payload: bool):
    """(trig ring, Y rows as ring elements, q, qd, qdd symbols) of ``robot`` (exact numbers)."""
    from spacedyn.algorithms.symbols import exact_robot, joint_symbols
    from spacedyn.core.trigpoly import TrigRing

    work = exact_robot(robot, fold)
    n = work.dof
    q, qd, qdd = joint_symbols(n)
    chain = bare_chain(work.chain())
    trig = TrigRing(chain, list(q), list(qd), list(qdd))
    ring_chain, inputs, mode = trig.chain(chain), trig.joint_inputs(list(q), chain), trig.mode()
    rows = regressor_rows(ring_chain, inputs, [trig.gen(x) for x in qd], [trig.gen(x) for x in qdd], mode,
                          payload=payload)
    return trig, rows, (q, qd, qdd), work


def symbolic_regressor(robot, friction: bool = False, payload: bool = False, fold: bool = False):
    """Y (n x P sympy Matrix) in q1.., qd1.., qdd1.. and the robot's non-inertial parameters (the
    geometry's and gravity's; their values with ``fold=True``), each entry in the shortest exact form
    of :func:`spacedyn.tidy`. Columns as :func:`parameter_names`; friction columns qd_j, sign(qd_j) (sympy's
    sign; numerically 0 for |qd_j| <= ``REST_BAND``)."""
    trig, rows, (q, qd, qdd), _ = ring_regressor(robot, fold, payload)
    n = robot.dof
    Y = sp.Matrix([[trig.to_best(x) for x in row] for row in rows])
    if friction:
        extra = sp.zeros(n, 2 * n)
        for j in range(n):
            extra[j, 2 * j], extra[j, 2 * j + 1] = qd[j], sp.sign(qd[j])
        at = 10 * n
        Y = Y[:, :at].row_join(extra).row_join(Y[:, at:])
    return Y


def _split(trig, poly, qd, qdd):
    """A ring element of Y into (G part, V part, [M_j parts]) by its degree in the rates and accelerations."""
    ring, n = trig.ring, len(qd)
    if not hasattr(poly, "terms"):
        return (poly, 0, [0] * n)
    qd_idx = [trig._index[s] for s in qd]
    qdd_idx = [trig._index[s] for s in qdd]
    g_part, v_part, m_parts = {}, {}, [dict() for _ in range(n)]
    for monom, coeff in poly.terms():
        acc = [monom[k] for k in qdd_idx]
        if any(acc):
            j = next(j for j, e in enumerate(acc) if e)
            m = list(monom)
            m[qdd_idx[j]] = 0
            m_parts[j][tuple(m)] = coeff
        elif any(monom[k] for k in qd_idx):
            v_part[monom] = coeff
        else:
            g_part[monom] = coeff
    make = lambda d: ring.from_dict(d) if d else 0  # noqa: E731
    return make(g_part), make(v_part), [make(d) for d in m_parts]


def model_from_regressor(robot, fold: bool = False, shortest: bool = True):
    """(M, V, G, standard symbols, a function giving Y) for :func:`spacedyn.derive` with
    ``inertial="symbols"``: Y in the ring once (free of the inertial parameters), then every entry of
    M, V, G the sum over the standard parameters p_k of p_k times its Y coefficient (shortest exact
    form; with ``shortest=False`` the expanded form, sin^2 reduced, which skips the search for
    combined forms). Link n carries the payload."""
    trig, rows, (q, qd, qdd), work = ring_regressor(robot, fold, payload=False)
    n = robot.dof
    symbols = standard_symbols(robot)
    split = [[_split(trig, x, list(qd), list(qdd)) for x in row] for row in rows]
    best = {}

    def term(poly):
        if isinstance(poly, int):
            return sp.Integer(poly)
        if not poly:
            return sp.Integer(0)
        key = tuple(sorted(poly.items()))
        if key not in best:
            best[key] = trig.to_best(poly) if shortest else trig.to_expr(poly)
        return best[key]

    def combine(parts):
        return sp.Add(*[symbols[k] * term(p) for k, p in enumerate(parts) if not (isinstance(p, int) or p == 0)])

    G = sp.Matrix([combine([cell[0] for cell in split[i]]) for i in range(n)])
    V = sp.Matrix([combine([cell[1] for cell in split[i]]) for i in range(n)])
    M = sp.zeros(n, n)
    for i in range(n):
        for j in range(i + 1):
            M[i, j] = M[j, i] = combine([cell[2][j] for cell in split[i]])
    return M, V, G, symbols, lambda: sp.Matrix([[term(x) for x in row] for row in rows])
