"""Can the arm still do the task? Joint torques along a motion against the drives' limits.

    report = sd.check_task(arm, motion)                      # a TaskReport: table, verdict, plot()
    sd.check_task(arm, motion, gravity=["earth", "moon"])    # one table for a ground test and the mission
    best = sd.max_payload(arm, motion, com=[0, 0, 0.1])      # the heaviest payload the task allows

A motion is a :class:`spacedyn.trajectory.Motion` (or anything with ``t``, ``q``, ``qd``, ``qdd``
arrays), or a ``(K, n)`` array of poses held at rest. Torques come from the one Newton-Euler
recursion (:func:`spacedyn.inverse_dynamics`, batched over the motion), split into the parts the
source paper names: gravity G(q), inertia M(q) qdd + V(q, qd) (accelerating the links, Coriolis and
centrifugal terms included), friction F(qd) and the end-effector wrench J(q)^T f_ext.

Units: tau [N m or N], rates [rad/s or m/s], accelerations [rad/s^2 or m/s^2], positions [rad or m],
t [s], margins in % of the limit (100 % = unused, 0 % = at the limit, negative = over it).
Joints are numbered from 1, as people count them.
"""

from __future__ import annotations

import html
from dataclasses import dataclass, field, replace

import numpy as np

from spacedyn.algorithms.kinematics import jacobian
from spacedyn.core.scalars import REST_BAND
from spacedyn.applications.retime import retime, uniform_slowing
from spacedyn.applications.trajectory import Motion
from spacedyn.model.parts import limit_value
from spacedyn.numeric.fixed import friction_torques, gravity_torques, inverse_dynamics

__all__ = ["TaskReport", "TaskComparison", "JointCheck", "PayloadLimit", "check_task", "max_payload",
           "as_motion"]


@dataclass(frozen=True)
class _Samples:
    """The motion as arrays: t (K,) [s] (None for static poses), q, qd, qdd (K, n)."""

    t: np.ndarray | None
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    description: str


def as_motion(robot, motion) -> _Samples:
    """The samples of ``motion``: a Motion-like object (``t, q, qd, qdd``), a tuple ``(t, q, qd, qdd)``,
    or a (K, n) array of static poses (held at rest: qd = qdd = 0)."""
    n = robot.dof
    if all(hasattr(motion, k) for k in ("t", "q", "qd", "qdd")):
        t, q, qd, qdd = (np.asarray(getattr(motion, k), dtype=float) for k in ("t", "q", "qd", "qdd"))
        description = getattr(motion, "description", "") or f"{len(q)} samples over {t[-1] - t[0]:.3g} s"
    elif isinstance(motion, tuple) and len(motion) == 4:
        t, q, qd, qdd = (np.asarray(x, dtype=float) for x in motion)
        description = f"{len(q)} samples over {t[-1] - t[0]:.3g} s"
    else:
        q = np.atleast_2d(np.asarray(motion, dtype=float))
        t, qd, qdd = None, np.zeros_like(q), np.zeros_like(q)
        description = f"{len(q)} static pose{'s' if len(q) != 1 else ''} (held at rest)"
    for name, arr in (("q", q), ("qd", qd), ("qdd", qdd)):
        if arr.ndim != 2 or arr.shape[1] != n or arr.shape[0] == 0:
            raise ValueError(f"the motion's {name} has shape {arr.shape}; {robot.name} needs (K, {n})")
        if not np.isfinite(arr).all():
            raise ValueError(f"the motion's {name} holds non-finite values")
    if t is not None and (t.shape != (len(q),) or not np.isfinite(t).all()):
        raise ValueError(f"the motion's t has shape {t.shape}; expected ({len(q)},), finite")
    return _Samples(t, q, qd, qdd, description)


#: the units a revolute joint's positions, rates and accelerations can be shown in (values stay SI)
ANGLE_UNITS = ("rad", "deg")

#: relative round-off below which a value at its limit counts as within it (a motion built to reach
#: a rate limit exactly must not fail on the last bit)
_ROUND_OFF = 1e-9


@dataclass(frozen=True)
class JointCheck:
    """One joint along the motion, against its limits (None where the robot file gives none).

    ``peak`` = max |tau| [N m or N] at sample ``worst`` (time ``time`` [s], configuration ``q_worst``);
    ``parts``: gravity, inertia, friction and wrench at that instant (they add up to tau there);
    ``margin`` [%] = 100 (1 - peak / effort); ``peak_rate`` (max |qd|) against ``velocity``;
    ``peak_acceleration`` against ``acceleration``; ``range_used`` (min q, max q) against
    (``lower``, ``upper``). ``ok`` is False when any given limit is exceeded.
    """

    joint: int
    unit: str
    peak: float
    worst: int
    time: float | None
    q_worst: np.ndarray
    parts: dict
    effort: float | None
    peak_rate: float
    velocity: float | None
    peak_acceleration: float
    acceleration: float | None
    range_used: tuple
    lower: float | None
    upper: float | None

    @property
    def margin(self) -> float | None:
        return None if self.effort is None else 100.0 * (1.0 - self.peak / self.effort)

    @property
    def problems(self) -> list:
        """What this joint exceeds, in words (SI units)."""
        return self.problems_in("rad")

    def problems_in(self, angles: str = "rad") -> list:
        """What this joint exceeds, in words; a revolute joint's positions, rates and accelerations in
        ``angles`` ("rad" or "deg")."""
        out = []
        over = lambda value, limit: value > limit * (1 + _ROUND_OFF)  # noqa: E731  (a limit met exactly is kept)
        if self.effort is not None and over(self.peak, self.effort):
            out.append(f"torque {self.peak:.4g} {self.unit} over its {self.effort:.4g} {self.unit} limit")
        scale, length = self.length_unit(angles)
        if self.velocity is not None and over(self.peak_rate, self.velocity):
            out.append(f"rate {scale * self.peak_rate:.4g} {length}/s over its {scale * self.velocity:.4g} "
                       f"{length}/s limit")
        if self.acceleration is not None and over(self.peak_acceleration, self.acceleration):
            out.append(f"acceleration {scale * self.peak_acceleration:.4g} {length}/s^2 over its "
                       f"{scale * self.acceleration:.4g} {length}/s^2 limit")
        lo, hi = self.range_used
        if self.lower is not None and lo < self.lower - _ROUND_OFF * max(1.0, abs(self.lower)):
            out.append(f"position {scale * lo:.4g} {length} below its lower limit {scale * self.lower:.4g} {length}")
        if self.upper is not None and hi > self.upper + _ROUND_OFF * max(1.0, abs(self.upper)):
            out.append(f"position {scale * hi:.4g} {length} above its upper limit {scale * self.upper:.4g} {length}")
        return out

    def length_unit(self, angles: str = "rad") -> tuple:
        """(factor from SI, unit) of this joint's positions: (1, "m") for a prismatic joint, (1, "rad") or
        (180/pi, "deg") for a revolute one, by ``angles``."""
        if angles not in ANGLE_UNITS:
            raise ValueError(f"angles={angles!r}; use 'rad' or 'deg'")
        if self.unit != "N m":
            return 1.0, "m"
        return (180.0 / np.pi, "deg") if angles == "deg" else (1.0, "rad")

    @property
    def limits_failed(self) -> list:
        """The kinds of limit this joint exceeds: "effort", "velocity", "acceleration", "position"."""
        kinds = {"torque": "effort", "rate": "velocity", "acceleration": "acceleration", "position": "position"}
        out = []
        for problem in self.problems:
            kind = kinds[problem.split(" ", 1)[0]]
            if kind not in out:
                out.append(kind)
        return out

    @property
    def ok(self) -> bool:
        return not self.problems


@dataclass
class TaskReport:
    """The verdict on one motion under one gravity: a :class:`JointCheck` per joint.

    ``feasible`` is True when no given limit is exceeded; ``unchecked`` lists the joints without an
    effort limit (their torques are reported, not judged). ``rest``: the samples at rest (every
    |qd| <= ``REST_BAND`` = 1e-9 rad/s or m/s), where the Coulomb term is 0; ``rest_note`` says so in
    words (part of the verdict) when the robot has Coulomb friction, else "". Shows as a table in
    Jupyter and as text with ``print``; :meth:`plot` draws tau(t) of every joint against its limit band.
    """

    robot_name: str
    gravity_label: str
    motion: str
    joints: list
    t: np.ndarray | None
    tau: np.ndarray
    effort: list = field(repr=False, default_factory=list)
    rest: tuple = field(repr=False, default=())
    rest_note: str = field(repr=False, default="")
    angles: str = field(repr=False, default="rad")
    stretch: float | None = field(repr=False, default=None)
    stretch_limit: tuple = field(repr=False, default=(None, None))
    retimer: object = field(repr=False, default=None, compare=False)
    _fastest: object = field(repr=False, default=None, compare=False, init=False)

    @property
    def duration(self) -> float | None:
        """The motion's duration [s] (None for static poses)."""
        return None if self.t is None else float(self.t[-1] - self.t[0])

    @property
    def uniform_duration(self) -> float | None:
        """The shortest duration [s] of the same motion slowed (or sped up) uniformly, its shape kept and
        its time stretched by ``stretch`` (qd / k, qdd / k^2: tau = (M qdd + V) / k^2 + F(qd / k) + G +
        J^T f_ext, the smallest k in closed form per sample and joint); None for static poses or where no
        uniform slowing holds the limits (the static load alone over an effort limit, or a position limit)."""
        if self.stretch is None or self.t is None:
            return None
        return self.stretch * self.duration

    @property
    def fastest(self):
        """The fastest timing of the same path within every limit (:func:`spacedyn.retime`), computed on
        first use (it costs a retiming, so the verdict leaves it out; ``print(report)`` shows it): a
        :class:`~spacedyn.applications.retime.RetimedMotion`, or the reason text when no timing works."""
        if self._fastest is None and self.retimer is not None:
            try:
                self._fastest = self.retimer()
            except ValueError as exc:
                self._fastest = str(exc)
        return self._fastest

    @property
    def fastest_duration(self) -> float | None:
        """The duration [s] of :attr:`fastest` (None when no timing works or for static poses)."""
        fast = self.fastest
        return None if fast is None or isinstance(fast, str) else fast.duration

    @property
    def timing(self) -> str:
        """In words, the fastest retimed duration (computed on first use; "" for static poses)."""
        fast = self.fastest
        if fast is None:
            return ""
        if isinstance(fast, str):
            if self.feasible:  # the motion itself is a timing that holds every limit: the retiming failed
                return (f"Retimed along the same path: spacedyn.retime failed on this motion, which itself holds "
                        f"every limit (a bug, please report it: {fast})")
            return f"Retimed along the same path: no timing holds every limit ({fast})"
        return (f"Retimed along the same path (the fastest timing within every limit, spacedyn.retime): "
                f"{fast.duration:.4g} s")

    @property
    def feasible(self) -> bool:
        return all(j.ok for j in self.joints)

    @property
    def unchecked(self) -> list:
        return [j.joint for j in self.joints if j.effort is None]

    @property
    def worst(self) -> JointCheck:
        """The joint closest to (or furthest over) its effort limit; the highest torque if none has one."""
        judged = [j for j in self.joints if j.effort is not None]
        if judged:
            return min(judged, key=lambda j: j.margin)
        return max(self.joints, key=lambda j: j.peak)

    @property
    def verdict(self) -> str:
        """One sentence: feasible or not, and why (and, with Coulomb friction, where the motion rests)."""
        return self._judgement() + self._slowing() + (f". {self.rest_note}" if self.rest_note else "")

    def _slowing(self) -> str:
        """The uniform-slowing sentence (cheap: closed form), "" for static poses or without limits."""
        if self.t is None or self.duration <= 0:
            return ""
        joint, kind = self.stretch_limit
        if self.stretch is None:
            if self.feasible or joint is None:
                return ""
            return f". No uniform slowing makes it feasible (joint {joint}'s {kind} limit is exceeded at rest)"
        T, k = self.duration, self.stretch
        who = f"joint {joint}'s {kind} limit sets it"
        if not self.feasible:
            return (f". Slowed uniformly (same shape, time stretched), it needs at least {_up_text(k * T)} s "
                    f"({k:.4g} times its {T:.4g} s; {who})")
        if k < 1 - 1e-3:
            return f". It could run {1 / k:.4g} times faster uniformly, in {_up_text(k * T)} s ({who})"
        return ""

    def _judgement(self) -> str:
        if not self.feasible:
            bad = [j for j in self.joints if not j.ok]
            what = "; ".join(f"joint {j.joint}: {', '.join(j.problems_in(self.angles))}" for j in bad)
            return f"NOT FEASIBLE under {self.gravity_label}: {what}"
        worst = self.worst
        when = f" at t = {worst.time:.3g} s" if worst.time is not None else f" at pose {worst.worst + 1}"
        text = f"FEASIBLE under {self.gravity_label}"
        if worst.margin is not None:
            text += f": the tightest joint is joint {worst.joint}, {worst.margin:.1f} % margin{when}"
        if self.unchecked:
            text += f" (no effort limit given for joint{'s' if len(self.unchecked) > 1 else ''} " \
                    f"{', '.join(map(str, self.unchecked))}: reported, not judged)"
        return text

    def rows(self) -> list:
        """The table: one row of strings per joint, under :meth:`header`."""
        accelerations = self._has_acceleration_limits()
        mixed = len({j.unit for j in self.joints}) > 1
        out = []
        for j in self.joints:
            total = sum(abs(v) for v in j.parts.values()) or 1.0
            share = ", ".join(f"{k} {100 * abs(v) / total:.0f} %" for k, v in j.parts.items()
                              if abs(v) >= 0.005 * total)  # what rounds to 0 % is left out
            scale, length = j.length_unit(self.angles)
            unit = (lambda text, u: f"{text} {u}") if mixed else (lambda text, u: text)  # noqa: E731
            when = f"{j.time:.3g}" if j.time is not None else f"{j.worst + 1}"
            rate = f"{scale * j.peak_rate:.3g}" + ("" if j.velocity is None else f" / {scale * j.velocity:.3g}")
            used = f"[{scale * j.range_used[0]:.3g}, {scale * j.range_used[1]:.3g}]"
            if j.lower is not None or j.upper is not None:
                bound = lambda v: "-" if v is None else f"{scale * v:.3g}"  # noqa: E731
                used += f" / [{bound(j.lower)}, {bound(j.upper)}]"
            effort = "-" if j.effort is None else unit(f"{j.effort:.4g}", j.unit)
            row = [str(j.joint), unit(f"{j.peak:.4g}", j.unit), effort, "-" if j.margin is None else f"{j.margin:.1f}",
                   when, share or "-", unit(rate, f"{length}/s")]
            if accelerations:
                peak = f"{scale * j.peak_acceleration:.3g}"
                limit = "" if j.acceleration is None else f" / {scale * j.acceleration:.3g}"
                row.append(unit(peak + limit, f"{length}/s^2"))
            out.append(row + [unit(used, length), "ok" if j.ok else "OVER"])
        return out

    def header(self) -> list:
        """The column titles of :meth:`rows`, each with its unit (one unit for the column when every joint
        shares it, else "N m | N" and the unit in each cell)."""
        units = [j.unit for j in self.joints]
        lengths = [j.length_unit(self.angles)[1] for j in self.joints]

        def titled(name, unit_list):  # each unit once, in joint order
            return f"{name} [{' | '.join(dict.fromkeys(unit_list))}]"

        header = ["joint", titled("peak |tau|", units), titled("effort limit", units), "margin [%]",
                  "worst at t [s]" if self.t is not None else "worst at pose", "share at worst (|part| / sum)",
                  titled("peak |qd| / limit", [f"{u}/s" for u in lengths])]
        if self._has_acceleration_limits():
            header.append(titled("peak |qdd| / limit", [f"{u}/s^2" for u in lengths]))
        return header + [titled("q range used / limits", lengths), "check"]

    def _has_acceleration_limits(self) -> bool:
        return any(j.acceleration is not None for j in self.joints)

    @property
    def failed_limits(self) -> list:
        """The kinds of limit the motion exceeds, over all joints: "effort", "velocity", ..."""
        out = []
        for j in self.joints:
            out += [kind for kind in j.limits_failed if kind not in out]
        return out

    def __str__(self) -> str:
        from spacedyn.model.display import text_table

        head = f"{self.robot_name}, {self.motion}, gravity {self.gravity_label}"
        timing = self.timing
        return f"{head}\n{text_table(self.header(), self.rows())}\n{self.verdict}" + (f"\n{timing}" if timing else "")

    def __repr__(self) -> str:
        return str(self)

    def _repr_html_(self) -> str:
        from spacedyn.model.display import html_table

        colour = "#1a7f37" if self.feasible else "#c62828"
        return (f"<p><b>{html.escape(self.robot_name)}</b>, {html.escape(self.motion)}, gravity "
                f"{html.escape(self.gravity_label)}</p>" + html_table(self.header(), self.rows())
                + f"<p style='color:{colour}'><b>{html.escape(self.verdict)}</b></p>"
                + (f"<p>{html.escape(self.timing)}</p>" if self.timing else ""))

    def plot(self, ax=None, normalised: bool = False):
        """tau(t) of every joint with its +-effort band (the source's Fig. 6 style); returns the axes.

        ``normalised=True`` draws tau / effort (%), so that small torques stay visible next to big ones.
        """
        from spacedyn.applications.plotting import plot_task

        return plot_task(self, ax=ax, normalised=normalised)


@dataclass
class TaskComparison:
    """The same motion under several gravities: a :class:`TaskReport` each, compared in one table."""

    reports: dict

    @property
    def feasible(self) -> bool:
        return all(r.feasible for r in self.reports.values())

    def rows(self) -> tuple:
        """(header, rows): per joint its effort limit, and its peak |tau| and margin under each gravity."""
        labels = list(self.reports)
        first = next(iter(self.reports.values()))
        units = list(dict.fromkeys(j.unit for j in first.joints))
        mixed = len(units) > 1
        unit = (lambda text, u: f"{text} {u}") if mixed else (lambda text, u: text)  # noqa: E731
        header = (["joint", f"effort limit [{' | '.join(units)}]"]
                  + [f"peak |tau| ({g}) [{' | '.join(units)}]" for g in labels] + [f"margin ({g}) [%]" for g in labels])
        rows = []
        for k, j in enumerate(first.joints):
            checks = [self.reports[g].joints[k] for g in labels]
            rows.append([str(j.joint), "-" if j.effort is None else unit(f"{j.effort:.4g}", j.unit)]
                        + [unit(f"{c.peak:.4g}", c.unit) for c in checks]
                        + ["-" if c.margin is None else f"{c.margin:.1f}" for c in checks])
        return header, rows

    def __str__(self) -> str:
        from spacedyn.model.display import text_table

        header, rows = self.rows()
        first = next(iter(self.reports.values()))
        verdicts = "\n".join(r.verdict for r in self.reports.values())
        return f"{first.robot_name}, {first.motion}\n{text_table(header, rows)}\n{verdicts}"

    def __repr__(self) -> str:
        return str(self)

    def _repr_html_(self) -> str:
        from spacedyn.model.display import html_table

        header, rows = self.rows()
        first = next(iter(self.reports.values()))
        verdicts = "".join(f"<p style='color:{'#1a7f37' if r.feasible else '#c62828'}'><b>"
                           f"{html.escape(r.verdict)}</b></p>" for r in self.reports.values())
        return (f"<p><b>{html.escape(first.robot_name)}</b>, {html.escape(first.motion)}</p>"
                + html_table(header, rows) + verdicts)


def _gravities(robot, gravity) -> dict:
    """label -> robot under that gravity (the robot's own when None)."""
    if gravity is None:
        return {_gravity_label(robot): robot}
    items = [gravity] if isinstance(gravity, (str, dict)) or (
        isinstance(gravity, (list, tuple)) and len(gravity) == 3 and not any(isinstance(g, str) for g in gravity)
        and not any(isinstance(g, (list, tuple, dict)) for g in gravity)) else list(gravity)
    out = {}
    for item in items:
        variant = robot.with_gravity(item)
        label = _item_label(item, variant)
        if label in out:  # two directions of one preset, or a vector given twice: keep both, told apart
            label = f"{label} ({len(out) + 1})"
        out[label] = variant
    return out


def _item_label(item, variant) -> str:
    """``moon``; ``earth along [-1, 0, 0]``; ``[0, -9.81, 0] m/s^2`` for a vector."""
    if isinstance(item, str):
        return item
    if isinstance(item, dict) and "preset" in item:
        direction = item.get("direction")
        return str(item["preset"]) if direction is None else \
            f"{item['preset']} along [{', '.join(f'{float(c):g}' for c in direction)}]"
    return "[" + ", ".join(f"{float(variant.evaluate(g)):.4g}" for g in variant.gravity) + "] m/s^2"


def _gravity_label(robot) -> str:
    g = [float(robot.evaluate(x)) for x in robot.gravity]
    return f"|g| = {np.linalg.norm(g):.4g} m/s^2"


def _torque_parts(robot, s: _Samples, f_ext):
    """tau (K, n) and its parts: gravity, inertia (M qdd + V), friction, wrench."""
    tau = np.atleast_2d(inverse_dynamics(robot, s.q, s.qd, s.qdd, f_ext))
    gravity = np.atleast_2d(gravity_torques(robot, s.q))
    friction = np.atleast_2d(friction_torques(robot, s.qd))
    parts = {"gravity": gravity, "friction": friction}
    if f_ext is not None:
        wrench = np.broadcast_to(np.asarray(f_ext, dtype=float), (len(s.q), 6))
        parts["wrench"] = np.einsum("kji,kj->ki", np.atleast_3d(jacobian(robot, s.q)).reshape(len(s.q), 6, -1),
                                    wrench)
    parts["inertia"] = tau - sum(parts.values())
    order = ("gravity", "inertia", "friction", "wrench")
    return tau, {k: parts[k] for k in order if k in parts}


def rest_samples(qd) -> np.ndarray:
    """Indices of the samples of ``qd`` (K, n) [rad/s or m/s] at rest: every |qd| <= ``REST_BAND``."""
    return np.flatnonzero(np.all(np.abs(np.atleast_2d(qd)) <= REST_BAND, axis=1))


def _rest_note(robot, s: _Samples, rest) -> str:
    """In words, where the motion rests and what that means for friction; "" without Coulomb friction."""
    if len(rest) == 0 or not any(float(robot.evaluate(link.coulomb)) != 0 for link in robot.links):
        return ""
    consequence = "Coulomb friction taken as 0 (static friction not modelled)"
    if len(rest) == len(s.q):
        where = "in every pose" if s.t is None else "throughout"
        return f"At rest {where}: {consequence}"
    runs, start = [], rest[0]
    for a, b in zip(rest, list(rest[1:]) + [None]):
        if b != a + 1:
            runs.append((start, a))
            start = b
    if s.t is None:
        words = [f"pose {a + 1}" if a == b else f"poses {a + 1} to {b + 1}" for a, b in runs]
    else:
        words = [f"t = {s.t[a]:.3g} s" if a == b else f"t = {s.t[a]:.3g} s to {s.t[b]:.3g} s" for a, b in runs]
    if len(words) > 4:
        words = words[:3] + [f"{len(words) - 3} more spans"]
    listed = words[0] if len(words) == 1 else f"{', '.join(words[:-1])} and {words[-1]}"
    return f"At rest at {listed}: {consequence}"


def _up_text(x: float) -> str:
    """``x`` [s] rounded up to 4 significant digits: a duration shown this way is never too short."""
    if not np.isfinite(x) or x <= 0:
        return f"{x:.4g}"
    step = 10.0 ** (np.floor(np.log10(x)) - 3)
    return f"{np.ceil(x / step * (1 - 1e-12)) * step:.4g}"


def _stretch(robot, s: _Samples, parts, joints) -> tuple:
    """(k, (joint, kind)): the uniform time stretch of :func:`uniform_slowing`; (None, (None, None)) for
    static poses; (None, who) when no stretch holds the limits (a position limit, or the static load)."""
    if s.t is None:
        return None, (None, None)
    outside = [j.joint for j in joints if "position" in j.limits_failed]
    if outside:
        return None, (outside[0], "position")
    limits = {kind: np.array([np.nan if getattr(j, kind) is None else getattr(j, kind) for j in joints])
              for kind in ("effort", "velocity", "acceleration")}
    static = parts["gravity"] + parts.get("wrench", 0.0)
    k, joint, kind = uniform_slowing(robot, s.qd, s.qdd, parts["inertia"], static, limits)
    return k, (joint, kind)


def _report(robot, s: _Samples, f_ext, label: str, angles: str = "rad", path=None) -> TaskReport:
    tau, parts = _torque_parts(robot, s, f_ext)
    rest = rest_samples(s.qd)
    joints = []
    for i in range(robot.dof):
        unit = "N m" if robot.links[i].is_revolute else "N"
        worst = int(np.argmax(np.abs(tau[:, i])))
        joints.append(JointCheck(
            joint=i + 1, unit=unit, peak=float(abs(tau[worst, i])), worst=worst,
            time=None if s.t is None else float(s.t[worst]), q_worst=s.q[worst].copy(),
            parts={k: float(v[worst, i]) for k, v in parts.items()},
            effort=limit_value(robot, i, "effort"),
            peak_rate=float(np.abs(s.qd[:, i]).max()), velocity=limit_value(robot, i, "velocity"),
            peak_acceleration=float(np.abs(s.qdd[:, i]).max()), acceleration=limit_value(robot, i, "acceleration"),
            range_used=(float(s.q[:, i].min()), float(s.q[:, i].max())),
            lower=limit_value(robot, i, "lower"), upper=limit_value(robot, i, "upper"),
        ))
    stretch, who = _stretch(robot, s, parts, joints)
    return TaskReport(robot_name=robot.name, gravity_label=label, motion=s.description, joints=joints,
                      t=s.t, tau=tau, effort=[j.effort for j in joints], rest=tuple(int(k) for k in rest),
                      rest_note=_rest_note(robot, s, rest), angles=angles, stretch=stretch, stretch_limit=who,
                      retimer=_retimer(robot, s, f_ext, path, joints))


def _retimer(robot, s: _Samples, f_ext, path, joints):
    """The call that retimes the motion's path (None for static poses, a wrench varying along the motion,
    or a robot without effort, velocity and acceleration limits)."""
    if s.t is None or len(s.q) < 2 or (f_ext is not None and np.ndim(f_ext) > 1):
        return None
    if all(j.effort is None and j.velocity is None and j.acceleration is None for j in joints):
        return None
    return lambda: retime(robot, path if path is not None else s, f_ext=f_ext)


def check_task(robot, motion, f_ext=None, gravity=None, angles: str = "rad"):
    """Can ``robot`` do ``motion``? Peak torques, rates, accelerations and positions against its limits.

    ``motion``: a :class:`spacedyn.trajectory.Motion` (t [s], q, qd, qdd), a tuple ``(t, q, qd, qdd)``,
    or a (K, n) array of poses held at rest. ``f_ext``: the wrench [N, N m] the end-effector exerts
    on the environment (base axes, moment about the tool origin), (6,) or (K, 6). ``gravity``: None
    (the robot's own), one gravity as for :meth:`Robot.with_gravity` (``"moon"``, a vector), or a
    list of them (``["earth", "moon", "orbit"]``), which gives a :class:`TaskComparison`.

    Returns a :class:`TaskReport` (``feasible``, ``verdict``, ``joints``, ``plot()``): per joint the
    peak |tau| against the effort limit with its margin [%], when and where it is worst and the share
    of gravity, inertia, friction (and wrench) in it; the peak rate against the velocity limit; the
    position range used against lower/upper. Samples at rest (every |qd| <= ``REST_BAND``, 1e-9 rad/s or
    m/s: a held pose, the ends of a rest-to-rest motion) have no Coulomb torque, and, for a robot with
    Coulomb friction, the verdict says where: "At rest at t = 0 s and t = 2 s: Coulomb friction taken as 0
    (static friction not modelled)".

    ``angles`` ("rad" or "deg") is how the report shows a revolute joint's positions, rates and
    accelerations (its table and verdict); the values in ``joints`` stay in SI units.
    """
    if angles not in ANGLE_UNITS:
        raise ValueError(f"angles={angles!r}; use 'rad' or 'deg'")
    samples = as_motion(robot, motion)
    variants = _gravities(robot, gravity)
    path = motion if isinstance(motion, Motion) else None
    reports = {label: _report(variant, samples, f_ext, label, angles, path) for label, variant in variants.items()}
    if gravity is None or len(reports) == 1 and not isinstance(gravity, list):
        return next(iter(reports.values()))
    return TaskComparison(reports)


@dataclass(frozen=True)
class PayloadLimit:
    """The heaviest payload (of the given centre of mass and inertia shape) the task allows.

    ``mass`` [kg] (``inf`` when no effort limit depends on it; None when even the bare arm cannot
    do the task at any payload); the limiting ``joint`` (1-based) and sample ``worst`` (``time``
    [s]); ``lightest`` [kg] > 0 when the bare arm is over a limit that a payload relieves.
    ``reason`` says it in words; ``assumed``, the centre of mass and inertia taken for the payload.
    """

    mass: float | None
    joint: int | None
    worst: int | None
    time: float | None
    lightest: float
    reason: str
    assumed: str = ""

    def __str__(self) -> str:
        return self.reason

    def __repr__(self) -> str:
        return self.reason


def max_payload(robot, motion, com=None, shape=None, f_ext=None, gravity=None, angles: str = "rad"):
    """The heaviest payload for which every joint stays inside its effort limit along ``motion``.

    The payload is fixed to the tool frame {T}, in place of the payload the robot carries: centre of
    mass ``com`` [m] in {T}; inertia about it = mass * ``shape``, with ``shape`` a 3x3 matrix [m^2]
    (inertia per kg, {T} axes). Left None, each is the carried payload's (:meth:`Robot.payload_per_kg`),
    or for a robot without payload the tool origin and a point mass; ``PayloadLimit.assumed`` says in
    words which. ``motion``, ``f_ext``, ``gravity`` and ``angles`` as for :func:`check_task` (a list of
    gravities gives a dict label -> PayloadLimit).

    Exact, not a bisection: for a fixed centre of mass and shape, tau is affine in the payload
    mass, tau(m) = tau0 + m tau1, so two batched evaluations of the motion give every joint's and
    every sample's admissible interval of m; their intersection is the answer. Velocity, acceleration
    and position limits do not depend on the payload: if the motion breaks one, no payload is possible.
    """
    if angles not in ANGLE_UNITS:
        raise ValueError(f"angles={angles!r}; use 'rad' or 'deg'")
    samples = as_motion(robot, motion)
    com, shape, assumed = _payload_assumption(robot, com, shape)
    variants = _gravities(robot, gravity)
    out = {label: replace(_max_payload(variant, samples, com, shape, f_ext, angles), assumed=assumed)
           for label, variant in variants.items()}
    if gravity is None or len(out) == 1 and not isinstance(gravity, list):
        return next(iter(out.values()))
    return out


def _payload_assumption(robot, com, shape) -> tuple:
    """(com (3,) [m], shape (3, 3) [m^2], the words for PayloadLimit.assumed)."""
    carried = robot.payload is not None
    own_com, own_shape = robot.payload_per_kg()
    if com is None:
        com, com_from = own_com, "the robot's payload's" if carried else "the tool origin: the robot has no payload"
    else:
        com, com_from = np.asarray(com, dtype=float).reshape(3), "given"
    if shape is None:
        shape = own_shape
        shape_from = "the inertia per kg of the robot's payload" if own_shape.any() else "a point mass"
    else:
        shape = np.asarray(shape, dtype=float).reshape(3, 3)
        shape_from = "the given inertia per kg" if shape.any() else "a point mass"
    where = ", ".join(f"{c:.4g}" for c in com + 0.0)
    words = f"payload: centre of mass [{where}] m in the tool frame ({com_from}), {shape_from}"
    if carried:
        words += f"; in place of the robot's {float(robot.evaluate(robot.payload.mass)):g} kg payload"
    return com, shape, words


def _max_payload(robot, s: _Samples, com, shape, f_ext, angles) -> PayloadLimit:
    bare = robot.with_payload(0, com=com, inertia=np.zeros((3, 3)))
    unit = robot.with_payload(1, com=com, inertia=shape)
    tau0 = np.atleast_2d(inverse_dynamics(bare, s.q, s.qd, s.qdd, f_ext))
    tau1 = np.atleast_2d(inverse_dynamics(unit, s.q, s.qd, s.qdd, f_ext)) - tau0
    kinematic = [p for j in _report(bare, s, f_ext, "").joints for p in j.problems_in(angles) if "torque" not in p]
    if kinematic:
        return PayloadLimit(None, None, None, None, 0.0, "no payload: the motion itself breaks a limit "
                                                         f"that does not depend on it ({'; '.join(kinematic)})")
    lower, upper = 0.0, np.inf
    limiting = None
    for i in range(robot.dof):
        effort = limit_value(robot, i, "effort")
        if effort is None:
            continue
        a, b = tau0[:, i], tau1[:, i]
        with np.errstate(divide="ignore", invalid="ignore"):
            bounds = np.sort(np.stack([(-effort - a) / b, (effort - a) / b]), axis=0)
        flat = np.abs(b) <= 1e-12 * np.maximum(1.0, np.abs(a))
        if np.any(flat & (np.abs(a) > effort)):
            k = int(np.argmax(flat & (np.abs(a) > effort)))
            return _none(robot, s, i, k, "the joint is over its limit whatever the payload")
        lo = np.where(flat, -np.inf, bounds[0])
        hi = np.where(flat, np.inf, bounds[1])
        lower = max(lower, float(lo.max()))
        k = int(np.argmin(hi))
        if hi[k] < upper:
            upper, limiting = float(hi[k]), (i, k)
    if limiting is None:
        return PayloadLimit(np.inf, None, None, None, lower, "no effort limit depends on the payload "
                                                             "(none given, or none affected): any mass")
    if upper < lower:
        i, k = limiting
        if upper < 0:
            return _none(robot, s, i, k, "its effort limit is exceeded even with no payload")
        return _none(robot, s, i, k, "no payload keeps every joint inside its limit at once")
    i, k = limiting
    when = f"t = {s.t[k]:.3g} s" if s.t is not None else f"pose {k + 1}"
    reason = f"{upper:.4g} kg: joint {i + 1} reaches its effort limit at {when}"
    if lower > 0:
        reason += f" (and the arm needs at least {lower:.4g} kg to stay inside its limits)"
    return PayloadLimit(upper, i + 1, k, None if s.t is None else float(s.t[k]), lower, reason)


def _none(robot, s, i, k, why) -> PayloadLimit:
    when = f"t = {s.t[k]:.3g} s" if s.t is not None else f"pose {k + 1}"
    return PayloadLimit(None, i + 1, k, None if s.t is None else float(s.t[k]), 0.0,
                        f"no payload: joint {i + 1} at {when}: {why}")
