"""The evaluated chain: each modified-DH row as numbers (or exact sympy values), and its frames.

A :class:`Chain` is what every algorithm runs on: the robot's fields evaluated at its parameters'
values (a symbolic robot keeps them as expressions), with cos/sin of the fixed DH angles taken once
and exact zeros kept as ints so that recorded code drops the terms they cancel. The frame functions
give T(i-1,i) = Rx(alpha(i-1)) Tx(a(i-1)) Rz(theta(i)) Tz(d(i)) (Craig) on any scalars.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np
import sympy as sp

from spacedyn.core import vec3
from spacedyn.core.expressions import as_expr
from spacedyn.model.parts import rpy_matrix


def link_frame(link, qi, mode):
    """(R, P) of T(i-1,i): rotation rows and origin of {i} in {i-1} for joint value ``qi``."""
    if link.revolute:
        angle = qi + link.theta
        ct, st = mode.cos(angle), mode.sin(angle)
        d = link.d
    else:
        ct, st = link.ct, link.st
        d = qi + link.d
    ca, sa = link.ca, link.sa
    rotation = ((ct, -st, 0),
                (st * ca, ct * ca, -sa),
                (st * sa, ct * sa, ca))
    return rotation, (link.a, -sa * d, ca * d)


def tool_frame(chain):
    """(R, P) of T(n,T), the fixed tool frame (identity when the robot has none)."""
    if chain.tool is None:
        return vec3.IDENTITY, vec3.ZERO
    return link_frame(chain.tool, 0, None)


def chain_frames(chain, q, mode):
    """(R, P) of every T(i-1,i), i = 1..n, then T(n,T)."""
    frames = [link_frame(link, qi, mode) for link, qi in zip(chain.links, q)]
    frames.append(tool_frame(chain))
    return frames


def compose(frames, start=None):
    """Poses (R, P) of frames {0}, {1}, ..., in the base frame, from the successive transforms;
    ``start``: the pose of {0} (a chain's ``mount``: then poses are in the world frame), default identity."""
    rotation, origin = (vec3.IDENTITY, vec3.ZERO) if start is None else start
    poses = [(rotation, origin)]
    for r, p in frames:
        origin = vec3.add(origin, vec3.mat_vec(rotation, p))
        rotation = vec3.mat_mat(rotation, r)
        poses.append((rotation, origin))
    return poses


def homogeneous(rotation, origin):
    """The 4x4 homogeneous transform (nested lists of scalars) of a rotation (rows) and an origin [m]."""
    return [list(rotation[0]) + [origin[0]], list(rotation[1]) + [origin[1]],
            list(rotation[2]) + [origin[2]], [0, 0, 0, 1]]


def random_configurations(robot, count: int, seed: int = 0) -> np.ndarray:
    """Joint values (count, n): q uniform in [-pi, pi] rad (revolute) or [-0.5, 0.5] m (prismatic),
    limits ignored, from ``numpy.random.default_rng(seed)``."""
    rng = np.random.default_rng(seed)
    revolute = np.array([link.is_revolute for link in robot.links])
    n = robot.dof
    return np.where(revolute, rng.uniform(-math.pi, math.pi, (count, n)), rng.uniform(-0.5, 0.5, (count, n)))


def world_gravity(chain):
    """The chain's gravity [m/s^2] in world axes (``chain.gravity`` is in {0})."""
    if chain.mount is None:
        return tuple(chain.gravity)
    return vec3.mat_vec(chain.mount[0], tuple(chain.gravity))







# Below this, cos/sin of a fixed DH angle is round-off of an exact 0 (alpha = pi/2 given as a float).
_SNAP = 1e-14


@dataclass(frozen=True)
class ChainLink:
    """A link evaluated for computation: numbers (numeric robot) or sympy expressions.

    ``ca, sa`` are cos/sin of alpha(i-1); for a prismatic joint (and the tool)
    ``ct, st`` are cos/sin of the fixed theta. Exact zeros and ones are kept as
    Python ints so that generated code drops the terms they cancel.
    """

    revolute: bool
    a: object
    ca: object
    sa: object
    d: object
    theta: object
    ct: object
    st: object
    mass: object
    com: tuple
    inertia: tuple  # rows of the 3x3 tensor
    viscous: object
    coulomb: object
    payload: tuple | None = None  # last link only: (mass, com in {n}, inertia rows about it in {n} axes)


    def map(self, fn) -> "ChainLink":
        """The same row with ``fn`` applied to every value (DH terms, inertial data, friction, payload)."""
        fields = {name: fn(getattr(self, name)) for name in ("a", "ca", "sa", "d", "theta", "ct", "st", "mass",
                                                             "viscous", "coulomb")}
        fields["com"] = tuple(fn(c) for c in self.com)
        fields["inertia"] = tuple(tuple(fn(x) for x in row) for row in self.inertia)
        if self.payload is not None:
            mass, com, inertia = self.payload
            fields["payload"] = (fn(mass), tuple(fn(c) for c in com), tuple(tuple(fn(x) for x in row) for row in inertia))
        return replace(self, **fields)


@dataclass(frozen=True)
class Chain:
    """The evaluated robot: links, optional tool row (as a ChainLink) and gravity [m/s^2] in {0}.

    ``mount``: None, or (rotation rows, origin) of {0} in the world frame (a mounted fixed base)."""

    links: tuple
    tool: ChainLink | None
    gravity: tuple
    symbolic: bool
    mount: tuple | None = None

    def map(self, fn, symbolic: bool | None = None) -> "Chain":
        """The same chain with ``fn`` applied to every value of every row, of the gravity and the mount."""
        mount = None if self.mount is None else (tuple(tuple(fn(x) for x in row) for row in self.mount[0]),
                                                 tuple(fn(x) for x in self.mount[1]))
        return Chain(links=tuple(link.map(fn) for link in self.links),
                     tool=None if self.tool is None else self.tool.map(fn),
                     gravity=tuple(fn(g) for g in self.gravity),
                     symbolic=self.symbolic if symbolic is None else symbolic, mount=mount)


def evaluate_chain(robot) -> Chain:
    """The :class:`Chain` of ``robot``: every field at the parameters' values (exact sympy values,
    kept as expressions, for a symbolic robot), the payload lumped into the last link, the gravity in {0}."""
    if robot.is_symbolic:
        value = exact_value
    else:
        value = robot.evaluate

    def row(link_or_tool, revolute, **inertial):
        alpha = link_or_tool.alpha
        theta = link_or_tool.theta
        return ChainLink(
            revolute=revolute,
            a=value(link_or_tool.a),
            ca=value(sp.cos(alpha)), sa=value(sp.sin(alpha)),
            d=value(link_or_tool.d), theta=value(theta),
            ct=value(sp.cos(theta)), st=value(sp.sin(theta)),
            **inertial,
        )

    links = tuple(
        row(link, link.is_revolute,
            mass=value(link.mass), com=tuple(value(c) for c in link.com),
            inertia=tuple(tuple(value(link.inertia[r, c]) for c in range(3)) for r in range(3)),
            viscous=value(link.viscous), coulomb=value(link.coulomb))
        for link in robot.links
    )
    zero = 0
    tool = None if robot.tool is None else row(
        robot.tool, False, mass=zero, com=(zero,) * 3, inertia=((zero,) * 3,) * 3, viscous=zero, coulomb=zero)
    if robot.payload is not None:
        mass, com, inertia = payload_in_last_frame(robot)
        payload = (value(mass), tuple(value(c) for c in com),
                   tuple(tuple(value(inertia[r, c]) for c in range(3)) for r in range(3)))
        links = links[:-1] + (replace(links[-1], payload=payload),)
    gravity, mount = robot.gravity, None
    if robot.mount is not None:  # gravity is given in world axes: the recursion takes it in {0}
        rotation = rpy_matrix(robot.mount.rpy)
        gravity = tuple(rotation.T * sp.Matrix([as_expr(g) for g in gravity]))
        mount = (tuple(tuple(value(rotation[r, c]) for c in range(3)) for r in range(3)),
                 tuple(value(x) for x in robot.mount.xyz))
    return Chain(links=links, tool=tool, gravity=tuple(value(g) for g in gravity),
                 symbolic=robot.is_symbolic, mount=mount)


def tool_transform(robot) -> tuple:
    """(R, P) of T(n,T) as sympy matrices (identity and zero without a tool frame)."""
    if robot.tool is None:
        return sp.eye(3), sp.zeros(3, 1)
    t = robot.tool
    ca, sa, ct, st = sp.cos(t.alpha), sp.sin(t.alpha), sp.cos(t.theta), sp.sin(t.theta)
    rotation = sp.Matrix([[ct, -st, 0], [st * ca, ct * ca, -sa], [st * sa, ct * sa, ca]])
    return rotation, sp.Matrix([t.a, -sa * t.d, ca * t.d])


def payload_in_last_frame(robot) -> tuple:
    """The payload as a body of link n: (mass [kg], centre of mass in {n} [m], inertia about it in
    {n} axes [kg m^2]), from its pose in {T} through T(n,T)."""
    p = robot.payload
    rotation, position = tool_transform(robot)
    com = position + rotation * sp.Matrix(p.com)
    inertia = rotation * sp.Matrix(p.inertia) * rotation.T
    return p.mass, tuple(com), sp.ImmutableMatrix(inertia)


def exact_value(expr):
    """A field as an exact value: a sympy Integer as a Python int (so that recorded code drops the terms
    an exact zero cancels), anything else as its sympy expression."""
    expr = as_expr(expr)
    if expr.is_Integer:
        return int(expr)
    return expr


def plain_number(expr):
    """A constant sympy expression as a Python number: int when exactly integral, else float."""
    if expr.is_Integer:
        return int(expr)
    x = float(expr)
    return 0 if abs(x) < _SNAP else x
