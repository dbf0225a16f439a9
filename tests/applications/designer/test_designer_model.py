"""The designer's model (the arm being edited, no widgets): edits, messages, payload, limits, the task."""

import numpy as np
import pytest

import spacedyn as sd
from spacedyn.designer import ArmModel, box_inertia, fold_payload, rod_inertia, user_message
from spacedyn.model.save import same_robot


@pytest.fixture
def m():
    return ArmModel("planar_2r")


@pytest.mark.parametrize("field, value, message, section", [
    ("joints[0].mass", "-2", "link 1: mass must be >= 0 kg (got -2)", "mass"),
    ("joints[1].com[0]", "L9/2", "link 2: centre of mass x", "mass"),
    ("joints[0].inertia.zz", "-0.5", "link 1: inertia", "mass"),
    ("joints[0].friction.viscous", "-0.1", "joint 1: viscous friction must be >= 0", "drive"),
    ("joints[1].limits.effort", "-3", "joint 2: effort limit", "drive"),
    ("joints[1].alpha", "pi/", "joint 2: alpha", "dh"),
    ("tool.a", "import os", "tool: a", "tool"),
    ("payload.mass", "-1", "payload: mass must be >= 0 kg (got -1)", "payload"),
])
def test_a_refused_edit_says_which_field_in_the_users_terms_and_keeps_the_arm(m, field, value, message, section):
    arm = m.arm
    assert not m.edit({field: value})
    assert m.arm is arm
    assert m.error.field == field and m.error.section == section
    assert m.error.message.startswith(message), m.error.message
    assert "joints[" not in m.error.message and "<mapping>" not in m.error.message


def test_user_message_counts_from_one():
    try:
        sd.load_robot({"name": "x", "gravity": "earth", "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": -2, "com": [0, 0, 0]}]})
    except sd.RobotFileError as exc:
        assert user_message(exc) == "link 1: mass must be >= 0 kg (got -2)"
    else:  # pragma: no cover
        pytest.fail("a negative mass was accepted")


def test_a_valid_edit_builds_a_new_arm_with_the_same_dynamics_as_the_file(m):
    assert m.edit({"joints[1].a": "L1*1.2", "parameters.m2": 3.0})
    assert m.error is None and m.arm.parameters["m2"] == 3.0
    q1, q2 = 0.3, 0.2
    m.q = np.array([q1, q2])
    g, m1, m2, L1, L2 = 9.81, 1.0, 3.0, 0.5, 0.48
    a2 = 1.2 * L1  # the closed form of the 2R arm with the edited link: G1, G2
    G2 = g * m2 * L2 / 2 * np.cos(q1 + q2)
    G1 = g * (m1 * L1 / 2 + m2 * a2) * np.cos(q1) + G2
    assert np.allclose(m.snapshot().gravity, [G1, G2])
    assert np.isclose(m.number("joints[1].a"), 0.6)


def test_gravity_presets_keep_the_direction_and_the_symbol(m):
    m.q = np.array([0.4, 0.3])
    earth = m.snapshot().gravity
    assert m.set_gravity("moon")
    assert np.allclose(m.gravity_vector(), [0, -1.62, 0])
    assert np.allclose(m.snapshot().gravity, earth * 1.62 / 9.81)
    assert m.mapping["gravity"] == [0, "-g", 0] and m.arm.parameters["g"] == 1.62
    assert m.set_gravity("zero") and np.allclose(m.snapshot().gravity, 0)
    assert m.set_gravity(["-3.71", "0", "0"]) and not np.allclose(m.snapshot().gravity, 0)
    assert not m.set_gravity(["1", "2"]) and m.error.section == "gravity"
    assert not m.set_gravity("jupiter") and "unknown preset" in m.error.message


def test_the_payload_field_is_the_robots_payload_and_matches_the_folded_link(m):
    m.q, m.qd, m.qdd = np.array([0.4, -0.3]), np.array([0.5, 1.0]), np.array([1.0, -2.0])
    assert m.edit({"payload.mass": "2.0"})
    assert m.arm.payload is not None and m.mapping["payload"]["mass"] in (2.0, "2.0")
    # an independent formula: the point mass merged into link 2 by the parallel-axis theorem
    folded = fold_payload(sd.load_robot("planar_2r"), 2.0)
    assert np.allclose(m.snapshot().tau, sd.inverse_dynamics(folded, m.q, m.qd, m.qdd))
    assert m.edit({"payload.com[0]": "0.1"})
    tool_moved = sd.load_robot("planar_2r").with_payload(2.0, [0.1, 0, 0])
    assert np.allclose(m.snapshot().tau, sd.inverse_dynamics(tool_moved, m.q, m.qd, m.qdd))
    assert m.edit({"payload.mass": ""}) and m.arm.payload is None


def test_limits_are_edited_and_kept_through_save_and_load(m, tmp_path):
    assert m.edit({"joints[0].limits.effort": "12.5", "joints[1].limits.velocity": "2"})
    assert m.effort_limits()[0] == 12.5
    assert m.edit({"payload.mass": "1.5"})
    path = m.save(tmp_path / "arm.yaml")
    other = ArmModel("panda")
    assert other.load(path)
    assert same_robot(other.arm, m.arm)
    assert other.effort_limits()[0] == 12.5 and float(other.arm.evaluate(other.arm.payload.mass)) == 1.5


def test_loading_goes_home_inside_the_limits_and_picks_a_joint_against_gravity():
    m = ArmModel("planar_2r")
    m.q[:] = [1.0, 2.0]
    assert m.load("panda")
    lo, hi = m.ranges()
    assert np.all(lo <= m.home()) and np.all(m.home() <= hi)
    assert m.home()[3] == pytest.approx((lo[3] + hi[3]) / 2, abs=0.005)  # zero is outside joint 4's range
    assert np.array_equal(m.q, m.home()) and not m.qd.any()
    assert m.joint_against_gravity() == 1  # the shoulder, joint 2, lifts the whole arm
    assert ArmModel("canadarm2_on_spacecraft").joint_against_gravity() == 0  # no gravity: joint 1


def test_a_bad_file_keeps_the_arm(tmp_path):
    m = ArmModel()
    bad = tmp_path / "bad.yaml"
    bad.write_text("name: x\ngravity: zero\njoints: []\n")
    arm = m.arm
    assert not m.load(bad) and m.arm is arm
    assert m.error.section == "file" and "bad.yaml" in m.error.message
    assert not m.load(tmp_path / "missing.yaml") and m.arm is arm


def test_shape_helpers_fill_the_link(m):
    assert m.fill_link(0, "rod", mass=2.0, length=0.5)
    link = m.arm.chain().links[0]
    assert link.mass == 2.0 and np.allclose(link.com, [0.25, 0, 0])
    assert np.allclose(link.inertia, np.diag([0, 2.0 * 0.25 / 12, 2.0 * 0.25 / 12]))
    assert m.fill_link(1, "box", mass=3.0, size=[0.48, 0.1, 0.2])
    link = m.arm.chain().links[1]
    assert np.allclose(link.com, [0.24, 0, 0])
    assert np.allclose(np.diag(link.inertia), np.diag(box_inertia(3.0, [0.48, 0.1, 0.2])[1]))
    com, inertia = rod_inertia(1.0, [0, 0, 0], [0, 0, 2.0])
    assert np.allclose(com, [0, 0, 1]) and np.allclose(np.diag(inertia), [1 / 3, 1 / 3, 0])


def test_fold_payload_parallel_axis():
    robot = sd.load_robot("planar_2r")
    last = fold_payload(robot, 3.0).chain().links[-1]
    # link 2: 1 kg rod of 0.48 m (com at 0.24) and 3 kg at 0.48 m -> com at 0.42 m
    assert last.mass == pytest.approx(4.0) and last.com[0] == pytest.approx(0.42)
    assert last.inertia[2][2] == pytest.approx(1.0 * 0.48**2 / 12 + 1.0 * 0.18**2 + 3.0 * 0.06**2)
    assert fold_payload(robot, 0.0) is robot


def test_add_and_remove_joints_resize_the_state(m):
    m.q[:] = [0.1, 0.2]
    assert m.add_joint() and m.dof == 3 and m.q.tolist() == [0.1, 0.2, 0.0] and m.waypoints.shape[1] == 3
    assert m.remove_joint() and m.remove_joint() and m.dof == 1
    assert not m.remove_joint() and "at least one joint" in m.error.message


def test_the_task_verdict_is_check_task_of_the_waypoints(m):
    m.waypoints = np.array([[0.0, 0.0], [0.5, -0.4]])
    report, limit = m.check()
    motion = sd.trajectory.waypoints(m.waypoints, vmax=[3, 3], amax=[20, 20])
    assert report.feasible == sd.check_task(m.arm, motion).feasible
    assert limit.mass == pytest.approx(sd.max_payload(m.arm, motion).mass)
    assert m.edit({"joints[0].limits.effort": "0.5"})
    report, limit = m.check()
    assert not report.feasible and "joint 1" in report.verdict and limit.mass is None
