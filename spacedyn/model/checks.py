"""The physical checks of a robot (masses, friction, inertias, limits, a free-floating base) and the warnings
about input that would give wrong numbers silently (degrees as radians, unused parameters, a gravity that
acts on no joint). Errors name the file, the field and the reason; joints are counted from 1.
"""

from __future__ import annotations

import difflib
import math
import numbers
import warnings
from typing import Any, Mapping

import numpy as np

from spacedyn.core.errors import RobotFileError, RobotFileWarning, human_field
from spacedyn.core.expressions import as_expr
from spacedyn.core.scalars import pack, prepare
from spacedyn.model.bounds import MAX_VALUE
from spacedyn.model.chain import chain_frames, compose, homogeneous, random_configurations
from spacedyn.model.fields import BASE_VECTORS, DH_KEYS, LIMIT_KEYS, normal_name
from spacedyn.model.messages import clip, kind_of, too_large


def warn_traps(robot, declared) -> None:
    """Warn about what gives wrong numbers silently: angles that look like degrees, parameters that
    nothing uses, and a gravity that acts on no joint (G(q) = 0 for every q)."""
    where = robot.origin
    rows = [(f"joints[{i}]", link) for i, link in enumerate(robot.links)]
    rows += [("tool", robot.tool)] if robot.tool is not None else []
    for field, row in rows:
        for key in ("alpha", "theta"):
            value = float(robot.evaluate(getattr(row, key)))
            if abs(value) > 2 * math.pi + 1e-9:
                warn_field(where, f"{field}.{key}", f"{value:g} rad is more than a full turn: is it in degrees? "
                                                    f"Angles are in radians (write {value:g}*pi/180)")
    used = robot.used_parameters()
    for raw_name in declared:
        name = normal_name(str(raw_name))
        if name not in used:
            warn_field(where, f"parameters.{name}", "defined but no field uses it (a typo in a field, or left over?)")
    _warn_inert_gravity(robot)


def _warn_inert_gravity(robot) -> None:
    """Gravity that gives G(q) = 0 at every q although the arm's centre of mass moves: gravity along
    every revolute axis and across every prismatic one (``gravity: moon`` acts along -z of {0}, the
    axis of every joint of a planar arm drawn in the x-y plane). G = 0 everywhere exactly when the
    potential energy -M g . c(q) is constant, c the centre of mass of the links and the payload."""

    g = robot.gravity_vector
    if not g.any() or robot.base is not None:
        return
    chain = robot.chain()
    bodies = [(k, float(link.mass), np.array(link.com, dtype=float)) for k, link in enumerate(chain.links)]
    if chain.links[-1].payload is not None:
        mass, com, _ = chain.links[-1].payload
        bodies.append((robot.dof - 1, float(mass), np.array(com, dtype=float)))
    total = sum(m for _, m, _ in bodies)
    if total <= 0:
        return
    q = random_configurations(robot, 8, seed=0)
    mode, columns = prepare(robot, {"q": q})
    frames = compose(chain_frames(chain, columns["q"], mode), chain.mount)
    poses = np.stack([pack(mode, homogeneous(r, p)) for r, p in frames], axis=1)  # (K, n + 2, 4, 4): {0} ... {n}, {T}
    centre = sum(m * (poses[:, k + 1, :3, :3] @ c + poses[:, k + 1, :3, 3]) for k, m, c in bodies) / total
    spread = centre - centre[0]
    unit = g / np.linalg.norm(g)
    moves = float(np.abs(spread).max())
    if moves > 1e-9 and float(np.abs(spread @ unit).max()) <= 1e-12 * max(1.0, moves):
        direction = ", ".join(f"{c:.3g}" for c in unit)
        frame = "{0}" if robot.mount is None else "the world frame"
        warn_field(robot.origin, "gravity", f"acts along [{direction}] of {frame}, along every revolute joint axis (and "
                                            "across every prismatic one): G(q) = 0 at every q. A preset acts along -z; "
                                            "give the direction, e.g. {preset: moon, direction: [0, -1, 0]}")


def warn_field(source: str, field: str, reason: str) -> None:
    """Warn (:class:`~spacedyn.RobotFileWarning`) about ``field`` of ``source`` for ``reason``."""
    warnings.warn(f"{source}: {human_field(field)}: {reason}", RobotFileWarning, stacklevel=4)


def check_parameter_values(source: str, known: Mapping[str, float], values: Mapping[str, Any]) -> dict:
    """Validate parameter overrides: known names, finite real numbers. Returns name -> float."""
    out = {}
    for given, value in values.items():
        name = normal_name(given) if isinstance(given, str) else given
        field = f"parameters.{clip(str(given))}"
        if name not in known:
            hint = difflib.get_close_matches(clip(str(name)), known, n=1)
            raise RobotFileError(source, field, "unknown parameter" + (f"; did you mean {hint[0]!r}?" if hint
                                                                      else f"; known: {', '.join(known) or 'none'}"))
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise RobotFileError(source, field, f"must be a number, got {kind_of(value)}")
        try:
            out[name] = float(value)
        except OverflowError:
            out[name] = math.inf
        if not math.isfinite(out[name]):
            raise RobotFileError(source, field, f"must be finite, got {value!r}")
        if abs(out[name]) > MAX_VALUE:
            raise RobotFileError(source, field, too_large(out[name]))
    return out


def check_physics(robot) -> None:
    """Check masses, inertias and friction at the parameters' values; raise or warn."""
    subs = robot.values

    def at_defaults(expr, field):
        value = complex(as_expr(expr).xreplace(subs).evalf())
        if value.imag != 0 or not math.isfinite(value.real):
            raise RobotFileError(robot.origin, field, f"evaluates to {value}, not a finite real number")
        if abs(value.real) > MAX_VALUE:
            raise RobotFileError(robot.origin, field, too_large(value.real))
        return value.real

    for i, link in enumerate(robot.links):
        field = f"joints[{i}]"
        for key in DH_KEYS:
            at_defaults(getattr(link, key), f"{field}.{key}")
        for k, c in enumerate(link.com):
            at_defaults(c, f"{field}.com[{k}]")
        mass = at_defaults(link.mass, f"{field}.mass")
        if mass < 0:
            raise RobotFileError(robot.origin, f"{field}.mass", f"must be >= 0 kg, got {mass:g}")
        for key in ("viscous", "coulomb"):
            value = at_defaults(getattr(link, key), f"{field}.friction.{key}")
            if value < 0:
                raise RobotFileError(robot.origin, f"{field}.friction.{key}", f"must be >= 0, got {value:g}")
        tensor = np.array([[at_defaults(link.inertia[r, c], f"{field}.inertia.{inertia_key(r, c)}")
                            for c in range(3)] for r in range(3)])
        check_inertia(robot.origin, f"{field}.inertia", tensor)
    for k, g in enumerate(robot.gravity):
        at_defaults(g, f"gravity[{k}]")
    if robot.tool is not None:
        for key in DH_KEYS:
            at_defaults(getattr(robot.tool, key), f"tool.{key}")
    if robot.payload is not None:
        _check_payload(robot, at_defaults)
    for i, link in enumerate(robot.links):
        if link.limits is not None:
            _check_limits(robot, i, at_defaults)
    if robot.base is not None:
        _check_base(robot, at_defaults)
    if robot.mount is not None:
        for key in ("xyz", "rpy"):
            for k, c in enumerate(getattr(robot.mount, key)):
                at_defaults(c, f"base.mount.{key}[{k}]")


def _check_payload(robot, at_defaults) -> None:
    payload = robot.payload
    mass = at_defaults(payload.mass, "payload.mass")
    if mass < 0:
        raise RobotFileError(robot.origin, "payload.mass", f"must be >= 0 kg, got {mass:g}")
    for k, c in enumerate(payload.com):
        at_defaults(c, f"payload.com[{k}]")
    tensor = np.array([[at_defaults(payload.inertia[r, c], f"payload.inertia.{inertia_key(r, c)}") for c in range(3)]
                       for r in range(3)])
    check_inertia(robot.origin, "payload.inertia", tensor)


def _check_limits(robot, i: int, at_defaults) -> None:
    """Positive effort, velocity and acceleration limits, lower < upper; units in the messages."""
    limits, revolute = robot.links[i].limits, robot.links[i].is_revolute
    field = f"joints[{i}].limits"
    units = {"effort": "N m" if revolute else "N", "velocity": "rad/s" if revolute else "m/s",
             "acceleration": "rad/s^2" if revolute else "m/s^2", "lower": "rad" if revolute else "m",
             "upper": "rad" if revolute else "m"}
    values = {}
    for key in LIMIT_KEYS:
        expr = getattr(limits, key)
        if expr is None:
            continue
        values[key] = at_defaults(expr, f"{field}.{key}")
        if key in ("effort", "velocity", "acceleration") and values[key] <= 0:
            raise RobotFileError(robot.origin, f"{field}.{key}", f"must be > 0 {units[key]}, got {values[key]:g}")
    if "lower" in values and "upper" in values and not values["lower"] < values["upper"]:
        raise RobotFileError(robot.origin, f"{field}.upper", f"must be above lower = {values['lower']:g} "
                                                             f"{units['lower']}, got {values['upper']:g} {units['upper']}")


def _check_base(robot, at_defaults) -> None:
    """A free-floating base: finite values, positive mass, valid inertia, and no gravity (free fall)."""
    base = robot.base
    mass = at_defaults(base.mass, "base.mass")
    if mass <= 0:
        raise RobotFileError(robot.origin, "base.mass", f"a free-floating base must have a mass > 0 kg, got {mass:g}")
    for k, c in enumerate(base.com):
        at_defaults(c, f"base.com[{k}]")
    for attr, path in BASE_VECTORS:
        for k, c in enumerate(getattr(base, attr)):
            at_defaults(c, f"base.{path}[{k}]")
    tensor = np.array([[at_defaults(base.inertia[r, c], f"base.inertia.{inertia_key(r, c)}") for c in range(3)]
                       for r in range(3)])
    check_inertia(robot.origin, "base.inertia", tensor)
    gravity = [at_defaults(g, f"gravity[{k}]") for k, g in enumerate(robot.gravity)]
    if any(gravity):
        raise RobotFileError(robot.origin, "gravity", "a free-floating base is in free fall: gravity must be "
                                                      f"zero (gravity: zero), got {gravity} m/s^2")


def check_inertia(source: str, field: str, tensor: np.ndarray) -> None:
    """Raise :class:`~spacedyn.RobotFileError` if the 3x3 inertia ``tensor`` [kg m^2] is not positive
    semi-definite; warn if its principal moments break the triangle inequality (largest <= sum of the others)."""
    moments, triangle = principal_moments(tensor)
    scale = max(1.0, float(np.abs(tensor).max()))
    if moments.min() < -1e-9 * scale:
        worst = int(np.argmin(np.diag(tensor))) if np.diag(tensor).min() < 0 else None
        where = f"{field}.{inertia_key(worst, worst)}" if worst is not None else field
        raise RobotFileError(source, where, "the inertia tensor must be positive semi-definite; its principal "
                                            f"moments are {', '.join(f'{m:.6g}' for m in moments)} kg m^2")
    if not triangle:
        a, b, c = moments
        warn_field(source, field, f"principal moments {a:.4g}, {b:.4g}, {c:.4g} kg m^2 break the triangle "
                                  "inequality (no real body has them); accepted as given")


def principal_moments(tensor) -> tuple:
    """(the principal moments (3,) of the 3x3 inertia ``tensor`` [kg m^2], ascending; whether they
    satisfy the triangle inequality, the largest at most the sum of the others, to round-off of the
    tensor's largest entry). A real body's moments always do."""
    tensor = np.asarray(tensor, dtype=float)
    a, b, c = moments = np.linalg.eigvalsh(tensor)
    return moments, bool(c <= a + b + 1e-9 * max(1.0, float(np.abs(tensor).max())))


def inertia_key(r: int, c: int) -> str:
    """The robot file's key of inertia entry (r, c), 0-based: "xx", "xy", ... (symmetric: (1, 0) is "xy")."""
    return "xyz"[min(r, c)] + "xyz"[max(r, c)]
