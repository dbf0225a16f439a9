"""The parts of a robot as a robot file gives them: joints and links, limits, tool, payload, base, mount.

Every field is a sympy expression over the robot's named parameters (SI units, angles in rad).
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from spacedyn.core.expressions import as_expr

REVOLUTE = "revolute"
PRISMATIC = "prismatic"
JOINT_TYPES = (REVOLUTE, PRISMATIC)


@dataclass(frozen=True)
class Link:
    """One row of the modified-DH table and the body it moves.

    ``a`` = a(i-1) [m], ``alpha`` = alpha(i-1) [rad], ``d`` = d(i) [m],
    ``theta`` = theta(i) [rad]; the joint variable adds to ``theta`` (revolute)
    or to ``d`` (prismatic). ``mass`` [kg], ``com`` [m] in frame {i},
    ``inertia`` [kg m^2] about the centre of mass in the axes of frame {i},
    ``viscous`` [N m s/rad or N s/m] and ``coulomb`` [N m or N] joint friction: tau_f = viscous qd +
    coulomb sign(qd), with sign(qd) = 0 for |qd| <= ``REST_BAND`` (1e-9 rad/s or m/s, one constant for
    every robot: :data:`spacedyn.core.scalars.REST_BAND`); static friction is not modelled.
    """

    joint: str
    a: sp.Expr
    alpha: sp.Expr
    d: sp.Expr
    theta: sp.Expr
    mass: sp.Expr = sp.Integer(0)
    com: tuple = (sp.Integer(0),) * 3
    inertia: sp.ImmutableMatrix = sp.ImmutableMatrix.zeros(3, 3)
    viscous: sp.Expr = sp.Integer(0)
    coulomb: sp.Expr = sp.Integer(0)
    limits: "Limits | None" = None
    joint_name: str = ""  # the joint's name (robot file ``joints[i].name``, e.g. from a URDF)
    link_name: str = ""   # the name of the body joint i moves (robot file ``joints[i].link``)

    @property
    def is_revolute(self) -> bool:
        return self.joint == REVOLUTE


@dataclass(frozen=True)
class Limits:
    """What joint i's drive and its stops allow (URDF's names); None where not given.

    ``effort`` [N m or N]: the largest |tau|; ``velocity`` [rad/s or m/s]: the largest |qd|;
    ``acceleration`` [rad/s^2 or m/s^2]: the largest |qdd|; ``lower``, ``upper`` [rad or m]:
    the range of q. Values are expressions over the robot's parameters, like every field.
    """

    effort: sp.Expr | None = None
    velocity: sp.Expr | None = None
    lower: sp.Expr | None = None
    upper: sp.Expr | None = None
    acceleration: sp.Expr | None = None


def limit_value(robot, i: int, key: str) -> float | None:
    """Joint ``i``'s (0-based: 0 is joint 1) limit ``key``, a :class:`Limits` field ("effort" [N m or N],
    "velocity", "acceleration", "lower", "upper", in the joint's units), at the robot's parameter
    values; None where the robot gives none."""
    limits = robot.links[i].limits
    value = None if limits is None else getattr(limits, key)
    return None if value is None else float(robot.evaluate(value))


@dataclass(frozen=True)
class Payload:
    """A rigid body fixed to the tool frame {T} (a tool, a grasped object).

    ``mass`` [kg]; ``com`` [m], its centre of mass in {T}; ``inertia`` [kg m^2] about that centre
    of mass, {T} axes (tensor entries, URDF sign convention). Without a tool frame, {T} is {n}.
    """

    mass: sp.Expr
    com: tuple = (sp.Integer(0),) * 3
    inertia: sp.ImmutableMatrix = sp.ImmutableMatrix.zeros(3, 3)


@dataclass(frozen=True)
class Tool:
    """Fixed frame {T} after the last joint, as a modified-DH row (a, alpha, d, theta)."""

    a: sp.Expr = sp.Integer(0)
    alpha: sp.Expr = sp.Integer(0)
    d: sp.Expr = sp.Integer(0)
    theta: sp.Expr = sp.Integer(0)


FREE_FLOATING = "free_floating"
FIXED = "fixed"
BASE_TYPES = (FREE_FLOATING, FIXED)


@dataclass(frozen=True)
class Mount:
    """Where a fixed base stands: the pose of the arm's frame {0} in the world frame {W}.

    ``xyz`` [m], the origin of {0} in {W}; ``rpy`` [rad], its rotation Rz(yaw) Ry(pitch) Rx(roll)
    as in URDF. Robot file: ``base: {type: fixed, mount: {xyz: [...], rpy: [...]}}``. With a mount,
    poses, the Jacobian and ``f_ext`` are in world axes, and ``Robot.gravity`` is given in world
    axes (the recursion uses it in {0}: ``Chain.gravity`` = R(W,0)^T g).
    """

    xyz: tuple = (sp.Integer(0),) * 3
    rpy: tuple = (sp.Integer(0),) * 3


def rpy_matrix(rpy) -> sp.Matrix:
    """Rz(yaw) Ry(pitch) Rx(roll) (URDF's fixed-axis roll, pitch, yaw [rad]) as a sympy matrix."""
    roll, pitch, yaw = (as_expr(a) for a in rpy)
    return sp.rot_axis3(yaw).T * sp.rot_axis2(pitch).T * sp.rot_axis1(roll).T  # sympy's rot_axis are passive


@dataclass(frozen=True)
class Base:
    """A free-floating base (a spacecraft) carrying the arm; ``Robot.base`` is None for a fixed base.

    ``mass`` [kg] of the spacecraft body (everything rigid with frame {0});
    ``com`` [m], its centre of mass in the spacecraft's body frame {B};
    ``inertia`` [kg m^2] about that centre of mass, axes of {B} (tensor entries, URDF sign convention);
    ``mount_xyz`` [m], ``mount_rpy`` [rad]: the pose of the arm's frame {0} in {B}, rotation
    Rz(yaw) Ry(pitch) Rx(roll) as in URDF; ``linear_momentum`` [N s] and ``angular_momentum``
    [N m s]: the system's initial momentum (default zero), inertial axes, the angular one about
    the system's centre of mass. Used by :mod:`spacedyn.floating`.
    """

    type: str
    mass: sp.Expr
    com: tuple
    inertia: sp.ImmutableMatrix
    mount_xyz: tuple = (sp.Integer(0),) * 3
    mount_rpy: tuple = (sp.Integer(0),) * 3
    linear_momentum: tuple = (sp.Integer(0),) * 3
    angular_momentum: tuple = (sp.Integer(0),) * 3
