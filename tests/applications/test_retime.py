"""spacedyn.retime: the fastest timing of a path within the limits, against closed forms and toppra;
the uniform-slowing duration of check_task checked by stretching time; bad input."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.integrate import quad
from support.friction import friction_mapping
from support.robots import load_quietly

import spacedyn as sd
from spacedyn import trajectory as tj

MASS, LENGTH, G, TAU = 2.0, 0.5, 9.81, 15.0


def pendulum(limits):
    """A point mass MASS [kg] at LENGTH [m] on a revolute joint about z, gravity -G along y of the base."""
    return sd.load_robot({"name": "pendulum", "gravity": [0, -G, 0], "joints": [
        {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": MASS, "com": [LENGTH, 0, 0],
         "inertia": {"xx": 0, "yy": 0, "zz": 0}, "limits": limits}]})


def holds(robot, fast, factor=1.0, samples=None):
    """check_task of ``fast`` sampled 10x finer than its grid (exactly, through sample), limits times factor."""
    t = np.linspace(0, fast.duration, samples or 10 * len(fast.t))
    report = sd.check_task(robot, fast.sample(t))
    for j in report.joints:
        for peak, limit in ((j.peak, j.effort), (j.peak_rate, j.velocity), (j.peak_acceleration, j.acceleration)):
            if limit is not None:
                assert peak <= factor * limit * (1 + 1e-9), (j.joint, peak, limit)
    return report


def test_pendulum_with_an_effort_limit_only_switches_where_the_two_parabolas_meet():
    # accelerate at +TAU: I sd^2 / 2 = TAU s - m g l sin s; brake at -TAU: I sd^2 / 2 = TAU (D - s) + m g l
    # (sin D - sin s); they meet at s* = D / 2 + m g l sin(D) / (2 TAU)
    arm, D = pendulum({"effort": TAU}), 1.2
    inertia, mgl = MASS * LENGTH ** 2, MASS * G * LENGTH
    fast = sd.retime(arm, np.array([[0.0], [D]]), grid=400)
    switch = D / 2 + mgl * np.sin(D) / (2 * TAU)
    peak = fast.s[int(np.argmax(fast.rate))]
    assert abs(peak - switch) <= 2 * D / 400
    up = lambda s: np.sqrt(2 * (TAU * s - mgl * np.sin(s)) / inertia)  # noqa: E731
    down = lambda s: np.sqrt(2 * (TAU * (D - s) + mgl * (np.sin(D) - np.sin(s))) / inertia)  # noqa: E731
    exact = quad(lambda s: 1 / up(s), 0, switch)[0] + quad(lambda s: 1 / down(s), switch, D)[0]
    assert fast.duration == pytest.approx(exact, rel=5e-3) and fast.duration >= exact * (1 - 1e-9)
    assert {"joint 1 effort"} == set(fast.binding[1:-1])
    holds(arm, fast)


def test_rate_limits_alone_give_the_path_length_over_the_rate():
    arm = sd.load_robot(friction_mapping()).with_limits(velocity=[1.0, 0.5])
    a, b = np.array([0.2, 0.1]), np.array([1.4, 0.4])
    D = np.linalg.norm(b - a)
    rate = min(1.0 / (1.2 / D), 0.5 / (0.3 / D))  # the path rate at which the first joint meets its limit
    # the ends at that rate (less the planner's 1e-4 guard on every limit, spacedyn.applications.retime.GUARD)
    end = rate * (1 - 2 * sd.applications.retime.GUARD)
    fast = sd.retime(arm, np.array([a, b]), start_rate=end, end_rate=end)
    assert fast.duration == pytest.approx(max(1.2 / 1.0, 0.3 / 0.5), rel=1e-3)
    assert fast.duration >= max(1.2 / 1.0, 0.3 / 0.5)
    np.testing.assert_allclose(fast.q[[0, -1]], [a, b], atol=1e-12)


@pytest.mark.parametrize("name", ["panda", "friction"])
def test_uniform_slowing_is_the_smallest_time_stretch(name):
    if name == "panda":
        arm = sd.load_robot("panda").with_payload(2.0, com=[0, 0, 0.1])
        q0, q1 = np.array([0, -0.3, 0, -1.5, 0, 1.5, 0.0]), np.array([0.9, 0.4, 0.5, -0.8, 0.6, 2.2, 0.8])
    else:  # viscous and Coulomb friction: tau(k) = inertial / k^2 + Fv qd / k + G + Fc sign(qd)
        arm = sd.load_robot(friction_mapping()).with_limits(effort=[9.0, 30.0])
        q0, q1 = np.array([0.0, 0.0]), np.array([1.5, 0.3])
    motion = tj.quintic(q0, q1, duration=0.4, samples=400)
    report = sd.check_task(arm, motion)
    assert not report.feasible and "Slowed uniformly" in report.verdict
    k = report.stretch
    assert k > 1 and report.uniform_duration == pytest.approx(0.4 * k)

    def stretched(factor):  # the same samples, time stretched: qd / factor, qdd / factor^2
        return (motion.t * factor, motion.q, motion.qd / factor, motion.qdd / factor ** 2)

    assert sd.check_task(arm, stretched(k * (1 + 1e-7))).feasible
    assert not sd.check_task(arm, stretched(k * (1 - 1e-4))).feasible
    slow = sd.check_task(arm, stretched(2 * k))
    assert slow.feasible and "could run" in slow.verdict and slow.stretch == pytest.approx(0.5, rel=1e-6)


def test_the_fastest_timing_is_computed_on_first_use_and_holds_the_limits():
    arm = sd.load_robot("panda")
    q0 = np.array([0, -0.3, 0, -1.5, 0, 1.5, 0.0])
    motion = tj.quintic(q0, q0 + 0.7, duration=0.4)
    report = sd.check_task(arm, motion)
    assert report._fastest is None  # the verdict did not retime
    fast = report.fastest
    assert report.fastest_duration == fast.duration and "Retimed along the same path" in str(report)
    assert fast.duration < report.uniform_duration  # retiming beats slowing uniformly
    holds(arm, fast)
    np.testing.assert_allclose(fast.q[[0, -1]], motion.q[[0, -1]], atol=1e-9)


def test_friction_and_a_margin_are_held_along_a_waypoint_path():
    arm = sd.load_robot(friction_mapping()).with_limits(effort=[12.0, 40.0], velocity=[2.0, 0.8],
                                                        acceleration=[8.0, 4.0])
    pts = np.array([[0.0, 0.0], [0.8, 0.3], [1.5, -0.2], [0.6, 0.1]])
    fast = sd.retime(arm, pts, margin=0.1)
    holds(arm, fast, factor=0.9, samples=20 * len(fast.t))
    # the waypoints are grid points: reached exactly, in order
    hit = [int(np.argmin(np.linalg.norm(fast.q - p, axis=1))) for p in pts]
    assert hit == sorted(hit)
    np.testing.assert_allclose(fast.q[hit], pts, atol=1e-12)
    # sample() is exact between the samples: the motion's own samples come back
    again = fast.sample(fast.t)
    np.testing.assert_allclose(again.q, fast.q, atol=1e-12)
    np.testing.assert_allclose(again.qd, fast.qd, atol=1e-9)
    assert sd.retime(arm, pts).duration < fast.duration


def test_the_duration_is_within_one_percent_of_toppra_and_holds_the_limits_it_breaks():
    ta = pytest.importorskip("toppra")
    import toppra.algorithm as algo
    import toppra.constraint as constraint

    arm = sd.load_robot("panda")
    pts = np.array([[0, -0.3, 0, -1.5, 0, 1.5, 0.0], [0.6, 0.2, -0.4, -1.1, 0.5, 2.0, 0.6],
                    [-0.2, 0.5, 0.3, -2.0, -0.4, 1.2, -0.5]])
    fast = sd.retime(arm, pts, grid=100)
    lim = [np.array([sd.trajectory.__name__ and arm.links[i].limits.__getattribute__(k) for i in range(7)],
                    dtype=float) for k in ("effort", "velocity", "acceleration")]
    knots = fast.s[[0, np.argmin(np.abs(fast.s - np.linalg.norm(pts[1] - pts[0]))), -1]]
    path = ta.SplineInterpolator(knots, pts, bc_type="natural")
    cons = [constraint.JointVelocityConstraint(np.stack([-lim[1], lim[1]], 1)),
            constraint.JointAccelerationConstraint(np.stack([-lim[2], lim[2]], 1)),
            constraint.JointTorqueConstraint(lambda q, qd, qdd: sd.inverse_dynamics(arm, q, qd, qdd),
                                             np.stack([-lim[0], lim[0]], 1), np.zeros(7))]
    theirs = algo.TOPPRA(cons, path, gridpoints=fast.s, solver_wrapper="seidel").compute_trajectory(0, 0)
    assert fast.duration == pytest.approx(theirs.duration, rel=0.01)
    holds(arm, fast)


def test_bad_input_gets_one_clear_line():
    arm = sd.load_robot("panda")
    pts = np.array([[0, -0.3, 0, -1.5, 0, 1.5, 0.0], [0.6, 0.2, -0.4, -1.1, 0.5, 2.0, 0.6]])
    bad = pts.copy()
    bad[1, 2] = np.nan
    with pytest.raises(ValueError, match=r"waypoint 2, joint 3 is nan"):
        sd.retime(arm, bad)
    with pytest.raises(ValueError, match=r"1 waypoint; at least 2"):
        sd.retime(arm, pts[:1])
    with pytest.raises(ValueError, match=r"no effort, velocity or acceleration limit"):
        sd.retime(load_quietly("puma560"), np.zeros((2, 6)) + [[0] * 6, [0.5] * 6])
    with pytest.raises(ValueError, match=r"margin must be a fraction in \[0, 1\)"):
        sd.retime(arm, pts, margin=-0.1)


def test_gravity_alone_over_an_effort_limit_names_the_joint_the_limit_and_the_point():
    arm = sd.load_robot("canadarm2").with_limits(effort=[1000] * 7).with_gravity("moon")
    pts = np.radians([[0, 0, -30, 60, -30, 0, 0], [20, 10, -40, 70, -20, 10, 0]])
    with pytest.raises(ValueError, match=r"joint \d.s effort limit \(1000 N m; at rest it needs .* N m\) "
                                         r"at path point s = 0 \(grid point 1 of"):
        sd.retime(arm, pts)
    report = sd.check_task(arm, tj.quintic(pts[0], pts[1], duration=60.0))
    assert "No uniform slowing makes it feasible" in report.verdict


def test_fastest_durations_grow_with_the_payload():
    arm = pendulum({"effort": TAU})
    result = sd.fastest_durations(arm, np.array([[0.0], [1.2]]), [0.0, 0.5, 1.0, 10.0], com=[LENGTH, 0, 0])
    ok = np.isfinite(result.durations)
    assert ok[:3].all() and np.all(np.diff(result.durations[:3]) > 0)
    assert not ok[3] and "effort" in result.reasons[3]  # 10 kg at 0.5 m: gravity over 15 N m at rest


def test_the_plots_name_what_binds_and_the_notebook_claims_hold():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    arm = sd.load_robot("planar_2r")
    fast = sd.retime(arm, np.radians([[0.0, 0.0], [90.0, 90.0]]))
    ax = fast.plot_phase()
    labels = {t.get_text() for t in ax.texts}
    assert labels == {fast.binding[i] for i in [0, *fast.switches]} and "joint 1 velocity" in labels
    assert len(ax.lines) >= 2
    # notebook 11, section 6: retiming beats the uniformly sped-up quintic; the Panda's tool curve is flat,
    # then rises, then has no timing
    report = sd.check_task(arm, tj.quintic([0, 0], np.radians([90, 90]), 2.0))
    assert report.feasible and report.fastest_duration < report.uniform_duration < 2.0
    swing = np.array([[0, 0.9, 0, -0.3, 0, 1.2, 0], [0.5, 0.0, 0, -0.4, 0.5, 1.6, 0.5], [1.0, -0.9, 0, -0.3, 0, 2.0, 0]])
    curve = sd.fastest_durations(sd.load_robot("panda"), swing, [0, 2, 3, 4, 5], com=[0, 0, 0.2])
    d = curve.durations
    assert d[0] == pytest.approx(d[1], rel=2e-3) and d[1] < d[2] < d[3] and np.isnan(d[4])
    assert "joint 6's effort limit" in curve.reasons[4]
    ax = curve.plot()
    assert ax.get_xlabel() == "payload mass [kg]"
    slow = sd.check_task(arm.with_payload(3.0), tj.quintic([0, 0], np.radians([90, 90]), 0.3))
    assert "slowed uniformly" in slow.plot().get_title()
    plt.close("all")


def test_a_wrench_and_another_gravity_are_held():
    arm = sd.load_robot("panda")
    pts = np.array([[0, -0.3, 0, -1.5, 0, 1.5, 0.0], [0.6, 0.2, -0.4, -1.1, 0.5, 2.0, 0.6]])
    push = [0.0, 0.0, 40.0, 0.0, 0.0, 0.0]  # N: the tool pushes down on a surface
    fast = sd.retime(arm, pts, f_ext=push, gravity="moon")
    t = np.linspace(0, fast.duration, 10 * len(fast.t))
    m = fast.sample(t)
    report = sd.check_task(arm.with_gravity("moon"), m, f_ext=push)
    assert report.feasible
    pushed = sd.check_task(arm.with_gravity("moon"), m, f_ext=[0, 0, 120.0, 0, 0, 0])
    assert not pushed.feasible  # the wrench is in the dynamics: a harder push breaks a limit


# ------------------------------------------------------------------ motions read back from a file (round trips)

GRIPPER = {"name": "gripper_rp", "gravity": [0, 0, -9.81], "joints": [
    {"type": "revolute", "a": 0, "alpha": 0, "d": 0.3, "theta": 0, "mass": 2.0, "com": [0.2, 0, 0],
     "inertia": {"xx": 0.001, "yy": 0.02, "zz": 0.02},
     "limits": {"effort": 60, "velocity": 2, "acceleration": 10, "lower": -3, "upper": 3}},
    {"type": "prismatic", "a": 0.4, "alpha": "pi/2", "d": 0, "theta": 0, "mass": 1.0, "com": [0, 0, -0.1],
     "inertia": {"xx": 0.01, "yy": 0.01, "zz": 0.001},
     "limits": {"effort": 80, "velocity": 0.5, "acceleration": 2, "lower": 0, "upper": 0.5}}],
    "tool": {"d": 0.1}, "payload": {"mass": 1.5, "com": [0, 0, 0.08], "inertia": {"xx": 0.004, "yy": 0.004,
                                                                                 "zz": 0.002}}}
PANDA_POINTS = np.array([[0, -0.3, 0, -1.5, 0, 1.5, 0.0], [0.5, 0.1, -0.3, -1.2, 0.4, 1.9, 0.5],
                         [0.9, -0.2, 0.2, -1.7, -0.3, 1.6, -0.4]])


def _arms():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)  # gravity along the revolute axis: G = 0 (meant)
        gripper = sd.load_robot(GRIPPER)
    return [(gripper, np.array([[0, 0.1], [1.0, 0.3], [1.57, 0.45]])), (sd.load_robot("panda"), PANDA_POINTS)]


def _as_read(motion, count):
    """The motion sampled at ``count`` evenly spaced times, as plain arrays (as a CSV file holds it: no exact form)."""
    m = motion.sample(np.linspace(motion.t[0], motion.t[-1], count))
    return tj.Motion(np.array(m.t), np.array(m.q), np.array(m.qd), np.array(m.qdd))


def _within(robot, m):
    report = sd.check_task(robot, (m.t, m.q, m.qd, m.qdd))
    for j in report.joints:
        for peak, limit in ((j.peak, j.effort), (j.peak_rate, j.velocity), (j.peak_acceleration, j.acceleration)):
            if limit is not None:
                assert peak <= limit * (1 + 1e-9), (robot.name, j.joint, peak, limit)
    return report


@pytest.mark.parametrize("which", [0, 1], ids=["2-joint arm", "panda"])
def test_a_retimed_motion_read_back_from_a_file_holds_every_limit_and_retimes_again(which):
    # the user's round trip: a motion through 3 waypoints resting at the middle one, written to a file, retimed
    # with a margin, written at 1,001 samples (between the checked points), judged, and retimed again
    robot, points = _arms()[which]
    given = _as_read(tj.waypoints(points, [1.0, 1.0]), 199)
    fast = sd.retime(robot, given, margin=0.1)
    assert fast.duration < given.duration
    read = _as_read(fast, 1001)
    report = _within(robot, read)
    assert report.feasible and "no timing holds" not in str(report)
    again = report.fastest
    assert not isinstance(again, str), again
    assert again.duration <= read.duration * (1 + 1e-9)  # at worst as fast as the feasible input
    _within(robot, _as_read(again, 1001))
    third = sd.retime(robot, _as_read(again, 1001))
    assert third.duration <= again.duration * 1.005  # within 0.5 % of its feasible input (see the report)
    np.testing.assert_allclose(third.q[[0, -1]], points[[0, -1]], atol=1e-6)


@pytest.mark.parametrize("kind", ["quintic", "spline"])
def test_check_task_of_a_feasible_waypoint_motion_gives_a_timing(kind):
    for robot, points in _arms():
        for scale in (1.0, 3.0):
            motion = tj.waypoints(points, [scale, scale], kind=kind)
            for given in (motion, _as_read(motion, 301)):
                report = sd.check_task(robot, given)
                assert report.feasible
                assert "no timing holds" not in str(report), (robot.name, kind, scale, str(report))
                assert report.fastest_duration <= given.t[-1] * (1 + 1e-9)
                _within(robot, _as_read(report.fastest, 1001))
