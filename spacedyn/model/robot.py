"""The robot model: a modified-DH chain with inertial, friction and gravity data.

Every field is stored as a sympy expression over the robot's named parameters
(``L1``, ``m2``, ``g``, ...). A numeric robot substitutes the parameters' default
values when it is evaluated; a symbolic robot (:meth:`Robot.symbolic`) keeps them
as symbols, so derived formulas read ``m1``, ``L1``, ``g``."""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field, replace
from functools import cached_property
from typing import Mapping

import numpy as np
import sympy as sp

from spacedyn.core.errors import RobotFileWarning
from spacedyn.core.expressions import as_expr
from spacedyn.model.cache import RobotCache
from spacedyn.model.chain import Chain, evaluate_chain, plain_number
from spacedyn.model.parts import Base, Limits, Mount, Payload, Tool


@dataclass(frozen=True, eq=False)
class Robot:
    """A serial manipulator described by a modified-DH table.

    Build one with :func:`spacedyn.load_robot`. ``parameters`` maps each named
    parameter to its default value; ``symbols`` maps it to its sympy Symbol.
    ``gravity`` is the gravitational acceleration [m/s^2] in base-frame axes (world axes when the
    fixed base is mounted) as the file gives it: three expressions in the parameters, e.g. ``(0, 0,
    -g)`` for ``gravity: earth`` with the parameter ``g = 9.81``; :attr:`gravity_vector` is its value,
    (3,) numbers [m/s^2], for anything that prints or compares it. ``base`` is None for a fixed base, or a :class:`Base` (a free-floating
    spacecraft, see :mod:`spacedyn.floating`). ``mount`` is None, or the :class:`Mount` of a fixed
    base away from the world origin (the pose of {0} in the world frame). ``cache`` is what the
    robot computed once (a :class:`~spacedyn.model.cache.RobotCache`; every copy starts empty).
    """

    name: str
    links: tuple
    gravity: tuple
    tool: Tool | None = None
    parameters: Mapping[str, float] = field(default_factory=dict)
    description: str = ""
    source: str = ""
    origin: str = "<mapping>"
    is_symbolic: bool = False
    base: Base | None = None
    payload: Payload | None = None
    mount: Mount | None = None  # a fixed base away from the world origin (None: {0} is the world frame)
    cache: RobotCache = field(default_factory=RobotCache, init=False, compare=False, repr=False, hash=False)

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return len(self.links)

    @property
    def joint_types(self) -> tuple:
        return tuple(link.joint for link in self.links)

    @cached_property
    def symbols(self) -> dict:
        """Parameter name -> sympy Symbol (real)."""
        return {name: sp.Symbol(name, real=True) for name in self.parameters}

    @property
    def values(self) -> dict:
        """sympy Symbol -> default value, for ``expr.xreplace(robot.values)``."""
        return {self.symbols[name]: sp.Float(value) if isinstance(value, float) else sp.Integer(value)
                for name, value in self.parameters.items()}

    def evaluate(self, expr):
        """A field's expression at the parameters' default values, as a Python number
        (int when exactly integral, float otherwise; round-off below 1e-14 becomes 0)."""
        return plain_number(as_expr(expr).xreplace(self.values))

    def with_parameters(self, **values: float) -> "Robot":
        """A copy with new default values for named parameters (SI units).

        Raises :class:`spacedyn.RobotFileError` for an unknown name, a value
        that is not a finite number, or a value that makes the robot unphysical.
        """
        from spacedyn.model.checks import check_parameter_values, check_physics

        new = dict(self.parameters)
        new.update(check_parameter_values(self.origin, self.parameters, values))
        robot = replace(self, parameters=new)
        check_physics(robot)
        return robot

    def with_gravity(self, gravity) -> "Robot":
        """A copy under another gravity [m/s^2, base frame; world frame for a mounted base]: a vector, ``{"preset": "mars",
        "direction": [0, -1, 0]}`` as in a robot file, or a bare preset name (``"moon"``).

        A bare preset name keeps the robot's current gravity direction (the same arm, on the
        Moon), or acts along -z of the base when the robot has no gravity yet.

        A preset (other than ``zero``, an exact zero vector) is ``g * direction`` with ``g`` a
        parameter whose value is the preset's (9.80665, 1.62, ...), so that ``derive`` keeps the
        symbol. A bare name on a gravity that stands on one parameter no other field uses
        (``[0, -g, 0]`` of planar_2r, or an earlier preset) keeps that parameter and sets its value:
        the gravity's expression does not change. Otherwise, and for a mapping (read as a robot
        file's gravity field), the new parameter is ``g``, or ``g_0``, ``g_1``, ... when the robot
        has a parameter ``g`` already (which then may be left unused, see
        :func:`spacedyn.model.build.gravity_symbol_name`).
        """
        from spacedyn.model.fields import FieldReader
        from spacedyn.model.gravity import gravity_symbol_name, unit_vector

        reader = FieldReader(self.origin)
        reader.symbols = dict(self.symbols)
        preset = isinstance(gravity, str) or (isinstance(gravity, Mapping) and "preset" in gravity)
        if not preset:
            vector = reader.gravity(gravity)
        else:
            own = self._gravity_parameter() if isinstance(gravity, str) else None
            name = own[0] if own is not None else gravity_symbol_name(self.parameters)
            if isinstance(gravity, str):
                if own is not None:
                    sign = -1 if self.parameters[own[0]] < 0 else 1
                    direction = tuple(sign * c for c in unit_vector(own[1]))
                else:
                    current = [as_expr(g) for g in self.gravity]
                    if any(c.free_symbols for c in current):
                        current = [float(self.evaluate(g)) for g in current]
                    norm = sum(float(c) ** 2 for c in current) ** 0.5
                    direction = unit_vector(current) if norm > 0 else (0, 0, -1)
                vector = reader.preset(gravity, "gravity", direction, parameter=name)
            else:
                vector = reader.gravity(gravity, parameter=name)
        parameters = dict(self.parameters)
        if reader.gravity_parameter is not None:
            parameters[reader.gravity_parameter[0]] = float(reader.gravity_parameter[1])
        robot = replace(self, gravity=vector, parameters=parameters)
        _recheck(robot, new_field="gravity")  # a free-floating base is in free fall: its gravity must stay zero
        return robot

    def _parameters_used_besides_gravity(self) -> set:
        return replace(self, gravity=(sp.Integer(0),) * 3).used_parameters()

    def _gravity_parameter(self):
        """(name, coefficients c) when the gravity is p * c, c constant, for one parameter p that no
        other field uses (``[0, -g, 0]``: ("g", (0, -1, 0))); else None."""
        vector = [as_expr(g) for g in self.gravity]
        symbols = set().union(*(g.free_symbols for g in vector))
        if len(symbols) != 1:
            return None
        p = symbols.pop()
        if p.name not in self.parameters or p.name in self._parameters_used_besides_gravity():
            return None
        coefficients = tuple(sp.expand(g / p) for g in vector)
        if any(c.free_symbols for c in coefficients) or all(c == 0 for c in coefficients):
            return None
        return p.name, coefficients

    def with_payload(self, mass, com=(0, 0, 0), inertia=None) -> "Robot":
        """A copy carrying a rigid payload fixed to the tool frame {T} (replacing any payload it had).

        ``mass`` [kg]; ``com`` [m], the payload's centre of mass in {T}; ``inertia`` [kg m^2] about
        that centre of mass in {T} axes: a 3x3 matrix, a mapping ``{xx, yy, zz, xy, xz, yz}`` as in a
        robot file (xx, yy, zz required, the others default 0), or None for a point mass. Numbers or
        sympy expressions over the robot's parameters. Raises :class:`spacedyn.RobotFileError` for a
        negative mass, an inertia mapping with an unknown or missing key, or an inertia that is not
        symmetric positive semi-definite.
        """
        from spacedyn.core.expressions import as_matrix
        from spacedyn.model.fields import FieldReader

        com_m = as_matrix(com)
        if com_m.shape != (3, 1):
            raise ValueError(f"payload com must have 3 components [m], got shape {com_m.shape}")
        if isinstance(inertia, Mapping):  # read as a robot file's inertia, with its messages
            reader = FieldReader(self.origin)
            reader.symbols = dict(self.symbols)
            tensor = reader.inertia(dict(inertia), "payload.inertia")
        else:
            tensor = sp.ImmutableMatrix.zeros(3, 3) if inertia is None else sp.ImmutableMatrix(as_matrix(inertia))
        if tensor.shape != (3, 3):
            raise ValueError(f"payload inertia must be 3x3 [kg m^2] or a mapping {{xx, yy, zz, xy, xz, yz}}, "
                             f"got shape {tensor.shape}")
        robot = replace(self, payload=Payload(mass=as_expr(mass), com=tuple(com_m), inertia=tensor))
        _recheck(robot, new_field="payload")
        return robot

    def payload_per_kg(self) -> tuple:
        """(com [m] in {T}, inertia per kg [m^2] about it, {T} axes) of the payload the robot carries, as
        floats at the parameters' defaults: what :meth:`with_payload_mass` keeps. A robot without payload,
        or with a massless one, gives the tool origin and a point mass ([0, 0, 0], zeros)."""
        if self.payload is None:
            return np.zeros(3), np.zeros((3, 3))
        com = np.array([float(self.evaluate(c)) for c in self.payload.com])
        mass = float(self.evaluate(self.payload.mass))
        if mass <= 0:
            return com, np.zeros((3, 3))
        inertia = np.array([[float(self.evaluate(self.payload.inertia[r, c])) for c in range(3)] for r in range(3)])
        return com, inertia / mass

    def with_payload_mass(self, mass) -> "Robot":
        """A copy whose payload weighs ``mass`` [kg] with the centre of mass and the inertia per kg (the
        shape) of the payload it carries, see :meth:`payload_per_kg`; without one, a point mass at the
        tool origin."""
        com, shape = self.payload_per_kg()
        return self.with_payload(mass, com=com, inertia=float(mass) * shape)

    def without_payload(self) -> "Robot":
        """The bare arm: a copy without payload."""
        return replace(self, payload=None)

    def standard_parameters(self, friction: bool = False, payload: bool = False):
        """pi, the standard inertial parameters (XX1, XY1, XZ1, YY1, YZ1, ZZ1, MX1, MY1, MZ1, M1, ...; link
        frames, inertia about the link frame origin [kg m^2], first moments [kg m], masses [kg]) at the
        defaults, so that tau = regressor(...) pi; see :mod:`spacedyn.numeric.regressor` for the order,
        ``friction`` and ``payload`` (its ten in {T}; otherwise lumped into link n)."""
        from spacedyn.model.inertial import standard_parameters

        return standard_parameters(self, friction=friction, payload=payload)

    def from_standard_parameters(self, pi, friction: bool = False, payload: bool = False) -> "Robot":
        """A copy whose masses, centres of mass and inertias (about the centre of mass), and friction
        and payload if flagged, are those of the standard parameters ``pi`` (the order of
        :meth:`standard_parameters`); raises :class:`spacedyn.RobotFileError` if they are unphysical."""
        from spacedyn.model.inertial import from_standard_parameters

        return from_standard_parameters(self, pi, friction=friction, payload=payload)

    def with_limits(self, **per_joint) -> "Robot":
        """A copy with new joint limits: ``effort=``, ``velocity=``, ``lower=``, ``upper=``,
        ``acceleration=``, each a sequence of one value per joint (joint 1 first; None keeps the
        joint's current value), in SI units [N m or N, rad/s or m/s, rad or m, rad/s^2 or m/s^2].

        ``arm.with_limits(effort=[150, 150, 80])`` gives the three joints new drives. Checked as in
        a robot file (positive efforts, rates and accelerations, lower < upper).
        """
        keys = ("effort", "velocity", "lower", "upper", "acceleration")
        unknown = sorted(set(per_joint) - set(keys))
        if unknown:
            raise TypeError(f"unknown limit {unknown[0]!r}; use {', '.join(keys)}")
        links = list(self.links)
        for key, values in per_joint.items():
            values = list(values)
            if len(values) != self.dof:
                raise ValueError(f"{key} has {len(values)} values; {self.name} has {self.dof} joints")
            for i, value in enumerate(values):
                if value is None:
                    continue
                current = links[i].limits or Limits()
                links[i] = replace(links[i], limits=replace(current, **{key: as_expr(value)}))
        robot = replace(self, links=tuple(links))
        _recheck(robot, new_field="limits")  # limits raise, never warn: the other warnings were given
        return robot

    def expressions(self):
        """Every field's expression (links with their limits, gravity, tool, payload, base), in file order."""
        for link in self.links:
            yield from (link.a, link.alpha, link.d, link.theta, link.mass, *link.com, *link.inertia,
                        link.viscous, link.coulomb)
            if link.limits is not None:
                yield from (v for v in vars(link.limits).values() if v is not None)
        yield from self.gravity
        if self.tool is not None:
            yield from (self.tool.a, self.tool.alpha, self.tool.d, self.tool.theta)
        if self.payload is not None:
            yield from (self.payload.mass, *self.payload.com, *self.payload.inertia)
        if self.base is not None:
            b = self.base
            yield from (b.mass, *b.com, *b.inertia, *b.mount_xyz, *b.mount_rpy, *b.linear_momentum,
                        *b.angular_momentum)
        if self.mount is not None:
            yield from (*self.mount.xyz, *self.mount.rpy)

    def used_parameters(self) -> set:
        """Names of the parameters some field uses (one left over after ``with_gravity`` may be unused)."""
        return {s.name for expr in self.expressions() for s in as_expr(expr).free_symbols} & set(self.parameters)

    @property
    def limits(self) -> tuple:
        """Each joint's :class:`Limits` (None for a joint without any), joint 1 first."""
        return tuple(link.limits for link in self.links)

    @property
    def gravity_vector(self) -> np.ndarray:
        """The gravitational acceleration (3,) [m/s^2], base-frame axes (world axes for a mounted fixed
        base): :attr:`gravity` evaluated at the parameters' default values, a new float array."""
        values = []
        for k, g in enumerate(self.gravity):
            expr = as_expr(g).xreplace(self.values)
            if expr.free_symbols:
                raise ValueError(f"{self.name}: gravity[{k}] = {g} stands on "
                                 f"{', '.join(sorted(map(str, expr.free_symbols)))}, which have no value")
            values.append(float(plain_number(expr)))
        return np.array(values, dtype=float)

    @property
    def total_mass(self) -> float:
        """Sum of the link masses and the payload [kg] at the parameters' default values (the base excluded)."""
        payload = 0 if self.payload is None else self.evaluate(self.payload.mass)
        return float(sum(self.evaluate(link.mass) for link in self.links) + payload)

    def symbolic(self, inertial: bool = False) -> "Robot":
        """The same robot with every named parameter kept as a sympy Symbol.

        With ``inertial=True`` every non-zero mass, centre-of-mass coordinate
        and inertia entry given as a plain number also becomes a symbol
        (``m1``, ``cx1``, ``Ixx1``, ...) whose default is that number, so that
        the derived model is linear in the full set of inertial quantities.
        """
        robot = self._with_symbolic_inertials() if inertial else self
        return replace(robot, is_symbolic=True)

    def numeric(self) -> "Robot":
        """The same robot evaluated at its parameters' default values."""
        return replace(self, is_symbolic=False)

    def _with_symbolic_inertials(self) -> "Robot":
        params = dict(self.parameters)

        def symbolise(expr, base, i):
            if expr.free_symbols or expr.is_zero:
                return expr
            name = f"{base}{i}"
            while name in params:
                name += "_"
            params[name] = float(expr)
            return sp.Symbol(name, real=True)

        links = []
        for i, link in enumerate(self.links, start=1):
            com = tuple(symbolise(c, f"c{axis}", i) for c, axis in zip(link.com, "xyz"))
            rows = [[None] * 3 for _ in range(3)]
            for (r, c), key in zip(((0, 0), (1, 1), (2, 2), (0, 1), (0, 2), (1, 2)),
                                   ("xx", "yy", "zz", "xy", "xz", "yz")):
                rows[r][c] = rows[c][r] = symbolise(link.inertia[r, c], f"I{key}", i)
            links.append(replace(link, mass=symbolise(link.mass, "m", i), com=com,
                                 inertia=sp.ImmutableMatrix(rows)))
        return replace(self, links=tuple(links), parameters=params)

    def chain(self) -> Chain:
        """The robot evaluated for computation, cached on this (immutable) robot: numbers, or sympy
        expressions if symbolic. Copies made by ``with_*`` and ``symbolic`` start with empty caches."""
        cache = self.cache
        if cache.chain is None:
            cache.chain = evaluate_chain(self)
        return cache.chain

    def __repr__(self) -> str:
        from spacedyn.model.display import robot_table_text

        return robot_table_text(self)

    def _repr_html_(self) -> str:
        from spacedyn.model.display import robot_table_html

        return robot_table_html(self)


def _recheck(robot: Robot, new_field: str) -> None:
    """check_physics on a copy that changed only ``new_field``: errors as always, but warnings only
    about that field (the others were given when the robot was loaded)."""
    from spacedyn.model.checks import check_physics

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", RobotFileWarning)
        check_physics(robot)
    for warning in caught:
        if f": {new_field}" in str(warning.message) or not issubclass(warning.category, RobotFileWarning):
            warnings.warn(warning.message, warning.category, stacklevel=3)
