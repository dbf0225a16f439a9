"""Rigid transforms for URDF import and export: roll-pitch-yaw, DH rows, common normals.

Every pose is a 4x4 numpy array. URDF's ``rpy`` is the rotation Rz(yaw) Ry(pitch) Rx(roll) (fixed
axes x, y, z in that order); modified DH (Craig) is T(i-1,i) = Rx(alpha) Tx(a) Rz(theta) Tz(d).
"""

from __future__ import annotations

import math

import numpy as np

from spacedyn.core.errors import RobotFileError

#: two joint axes closer to parallel than this (|sin| of their angle) are taken as parallel: exact
#: modified DH for axes 1e-6 rad from parallel would put their common normal a million times their
#: distance away (d of 1e5 m, ill-conditioned), which is what URDF angles rounded to a few decimals
#: (1.5708 for pi/2) give. Below this, the angle is dropped and :func:`spacedyn.from_urdf` warns with
#: the size of the change. Two axes nearer than TOUCHING [m] are taken as intersecting.
PARALLEL, TOUCHING = 1e-5, 1e-12
#: an angle between axes below this is round-off of parallel axes: nothing to warn about
ROUND_OFF = 1e-13


def rot_x(angle: float) -> np.ndarray:
    """The 3x3 rotation about x by ``angle`` [rad] (active, right-handed)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_y(angle: float) -> np.ndarray:
    """The 3x3 rotation about y by ``angle`` [rad] (active, right-handed)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])


def rot_z(angle: float) -> np.ndarray:
    """The 3x3 rotation about z by ``angle`` [rad] (active, right-handed)."""
    c, s = math.cos(angle), math.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def pose(rotation=None, origin=None) -> np.ndarray:
    """The 4x4 transform of a rotation (3x3, identity if None) and an origin (3, zero if None)."""
    out = np.eye(4)
    if rotation is not None:
        out[:3, :3] = rotation
    if origin is not None:
        out[:3, 3] = origin
    return out


def rpy_matrix(rpy) -> np.ndarray:
    """Rz(yaw) Ry(pitch) Rx(roll) for URDF's ``rpy = (roll, pitch, yaw)`` [rad]."""
    roll, pitch, yaw = rpy
    return rot_z(yaw) @ rot_y(pitch) @ rot_x(roll)


def matrix_rpy(rotation) -> tuple:
    """(roll, pitch, yaw) [rad] with Rz(yaw) Ry(pitch) Rx(roll) = ``rotation``; at pitch = +-pi/2 (gimbal
    lock) yaw is 0 and roll takes the whole turn about the common axis."""
    r = np.asarray(rotation, dtype=float)
    pitch = math.atan2(-r[2, 0], math.hypot(r[0, 0], r[1, 0]))
    if math.hypot(r[0, 0], r[1, 0]) > 1e-12:
        roll = math.atan2(r[2, 1], r[2, 2])
        yaw = math.atan2(r[1, 0], r[0, 0])
    else:
        yaw = 0.0
        roll = math.atan2(-r[1, 2], r[1, 1])
        pitch = math.copysign(math.pi / 2, -r[2, 0])
    return roll, pitch, yaw


def dh_matrix(a: float, alpha: float, theta: float, d: float) -> np.ndarray:
    """Rx(alpha) Tx(a) Rz(theta) Tz(d), the modified-DH transform T(i-1,i)."""
    return dh_matrix_cs(a, math.cos(alpha), math.sin(alpha), math.cos(theta), math.sin(theta), d)


def dh_matrix_cs(a, ca, sa, ct, st, d) -> np.ndarray:
    """:func:`dh_matrix` from the cosines and sines (exact zeros stay zeros: alpha = pi/2 of a file)."""
    return np.array([[ct, -st, 0.0, a],
                     [st * ca, ct * ca, -sa, -sa * d],
                     [st * sa, ct * sa, ca, ca * d],
                     [0.0, 0.0, 0.0, 1.0]], dtype=float)


def dh_row(transform) -> tuple:
    """(a, alpha, theta, d) of a transform of the form Rx(alpha) Tx(a) Rz(theta) Tz(d), and the largest
    deviation of ``transform`` from that form (0 up to round-off when it is one)."""
    t = np.asarray(transform, dtype=float)
    alpha = math.atan2(-t[1, 2], t[2, 2])
    theta = math.atan2(-t[0, 1], t[0, 0])
    a = t[0, 3]
    d = -math.sin(alpha) * t[1, 3] + math.cos(alpha) * t[2, 3]
    residual = float(np.abs(dh_matrix(a, alpha, theta, d) - t).max())
    return a, alpha, theta, d, residual


def perpendicular(z: np.ndarray, hint=None) -> np.ndarray:
    """A unit vector perpendicular to the unit vector ``z``: ``hint`` made perpendicular when it can be,
    else the world x (or y) axis made perpendicular."""
    for candidate in ([] if hint is None else [hint]) + [np.array([1.0, 0.0, 0.0]), np.array([0.0, 1.0, 0.0])]:
        v = np.asarray(candidate, dtype=float) - np.dot(candidate, z) * z
        if np.linalg.norm(v) > 1e-6:
            return v / np.linalg.norm(v)
    raise AssertionError("unreachable: x or y is perpendicular enough to any unit vector")


def dh_frames(axes, tool, parallel: float = PARALLEL) -> tuple:
    """The modified-DH frames {1} ... {n} (world poses at q = 0) of a chain of joint axes.

    ``axes``: per joint a point on its axis and the unit direction of positive motion, (p, z), in the
    world frame at q = 0; ``tool``: the tool pose, whose z axis plays the role of axis n+1. Frame {i}
    has z_i along axis i (so the joint variable keeps the URDF's sign and zero: no ``direction`` flag is
    needed) and x_i along the common normal from axis i to axis i+1, from i towards i+1, its origin at
    the foot of that normal on axis i (Craig). Two parallel axes have no single common normal: the
    origin is then where x(i-1) meets axis i (d(i) = 0) and x_i is the normal from it to axis i+1; two
    coincident axes also keep x_i = x(i-1) (theta(i) = 0); intersecting axes give a(i) = 0 with x_i
    along z_i x z(i+1). Every choice is exact: the rows give the URDF's kinematics to round-off, except
    for axes less than ``parallel`` (|sin| of the angle) but more than round-off from parallel, taken as
    parallel. Returns ``(frames, near)``, ``near`` the list of (i, |sin|) of such pairs (i from 0: axes
    i+1 and i+2, the last being the tool's z axis).
    """
    lines = list(axes) + [(tool[:3, 3], tool[:3, 2])]
    frames = []
    hit = lines[0][0]  # where x(i-1) meets axis i; for axis 1, its URDF joint origin
    x_prev = None
    near = []
    for k, ((p, z), (p_next, z_next)) in enumerate(zip(lines[:-1], lines[1:])):
        c = np.cross(z, z_next)
        s = np.linalg.norm(c)
        if ROUND_OFF < s < parallel:
            near.append((k, float(s)))
        if s < parallel:
            origin = hit
            w = p_next - origin
            perp = w - np.dot(w, z) * z
            x = perp / np.linalg.norm(perp) if np.linalg.norm(perp) > TOUCHING else perpendicular(z, x_prev)
            hit_next = origin + np.dot(w, x) * x  # on axis i+1 (parallel to axis i)
        else:
            w = p_next - p
            origin = p + np.dot(np.cross(w, z_next), c) / s ** 2 * z
            hit_next = p_next + np.dot(np.cross(w, z), c) / s ** 2 * z_next
            gap = hit_next - origin
            x = gap / np.linalg.norm(gap) if np.linalg.norm(gap) > TOUCHING else c / s
        x = x - np.dot(x, z) * z
        x = x / np.linalg.norm(x)
        frames.append(pose(np.column_stack([x, np.cross(z, x), z]), origin))
        hit, x_prev = hit_next, x
    return frames, near


def joint_path(model, base: str, tip: str, field: str, below: str) -> list:
    """The joints of a URDF ``model`` from link ``base`` down to link ``tip``, in that order; a
    RobotFileError on ``field`` when ``tip`` is not below ``base`` (``below`` names the base in it)."""
    joints, link = [], tip
    while link != base:
        joint = model.parent_joint.get(link)
        if joint is None:
            raise RobotFileError(model.source, field, f"link {tip!r} is not below {below}")
        joints.append(joint)
        link = joint.parent
    return joints[::-1]
