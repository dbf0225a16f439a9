"""Closed-form dynamic model from the symbolic Newton-Euler recursion.

:func:`derive` runs the same recursion as the numeric code on sympy symbols and
extracts tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext term by term:
G from the recursion at rest, V with qdd = 0 and no gravity, column j of M with
qdd = e_j, qd = 0 and no gravity. The robot's decimals are read as the exact
numbers they write (0.4 as 2/5, see :func:`exact_number`), the recursion runs in
a polynomial ring in sin/cos of the joint angles (:mod:`spacedyn.core.trigpoly`), and
each entry is written as the shortest of its expanded form (sin^2 reduced to
1 - cos^2) and its forms in sines and cosines of sums of angles (``cos(q1 + q2)``,
or of the angles of parallel joints only: ``sin(q5)*cos(q4)*cos(q2 + q3)``), all
exact and canonical, in polynomial time."""

from __future__ import annotations

import re
from dataclasses import dataclass, field

import numpy as np
import sympy as sp

from spacedyn.algorithms.kinematics import jacobian_columns
from spacedyn.algorithms.newton_euler import NewtonEulerResult, friction, newton_euler, torques
from spacedyn.algorithms.symbols import exact_robot, joint_symbols, wrench_symbols
from spacedyn.core.expressions import as_expr
from spacedyn.core.scalars import SYMBOLIC, rest_sign_array
from spacedyn.core.trigpoly import TrigRing, rewrite

_RATE = re.compile(r"^(qdd|qd)(\d+)$")


def latex(expr) -> str:
    """LaTeX of a sympy expression with the joint rates qd1, qdd1, ... written as dotted q."""
    expr = as_expr(expr)
    names = {}
    for symbol in expr.free_symbols:
        match = _RATE.match(symbol.name)
        if match:
            dots = r"\ddot" if match.group(1) == "qdd" else r"\dot"
            names[symbol] = rf"{dots}{{q}}_{{{match.group(2)}}}"
    return sp.latex(expr, symbol_names=names)


def tidy(expr):
    """Exact canonical form of an expression in sin/cos of joint angles.

    Sines and cosines of sums of angles are expanded, and the result is written two ways: expanded
    in sin(x), cos(x) of every angle x with sin(x)^2 replaced by 1 - cos(x)^2, and combined into
    sines and cosines of integer combinations of the angles (``cos(q1 + q2)``, ``cos(2*q2)``);
    the shorter (``sympy.count_ops``) is returned. Never changes the value; equal expressions
    give the same form (their difference tidies to 0).
    """
    expr = as_expr(expr)
    if isinstance(expr, sp.MatrixBase):
        return expr.applyfunc(tidy)
    out = rewrite(expr)
    return out if out is not None else expand_reduced(expr)


def expand_reduced(expr):
    """``expr`` expanded as a polynomial in the sin and cos of every angle it contains, with
    sin^2 = 1 - cos^2 applied (each angle then appears with sin to at most the first power): an exact
    canonical form, never re-combined (no trigsimp); angles in rad."""
    angles = sorted({t.args[0] for t in expr.atoms(sp.sin, sp.cos)}, key=sp.default_sort_key)
    if not angles:
        return sp.expand(expr)
    s = [sp.Dummy(f"s{k}") for k in range(len(angles))]
    c = [sp.Dummy(f"c{k}") for k in range(len(angles))]
    forward = {}
    for x, sk, ck in zip(angles, s, c):
        forward[sp.sin(x)] = sk
        forward[sp.cos(x)] = ck
    poly = sp.expand(expr.xreplace(forward))
    cos_of = dict(zip(s, c))
    poly = poly.replace(
        lambda t: t.is_Pow and t.base in cos_of and t.exp.is_Integer and t.exp >= 2,
        lambda t: t.base ** (t.exp % 2) * (1 - cos_of[t.base] ** 2) ** (t.exp // 2))
    return sp.expand(poly).xreplace({v: k for k, v in forward.items()})


@dataclass
class SymbolicModel:
    """The closed-form model of a robot: tau = M qdd + V + G + F + J^T f_ext.

    ``q``, ``qd``, ``qdd`` (n x 1) and ``f_ext`` (6 x 1: [f_x, f_y, f_z, n_x,
    n_y, n_z], the wrench the end-effector exerts on the environment, base axes,
    moment about the tool origin) are the symbols; ``M`` (n x n), ``V``, ``G``,
    ``F`` (n x 1), ``J`` (6 x n, tool origin, base axes) and ``tau`` are sympy
    matrices; ``parameters`` maps each parameter symbol to its default value;
    ``trace`` is the symbolic Newton-Euler trace of every step. ``F`` writes the Coulomb term as
    ``coulomb * sign(qd)``; every numeric use of the model (:meth:`function`, the numeric and generated
    code) takes sign(qd) = 0 for ``|qd| <= REST_BAND`` = 1e-9 rad/s or m/s (:mod:`spacedyn.core.scalars`).
    """

    robot: object
    q: sp.Matrix
    qd: sp.Matrix
    qdd: sp.Matrix
    f_ext: sp.Matrix
    M: sp.Matrix
    V: sp.Matrix
    G: sp.Matrix
    F: sp.Matrix
    J: sp.Matrix
    parameters: dict
    trace: NewtonEulerResult
    _functions: dict = field(default_factory=dict, repr=False)
    #: with ``derive(robot, inertial="symbols")``: the standard inertial parameters pi (XX1 .. M1, ...)
    standard_symbols: list = field(default_factory=list)
    _regressor: object = field(default=None, repr=False)

    @property
    def regressor(self) -> sp.Matrix:
        """Y (n x 10n) with tau - F - J^T f_ext = Y pi, pi the standard inertial parameters of
        :mod:`spacedyn.numeric.regressor` (XX1, XY1, XZ1, YY1, YZ1, ZZ1, MX1, MY1, MZ1, M1, ...; link frames,
        inertia about the link frame origin), independent of them: sympy, in q, qd, qdd and the
        geometry's and gravity's parameters (a payload is part of link n's pi)."""
        if callable(self._regressor) or self._regressor is None:
            from spacedyn.algorithms.regressor import symbolic_regressor

            self._regressor = self._regressor() if callable(self._regressor) else symbolic_regressor(
                self.robot, fold=not self.parameters and bool(self.robot.parameters))
        return self._regressor

    def __getstate__(self):
        # what is made on demand (numpy functions, Y still to build from the ring) is not kept:
        # it is made again after unpickling, so a derived model can be saved or sent to a worker
        state = dict(self.__dict__)
        state["_functions"] = {}
        if callable(state["_regressor"]):
            state["_regressor"] = None
        return state

    @property
    def tau(self) -> sp.Matrix:
        """M qdd + V + G + F + J^T f_ext."""
        return self.M * self.qdd + self.V + self.G + self.F + self.J.T * self.f_ext

    def coriolis_matrix(self) -> sp.Matrix:
        """C(q, qd) from the Christoffel symbols of M, so that V = C qd and dM/dt - 2C is skew."""
        n = len(self.q)
        dM = [self.M.diff(qk) for qk in self.q]
        return sp.Matrix(n, n, lambda i, j: sum(
            (dM[k][i, j] + dM[j][i, k] - dM[i][j, k]) * self.qd[k] for k in range(n)) / 2)

    def mass_matrix_derivative(self) -> sp.Matrix:
        """dM/dt = sum_k dM/dq_k qd_k."""
        return sum((self.M.diff(qk) * qdk for qk, qdk in zip(self.q, self.qd)), sp.zeros(*self.M.shape))

    def function(self, name: str):
        """A numpy function for ``name``, parameters at their defaults.

        ``tau(q, qd, qdd, f_ext=None)`` (no wrench when f_ext is left out), ``M(q)``, ``V(q, qd)``, ``G(q)``, ``F(qd)``,
        ``J(q)``, ``C(q, qd)`` (Coriolis matrix) and ``dM(q, qd)`` (dM/dt); each
        vector argument (n,) (f_ext (6,)); returns numpy arrays. The Coulomb term's sign(qd) is 0 for
        ``|qd| <= REST_BAND`` (:data:`spacedyn.core.scalars.REST_BAND`), as in every numeric function.
        """
        if name not in self._functions:
            terms = {
                "tau": (lambda: self.tau, (self.q, self.qd, self.qdd, self.f_ext)),
                "M": (lambda: self.M, (self.q,)), "V": (lambda: self.V, (self.q, self.qd)),
                "G": (lambda: self.G, (self.q,)), "F": (lambda: self.F, (self.qd,)), "J": (lambda: self.J, (self.q,)),
                "C": (self.coriolis_matrix, (self.q, self.qd)), "dM": (self.mass_matrix_derivative, (self.q, self.qd)),
            }
            if name not in terms:
                raise KeyError(f"no term {name!r}; choose from {', '.join(terms)}")
            build, args = terms[name]
            # sympy's sign becomes the banded one: 0 for |qd| <= REST_BAND, as in every numeric path
            raw = sp.lambdify([list(a) for a in args], build().xreplace(self.parameters),
                              [{"sign": rest_sign_array}, "numpy"], cse=True)
            vector = name in ("tau", "V", "G", "F")

            def call(*values, _raw=raw, _vector=vector, _count=len(args)):
                if name == "tau" and len(values) == _count - 1:
                    values = (*values, np.zeros(6))  # f_ext is optional: no wrench
                out = np.array(_raw(*[np.asarray(v, dtype=float).tolist() for v in values]), dtype=float)
                return out.reshape(-1) if _vector else out

            self._functions[name] = call
        return self._functions[name]

    def latex(self, expr) -> str:
        """LaTeX of an expression (or the name of a term such as ``"M"``) with qd, qdd shown as dotted q."""
        return latex(getattr(self, expr) if isinstance(expr, str) else expr)


def derive(robot, fold: bool = False, simplify: bool = True, inertial: str | None = None) -> SymbolicModel:
    """Derive the closed-form dynamic model of ``robot`` with sympy.

    Every named parameter stays a symbol (m1, L1, g, ...) unless ``fold=True``,
    which substitutes the default values. Decimals (in the fields and, folded, the
    parameters' values) are read as the exact numbers they write: 0.4 is 2/5 (see
    :func:`exact_number`). With ``simplify=True`` (default) each entry of M, V, G, J
    is exact and canonical: the shortest of its expansion in sin/cos of the joint
    angles (sin^2 reduced to 1 - cos^2) and its forms in sines and cosines of sums of
    angles (``cos(q1 + q2)``; of consecutive parallel joints only, ``cos(q2 + q3)`` for
    the PUMA 560); ``simplify=False`` keeps the raw nested recursion output.
    Use ``robot.symbolic(inertial=True)`` to make every inertial quantity a symbol.
    A robot with a constant that is not rational (a twist of 0.3 rad: cos(3/10)) is
    derived in floating point: its coefficients are Floats.

    ``inertial="symbols"``: M, V, G in the standard inertial parameters (``model.standard_symbols``:
    XX1 .. M1 per link, see :mod:`spacedyn.numeric.regressor`; their values in ``model.parameters``), built
    from the regressor Y in the sin/cos ring (free of the inertial parameters), every entry the sum of
    p_k times its Y coefficient: the fast route to a fully parameterised model. The file's inertial
    values (and a payload, lumped into link n) then enter only through the defaults; ``trace`` is
    still the recursion on the file's values, computed when first read. There ``simplify=False`` writes
    each Y coefficient in its expanded form (exact, sin^2 reduced) instead of the shortest: faster
    for long arms (the Panda).
    """
    if inertial not in (None, "symbols"):
        raise ValueError(f"inertial must be None or 'symbols', got {inertial!r}")
    if inertial == "symbols":
        return _derive_standard(robot, fold, simplify)
    sym = robot.numeric() if fold else robot.symbolic() if not robot.is_symbolic else robot
    work = exact_robot(robot, fold)
    n = work.dof
    q, qd, qdd = joint_symbols(n)
    f_ext = wrench_symbols()
    chain = work.chain()
    qs, qds = list(q), list(qd)
    terms = None
    if simplify:
        try:
            terms = _terms_in_ring(chain, qs, qds, list(qdd))
        except (sp.polys.polyerrors.PolynomialError, sp.polys.polyerrors.CoercionFailed, ValueError):
            terms = None  # a parameter enters non-polynomially (sqrt(L1), ...): expand the slow way
    if terms is None:
        finish = tidy if simplify else (lambda e: e)
        G, V, M = _terms(chain, qs, qds, SYMBOLIC, lambda x: x, finish)
        columns = jacobian_columns(chain, qs, SYMBOLIC)
        J = sp.Matrix([[finish(as_expr(col[part][k])) for col in columns] for part in (0, 1) for k in range(3)])
    else:
        G, V, M, J = terms
    F = friction(chain, qds, SYMBOLIC)
    return SymbolicModel(
        robot=sym, q=q, qd=qd, qdd=qdd, f_ext=f_ext, M=M, V=sp.Matrix(V), G=sp.Matrix(G),
        F=sp.Matrix(F), J=J, parameters=dict(sym.values) if not fold else {},
        trace=_LazyTrace(work, q, qd, qdd, f_ext),
    )


def _terms(chain, q, qd, mode, lift_joint, finish):
    """(G, V, M) from the recursion: at rest; qdd = 0 without gravity; qdd = e_j, qd = 0 without gravity."""
    n = len(q)
    zeros = [0] * n
    G = [finish(t) for t in torques(chain, q, zeros, zeros, mode, with_friction=False)]
    V = [finish(t) for t in torques(chain, q, [lift_joint(x) for x in qd], zeros, mode,
                                    gravity=False, with_friction=False)]
    M = sp.zeros(n, n)
    for j in range(n):
        unit = [1 if k == j else 0 for k in range(n)]
        column = torques(chain, q, zeros, unit, mode, gravity=False, with_friction=False)
        for i in range(j, n):
            M[i, j] = M[j, i] = finish(column[i])
    return G, V, M


def _terms_in_ring(chain, q, qd, qdd):
    """(G, V, M, J) with the recursion and the kinematics run in the ring, each entry in its shorter form."""
    trig = TrigRing(chain, q, qd, qdd)
    ring_chain, inputs, mode = trig.chain(chain), trig.joint_inputs(q, chain), trig.mode()
    G, V, M = _terms(ring_chain, inputs, qd, mode, trig.gen, trig.to_best)
    columns = jacobian_columns(ring_chain, inputs, mode)
    J = sp.Matrix([[trig.to_best(col[part][k]) for col in columns] for part in (0, 1) for k in range(3)])
    return G, V, M, J


def _derive_standard(robot, fold, simplify=True):
    """derive(robot, inertial="symbols"): M, V, G from the ring regressor (see :mod:`spacedyn.numeric.regressor`)."""
    from spacedyn.algorithms.regressor import bare_chain, model_from_regressor
    from spacedyn.model.inertial import standard_parameters

    sym = robot.numeric() if fold else robot.symbolic() if not robot.is_symbolic else robot
    work = exact_robot(robot, fold)
    n = work.dof
    q, qd, qdd = joint_symbols(n)
    f_ext = wrench_symbols()
    M, V, G, symbols, make_regressor = model_from_regressor(robot, fold, shortest=simplify)
    chain, bare = work.chain(), bare_chain(work.chain())
    trig = TrigRing(bare, list(q), list(qd), list(qdd))
    columns = jacobian_columns(trig.chain(bare), trig.joint_inputs(list(q), bare), trig.mode())
    J = sp.Matrix([[trig.to_best(col[part][k]) for col in columns] for part in (0, 1) for k in range(3)])
    F = friction(chain, list(qd), SYMBOLIC)
    values = dict(sym.values) if not fold else {}
    values.update({s: sp.Float(v) if v != int(v) else sp.Integer(int(v))
                   for s, v in zip(symbols, standard_parameters(robot))})
    return SymbolicModel(
        robot=sym, q=q, qd=qd, qdd=qdd, f_ext=f_ext, M=M, V=V, G=G, F=sp.Matrix(F), J=J, parameters=values,
        trace=_LazyTrace(work, q, qd, qdd, f_ext), standard_symbols=symbols,
        _regressor=make_regressor)


class _LazyTrace:
    """The symbolic Newton-Euler trace of a :class:`SymbolicModel`, computed on first use (M, V, G, J
    come from the ring, without it); reads like the :class:`NewtonEulerResult` it stands for."""

    def __init__(self, *arguments):
        self._arguments = arguments  # of newton_euler: kept as data, so that a model pickles
        self._value = None

    def _result(self):
        if self._value is None:
            self._value = newton_euler(*self._arguments)
        return self._value

    def __getattr__(self, name):
        if name.startswith("_"):
            raise AttributeError(name)
        return getattr(self._result(), name)

    def __repr__(self):
        return repr(self._result())
