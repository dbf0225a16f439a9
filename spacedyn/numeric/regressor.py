"""The dynamic regressor: tau = Y(q, qd, qdd) pi, linear in the standard inertial parameters.

Parameter order (Khalil's, as SymPyBotics and OpenSYMORO use). Per link i, ten numbers, all in
the link frame {i}:

    XXi, XYi, XZi, YYi, YZi, ZZi   inertia tensor about the origin of {i}, {i} axes [kg m^2]
                                   (tensor entries, URDF sign convention: XY = -sum m x y)
    MXi, MYi, MZi                  first moments m c [kg m], c the centre of mass in {i}
    Mi                             mass [kg]

so that pi = [link 1 (10), ..., link n (10)]; with ``friction=True`` then FVi (viscous
[N m s/rad or N s/m]) and FCi (Coulomb [N m or N]) joint by joint: [FV1, FC1, ..., FVn, FCn];
with ``payload=True`` finally the payload's ten, named XXp ... Mp, in the *tool frame* {T}
(inertia about the origin of {T}, first moments of its centre of mass in {T}; {T} is {n}
without a tool frame). Without ``payload=True`` a payload the robot carries is lumped into link n
(it is a second body of link n), so Y pi = inverse_dynamics always holds.

Y comes from the library's own recursion (:mod:`spacedyn.algorithms.newton_euler`): the outward iteration
once on the bare chain, then for each parameter a unit body wrench
(:func:`~spacedyn.algorithms.newton_euler.standard_wrench`) carried inward. Traced onto the tape it gives
compiled numeric Y for one state or a batch; run in the sin/cos ring it gives the symbolic Y."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import sympy as sp

from spacedyn.algorithms.regressor import regressor_rows, ring_regressor
from spacedyn.backends.dispatch import TAPE_MODE, Kernel, run
from spacedyn.core import tape as tp
from spacedyn.core.scalars import prepare
from spacedyn.model.inertial import parameter_count, parameter_names


def _key(friction, payload) -> str:
    return "Y" + ("_" if friction or payload else "") + ("f" if friction else "") + ("p" if payload else "")


def _record(robot, key):
    """(tape, outputs, signature) of Y for the function ``key`` (see :func:`_key`), row by row."""
    flags = key[2:]
    tape, n = tp.Tape(), robot.dof
    q, qd, qdd = tape.inputs("q", n), tape.inputs("qd", n), tape.inputs("qdd", n)
    rows = regressor_rows(robot.chain(), q, qd, qdd, TAPE_MODE, friction="f" in flags, payload="p" in flags)
    return tape, [x for row in rows for x in row], ["q", "qd", "qdd"]


def _kernel(key):
    """The :class:`~spacedyn.backends.dispatch.Kernel` of Y ``key``: (n, P) from the outputs row by row."""
    return Kernel(name=key, tape=key, record=lambda robot: _record(robot, key),
                  inputs=(("q", None), ("qd", None), ("qdd", None)), stems={"q": "q", "qd": "qd", "qdd": "qdd"},
                  shape=lambda n, count: (n, count // n))


#: The kernels of :func:`regressor` (names Y, Y_f, Y_p, Y_fp: with friction, payload, both).
KERNELS = {key: _kernel(key) for key in ("Y", "Y_f", "Y_p", "Y_fp")}


def regressor(robot, q, qd, qdd, friction: bool = False, payload: bool = False):
    """The regressor Y with tau = Y pi (pi: :func:`standard_parameters`, order :func:`parameter_names`).

    ``q`` [rad or m], ``qd``, ``qdd``: one state (n,) -> Y (n, P), or a batch (N, n) -> (N, n, P),
    P = 10 n (+ 2 n with ``friction``: columns qd_j and sign(qd_j), 0 for |qd_j| <= ``REST_BAND`` as in
    ``friction_torques``) (+ 10 with ``payload``: the
    payload's parameters in the tool frame {T}). Gravity is the robot's; the base is fixed (a
    free-floating robot's spacecraft held at rest, as in ``inverse_dynamics``). Independent of the
    inertial values: Y depends on the geometry and gravity only. Traced once per robot onto the tape, and
    compiled to C like the other numeric functions (:mod:`spacedyn.backends.dispatch`).
    Sympy inputs give a sympy Matrix (for the canonical symbolic Y use ``derive(robot).regressor``).
    """
    out = run(robot, KERNELS[_key(friction, payload)], (q, qd, qdd))
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q, "qd": qd, "qdd": qdd})
    rows = regressor_rows(robot.chain(), cols["q"], cols["qd"], cols["qdd"], mode, friction=friction,
                          payload=payload)
    return sp.Matrix(rows)


@dataclass
class BaseParameters:
    """The minimal identifiable set: pi_base = K pi, and Y pi = Y[:, independent] pi_base.

    ``names``: the standard parameters kept (each base parameter is named after the one it is built
    on, as Khalil does); ``independent``: their indices in pi; ``K`` (b, P); ``expressions``: each
    base parameter as a sympy expression in the standard parameter symbols, coefficients from the
    robot's geometry (exact fractions where the decimal is short, e.g. ``ZZ1 + YY2 + 1/4*M2``);
    ``unidentifiable``: parameters that never act on the torques. ``symbols`` maps name -> Symbol.
    """

    names: list
    independent: list
    K: np.ndarray
    expressions: list
    unidentifiable: list
    parameter_names: list
    friction: bool
    payload: bool

    def __len__(self) -> int:
        return len(self.names)

    def __call__(self, pi) -> np.ndarray:
        """pi_base = K pi."""
        return self.K @ np.asarray(pi, dtype=float)

    def regressor(self, Y) -> np.ndarray:
        """Y_base: the kept columns of a full regressor (n, P) or (N, n, P)."""
        return np.asarray(Y)[..., self.independent]

    def __repr__(self) -> str:
        lines = [f"{len(self)} base parameters of {len(self.parameter_names)}:"]
        lines += [f"  {name}{'R' if len(expr.args) > 1 and expr.is_Add else ''} = {expr}"
                  for name, expr in zip(self.names, self.expressions)]
        return "\n".join(lines)


def random_states(robot, count: int, seed=0):
    """(q, qd, qdd), each (count, n): q uniform in the joint limits (or [-pi, pi] rad / [-1, 1] m),
    qd and qdd standard normal."""
    rng = np.random.default_rng(seed)
    n = robot.dof
    lower, upper = joint_range(robot)
    q = lower + (upper - lower) * rng.random((count, n))
    return q, rng.standard_normal((count, n)), rng.standard_normal((count, n))


def joint_range(robot):
    """(lower, upper) (n,) of every joint [rad or m]: its limits, else [-pi, pi] or [-1, 1]."""
    lower, upper = [], []
    for link in robot.links:
        lim = link.limits
        default = (-np.pi, np.pi) if link.is_revolute else (-1.0, 1.0)
        lo = robot.evaluate(lim.lower) if lim is not None and lim.lower is not None else default[0]
        hi = robot.evaluate(lim.upper) if lim is not None and lim.upper is not None else default[1]
        lower.append(float(lo))
        upper.append(float(hi))
    return np.array(lower), np.array(upper)


def independent_columns(W, tol: float = 1e-7):
    """Indices of the columns of W that are not combinations of the columns before them (greedy
    left to right, Gram-Schmidt twice); zero columns are never kept."""
    keep, basis = [], []
    scale = np.linalg.norm(W, axis=0)
    top = scale.max() if scale.size else 0.0
    for j in range(W.shape[1]):
        if scale[j] <= 1e-12 * max(top, 1e-300):
            continue
        w = W[:, j] / scale[j]
        r = w.copy()
        for _ in range(2):
            for b in basis:
                r -= np.dot(b, r) * b
        norm = np.linalg.norm(r)
        if norm > tol:
            keep.append(j)
            basis.append(r / norm)
    return keep


def _nice(x: float):
    from spacedyn.core.exact import exact_number

    if abs(x) < 1e-10:
        return sp.Integer(0)
    rounded = float(f"{x:.10g}")
    return exact_number(sp.Float(rounded)) if abs(rounded) >= 1e-6 else sp.Float(rounded, 6)


def base_parameters(robot, friction: bool = False, payload: bool = False, states: int = 60, seed=0,
                    tol: float = 1e-7, symbolic: bool = True) -> BaseParameters:
    """The base (minimal identifiable) parameters of ``robot``, numerically (as SymPyBotics and
    OpenSYMORO do): Y stacked over ``states`` random states, the independent columns taken greedily
    in parameter order (so that, as in Khalil's regrouping, a later link's parameters regroup onto
    an earlier link's: ``ZZ1R = ZZ1 + YY2 + ...``), and the dependent ones expressed in them by least
    squares. Revolute and prismatic chains. With ``symbolic=True`` (default) the regrouping coefficients
    are then solved exactly in the robot's named parameters (``ZZ1 + L1**2*M2``; the file's decimals
    as fractions) from the symbolic regressor at rational points, and checked against the numbers;
    otherwise (or if that fails) they are the numbers, written as short fractions where they are."""
    q, qd, qdd = random_states(robot, states, seed)
    W = regressor(robot, q, qd, qdd, friction=friction, payload=payload).reshape(-1, parameter_count(
        robot, friction, payload))
    keep = independent_columns(W, tol)
    names = parameter_names(robot, friction, payload)
    P = len(names)
    W1 = W[:, keep]
    beta, *_ = np.linalg.lstsq(W1, W, rcond=None)
    beta[np.abs(beta) < 1e-9] = 0.0
    for row, j in enumerate(keep):
        beta[:, j] = 0.0
        beta[row, j] = 1.0
    unidentifiable = [names[j] for j in range(P) if np.all(beta[:, j] == 0)]
    symbols = [sp.Symbol(name, real=True) for name in names]
    coefficients = None
    if symbolic:
        try:
            coefficients = _exact_regrouping(robot, keep, beta, friction, payload)
        except (ValueError, ArithmeticError, TypeError, sp.polys.polyerrors.PolynomialError,
                sp.polys.polyerrors.CoercionFailed):
            coefficients = None
    if coefficients is None:
        coefficients = {(row, j): _nice(beta[row, j]) for row in range(len(keep)) for j in range(P) if beta[row, j]}
    expressions = [sp.Add(*[coefficients[(row, j)] * symbols[j] for j in range(P) if (row, j) in coefficients])
                   for row in range(len(keep))]
    return BaseParameters(names=[names[j] for j in keep], independent=keep, K=beta, expressions=expressions,
                          unidentifiable=unidentifiable, parameter_names=names, friction=friction,
                          payload=payload)


def _exact_regrouping(robot, keep, beta, friction, payload):
    """{(row, j): exact coefficient} of pi_base[row] = sum_j c pi_j: for each dependent column j, Y_j =
    sum_k c_k Y_k over the kept k that the numbers involve, solved at two rational points of the ring
    regressor (sin, cos from rational tangents of half angles), the named parameters left symbolic.
    None when the exact solution does not match the numbers (then the caller keeps the numbers)."""
    from fractions import Fraction

    from sympy.polys.domains import QQ

    n = robot.dof
    trig, rows, (q, qd, qdd), work = ring_regressor(robot, False, payload)
    if trig.domain != QQ:
        return None

    def ring_column(j):
        if j < 10 * n:
            return j
        if friction and j < 12 * n:
            return None  # qd_j, sign(qd_j): never regrouped
        return j - (2 * n if friction else 0)

    rng = np.random.default_rng(7)
    points = []
    for _ in range(3):
        values = []
        for k in range(trig.k):
            t = Fraction(int(rng.integers(-9, 10)), int(rng.integers(1, 10)))
            values.append(((2 * t) / (1 + t * t), (1 - t * t) / (1 + t * t)))
        pairs = [(trig.generators[k], QQ(v[0].numerator, v[0].denominator)) for k, v in enumerate(values)]
        pairs += [(trig.generators[trig.k + k], QQ(v[1].numerator, v[1].denominator)) for k, v in enumerate(values)]
        others = [x for x in trig.gens[2 * trig.k:] if x in set(q) | set(qd) | set(qdd)]
        pairs += [(trig.gen(x), QQ(int(rng.integers(-9, 10)), int(rng.integers(1, 5)))) for x in others]
        points.append(pairs)

    def at(poly, pairs):
        if isinstance(poly, int) or not hasattr(poly, "evaluate"):
            return sp.Integer(int(poly)) if isinstance(poly, int) else trig.domain.to_sympy(poly)
        value = poly.evaluate(pairs)
        return value.as_expr() if hasattr(value, "as_expr") else trig.domain.to_sympy(value)

    out = {(row, j): sp.Integer(1) for row, j in enumerate(keep)}
    values = {s: v for s, v in robot.values.items()}
    for j in range(beta.shape[1]):
        if j in keep or not np.any(beta[:, j]):
            continue
        involved = [row for row in range(len(keep)) if beta[row, j] != 0]
        cj = ring_column(j)
        ck = [ring_column(keep[row]) for row in involved]
        if cj is None or any(c is None for c in ck):
            return None
        unknowns = sp.symbols(f"b0:{len(involved)}")
        equations = []
        for pairs in points:
            for i in range(n):
                lhs = at(rows[i][cj], pairs)
                rhs = sum((u * at(rows[i][c], pairs) for u, c in zip(unknowns, ck)), sp.Integer(0))
                eq = sp.expand(lhs - rhs)
                if eq != 0:
                    equations.append(eq)
        solution = sp.solve(equations, unknowns, dict=True)
        if len(solution) != 1 or set(solution[0]) != set(unknowns):
            return None
        for row, u in zip(involved, unknowns):
            c = sp.factor(solution[0][u])
            number = float(c.xreplace(values)) if c.free_symbols else float(c)
            if abs(number - beta[row, j]) > 1e-6 * max(1.0, abs(beta[row, j])):
                return None
            out[(row, j)] = c
    return out
