"""The source's validation arm: L1 = 0.5 m, L2 = 0.48 m, in the vertical x-y plane (gravity along -y)."""

import numpy as np
import pytest

import spacedyn as sd

L1, L2 = 0.5, 0.48


@pytest.fixture(scope="module", params=["planar_2r", "planar_2r_point_masses"])
def arm(request):
    return sd.load_robot(request.param)


@pytest.mark.parametrize("q, tool", [
    ([0, 0], [0.98, 0, 0]),                       # the source's first configuration: [L1 + L2, 0, 0]
    ([np.pi / 2, 0], [0, 0.98, 0]),               # arm straight up
    ([0, np.pi / 2], [0.5, 0.48, 0]),             # elbow bent up
    ([np.pi / 2, -np.pi / 2], [0.48, 0.5, 0]),
    ([np.pi / 6, np.pi / 3], [L1 * np.cos(np.pi / 6), L1 * np.sin(np.pi / 6) + L2, 0]),
])
def test_tool_position(arm, q, tool):
    np.testing.assert_allclose(sd.forward_kinematics(arm, q)[:3, 3], tool, atol=1e-12)


def test_tool_orientation_is_the_sum_of_the_angles(arm):
    q = [0.4, 0.7]
    rotation = sd.forward_kinematics(arm, q)[:3, :3]
    c, s = np.cos(1.1), np.sin(1.1)
    np.testing.assert_allclose(rotation, [[c, -s, 0], [s, c, 0], [0, 0, 1]], atol=1e-12)


def test_link_transforms_chain_to_the_tool(arm):
    q = [0.3, -1.2]
    product = np.linalg.multi_dot(sd.link_transforms(arm, q))
    np.testing.assert_allclose(product, sd.forward_kinematics(arm, q), atol=1e-14)


def test_jacobian_closed_form(arm):
    q1, q2 = 0.3, 0.9
    s1, c1, s12, c12 = np.sin(q1), np.cos(q1), np.sin(q1 + q2), np.cos(q1 + q2)
    expected = np.array([[-L1 * s1 - L2 * s12, -L2 * s12],
                         [L1 * c1 + L2 * c12, L2 * c12],
                         [0, 0], [0, 0], [0, 0], [1, 1]])
    np.testing.assert_allclose(sd.jacobian(arm, [q1, q2]), expected, atol=1e-12)


def test_gravity_torques_vanish_with_the_arm_vertical(arm):
    # The source's dynamic validation: with the arm straight up, the weights act along the joint line.
    np.testing.assert_allclose(sd.gravity_torques(arm, [np.pi / 2, 0]), [0, 0], atol=1e-12)
    # ... and they do not vanish elsewhere (the check could fail).
    assert abs(sd.gravity_torques(arm, [np.pi / 3, 0])[0]) > 1


def test_swept_gravity_torques_change_sign_at_90_degrees(arm):
    # Joint 1 swept from 0 to 180 degrees with joint 2 held at 0: cos-shaped, zero at 90 degrees.
    angles = np.linspace(0, np.pi, 181)
    q = np.column_stack([angles, np.zeros_like(angles)])
    tau = sd.inverse_dynamics(arm, q, np.zeros_like(q), np.zeros_like(q))
    np.testing.assert_allclose(tau[90], [0, 0], atol=1e-12)
    assert (tau[:90, 0] > 0).all() and (tau[91:, 0] < 0).all()
    # Static torque of joint 1 is the weight's moment arm times g, joint 2 carries link 2 only.
    m1, m2, g = 1.0, 1.0, 9.81
    c1 = arm.links[0].com[0].xreplace(arm.values)
    c2 = arm.links[1].com[0].xreplace(arm.values)
    expected1 = g * (m1 * float(c1) + m2 * L1 + m2 * float(c2)) * np.cos(angles)
    np.testing.assert_allclose(tau[:, 0], expected1, atol=1e-12)
    np.testing.assert_allclose(tau[:, 1], g * m2 * float(c2) * np.cos(angles), atol=1e-12)
