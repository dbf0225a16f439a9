"""To URDF: every shipped robot and random chains, exported, give spacedyn's dynamics in Pinocchio's URDF
parser and in MuJoCo, and read back by from_urdf."""

from __future__ import annotations

import warnings
from dataclasses import replace

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from support.urdf import (assert_same, pinocchio_chain, pinocchio_quantities, spacedyn_quantities, states,
                          mujoco_mass_matrix, without_extension)

import spacedyn as sd
from spacedyn.cli import main

pytestmark = pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")


def _load(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(name)


def random_robot(rng, n: int):
    """A random modified-DH robot: revolute and prismatic joints, full inertias, friction, limits, a tool,
    a payload and a mounted fixed base."""
    joints = []
    for i in range(n):
        a = rng.normal(size=(3, 3))
        rotation, _ = np.linalg.qr(a)
        inertia = rotation @ np.diag(rng.uniform(0.05, 0.1, 3)) @ rotation.T
        joint = {"type": str(rng.choice(["revolute", "prismatic"], p=[0.7, 0.3])),
                 "a": float(rng.uniform(-0.4, 0.4)), "alpha": str(rng.choice(["0", "pi/2", "-pi/2"]))
                 if rng.uniform() < 0.5 else float(rng.uniform(-3, 3)),
                 "d": float(rng.uniform(-0.3, 0.3)), "theta": float(rng.uniform(-3, 3)),
                 "mass": float(rng.uniform(0.5, 4)), "com": [float(c) for c in rng.uniform(-0.2, 0.2, 3)],
                 "inertia": {"xx": float(inertia[0, 0]), "yy": float(inertia[1, 1]), "zz": float(inertia[2, 2]),
                             "xy": float(inertia[0, 1]), "xz": float(inertia[0, 2]), "yz": float(inertia[1, 2])},
                 "friction": {"viscous": float(rng.uniform(0, 0.5)), "coulomb": 0.0},
                 "limits": {"effort": float(rng.uniform(10, 100)), "velocity": 2.0, "lower": -2.5, "upper": 2.5}}
        joints.append(joint)
    return sd.load_robot({
        "name": "random_arm", "gravity": [float(g) for g in rng.normal(size=3) * 4],
        "joints": joints,
        "tool": {"a": 0.1, "alpha": float(rng.uniform(-3, 3)), "d": 0.05, "theta": float(rng.uniform(-3, 3))},
        "payload": {"mass": 0.7, "com": [0.01, 0.02, 0.03], "inertia": {"xx": 0.002, "yy": 0.003, "zz": 0.004}},
        "base": {"type": "fixed", "mount": {"xyz": [float(c) for c in rng.uniform(-1, 1, 3)],
                                            "rpy": [float(c) for c in rng.uniform(-3, 3, 3)]}},
    })


ROBOTS = sd.shipped_robots() + ["random3", "random6"]


def _robot(name):
    if name.startswith("random"):
        return random_robot(np.random.default_rng(len(name) + int(name[-1])), int(name[-1]))
    return _load(name)


def _mount_B0(robot) -> np.ndarray:
    """T(B,0) of a free-floating robot (identity for a fixed base: Pinocchio's world is then spacedyn's)."""
    if robot.base is None:
        return np.eye(4)
    from spacedyn.floating import base_data

    base = base_data(robot)
    out = np.eye(4)
    out[:3, :3], out[:3, 3] = np.array(base.rotation, dtype=float), np.array(base.mount, dtype=float)
    return out


def _in_parent_world(robot, quantities: dict) -> dict:
    """spacedyn's T and J moved into the frame of the URDF's root (the spacecraft for a free-floating robot)."""
    mount = _mount_B0(robot)
    out = dict(quantities)
    out["T"] = mount @ quantities["T"]
    J = np.asarray(quantities["J"])
    out["J"] = np.vstack([mount[:3, :3] @ J[:3], mount[:3, :3] @ J[3:]])
    return out


@pytest.mark.parametrize("name", ROBOTS)
def test_export_loads_in_pinocchio_with_the_same_dynamics(name):
    robot = _robot(name)
    text = sd.to_urdf(robot)
    model, frame = pinocchio_chain(text, replace(robot, links=tuple(
        replace(link, joint_name=link.joint_name or f"joint{i}") for i, link in enumerate(robot.links, start=1))),
        "tool")
    rng = np.random.default_rng(7)
    for q, qd, qdd in states(robot, rng, 2):
        ours = _in_parent_world(robot, spacedyn_quantities(robot, q, qd, qdd))
        assert_same(ours, pinocchio_quantities(model, frame, q, qd, qdd), what=name)
    # every body is there: the masses of the links, the payload and the spacecraft
    base_mass = 0.0 if robot.base is None else float(robot.evaluate(robot.base.mass))
    assert sum(inertia.mass for inertia in model.inertias) == pytest.approx(robot.total_mass + base_mass, rel=1e-12)


@pytest.mark.parametrize("name", ROBOTS)
def test_export_loads_in_mujoco_with_the_same_dynamics(name):
    robot = _robot(name)
    model = mujoco.MjModel.from_xml_string(sd.to_urdf(robot))  # the PUMA's link 1 too: to_urdf says how
    assert model.nv == robot.dof and not model.dof_armature.any() and not model.dof_damping.any() \
        or robot.name == "random_arm"
    model.dof_damping[:] = 0.0      # MuJoCo's passive damping is spacedyn's viscous friction: compare without
    model.dof_frictionloss[:] = 0.0
    model.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT  # joint limits are not forces here
    gravity = np.array([float(robot.evaluate(g)) for g in robot.gravity])
    model.opt.gravity[:] = _mount_B0(robot)[:3, :3] @ gravity if robot.base is not None else gravity
    data = mujoco.MjData(model)
    rng = np.random.default_rng(11)
    for q, qd, qdd in states(robot, rng, 2):
        data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(model, data)
        M = mujoco_mass_matrix(model, data)
        ours = spacedyn_quantities(robot, q, qd, qdd)
        assert_same({"tau": ours["tau"], "M": ours["M"]}, {"tau": data.qfrc_inverse.copy(), "M": M}, rtol=1e-9,
                    what=name)


@pytest.mark.parametrize("name", ROBOTS)
def test_the_links_alone_read_back_keep_the_dynamics(name):
    """A URDF reader that ignores <spacedyn> (here from_urdf on the file without it) sees the same dynamics
    in the URDF's links: tool frame on the link ``tool``, payload on the link ``payload``."""
    robot = _robot(name)
    text = without_extension(sd.to_urdf(robot))
    back = sd.from_urdf(text, tip_link="tool", gravity=[float(robot.evaluate(g)) for g in robot.gravity])
    assert back.dof == robot.dof and back.joint_types == robot.joint_types
    rng = np.random.default_rng(13)
    for q, qd, qdd in states(robot, rng, 2):
        ours = spacedyn_quantities(robot, q, qd, qdd)
        if robot.base is not None:  # the URDF's world is the spacecraft's frame {B}
            ours = _in_parent_world(robot, ours)
        assert_same(spacedyn_quantities(back, q, qd, qdd), ours, what=name)
        assert np.allclose(sd.friction_torques(back, qd), sd.friction_torques(robot, qd), rtol=1e-12, atol=0)
    for mine, theirs in zip(robot.links, back.links):
        for key in ("effort", "velocity", "lower", "upper"):
            a = None if mine.limits is None else getattr(mine.limits, key)
            b = None if theirs.limits is None else getattr(theirs.limits, key)
            assert (a is None) == (b is None) and (a is None or float(robot.evaluate(a)) == float(back.evaluate(b)))


def test_exported_urdf_is_plain_and_named(tmp_path):
    robot = _load("panda")
    path = tmp_path / "panda.urdf"
    text = sd.to_urdf(robot, path)
    assert path.read_text() == text
    assert "<mesh" not in text and "package://" not in text
    assert text.count("<joint ") == robot.dof + 1 and '<link name="tool"' in text
    assert '<link name="base_link"' in text
    floating = sd.to_urdf(_load("canadarm2_on_spacecraft"))
    assert floating.index('<link name="spacecraft"') < floating.index("<joint ")


def test_export_urdf_command(tmp_path, capsys):
    out = tmp_path / "arm.urdf"
    assert main(["export-urdf", "puma560", "-o", str(out)]) == 0
    assert pin.buildModelFromUrdf(str(out)).nv == 6
    assert main(["export-urdf", "no_such_robot", "-o", str(tmp_path / "x.urdf")]) == 1
    assert "no such file" in capsys.readouterr().err and not (tmp_path / "x.urdf").exists()


def test_a_free_floating_robot_exports_its_spacecraft_as_the_root():
    """Pinocchio with a free-flyer root on the exported URDF: the same kinetic energy as spacedyn's
    free-floating H for the same motion (pose of {B} and its local twist converted to spacedyn's base
    centre of mass and inertial axes)."""
    from spacedyn import floating as fl

    robot = _load("canadarm2_on_spacecraft")
    model = pin.buildModelFromXML(sd.to_urdf(robot), pin.JointModelFreeFlyer())
    data = model.createData()
    com = np.array(fl.base_data(robot).com, dtype=float)
    rng = np.random.default_rng(17)
    for _ in range(3):
        quaternion = rng.normal(size=4)
        quaternion /= np.linalg.norm(quaternion)
        origin, q = rng.normal(size=3), rng.uniform(-2, 2, robot.dof)
        v_local, w_local, qd = rng.normal(size=3), rng.normal(size=3), rng.uniform(-1, 1, robot.dof)
        q_pin = np.concatenate([origin, quaternion, q])
        v_pin = np.concatenate([v_local, w_local, qd])
        M = pin.crba(model, data, q_pin)
        M = np.triu(M) + np.triu(M, 1).T
        R = pin.Quaternion(quaternion[3], *quaternion[:3]).toRotationMatrix()
        pose = np.concatenate([origin + R @ com, quaternion])
        twist = np.concatenate([R @ (v_local + np.cross(w_local, com)), R @ w_local])
        ours = fl.floating_kinetic_energy(robot, pose, q, twist, qd)
        assert ours == pytest.approx(0.5 * v_pin @ M @ v_pin, rel=1e-9)
