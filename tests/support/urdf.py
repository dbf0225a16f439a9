"""Shared by the URDF tests: Pinocchio's model of a URDF, quantities at a state, random URDF chains."""

from __future__ import annotations

import importlib.metadata

import numpy as np
import pinocchio as pin

import spacedyn as sd
from spacedyn.applications.urdf.frames import rpy_matrix

#: example-robot-data (test extra) ships its URDFs as data files, without a Python module
ROBOTS = importlib.metadata.distribution("example-robot-data").locate_file(
    "cmeel.prefix/share/example-robot-data/robots")


def pinocchio_chain(text: str, robot, tip: str):
    """Pinocchio's model of the URDF ``text`` (``buildModelFromXML``, fixed root), joints off the robot's
    chain locked at their neutral value, with the robot's gravity; and the frame id of ``tip``."""
    model = pin.buildModelFromXML(text)
    names = [link.joint_name for link in robot.links]
    lock = [model.getJointId(n) for n in list(model.names)[1:] if n not in names]
    if lock:
        model = pin.buildReducedModel(model, lock, pin.neutral(model))
    assert list(model.names)[1:] == names
    model.gravity.linear = np.array([float(robot.evaluate(g)) for g in robot.gravity])
    return model, model.getFrameId(tip)


def pinocchio_quantities(model, frame, q, qd, qdd) -> dict:
    """tau, M, G, the pose of ``frame`` and its world-aligned Jacobian, from Pinocchio; ``q`` are joint
    values (a continuous joint's (cos, sin) are made by pin.integrate from the neutral configuration)."""
    data = model.createData()
    qp = pin.integrate(model, pin.neutral(model), np.asarray(q, dtype=float))
    M = pin.crba(model, data, qp)
    pin.framesForwardKinematics(model, data, qp)
    return {"tau": pin.rnea(model, data, qp, qd, qdd).copy(), "M": np.triu(M) + np.triu(M, 1).T,
            "G": pin.computeGeneralizedGravity(model, data, qp).copy(), "T": data.oMf[frame].homogeneous.copy(),
            "J": pin.computeFrameJacobian(model, data, qp, frame, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED).copy()}


def spacedyn_quantities(robot, q, qd, qdd) -> dict:
    """The same quantities from spacedyn (tau without joint friction, which rnea leaves out)."""
    return {"tau": sd.inverse_dynamics(robot, q, qd, qdd) - sd.friction_torques(robot, qd),
            "M": sd.mass_matrix(robot, q), "G": sd.gravity_torques(robot, q),
            "T": sd.forward_kinematics(robot, q), "J": sd.jacobian(robot, q)}


def assert_same(ours: dict, reference: dict, rtol=1e-9, what=""):
    for key, expected in reference.items():
        got = np.asarray(ours[key], dtype=float).reshape(np.shape(expected))
        scale = max(1.0, float(np.abs(expected).max()))
        error = float(np.abs(got - expected).max())
        assert error <= rtol * scale, f"{what} {key}: differs by {error:.3g} (scale {scale:.3g})\n{got}\n{expected}"


def states(robot, rng, count=3):
    n = robot.dof
    for _ in range(count):
        yield rng.uniform(-2, 2, n), rng.uniform(-2, 2, n), rng.uniform(-3, 3, n)


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in values)


def _random_inertia(rng) -> np.ndarray:
    a = rng.normal(size=(3, 3))
    rotation, _ = np.linalg.qr(a)
    moments = rng.uniform(0.05, 0.1, 3)  # any three in [0.05, 0.1] keep the triangle inequality
    return rotation @ np.diag(moments) @ rotation.T


def random_urdf_chain(rng, n: int, case: str = "mixed") -> str:
    """A URDF of ``n`` moving joints with random origins and axes (some parallel to, intersecting or
    opposite to the one before, some along -z), fixed joints between some of them, a tool link, and
    full inertias with their own inertial origin and rpy."""
    lines = ['<?xml version="1.0"?>', '<robot name="random_chain">', '<link name="base"/>']
    parent = "base"
    previous_axis = np.array([0.0, 0.0, 1.0])
    for i in range(1, n + 1):
        kind = rng.choice(["revolute", "continuous", "prismatic"], p=[0.5, 0.25, 0.25])
        pick = rng.choice(["parallel", "opposite", "minus_z", "intersect", "skew", "same"]) if case == "mixed" else case
        if i > 1 and pick not in ("same", "intersect") and rng.uniform() < 0.5:
            # a fixed link between the two joints, with a mass of its own
            mid, fixed_rpy = f"fixed{i}", rng.uniform(-3, 3, 3)
            lines.append(_link(rng, mid))
            lines.append(f'<joint name="f{i}" type="fixed"><parent link="{parent}"/><child link="{mid}"/>'
                         f'<origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" rpy="{_fmt(fixed_rpy)}"/></joint>')
            parent, previous_axis = mid, rpy_matrix(fixed_rpy).T @ previous_axis
        xyz = rng.uniform(-0.3, 0.3, 3)
        rpy = rng.uniform(-np.pi, np.pi, 3)
        axis = rng.normal(size=3)
        if pick == "minus_z":
            axis = np.array([0.0, 0.0, -1.0])
        elif pick in ("parallel", "opposite", "same"):
            # the previous axis, in this joint's frame
            axis = rpy_matrix(rpy).T @ previous_axis * (-1 if pick == "opposite" else 1)
            if pick == "same":
                xyz = previous_axis * rng.uniform(-0.3, 0.3)
        elif pick == "intersect":
            xyz = previous_axis * rng.uniform(-0.3, 0.3)
        axis = axis / np.linalg.norm(axis)
        child = f"l{i}"
        lines.append(_link(rng, child))
        limit = (f'<limit effort="{float(rng.uniform(1, 100))!r}" velocity="{float(rng.uniform(0.5, 3))!r}" lower="-2.5" '
                 'upper="2.5"/>') if kind != "continuous" else ""
        lines.append(f'<joint name="j{i}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                     f'<origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/><axis xyz="{_fmt(axis)}"/>{limit}</joint>')
        parent, previous_axis = child, axis
    lines.append('<link name="tip"/>')
    lines.append(f'<joint name="tip_joint" type="fixed"><parent link="{parent}"/><child link="tip"/>'
                 f'<origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" rpy="{_fmt(rng.uniform(-3, 3, 3))}"/></joint>')
    lines.append("</robot>")
    return "\n".join(lines)


def _link(rng, name: str) -> str:
    inertia = _random_inertia(rng)
    return (f'<link name="{name}"><inertial><origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" '
            f'rpy="{_fmt(rng.uniform(-3, 3, 3))}"/><mass value="{float(rng.uniform(0.2, 5))!r}"/>'
            f'<inertia ixx="{float(inertia[0, 0])!r}" ixy="{float(inertia[0, 1])!r}" ixz="{float(inertia[0, 2])!r}" '
            f'iyy="{float(inertia[1, 1])!r}" iyz="{float(inertia[1, 2])!r}" izz="{float(inertia[2, 2])!r}"/></inertial></link>')


_AXES = [np.array(v, dtype=float) for v in ((1, 0, 0), (-1, 0, 0), (0, 1, 0), (0, -1, 0), (0, 0, 1), (0, 0, -1))]


def random_serial_urdf(rng, n: int) -> tuple:
    """(text, tip): a random serial URDF of ``n`` revolute or prismatic joints (axes +-x, +-y, +-z or any
    unit vector, some antiparallel or parallel to the one before, some on the same line), origins with
    random, zero or quarter-turn rpy and xyz, full random inertials, and a tip link: the child of the last
    joint or a link behind a fixed joint."""
    lines = ['<?xml version="1.0"?>', '<robot name="random_serial">', '<link name="base"/>']
    parent, previous = "base", np.array([0.0, 0.0, 1.0])
    for i in range(1, n + 1):
        kind = str(rng.choice(["revolute", "prismatic", "continuous"], p=[0.45, 0.4, 0.15]))
        rpy = [rng.uniform(-np.pi, np.pi, 3), np.zeros(3), rng.integers(-2, 3, 3) * np.pi / 2][int(rng.integers(3))]
        xyz = [rng.uniform(-0.3, 0.3, 3), np.zeros(3)][int(rng.uniform() < 0.2)]
        pick = str(rng.choice(["basis", "random", "antiparallel", "parallel"]))
        if pick == "basis":
            axis = _AXES[int(rng.integers(6))]
        elif pick == "random":
            axis = rng.normal(size=3)
        else:  # the previous axis, in this joint's frame
            axis = rpy_matrix(rpy).T @ previous * (-1 if pick == "antiparallel" else 1)
            if rng.uniform() < 0.3:
                xyz = rpy_matrix(np.zeros(3)) @ previous * rng.uniform(-0.3, 0.3)  # on the same line
        axis = axis / np.linalg.norm(axis)
        child = f"l{i}"
        lines.append(_link(rng, child))
        limit = "" if kind == "continuous" else \
            f'<limit effort="{float(rng.uniform(1, 100))!r}" velocity="{float(rng.uniform(0.5, 3))!r}" lower="-2.5" upper="2.5"/>'
        lines.append(f'<joint name="j{i}" type="{kind}"><parent link="{parent}"/><child link="{child}"/>'
                     f'<origin xyz="{_fmt(xyz)}" rpy="{_fmt(rpy)}"/><axis xyz="{_fmt(axis)}"/>{limit}</joint>')
        parent, previous = child, axis
    if rng.uniform() < 0.3:
        return "\n".join(lines + ["</robot>"]), parent
    rpy = [rng.uniform(-3, 3, 3), np.zeros(3), rng.integers(-2, 3, 3) * np.pi / 2][int(rng.integers(3))]
    lines.append('<link name="tip"/>')
    lines.append(f'<joint name="tip_joint" type="fixed"><parent link="{parent}"/><child link="tip"/>'
                 f'<origin xyz="{_fmt(rng.uniform(-0.2, 0.2, 3))}" rpy="{_fmt(rpy)}"/></joint>')
    return "\n".join(lines + ["</robot>"]), "tip"


def without_extension(text: str) -> str:
    """The URDF ``text`` without its ``<spacedyn>`` element: what a URDF reader that ignores it sees."""
    start = text.index("<spacedyn ")
    end = text.index("</spacedyn>", start) + len("</spacedyn>")
    return text[:start] + text[end:]


def mujoco_mass_matrix(model, data) -> np.ndarray:
    """MuJoCo's full joint-space mass matrix (after mj_inverse or mj_forward), for MuJoCo 3 and 4."""
    import mujoco

    M = np.zeros((model.nv, model.nv))
    if hasattr(data, "qM"):  # MuJoCo 3: mj_fullM(m, dst, qM)
        mujoco.mj_fullM(model, M, data.qM)
    else:                    # MuJoCo 4: mj_fullM(m, d, dst)
        mujoco.mj_fullM(model, data, M)
    return M
