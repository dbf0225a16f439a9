"""Modified-DH kinematics: link transforms T(i-1,i), the chain product, the Jacobian.

Frames follow Craig: T(i-1,i) = Rx(alpha(i-1)) Tx(a(i-1)) Rz(theta(i)) Tz(d(i)),
with the joint variable added to theta(i) (revolute) or d(i) (prismatic).
Lengths are in m, angles in rad; poses are 4x4 homogeneous transforms."""

from __future__ import annotations

from spacedyn.core import vec3
from spacedyn.core.scalars import pack, prepare
from spacedyn.model.chain import chain_frames, compose, homogeneous


def link_transforms(robot, q):
    """Every T(i-1,i) for i = 1..n, then T(n,T) for the tool (identity if none).

    ``q`` [rad or m] is one state (n,), a batch (N, n) or sympy values. Returns a
    list of n + 1 transforms, each 4x4 (or (N, 4, 4); sympy Matrix if symbolic).
    """
    mode, cols = prepare(robot, {"q": q})
    return [pack(mode, homogeneous(r, p)) for r, p in chain_frames(robot.chain(), cols["q"], mode)]


def frame_poses(robot, q):
    """Poses T(0,i) of frames {0}, {1}, ..., {n}, {T} in the base frame (n + 2 transforms); for a
    mounted fixed base (``robot.mount``) in the world frame, T(W,i), the first being the mount."""
    mode, cols = prepare(robot, {"q": q})
    chain = robot.chain()
    return [pack(mode, homogeneous(r, p)) for r, p in compose(chain_frames(chain, cols["q"], mode), chain.mount)]


def forward_kinematics(robot, q):
    """Tool pose T(0,T), 4x4, in the base frame {0}: the chain product T(0,1) T(1,2) ... T(n,T).

    ``q`` is one state (n,) [rad for revolute, m for prismatic], a batch (N, n)
    giving (N, 4, 4), or sympy values giving a sympy Matrix. With a mounted fixed base
    (``robot.mount``): T(W,T), in the world frame.
    """
    mode, cols = prepare(robot, {"q": q})
    chain = robot.chain()
    rotation, origin = compose(chain_frames(chain, cols["q"], mode), chain.mount)[-1]
    return pack(mode, homogeneous(rotation, origin))


def jacobian_columns(chain, q, mode):
    """Columns (linear, angular) of the tool-origin geometric Jacobian, base-frame (world, if mounted) axes."""
    poses = compose(chain_frames(chain, q, mode), chain.mount)
    tip = poses[-1][1]
    columns = []
    for link, (rotation, origin) in zip(chain.links, poses[1:]):
        axis = (rotation[0][2], rotation[1][2], rotation[2][2])
        if link.revolute:
            columns.append((vec3.cross(axis, vec3.sub(tip, origin)), axis))
        else:
            columns.append((axis, vec3.ZERO))
    return columns


def jacobian(robot, q):
    """Geometric Jacobian J (6 x n) of the tool origin, rows [linear; angular], base-frame axes.

    [v; omega] of the tool = J qd, with v [m/s] the velocity of the tool origin
    and omega [rad/s]. A batch q (N, n) gives (N, 6, n); sympy q a sympy Matrix. With a mounted
    fixed base (``robot.mount``) the axes are the world frame's.
    """
    mode, cols = prepare(robot, {"q": q})
    columns = jacobian_columns(robot.chain(), cols["q"], mode)
    rows = [[col[part][k] for col in columns] for part in (0, 1) for k in range(3)]
    return pack(mode, rows)
