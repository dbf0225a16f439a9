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

Y comes from the library's own recursion (:mod:`spacedyn.newton_euler`): the outward iteration
once on the bare chain, then for each parameter a unit body wrench
(:func:`~spacedyn.newton_euler.standard_wrench`) carried inward. Traced onto the tape it gives
compiled numeric Y for one state or a batch; run in the sin/cos ring it gives the symbolic Y.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from . import vec3
from .backend import prepare
from .expressions import as_expr
from .newton_euler import inward, outward, standard_wrench

#: the ten standard parameters of a link, in order
LINK_PARAMETERS = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")
FRICTION_PARAMETERS = ("FV", "FC")


def parameter_names(robot, friction: bool = False, payload: bool = False) -> list:
    """Names of the entries of pi in order: XX1 .. M1, ..., [FV1, FC1, ...], [XXp .. Mp]."""
    names = [f"{p}{i}" for i in range(1, robot.dof + 1) for p in LINK_PARAMETERS]
    if friction:
        names += [f"{p}{i}" for i in range(1, robot.dof + 1) for p in FRICTION_PARAMETERS]
    if payload:
        names += [f"{p}p" for p in LINK_PARAMETERS]
    return names


def parameter_count(robot, friction: bool = False, payload: bool = False) -> int:
    return 10 * robot.dof + 2 * robot.dof * bool(friction) + 10 * bool(payload)


# ------------------------------------------------------------------------------------------------
# Standard parameters <-> mass, centre of mass, inertia about the centre of mass
# ------------------------------------------------------------------------------------------------

def _rows(p):
    """The inertia rows of a 10-parameter list (XX, XY, XZ, YY, YZ, ZZ, ...)."""
    xx, xy, xz, yy, yz, zz = p[:6]
    return ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))


def body_parameters(mass, com, inertia):
    """The ten standard parameters of a body from its mass [kg], centre of mass ``com`` [m] and
    inertia rows about the centre of mass [kg m^2], all in one frame: I_O = I_c + m (|c|^2 E - c c^T).
    Works on numbers and sympy expressions."""
    c = tuple(com)
    cc = vec3.dot(c, c)
    i_o = [[inertia[r][k] + mass * ((cc if r == k else 0) - c[r] * c[k]) for k in range(3)] for r in range(3)]
    return [i_o[0][0], i_o[0][1], i_o[0][2], i_o[1][1], i_o[1][2], i_o[2][2],
            mass * c[0], mass * c[1], mass * c[2], mass]


def body_from_parameters(p, where: str = "parameters"):
    """(mass [kg], com (3,) [m], inertia (3, 3) about the com [kg m^2]) from ten standard parameters
    (floats). A zero mass needs zero first moments (ValueError otherwise)."""
    p = np.asarray(p, dtype=float)
    mass, h = float(p[9]), p[6:9]
    inertia_o = np.array(_rows(p), dtype=float)
    if mass == 0:
        if np.any(h != 0):
            raise ValueError(f"{where}: a zero mass with non-zero first moments {h.tolist()} has no centre of mass")
        return 0.0, np.zeros(3), inertia_o
    com = h / mass
    return mass, com, inertia_o - mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))


def tool_to_last(p, rotation, position):
    """A body's ten standard parameters in {T} -> the same body's in {n}, with (R, P) = T(n,T) (rows,
    origin of {T} in {n}). Linear in ``p``; works on numbers, sympy, tape and ring scalars."""
    mass = p[9]
    h = vec3.mat_vec(rotation, tuple(p[6:9]))
    rot = _rows(p)
    # R I_T R^T
    ri = [vec3.mat_vec(rotation, tuple(rot[r][k] for r in range(3))) for k in range(3)]  # columns of R I_T
    rir = [[vec3.dot(tuple(ri[k][r] for k in range(3)), rotation[c]) for c in range(3)] for r in range(3)]
    pp, ph = vec3.dot(position, position), vec3.dot(position, h)
    out = [[rir[r][c] + mass * ((pp if r == c else 0) - position[r] * position[c])
            + ((2 * ph) if r == c else 0) - position[r] * h[c] - h[r] * position[c]
            for c in range(3)] for r in range(3)]
    hn = vec3.add(vec3.scale(mass, position), h)
    return [out[0][0], out[0][1], out[0][2], out[1][1], out[1][2], out[2][2], hn[0], hn[1], hn[2], mass]


def standard_parameters(robot, friction: bool = False, payload: bool = False) -> np.ndarray:
    """pi of ``robot`` at its parameters' defaults, in the order of :func:`parameter_names`.

    Without ``payload=True`` the robot's payload (if any) is lumped into link n; with it, link n is
    the bare link and the last ten are the payload's in {T} (zeros without a payload)."""
    robot = robot.numeric()
    chain = robot.without_payload().chain()
    out = []
    for link in chain.links:
        out += body_parameters(link.mass, link.com, link.inertia)
    if robot.payload is not None and not payload:
        last = robot.chain().links[-1].payload
        extra = body_parameters(*last)
        out[-10:] = [a + b for a, b in zip(out[-10:], extra)]
    if friction:
        for link in chain.links:
            out += [link.viscous, link.coulomb]
    if payload:
        out += _payload_in_tool(robot) if robot.payload is not None else [0.0] * 10
    return np.array(out, dtype=float)


def _payload_in_tool(robot):
    p = robot.payload
    mass = robot.evaluate(p.mass)
    com = [robot.evaluate(c) for c in p.com]
    inertia = [[robot.evaluate(p.inertia[r, c]) for c in range(3)] for r in range(3)]
    return body_parameters(mass, com, inertia)


def from_standard_parameters(robot, pi, friction: bool = False, payload: bool = False):
    """A copy of ``robot`` whose links (and friction, payload) hold the values of ``pi`` (order of
    :func:`parameter_names`), as numbers. Without ``payload=True`` link n takes the lumped values and
    the payload is dropped; with it the last ten become the payload (in {T}; none when all zero).
    Raises :class:`spacedyn.RobotFileError` if the result is unphysical (negative mass, an inertia that
    is not positive semi-definite or breaks the triangle inequality) and ValueError for a wrong length."""
    from .robotfile import check_physics

    pi = np.asarray(pi, dtype=float).reshape(-1)
    count = parameter_count(robot, friction, payload)
    if pi.size != count or not np.all(np.isfinite(pi)):
        raise ValueError(f"pi must hold {count} finite values ({robot.dof} links"
                         f"{', friction' if friction else ''}{', payload' if payload else ''}), got {pi.size}")
    n = robot.dof

    def num(x):
        return sp.Integer(0) if abs(x) < 1e-15 else sp.Float(float(x))

    links = []
    for i, link in enumerate(robot.links):
        mass, com, inertia = body_from_parameters(pi[10 * i: 10 * i + 10], f"link {i + 1}")
        fields = dict(mass=num(mass), com=tuple(num(c) for c in com),
                      inertia=sp.ImmutableMatrix(3, 3, [num(x) for x in inertia.flat]))
        if friction:
            fields.update(viscous=num(pi[10 * n + 2 * i]), coulomb=num(pi[10 * n + 2 * i + 1]))
        links.append(replace(link, **fields))
    new = replace(robot, links=tuple(links), payload=None)
    if payload:
        p = pi[-10:]
        if np.any(p != 0):
            mass, com, inertia = body_from_parameters(p, "payload")
            from .robot import Payload

            new = replace(new, payload=Payload(mass=num(mass), com=tuple(num(c) for c in com),
                                               inertia=sp.ImmutableMatrix(3, 3, [num(x) for x in inertia.flat])))
    check_physics(new)
    return new


# ------------------------------------------------------------------------------------------------
# Y from the recursion
# ------------------------------------------------------------------------------------------------

def _unit(k):
    return [1 if j == k else 0 for j in range(10)]


def _bare(chain):
    """The chain without inertial data (the wrenches come from the unit parameters)."""
    zero3 = (0, 0, 0)
    links = tuple(replace(link, mass=0, com=zero3, inertia=(zero3,) * 3, payload=None) for link in chain.links)
    return replace(chain, links=links)


def regressor_rows(chain, q, qd, qdd, mode, gravity=True, friction=False, payload=False):
    """Y as n rows of scalars (the mode's kind: floats, arrays, tape variables, ring elements), from
    the outward iteration on the bare chain, the inward iteration of unit wrenches of each link, and
    each parameter's body wrench (:func:`~spacedyn.newton_euler.standard_wrench`, unit parameter).

    Friction columns need ``mode.sign``; the payload's columns are link n's times the {T} -> {n} map."""
    n = len(chain.links)
    bare = _bare(chain)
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
            force, moment = standard_wrench(tuple(u[6:9]), _rows(u), u[9], m_i.omega, m_i.omega_dot, m_i.v_dot)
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


def _key(friction, payload) -> str:
    return "Y" + ("_" if friction or payload else "") + ("f" if friction else "") + ("p" if payload else "")


def _record(robot, key):
    """(tape, outputs, signature) of Y for the function ``key`` (see :func:`_key`), row by row."""
    from . import tape as tp
    from .dynamics import _TAPE_MODE

    flags = key[2:]
    tape, n = tp.Tape(), robot.dof
    q, qd, qdd = tape.inputs("q", n), tape.inputs("qd", n), tape.inputs("qdd", n)
    rows = regressor_rows(robot.chain(), q, qd, qdd, _TAPE_MODE, friction="f" in flags, payload="p" in flags)
    return tape, [x for row in rows for x in row], ["q", "qd", "qdd"]


def _kernel_spec(robot, key):
    """The compiled backend's :class:`~spacedyn.compiled.KernelSpec` of Y: the same tape as the Python one."""
    from . import compiled
    from . import tape as tp

    tape, outputs, _ = tp.recorded(robot, key, _record)
    n = robot.dof
    return compiled.KernelSpec(name=f"{robot.name} {key}", tape=tape, outputs=outputs,
                               inputs=(("q", n), ("qd", n), ("qdd", n)), stems={"q": "q", "qd": "qd", "qdd": "qdd"},
                               out_shape=(n, len(outputs) // n))


def regressor(robot, q, qd, qdd, friction: bool = False, payload: bool = False):
    """The regressor Y with tau = Y pi (pi: :func:`standard_parameters`, order :func:`parameter_names`).

    ``q`` [rad or m], ``qd``, ``qdd``: one state (n,) -> Y (n, P), or a batch (N, n) -> (N, n, P),
    P = 10 n (+ 2 n with ``friction``: columns qd_j and sign(qd_j)) (+ 10 with ``payload``: the
    payload's parameters in the tool frame {T}). Gravity is the robot's; the base is fixed (a
    free-floating robot's spacecraft held at rest, as in ``inverse_dynamics``). Independent of the
    inertial values: Y depends on the geometry and gravity only. Traced once per robot onto the tape, and
    compiled to C like the other numeric functions (:mod:`spacedyn.compiled`).
    Sympy inputs give a sympy Matrix (for the canonical symbolic Y use ``derive(robot).regressor``).
    """
    from . import compiled as compiled_backend
    from .dynamics import _run

    key = _key(friction, payload)
    out = compiled_backend.call(robot, key, (q, qd, qdd), _kernel_spec)
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q, "qd": qd, "qdd": qdd})
    n, width = robot.dof, parameter_count(robot, friction, payload)
    if mode.symbolic:
        rows = regressor_rows(robot.chain(), cols["q"], cols["qd"], cols["qdd"], mode, friction=friction,
                              payload=payload)
        return sp.Matrix(rows)
    out = _run(robot, key, mode, cols, ("q", "qd", "qdd"), record=_record)
    return out.reshape(n, width) if mode.batch is None else out.reshape(mode.batch, n, width)


# ------------------------------------------------------------------------------------------------
# Base parameters
# ------------------------------------------------------------------------------------------------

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
    from .symbolic import exact_number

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


# ------------------------------------------------------------------------------------------------
# Symbolic Y, and the model M, V, G built on it
# ------------------------------------------------------------------------------------------------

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


def _ring_regressor(robot, fold: bool, payload: bool):
    """(trig ring, Y rows as ring elements, q, qd, qdd symbols) of ``robot`` (exact numbers)."""
    from .symbolic import exact_robot, joint_symbols
    from .trigpoly import TrigRing

    work = exact_robot(robot, fold)
    n = work.dof
    q, qd, qdd = joint_symbols(n)
    chain = _bare(work.chain())
    trig = TrigRing(chain, list(q), list(qd), list(qdd))
    ring_chain, inputs, mode = trig.chain(chain), trig.joint_inputs(list(q), chain), trig.mode()
    rows = regressor_rows(ring_chain, inputs, [trig.gen(x) for x in qd], [trig.gen(x) for x in qdd], mode,
                          payload=payload)
    return trig, rows, (q, qd, qdd), work


def symbolic_regressor(robot, friction: bool = False, payload: bool = False, fold: bool = False):
    """Y (n x P sympy Matrix) in q1.., qd1.., qdd1.. and the robot's non-inertial parameters (the
    geometry's and gravity's; their values with ``fold=True``), each entry in the shortest exact form
    of :func:`spacedyn.tidy`. Columns as :func:`parameter_names`; friction columns qd_j, sign(qd_j)."""
    trig, rows, (q, qd, qdd), _ = _ring_regressor(robot, fold, payload)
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
    trig, rows, (q, qd, qdd), work = _ring_regressor(robot, fold, payload=False)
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


def _exact_regrouping(robot, keep, beta, friction, payload):
    """{(row, j): exact coefficient} of pi_base[row] = sum_j c pi_j: for each dependent column j, Y_j =
    sum_k c_k Y_k over the kept k that the numbers involve, solved at two rational points of the ring
    regressor (sin, cos from rational tangents of half angles), the named parameters left symbolic.
    None when the exact solution does not match the numbers (then the caller keeps the numbers)."""
    from fractions import Fraction

    from sympy.polys.domains import QQ

    n = robot.dof
    trig, rows, (q, qd, qdd), work = _ring_regressor(robot, False, payload)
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
