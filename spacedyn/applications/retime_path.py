"""The geometric path that :func:`spacedyn.retime` times: q(s), q'(s), q''(s) on [0, S].

A waypoint array: a natural cubic spline through them, s = the joint-space chord length. A Motion-like
object (t, q, qd, qdd): its positions q(t) (its exact form when it has one, ``sample``, else the quintic
Hermite interpolation of its samples), s = its joint-space arc length [rad or m, mixed], so that |q'(s)| = 1
wherever it moves. Its own time is not a good parameter: where the motion is slow (near a rest, or a
retimed motion's start, where q grows like t^4), q'(t) nearly vanishes and the timing problem is nearly
singular there (its sdd coefficient M q' vanishes), which the discrete timing cannot resolve.
"""

from __future__ import annotations

import numpy as np

from spacedyn.applications.trajectory import Motion
from spacedyn.core.scalars import REST_BAND

#: a motion whose joint-space speed dips below this share of its peak inside the path stops there (its
#: retimed motion stops there too)
STOP_SPEED = 1e-3
#: sub-intervals per sample interval on which the arc length is integrated (Gauss-Legendre, 5 points each)
_SUB = 8
_GL_X, _GL_W = np.polynomial.legendre.leggauss(5)


class Path:
    """q(s), q'(s), q''(s) on [0, S]; ``knots``: the waypoints' s (the grid includes them); ``stops``: the
    knots inside (0, S) where the path rests (a motion that stops at a waypoint); ``samples``: the s of a
    sampled motion's samples (the check between grid points resolves each of their intervals)."""

    def __init__(self, evaluate, S, knots, description, stops=(), samples=()):
        self.evaluate, self.S, self.knots, self.description = evaluate, float(S), np.asarray(knots), description
        self.stops = np.asarray(stops, dtype=float)
        self.samples = np.asarray(samples, dtype=float)


def _time_evaluator(path, t, q, qd, qdd, n):
    """(q, qd, qdd) at times measured from the motion's start: exact or the quintic Hermite interpolation."""
    from scipy.interpolate import BPoly

    origin = t[0]
    exact = isinstance(path, Motion)
    try:
        exact = exact and path.sample(t[:2]) is not None
    except ValueError:
        exact = False
    if exact:
        def evaluate(tau):  # Motion.sample takes increasing times
            uniq, back = np.unique(np.clip(np.ravel(tau), 0.0, t[-1] - origin), return_inverse=True)
            m = path.sample(origin + uniq)
            return tuple(np.atleast_2d(v)[back] for v in (m.q, m.qd, m.qdd))
        return evaluate
    polys = [BPoly.from_derivatives(t - origin, np.stack([q[:, j], qd[:, j], qdd[:, j]], axis=1)) for j in range(n)]

    def evaluate(tau):
        tau = np.clip(tau, 0.0, t[-1] - origin)
        return tuple(np.stack([p(tau, nu) for p in polys], axis=1) for nu in (0, 1, 2))
    return evaluate


def _arc_length(evaluate, nodes):
    """The arc length from nodes[0] to each node (5-point Gauss-Legendre on each node interval)."""
    a, b = nodes[:-1], nodes[1:]
    mid, half = 0.5 * (a + b), 0.5 * (b - a)
    pts = (mid[:, None] + half[:, None] * _GL_X[None, :]).ravel()
    speed = np.linalg.norm(evaluate(pts)[1], axis=1).reshape(len(a), len(_GL_X))
    return np.concatenate([[0.0], np.cumsum(half * (speed @ _GL_W))])


def _slowest(evaluate, a, b):
    """The time in [a, b] where the joint-space speed is smallest (bounded scalar minimisation)."""
    from scipy.optimize import minimize_scalar

    got = minimize_scalar(lambda tau: float(np.sum(evaluate(np.array([tau]))[1] ** 2)), bounds=(a, b),
                          method="bounded", options={"xatol": 1e-12 * max(b, 1.0)})
    return float(got.x)


def motion_path(path, n) -> Path:
    """The Path of a Motion-like object (t, q, qd, qdd): s = its joint-space arc length."""
    t = np.asarray(path.t, dtype=float)
    q, qd, qdd = (np.asarray(getattr(path, k), dtype=float) for k in ("q", "qd", "qdd"))
    if q.ndim != 2 or q.shape[1] != n or len(t) != len(q):
        raise ValueError(f"the path's q has shape {q.shape}; the robot needs (K, {n}) with one time per row")
    if len(t) < 2:
        raise ValueError(f"the path has {len(t)} sample; at least 2 are needed")
    for name, arr in (("t", t), ("q", q), ("qd", qd), ("qdd", qdd)):
        bad = np.argwhere(~np.isfinite(np.atleast_2d(arr.T).T))
        if bad.size:
            raise ValueError(f"the path's {name}: row {bad[0][0] + 1} is not a finite number")
    if np.any(np.diff(t) <= 0):
        k = int(np.flatnonzero(np.diff(t) <= 0)[0])
        raise ValueError(f"the path's t: rows {k + 1} and {k + 2} are not increasing ({t[k]:g}, {t[k + 1]:g} s)")
    ev = _time_evaluator(path, t, q, qd, qdd, n)
    tt = t - t[0]
    # where the motion rests inside the path (it stops at a waypoint), the retimed motion stops there too, as
    # at the ends (a rest can be a corner of the path: q'' unbounded there)
    resting = np.all(np.abs(qd) <= REST_BAND, axis=1)
    resting[0] = resting[-1] = False
    first = resting & ~np.r_[False, resting[:-1]]
    last = resting & ~np.r_[resting[1:], False]
    nodes = np.unique(np.concatenate([tt[:, None] + np.diff(tt, append=tt[-1])[:, None]
                                      * np.linspace(0, 1, _SUB, endpoint=False)[None, :]]).ravel())
    # a stop the samples miss (a logged or resampled motion, a retimed one that stops between its samples): a
    # local minimum of the joint-space speed (between the samples, on the integration nodes) below STOP_SPEED
    # of its peak, located by minimising the speed there
    fast = np.linalg.norm(ev(nodes)[1], axis=1)
    peak = max(float(fast.max()), float(np.linalg.norm(qd, axis=1).max()))
    dip = np.flatnonzero((fast[1:-1] <= fast[:-2]) & (fast[1:-1] <= fast[2:]) & (fast[1:-1] <= STOP_SPEED * peak)) + 1
    found = [_slowest(ev, nodes[k - 1], nodes[k + 1]) for k in dip]
    nodes = np.unique(np.concatenate([nodes, found, tt[first | last]]))
    arc = _arc_length(ev, nodes)
    S = float(arc[-1])
    if not S > 0:
        raise ValueError("the path does not move: its joint-space arc length is 0")
    at = np.interp(tt, nodes, arc)
    stop_s = np.unique(np.interp(np.concatenate([found, tt[first | last]]), nodes, arc))
    # stops closer to each other than 1e-9 of the path are one (a rest held over several samples)
    stop_s = stop_s[(stop_s > 1e-9 * S) & (stop_s < S * (1 - 1e-9))]
    stop_s = stop_s[np.r_[True, np.diff(stop_s) > 1e-9 * S]] if stop_s.size else stop_s

    def time_at(s):
        """t(s): bisection of the arc length on the node interval that holds s."""
        s = np.clip(np.asarray(s, dtype=float), 0.0, S)
        k = np.clip(np.searchsorted(arc, s, side="right") - 1, 0, len(nodes) - 2)
        lo, hi = nodes[k].copy(), nodes[k + 1].copy()
        need = s - arc[k]
        for _ in range(44):
            mid = 0.5 * (lo + hi)
            half = 0.5 * (mid - nodes[k])
            pts = (0.5 * (nodes[k] + mid))[:, None] + half[:, None] * _GL_X[None, :]
            got = half * (np.linalg.norm(ev(pts.ravel())[1], axis=1).reshape(pts.shape) @ _GL_W)
            below = got < need
            lo, hi = np.where(below, mid, lo), np.where(below, hi, mid)
        return np.where(s >= S, nodes[-1], 0.5 * (lo + hi))

    def evaluate(s):
        s = np.atleast_1d(np.asarray(s, dtype=float))
        pq, pd, pdd = ev(time_at(s))
        v = np.linalg.norm(pd, axis=1)
        moving = v > 1e-12 * max(peak, 1e-300)
        w = np.where(moving, v, 1.0)[:, None]
        u = pd / w
        # at a rest the direction is that of the acceleration (the path leaves along it); q'' is not needed
        # there (the timing rests: sd = 0) and is set to 0
        a = np.linalg.norm(pdd, axis=1)
        u = np.where(moving[:, None], u, pdd / np.where(a > 0, a, 1.0)[:, None])
        # the curvature: the part of qdd across the path over speed^2; near a rest the speed is tiny and the
        # round-off of that part (of a straight path's qdd) would be blown up: below 1e-11 of |qdd| it is 0
        across = pdd - np.sum(u * pdd, axis=1)[:, None] * u
        across = np.where(np.linalg.norm(across, axis=1)[:, None] <= 1e-11 * a[:, None], 0.0, across)
        q2 = np.where(moving[:, None], across / w ** 2, 0.0)
        # at a stop the samples miss, the interpolation blends the directions of arrival and departure over the
        # samples' interval and its own direction there means little: the mean of the chords to the samples
        # either side (exact where the path runs straight through the stop); q'' = 0 (the timing rests there)
        # (and at the ends, where a motion that starts or ends at rest has qd = qdd = 0: the chord to the next sample)
        special = np.concatenate([[0.0, S], stop_s])
        near = np.abs(s[:, None] - special[None, :]) <= 1e-9 * S
        for i, k in zip(*np.nonzero(near)):
            before, after = at[at < special[k] - 1e-9 * S], at[at > special[k] + 1e-9 * S]
            ends = ev(time_at(np.array([before[-1] if before.size else 0.0, after[0] if after.size else S])))[0]
            chords = [c for c, there in ((ends[1] - pq[i], after.size), (pq[i] - ends[0], before.size)) if there]
            mean = sum(c / max(np.linalg.norm(c), 1e-300) for c in chords)
            if np.linalg.norm(mean) > 0:
                u[i], q2[i] = mean / np.linalg.norm(mean), 0.0
        return pq, u, q2

    # the samples either side of a stop are knots too: the interpolation turns the path's corner at a stop between
    # them, and the profile slowed there (by the check between grid points) is then slowed there only
    sides = [at[at < x - 1e-9 * S][-1:] for x in stop_s] + [at[at > x + 1e-9 * S][:1] for x in stop_s]
    knots = np.unique(np.concatenate([[0.0, S], stop_s, *sides]))
    what = getattr(path, "description", "") or "a motion"
    return Path(evaluate, S, knots, f"the path of {what}", stop_s, at)


def waypoint_path(path, n) -> Path:
    """The Path of a (K, n) waypoint array: a natural cubic spline (C2), s = the joint-space chord length."""
    from scipy.interpolate import CubicSpline

    pts = np.asarray(path, dtype=float)
    if pts.ndim != 2 or pts.shape[1] != n:
        raise ValueError(f"the waypoints have shape {pts.shape}; the robot needs (K, {n}): one waypoint per row")
    bad = np.argwhere(~np.isfinite(pts))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"the waypoints: waypoint {i + 1}, joint {j + 1} is {pts[i, j]}, not a finite number")
    if len(pts) < 2:
        raise ValueError(f"the path has {len(pts)} waypoint; at least 2 are needed to have a path")
    steps = np.linalg.norm(np.diff(pts, axis=0), axis=1)
    if np.any(steps == 0):
        k = int(np.flatnonzero(steps == 0)[0])
        raise ValueError(f"the waypoints {k + 1} and {k + 2} are equal: a path cannot stop in place")
    knots = np.concatenate([[0.0], np.cumsum(steps)])
    spline = CubicSpline(knots, pts, bc_type="natural")

    def evaluate(s):
        return spline(s), spline(s, 1), spline(s, 2)

    return Path(evaluate, knots[-1], knots, f"a natural cubic spline through {len(pts)} waypoints")


def path_of(path, n) -> Path:
    """A Motion-like object (t, q, qd, qdd) or a waypoint array: its Path."""
    if all(hasattr(path, k) for k in ("t", "q", "qd", "qdd")):
        return motion_path(path, n)
    return waypoint_path(path, n)
