"""Joint-space motions for checking whether an arm can do a task.

Every function returns a :class:`Motion`: sample times ``t`` (N,) [s] and joint positions,
rates and accelerations ``q``, ``qd``, ``qdd`` (N, n) [rad, rad/s, rad/s^2 for a revolute
joint; m, m/s, m/s^2 for a prismatic one], ready for :func:`spacedyn.inverse_dynamics`::

    m = quintic([0, 0], [1.2, -0.5], duration=2.0)
    tau = inverse_dynamics(robot, m.q, m.qd, m.qdd)          # (N, n) joint torques

Rates and accelerations are the closed-form derivatives of the construction (polynomials,
trapezoidal velocity profiles, splines with their exact derivatives), never finite
differences; ``motion.sample(t)`` evaluates the same construction at other times.

* :func:`quintic`: rest to rest (zero rate and acceleration at both ends), a quintic polynomial;
  with ``vmax``/``amax`` instead of a duration, the shortest one within them
  (:func:`fastest_quintic_duration`).
* :func:`trapezoidal`: a trapezoidal (or triangular) velocity profile per joint, all joints
  finishing together; the shortest time within ``vmax``/``amax`` unless a duration is given
  (:func:`fastest_trapezoidal_duration`).
* :func:`waypoints`: through a list of waypoints, resting at each (``kind="quintic"`` or
  ``"trapezoidal"``) or passing through them with continuous rate and acceleration
  (``kind="spline"``).
* :func:`from_samples`: a motion given as samples (a log, another planner), with the rates and
  accelerations from a smoothing spline of the positions where they are not given.

Limits ``vmax`` [rad/s or m/s] and ``amax`` [rad/s^2 or m/s^2] are one positive number for every
joint or one per joint. Joints, rows, waypoints and segments are counted from 1 in messages, as
people count them ("joint 2", "row 5").
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass, field
from decimal import ROUND_CEILING, Context, Decimal
from typing import Callable

import numpy as np

from spacedyn.applications.joint_state import JointState

__all__ = ["JointState", "Motion", "quintic", "trapezoidal", "waypoints", "fastest_quintic_duration",
           "fastest_trapezoidal_duration", "from_samples"]

#: peak of |ds/dtau| for the rest-to-rest quintic s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 (at tau = 1/2)
QUINTIC_PEAK_RATE = 15.0 / 8.0
#: peak of |d2s/dtau2| (at tau = (3 -+ sqrt(3)) / 6)
QUINTIC_PEAK_ACCELERATION = 10.0 / math.sqrt(3.0)
#: largest motion built or accepted: rows x joints of each of q, qd, qdd (80 MB each)
MAX_VALUES = 10_000_000
#: most joints (as robot files)
MAX_JOINTS = 100
#: the smoothing factor of :func:`from_samples` is SMOOTHING * N * noise^2 (FITPACK's s)
SMOOTHING = 1.5

_Evaluator = Callable[[np.ndarray], "tuple[np.ndarray, np.ndarray, np.ndarray]"]


# --------------------------------------------------------------------------------------------- input checks

def _numbers(name: str, value) -> np.ndarray:
    """``value`` as a float array; text is refused (TypeError), anything else not numeric is a ValueError."""
    try:
        arr = np.asarray(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers, got {type(value).__name__}") from None
    if arr.dtype.kind in "USO" and any(isinstance(v, (str, bytes)) for v in arr.flat):
        raise TypeError(f"{name} holds text; give numbers (text is never evaluated)")
    if arr.dtype.kind == "c":
        raise ValueError(f"{name} holds complex numbers; give real numbers")
    try:
        return arr.astype(float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be an array of numbers, got {type(value).__name__}") from None


def _vector(name: str, value, n: int | None = None) -> np.ndarray:
    """One joint-space point (n,) (a number is one joint), finite."""
    arr = _numbers(name, value)
    if arr.ndim == 0:
        arr = arr.reshape(1)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} has shape {arr.shape}; expected one value per joint, ({n or 'n'},)")
    if arr.size > MAX_JOINTS:
        raise ValueError(f"{name} has {arr.size} joints; at most {MAX_JOINTS} are accepted")
    if n is not None and arr.size != n:
        raise ValueError(f"{name} has {arr.size} joints but the start has {n}")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{name}: joint {bad[0] + 1} is {arr[bad[0]]}, not a finite number")
    return arr


def _table(name: str, value, rows_name: str = "row", n: int | None = None) -> np.ndarray:
    """A (rows, n) table, finite; messages name the row and the joint from 1."""
    arr = _numbers(name, value)
    if arr.ndim != 2 or arr.shape[1] == 0:
        hint = " (for one joint give a column, e.g. q[:, None])" if arr.ndim == 1 else ""
        raise ValueError(f"{name} has shape {arr.shape}; expected (N, n): one {rows_name} per line, "
                         f"one column per joint{hint}")
    if arr.shape[1] > MAX_JOINTS:
        raise ValueError(f"{name} has {arr.shape[1]} joints; at most {MAX_JOINTS} are accepted")
    if arr.size > MAX_VALUES:
        raise ValueError(f"{name} has {arr.size:,} values; at most {MAX_VALUES:,} are accepted")
    if n is not None and arr.shape[1] != n:
        raise ValueError(f"{name} has {arr.shape[1]} joints (columns) but q has {n}")
    bad = np.argwhere(~np.isfinite(arr))
    if bad.size:
        i, j = bad[0]
        raise ValueError(f"{name}: {rows_name} {i + 1}, joint {j + 1} is {arr[i, j]}, not a finite number")
    return arr


def _times(name: str, value) -> np.ndarray:
    """Sample times (N,) [s]: finite and strictly increasing."""
    arr = _numbers(name, value)
    if arr.ndim != 1 or arr.size == 0:
        raise ValueError(f"{name} has shape {arr.shape}; expected (N,) sample times [s]")
    if arr.size > MAX_VALUES:
        raise ValueError(f"{name} has {arr.size:,} samples; at most {MAX_VALUES:,} are accepted")
    bad = np.flatnonzero(~np.isfinite(arr))
    if bad.size:
        raise ValueError(f"{name}: row {bad[0] + 1} is {arr[bad[0]]}, not a finite number")
    back = np.flatnonzero(np.diff(arr) <= 0)
    if back.size:
        i = back[0] + 1
        raise ValueError(f"{name} must be strictly increasing: row {i + 1} ({arr[i]:.9g} s) is not after "
                         f"row {i} ({arr[i - 1]:.9g} s)")
    return arr


def _positive(name: str, value, unit: str = "s") -> float:
    arr = _numbers(name, value)
    if arr.ndim != 0:
        raise ValueError(f"{name} must be one number [{unit}], got shape {arr.shape}")
    x = float(arr)
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} must be a positive finite number [{unit}], got {x}")
    return x


def _limit(name: str, value, n: int, unit: str) -> np.ndarray | None:
    """``vmax``/``amax``: None, or one positive finite number, or one per joint -> (n,)."""
    if value is None:
        return None
    arr = _numbers(name, value)
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
        per = ""
    elif arr.shape == (n,):
        per = "joint"
    else:
        raise ValueError(f"{name} has shape {arr.shape}; expected one number or one per joint, ({n},)")
    bad = np.flatnonzero(~(np.isfinite(arr) & (arr > 0)))
    if bad.size:
        where = f": joint {bad[0] + 1} has" if per else " is"
        raise ValueError(f"{name} must be a positive finite number [{unit}]{where} {arr[bad[0]]}")
    return arr


def _count(name: str, value, least: int = 2) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)):
        raise ValueError(f"{name} must be a whole number >= {least}, got {value!r}")
    value = int(value)
    if value < least:
        raise ValueError(f"{name} must be a whole number >= {least}, got {value}")
    return value


def _rows_fit(rows: int, n: int):
    if rows * n > MAX_VALUES:
        raise ValueError(f"{rows:,} samples of {n} joints are {rows * n:,} values; at most {MAX_VALUES:,} "
                         f"are built: ask for fewer samples")


def _up(x: float) -> str:
    """``x`` rounded up to 6 significant digits, as text: a duration printed this way is never too short."""
    if x == 0 or not math.isfinite(x):
        return f"{x:g}"
    d = Context(prec=6, rounding=ROUND_CEILING).plus(Decimal(x))
    return f"{float(d):g}"


def _unit_hint(name: str) -> str:
    return {"vmax": "rad/s or m/s", "amax": "rad/s^2 or m/s^2"}[name]


# --------------------------------------------------------------------------------------------- Motion

@dataclass(frozen=True, eq=False)
class Motion:
    """A joint-space motion: ``t`` (N,) [s], ``q``, ``qd``, ``qdd`` (N, n) [rad, rad/s, rad/s^2 or m, m/s,
    m/s^2], and ``description``, how it was built (e.g. "quintic through 3 waypoints, 4 s").

    ``len(motion)`` is N, ``motion.dof`` is n, ``motion.duration`` is t[-1] - t[0] [s].
    ``motion.sample(t)`` evaluates the construction exactly at other times (not for a motion
    given as samples, which has no exact form between them). The arrays are read-only.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    description: str = ""
    _evaluate: _Evaluator | None = field(default=None, repr=False, kw_only=True)

    def __post_init__(self):
        t = _times("t", self.t)
        q = _table("q", self.q)
        if q.shape[0] != t.size:
            raise ValueError(f"q has {q.shape[0]} rows but t has {t.size}")
        arrays = {"t": t, "q": q}
        for name in ("qd", "qdd"):
            arr = _numbers(name, getattr(self, name))
            if arr.shape != q.shape:
                raise ValueError(f"{name} has shape {arr.shape}; expected {q.shape}, as q")
            arrays[name] = _table(name, arr, n=q.shape[1])
        for name, arr in arrays.items():
            arr = np.array(arr, dtype=float)  # own copy, then read-only
            arr.flags.writeable = False
            object.__setattr__(self, name, arr)
        if not isinstance(self.description, str):
            raise ValueError(f"description must be text, got {type(self.description).__name__}")

    def __len__(self) -> int:
        return self.t.size

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return self.q.shape[1]

    @property
    def duration(self) -> float:
        """t[-1] - t[0] [s]."""
        return float(self.t[-1] - self.t[0])

    def __repr__(self) -> str:
        return (f"Motion({len(self)} sample{'s' * (len(self) != 1)}, {self.dof} joint{'s' * (self.dof != 1)}, "
                f"{self.duration:g} s: {self.description})")

    def sample(self, t) -> "Motion | JointState":
        """The same motion at the times ``t`` [s] (strictly increasing (M,), within [t[0], t[-1]]),
        evaluated exactly from its construction: a Motion of M samples, same description. For one
        time (a number) the state then, a :class:`JointState` of (n,) arrays (``q, qd, qdd = m.sample(1.0)``)."""
        if self._evaluate is None:
            raise ValueError(f"this motion ({self.description or 'given as samples'}) has no exact form "
                             "between its samples; sample() needs a motion built by quintic, trapezoidal "
                             "or waypoints")
        one = np.ndim(t) == 0
        times = _times("t", np.atleast_1d(_numbers("t", t)))
        start, end = float(self.t[0]), float(self.t[-1])
        slack = 1e-12 * max(1.0, abs(start), abs(end))
        outside = np.flatnonzero((times < start - slack) | (times > end + slack))
        if outside.size:
            i = outside[0]
            raise ValueError(f"t: row {i + 1} ({times[i]:.9g} s) is outside the motion, "
                             f"[{start:.9g}, {end:.9g}] s")
        _rows_fit(times.size, self.dof)
        times = np.clip(times, start, end)
        motion = motion_from_evaluator(times, self._evaluate, self.description)
        if one:
            return JointState(float(motion.t[0]), motion.q[0], motion.qd[0], motion.qdd[0])
        return motion


def motion_from_evaluator(t: np.ndarray, evaluate: _Evaluator, description: str) -> Motion:
    """The :class:`Motion` that ``evaluate`` gives at the times ``t`` (M,) [s], exact between them.

    ``evaluate(t)`` returns (q, qd, qdd), each (M, n), in joint units [rad or m, /s, /s^2]; the
    motion keeps ``evaluate`` for :meth:`Motion.sample`. Raises ValueError if any value is not
    finite (a duration too short for the distance).
    """
    with np.errstate(over="ignore", invalid="ignore"):
        q, qd, qdd = evaluate(t)
    if not (np.isfinite(q).all() and np.isfinite(qd).all() and np.isfinite(qdd).all()):
        raise ValueError(f"{description}: the rates or accelerations overflow (a duration too short "
                         "for the distance); give a longer duration")
    return Motion(t, q, qd, qdd, description, _evaluate=evaluate)


# --------------------------------------------------------------------------------------------- quintic

def _quintic_evaluator(q0: np.ndarray, q1: np.ndarray, T: float) -> _Evaluator:
    """q(t) = q0 + (q1 - q0) s(t/T), s = 10 tau^3 - 15 tau^4 + 6 tau^5; at rest outside [0, T]."""
    dq = q1 - q0

    def evaluate(t):
        tau = np.clip(np.asarray(t, dtype=float) / T, 0.0, 1.0)[:, None]
        s = tau ** 3 * (10.0 + tau * (-15.0 + 6.0 * tau))
        ds = 30.0 * tau ** 2 * (1.0 - tau) ** 2
        dds = 60.0 * tau * (1.0 - tau) * (1.0 - 2.0 * tau)
        q = np.where(tau >= 1.0, q1, q0 + dq * s)
        return q, dq * (ds / T), dq * (dds / T ** 2)

    return evaluate


def _quintic_times(dq: np.ndarray, vmax, amax) -> np.ndarray:
    """Per joint, the shortest rest-to-rest quintic duration within the limits [s] (0 for no motion)."""
    D = np.abs(dq)
    need = np.zeros_like(D)
    if vmax is not None:
        need = np.maximum(need, QUINTIC_PEAK_RATE * D / vmax)
    if amax is not None:
        need = np.maximum(need, np.sqrt(QUINTIC_PEAK_ACCELERATION * D / amax))
    return need


def _move(q0, q1, vmax, amax):
    """The endpoints and the rate limits of a point-to-point move, checked: (q0, q1, vmax, amax)."""
    q0 = _vector("q0", q0)
    q1 = _vector("q1", q1, q0.size)
    return q0, q1, _limit("vmax", vmax, q0.size, _unit_hint("vmax")), _limit("amax", amax, q0.size,
                                                                             _unit_hint("amax"))


def _quintic_limits(q0, q1, vmax, amax):
    if vmax is None and amax is None:
        raise ValueError("give vmax [rad/s or m/s], amax [rad/s^2 or m/s^2] or both")
    return _move(q0, q1, vmax, amax)


def fastest_quintic_duration(q0, q1, vmax=None, amax=None) -> float:
    """The shortest duration [s] of a rest-to-rest quintic from ``q0`` to ``q1`` (n,) [rad or m] within
    ``vmax`` [rad/s or m/s] and ``amax`` [rad/s^2 or m/s^2] (one number or one per joint; either may be
    None for no limit, not both).

    Closed form: the quintic's peak rate is 15/8 |dq|/T and its peak acceleration 10/sqrt(3) |dq|/T^2,
    so T = max over joints of max(15/8 |dq|/vmax, sqrt(10/sqrt(3) |dq|/amax)); the limiting joint then
    reaches its limit exactly. 0.0 when q0 == q1.
    """
    q0, q1, vmax, amax = _quintic_limits(q0, q1, vmax, amax)
    return float(_quintic_times(q1 - q0, vmax, amax).max())


def _check_quintic(dq, T, vmax, amax, where=""):
    """ValueError naming the joint when a quintic of duration T breaks vmax or amax."""
    need = _quintic_times(dq, vmax, amax)
    if (need <= T).all():
        return
    j = int(np.argmax(need))
    D = abs(dq[j])
    parts = []
    if vmax is not None and QUINTIC_PEAK_RATE * D / T > vmax[j]:
        parts.append(f"peak rate {QUINTIC_PEAK_RATE * D / T:.6g} > vmax {vmax[j]:g}")
    if amax is not None and QUINTIC_PEAK_ACCELERATION * D / T ** 2 > amax[j]:
        parts.append(f"peak acceleration {QUINTIC_PEAK_ACCELERATION * D / T ** 2:.6g} > amax {amax[j]:g}")
    raise ValueError(f"{where}duration {T:g} s is too short for joint {j + 1} ({', '.join(parts)}); "
                     f"the shortest duration within the limits is {_up(need[j])} s")


def quintic(q0, q1, duration=None, samples=200, *, vmax=None, amax=None) -> Motion:
    """Rest-to-rest quintic polynomial from ``q0`` to ``q1`` (n,) [rad or m] in ``duration`` [s].

    q(t) = q0 + (q1 - q0) (10 tau^3 - 15 tau^4 + 6 tau^5), tau = t / duration: zero rate and
    acceleration at both ends, every joint on the same profile (a straight line in joint space).
    ``samples`` (>= 2) equally spaced times from 0 to duration.

    With ``duration=None``, give ``vmax`` [rad/s or m/s] and/or ``amax`` [rad/s^2 or m/s^2]: the motion
    takes :func:`fastest_quintic_duration`. With both a duration and limits, a duration too short raises
    ValueError naming the joint and the shortest duration.
    """
    q0, q1, vmax, amax = _move(q0, q1, vmax, amax)
    samples = _count("samples", samples)
    _rows_fit(samples, q0.size)
    if duration is None:
        if vmax is None and amax is None:
            raise ValueError("give a duration [s], or vmax and/or amax for the fastest quintic within them")
        T = float(_quintic_times(q1 - q0, vmax, amax).max())
        if T == 0:
            raise ValueError("q0 and q1 are equal: there is no motion to time; give a duration [s] to stay still")
        how = "fastest within " + " and ".join(k for k, v in (("vmax", vmax), ("amax", amax)) if v is not None)
    else:
        T = _positive("duration", duration)
        _check_quintic(q1 - q0, T, vmax, amax)
        how = ""
    description = f"rest-to-rest quintic, {T:g} s" + (f" ({how})" if how else "")
    return motion_from_evaluator(np.linspace(0.0, T, samples), _quintic_evaluator(q0, q1, T), description)


# --------------------------------------------------------------------------------------------- trapezoid

def _trapezoid_times(D: np.ndarray, vmax: np.ndarray, amax: np.ndarray):
    """Per joint: minimum time [s] and whether the profile is triangular (vmax not reached)."""
    triangular = D * amax < vmax ** 2
    need = np.where(triangular, 2.0 * np.sqrt(D / amax), D / vmax + vmax / amax)
    need = np.where(D == 0, 0.0, need)
    return need, triangular


def _trapezoid_plan(q0, q1, vmax, amax, T, where=""):
    """Duration T [s] (the fastest if None) and per-joint acceleration time ta (n,) [s]."""
    D = np.abs(q1 - q0)
    need, triangular = _trapezoid_times(D, vmax, amax)
    if T is None:
        T = float(need.max())
        if T == 0:
            raise ValueError(f"{where}the start and the end are equal: there is no motion to time; "
                             "give a duration [s] to stay still")
    elif (need > T).any():
        j = int(np.argmax(need))
        others = [k + 1 for k in np.flatnonzero(need > T) if k != j]
        also = f"; joint{'s' * (len(others) > 1)} {', '.join(map(str, others))} cannot finish in time either" \
            if others else ""
        raise ValueError(f"{where}duration {T:g} s is too short for joint {j + 1}: moving {D[j]:g} within "
                         f"vmax {vmax[j]:g} and amax {amax[j]:g} takes at least {_up(need[j])} s{also}")
    # Each joint keeps the shape of its own fastest profile, slowed down to end at T (time scaling by
    # need / T): rates scale by need / T, accelerations by (need / T)^2, so the limits still hold.
    ta_fast = np.where(triangular, need / 2.0, vmax / amax)
    ta = np.where(triangular, T / 2.0, ta_fast * (T / np.where(need > 0, need, 1.0)))
    ta = np.where(D == 0, T / 2.0, np.minimum(ta, T / 2.0))
    return T, ta


def _trapezoid_evaluator(q0: np.ndarray, q1: np.ndarray, T: float, ta: np.ndarray) -> _Evaluator:
    """Per joint: accelerate for ta, cruise, decelerate for ta, ending at T; at rest outside [0, T].

    An instant where the acceleration switches belongs to the phase that starts there: qdd(0) = +a,
    qdd(ta) = 0 (or -a for a triangle), qdd(T - ta) = -a, qdd(T) = 0 (at rest).
    """
    dq = q1 - q0
    sign, D = np.sign(dq), np.abs(dq)
    v = D / (T - ta)  # cruise rate: D = v (T - ta)
    a = v / ta

    def evaluate(t):
        t = np.asarray(t, dtype=float)[:, None]
        acc, rest = t < ta, t >= T
        dec = (t >= T - ta) & ~rest
        s = np.where(rest, D, np.where(dec, D - 0.5 * a * (T - t) ** 2,
                                       np.where(acc, 0.5 * a * np.maximum(t, 0.0) ** 2,
                                                v * (t - 0.5 * ta))))
        ds = np.where(rest, 0.0, np.where(dec, a * (T - t), np.where(acc, a * np.maximum(t, 0.0), v)))
        dds = np.where(rest, 0.0, np.where(dec, -a, np.where(acc, np.where(t < 0, 0.0, a), 0.0)))
        q = np.where(rest, q1, q0 + sign * s)
        return q, sign * ds, sign * dds

    return evaluate


def fastest_trapezoidal_duration(q0, q1, vmax, amax) -> float:
    """The shortest duration [s] of :func:`trapezoidal` from ``q0`` to ``q1`` (n,) [rad or m] within
    ``vmax`` [rad/s or m/s] and ``amax`` [rad/s^2 or m/s^2] (one number or one per joint): per joint
    |dq|/vmax + vmax/amax, or 2 sqrt(|dq|/amax) when |dq| < vmax^2/amax (triangle); the largest.
    0.0 when q0 == q1."""
    q0, q1, vmax, amax = _move(q0, q1, vmax, amax)
    if vmax is None or amax is None:
        raise ValueError("a trapezoidal profile needs both vmax [rad/s or m/s] and amax [rad/s^2 or m/s^2]")
    return float(_trapezoid_times(np.abs(q1 - q0), vmax, amax)[0].max())


def trapezoidal(q0, q1, vmax, amax, duration=None, samples=200) -> Motion:
    """Trapezoidal velocity profile per joint from ``q0`` to ``q1`` (n,) [rad or m], at rest at both ends.

    Each joint accelerates at ``amax`` [rad/s^2 or m/s^2] up to ``vmax`` [rad/s or m/s], cruises, and
    decelerates; a joint too close to reach vmax has a triangular profile. The joints are synchronised to
    finish together: with ``duration=None`` the slowest joint sets the time (it reaches its limits
    exactly) and every other joint is its own fastest profile slowed down uniformly in time to end then
    (its peak rate scaled by t_joint/T, its acceleration by (t_joint/T)^2; its profile keeps its shape).
    A given ``duration`` [s] is checked: too short raises ValueError naming the joint (from 1) and the
    shortest duration. ``samples`` (>= 2) equally spaced times from 0 to the duration.

    qdd is piecewise constant (+a, 0, -a), discontinuous at the switching instants: a sample at a
    switching instant takes the value of the phase that starts there (qdd(0) = +a, qdd(T) = 0).
    """
    q0, q1, vmax, amax = _move(q0, q1, vmax, amax)
    samples = _count("samples", samples)
    _rows_fit(samples, q0.size)
    if vmax is None or amax is None:
        raise ValueError("a trapezoidal profile needs both vmax [rad/s or m/s] and amax [rad/s^2 or m/s^2]")
    T = None if duration is None else _positive("duration", duration)
    T, ta = _trapezoid_plan(q0, q1, vmax, amax, T)
    how = " (fastest within vmax and amax)" if duration is None else ""
    description = f"trapezoidal velocity profile, joints synchronised, {T:g} s{how}"
    return motion_from_evaluator(np.linspace(0.0, T, samples), _trapezoid_evaluator(q0, q1, T, ta), description)


# --------------------------------------------------------------------------------------------- waypoints

def _piecewise(evaluators, bounds: np.ndarray, durations: np.ndarray) -> _Evaluator:
    """Segments k on [bounds[k], bounds[k+1]); an instant at a boundary belongs to the segment that
    starts there, the final instant to the last segment's end (its own duration, not a difference of
    cumulative sums, which may fall short of it by round-off)."""
    last = len(evaluators) - 1

    def evaluate(t):
        t = np.asarray(t, dtype=float)
        seg = np.clip(np.searchsorted(bounds, t, side="right") - 1, 0, last)
        local = np.where(t >= bounds[-1], durations[-1], t - bounds[seg])
        parts = None
        for k, ev in enumerate(evaluators):
            rows = np.flatnonzero(seg == k)
            if rows.size == 0:
                continue
            values = ev(local[rows])
            if parts is None:
                parts = [np.empty((t.size, values[0].shape[1])) for _ in range(3)]
            for out, v in zip(parts, values):
                out[rows] = v
        return tuple(parts)

    return evaluate


def _segment_grid(bounds: np.ndarray, per: int) -> np.ndarray:
    """``per`` samples per segment, the boundaries shared (exactly the cumulative durations)."""
    pieces = [np.linspace(bounds[k], bounds[k + 1], per)[:-1] for k in range(len(bounds) - 1)]
    return np.concatenate(pieces + [bounds[-1:]])


def _spline(bounds: np.ndarray, points: np.ndarray):
    """Interpolating quintic spline through the points at the times bounds, zero rate and acceleration
    at both ends (C4: continuous rate, acceleration, jerk and snap)."""
    from scipy.interpolate import make_interp_spline

    zero = np.zeros(points.shape[1])
    return make_interp_spline(bounds, points, k=5, bc_type=([(1, zero), (2, zero)], [(1, zero), (2, zero)]))


def _spline_evaluator(spl) -> _Evaluator:
    d1, d2 = spl.derivative(1), spl.derivative(2)
    lo, hi = spl.t[0], spl.t[-1]

    def evaluate(t):
        t = np.clip(np.asarray(t, dtype=float), lo, hi)
        return spl(t), d1(t), d2(t)

    return evaluate


def _spline_peaks(spl):
    """Per joint: (peak |qd|, its time, peak |qdd|, its time), exact: the extremes of a piecewise
    polynomial are at its breakpoints or where its derivative vanishes."""
    from scipy.interpolate import BSpline, PPoly

    out = np.zeros((4, spl.c.shape[1]))
    for j in range(spl.c.shape[1]):
        one = BSpline(spl.t, spl.c[:, j], spl.k)
        for row, order in ((0, 1), (2, 2)):
            f = PPoly.from_spline(one.derivative(order))
            roots = f.derivative().roots(extrapolate=False)
            candidates = np.concatenate([f.x, roots[np.isfinite(roots)]])
            values = np.abs(f(candidates))
            i = int(np.argmax(values))
            out[row, j], out[row + 1, j] = values[i], candidates[i]
    return out


def waypoints(points, durations=None, *, kind="quintic", vmax=None, amax=None,
              samples_per_segment=100) -> Motion:
    """A motion through the waypoints ``points`` (K, n) [rad or m], K >= 2, starting at t = 0.

    ``kind``:

    * ``"quintic"`` (default): a rest-to-rest :func:`quintic` per segment: the arm **stops at every
      waypoint** (zero rate and acceleration there), so that each waypoint is reached exactly and the
      path between two waypoints is a straight line in joint space; simple and safe to check, slower
      than passing through.
    * ``"trapezoidal"``: a rest-to-rest :func:`trapezoidal` profile per segment (needs vmax and amax),
      stopping at every waypoint too.
    * ``"spline"``: one quintic spline through every waypoint (``scipy.interpolate.make_interp_spline``,
      k=5), with continuous rate, acceleration and jerk, at rest (zero rate and acceleration) only at the
      first and the last waypoint; between waypoints it may overshoot them.

    ``durations`` (K-1,) [s] gives each segment's duration. With ``durations=None``, ``vmax`` [rad/s or
    m/s] and ``amax`` [rad/s^2 or m/s^2] (one number or one per joint) set them: the fastest segment
    within the limits for "quintic" and "trapezoidal"; for "spline", the quintic's fastest segment
    segment proportions (or, with both limits, the trapezoid's fastest or sqrt(distance/amax), whichever
    ends first) stretched by one factor so that the spline just respects the limits: its limiting joint
    reaches one of them exactly. This is not a time-optimal spline. Given both, the durations are checked
    against the limits (ValueError naming the segment and the joint).

    ``samples_per_segment`` (>= 2) samples per segment, the boundaries shared: N = (K - 1)(S - 1) + 1
    rows, and row k (S - 1) (from 0) is waypoint k, at the cumulative duration. With "trapezoidal", a
    sample at a waypoint takes the acceleration of the segment that starts there.
    """
    if kind not in ("quintic", "trapezoidal", "spline"):
        raise ValueError(f"kind must be 'quintic', 'trapezoidal' or 'spline', got {kind!r}")
    pts = _table("points", points, rows_name="waypoint")
    K, n = pts.shape
    if K < 2:
        raise ValueError(f"waypoints needs at least 2 points; got {K}")
    per = _count("samples_per_segment", samples_per_segment)
    _rows_fit((K - 1) * (per - 1) + 1, n)
    vmax = _limit("vmax", vmax, n, _unit_hint("vmax"))
    amax = _limit("amax", amax, n, _unit_hint("amax"))
    if kind == "trapezoidal" and (vmax is None or amax is None):
        raise ValueError("kind='trapezoidal' needs both vmax [rad/s or m/s] and amax [rad/s^2 or m/s^2]")

    def segment(k):
        return f"segment {k + 1} (waypoint {k + 1} to {k + 2}): "

    if durations is None:
        if vmax is None and amax is None:
            raise ValueError("give durations (K-1,) [s], or vmax and/or amax for the fastest segments")
        if kind == "trapezoidal":
            times = np.array([_trapezoid_times(np.abs(pts[k + 1] - pts[k]), vmax, amax)[0].max()
                              for k in range(K - 1)])
        else:
            times = np.array([_quintic_times(pts[k + 1] - pts[k], vmax, amax).max() for k in range(K - 1)])
        still = np.flatnonzero(times == 0)
        if still.size:
            k = still[0]
            raise ValueError(f"{segment(k)}the waypoints are equal: a stop there needs a duration; give "
                             "durations [s]")
        how = "fastest within " + " and ".join(k for k, v in (("vmax", vmax), ("amax", amax)) if v is not None)
    else:
        times = _numbers("durations", durations)
        if times.shape != (K - 1,):
            raise ValueError(f"durations has shape {times.shape}; expected ({K - 1},), one per segment "
                             f"between the {K} waypoints")
        bad = np.flatnonzero(~(np.isfinite(times) & (times > 0)))
        if bad.size:
            raise ValueError(f"durations: segment {bad[0] + 1} has {times[bad[0]]}; every duration must be a "
                             "positive finite number [s]")
        how = ""

    if kind == "spline":
        bounds = np.concatenate([[0.0], np.cumsum(times)])
        spl = _spline(bounds, pts)
        if vmax is not None or amax is not None:
            def excess(spl):
                """Per joint: the factor by which the spline's time must stretch to just meet the limits."""
                peaks = _spline_peaks(spl)
                ratio = np.zeros(n)
                if vmax is not None:
                    ratio = np.maximum(ratio, peaks[0] / vmax)
                if amax is not None:
                    ratio = np.maximum(ratio, np.sqrt(peaks[2] / amax))
                return ratio, peaks

            if durations is None:
                # Segment proportions: the quintic's fastest, and where both limits are given the
                # trapezoid's fastest and sqrt(distance / amax); each stretched by one factor to meet
                # the limits (q(t / c): rates / c, accelerations / c^2); the shortest total is kept.
                steps = np.abs(np.diff(pts, axis=0))
                shapes = [times]
                if vmax is not None and amax is not None:
                    shapes.append(np.array([_trapezoid_times(d, vmax, amax)[0].max() for d in steps]))
                    shapes.append(np.sqrt((steps / amax).max(axis=1)))
                best = None
                for shape in shapes:
                    b = np.concatenate([[0.0], np.cumsum(shape)])
                    c = float(excess(_spline(b, pts))[0].max())
                    if best is None or b[-1] * c < best[0]:
                        best = (b[-1] * c, shape * c)
                times = best[1]
                bounds = np.concatenate([[0.0], np.cumsum(times)])
                spl = _spline(bounds, pts)
            else:
                ratio, peaks = excess(spl)
                scale = float(ratio.max())
                if scale > 1:
                    j = int(np.argmax(ratio))
                    if vmax is not None and peaks[0, j] > vmax[j]:
                        what = f"peak rate {peaks[0, j]:.6g} at t = {peaks[1, j]:.6g} s > vmax {vmax[j]:g}"
                    else:
                        what = (f"peak acceleration {peaks[2, j]:.6g} at t = {peaks[3, j]:.6g} s > "
                                f"amax {amax[j]:g}")
                    raise ValueError(f"the spline is too fast for joint {j + 1} ({what}); every duration "
                                     f"multiplied by {_up(scale)} respects the limits")
        evaluate = _spline_evaluator(spl)
        name = "quintic spline"
        extra = ", continuous rate and acceleration"
        if durations is None:
            how = how.replace("fastest within", "stretched to just meet")
    else:
        evaluators = []
        for k in range(K - 1):
            a, b = pts[k], pts[k + 1]
            if kind == "quintic":
                if durations is not None:
                    _check_quintic(b - a, float(times[k]), vmax, amax, segment(k))
                evaluators.append(_quintic_evaluator(a, b, float(times[k])))
            else:
                T, ta = _trapezoid_plan(a, b, vmax, amax, float(times[k]), segment(k))
                evaluators.append(_trapezoid_evaluator(a, b, T, ta))
        bounds = np.concatenate([[0.0], np.cumsum(times)])
        evaluate = _piecewise(evaluators, bounds, times)
        name, extra = kind, ", at rest at each"
    total = float(bounds[-1])
    description = f"{name} through {K} waypoints{extra}, {total:g} s" + (f" ({how})" if how else "")
    return motion_from_evaluator(_segment_grid(bounds, per), evaluate, description)


# --------------------------------------------------------------------------------------------- samples

def _noise(t: np.ndarray, y: np.ndarray) -> float:
    """Standard deviation of the noise in samples y(t), estimated from the residuals of each sample from
    the quintic through its 3 + 3 neighbours (exact for polynomials up to degree 5, so a smooth motion
    contributes almost nothing), scaled to unit noise variance, robustly (median absolute value, 1.4826).
    Works for uneven sampling. 0 with fewer than 7 samples."""
    N = t.size
    if N < 7:
        return 0.0
    i = np.arange(3, N - 3)
    offsets = (-3, -2, -1, 1, 2, 3)
    tn = np.stack([t[i + o] for o in offsets], axis=1)
    ti = t[i]
    w = np.ones_like(tn)
    for m in range(6):
        for l in range(6):
            if l != m:
                w[:, m] *= (ti - tn[:, l]) / (tn[:, m] - tn[:, l])
    r = y[i] - (w * np.stack([y[i + o] for o in offsets], axis=1)).sum(axis=1)
    return float(1.4826 * np.median(np.abs(r) / np.sqrt(1.0 + (w ** 2).sum(axis=1))))


def _derivatives(t: np.ndarray, y: np.ndarray, noise: float | None):
    """First and second derivatives of a smoothing spline of y(t) (one column), at t."""
    from scipy.interpolate import UnivariateSpline

    k = min(5, t.size - 1)
    sigma = _noise(t, y) if noise is None else noise
    scale = float(np.abs(y).max())
    s = 0.0 if sigma <= 1e-10 * scale else SMOOTHING * t.size * sigma ** 2
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # FITPACK's notes on its knot search; its spline is still used
        spl = UnivariateSpline(t, y, k=k, s=s)
    d1 = spl.derivative(1)(t)
    d2 = spl.derivative(2)(t) if k >= 2 else np.zeros_like(t)
    return d1, d2


def from_samples(t, q, qd=None, qdd=None, *, noise=None) -> Motion:
    """A Motion from samples: times ``t`` (N,) [s], strictly increasing, N >= 2; positions ``q`` (N, n)
    [rad or m]; optionally rates ``qd`` [rad/s or m/s] and accelerations ``qdd`` [rad/s^2 or m/s^2],
    (N, n). Given arrays are kept as they are (q is never smoothed).

    Missing rates and accelerations come from a smoothing spline of the positions, joint by joint,
    evaluated with the spline's exact derivatives: a quintic ``scipy.interpolate.UnivariateSpline``
    (degree min(5, N - 1)) with smoothing factor s = 1.5 N noise^2, where ``noise`` [rad or m] is the
    standard deviation of the position noise (one number or one per joint); by default it is estimated
    from the data (residuals of each sample from the quintic through its six neighbours), so exact
    samples of a smooth motion are interpolated and noisy ones smoothed. ``noise=0`` interpolates.
    With qd given and qdd missing, qdd is the derivative of a smoothing spline of the given qd (its
    noise estimated the same way). Near the two ends the derivatives are less accurate than inside.

    Errors name the row and the joint counted from 1. The motion has no exact form between the samples:
    ``sample()`` is refused.
    """
    t = _times("t", t)
    if t.size < 2:
        raise ValueError(f"t has {t.size} sample; at least 2 are needed")
    q = _table("q", q)
    if q.shape[0] != t.size:
        raise ValueError(f"q has {q.shape[0]} rows but t has {t.size}")
    n = q.shape[1]
    given = {}
    for name, value in (("qd", qd), ("qdd", qdd)):
        if value is None:
            continue
        arr = _table(name, value, n=n)
        if arr.shape[0] != t.size:
            raise ValueError(f"{name} has {arr.shape[0]} rows but t has {t.size}")
        given[name] = arr
    if noise is not None:
        sigma = _numbers("noise", noise)
        sigma = np.full(n, float(sigma)) if sigma.ndim == 0 else sigma
        if sigma.shape != (n,):
            raise ValueError(f"noise has shape {sigma.shape}; expected one number or one per joint, ({n},)")
        bad = np.flatnonzero(~(np.isfinite(sigma) & (sigma >= 0)))
        if bad.size:
            raise ValueError(f"noise must be a finite number >= 0 [rad or m]: joint {bad[0] + 1} has "
                             f"{sigma[bad[0]]}")
    else:
        sigma = [None] * n
    out_qd, out_qdd = given.get("qd"), given.get("qdd")
    if out_qd is None:
        d1, d2 = np.empty_like(q), np.empty_like(q)
        for j in range(n):
            d1[:, j], d2[:, j] = _derivatives(t, q[:, j], sigma[j])
        out_qd = d1
        if out_qdd is None:
            out_qdd = d2
            how = "rates and accelerations from a smoothing spline of the positions"
        else:
            how = "rates from a smoothing spline of the positions; accelerations as given"
    elif out_qdd is None:
        out_qdd = np.empty_like(q)
        for j in range(n):
            out_qdd[:, j] = _derivatives(t, out_qd[:, j], None)[0]
        how = "rates as given; accelerations from a smoothing spline of the given rates"
    else:
        how = "rates and accelerations as given"
    description = f"from {t.size} samples over {t[-1] - t[0]:g} s; {how}"
    return Motion(t, q, out_qd, out_qdd, description)
