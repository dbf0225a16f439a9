"""Reading and validating robot description files (YAML).

The file is read with a safe loader (duplicate keys refused), every field is
checked against the schema, expressions go through the whitelist of
:mod:`spacedyn.expressions`, and the physics is checked (non-negative masses and
friction, symmetric positive semi-definite inertias). Every problem raises a
:class:`~spacedyn.errors.RobotFileError` naming the file, the field and the reason.
"""

from __future__ import annotations

import difflib
import keyword
import math
import numbers
import re
import reprlib
import unicodedata
import warnings
from dataclasses import replace
from pathlib import Path
from typing import Any, Mapping

import numpy as np
import sympy as sp
import yaml

from .errors import RobotFileError, RobotFileWarning, human_field
from .expressions import RESERVED, ExpressionError, as_expr, number, parse_expression
from .safeio import InputFileError, read_text
from .robot import (BASE_TYPES, FIXED, JOINT_TYPES, PRISMATIC, REVOLUTE, Base, Limits, Link, Mount, Payload, Robot,
                    Tool)

#: Gravitational acceleration presets [m/s^2], acting along -z of the base frame unless a direction is given.
#: A preset other than zero is ``g * direction`` with ``g`` a parameter whose default is the preset's value
#: (see :func:`gravity_symbol_name`), so that derived formulas read ``g``.
GRAVITY_PRESETS = {
    "earth": 9.80665,
    "moon": 1.62,
    "mars": 3.71,
    "orbit": 9.80665e-6,  # residual micro-gravity on an orbiting station, about 1e-6 g
    "zero": 0.0,
}

_TOP = {"name": True, "description": False, "source": False, "parameters": False,
        "gravity": True, "joints": True, "tool": False, "payload": False, "base": False}
_JOINT = {"type": True, "a": True, "alpha": True, "d": True, "theta": True,
          "mass": True, "com": True, "inertia": False, "friction": False,
          "limits": False, "name": False, "link": False}
_INERTIA_KEYS = ("xx", "yy", "zz", "xy", "xz", "yz")
_INERTIA_INDEX = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
_DH_KEYS = ("a", "alpha", "d", "theta")
_LIMITS = ("effort", "velocity", "lower", "upper", "acceleration")
_PAYLOAD = {"mass": True, "com": False, "inertia": False}
_BASE = {"type": True, "mass": True, "com": True, "inertia": True, "mount": False, "momentum": False}
_BASE_VECTORS = (("mount_xyz", "mount.xyz"), ("mount_rpy", "mount.rpy"),
                 ("linear_momentum", "momentum.linear"), ("angular_momentum", "momentum.angular"))
# Joint variables and wrench components are named by derive(); a parameter may not take these names.
_RESERVED_NAME = re.compile(r"^(q|qd|qdd)\d+$|^[fn]_[xyz]$")

ROBOTS_DIR = Path(__file__).resolve().parent.parent / "robots"

# Limits checked before the work they bound, so that every input gets an answer in bounded time and memory.
#: largest robot file read [bytes]: the shipped files are under 7 KiB, a 200-joint chain about 40 KiB
MAX_FILE_BYTES = 256 * 1024
#: most joints in one robot (serial arms have 3-7, snake arms a few dozen): the numeric mass matrix
#: of 100 joints compiles in about 10 s and 1.5 GB, and both grow with the square of the count
MAX_JOINTS = 100
#: most named parameters in one robot file
MAX_PARAMETERS = 1000
#: longest name, and longest description or source text [characters]
MAX_NAME_LENGTH, MAX_TEXT_LENGTH = 100, 20_000
#: largest magnitude of any field at the parameters' values, in SI units (m, rad, kg, kg m^2, m/s^2):
#: beyond it a value is a typo (the ISS weighs 4.2e5 kg), and products of such values overflow to inf
MAX_VALUE = 1e12


def gravity_symbol_name(taken) -> str:
    """The name of the parameter a gravity preset stands on: ``g``, or ``g_0``, ``g_1``, ... when the
    robot already has a parameter ``g`` (of its own, for gravity or for anything else)."""
    name, k = "g", 0
    while name in taken:
        name, k = f"g_{k}", k + 1
    return name


def unit_vector(vector) -> tuple:
    """``vector / |vector|``, exactly where it can be: decimals are read as the numbers they write
    (``[0, -1.0, 0]`` is ``(0, -1, 0)``, ``[1, 1, 0]`` is ``(sqrt(2)/2, sqrt(2)/2, 0)``)."""
    from .symbolic import exact

    vector = [exact(as_expr(c)) for c in vector]
    norm = sp.sqrt(sum(c ** 2 for c in vector))
    return tuple(sp.Integer(0) if c == 0 else c / norm for c in vector)


def _add_gravity_parameter(robot: Robot, reader: _Reader) -> Robot:
    """The robot with the parameter its gravity preset stands on (``g`` at the preset's value)."""
    if reader.gravity_parameter is None:
        return robot
    name, value = reader.gravity_parameter
    return replace(robot, parameters={**robot.parameters, name: float(value)})


def shipped_robots() -> list[str]:
    """Names of the robot files shipped in the repository's ``robots/`` folder."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def load_robot(path_or_mapping: str | Path | Mapping[str, Any] | Robot) -> Robot:
    """Load a robot from a YAML file, a shipped robot's name, or a mapping of the same shape.

    ``load_robot("robots/puma560.yaml")``, ``load_robot("puma560")`` (a file in
    the shipped ``robots/`` folder) and ``load_robot({...})`` are accepted.
    Raises :class:`spacedyn.RobotFileError` (file, field, reason) for any
    malformed input; warns with :class:`spacedyn.RobotFileWarning` for an
    inertia that breaks the triangle inequality.
    """
    if isinstance(path_or_mapping, Robot):
        return path_or_mapping
    if isinstance(path_or_mapping, Mapping):
        return parse_robot(path_or_mapping, "<mapping>")
    if not isinstance(path_or_mapping, (str, Path)):
        raise TypeError("load_robot takes a file path, a shipped robot's name or a mapping, "
                        f"not {type(path_or_mapping).__name__}")
    path, label = _resolve(path_or_mapping)
    try:
        text = read_text(path, MAX_FILE_BYTES, what="robot file")
    except InputFileError as exc:
        reason = str(exc).removeprefix(f"{path}: ")
        raise RobotFileError(label, "", reason) from None
    return parse_robot(read_yaml(text, label), label)


def _resolve(name: str | Path) -> tuple[Path, str]:
    """(path, label for messages): a shipped robot is named ``robots/NAME.yaml`` wherever the repo is."""
    path = Path(name)
    if path.exists() or path.suffix or len(path.parts) > 1:
        return path, str(path)
    shipped = ROBOTS_DIR / f"{name}.yaml"
    if shipped.exists():
        return shipped, f"robots/{name}.yaml"
    raise RobotFileError(str(name), "", "no such file, and no shipped robot of that name "
                                        f"(shipped: {', '.join(shipped_robots())})")


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml's parser when present
    """SafeLoader that refuses duplicate keys instead of silently keeping the last one."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)) and key is not None:
                raise yaml.constructor.ConstructorError(
                    None, None, "a key must be a plain name, not a list or a mapping", key_node.start_mark)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {_brief(key)}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_yaml(text: str, source: str) -> Any:
    """Parse YAML text safely; a syntax error becomes a RobotFileError with its line."""
    if len(text) > MAX_FILE_BYTES:
        raise RobotFileError(source, "", f"the robot file has {len(text)} characters; at most {MAX_FILE_BYTES} "
                                         "are read")
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506  (a SafeLoader subclass)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise RobotFileError(source, "", f"YAML syntax error: {_clip(problem)}",
                             line=None if mark is None else mark.line + 1) from None
    except (ValueError, OverflowError) as exc:  # e.g. an integer literal of thousands of digits
        raise RobotFileError(source, "", f"unreadable value: {_clip(str(exc))}") from None


class _Reader:
    """Walks one description, turning each field into sympy values or a RobotFileError."""

    def __init__(self, source: str):
        self.source = source
        self.symbols: dict[str, sp.Symbol] = {}
        #: (name, value [m/s^2]) of the parameter the last gravity preset read stands on, or None
        self.gravity_parameter: tuple | None = None

    def fail(self, field: str, reason: str):
        raise RobotFileError(self.source, field, reason)

    def mapping(self, value, field, schema):
        if not isinstance(value, Mapping):
            self.fail(field, f"must be a mapping of fields, got {_kind(value)}")
        for key in value:
            if key not in schema:
                hint = difflib.get_close_matches(_clip(str(key)), schema, n=1)
                extra = f"; did you mean {hint[0]!r}?" if hint else f"; allowed: {', '.join(schema)}"
                self.fail(_join(field, _clip(str(key))), f"unknown field{extra}")
        for key, required in schema.items():
            if required and key not in value:
                self.fail(_join(field, key), "missing field")
        return value

    def text(self, value, field, limit=MAX_TEXT_LENGTH, one_line=False):
        if not isinstance(value, str) or not value.strip():
            self.fail(field, f"must be a non-empty string, got {_kind(value)}")
        if len(value) > limit:
            self.fail(field, f"has {len(value)} characters; at most {limit} are accepted")
        allowed = "" if one_line else "\n\t"
        bad = next((c for c in value if c not in allowed and unicodedata.category(c) in _CONTROL), None)
        if bad is not None:
            self.fail(field, f"holds the control character U+{ord(bad):04X}"
                             + ("; a name is one line of printable text" if one_line else
                                "; only printable text, tabs and line breaks are accepted"))
        return value.strip()

    def expr(self, value, field):
        try:
            if isinstance(value, str):
                return parse_expression(value, self.symbols)
            if isinstance(value, numbers.Real):
                return number(value)
        except ExpressionError as exc:
            self.fail(field, str(exc))
        self.fail(field, f"must be a number or an expression, got {_kind(value)}")

    def vector(self, value, field, length=3):
        if not isinstance(value, (list, tuple)) or len(value) != length:
            got = f"a list of {len(value)}" if isinstance(value, (list, tuple)) else _kind(value)
            self.fail(field, f"must be a list of {length} numbers or expressions, got {got}")
        return tuple(self.expr(v, f"{field}[{k}]") for k, v in enumerate(value))

    def parameters(self, value, field="parameters"):
        if value is None:
            return {}
        if not isinstance(value, Mapping):
            self.fail(field, f"must be a mapping of name: value, got {_kind(value)}")
        if len(value) > MAX_PARAMETERS:
            self.fail(field, f"{len(value)} parameters; at most {MAX_PARAMETERS} are accepted")
        names = {}
        for raw_name in value:
            path = f"{field}.{_clip(str(raw_name))}"
            if not isinstance(raw_name, str) or not raw_name.isidentifier() or keyword.iskeyword(raw_name):
                self.fail(path, "a parameter name must be a plain identifier such as L1 or m_payload")
            # Python's parser reads identifiers in NFKC form (µ as μ, a full-width ｍ1 as m1), so expressions
            # name the normalised form: declare it so, and refuse two names that normalise alike.
            name = normal_name(raw_name)
            if name in names:
                self.fail(path, f"{raw_name!r} and {names[name]!r} are the same name once Unicode-normalised "
                                f"(both read as {name!r}); rename one")
            if name in RESERVED or _RESERVED_NAME.match(name):
                self.fail(path, f"{name!r} is reserved (constants, functions, joint variables q1.., "
                                "qd1.., qdd1.. and wrench components f_x.. n_z)")
            names[name] = raw_name
        self.symbols = {name: sp.Symbol(name, real=True) for name in names}
        params = {}
        for name, raw_name in names.items():
            raw = value[raw_name]
            path = f"{field}.{raw_name}"
            constant = self.expr(raw, path)
            if constant.free_symbols:
                self.fail(path, "a parameter's value must be a number, not an expression of other parameters")
            if constant.is_real is False:
                self.fail(path, f"must be a real number, got {constant}")
            params[name] = float(constant)
            if not math.isfinite(params[name]):
                self.fail(path, f"must be finite, got {constant}")
            if abs(params[name]) > MAX_VALUE:
                self.fail(path, _too_large(params[name]))
        return params

    def gravity(self, value, field="gravity", parameter=None):
        """The gravity vector of a field: a vector, a preset name or ``{preset, direction}``. A preset
        other than zero is ``g * direction``, ``g`` the symbol of the parameter named ``parameter``
        (default: :func:`gravity_symbol_name` of the declared parameters), whose name and value are
        left in ``self.gravity_parameter``."""
        self.gravity_parameter = None
        if isinstance(value, str):
            return self.preset(value, field, (0, 0, -1), parameter)
        if isinstance(value, Mapping):
            self.mapping(value, field, {"preset": True, "direction": False})
            direction = (0, 0, -1)
            if "direction" in value:
                vec = self.vector(value["direction"], f"{field}.direction")
                if any(c.free_symbols for c in vec):
                    self.fail(f"{field}.direction", "must be numbers, not parameters")
                sizes = [abs(float(c)) for c in vec]
                if max(sizes) > MAX_VALUE:
                    self.fail(f"{field}.direction", _too_large(max(sizes)))
                if max(sizes) == 0:
                    self.fail(f"{field}.direction", "must not be the zero vector")
                direction = unit_vector(vec)
            return self.preset(value["preset"], f"{field}.preset", direction, parameter)
        return self.vector(value, field)

    def preset(self, name, field, direction, parameter=None):
        """``g * direction`` for the preset ``name`` (``direction`` a unit vector), zeros for ``zero``."""
        if not isinstance(name, str) or name.lower() not in GRAVITY_PRESETS:
            self.fail(field, f"unknown gravity preset {_named(name)}; use one of {', '.join(GRAVITY_PRESETS)}, "
                             "or a vector [gx, gy, gz] in m/s^2")
        value = GRAVITY_PRESETS[name.lower()]
        if value == 0:
            return (sp.Integer(0),) * 3
        parameter = parameter or gravity_symbol_name(self.symbols)
        g = self.symbols.get(parameter) or sp.Symbol(parameter, real=True)
        self.gravity_parameter = (parameter, value)
        return tuple(sp.Integer(0) if c == 0 else g * c for c in direction)

    def inertia(self, value, field):
        if value is None:
            return sp.ImmutableMatrix.zeros(3, 3)
        rows = [[sp.Integer(0)] * 3 for _ in range(3)]
        if isinstance(value, Mapping):
            self.mapping(value, field, {key: key in ("xx", "yy", "zz") for key in _INERTIA_KEYS})
            for key, (r, c) in _INERTIA_INDEX.items():
                if key in value:
                    rows[r][c] = rows[c][r] = self.expr(value[key], f"{field}.{key}")
            return sp.ImmutableMatrix(rows)
        if isinstance(value, (list, tuple)) and len(value) == 3:
            for r, row in enumerate(value):
                rows[r] = list(self.vector(row, f"{field}[{r}]"))
            for r, c in ((0, 1), (0, 2), (1, 2)):
                if not self.same_value(rows[r][c], rows[c][r]):
                    self.fail(f"{field}[{r}][{c}]", f"the inertia tensor must be symmetric: [{r}][{c}] = "
                                                    f"{rows[r][c]} but [{c}][{r}] = {rows[c][r]}")
                rows[c][r] = rows[r][c]  # one expression for both entries: the tensor is exactly symmetric
            return sp.ImmutableMatrix(rows)
        self.fail(field, "must be a mapping {xx, yy, zz, xy, xz, yz} or a 3x3 list, "
                         f"got {_kind(value)}")

    def same_value(self, a, b) -> bool:
        """True if two field expressions agree for every parameter value: equal structure, or equal (to
        round-off) at a few random parameter values, which takes bounded time (a symbolic simplify may not)."""
        if a == b:
            return True
        rng = np.random.default_rng(0)
        names = sorted(self.symbols.values(), key=str)
        for _ in range(4):
            at = {s: sp.Float(v) for s, v in zip(names, rng.uniform(0.5, 2.0, len(names)))}
            values = [complex(e.xreplace(at).evalf()) for e in (a, b)]
            if not all(map(np.isfinite, values)):
                return False
            if abs(values[0] - values[1]) > 1e-9 * max(1.0, *map(abs, values)):
                return False
        return True

    def friction(self, value, field):
        if value is None:
            return sp.Integer(0), sp.Integer(0)
        self.mapping(value, field, {"viscous": False, "coulomb": False})
        return (self.expr(value.get("viscous", 0), f"{field}.viscous"),
                self.expr(value.get("coulomb", 0), f"{field}.coulomb"))

    def joint(self, value, field):
        self.mapping(value, field, _JOINT)
        kind = value["type"]
        if not isinstance(kind, str) or kind not in JOINT_TYPES:
            hint = difflib.get_close_matches(kind, JOINT_TYPES, n=1) if isinstance(kind, str) else None
            self.fail(f"{field}.type", f"unknown joint type {_named(kind)}; use {REVOLUTE!r} or {PRISMATIC!r}"
                      + (f" (did you mean {hint[0]!r}?)" if hint else ""))
        viscous, coulomb = self.friction(value.get("friction"), f"{field}.friction")
        return Link(
            joint=kind,
            **{key: self.expr(value[key], f"{field}.{key}") for key in _DH_KEYS},
            mass=self.expr(value["mass"], f"{field}.mass"),
            com=self.vector(value["com"], f"{field}.com"),
            inertia=self.inertia(value.get("inertia"), f"{field}.inertia"),
            viscous=viscous, coulomb=coulomb,
            limits=self.limits(value.get("limits"), f"{field}.limits"),
            joint_name=self.text(value["name"], f"{field}.name", MAX_NAME_LENGTH, one_line=True) if "name" in value else "",
            link_name=self.text(value["link"], f"{field}.link", MAX_NAME_LENGTH, one_line=True) if "link" in value else "",
        )

    def limits(self, value, field):
        """``limits: {effort, velocity, lower, upper, acceleration}`` (every key optional)."""
        if value is None:
            return None
        self.mapping(value, field, dict.fromkeys(_LIMITS, False))
        return Limits(**{key: self.expr(value[key], f"{field}.{key}") for key in _LIMITS if key in value})

    def payload(self, value, field="payload"):
        """``payload: {mass, com, inertia}``: a rigid body fixed to the tool frame {T}."""
        if value is None:
            return None
        self.mapping(value, field, _PAYLOAD)
        return Payload(mass=self.expr(value["mass"], f"{field}.mass"),
                       com=self.vector(value["com"], f"{field}.com") if "com" in value else (sp.Integer(0),) * 3,
                       inertia=self.inertia(value.get("inertia"), f"{field}.inertia"))

    def tool(self, value, field="tool"):
        if value is None:
            return None
        self.mapping(value, field, dict.fromkeys(_DH_KEYS, False))
        return Tool(**{key: self.expr(value.get(key, 0), f"{field}.{key}") for key in _DH_KEYS})

    def base(self, value, field="base"):
        """``base: {type: free_floating, mass, com, inertia, mount: {xyz, rpy}, momentum: {linear, angular}}``,
        a :class:`Base`; or ``base: {type: fixed, mount: {xyz, rpy}}``, a :class:`Mount` (None without mount)."""
        if isinstance(value, Mapping) and value.get("type") == FIXED:
            extra = [str(key) for key in value if key not in ("type", "mount")]
            if extra:
                self.fail(f"{field}.type", f"a fixed base takes only `mount: {{xyz, rpy}}` (the pose of {{0}} in the "
                          f"world), not {_clip(', '.join(extra))}: use type 'free_floating' for a spacecraft, "
                          "or leave out `base:` for a fixed base at the world origin")
            if value.get("mount") is None:
                return None
            sub = self.mapping(value["mount"], f"{field}.mount", {"xyz": False, "rpy": False})
            return Mount(**{key: self.vector(sub[key], f"{field}.mount.{key}") if key in sub
                            else (sp.Integer(0),) * 3 for key in ("xyz", "rpy")})
        self.mapping(value, field, _BASE)
        kind = value["type"]
        if not isinstance(kind, str) or kind not in BASE_TYPES:
            hint = difflib.get_close_matches(kind, BASE_TYPES, n=1) if isinstance(kind, str) else None
            self.fail(f"{field}.type", f"unknown base type {_named(kind)}; use {', '.join(map(repr, BASE_TYPES))} "
                      "(leave out `base:` for a fixed base at the world origin)" + (f" (did you mean {hint[0]!r}?)" if hint else ""))
        if value["inertia"] is None:
            self.fail(f"{field}.inertia", "missing value: a free-floating base needs its inertia tensor")
        vectors = {}
        for part, keys in (("mount", ("xyz", "rpy")), ("momentum", ("linear", "angular"))):
            sub = value.get(part)
            sub = {} if sub is None and part not in value else sub
            self.mapping(sub, f"{field}.{part}", dict.fromkeys(keys, False))
            for key in keys:
                vectors[f"{part}.{key}"] = (self.vector(sub[key], f"{field}.{part}.{key}") if key in sub
                                            else (sp.Integer(0),) * 3)
        return Base(
            type=kind,
            mass=self.expr(value["mass"], f"{field}.mass"),
            com=self.vector(value["com"], f"{field}.com"),
            inertia=self.inertia(value["inertia"], f"{field}.inertia"),
            **{attr: vectors[path] for attr, path in _BASE_VECTORS},
        )


def parse_robot(data: Any, source: str = "<mapping>") -> Robot:
    """Build a :class:`Robot` from an already-parsed description (see :func:`load_robot`)."""
    reader = _Reader(source)
    reader.mapping(data, "", _TOP)
    params = reader.parameters(data.get("parameters"))
    joints = data["joints"]
    if isinstance(joints, tuple):
        joints = list(joints)
    if not isinstance(joints, list) or not joints:
        reader.fail("joints", f"must be a non-empty list of joints, got {_kind(joints)}")
    if len(joints) > MAX_JOINTS:
        reader.fail("joints", f"{len(joints)} joints; at most {MAX_JOINTS} are accepted")
    robot = Robot(
        name=reader.text(data["name"], "name", limit=MAX_NAME_LENGTH, one_line=True),
        description=reader.text(data["description"], "description") if "description" in data else "",
        source=reader.text(data["source"], "source") if "source" in data else "",
        parameters=params,
        gravity=reader.gravity(data["gravity"]),
        links=tuple(reader.joint(j, f"joints[{i}]") for i, j in enumerate(joints)),
        tool=reader.tool(data.get("tool")),
        payload=reader.payload(data.get("payload")),
        origin=source,
    )
    base = reader.base(data["base"]) if "base" in data else None
    robot = replace(robot, mount=base) if isinstance(base, Mount) else replace(robot, base=base)
    robot = _add_gravity_parameter(robot, reader)
    check_physics(robot)
    _warn_traps(robot, data.get("parameters") or {})
    return robot


def _warn_traps(robot: Robot, declared) -> None:
    """Warn about what gives wrong numbers silently: angles that look like degrees, parameters that
    nothing uses, and a gravity that acts on no joint (G(q) = 0 for every q)."""
    where = robot.origin
    rows = [(f"joints[{i}]", link) for i, link in enumerate(robot.links)]
    rows += [("tool", robot.tool)] if robot.tool is not None else []
    for field, row in rows:
        for key in ("alpha", "theta"):
            value = float(robot.evaluate(getattr(row, key)))
            if abs(value) > 2 * math.pi + 1e-9:
                _warn(where, f"{field}.{key}", f"{value:g} rad is more than a full turn: is it in degrees? "
                                               f"Angles are in radians (write {value:g}*pi/180)")
    used = robot.used_parameters()
    for raw_name in declared:
        name = normal_name(str(raw_name))
        if name not in used:
            _warn(where, f"parameters.{name}", "defined but no field uses it (a typo in a field, or left over?)")
    _warn_inert_gravity(robot)


def _warn_inert_gravity(robot: Robot) -> None:
    """Gravity that gives G(q) = 0 at every q although the arm's centre of mass moves: gravity along
    every revolute axis and across every prismatic one (``gravity: moon`` acts along -z of {0}, the
    axis of every joint of a planar arm drawn in the x-y plane). G = 0 everywhere exactly when the
    potential energy -M g . c(q) is constant, c the centre of mass of the links and the payload."""
    from .kinematics import frame_poses

    g = np.array([float(robot.evaluate(x)) for x in robot.gravity])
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
    rng = np.random.default_rng(0)
    revolute = np.array([link.is_revolute for link in robot.links])
    q = np.where(revolute, rng.uniform(-math.pi, math.pi, (8, robot.dof)), rng.uniform(-0.5, 0.5, (8, robot.dof)))
    poses = np.stack(frame_poses(robot, q), axis=1)  # (K, n + 2, 4, 4): {0}, {1} ... {n}, {T}
    centre = sum(m * (poses[:, k + 1, :3, :3] @ c + poses[:, k + 1, :3, 3]) for k, m, c in bodies) / total
    spread = centre - centre[0]
    unit = g / np.linalg.norm(g)
    moves = float(np.abs(spread).max())
    if moves > 1e-9 and float(np.abs(spread @ unit).max()) <= 1e-12 * max(1.0, moves):
        direction = ", ".join(f"{c:.3g}" for c in unit)
        frame = "{0}" if robot.mount is None else "the world frame"
        _warn(robot.origin, "gravity", f"acts along [{direction}] of {frame}, along every revolute joint axis (and "
                                       "across every prismatic one): G(q) = 0 at every q. A preset acts along -z; "
                                       "give the direction, e.g. {preset: moon, direction: [0, -1, 0]}")


def _warn(source: str, field: str, reason: str) -> None:
    warnings.warn(f"{source}: {human_field(field)}: {reason}", RobotFileWarning, stacklevel=4)


def check_parameter_values(source: str, known: Mapping[str, float], values: Mapping[str, Any]) -> dict:
    """Validate parameter overrides: known names, finite real numbers. Returns name -> float."""
    out = {}
    for given, value in values.items():
        name = normal_name(given) if isinstance(given, str) else given
        field = f"parameters.{_clip(str(given))}"
        if name not in known:
            hint = difflib.get_close_matches(_clip(str(name)), known, n=1)
            raise RobotFileError(source, field, "unknown parameter" + (f"; did you mean {hint[0]!r}?" if hint
                                                                      else f"; known: {', '.join(known) or 'none'}"))
        if isinstance(value, bool) or not isinstance(value, numbers.Real):
            raise RobotFileError(source, field, f"must be a number, got {_kind(value)}")
        try:
            out[name] = float(value)
        except OverflowError:
            out[name] = math.inf
        if not math.isfinite(out[name]):
            raise RobotFileError(source, field, f"must be finite, got {value!r}")
        if abs(out[name]) > MAX_VALUE:
            raise RobotFileError(source, field, _too_large(out[name]))
    return out


def check_physics(robot: Robot) -> None:
    """Check masses, inertias and friction at the parameters' values; raise or warn."""
    subs = robot.values

    def at_defaults(expr, field):
        value = complex(as_expr(expr).xreplace(subs).evalf())
        if value.imag != 0 or not math.isfinite(value.real):
            raise RobotFileError(robot.origin, field, f"evaluates to {value}, not a finite real number")
        if abs(value.real) > MAX_VALUE:
            raise RobotFileError(robot.origin, field, _too_large(value.real))
        return value.real

    for i, link in enumerate(robot.links):
        field = f"joints[{i}]"
        for key in _DH_KEYS:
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
        tensor = np.array([[at_defaults(link.inertia[r, c], f"{field}.inertia.{_key(r, c)}")
                            for c in range(3)] for r in range(3)])
        _check_inertia(robot.origin, f"{field}.inertia", tensor)
    for k, g in enumerate(robot.gravity):
        at_defaults(g, f"gravity[{k}]")
    if robot.tool is not None:
        for key in _DH_KEYS:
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


def _check_payload(robot: Robot, at_defaults) -> None:
    payload = robot.payload
    mass = at_defaults(payload.mass, "payload.mass")
    if mass < 0:
        raise RobotFileError(robot.origin, "payload.mass", f"must be >= 0 kg, got {mass:g}")
    for k, c in enumerate(payload.com):
        at_defaults(c, f"payload.com[{k}]")
    tensor = np.array([[at_defaults(payload.inertia[r, c], f"payload.inertia.{_key(r, c)}") for c in range(3)]
                       for r in range(3)])
    _check_inertia(robot.origin, "payload.inertia", tensor)


def _check_limits(robot: Robot, i: int, at_defaults) -> None:
    """Positive effort, velocity and acceleration limits, lower < upper; units in the messages."""
    limits, revolute = robot.links[i].limits, robot.links[i].is_revolute
    field = f"joints[{i}].limits"
    units = {"effort": "N m" if revolute else "N", "velocity": "rad/s" if revolute else "m/s",
             "acceleration": "rad/s^2" if revolute else "m/s^2", "lower": "rad" if revolute else "m",
             "upper": "rad" if revolute else "m"}
    values = {}
    for key in _LIMITS:
        expr = getattr(limits, key)
        if expr is None:
            continue
        values[key] = at_defaults(expr, f"{field}.{key}")
        if key in ("effort", "velocity", "acceleration") and values[key] <= 0:
            raise RobotFileError(robot.origin, f"{field}.{key}", f"must be > 0 {units[key]}, got {values[key]:g}")
    if "lower" in values and "upper" in values and not values["lower"] < values["upper"]:
        raise RobotFileError(robot.origin, f"{field}.upper", f"must be above lower = {values['lower']:g} "
                                                             f"{units['lower']}, got {values['upper']:g} {units['upper']}")

def _check_base(robot: Robot, at_defaults) -> None:
    """A free-floating base: finite values, positive mass, valid inertia, and no gravity (free fall)."""
    base = robot.base
    mass = at_defaults(base.mass, "base.mass")
    if mass <= 0:
        raise RobotFileError(robot.origin, "base.mass", f"a free-floating base must have a mass > 0 kg, got {mass:g}")
    for k, c in enumerate(base.com):
        at_defaults(c, f"base.com[{k}]")
    for attr, path in _BASE_VECTORS:
        for k, c in enumerate(getattr(base, attr)):
            at_defaults(c, f"base.{path}[{k}]")
    tensor = np.array([[at_defaults(base.inertia[r, c], f"base.inertia.{_key(r, c)}") for c in range(3)]
                       for r in range(3)])
    _check_inertia(robot.origin, "base.inertia", tensor)
    gravity = [at_defaults(g, f"gravity[{k}]") for k, g in enumerate(robot.gravity)]
    if any(gravity):
        raise RobotFileError(robot.origin, "gravity", "a free-floating base is in free fall: gravity must be "
                                                      f"zero (gravity: zero), got {gravity} m/s^2")


def _check_inertia(source: str, field: str, tensor: np.ndarray) -> None:
    scale = max(1.0, float(np.abs(tensor).max()))
    moments = np.linalg.eigvalsh(tensor)
    if moments.min() < -1e-9 * scale:
        worst = int(np.argmin(np.diag(tensor))) if np.diag(tensor).min() < 0 else None
        where = f"{field}.{_key(worst, worst)}" if worst is not None else field
        raise RobotFileError(source, where, "the inertia tensor must be positive semi-definite; its principal "
                                            f"moments are {', '.join(f'{m:.6g}' for m in moments)} kg m^2")
    a, b, c = moments
    if c > a + b + 1e-9 * scale:
        _warn(source, field, f"principal moments {a:.4g}, {b:.4g}, {c:.4g} kg m^2 break the triangle "
                             "inequality (no real body has them); accepted as given")


def _key(r: int, c: int) -> str:
    return "xyz"[min(r, c)] + "xyz"[max(r, c)]



def normal_name(name: str) -> str:
    """A parameter name as Python's parser reads it (Unicode NFKC: ``µ`` -> ``μ``, ``ｍ1`` -> ``m1``)."""
    return unicodedata.normalize("NFKC", name)


# Unicode categories refused in names and texts: controls, format characters (bidi overrides,
# zero-width joiners), line and paragraph separators, surrogates, unassigned and private-use code points.
_CONTROL = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs", "Cn", "Co"})

_REPR = reprlib.Repr()
_REPR.maxstring = _REPR.maxother = 60
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 4
_REPR.maxlevel = 2


def _brief(value) -> str:
    """A short repr for messages: a value from a file may be huge or an alias bomb, never print it whole."""
    return _REPR.repr(value)


def _named(value) -> str:
    """A name from a file for a message: the (short) text itself, or what was given instead of a name."""
    return _brief(value) if isinstance(value, str) else f"(got {_kind(value)}, not a name)"


def _clip(text: str, limit: int = 60) -> str:
    return text if len(text) <= limit else text[:limit - 3] + "..."


def _too_large(value: float) -> str:
    return (f"{value:.3g} is beyond the accepted range (magnitude at most {MAX_VALUE:.0e} in SI units: m, rad, "
            "kg, kg m^2, m/s^2); a typo or a unit slip?")


def _join(field: str, key) -> str:
    return f"{field}.{key}" if field else str(key)


def _kind(value) -> str:
    if value is None:
        return "nothing (null)"
    if isinstance(value, bool):
        return f"the boolean {value}"
    if isinstance(value, (list, tuple)):
        return f"a list of {len(value)}"
    if isinstance(value, Mapping):
        return "a mapping"
    if isinstance(value, str):
        return f"the text {_brief(value)}"
    return f"{type(value).__name__} {_brief(value)}"
