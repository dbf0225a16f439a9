"""A robot file's mapping turned into the parts of a robot, field by field, with the file and field in every message.

:class:`FieldReader` checks each field against the schema (unknown fields with a did-you-mean, missing
fields, types, lengths) and reads values through the whitelist of :mod:`spacedyn.core.expressions`.
"""

from __future__ import annotations

import difflib
import keyword
import math
import numbers
import re
import unicodedata
from typing import Mapping

import numpy as np
import sympy as sp

from spacedyn.core.errors import RobotFileError
from spacedyn.core.expressions import RESERVED, ExpressionError, number, parse_expression
from spacedyn.model.bounds import MAX_NAME_LENGTH, MAX_PARAMETERS, MAX_TEXT_LENGTH, MAX_VALUE
from spacedyn.model.gravity import GRAVITY_PRESETS, gravity_symbol_name, unit_vector
from spacedyn.model.messages import clip, join_field, kind_of, named, too_large
from spacedyn.model.parts import (
    BASE_TYPES,
    FIXED,
    JOINT_TYPES,
    PRISMATIC,
    REVOLUTE,
    Base,
    Limits,
    Link,
    Mount,
    Payload,
    Tool,
)

#: the fields of a robot file and of one joint: name -> required
TOP_FIELDS = {"name": True, "description": False, "source": False, "parameters": False,
              "gravity": True, "joints": True, "tool": False, "payload": False, "base": False}
JOINT_FIELDS = {"type": True, "a": True, "alpha": True, "d": True, "theta": True,
                "mass": True, "com": True, "inertia": False, "friction": False,
                "limits": False, "name": False, "link": False}
INERTIA_KEYS = ("xx", "yy", "zz", "xy", "xz", "yz")
INERTIA_INDEX = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
DH_KEYS = ("a", "alpha", "d", "theta")
LIMIT_KEYS = ("effort", "velocity", "lower", "upper", "acceleration")
PAYLOAD_FIELDS = {"mass": True, "com": False, "inertia": False}
BASE_FIELDS = {"type": True, "mass": True, "com": True, "inertia": True, "mount": False, "momentum": False}
BASE_VECTORS = (("mount_xyz", "mount.xyz"), ("mount_rpy", "mount.rpy"),
                 ("linear_momentum", "momentum.linear"), ("angular_momentum", "momentum.angular"))
# Joint variables and wrench components are named by derive(); a parameter may not take these names.
RESERVED_NAME = re.compile(r"^(q|qd|qdd)\d+$|^[fn]_[xyz]$")


class FieldReader:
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
            self.fail(field, f"must be a mapping of fields, got {kind_of(value)}")
        for key in value:
            if key not in schema:
                hint = difflib.get_close_matches(clip(str(key)), schema, n=1)
                extra = f"; did you mean {hint[0]!r}?" if hint else f"; allowed: {', '.join(schema)}"
                self.fail(join_field(field, clip(str(key))), f"unknown field{extra}")
        for key, required in schema.items():
            if required and key not in value:
                self.fail(join_field(field, key), "missing field")
        return value

    def text(self, value, field, limit=MAX_TEXT_LENGTH, one_line=False):
        if not isinstance(value, str) or not value.strip():
            self.fail(field, f"must be a non-empty string, got {kind_of(value)}")
        if len(value) > limit:
            self.fail(field, f"has {len(value)} characters; at most {limit} are accepted")
        allowed = "" if one_line else "\n\t"
        bad = next((c for c in value if c not in allowed and unicodedata.category(c) in CONTROL_CATEGORIES), None)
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
        self.fail(field, f"must be a number or an expression, got {kind_of(value)}")

    def vector(self, value, field, length=3):
        if not isinstance(value, (list, tuple)) or len(value) != length:
            got = f"a list of {len(value)}" if isinstance(value, (list, tuple)) else kind_of(value)
            self.fail(field, f"must be a list of {length} numbers or expressions, got {got}")
        return tuple(self.expr(v, f"{field}[{k}]") for k, v in enumerate(value))

    def parameters(self, value, field="parameters"):
        if value is None:
            return {}
        if not isinstance(value, Mapping):
            self.fail(field, f"must be a mapping of name: value, got {kind_of(value)}")
        if len(value) > MAX_PARAMETERS:
            self.fail(field, f"{len(value)} parameters; at most {MAX_PARAMETERS} are accepted")
        names = {}
        for raw_name in value:
            path = f"{field}.{clip(str(raw_name))}"
            if not isinstance(raw_name, str) or not raw_name.isidentifier() or keyword.iskeyword(raw_name):
                self.fail(path, "a parameter name must be a plain identifier such as L1 or m_payload")
            # Python's parser reads identifiers in NFKC form (µ as μ, a full-width ｍ1 as m1), so expressions
            # name the normalised form: declare it so, and refuse two names that normalise alike.
            name = normal_name(raw_name)
            if name in names:
                self.fail(path, f"{raw_name!r} and {names[name]!r} are the same name once Unicode-normalised "
                                f"(both read as {name!r}); rename one")
            if name in RESERVED or RESERVED_NAME.match(name):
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
                self.fail(path, too_large(params[name]))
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
                    self.fail(f"{field}.direction", too_large(max(sizes)))
                if max(sizes) == 0:
                    self.fail(f"{field}.direction", "must not be the zero vector")
                direction = unit_vector(vec)
            return self.preset(value["preset"], f"{field}.preset", direction, parameter)
        return self.vector(value, field)

    def preset(self, name, field, direction, parameter=None):
        """``g * direction`` for the preset ``name`` (``direction`` a unit vector), zeros for ``zero``."""
        if not isinstance(name, str) or name.lower() not in GRAVITY_PRESETS:
            self.fail(field, f"unknown gravity preset {named(name)}; use one of {', '.join(GRAVITY_PRESETS)}, "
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
            self.mapping(value, field, {key: key in ("xx", "yy", "zz") for key in INERTIA_KEYS})
            for key, (r, c) in INERTIA_INDEX.items():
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
                         f"got {kind_of(value)}")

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
        self.mapping(value, field, JOINT_FIELDS)
        kind = value["type"]
        if not isinstance(kind, str) or kind not in JOINT_TYPES:
            hint = difflib.get_close_matches(kind, JOINT_TYPES, n=1) if isinstance(kind, str) else None
            self.fail(f"{field}.type", f"unknown joint type {named(kind)}; use {REVOLUTE!r} or {PRISMATIC!r}"
                      + (f" (did you mean {hint[0]!r}?)" if hint else ""))
        viscous, coulomb = self.friction(value.get("friction"), f"{field}.friction")
        return Link(
            joint=kind,
            **{key: self.expr(value[key], f"{field}.{key}") for key in DH_KEYS},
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
        self.mapping(value, field, dict.fromkeys(LIMIT_KEYS, False))
        return Limits(**{key: self.expr(value[key], f"{field}.{key}") for key in LIMIT_KEYS if key in value})

    def payload(self, value, field="payload"):
        """``payload: {mass, com, inertia}``: a rigid body fixed to the tool frame {T}."""
        if value is None:
            return None
        self.mapping(value, field, PAYLOAD_FIELDS)
        return Payload(mass=self.expr(value["mass"], f"{field}.mass"),
                       com=self.vector(value["com"], f"{field}.com") if "com" in value else (sp.Integer(0),) * 3,
                       inertia=self.inertia(value.get("inertia"), f"{field}.inertia"))

    def tool(self, value, field="tool"):
        if value is None:
            return None
        self.mapping(value, field, dict.fromkeys(DH_KEYS, False))
        return Tool(**{key: self.expr(value.get(key, 0), f"{field}.{key}") for key in DH_KEYS})

    def base(self, value, field="base"):
        """``base: {type: free_floating, mass, com, inertia, mount: {xyz, rpy}, momentum: {linear, angular}}``,
        a :class:`Base`; or ``base: {type: fixed, mount: {xyz, rpy}}``, a :class:`Mount` (None without mount)."""
        if isinstance(value, Mapping) and value.get("type") == FIXED:
            extra = [str(key) for key in value if key not in ("type", "mount")]
            if extra:
                self.fail(f"{field}.type", f"a fixed base takes only `mount: {{xyz, rpy}}` (the pose of {{0}} in the "
                          f"world), not {clip(', '.join(extra))}: use type 'free_floating' for a spacecraft, "
                          "or leave out `base:` for a fixed base at the world origin")
            if value.get("mount") is None:
                return None
            sub = self.mapping(value["mount"], f"{field}.mount", {"xyz": False, "rpy": False})
            return Mount(**{key: self.vector(sub[key], f"{field}.mount.{key}") if key in sub
                            else (sp.Integer(0),) * 3 for key in ("xyz", "rpy")})
        self.mapping(value, field, BASE_FIELDS)
        kind = value["type"]
        if not isinstance(kind, str) or kind not in BASE_TYPES:
            hint = difflib.get_close_matches(kind, BASE_TYPES, n=1) if isinstance(kind, str) else None
            self.fail(f"{field}.type", f"unknown base type {named(kind)}; use {', '.join(map(repr, BASE_TYPES))} "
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
            **{attr: vectors[path] for attr, path in BASE_VECTORS},
        )


def normal_name(name: str) -> str:
    """A parameter name as Python's parser reads it (Unicode NFKC: ``µ`` -> ``μ``, ``ｍ1`` -> ``m1``)."""
    return unicodedata.normalize("NFKC", name)


# Unicode categories refused in names and texts: controls, format characters (bidi overrides,
# zero-width joiners), line and paragraph separators, surrogates, unassigned and private-use code points.
CONTROL_CATEGORIES = frozenset({"Cc", "Cf", "Zl", "Zp", "Cs", "Cn", "Co"})
