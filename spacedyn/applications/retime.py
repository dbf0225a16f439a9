"""The fastest timing of a path within every drive limit (time-optimal path parametrization, TOPP).

    fast = sd.retime(arm, path)                      # a RetimedMotion (a Motion), as fast as the limits allow
    fast.duration, fast.plot_phase()                 # its duration [s]; the phase plane that explains it
    sd.fastest_durations(arm, path, [0, 5, 10])      # the fastest duration against the payload mass

The geometric path q(s) is kept and only its timing s(t) is chosen. Along the path, with
sd = ds/dt and sdd = d2s/dt2, qd = q'(s) sd and qdd = q'(s) sdd + q''(s) sd^2, so the joint torques are

    tau = a(s) sdd + b(s) sd^2 + c(s) + Fv q'(s) sd + Fc sign(q'(s))   (for sd > 0)

with a = ID(q, 0, q') - G (= M q'), b = ID(q, q', q'') - F(q') - G (= M q'' + V(q, q')), c = G + J^T f_ext,
all from the library's one Newton-Euler recursion (:func:`spacedyn.inverse_dynamics`, batched over the
grid), and the friction split into its viscous part Fv q' = F(2 q') - F(q') and its Coulomb part
Fc sign(q') = 2 F(q') - F(2 q') by :func:`spacedyn.numeric.fixed.friction_torques` itself.

**Friction, exactly.** The viscous term is linear in sd, not in x = sd^2, so the admissible set of
(sd, sdd) at a grid point is not a polygon in (x, sdd) as in Pham's reachability analysis. It is
solved in sd: for a given sd every constraint is linear in sdd, which gives the interval of sdd
[umin(sd), umax(sd)] in closed form; the largest admissible rate (the maximum velocity curve) is where
the lower bound of one constraint meets the upper bound of another, a quadratic in sd for each pair,
solved in closed form; each backward step ("the largest x_i from which x_{i+1} can still be reached")
and each forward step ("the largest x_{i+1} reachable from x_i") is a quadratic in sd for the binding
constraint, solved in closed form and re-solved while the binding constraint changes. Each step holds
the bounds of both ends of its interval. The Coulomb term is sign(q'_i) Fc_i wherever the path moves (sd > 0); where the
path starts or ends at rest (sd = 0) it is 0, as in the library's friction model (rate within
``REST_BAND``).

**Between grid points.** The profile has a constant sdd on each grid interval (sd^2 linear in s), so
s(t) is a quadratic on each interval and the motion is exact between samples:
``RetimedMotion.sample(t)`` evaluates q(s(t)) on the path itself. The constraints are imposed at the
grid points (collocation); the profile is then checked at ``CHECK_FACTOR`` (10) times the grid's
sampling with the full dynamics, and where it exceeds a limit the largest rate of that interval is
shrunk and the profile recomputed, until it holds every limit everywhere checked.

Units: s is the path parameter (for a waypoint array, the joint-space chord length [rad or m, mixed];
for a Motion, its joint-space arc length [rad or m, mixed], see :mod:`spacedyn.applications.retime_path`; a
motion that rests inside its path stops there, and the check between grid points also resolves each interval
between a sampled motion's samples), sd [s-units/s], sdd [s-units/s^2]; torques [N m or N]; t [s].
Joints are numbered from 1 in messages.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from spacedyn.applications.retime_path import Path, path_of
from spacedyn.applications.trajectory import Motion, motion_from_evaluator
from spacedyn.model.parts import limit_value
from spacedyn.numeric.fixed import friction_torques, inverse_dynamics

__all__ = ["RetimedMotion", "PayloadDurations", "retime", "fastest_durations", "uniform_slowing"]

#: the profile is checked between grid points at this many samples per grid interval
CHECK_FACTOR = 10
#: the first and the last this many grid intervals are checked 4 times finer still
END_INTERVALS = 10
#: check points in each interval between the samples of a sampled path (a motion read from a file)
SAMPLE_CHECKS = 4
#: at most this many shrink-and-recompute rounds
MAX_ROUNDS = 40
#: relative slack below which a value at its limit counts as within it (round-off)
_SLACK = 1e-9
_KINDS = ("effort", "velocity", "acceleration")
#: the profile is planned within (1 - GUARD) of each limit, so that the rise of a smooth torque or rate
#: between the checked samples (second order in their spacing) stays inside the limit itself
GUARD = 1e-4


# --------------------------------------------------------------------------------------------- the grid

def _grid(p: Path, intervals: int) -> np.ndarray:
    """About ``intervals`` intervals, evenly spread over each knot span, the knots included."""
    spans = np.diff(p.knots)
    counts = np.maximum(1, np.round(intervals * spans / p.S).astype(int))
    pieces = [np.linspace(p.knots[k], p.knots[k + 1], c + 1)[:-1] for k, c in enumerate(counts)]
    return np.concatenate(pieces + [p.knots[-1:]])


# --------------------------------------------------------------------------------------------- constraints

@dataclass
class _Rows:
    """The constraint rows at P points: lo <= A sdd + B sd^2 + C + D sd <= hi, (P, m); ``names`` (m,):
    (joint from 1, kind); ``vcap`` (P,): the velocity limits' bound on sd^2; ``vjoint`` its joint."""

    A: np.ndarray
    B: np.ndarray
    C: np.ndarray
    D: np.ndarray
    lo: np.ndarray
    hi: np.ndarray
    names: list
    vcap: np.ndarray
    vjoint: np.ndarray


def _limits(robot, margin: float) -> dict:
    """kind -> (n,) limits scaled by (1 - margin), NaN where none."""
    return {k: np.array([np.nan if (v := limit_value(robot, i, k)) is None else v * (1 - margin) * (1 - GUARD)
                         for i in range(robot.dof)]) for k in _KINDS}


def _rows(robot, limits, q, q1, q2, f_ext, moving) -> _Rows:
    """The rows at the points (q, q', q'') (P, n); ``moving``: False where sd = 0 (no Coulomb term)."""
    zero = np.zeros_like(q)
    c = np.atleast_2d(inverse_dynamics(robot, q, zero, zero, f_ext))
    wrenchless = c if f_ext is None else np.atleast_2d(inverse_dynamics(robot, q, zero, zero))
    a = np.atleast_2d(inverse_dynamics(robot, q, zero, q1)) - wrenchless
    f1, f2 = np.atleast_2d(friction_torques(robot, q1)), np.atleast_2d(friction_torques(robot, 2 * q1))
    viscous, coulomb = f2 - f1, 2 * f1 - f2
    b = np.atleast_2d(inverse_dynamics(robot, q, q1, q2)) - f1 - wrenchless
    coulomb = np.where(np.asarray(moving)[:, None], coulomb, 0.0)
    A, B, C, D, lo, hi, names = [], [], [], [], [], [], []
    n = robot.dof
    effort, acc, vel = limits["effort"], limits["acceleration"], limits["velocity"]
    for j in range(n):
        if np.isfinite(effort[j]):
            A.append(a[:, j]), B.append(b[:, j]), C.append(c[:, j] + coulomb[:, j]), D.append(viscous[:, j])
            lo.append(-effort[j]), hi.append(effort[j]), names.append((j + 1, "effort"))
        if np.isfinite(acc[j]):
            A.append(q1[:, j]), B.append(q2[:, j]), C.append(zero[:, j]), D.append(zero[:, j])
            lo.append(-acc[j]), hi.append(acc[j]), names.append((j + 1, "acceleration"))
    P = len(q)
    stack = (lambda cols: np.stack(cols, axis=1)) if names else (lambda cols: np.zeros((P, 0)))  # noqa: E731
    with np.errstate(divide="ignore"):
        caps = np.where(np.isfinite(vel), (vel / np.abs(q1)) ** 2, np.inf)
    vjoint = np.argmin(caps, axis=1)
    return _Rows(stack(A), stack(B), stack(C), stack(D), np.broadcast_to(np.array(lo), (P, len(lo))),
                 np.broadcast_to(np.array(hi), (P, len(hi))), names, caps[np.arange(P), vjoint], vjoint + 1)


def _bounds(A, B, C, D, lo, hi, x):
    """umin, umax (and ok) of sdd at sd^2 = x: arrays (P, m) and x (P,), or one point's (m,) and a float."""
    sd = np.sqrt(x)
    x, sd = np.asarray(x)[..., None], np.asarray(sd)[..., None]
    v = B * x + D * sd + C
    tiny = 1e-12 * (1.0 + np.abs(B) * x + np.abs(C))
    pos, neg = A > tiny, A < -tiny
    with np.errstate(divide="ignore", invalid="ignore"):
        low, high = (lo - v) / A, (hi - v) / A
    umin = np.where(pos, low, np.where(neg, high, -np.inf)).max(axis=-1, initial=-np.inf)
    umax = np.where(pos, high, np.where(neg, low, np.inf)).min(axis=-1, initial=np.inf)
    flat = ~pos & ~neg & ((v < lo - _SLACK * np.abs(lo)) | (v > hi + _SLACK * np.abs(hi)))
    return umin, umax, (umin <= umax) & ~flat.any(axis=-1)


def _first_root(P, V, C):
    """Elementwise, the smallest y > 0 where P y^2 + V y + C = 0 (inf where none): with C <= 0, the end of
    the first interval [0, y] on which P y^2 + V y + C <= 0."""
    with np.errstate(divide="ignore", invalid="ignore", over="ignore"):
        quad = np.abs(P) > 1e-14 * (np.abs(V) + np.abs(C) + 1e-300)
        disc = V * V - 4 * P * C
        root = np.sqrt(np.maximum(disc, 0.0))
        Ps = np.where(quad, P, 1.0)
        r1 = np.where(quad, (-V - root) / (2 * Ps), np.where(V != 0, -C / np.where(V != 0, V, 1.0), np.inf))
        r2 = np.where(quad, (-V + root) / (2 * Ps), np.inf)
        real = ~quad | (disc >= 0)
        r1 = np.where(real & (r1 > 0), r1, np.inf)
        r2 = np.where(real & (r2 > 0), r2, np.inf)
    return np.minimum(r1, r2)


def _max_rates(r: _Rows) -> np.ndarray:
    """The maximum velocity curve: the largest sd^2 at each point below which the admissible sdd
    interval is not empty, exactly: every pair (lower bound of row k, upper bound of row l) meets where
    (bn_l - bn_k) sd^2 + (dn_l - dn_k) sd + lmin_k - lmax_l = 0 (a quadratic in sd); rows without sdd
    (A = 0) bound sd by B sd^2 + D sd + C = lo or hi. Their smallest positive root, and the velocity limits."""
    tiny = 1e-12 * (1.0 + np.abs(r.B) + np.abs(r.C))
    used = np.abs(r.A) > tiny
    with np.errstate(divide="ignore", invalid="ignore"):
        A = np.where(used, r.A, 1.0)
        lmin = np.where(used, np.where(A > 0, r.lo - r.C, r.hi - r.C) / A, -np.inf)
        lmax = np.where(used, np.where(A > 0, r.hi - r.C, r.lo - r.C) / A, np.inf)
        bn, dn = np.where(used, r.B / A, 0.0), np.where(used, r.D / A, 0.0)
    top = np.sqrt(r.vcap)
    if r.A.shape[1]:
        alpha = lmin[:, :, None] - lmax[:, None, :]
        alpha = np.where(np.isfinite(alpha), alpha, -1.0)
        pair = _first_root((bn[:, None, :] - bn[:, :, None]) * used[:, :, None] * used[:, None, :],
                           (dn[:, None, :] - dn[:, :, None]) * used[:, :, None] * used[:, None, :],
                           np.where(used[:, :, None] & used[:, None, :], alpha, -1.0))
        top = np.minimum(top, pair.min(axis=(1, 2)))
        flat = ~used
        for bound in (r.hi, r.lo):
            sign = 1.0 if bound is r.hi else -1.0
            root = _first_root(sign * r.B, sign * r.D, sign * (r.C - bound))
            top = np.minimum(top, np.where(flat, root, np.inf).min(axis=1))
    return np.where(np.isfinite(top), top, 1e6) ** 2


# --------------------------------------------------------------------------------------------- the profile

def _normalised(r: _Rows):
    """Per point, each row divided by its sdd coefficient: sdd >= lmin - bn x - dn sd and
    sdd <= lmax - bn x - dn sd (rows with A = 0 bound only the maximum velocity curve): per point a
    list of [lmin, lmax, bn, dn] rows (plain floats: the passes below are sequential, and Python
    floats are faster than numpy on a dozen rows)."""
    tiny = 1e-12 * (1.0 + np.abs(r.B) + np.abs(r.C))
    used = np.abs(r.A) > tiny
    with np.errstate(divide="ignore", invalid="ignore"):
        A = np.where(used, r.A, 1.0)
        lmin = np.where(A > 0, r.lo - r.C, r.hi - r.C) / A
        lmax = np.where(A > 0, r.hi - r.C, r.lo - r.C) / A
    # rows without sdd bound nothing here: (-inf, inf, 0, 0)
    table = np.stack([np.where(used, lmin, -np.inf), np.where(used, lmax, np.inf), np.where(used, r.B / A, 0.0),
                      np.where(used, r.D / A, 0.0)], axis=-1)
    return table.tolist()


def _umin(rows, x):
    """(the largest lower bound of sdd at sd^2 = x, its row)."""
    sd = x ** 0.5 if x > 0 else 0.0
    best, k = -np.inf, -1
    for j, (lo, _, b, d) in enumerate(rows):
        v = lo - b * x - d * sd
        if v > best:
            best, k = v, j
    return best, k


def _umax(rows, x):
    """(the smallest upper bound of sdd at sd^2 = x, its row)."""
    sd = x ** 0.5 if x > 0 else 0.0
    best, k = np.inf, -1
    for j, (_, hi, b, d) in enumerate(rows):
        v = hi - b * x - d * sd
        if v < best:
            best, k = v, j
    return best, k


def _largest_root(qa, qb, qc, below):
    """The largest root sd >= 0 of qa sd^2 + qb sd + qc below ``below``, or -1."""
    if abs(qa) > 1e-14:
        disc = qb * qb - 4 * qa * qc
        if disc < 0:
            return -1.0
        roots = sorted(((-qb - disc ** 0.5) / (2 * qa), (-qb + disc ** 0.5) / (2 * qa)), reverse=True)
    else:
        roots = [-qc / qb] if qb else []
    for r in roots:
        if 0 <= r < below:
            return r
    return -1.0


def _backward(norm, ds, xmax, x_end, old=None, start=None, lowest=None):
    """beta_i: the largest sd^2 at point i from which the end can be reached (controllable set), the
    deceleration bounds of both ends of the interval held: at point i+1 (sd^2 = beta_{i+1}) explicitly,
    at point i in sd: x + 2 ds umin(x) = beta_{i+1} is, for the binding row k,
    (1 - h bn_k) sd^2 - h dn_k sd + h lmin_k - beta_{i+1} = 0 (h = 2 ds), a quadratic.
    With ``old`` (a previous beta), ``start`` and ``lowest`` (the highest and the lowest point whose bound
    changed), only points <= start are recomputed, down to where they agree with ``old`` again below
    ``lowest`` (a point depends only on its bound and on the point above it)."""
    N = len(ds)
    if old is None:
        beta = [0.0] * (N + 1)
        beta[N] = min(x_end, float(xmax[N]))
        start = N - 1
    else:
        beta = list(old)
        if start >= N:
            beta[N] = min(x_end, float(xmax[N]))
            start = N - 1
    carry = None  # umin at point i+1 for sd^2 = beta_{i+1}, when the step before found it
    for i in range(start, -1, -1):
        target, h, rows = beta[i + 1], 2 * float(ds[i]), norm[i]
        there = carry if carry is not None else _umin(norm[i + 1], target)[0]
        carry = None
        x = min(float(xmax[i]), max(target - h * there, 0.0))
        for _ in range(12):
            umin, k = _umin(rows, x)
            if x + h * umin <= target + 1e-12 * max(target, x):  # (relative to x too: target is 0 at a stop)
                carry = umin
                break
            _, _, b, d = rows[k]
            qa, qb, qc = 1 - h * b, -h * d, h * rows[k][0] - target
            if abs(qa) > 1e-14:
                disc = qb * qb - 4 * qa * qc
                sd = (-qb + disc ** 0.5) / (2 * qa) if disc >= 0 else -1.0
            else:
                sd = -qc / qb if qb else -1.0
            x = sd * sd if 0 <= sd and sd * sd < x else 0.5 * x
        if old is not None and i < lowest and x == beta[i]:
            break
        beta[i] = x
    return np.array(beta)


def _forward(norm, ds, beta, x_start, old=None, start=0, highest=0):
    """x_i (N+1,) and u_i (N,): the largest reachable sd^2 within beta, accelerating as hard as the
    bounds of both ends of each interval allow (at point i+1 with the sd^2 it reaches: a fixed point).
    With ``old`` (a previous (x, u)), only from ``start`` on, up to where x agrees with the old one again
    above ``highest``."""
    N = len(ds)
    if old is None:
        x, u = [0.0] * (N + 1), [0.0] * N
        x[0] = min(x_start, float(beta[0]))
    else:
        x, u = list(old[0]), list(old[1])
        if start == 0:
            x[0] = min(x_start, float(beta[0]))
    carry = None  # umax at point i for sd^2 = x_i, when the step before found it
    for i in range(start, N):
        h, xi = 2 * float(ds[i]), x[i]
        here = carry if carry is not None else _umax(norm[i], xi)[0]
        carry = None
        nxt = min(float(beta[i + 1]), xi + h * here)
        for _ in range(12):  # x_{i+1} = x_i + h umax_{i+1}(x_{i+1}): a quadratic in sd for the binding row
            if nxt <= 0:
                break
            um, k = _umax(norm[i + 1], nxt)
            if xi + h * um >= nxt * (1 - 1e-12):
                carry = um
                break
            _, hi, b, d = norm[i + 1][k]
            sd = _largest_root(1 + h * b, h * d, -(xi + h * hi), nxt ** 0.5)
            nxt = sd * sd if sd >= 0 else 0.5 * nxt
        if nxt < 0:
            return np.array(x), np.array(u), i
        same = old is not None and i + 1 > highest and nxt == x[i + 1]
        x[i + 1] = nxt
        u[i] = (nxt - xi) / h
        if same:
            break
    return np.array(x), np.array(u), None


@dataclass(eq=False, frozen=True, repr=False)
class RetimedMotion(Motion):
    """A :class:`Motion` along a path, timed as fast as the limits allow (:func:`retime`).

    Beyond the Motion's ``t, q, qd, qdd`` (at the grid points; ``sample(t)`` exact between them):
    ``s`` (N+1,) the grid on the path [path units], ``rate`` sd there [path units/s], ``max_rate`` the
    largest admissible sd at each grid point (the maximum velocity curve, after any shrinking),
    ``binding`` the words for what limits the profile at each grid point ("joint 2 effort",
    "joint 1 velocity"), ``switches`` the indices where the binding limit changes, ``path_unit``,
    ``margin``.
    """

    s: np.ndarray = field(default=None, kw_only=True, repr=False)
    rate: np.ndarray = field(default=None, kw_only=True, repr=False)
    max_rate: np.ndarray = field(default=None, kw_only=True, repr=False)
    binding: tuple = field(default=(), kw_only=True, repr=False)
    switches: tuple = field(default=(), kw_only=True, repr=False)
    path_unit: str = field(default="", kw_only=True, repr=False)
    margin: float = field(default=0.0, kw_only=True, repr=False)

    def plot_phase(self, ax=None):
        """The phase plane: sd against s, the maximum velocity curve and the chosen profile, the
        switch points marked with the joint and limit that bind; returns the matplotlib Axes."""
        from spacedyn.applications.retime_plot import plot_phase

        return plot_phase(self, ax=ax)


def _limit_error(robot, r: _Rows, i, s, what, margin=0.0):
    """ValueError naming the joint, the limit (the file's, and with the margin) and the path point i: the row
    most over its limit at rest there."""
    if len(r.names):
        need = np.abs(r.C[i]) / np.maximum(np.abs(r.hi[i]), 1e-300)
        k = int(np.argmax(need))
        joint, kind = r.names[k]
        revolute = robot.links[joint - 1].is_revolute
        unit = ("N m" if revolute else "N") if kind == "effort" else ("rad/s^2" if revolute else "m/s^2")
        given = limit_value(robot, joint - 1, kind)
        kept = f"; {given * (1 - margin):.4g} with the {100 * margin:g} % margin" if margin else ""
        need = abs(r.C[i][k])
        detail = f"joint {joint}'s {kind} limit ({given:.4g} {unit}{kept}; at rest it needs {need:.4g} {unit})"
    else:
        detail = "the limits"
    return ValueError(f"no timing of this path holds {detail} at path point s = {s[i]:.4g} "
                      f"(grid point {i + 1} of {len(s)}): {what}")


def retime(robot, path, *, gravity=None, f_ext=None, margin=0.0, start_rate=0.0, end_rate=0.0,
           grid: int = 200) -> RetimedMotion:
    """The fastest timing of ``path`` within every limit of ``robot``'s file: a :class:`RetimedMotion`.

    ``path``: a :class:`Motion` (its positions define the path, its timing is discarded) or a (K, n)
    array of waypoints [rad or m], K >= 2 (a natural cubic spline through them, C2, its parameter the
    joint-space chord length). Limits: every ``limits:`` effort [N m or N], velocity [rad/s or m/s] and
    acceleration [rad/s^2 or m/s^2] of the file, each used up to (1 - ``margin``) (0.1: 90 %).
    ``gravity`` as for :meth:`Robot.with_gravity` (None: the robot's own); ``f_ext`` (6,) the wrench
    the tool exerts [N, N m] (as for :func:`spacedyn.inverse_dynamics`); ``start_rate``, ``end_rate``
    the path rate sd at the two ends [path units/s] (0: at rest). ``grid``: about this many grid
    intervals (the waypoints are grid points).

    Torques come from the full dynamics (inertia, Coriolis, gravity, friction, payload, wrench) of the
    one Newton-Euler recursion; friction is handled exactly (see the module's text). The result holds
    every limit at the grid points and at ``CHECK_FACTOR`` times finer sampling between them (where the
    grid overshoots, it is slowed there), passes through the same path (and the waypoints, at grid
    times), and its ``sample(t)`` is exact between samples.

    Raises ValueError naming the joint, the limit and the path point where no timing can work
    (gravity alone over an effort limit at a point where the path rests, a point no rate gets through),
    or for bad input (a non-finite path, one waypoint, a robot without any effort, velocity or
    acceleration limit, a margin outside [0, 1)).
    """
    n = robot.dof
    if not (isinstance(margin, (int, float)) and np.isfinite(margin) and 0 <= margin < 1):
        raise ValueError(f"margin must be a fraction in [0, 1) (0.1 keeps 10 % of each limit free), got {margin!r}")
    for name, value in (("start_rate", start_rate), ("end_rate", end_rate)):
        if not (np.isfinite(value) and value >= 0):
            raise ValueError(f"{name} must be a finite path rate >= 0 [path units/s], got {value!r}")
    if isinstance(grid, bool) or not isinstance(grid, (int, np.integer)) or grid < 2:
        raise ValueError(f"grid must be a whole number of intervals >= 2, got {grid!r}")
    if gravity is not None:
        robot = robot.with_gravity(gravity)
    limits = _limits(robot, 0.0)
    if not any(np.isfinite(v).any() for v in limits.values()):
        raise ValueError(f"{robot.name} has no effort, velocity or acceleration limit (limits: in its file): "
                         "every timing is allowed, there is no fastest one; add limits (Robot.with_limits)")
    limits = _limits(robot, float(margin))
    if f_ext is not None:
        f_ext = np.asarray(f_ext, dtype=float).reshape(6)
    p = path_of(path, n)
    s = _grid(p, int(grid))
    ds = np.diff(s)
    q, q1, q2 = p.evaluate(s)
    moving = np.ones(len(s), dtype=bool)
    moving[0], moving[-1] = start_rate > 0, end_rate > 0
    stops = np.flatnonzero(np.isin(s, p.stops))
    moving[stops] = False
    rows = _rows(robot, limits, q, q1, q2, f_ext, moving)
    for i in (0, *stops, len(s) - 1):
        if not moving[i] and not _bounds(rows.A[i], rows.B[i], rows.C[i], rows.D[i], rows.lo[i],
                                         rows.hi[i], 0.0)[2]:
            raise _limit_error(robot, rows, i, s, "gravity (and the wrench) alone exceed it where the path rests",
                                   margin)
    still = np.flatnonzero(np.isfinite(rows.vcap) & (rows.vcap == 0))
    if still.size:
        i = int(still[0])
        raise ValueError(f"joint {rows.vjoint[i]} has a velocity limit of 0 but moves along the path at "
                         f"s = {s[i]:.4g} (grid point {i + 1}): no timing can pass")
    xmax = np.minimum(_max_rates(rows), rows.vcap)
    cap = np.full(len(s), np.inf)
    cap[stops] = 0.0  # the path rests there: so does its timing
    norm = _normalised(rows)
    fine = _fine_points(s, p.samples)
    frows = (robot, limits, f_ext) + tuple(p.evaluate(fine[0]))
    xmax = np.maximum(np.minimum(xmax, _fine_velocity_caps(limits, frows[4], fine[1], fine[3], len(ds))), 0.0)
    changed = None
    for _ in range(MAX_ROUNDS):
        bound = np.minimum(xmax, cap)
        if start_rate ** 2 > bound[0] * (1 + 1e-9) or end_rate ** 2 > bound[-1] * (1 + 1e-9):
            raise ValueError(f"start_rate {start_rate:g} or end_rate {end_rate:g} [path units/s] is above the "
                             f"largest admissible rate there ({np.sqrt(bound[0]):.4g}, {np.sqrt(bound[-1]):.4g})")
        if changed is None:
            beta = _backward(norm, ds, bound, end_rate ** 2)
            x, u, stuck = _forward(norm, ds, beta, start_rate ** 2)
        else:
            low, high = int(min(changed)), int(max(changed))
            before = beta
            beta = _backward(norm, ds, bound, end_rate ** 2, before, high, low)
            moved = np.flatnonzero(beta != before)
            first = int(moved[0]) if moved.size else low
            x, u, stuck = _forward(norm, ds, beta, start_rate ** 2, (x, u), max(first - 1, 0), high)
        if stuck is not None:
            raise _limit_error(robot, rows, stuck, s, "the path cannot be kept moving through it", margin)
        over = _overshoot(frows, fine, x, u, len(ds))
        if not (over > 1).any():
            break
        changed = []
        for i in np.flatnonzero(over > 1):
            k = i if x[i] >= x[i + 1] else i + 1
            changed.append(k)
            cap[k] = min(cap[k], x[k] * (1 - min(0.2, max(2e-3, 2 * (over[i] - 1))))) if x[k] > 0 else cap[k]
            if x[i] == x[i + 1] == 0:
                raise _limit_error(robot, rows, i, s, "no rate gets through", margin)
    else:
        raise RuntimeError(f"retime: the profile still exceeds a limit between grid points after {MAX_ROUNDS} "
                           "rounds; give a finer grid")
    return _motion(robot, p, s, x, u, rows, np.minimum(xmax, cap), float(margin),
                   "arc" if hasattr(path, "t") else "rad or m")


def _fine_points(s, samples=()):
    """CHECK_FACTOR samples per interval (4 times more on the first and last ``END_INTERVALS``, where a
    path that starts or ends at rest bends fastest), ``SAMPLE_CHECKS`` in each interval between a sampled
    path's samples (its interpolation bends between them), and the last grid point: (points, interval of
    each, offset in it, fraction of it)."""
    ds = np.diff(s)
    N = len(ds)
    counts = np.full(N, CHECK_FACTOR)
    counts[:END_INTERVALS] = counts[-END_INTERVALS:] = 4 * CHECK_FACTOR
    interval = np.repeat(np.arange(N), counts)
    starts = np.concatenate([[0], np.cumsum(counts)[:-1]])
    frac = (np.arange(len(interval)) - starts[interval]) / counts[interval]
    points = s[interval] + frac * ds[interval]
    samples = np.asarray(samples, dtype=float)
    if samples.size > 1:
        steps = np.diff(samples)
        extra = (samples[:-1, None] + steps[:, None] * np.arange(SAMPLE_CHECKS + 1)[None, :] / SAMPLE_CHECKS).ravel()
        extra = extra[(extra > s[0]) & (extra < s[-1])]
        where = np.clip(np.searchsorted(s, extra, side="right") - 1, 0, N - 1)
        keep = extra > s[where]  # the grid points themselves are in already (with fraction 0)
        points = np.concatenate([points, extra[keep]])
        interval = np.concatenate([interval, where[keep]])
        order = np.argsort(points, kind="stable")
        points, interval = points[order], interval[order]
    offset = points - s[interval]
    frac = np.where(offset > 0, offset / ds[interval], 0.0)
    return (np.concatenate([points, s[-1:]]), np.concatenate([interval, [N - 1]]), np.concatenate([offset, ds[-1:]]),
            np.r_[frac, 1.0])


def _fine_velocity_caps(limits, q1, interval, frac, N) -> np.ndarray:
    """Per grid point, the velocity limits' bound on sd^2 lowered by how far the chord between two grid
    points' bounds rises above the bound between them (at the fine points): sd^2 is linear in s on an
    interval, so a profile at or below these stays below the bound in between (a second-order change)."""
    vel = limits["velocity"]
    with np.errstate(divide="ignore", invalid="ignore"):
        caps = np.where(np.isfinite(vel), (vel / np.abs(q1)) ** 2, np.inf).min(axis=1)
    theta = frac
    node = np.r_[caps[theta == 0], caps[-1:]]
    with np.errstate(invalid="ignore"):
        chord = (1 - theta) * node[interval] + theta * node[np.minimum(interval + 1, N)]
        rise = np.where(np.isfinite(chord) & np.isfinite(caps), chord - caps, 0.0)
    per = np.zeros(N)
    np.maximum.at(per, interval, rise)
    drop = np.maximum(np.r_[per, 0.0], np.r_[0.0, per])
    # where the bound bends strongly (a path starting at rest: q' -> 0), the profile is far below it; the
    # check between grid points still holds it there
    return np.where(drop <= 1e-2 * node, node - drop, node)


def _overshoot(check, fine, x, u, N) -> np.ndarray:
    """Per grid interval, the largest |value| / limit at its fine points (sd^2 linear and sdd constant on
    each), from the full dynamics (:func:`spacedyn.inverse_dynamics` of the motion there, friction
    included); above 1 where a limit is exceeded."""
    robot, limits, f_ext, q, q1, q2 = check
    _, interval, offset, _ = fine
    xf = np.maximum(x[interval] + 2 * u[interval] * offset, 0.0)
    uf = u[interval]
    qd = q1 * np.sqrt(xf)[:, None]
    qdd = q1 * uf[:, None] + q2 * xf[:, None]
    ratio = np.zeros(len(xf))
    with np.errstate(divide="ignore", invalid="ignore"):
        if np.isfinite(limits["effort"]).any():
            tau = np.atleast_2d(inverse_dynamics(robot, q, qd, qdd, f_ext))
            ratio = np.nanmax(np.abs(tau) / limits["effort"], axis=1, initial=0.0)
        for kind, values in (("velocity", qd), ("acceleration", qdd)):
            if np.isfinite(limits[kind]).any():
                ratio = np.maximum(ratio, np.nanmax(np.abs(values) / limits[kind], axis=1, initial=0.0))
    # the limits here are (1 - GUARD) of the file's: half the guard is left for the rise between fine points
    ratio = np.where(ratio > 1 + 0.5 * GUARD, ratio, np.minimum(ratio, 1.0))
    out = np.zeros(N)
    np.maximum.at(out, interval, ratio)
    return out


def _motion(robot, p: Path, s, x, u, rows: _Rows, xmax, margin, unit) -> RetimedMotion:
    """The RetimedMotion of the profile (x at the grid points, u on the intervals)."""
    sd = np.sqrt(np.maximum(x, 0.0))
    dt = 2 * np.diff(s) / (sd[:-1] + sd[1:])  # exact for a constant sdd on each interval
    times = np.concatenate([[0.0], np.cumsum(dt)])
    N = len(u)

    def evaluate(t):
        t = np.asarray(t, dtype=float)
        i = np.clip(np.searchsorted(times, t, side="right") - 1, 0, N - 1)
        tau = np.clip(t - times[i], 0.0, dt[i])
        rate = np.maximum(sd[i] + u[i] * tau, 0.0)
        where = np.clip(s[i] + sd[i] * tau + 0.5 * u[i] * tau ** 2, s[i], s[i + 1])
        where = np.where(t >= times[-1], s[-1], where)
        order = np.argsort(where, kind="stable")
        q, q1, q2 = (np.empty((len(t), robot.dof)) for _ in range(3))
        uniq, inverse = np.unique(where[order], return_inverse=True)
        pq, p1, p2 = p.evaluate(uniq)
        q[order], q1[order], q2[order] = pq[inverse], p1[inverse], p2[inverse]
        acc = np.where(t >= times[-1], u[-1], u[i])
        return q, q1 * rate[:, None], q1 * acc[:, None] + q2 * (rate ** 2)[:, None]

    binding = _binding(rows, x, u, xmax)
    switches = tuple(i for i in range(1, len(binding)) if binding[i] != binding[i - 1])
    description = (f"retimed along {p.description}, fastest within the limits"
                   + (f" less {100 * margin:g} %" if margin else "") + f", {times[-1]:.4g} s")
    base = motion_from_evaluator(times, evaluate, description)
    return RetimedMotion(base.t, base.q, base.qd, base.qdd, description, _evaluate=evaluate, s=s, rate=sd,
                         max_rate=np.sqrt(np.maximum(xmax, 0.0)), binding=tuple(binding), switches=switches,
                         path_unit=unit, margin=margin)


def _binding(rows: _Rows, x, u, xmax) -> list:
    """Per grid point, what limits the profile: a velocity limit where it rides on it, else the row
    closest to its bound with the interval's sdd (joint from 1 and kind)."""
    ui = np.r_[u, u[-1:]]
    sd = np.sqrt(np.maximum(x, 0.0))
    names = [f"joint {j} {kind}" for j, kind in rows.names]
    if names:
        tau = rows.A * ui[:, None] + rows.B * x[:, None] + rows.C + rows.D * sd[:, None]
        with np.errstate(divide="ignore", invalid="ignore"):
            use = np.maximum(tau / rows.hi, tau / rows.lo)
        pick = np.argmax(use, axis=1)
    riding = (x >= rows.vcap * (1 - 1e-4)) & (x > 0)
    return [f"joint {rows.vjoint[i]} velocity" if riding[i] or not names else names[pick[i]] for i in range(len(x))]


# --------------------------------------------------------------------------------------------- payload

@dataclass
class PayloadDurations:
    """The fastest duration of one path against the payload mass (:func:`fastest_durations`).

    ``masses`` [kg], ``durations`` [s] (NaN where no timing holds the limits), ``reasons`` (why not, or
    ""), ``assumed`` (the payload's centre of mass and inertia, in words); ``plot()`` draws the curve."""

    masses: np.ndarray
    durations: np.ndarray
    reasons: list
    robot_name: str
    gravity_label: str

    def __str__(self) -> str:
        rows = [f"  {m:8.3g} kg: " + (f"{d:.4g} s" if np.isfinite(d) else f"no timing ({why})")
                for m, d, why in zip(self.masses, self.durations, self.reasons)]
        return f"{self.robot_name}, fastest duration against payload, gravity {self.gravity_label}\n" + "\n".join(rows)

    def __repr__(self) -> str:
        return str(self)

    def plot(self, ax=None):
        """Duration [s] against payload mass [kg]; returns the matplotlib Axes."""
        from spacedyn.applications.retime_plot import plot_payload_durations

        return plot_payload_durations(self, ax=ax)


def fastest_durations(robot, path, masses, *, com=None, inertia=None, gravity=None, f_ext=None, margin=0.0,
                      grid: int = 200) -> PayloadDurations:
    """The fastest duration [s] of ``path`` (as for :func:`retime`) for each payload mass in ``masses`` [kg].

    The payload replaces the robot's: centre of mass ``com`` [m] in the tool frame and inertia [kg m^2]
    about it (:meth:`Robot.with_payload`; None: the robot's payload's centre of mass, or the tool origin,
    and a point mass). A mass for which no timing holds the limits gets NaN and the reason.
    """
    masses = np.atleast_1d(np.asarray(masses, dtype=float))
    if masses.ndim != 1 or not np.all(np.isfinite(masses) & (masses >= 0)):
        raise ValueError("masses must be finite payload masses >= 0 [kg]")
    if gravity is not None:
        robot = robot.with_gravity(gravity)
    if com is None:
        com = (0.0, 0.0, 0.0) if robot.payload is None else [float(robot.evaluate(c)) for c in robot.payload.com]
    durations, reasons = [], []
    for m in masses:
        try:
            fast = retime(robot.with_payload(float(m), com=com, inertia=inertia), path, f_ext=f_ext, margin=margin,
                          grid=grid)
            durations.append(fast.duration), reasons.append("")
        except ValueError as exc:
            durations.append(np.nan), reasons.append(str(exc))
    g = np.linalg.norm([float(robot.evaluate(x)) for x in robot.gravity])
    return PayloadDurations(masses, np.array(durations), reasons, robot.name, f"|g| = {g:.4g} m/s^2")


# --------------------------------------------------------------------------------------------- uniform slowing

def uniform_slowing(robot, qd, qdd, inertial, static, limits=None) -> tuple:
    """The smallest time stretch k (and the joint and limit that set it) for which the motion slowed
    uniformly (t -> k t: qd / k, qdd / k^2) holds every effort, velocity and acceleration limit, in
    closed form per sample and joint: tau(k) = inertial / k^2 + Fv qd / k + static + Fc sign(qd), with
    ``inertial`` = M qdd + V (K, n) [N m or N] and ``static`` = G + J^T f_ext, the friction split by
    :func:`spacedyn.numeric.fixed.friction_torques` itself. ``limits``: kind -> (n,) [SI units], NaN where
    none (default: the robot file's).

    Returns (k, joint from 1, kind): k < 1 when the motion could run faster (1/k times), > 1 when it
    must be slowed; (None, joint, kind) when no slowing helps (the static part alone is over an effort
    limit); (None, None, None) without limits.
    """
    if limits is None:
        limits = {k: np.array([np.nan if (v := limit_value(robot, i, k)) is None else v for i in range(robot.dof)])
                  for k in _KINDS}
    effort = limits["effort"]
    y = np.full(robot.dof, np.inf)  # per joint, the largest 1/k for which its limits hold on (0, y]
    kinds = np.array(["effort"] * robot.dof, dtype=object)
    judged = np.isfinite(effort)
    if judged.any():
        f1 = np.atleast_2d(friction_torques(robot, qd))
        f2 = np.atleast_2d(friction_torques(robot, 2 * np.asarray(qd)))
        P, V, C = inertial[:, judged], (f2 - f1)[:, judged], (static + 2 * f1 - f2)[:, judged]
        E = effort[judged]
        over = (np.abs(C) > E * (1 + _SLACK)).any(axis=0)
        if over.any():
            return None, int(np.flatnonzero(judged)[np.argmax(over)]) + 1, "effort"
        roots = np.minimum(_first_root(P, V, C - E), _first_root(-P, -V, E - C)).min(axis=0, initial=np.inf)
        y[judged] = roots
    for kind, power, values in (("velocity", 1, qd), ("acceleration", 2, qdd)):
        limit = limits[kind]
        peak = np.abs(np.asarray(values)).max(axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            mine = np.where(np.isfinite(limit) & (peak > 0), (limit / peak) ** (1 / power), np.inf)
        kinds = np.where(mine < y, kind, kinds)
        y = np.minimum(y, mine)
    j = int(np.argmin(y))
    if not np.isfinite(y[j]):
        return None, None, None
    return 1.0 / float(y[j]), j + 1, str(kinds[j])
