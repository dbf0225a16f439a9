"""to_urdf then from_urdf gives back the same robot, field by field (the <spacedyn> element keeps what URDF
cannot say), other readers still load the file with the same dynamics, and an edit of the links or of the
element alone is a RobotFileError."""

from __future__ import annotations

import re
import warnings

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from applications.urdf.test_urdf_export import random_robot
from support.urdf import mujoco_mass_matrix, pinocchio_quantities, without_extension

import spacedyn as sd
from spacedyn import RobotFileError, RobotFileWarning
from spacedyn.algorithms.kinematics import frame_poses
from spacedyn.model.save import robot_to_mapping, same_robot, written
from spacedyn.urdf import from_urdf_mapping

pytestmark = pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")


def _rich_robot(seed: int, n: int):
    """A random robot with everything URDF has no field for: Moon gravity, acceleration limits, Coulomb
    friction, a named parameter, a tool row and a payload of its own."""
    data = robot_to_mapping(random_robot(np.random.default_rng(seed), n))
    data["parameters"] = {"reach": 0.375}
    data["gravity"] = [0.1, -0.2, -1.62]
    data["joints"][0]["a"] = "reach / 3"
    for joint in data["joints"]:
        joint["limits"]["acceleration"] = 7.5
        joint["friction"]["coulomb"] = 0.25
    return sd.load_robot(data)


ROBOTS = sd.shipped_robots() + ["rich1", "rich3", "rich6", "random4"]


def _robot(name):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)
        if name.startswith("random"):
            return random_robot(np.random.default_rng(int(name[-1])), int(name[-1]))
        return _rich_robot(int(name[-1]), int(name[-1])) if name.startswith("rich") else sd.load_robot(name)


@pytest.mark.parametrize("name", ROBOTS)
def test_from_urdf_of_to_urdf_is_the_same_robot(name, tmp_path):
    robot = _robot(name)
    path = tmp_path / "arm.urdf"
    sd.to_urdf(robot, path)
    back = sd.from_urdf(path)
    assert same_robot(written(robot), back), name
    assert from_urdf_mapping(path) == robot_to_mapping(robot)
    q = np.linspace(-1, 1, robot.dof)
    assert np.array_equal(sd.mass_matrix(back, q), sd.mass_matrix(robot, q))


@pytest.mark.parametrize("name", [n for n in ROBOTS if n != "canadarm2_on_spacecraft"])
def test_other_readers_see_the_tool_and_payload_links(name):
    """Pinocchio (tool frame on the link ``tool``, payload as its own link) and MuJoCo load the file with
    the <spacedyn> element: tau, M and the tool pose are spacedyn's."""
    robot = _robot(name)
    text = sd.to_urdf(robot)
    model = pin.buildModelFromXML(text)
    model.gravity.linear = np.array([float(robot.evaluate(g)) for g in robot.gravity])
    frame = model.getFrameId("tool")
    assert model.frames[frame].name == "tool" and ("payload" in [f.name for f in model.frames]) == (robot.payload is not None)
    mj = mujoco.MjModel.from_xml_string(text)
    mj.dof_damping[:] = 0.0
    mj.dof_frictionloss[:] = 0.0
    mj.opt.disableflags |= mujoco.mjtDisableBit.mjDSBL_CONSTRAINT
    mj.opt.gravity[:] = model.gravity.linear
    data = mujoco.MjData(mj)
    rng = np.random.default_rng(3)
    for _ in range(2):
        q, qd, qdd = rng.uniform(-2, 2, (3, robot.dof))
        tau = sd.inverse_dynamics(robot, q, qd, qdd) - sd.friction_torques(robot, qd)
        ref = pinocchio_quantities(model, frame, q, qd, qdd)
        assert np.allclose(ref["tau"], tau, rtol=0, atol=1e-9 * max(1, np.abs(tau).max()))
        assert np.allclose(ref["T"], sd.forward_kinematics(robot, q), rtol=0, atol=1e-9)
        data.qpos[:], data.qvel[:], data.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(mj, data)
        assert np.allclose(data.qfrc_inverse, tau, rtol=0, atol=1e-9 * max(1, np.abs(tau).max()))
        M = mujoco_mass_matrix(mj, data)
        assert np.allclose(M, sd.mass_matrix(robot, q), rtol=0, atol=1e-9 * max(1, np.abs(M).max()))
        tool, T = mj.body("tool").id, sd.forward_kinematics(robot, q)  # MuJoCo keeps the tool body
        assert np.allclose(data.xpos[tool], T[:3, 3], rtol=0, atol=1e-9)
        assert np.allclose(data.xmat[tool].reshape(3, 3), T[:3, :3], rtol=0, atol=1e-9)
    assert sum(i.mass for i in model.inertias) == pytest.approx(robot.total_mass, rel=1e-12)


def test_the_puma_export_says_what_it_changed_for_mujoco():
    with pytest.warns(RobotFileWarning) as caught:
        text = sd.to_urdf(_robot("puma560"))
    lines = [str(w.message) for w in caught]
    assert any("link 1's principal moments (0, 0, 0.35 kg m^2) break the triangle inequality" in line
               and "0.35 kg m^2 higher" in line for line in lines), lines
    assert any("link 1 without mass" in line and "1e-12" in line for line in lines), lines
    assert all("\n" not in line for line in lines)
    mujoco.MjModel.from_xml_string(text)
    assert same_robot(written(_robot("puma560")), sd.from_urdf(text))  # the robot file keeps Ixx = Iyy = 0


def test_an_edit_of_the_links_alone_is_refused():
    text = sd.to_urdf(_robot("rich3"))
    moved = re.sub(r'(<joint name="joint2" type="\w+">\s*<parent link="\w+" />\s*<child link="\w+" />\s*'
                   r'<origin xyz=")([^ ]+)', lambda m: m.group(1) + repr(float(m.group(2)) + 0.01), text, count=1)
    assert moved != text
    with pytest.raises(RobotFileError, match=r"disagree: the pose of link 'link2'"):
        sd.from_urdf(moved)
    heavier = re.sub(r'<mass value="([^"]+)"', lambda m: f'<mass value="{float(m.group(1)) + 0.5!r}"', text, count=1)
    with pytest.raises(RobotFileError, match=r"disagree: the inertial .* of link 'link1'"):
        sd.from_urdf(heavier)


def test_an_edit_of_the_extension_alone_is_refused():
    text = sd.to_urdf(_robot("planar_2r"))
    edited = text.replace("\n  a: L1\n", "\n  a: 0.6\n")
    assert edited != text
    with pytest.raises(RobotFileError, match="disagree"):
        sd.from_urdf(edited)
    with pytest.raises(RobotFileError, match="version"):
        sd.from_urdf(text.replace('<spacedyn version="1"', '<spacedyn version="9"'))


def test_another_chain_or_an_explicit_gravity_is_honoured():
    robot = _robot("rich3")
    text = sd.to_urdf(robot)
    with pytest.warns(RobotFileWarning, match=r"gravity earth replaces the <spacedyn> robot's \[0.1, -0.2, -1.62\], as asked"):
        earth = sd.from_urdf(text, gravity="earth")
    assert [float(earth.evaluate(g)) for g in earth.gravity] == [0.0, 0.0, -9.80665]
    with pytest.warns(RobotFileWarning, match="not the one asked for"):
        other = sd.from_urdf(text, tip_link="link3")
    q = np.array([0.3, -0.7, 0.2])
    assert other.dof == 3 and np.allclose(sd.forward_kinematics(other, q),
                                          frame_poses(robot.numeric(), q)[3], rtol=0, atol=1e-12)
    plain = sd.from_urdf(without_extension(text), tip_link="tool")
    assert [float(plain.evaluate(g)) for g in plain.gravity] == [0.0, 0.0, -9.80665]  # without the element: URDF has no gravity


def test_a_robot_file_that_would_not_read_back_is_left_out_and_said(monkeypatch):
    from spacedyn.applications.urdf import write
    from spacedyn.model.save import robot_to_yaml

    monkeypatch.setattr(write, "robot_to_yaml", lambda robot: robot_to_yaml(robot).replace("a: L1", "a: 0.6"))
    with pytest.warns(RobotFileWarning, match="would not read back identically.*left out"):
        text = sd.to_urdf(_robot("planar_2r"))
    assert "<spacedyn" not in text and sd.from_urdf(text, tip_link="tool").dof == 2
