"""check_task and max_payload where the motion rests: a held pose, the ends of a rest-to-rest quintic and
a CSV's round-off rates (1e-16) have no Coulomb torque, and the verdict says where the motion rests."""

from __future__ import annotations

import numpy as np
import pytest
from support.friction import COULOMB, ROUND_OFF, friction_mapping, friction_robot

import spacedyn as sd
from spacedyn.applications.task import check_task, max_payload
from spacedyn.trajectory import quintic, waypoints

POSES = np.array([[0.4, 0.1], [1.2, 0.05]])
NOTE = "Coulomb friction taken as 0 (static friction not modelled)"


def _limited():
    """The Coulomb arm with effort limits, so that the payload depends on the friction torque."""
    mapping = friction_mapping()
    for joint, effort in zip(mapping["joints"], (12.0, 30.0)):
        joint["limits"] = {"effort": effort}
    return sd.load_robot(mapping)


def test_a_held_pose_shows_no_coulomb_torque():
    arm = friction_robot()
    report = check_task(arm, POSES)
    assert report.rest == (0, 1)
    assert report.verdict.endswith(f". At rest in every pose: {NOTE}")
    np.testing.assert_allclose(report.tau, sd.gravity_torques(arm, POSES), atol=1e-12)
    for check in report.joints:
        assert check.parts["friction"] == 0.0
    assert NOTE in str(report) and NOTE in report._repr_html_()


def test_round_off_rates_from_a_csv_are_at_rest():
    arm = friction_robot()
    t = np.array([0.0, 0.1])
    qd = np.array([[ROUND_OFF, -ROUND_OFF], [-ROUND_OFF, ROUND_OFF]])
    report = check_task(arm, (t, POSES, qd, np.zeros_like(qd)))
    assert report.rest == (0, 1)
    assert report.verdict.endswith(f". At rest throughout: {NOTE}")
    # the torque is gravity's alone: no Coulomb torque (1.5 N m, 2 N) read into a held pose
    np.testing.assert_allclose(report.tau, sd.gravity_torques(arm, POSES), atol=1e-12)
    assert [check.parts["friction"] for check in report.joints] == pytest.approx([0, 0], abs=1e-15)


def test_a_rest_to_rest_quintic_rests_at_its_ends_only():
    arm = friction_robot()
    move = quintic([0.0, 0.0], [1.0, 0.1], 2.0, samples=201)
    qd = move.qd.copy()
    qd[0] += ROUND_OFF                        # as read back from a file: zero gone through floating point
    report = check_task(arm, (move.t, move.q, qd, move.qdd))
    assert report.rest == (0, 200)
    assert report.verdict.endswith(f". At rest at t = 0 s and t = 2 s: {NOTE}")
    tau = sd.inverse_dynamics(arm, move.q, move.qd, move.qdd)
    np.testing.assert_allclose(report.tau, tau, atol=1e-12)
    moving = sd.friction_torques(arm, move.qd[1:-1])
    np.testing.assert_allclose(np.abs(moving[:, 0] - 0.8 * move.qd[1:-1, 0]), COULOMB[0])   # full term in between
    np.testing.assert_allclose(np.abs(moving[:, 1]), COULOMB[1])


def test_rest_spans_and_a_robot_without_coulomb_friction():
    arm = friction_robot()
    hold = waypoints([[0, 0], [1, 0.1], [1, 0.1], [0, 0]], [1, 1, 1])
    report = check_task(arm, hold)
    assert report.verdict.endswith(f". At rest at t = 0 s, t = 1 s to 2 s and t = 3 s: {NOTE}")
    assert all(np.abs(hold.qd[k]).max() <= 1e-9 for k in report.rest)
    assert np.abs(np.delete(hold.qd, report.rest, axis=0)).max(axis=1).min() > 1e-9
    plain = check_task(sd.load_robot("planar_2r"), POSES)
    assert plain.rest == (0, 1) and plain.rest_note == "" and "At rest" not in plain.verdict


def test_max_payload_of_a_held_pose_has_no_coulomb_torque():
    arm = _limited()
    held = max_payload(arm, [[0, 0]])
    t, q = np.array([0.0, 1.0]), np.zeros((2, 2))
    read = max_payload(arm, (t, q, np.full((2, 2), ROUND_OFF), np.zeros((2, 2))))
    # held at q = 0, tau_j(m) = G_j(bare) + m (G_j(1 kg) - G_j(bare)) and nothing else (no Coulomb term):
    # the heaviest m keeps every |tau_j| <= effort_j (here joint 2's 30 N: (30 - 9.81) / 9.81 kg)
    bare = sd.gravity_torques(arm.with_payload(0), [0, 0])
    unit = sd.gravity_torques(arm.with_payload(1), [0, 0]) - bare
    limits = np.array([12.0, 30.0])
    want = min((limits[j] - abs(bare[j])) / abs(unit[j]) for j in range(2) if abs(unit[j]) > 1e-12)
    assert held.mass == pytest.approx(want, rel=1e-12)
    assert read.mass == pytest.approx(want, rel=1e-12)
