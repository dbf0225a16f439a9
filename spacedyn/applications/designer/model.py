"""The arm being edited in the designer, and its validation: no widgets.

:class:`ArmModel` holds the robot file the controls describe (a mapping of texts
and numbers, as :func:`spacedyn.robot_to_mapping` writes it), the last valid
:class:`~spacedyn.Robot` built from it (with its payload and joint limits), the
joint state and the task's waypoints. Every edit goes through
:func:`spacedyn.load_robot`, so the designer accepts exactly what a robot file
accepts; a refused edit keeps the last valid arm and leaves a :class:`FieldError`
that says, in the user's terms, which field is wrong and why.
"""

from __future__ import annotations

import copy
import re
import warnings
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from spacedyn.algorithms.kinematics import forward_kinematics, link_transforms
from spacedyn.applications.analysis import joint_sweep
from spacedyn.core.errors import RobotFileError, RobotFileWarning
from spacedyn.model.gravity import GRAVITY_PRESETS
from spacedyn.model.load import load_robot
from spacedyn.model.parts import limit_value
from spacedyn.model.save import robot_to_mapping, save_robot
from spacedyn.numeric.fixed import gravity_torques, inverse_dynamics
from spacedyn.numeric.regressor import joint_range

__all__ = ["ArmModel", "FieldError", "Snapshot", "box_inertia", "fold_payload", "rod_inertia", "user_message"]

INERTIA_KEYS = ("xx", "yy", "zz", "xy", "xz", "yz")
_INERTIA_INDEX = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
DH_KEYS = ("a", "alpha", "d", "theta")
LIMIT_KEYS = ("effort", "velocity", "acceleration", "lower", "upper")
_PATH = re.compile(r"([^.\[\]]+)|\[(\d+)\]")
_FIELD_WORDS = {"com": "centre of mass", "friction.viscous": "viscous friction", "friction.coulomb": "Coulomb friction",
                "type": "type"}


# --- messages in the user's terms -------------------------------------------------------------------------

def _split(path: str) -> list:
    """'joints[0].com[1]' -> ['joints', 0, 'com', 1]."""
    return [name if name else int(index) for name, index in _PATH.findall(path)]


def field_section(path: str) -> str:
    """Which part of the designer shows the field ``path``: 'dh', 'mass', 'drive', 'tool', 'payload',
    'gravity', 'parameters' or 'file'."""
    parts = _split(path)
    if not parts:
        return "file"
    head = parts[0]
    if head == "joints" and len(parts) > 2:
        key = parts[2]
        return "dh" if key in ("type",) + DH_KEYS else "drive" if key in ("friction", "limits") else "mass"
    if head == "joints":
        return "dh"
    return head if head in ("tool", "payload", "gravity", "parameters") else "file"


def _subject(path: str) -> str:
    """'joints[0].mass' -> 'link 1: mass'; 'joints[2].a' -> 'joint 3: a'; 'payload.com[0]' -> 'payload:
    centre of mass x'."""
    parts = _split(path)
    if not parts:
        return ""
    words = []
    rest = parts[1:]
    if parts[0] == "joints" and rest and isinstance(rest[0], int):
        i, rest = rest[0], rest[1:]
        section = field_section(path)
        who = f"link {i + 1}" if section == "mass" else f"joint {i + 1}"
    elif parts[0] == "parameters" and rest:
        return f"parameter {rest[0]}"
    else:
        who = str(parts[0])
    for k, part in enumerate(rest):
        if isinstance(part, int):
            words.append("xyz"[part] if k and rest[k - 1] in ("com", "direction") and part < 3 else f"[{part + 1}]")
        elif part == "limits":
            continue
        else:
            words.append(_FIELD_WORDS.get(part, part))
    if rest[:1] == ["limits"] and len(rest) > 1:
        words = [f"{rest[1]} limit"]
    if rest[:1] == ["friction"] and len(rest) > 1:
        words = [_FIELD_WORDS.get(f"friction.{rest[1]}", rest[1])]
    return f"{who}: {' '.join(words)}" if words else who


def user_message(exc: RobotFileError) -> str:
    """A robot-file error as the designer shows it: 'link 1: mass must be >= 0 kg (got -2)'."""
    reason = re.sub(r",\s*got (.+)$", r" (got \1)", str(exc.reason if exc.field else exc))
    return f"{_subject(exc.field)} {reason}" if exc.field else reason


@dataclass(frozen=True)
class FieldError:
    """A refused edit: ``field`` (the robot-file path, ``joints[0].mass``), ``section`` (where the
    designer shows it: 'dh', 'mass', 'drive', ...) and ``message`` in the user's terms."""

    field: str
    section: str
    message: str

    def __str__(self) -> str:
        return self.message


# --- physics helpers --------------------------------------------------------------------------------------

def rod_inertia(mass: float, start, end):
    """(com, inertia 3x3) of a uniform slender rod of ``mass`` [kg] from ``start`` to ``end`` [m]:
    centre of mass at the middle, I = m L^2 / 12 (E - u u^T) about it (u the rod's direction)."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    delta = end - start
    length = float(np.linalg.norm(delta))
    com = (start + end) / 2
    if length == 0:
        return com, np.zeros((3, 3))
    u = delta / length
    return com, mass * length**2 / 12 * (np.eye(3) - np.outer(u, u))


def box_inertia(mass: float, size, centre=(0.0, 0.0, 0.0)):
    """(com, inertia 3x3) of a uniform box of ``mass`` [kg], edges ``size`` = (lx, ly, lz) [m] along the
    frame's axes, centred at ``centre``: I = m/12 diag(ly^2 + lz^2, lx^2 + lz^2, lx^2 + ly^2)."""
    lx, ly, lz = (float(v) for v in size)
    inertia = mass / 12 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
    return np.asarray(centre, dtype=float), inertia


def fold_payload(robot, mass: float):
    """``robot`` with a point mass ``mass`` [kg] at the tool origin merged into its last link.

    The same dynamics as ``robot.with_payload(mass)`` (a point mass rigidly held by link n), written
    as one body: m' = m + m_p, c' = (m c + m_p p) / m', inertia about c' by the parallel-axis
    theorem, I' = I + m (|d|^2 E - d d^T) + m_p (|e|^2 E - e e^T) with d = c - c', e = p - c'
    (p = the tool origin in frame {n}). Values are numbers at the parameters' defaults.
    """
    mass = float(mass)
    if not mass > 0:
        return robot
    last = robot.chain().links[-1]
    p = np.asarray(link_transforms(robot, np.zeros(robot.dof))[-1][:3, 3], dtype=float)
    m, c = float(last.mass), np.array(last.com, dtype=float)
    total = m + mass
    com = (m * c + mass * p) / total

    def shift(mi, r):
        return mi * (float(r @ r) * np.eye(3) - np.outer(r, r))

    folded = np.array(last.inertia, dtype=float) + shift(m, c - com) + shift(mass, p - com)
    link = replace(robot.links[-1], mass=sp.Float(total), com=tuple(sp.Float(x) for x in com),
                   inertia=sp.ImmutableMatrix(3, 3, [sp.Float(x) for x in folded.ravel()]))
    return replace(robot, links=robot.links[:-1] + (link,))


# --- the model ---------------------------------------------------------------------------------------------

@dataclass(frozen=True)
class Snapshot:
    """Every number the designer shows for one state: ``tau`` and its gravity part ``gravity`` (n,)
    [N m or N], the tool pose ``pose`` T(0,T) (4x4, m), each joint's effort limit ``effort`` (None
    where not given) and ``share`` = |tau| / effort (nan without a limit)."""

    tau: np.ndarray
    gravity: np.ndarray
    pose: np.ndarray
    effort: tuple
    share: np.ndarray


class ArmModel:
    """The arm a designer edits. ``robot``: a :class:`~spacedyn.Robot`, a shipped robot's name, a robot
    file or a mapping (default: the 2R validation arm).

    ``arm`` is the last valid robot (payload and limits included: what every number uses), ``mapping``
    the robot file the controls describe, ``q``, ``qd``, ``qdd`` the joint state (n,) [rad or m, /s,
    /s^2], ``error`` the :class:`FieldError` of the last refused edit (None after a valid one),
    ``notes`` the warnings the last valid arm gave, ``waypoints`` the task's poses (K, n).
    """

    def __init__(self, robot=None):
        self.error = None
        self.notes = []
        self._adopt(self._build("planar_2r" if robot is None else robot))
        self.reset_state()

    # --- building ----------------------------------------------------------------------------------------
    def _build(self, source):
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always", RobotFileWarning)
            arm = load_robot(source)
        self._caught = [str(w.message) for w in caught]
        return arm

    def _adopt(self, arm) -> None:
        self.arm = arm
        self.notes = self._caught
        self.mapping = robot_to_mapping(arm)
        self.error = None
        zeros = np.zeros(arm.dof)
        inverse_dynamics(arm, zeros, zeros, zeros)  # compile now, not on the first slider step
        gravity_torques(arm, zeros)

    def _try(self, source) -> bool:
        try:
            arm = self._build(source)
        except RobotFileError as exc:
            self.error = FieldError(exc.field or "", field_section(exc.field or ""), user_message(exc))
            return False
        dof = self.arm.dof
        self._adopt(arm)
        if arm.dof != dof:
            self._resize_state()
        return True

    @property
    def dof(self) -> int:
        return self.arm.dof

    def value(self, path: str):
        """The robot-file value of the field ``path`` (``joints[0].com[1]``, ``payload.mass``), or None."""
        node = self.mapping
        for part in _split(path):
            try:
                node = node[part]
            except (KeyError, IndexError, TypeError):
                return None
        return node

    def number(self, path: str) -> float | None:
        """The field's value [SI units] at the parameters' values, read from the valid arm (None if the
        arm has no such field)."""
        value = _robot_field(self.arm, _split(path))
        return None if value is None else float(self.arm.evaluate(value))

    def edit(self, changes: dict) -> bool:
        """Set robot-file fields (path -> text or number; '' or None removes an optional field) and build
        the arm. True: the new arm is current. False: :attr:`error` says what is wrong; the arm is kept."""
        mapping = copy.deepcopy(self.mapping)
        for path, value in changes.items():
            _set(mapping, _split(path), value)
        _prune(mapping)
        return self._try(mapping)

    def set_gravity(self, gravity) -> bool:
        """Another gravity: a preset name (``"moon"``: the same direction, the preset's g, kept as the
        parameter ``g``), or a vector [m/s^2, base frame] of numbers or parameter expressions."""
        try:
            if isinstance(gravity, str):
                if gravity not in GRAVITY_PRESETS:
                    raise RobotFileError("<designer>", "gravity", f"unknown preset {gravity!r}; use one of "
                                         f"{', '.join(GRAVITY_PRESETS)} or a vector")
                arm = self.arm.with_gravity(gravity)
                self._caught = []
                self._adopt(load_robot(robot_to_mapping(arm)))
                return True
        except RobotFileError as exc:
            self.error = FieldError("gravity", "gravity", user_message(exc))
            return False
        return self.edit({"gravity": list(gravity)})

    def gravity_vector(self) -> np.ndarray:
        """The gravity acceleration [m/s^2] in the base frame {0}, at the parameters' values
        (:attr:`spacedyn.Robot.gravity_vector`)."""
        return self.arm.gravity_vector

    def add_joint(self) -> bool:
        """Append a joint, a copy of the last one (its row, mass properties, friction and limits)."""
        mapping = copy.deepcopy(self.mapping)
        mapping["joints"].append(copy.deepcopy(mapping["joints"][-1]))
        return self._try(mapping)

    def remove_joint(self) -> bool:
        """Remove the last joint (an arm keeps at least one)."""
        if self.dof <= 1:
            self.error = FieldError("joints", "dh", "an arm needs at least one joint")
            return False
        mapping = copy.deepcopy(self.mapping)
        mapping["joints"].pop()
        return self._try(mapping)

    def next_origin(self, i: int) -> np.ndarray:
        """Origin of frame {i+2} (or of the tool) in frame {i+1} [m], at q = 0 (``i`` 0-based)."""
        return np.asarray(link_transforms(self.arm, np.zeros(self.dof))[i + 1][:3, 3], dtype=float)

    def fill_link(self, i: int, shape: str, mass: float, length: float | None = None, size=None) -> bool:
        """Link ``i`` (0-based)'s mass [kg], centre of mass and inertia from a shape, applied at once.

        ``"rod"``: a uniform slender rod of ``length`` [m] from the origin of the link's frame towards the
        next frame's origin (along x if they coincide; default length: the distance to it). ``"box"``: a
        uniform box with edges ``size`` (lx, ly, lz) [m] along the frame's axes, centred half-way to the
        next frame's origin.
        """
        offset = self.next_origin(i)
        norm = float(np.linalg.norm(offset))
        if shape == "rod":
            length = norm if length is None else float(length)
            direction = offset / norm if norm > 1e-12 else np.array([1.0, 0.0, 0.0])
            com, inertia = rod_inertia(mass, np.zeros(3), direction * length)
        elif shape == "box":
            com, inertia = box_inertia(mass, size, offset / 2)
        else:
            raise ValueError(f"shape must be 'rod' or 'box', got {shape!r}")
        clean = lambda x: 0 if abs(x) < 1e-15 else round(float(x), 12)  # noqa: E731
        key = f"joints[{i}]"
        return self.edit({f"{key}.mass": float(mass), **{f"{key}.com[{k}]": clean(com[k]) for k in range(3)},
                          **{f"{key}.inertia.{k}": clean(inertia[_INERTIA_INDEX[k]]) for k in INERTIA_KEYS}})

    # --- files -------------------------------------------------------------------------------------------
    def load(self, source) -> bool:
        """Load an arm (a robot file, a shipped robot's name, a mapping); the state returns to its home
        pose. On error the current arm is kept and :attr:`error` says why (section 'file')."""
        try:
            arm = self._build(source)
        except (OSError, TypeError, ValueError) as exc:  # RobotFileError is a ValueError
            text = user_message(exc) if isinstance(exc, RobotFileError) else str(exc)
            where = f"{exc.source}: " if isinstance(exc, RobotFileError) and exc.field else ""
            self.error = FieldError(getattr(exc, "field", "") or "", "file", where + text)
            return False
        self._adopt(arm)
        self.reset_state()
        return True

    def save(self, path):
        """Write the arm (payload and limits included) to a robot file, atomically; returns the path."""
        return save_robot(self.arm, path)

    # --- state --------------------------------------------------------------------------------------------
    def home(self) -> np.ndarray:
        """The home pose (n,) [rad or m]: zero, or where zero is outside a joint's limits, the middle of its
        range (to 0.01)."""
        q = np.zeros(self.dof)
        for i, lim in enumerate(self.arm.limits):
            if lim is not None:
                lo, hi = limit_value(self.arm, i, "lower"), limit_value(self.arm, i, "upper")
                if lo is not None and hi is not None and not lo <= 0 <= hi:
                    q[i] = min(max(round((lo + hi) / 2, 2), lo), hi)  # mid-range, a value a slider shows
                elif lo is not None and lo > 0:
                    q[i] = lo
                elif hi is not None and hi < 0:
                    q[i] = hi
        return q

    def reset_state(self) -> None:
        """Home pose, at rest; the task's waypoints from home to a pose a quarter of each range away."""
        self.q, self.qd, self.qdd = self.home(), np.zeros(self.dof), np.zeros(self.dof)
        lo, hi = self.ranges()
        self.waypoints = np.array([self.q, np.clip(self.q + 0.25 * (hi - lo) / 2, lo, hi)])

    def _resize_state(self) -> None:
        n = self.dof
        fit = lambda v: np.array([v[i] if i < len(v) else 0.0 for i in range(n)])  # noqa: E731
        self.q, self.qd, self.qdd = fit(self.q), fit(self.qd), fit(self.qdd)
        self.waypoints = np.array([fit(w) for w in self.waypoints])

    def ranges(self):
        """(lower, upper) (n,) of each joint's slider [rad or m]: its limits, else +-pi rad or +-1 m."""
        return joint_range(self.arm)

    def effort_limits(self) -> tuple:
        """Each joint's effort limit [N m or N], None where the file gives none."""
        return tuple(limit_value(self.arm, i, "effort") for i in range(self.dof))

    def snapshot(self) -> Snapshot:
        """The numbers for the current state (compiled functions of the current arm: no rebuild)."""
        arm = self.arm
        tau = inverse_dynamics(arm, self.q, self.qd, self.qdd)
        gravity = gravity_torques(arm, self.q)
        effort = self.effort_limits()
        share = np.array([abs(t) / e if e else np.nan for t, e in zip(tau, effort)])
        return Snapshot(tau, gravity, forward_kinematics(arm, self.q), effort, share)

    def sweep(self, joint: int, values) -> np.ndarray:
        """tau (len(values), n) with joint ``joint`` (0-based) over ``values``, the others at the state."""
        return joint_sweep(self.arm, joint, values, self.q, self.qd, self.qdd)

    def joint_against_gravity(self) -> int:
        """The joint (0-based) whose motion changes the gravity torques most, from the home pose: the one
        worth sweeping first (0 under zero gravity)."""
        lo, hi = self.ranges()
        home = self.home()
        best, best_spread = 0, 0.0
        for j in range(self.dof):
            q = np.tile(home, (25, 1))
            q[:, j] = np.linspace(lo[j], hi[j], 25)
            spread = float(np.ptp(gravity_torques(self.arm, q), axis=0).sum())
            if spread > best_spread * (1 + 1e-9):
                best, best_spread = j, spread
        return best

    # --- the task -----------------------------------------------------------------------------------------
    def motion(self, durations=None):
        """The task's motion: rest-to-rest quintic segments through :attr:`waypoints`, each segment as fast
        as the joints' velocity and acceleration limits allow (``durations`` [s] per segment otherwise)."""
        from spacedyn.applications.trajectory import waypoints

        vmax = [limit_value(self.arm, i, "velocity") for i in range(self.dof)]
        amax = [limit_value(self.arm, i, "acceleration") for i in range(self.dof)]
        if durations is None and (None in vmax or None in amax):
            durations = [2.0] * (len(self.waypoints) - 1)
        if durations is not None:
            return waypoints(self.waypoints, durations)
        return waypoints(self.waypoints, vmax=vmax, amax=amax)

    def check(self, durations=None):
        """(:class:`~spacedyn.TaskReport`, :class:`~spacedyn.applications.task.PayloadLimit`) of the task's motion: can
        the arm, with its payload, do it, and the heaviest payload (at the payload's centre of mass, or
        the tool origin) it could carry along it."""
        from spacedyn.applications.task import check_task, max_payload

        motion = self.motion(durations)
        payload = self.arm.payload
        com = (0, 0, 0) if payload is None else [float(self.arm.evaluate(c)) for c in payload.com]
        return check_task(self.arm, motion), max_payload(self.arm, motion, com=com)


def _robot_field(arm, parts):
    """The expression of a robot-file field path in ``arm`` (a Robot), or None."""
    try:
        head, rest = parts[0], parts[1:]
        if head == "parameters":
            return sp.Float(arm.parameters[rest[0]])
        if head == "gravity":
            return arm.gravity[rest[0]]
        obj = arm.links[rest[0]] if head == "joints" else getattr(arm, head)
        if head == "joints":
            rest = rest[1:]
        if obj is None:
            return None
        key = rest[0]
        if key == "com":
            return obj.com[rest[1]]
        if key == "inertia":
            return obj.inertia[_INERTIA_INDEX[rest[1]]]
        if key == "limits":
            return None if obj.limits is None else getattr(obj.limits, rest[1])
        if key == "friction":
            return getattr(obj, rest[1])
        return getattr(obj, key)
    except (AttributeError, IndexError, KeyError, TypeError):
        return None


def _set(node, parts, value) -> None:
    for k, part in enumerate(parts[:-1]):
        nxt = parts[k + 1]
        if isinstance(node, dict) and part not in node:
            node[part] = [0, 0, 0] if isinstance(nxt, int) else {}
        node = node[part]
    last = parts[-1]
    if value is None or (isinstance(value, str) and not value.strip()):
        if isinstance(node, dict):
            node.pop(last, None)
        return
    node[last] = value.strip() if isinstance(value, str) else value


def _prune(mapping) -> None:
    """Drop optional blocks left empty (limits without any value, a payload without a mass)."""
    for joint in mapping.get("joints", []):
        if isinstance(joint.get("limits"), dict) and not joint["limits"]:
            del joint["limits"]
    payload = mapping.get("payload")
    if isinstance(payload, dict) and ("mass" not in payload or str(payload["mass"]).strip() in ("0", "0.0")):
        del mapping["payload"]
