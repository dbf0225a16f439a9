"""What an arm's scene is made of: colours, sizes and the camera's field of view, and the geometry
of the drawing (lengths in m): the turn that puts gravity down the screen, the cylinder onto a link
segment, the spacecraft box of a free-floating robot, the common axis of a planar arm, the floor grid."""

from __future__ import annotations

import numpy as np

from spacedyn.algorithms.kinematics import frame_poses

#: the colours of the scene's parts (0xRRGGBB)
COLORS = {"body": 0x9aa3ad, "revolute": 0xf28e2b, "prismatic": 0x59a14f, "com": 0x333333,
          "payload": 0xd4a017, "base": 0x555b66, "spacecraft": 0x3b5b92,
          "floor": 0x8a929c}
HEIGHT, MIN_HEIGHT, MIN_WIDTH = 480, 450, 600  # the view's box in a notebook [px]
FOV = 75.0  # meshcat's vertical field of view [deg]
ASPECT = 4 / 3  # the narrowest view fit() plans for (width / height)
MARGIN = 1.08  # room around the arm in the view
PAD = 0.07  # the joints' size around the frame origins, in units of the arm's size (ArmView.scale)
LOOP = 1_000_000  # repetitions of a looping animation (meshcat 0.3.2 has no endless option)
FLOOR_GRAVITY = 0.01  # [m/s^2] below this (zero g, orbit) no floor is drawn
SPACECRAFT = "spacecraft"  # the node of the spacecraft body {B} (its transform is T(I,B)), below a view's root


def rotation_to_down(gravity) -> np.ndarray:
    """4x4 rotation R with R @ g_hat = -z (the shortest rotation); identity under zero gravity."""
    g = np.asarray(gravity, dtype=float)
    out = np.eye(4)
    norm = np.linalg.norm(g)
    if norm < 1e-12:
        return out
    a, b = g / norm, np.array([0.0, 0.0, -1.0])
    v, c = np.cross(a, b), float(a @ b)
    if c < -1 + 1e-12:  # gravity along +z: turn half a revolution about x
        out[:3, :3] = np.diag([1.0, -1.0, -1.0])
        return out
    vx = np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])
    out[:3, :3] = np.eye(3) + vx + vx @ vx / (1 + c)
    return out


def segment_transform(p0, p1, tiny=1e-9) -> np.ndarray:
    """Transform that maps a unit-height cylinder along y (meshcat's) onto the segment p0 -> p1."""
    p0, p1 = np.asarray(p0, dtype=float), np.asarray(p1, dtype=float)
    delta = p1 - p0
    length = float(np.linalg.norm(delta))
    out = np.eye(4)
    out[:3, 3] = (p0 + p1) / 2
    if length < tiny:
        out[:3, :3] *= tiny  # coincident origins: nothing to draw (a zero scale would not decompose)
        return out
    y = delta / length
    helper = np.array([1.0, 0, 0]) if abs(y[0]) < 0.9 else np.array([0, 0, 1.0])
    x = np.cross(y, helper)
    x /= np.linalg.norm(x)
    z = np.cross(x, y)
    out[:3, 0], out[:3, 1], out[:3, 2] = x, y * length, z
    return out


Y_TO_Z = np.array([[1.0, 0, 0, 0], [0, 0, -1, 0], [0, 1, 0, 0], [0, 0, 0, 1]])  # meshcat's y axis onto z


def spacecraft_box(robot):
    """The box drawn for the spacecraft body of a free-floating ``robot``: (edges (3,) [m], 4x4 pose of
    the box centre in {B}), and where the size comes from (``"parameters Lx, Ly, Lz"`` or
    ``"equivalent uniform box"``). See the module docstring."""
    from spacedyn.algorithms.floating_base import base_data

    base = base_data(robot)
    names = ("Lx", "Ly", "Lz")
    if all(name in robot.parameters for name in names):
        edges = np.array([float(robot.parameters[name]) for name in names])
        if np.all(np.isfinite(edges)) and np.all(edges > 0):
            return edges, np.eye(4), "parameters Lx, Ly, Lz"
    mass = float(base.mass)
    inertia = np.array(base.inertia, dtype=float)
    pose = translation(*[float(c) for c in base.com])
    off = inertia - np.diag(np.diag(inertia))
    if np.abs(off).max() <= 1e-12 * max(np.trace(inertia), 1e-300):
        moments, axes = np.diag(inertia).copy(), np.eye(3)
    else:
        moments, axes = np.linalg.eigh(inertia)
        order = np.argmax(np.abs(axes), axis=0)  # keep the box's edges near the axes of {B} they follow
        if sorted(order) == [0, 1, 2]:
            moments, axes = moments[np.argsort(order)], axes[:, np.argsort(order)]
        axes = axes * np.where(np.diag(axes) < 0, -1.0, 1.0)
        if np.linalg.det(axes) < 0:
            axes[:, 2] = -axes[:, 2]
    pose[:3, :3] = axes
    squares = 6.0 * (moments.sum() - 2 * moments) / mass if mass > 0 else np.zeros(3)
    edges = np.sqrt(np.clip(squares, 0.0, None))
    floor = 0.05 * max(float(edges.max()), 1e-3)  # a flat or degenerate inertia still gets a visible slab
    return np.maximum(edges, floor), pose, "equivalent uniform box"


def planar_axis(poses, links, tol=1e-6):
    """The common joint axis (unit 3-vector in {0}) of a planar arm: every revolute axis parallel to it and
    every prismatic axis at right angles to it, from the frame poses at q = 0 ({0}, ..., {n}, {T}). None
    for any other arm (or one without a revolute joint)."""
    axes = [np.asarray(T[:3, 2], dtype=float) for T in poses[1:len(links) + 1]]
    revolute = [a for a, link in zip(axes, links) if link.revolute]
    if not revolute:
        return None
    common = revolute[0] / np.linalg.norm(revolute[0])
    for a, link in zip(axes, links):
        if (link.revolute and np.linalg.norm(np.cross(a, common)) > tol) or \
                (not link.revolute and abs(float(a @ common)) > tol):
            return None
    return common


def floor_grid(size, cells=12, pieces=12) -> np.ndarray:
    """(3, k) end points of the floor's line segments [m]: a square grid 3 ``size`` wide in the x-y plane,
    centred on the origin, ``cells`` cells a side; each line cut into ``pieces`` segments (a long line
    crossing the camera's plane is dropped by some renderers)."""
    ticks = np.linspace(-1.5 * size, 1.5 * size, cells + 1)
    cuts = np.linspace(-1.5 * size, 1.5 * size, pieces + 1)
    segments = []
    for t in ticks:
        for a, b in zip(cuts[:-1], cuts[1:]):
            segments += [(a, t, 0.0), (b, t, 0.0), (t, a, 0.0), (t, b, 0.0)]
    return np.array(segments, dtype=np.float32).T


def poses_in_base(robot, q) -> list:
    """T(0,i) of frames {0}, ..., {n}, {T} in the base frame {0} (frame_poses gives a mounted arm's in the
    world; the scene places {0} itself, with ``_frame0``)."""
    poses = frame_poses(robot, q)
    base = np.linalg.inv(poses[0])
    return [base @ T for T in poses]


def translation(x, y, z) -> np.ndarray:
    """The 4x4 homogeneous transform of a pure translation by (x, y, z) [m]."""
    out = np.eye(4)
    out[:3, 3] = (x, y, z)
    return out


def scale_of(matrix) -> list:
    """The scale factors along the three axes of a 4x4 transform: the lengths of its first three columns."""
    return [float(np.linalg.norm(matrix[:3, k])) for k in range(3)]
