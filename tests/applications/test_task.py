"""check_task and max_payload: the verdict, the margins, the worst instant and its parts, and the
heaviest payload, against brute force with inverse_dynamics and against closed forms."""

from __future__ import annotations

import numpy as np
import pytest
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.applications.task import as_motion, check_task, max_payload
from spacedyn.trajectory import quintic


@pytest.fixture(scope="module")
def arm():
    return sd.load_robot("planar_2r")


@pytest.fixture(scope="module")
def move():
    return quintic([0.0, 0.0], [np.pi / 2, 0.5], 2.0, samples=301)


def _fits(robot, motion, mass, com, shape=None):
    """Brute force: every |tau| inside its effort limit with this payload?"""
    heavy = robot.with_payload(mass, com=com, inertia=None if shape is None else mass * np.asarray(shape))
    s = as_motion(robot, motion)
    tau = np.atleast_2d(sd.inverse_dynamics(heavy, s.q, s.qd, s.qdd))
    limits = np.array([float(robot.evaluate(link.limits.effort)) for link in robot.links])
    return bool(np.all(np.abs(tau) <= limits * (1 + 1e-12)))


def _bisect(robot, motion, com, shape=None, hi=1000.0):
    lo = 0.0
    for _ in range(60):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if _fits(robot, motion, mid, com, shape) else (lo, mid)
    return lo


def test_peaks_margins_and_worst_instant_match_the_torques(arm, move):
    report = check_task(arm, move)
    tau = sd.inverse_dynamics(arm, move.q, move.qd, move.qdd)
    for j, check in enumerate(report.joints):
        k = int(np.argmax(np.abs(tau[:, j])))
        assert check.joint == j + 1 and check.peak == pytest.approx(abs(tau[k, j]))
        assert check.worst == k and check.time == pytest.approx(move.t[k])
        assert check.margin == pytest.approx(100 * (1 - abs(tau[k, j]) / [40, 20][j]))
        assert sum(check.parts.values()) == pytest.approx(tau[k, j])  # the parts add up to tau
        assert check.parts["gravity"] == pytest.approx(sd.gravity_torques(arm, move.q[k])[j])
        assert check.peak_rate == pytest.approx(np.abs(move.qd[:, j]).max())
    assert report.feasible and "FEASIBLE" in report.verdict and "joint 1" in report.verdict
    assert "margin" in str(report) and "<table>" in report._repr_html_()


def test_a_task_over_a_limit_is_not_feasible_and_says_which_joint(arm, move):
    heavy = arm.with_payload(5.0)
    report = check_task(heavy, move)
    assert not report.feasible and not report.joints[0].ok
    assert "NOT FEASIBLE" in report.verdict and "joint 1: torque" in report.verdict
    fast = quintic([0.0, 0.0], [np.pi, 0.0], 0.5)
    report = check_task(arm, fast)
    assert any("rate" in p for p in report.joints[0].problems)


def test_several_gravities_in_one_table(arm, move):
    both = check_task(arm, move, gravity=["earth", "moon", "orbit"])
    assert list(both.reports) == ["earth", "moon", "orbit"]
    peaks = [both.reports[g].joints[0].peak for g in both.reports]
    assert peaks[0] > peaks[1] > peaks[2] > 0  # less gravity, less torque; inertia stays
    header, rows = both.rows()
    assert "margin (moon) [%]" in header and "peak |tau| (moon) [N m]" in header and len(rows) == 2
    moon = check_task(arm.with_gravity("moon"), move)
    assert moon.joints[0].peak == pytest.approx(both.reports["moon"].joints[0].peak)


def test_static_poses_and_joints_without_limits():
    robot = load_quietly("stanford_arm")  # position limits only
    poses = np.zeros((3, 6))
    poses[:, 2] = 0.5
    report = check_task(robot, poses)
    assert report.t is None and report.unchecked == [1, 2, 3, 4, 5, 6]
    assert report.feasible and "reported, not judged" in report.verdict
    poses[0, 2] = 2.0  # the boom beyond its 1.27 m stop
    report = check_task(robot, poses)
    assert not report.feasible and "above its upper limit" in report.verdict


@pytest.mark.parametrize("com, shape", [([0, 0, 0], None), ([0.1, 0.05, 0], np.diag([1e-3, 2e-3, 2e-3]))])
def test_max_payload_equals_a_bisection_with_inverse_dynamics(arm, move, com, shape):
    best = max_payload(arm, move, com=com, shape=shape)
    assert best.mass == pytest.approx(_bisect(arm, move, com, shape), rel=1e-9)
    assert best.joint in (1, 2) and "kg" in best.reason
    assert _fits(arm, move, best.mass * (1 - 1e-9), com, shape)
    assert not _fits(arm, move, best.mass * (1 + 1e-6), com, shape)


def test_max_payload_holding_still_is_the_static_closed_form(arm):
    # Arm horizontal, payload at the tool: joint 1 holds (m1 L1/2 + m2 (L1 + L2/2) + m (L1 + L2)) g <= 40,
    # joint 2 holds (m2 L2/2 + m L2) g <= 20; the smaller m is the answer.
    g, L1, L2 = 9.81, 0.5, 0.48
    m1 = (40 / g - 0.5 * L1 - (L1 + L2 / 2)) / (L1 + L2)
    m2 = (20 / g - L2 / 2) / L2
    best = max_payload(arm, [[0.0, 0.0]])
    assert best.mass == pytest.approx(min(m1, m2), rel=1e-12) and best.joint == 1
    assert max_payload(arm, [[np.pi / 2, 0.0]]).mass == np.inf  # vertical: no torque from any payload


def test_max_payload_under_several_gravities(arm, move):
    out = max_payload(arm, move, gravity=["earth", "moon"])
    assert out["moon"].mass > out["earth"].mass > 0


def test_max_payload_when_the_motion_breaks_a_rate_limit(arm):
    fast = quintic([0.0, 0.0], [np.pi, 0.0], 0.5)
    best = max_payload(arm, fast)
    assert best.mass is None and "does not depend on it" in best.reason


def test_plot_draws_every_joint_and_its_band(arm, move):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    report = check_task(arm, move)
    ax = report.plot()
    assert len(ax.lines) == 2 + 4  # two curves, two dashed lines each
    assert "N m" in ax.get_ylabel() and ax.get_xlabel() == "t [s]"
    ax2 = report.plot(normalised=True)
    assert "%" in ax2.get_ylabel()
    plt.close("all")


def test_bad_motions_are_refused_clearly(arm):
    with pytest.raises(ValueError, match=r"needs \(K, 2\)"):
        check_task(arm, np.zeros((4, 3)))
    with pytest.raises(ValueError, match="non-finite"):
        check_task(arm, [[np.nan, 0.0]])


def test_max_payload_when_even_the_bare_arm_is_over_a_limit(arm, move):
    weak = arm.with_limits(effort=[5, 20])
    best = max_payload(weak, move)
    assert best.mass is None and best.joint == 1 and "even with no payload" in best.reason
    assert not check_task(weak, move).feasible


def test_a_motion_built_to_reach_a_rate_limit_exactly_is_within_it(arm):
    move = quintic([0.0, 0.0], [1.0, 0.5], vmax=3.0, samples=199)  # the middle sample is the peak, at the limit
    report = check_task(arm, move)
    assert report.joints[0].peak_rate == pytest.approx(3.0, rel=1e-12) and report.feasible


def test_gravities_of_the_same_size_are_kept_apart(arm, move):
    both = check_task(arm, move, gravity=[{"preset": "earth", "direction": [0, -1, 0]},
                                          {"preset": "earth", "direction": [-1, 0, 0]}, [0, -9.81, 0]])
    assert list(both.reports) == ["earth along [0, -1, 0]", "earth along [-1, 0, 0]", "[0, -9.81, 0] m/s^2"]
    assert both.reports["earth along [0, -1, 0]"].joints[0].peak != both.reports["earth along [-1, 0, 0]"].joints[0].peak
