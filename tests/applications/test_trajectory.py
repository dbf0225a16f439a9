"""spacedyn.trajectory: rest-to-rest quintics, synchronised trapezoids, waypoints, motions from samples.

Derivatives are checked against closed forms written here independently (expanded polynomials, the
trapezoid's textbook timing) and against numerical differentiation (np.gradient on a fine grid)."""

import dataclasses
import math
import re

import numpy as np
import pytest

from spacedyn import trajectory as tr
from spacedyn.trajectory import Motion

Q0 = np.array([0.2, -1.0, 0.5])
Q1 = np.array([1.4, 0.5, 0.5 - 0.3])


# ------------------------------------------------------------------------------------------ quintic

def test_quintic_endpoints_and_rest_at_both_ends():
    m = tr.quintic(Q0, Q1, 2.5)
    assert isinstance(m, Motion) and len(m) == 200 and m.dof == 3 and m.duration == 2.5
    assert m.t[0] == 0 and m.t[-1] == 2.5
    np.testing.assert_array_equal(m.q[0], Q0)
    np.testing.assert_array_equal(m.q[-1], Q1)
    for row in (0, -1):
        np.testing.assert_allclose(m.qd[row], 0, atol=1e-15)
        np.testing.assert_allclose(m.qdd[row], 0, atol=1e-15)
    assert "quintic" in m.description and "2.5 s" in m.description


def test_quintic_matches_the_expanded_polynomial():
    T = 1.7
    m = tr.quintic(Q0, Q1, T, samples=57)
    # s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5, coefficients highest first; derivatives by np.polyder
    s = np.array([6, -15, 10, 0, 0, 0], dtype=float)
    tau = m.t / T
    dq = Q1 - Q0
    np.testing.assert_allclose(m.q, Q0 + np.outer(np.polyval(s, tau), dq), atol=1e-14)
    np.testing.assert_allclose(m.qd, np.outer(np.polyval(np.polyder(s), tau), dq) / T, atol=1e-13)
    np.testing.assert_allclose(m.qdd, np.outer(np.polyval(np.polyder(s, 2), tau), dq) / T ** 2, atol=1e-12)


def test_quintic_derivatives_against_numerical_differentiation():
    m = tr.quintic(Q0, Q1, 2.0, samples=20001)
    np.testing.assert_allclose(np.gradient(m.q, m.t, axis=0, edge_order=2), m.qd, atol=1e-5)
    np.testing.assert_allclose(np.gradient(m.qd, m.t, axis=0, edge_order=2), m.qdd, atol=1e-4)


def test_quintic_peak_rate_and_acceleration_formulas():
    T = 3.0
    m = tr.quintic(Q0, Q1, T, samples=30001)
    D = np.abs(Q1 - Q0)
    np.testing.assert_allclose(np.abs(m.qd).max(axis=0), 15 / 8 * D / T, rtol=1e-8)
    np.testing.assert_allclose(np.abs(m.qdd).max(axis=0), 10 / np.sqrt(3) * D / T ** 2, rtol=1e-6)
    # exactly at the instants where the peaks are
    peaks = m.sample([(3 - np.sqrt(3)) / 6 * T, T / 2])
    np.testing.assert_allclose(np.abs(peaks.qdd[0]), 10 / np.sqrt(3) * D / T ** 2, rtol=1e-12)
    np.testing.assert_allclose(np.abs(peaks.qd[1]), 15 / 8 * D / T, rtol=1e-14)


def test_fastest_quintic_duration_respects_limits_with_equality_for_the_limiting_joint():
    vmax, amax = np.array([1.0, 2.0, 1.0]), np.array([4.0, 0.5, 4.0])
    T = tr.fastest_quintic_duration(Q0, Q1, vmax, amax)
    D = np.abs(Q1 - Q0)
    per_joint = np.maximum(15 / 8 * D / vmax, np.sqrt(10 / np.sqrt(3) * D / amax))
    assert T == pytest.approx(per_joint.max(), rel=1e-15)
    assert np.argmax(per_joint) == 1  # joint 2, limited by its acceleration
    m = tr.quintic(Q0, Q1, vmax=vmax, amax=amax)
    assert m.duration == T and "fastest" in m.description
    peaks = m.sample([(3 - np.sqrt(3)) / 6 * T, T / 2])
    assert (np.abs(peaks.qdd[0]) <= amax * (1 + 1e-12)).all()
    assert (np.abs(peaks.qd[1]) <= vmax * (1 + 1e-12)).all()
    assert abs(peaks.qdd[0, 1]) == pytest.approx(amax[1], rel=1e-12)
    # velocity-limited case: the limiting joint reaches vmax at mid-time
    T_v = tr.fastest_quintic_duration([0.0, 0.0], [3.0, 1.0], vmax=1.0, amax=100.0)
    assert T_v == pytest.approx(15 / 8 * 3.0)
    m = tr.quintic([0.0, 0.0], [3.0, 1.0], vmax=1.0, amax=100.0)
    assert m.sample(T_v / 2).qd[0] == pytest.approx(1.0, rel=1e-14)
    # one limit only
    assert tr.fastest_quintic_duration(0.0, 2.0, vmax=0.5) == pytest.approx(7.5)
    assert tr.fastest_quintic_duration(0.0, 2.0, amax=0.5) == pytest.approx(math.sqrt(10 / math.sqrt(3) * 4))


def test_quintic_duration_too_short_for_the_limits_names_the_joint():
    with pytest.raises(ValueError, match=r"too short for joint 2 .*peak rate 2\.8125 > vmax 1.*shortest duration "
                                         r"within the limits is 2\.8125 s"):
        tr.quintic([0, 0], [0.1, 1.5], duration=1.0, vmax=1.0)
    m = tr.quintic([0, 0], [0.1, 1.5], duration=2.8125, vmax=1.0)  # the printed minimum works
    assert np.abs(m.qd).max() <= 1.0


# ------------------------------------------------------------------------------------------ trapezoid

def test_trapezoid_limiting_joint_reaches_vmax_and_accelerations_stay_within_amax():
    q0, q1 = np.array([0.0, 0.0, 1.0]), np.array([2.0, -1.0, 1.0])
    vmax, amax = 1.0, 2.0
    m = tr.trapezoidal(q0, q1, vmax, amax, samples=2001)
    # joint 1: 2 rad at 1 rad/s after 0.5 s of acceleration: T = 2/1 + 1/2
    assert m.duration == pytest.approx(2.5, rel=1e-15)
    assert np.abs(m.qd[:, 0]).max() == pytest.approx(vmax, rel=1e-14)
    assert (np.abs(m.qd) <= vmax * (1 + 1e-12)).all()
    assert (np.abs(m.qdd) <= amax * (1 + 1e-12)).all()
    assert np.abs(m.qdd[:, 0]).max() == pytest.approx(amax, rel=1e-14)
    np.testing.assert_array_equal(m.q[0], q0)
    np.testing.assert_allclose(m.q[-1], q1, atol=1e-15)
    np.testing.assert_allclose(m.qd[[0, -1]], 0, atol=1e-15)
    np.testing.assert_array_equal(m.q[:, 2], 1.0)  # a joint that does not move stays still
    assert np.abs(m.qd[:, 2]).max() == 0 and np.abs(m.qdd[:, 2]).max() == 0
    assert tr.fastest_trapezoidal_duration(q0, q1, vmax, amax) == m.duration


def test_trapezoid_other_joints_are_slowed_down_to_finish_together():
    q0, q1 = np.zeros(3), np.array([2.0, -1.0, 0.1])
    m = tr.trapezoidal(q0, q1, vmax=1.0, amax=2.0, samples=4001)
    T = m.duration
    before = m.sample(T * (1 - 1e-3))
    # every moving joint is still moving just before the end, and all are at rest at q1 at the end
    assert (np.abs(before.qd) > 0).all() and (np.abs(before.q - q1) > 0).all()
    end = m.sample(T)
    np.testing.assert_allclose(end.q, q1, atol=1e-15)
    np.testing.assert_array_equal(end.qd[0], 0)
    # joint 2 alone would take 1.5 s (trapezoid), joint 3 alone 2 sqrt(0.1/2) s (triangle);
    # slowed to 2.5 s with their shape kept: peak rates x t/T, accelerations x (t/T)^2
    for j, t_alone, v_alone in ((1, 1.5, 1.0), (2, 2 * math.sqrt(0.05), math.sqrt(0.1 * 2))):
        assert np.abs(m.qd[:, j]).max() == pytest.approx(v_alone * t_alone / T, rel=1e-12)
        assert np.abs(m.qdd[:, j]).max() == pytest.approx(2.0 * (t_alone / T) ** 2, rel=1e-12)


def test_trapezoid_triangular_when_vmax_is_not_reached():
    # 0.25 rad with amax 1: vmax 1 would need 1 rad; a triangle of 2 sqrt(0.25) = 1 s, peak 0.5 rad/s
    m = tr.trapezoidal([0.0], [0.25], vmax=1.0, amax=1.0, samples=1001)
    assert m.duration == pytest.approx(1.0, rel=1e-15)
    assert np.abs(m.qd).max() == pytest.approx(0.5, rel=1e-14)
    assert m.sample(0.5).qd[0] == pytest.approx(0.5, rel=1e-15)
    assert np.abs(m.qd).max() < 1.0
    # no cruise: the acceleration is +amax, then -amax
    assert set(np.unique(m.qdd)) <= {1.0, -1.0, 0.0}
    assert (m.qdd[m.t < 0.5] == 1.0).all() and (m.qdd[(m.t >= 0.5) & (m.t < 1.0)] == -1.0).all()


def test_trapezoid_integral_of_rate_is_the_displacement():
    q0, q1 = np.array([0.3, -0.2]), np.array([-1.1, 2.4])
    m = tr.trapezoidal(q0, q1, vmax=[1.2, 0.8], amax=[3.0, 1.0], duration=6.0, samples=3001)
    np.testing.assert_allclose(np.trapezoid(m.qd, m.t, axis=0), q1 - q0, atol=1e-5)
    np.testing.assert_allclose(np.trapezoid(m.qdd, m.t, axis=0), 0, atol=1e-2)
    np.testing.assert_allclose(np.gradient(m.q, m.t, axis=0, edge_order=2), m.qd, atol=2e-3)


def test_trapezoid_switching_instants_take_the_phase_they_start():
    # 2 rad, vmax 1, amax 2: accelerate 0 - 0.5 s, cruise 0.5 - 2 s, decelerate 2 - 2.5 s
    m = tr.trapezoidal([0.0], [2.0], vmax=1.0, amax=2.0)
    s = m.sample([0.0, 0.25, 0.5, 1.0, 2.0, 2.25, 2.5])
    np.testing.assert_array_equal(s.qdd[:, 0], [2.0, 2.0, 0.0, 0.0, -2.0, -2.0, 0.0])
    np.testing.assert_allclose(s.qd[:, 0], [0, 0.5, 1, 1, 1, 0.5, 0], atol=1e-15)
    np.testing.assert_allclose(s.q[:, 0], [0, 0.0625, 0.25, 0.75, 1.75, 1.9375, 2.0], atol=1e-15)


def test_trapezoid_duration_infeasible_names_the_joint_and_the_minimum():
    with pytest.raises(ValueError, match=r"duration 2 s is too short for joint 2: .* at least 2\.5 s"):
        tr.trapezoidal([0, 0], [0.5, -2.0], vmax=1.0, amax=2.0, duration=2.0)
    with pytest.raises(ValueError, match=r"joint 3: .*at least 3\.27728 s; joint 1 cannot finish"):
        tr.trapezoidal([0, 0, 0], [2.0, 0.1, 3.0], vmax=[1, 1, 1.1], amax=[2, 2, 2], duration=2.0)
    tr.trapezoidal([0, 0, 0], [2.0, 0.1, 3.0], vmax=[1, 1, 1.1], amax=[2, 2, 2], duration=3.27728)


def test_trapezoid_longer_duration_scales_the_limiting_joint_down():
    m = tr.trapezoidal([0.0], [2.0], vmax=1.0, amax=2.0, duration=5.0, samples=2001)
    assert m.duration == 5.0
    assert np.abs(m.qd).max() == pytest.approx(2.5 / 5.0, rel=1e-12)
    assert np.abs(m.qdd).max() == pytest.approx(2.0 * (2.5 / 5.0) ** 2, rel=1e-12)
    np.testing.assert_allclose(m.q[-1], 2.0)


# ------------------------------------------------------------------------------------------ waypoints

POINTS = np.array([[0.0, 0.0], [1.0, 0.5], [0.4, -1.0], [1.5, -0.2]])


@pytest.mark.parametrize("kind", ["quintic", "trapezoidal"])
def test_waypoints_rest_at_every_waypoint(kind):
    durations = [1.5, 2.0, 2.5]
    m = tr.waypoints(POINTS, durations, kind=kind, vmax=2.0, amax=4.0, samples_per_segment=51)
    assert len(m) == 3 * 50 + 1
    rows = np.arange(4) * 50
    np.testing.assert_allclose(m.t[rows], [0, 1.5, 3.5, 6.0], atol=1e-15)
    np.testing.assert_allclose(m.q[rows], POINTS, atol=1e-14)
    np.testing.assert_allclose(m.qd[rows], 0, atol=1e-14)
    if kind == "quintic":
        np.testing.assert_allclose(m.qdd[rows], 0, atol=1e-14)
    assert "through 4 waypoints" in m.description and "6 s" in m.description
    # the exact form agrees with the samples, and between waypoints the arm moves
    again = m.sample(m.t)
    np.testing.assert_allclose(again.q, m.q, atol=1e-14)
    np.testing.assert_allclose(again.qdd, m.qdd, atol=1e-12)
    assert np.abs(m.qd[25]).max() > 0.1
    # the final instant is at rest even when the cumulative sum of the durations falls short of the last
    # one by round-off (0.7 + 0.1 + 0.3 - (0.7 + 0.1) < 0.3)
    end = tr.waypoints(POINTS, [0.7, 0.1, 0.3], kind=kind, vmax=50.0, amax=2000.0, samples_per_segment=5)
    np.testing.assert_array_equal(end.q[-1], POINTS[-1])
    np.testing.assert_array_equal(end.qd[-1], 0)
    np.testing.assert_array_equal(end.qdd[-1], 0)


def test_waypoints_fastest_segments_respect_the_limits():
    vmax, amax = np.array([1.0, 0.6]), np.array([2.0, 3.0])
    m = tr.waypoints(POINTS, vmax=vmax, amax=amax, samples_per_segment=2001)
    expected = [tr.fastest_quintic_duration(a, b, vmax, amax) for a, b in zip(POINTS[:-1], POINTS[1:])]
    assert m.duration == pytest.approx(sum(expected), rel=1e-14)
    assert (np.abs(m.qd) <= vmax * (1 + 1e-12)).all() and (np.abs(m.qdd) <= amax * (1 + 1e-12)).all()
    t = tr.waypoints(POINTS, kind="trapezoidal", vmax=vmax, amax=amax, samples_per_segment=2001)
    expected = [tr.fastest_trapezoidal_duration(a, b, vmax, amax) for a, b in zip(POINTS[:-1], POINTS[1:])]
    assert t.duration == pytest.approx(sum(expected), rel=1e-14)
    assert (np.abs(t.qd) <= vmax * (1 + 1e-12)).all() and (np.abs(t.qdd) <= amax * (1 + 1e-12)).all()
    # in each segment a joint reaches a limit (the one that sets the segment's time)
    for k in range(3):
        seg = slice(k * 2000, (k + 1) * 2000)
        assert np.isclose(np.abs(t.qd[seg]) / vmax, 1, rtol=1e-12).any() or \
            np.isclose(np.abs(t.qdd[seg]) / amax, 1, rtol=1e-12).any()


def test_waypoints_spline_passes_through_with_continuous_rate():
    durations = [1.0, 1.5, 1.2]
    m = tr.waypoints(POINTS, durations, kind="spline", samples_per_segment=2001)
    rows = np.arange(4) * 2000
    np.testing.assert_allclose(m.q[rows], POINTS, atol=1e-12)
    np.testing.assert_allclose(m.qd[[0, -1]], 0, atol=1e-12)
    np.testing.assert_allclose(m.qdd[[0, -1]], 0, atol=1e-10)
    assert np.abs(m.qd[rows[1:-1]]).min() > 1e-3  # it does not stop at the inner waypoints
    # exact derivatives, continuous: against numerical differentiation of q, across the waypoints too
    np.testing.assert_allclose(np.gradient(m.q, m.t, axis=0, edge_order=2), m.qd, atol=2e-5)
    np.testing.assert_allclose(np.gradient(m.qd, m.t, axis=0, edge_order=2), m.qdd, atol=2e-3)
    eps = 1e-9
    left, right = m.sample([2.5 - eps, 2.5 + eps]).qdd
    np.testing.assert_allclose(left, right, atol=1e-6)


def test_waypoints_spline_with_two_points_is_the_quintic():
    s = tr.waypoints(POINTS[:2], [2.0], kind="spline", samples_per_segment=101)
    q = tr.quintic(POINTS[0], POINTS[1], 2.0, samples=101)
    np.testing.assert_allclose(s.q, q.q, atol=1e-12)
    np.testing.assert_allclose(s.qd, q.qd, atol=1e-12)
    np.testing.assert_allclose(s.qdd, q.qdd, atol=1e-11)


def test_waypoints_spline_stretched_to_the_limits():
    vmax, amax = 1.0, 2.0
    m = tr.waypoints(POINTS, kind="spline", vmax=vmax, amax=amax, samples_per_segment=4001)
    v, a = np.abs(m.qd).max(), np.abs(m.qdd).max()
    assert v <= vmax * (1 + 1e-9) and a <= amax * (1 + 1e-9)
    assert v == pytest.approx(vmax, rel=1e-5) or a == pytest.approx(amax, rel=1e-5)
    np.testing.assert_allclose(m.q[np.arange(4) * 4000], POINTS, atol=1e-12)
    with pytest.raises(ValueError, match=r"the spline is too fast for joint \d \(peak .* respects the limits"):
        tr.waypoints(POINTS, [0.3, 0.3, 0.3], kind="spline", vmax=vmax, amax=amax)


def test_waypoints_bad_inputs():
    with pytest.raises(ValueError, match="at least 2 points; got 1"):
        tr.waypoints([[0.0, 1.0]], [1.0])
    with pytest.raises(ValueError, match=r"durations has shape \(2,\); expected \(3,\)"):
        tr.waypoints(POINTS, [1.0, 2.0])
    with pytest.raises(ValueError, match="durations: segment 2 has 0.0; every duration must be a positive"):
        tr.waypoints(POINTS, [1.0, 0.0, 1.0])
    with pytest.raises(ValueError, match="give durations"):
        tr.waypoints(POINTS)
    with pytest.raises(ValueError, match=r"segment 2 \(waypoint 2 to 3\): the waypoints are equal"):
        tr.waypoints([[0.0], [1.0], [1.0]], vmax=1.0, amax=1.0)
    with pytest.raises(ValueError, match="kind must be"):
        tr.waypoints(POINTS, [1, 1, 1], kind="cubic")
    with pytest.raises(ValueError, match="'trapezoidal' needs both vmax"):
        tr.waypoints(POINTS, [1, 1, 1], kind="trapezoidal")
    with pytest.raises(ValueError, match=r"points: waypoint 3, joint 2 is nan"):
        tr.waypoints([[0, 0], [1, 1], [2, np.nan]], [1, 1])
    with pytest.raises(ValueError, match=r"segment 2 \(waypoint 2 to 3\): duration 0.5 s is too short for joint 2"):
        tr.waypoints(POINTS, [5.0, 0.5, 5.0], vmax=1.0, amax=1.0)
    with pytest.raises(ValueError, match=r"segment 3 \(waypoint 3 to 4\): duration 1 s is too short for joint 1"):
        tr.waypoints(POINTS, [5.0, 5.0, 1.0], kind="trapezoidal", vmax=1.0, amax=1.0)
    with pytest.raises(ValueError, match="samples_per_segment must be a whole number >= 2"):
        tr.waypoints(POINTS, [1, 1, 1], samples_per_segment=1)


# ------------------------------------------------------------------------------------------ from samples

def _smooth(t):
    """Positions, rates, accelerations of a known smooth motion of two joints."""
    q = np.c_[np.sin(2 * t), 0.3 * t ** 2 + np.cos(t)]
    qd = np.c_[2 * np.cos(2 * t), 0.6 * t - np.sin(t)]
    qdd = np.c_[-4 * np.sin(2 * t), 0.6 - np.cos(t)]
    return q, qd, qdd


def test_from_samples_recovers_rates_and_accelerations_of_a_smooth_motion():
    t = np.linspace(0.0, 3.0, 301)
    q, qd, qdd = _smooth(t)
    m = tr.from_samples(t, q)
    np.testing.assert_array_equal(m.q, q)  # positions kept as given
    np.testing.assert_allclose(m.qd, qd, atol=1e-6)
    np.testing.assert_allclose(m.qdd, qdd, atol=1e-4)
    assert "rates and accelerations from a smoothing spline of the positions" in m.description
    # uneven sampling
    t = np.sort(np.random.default_rng(3).uniform(0.0, 3.0, 400))
    q, qd, qdd = _smooth(t)
    m = tr.from_samples(t, q)
    np.testing.assert_allclose(m.qd, qd, atol=1e-5)
    np.testing.assert_allclose(m.qdd, qdd, atol=1e-2)


def test_from_samples_smooths_noisy_positions():
    t = np.linspace(0.0, 3.0, 400)
    q, qd, qdd = _smooth(t)
    noisy = q + 1e-4 * np.random.default_rng(0).standard_normal(q.shape)
    inner = slice(40, -40)
    m = tr.from_samples(t, noisy)
    assert np.abs(m.qd - qd)[inner].max() < 5e-3
    assert np.abs(m.qdd - qdd)[inner].max() < 0.1
    raw = tr.from_samples(t, noisy, noise=0)  # interpolating the noise: far worse accelerations
    assert np.abs(raw.qdd - qdd)[inner].max() > 10 * np.abs(m.qdd - qdd)[inner].max()


def test_from_samples_keeps_given_rates_and_accelerations():
    t = np.linspace(0.0, 3.0, 301)
    q, qd, qdd = _smooth(t)
    qd_given, qdd_given = qd + 0.01, qdd - 0.02  # deliberately not the derivatives of q
    m = tr.from_samples(t, q, qd_given, qdd_given)
    np.testing.assert_array_equal(m.qd, qd_given)
    np.testing.assert_array_equal(m.qdd, qdd_given)
    assert "rates and accelerations as given" in m.description
    drifting = qd + 0.01 * t[:, None]  # rates whose derivative is qdd + 0.01, not the positions' qdd
    m = tr.from_samples(t, q, qd=drifting)
    np.testing.assert_array_equal(m.qd, drifting)
    np.testing.assert_allclose(m.qdd, qdd + 0.01, atol=1e-4)  # from the given rates
    assert "accelerations from a smoothing spline of the given rates" in m.description
    m = tr.from_samples(t, q, qdd=qdd_given)
    np.testing.assert_allclose(m.qd, qd, atol=1e-6)
    np.testing.assert_array_equal(m.qdd, qdd_given)
    with pytest.raises(ValueError, match="no exact form between its samples"):
        m.sample(1.0)


def test_from_samples_bad_inputs_name_row_and_joint():
    t = np.linspace(0.0, 1.0, 10)
    q = np.zeros((10, 3))
    with pytest.raises(ValueError, match=r"t must be strictly increasing: row 5 \(0\.333333333 s\) is not after row 4"):
        tr.from_samples(np.r_[t[:4], t[3], t[5:]], q)
    bad = q.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"q: row 3, joint 2 is nan, not a finite number"):
        tr.from_samples(t, bad)
    bad = q.copy()
    bad[6, 2] = np.inf
    with pytest.raises(ValueError, match=r"qdd: row 7, joint 3 is inf"):
        tr.from_samples(t, q, q, bad)
    with pytest.raises(ValueError, match=r"t: row 2 is nan"):
        tr.from_samples(np.r_[0.0, np.nan, t[2:]], q)
    with pytest.raises(ValueError, match="q has 9 rows but t has 10"):
        tr.from_samples(t, q[:9])
    with pytest.raises(ValueError, match=r"qd has 2 joints \(columns\) but q has 3"):
        tr.from_samples(t, q, q[:, :2])
    with pytest.raises(ValueError, match=r"q has shape \(10,\); expected \(N, n\).*q\[:, None\]"):
        tr.from_samples(t, q[:, 0])
    with pytest.raises(ValueError, match="at least 2 are needed"):
        tr.from_samples([0.0], [[1.0]])
    with pytest.raises(TypeError, match="text is never evaluated"):
        tr.from_samples(t, [["1"]] * 10)
    with pytest.raises(ValueError, match=r"noise must be a finite number >= 0 \[rad or m\]: joint 2"):
        tr.from_samples(t, q, noise=[0, -1, 0])


# ------------------------------------------------------------------------------------------ Motion, inputs

def test_motion_is_frozen_and_samples_exactly():
    m = tr.quintic([0.0], [1.0], 2.0, samples=5)
    with pytest.raises(dataclasses.FrozenInstanceError):
        m.q = None
    with pytest.raises(ValueError):
        m.q[0, 0] = 3.0  # read-only arrays
    assert re.fullmatch(r"Motion\(5 samples, 1 joint, 2 s: rest-to-rest quintic, 2 s\)", repr(m))
    s = m.sample([0.3, 1.1])
    assert len(s) == 2 and s.description == m.description
    tau = np.array([0.15, 0.55])
    np.testing.assert_allclose(s.q[:, 0], 10 * tau ** 3 - 15 * tau ** 4 + 6 * tau ** 5, rtol=1e-14)
    with pytest.raises(ValueError, match=r"row 1 \(2\.5 s\) is outside the motion, \[0, 2\] s"):
        m.sample(2.5)
    with pytest.raises(ValueError, match="strictly increasing"):
        m.sample([1.0, 0.5])
    direct = Motion(m.t, m.q, m.qd, m.qdd, "by hand")
    with pytest.raises(ValueError, match="no exact form"):
        direct.sample(1.0)
    with pytest.raises(ValueError, match=r"qd has shape \(5, 2\); expected \(5, 1\)"):
        Motion(m.t, m.q, np.zeros((5, 2)), m.qdd)


def test_bad_inputs_raise_clear_messages():
    with pytest.raises(ValueError, match="q0: joint 2 is nan"):
        tr.quintic([0, np.nan], [1, 1], 1.0)
    with pytest.raises(ValueError, match="q1 has 3 joints but the start has 2"):
        tr.quintic([0, 0], [1, 1, 1], 1.0)
    with pytest.raises(ValueError, match=r"duration must be a positive finite number \[s\], got -1"):
        tr.quintic([0], [1], -1.0)
    with pytest.raises(ValueError, match="duration must be a positive finite number"):
        tr.trapezoidal([0], [1], 1.0, 1.0, duration=np.inf)
    with pytest.raises(ValueError, match=r"vmax must be a positive finite number \[rad/s or m/s\]: joint 2 has 0"):
        tr.trapezoidal([0, 0], [1, 1], [1.0, 0.0], 1.0)
    with pytest.raises(ValueError, match=r"amax must be a positive finite number \[rad/s\^2 or m/s\^2\] is -2"):
        tr.fastest_quintic_duration([0], [1], 1.0, -2.0)
    with pytest.raises(ValueError, match=r"vmax has shape \(3,\); expected one number or one per joint, \(2,\)"):
        tr.trapezoidal([0, 0], [1, 1], [1, 1, 1], 1.0)
    with pytest.raises(ValueError, match="give a duration"):
        tr.quintic([0], [1])
    with pytest.raises(ValueError, match="q0 and q1 are equal"):
        tr.quintic([1, 2], [1, 2], vmax=1.0)
    with pytest.raises(ValueError, match="samples must be a whole number >= 2, got 1"):
        tr.quintic([0], [1], 1.0, samples=1)
    with pytest.raises(ValueError, match="samples must be a whole number"):
        tr.trapezoidal([0], [1], 1.0, 1.0, samples=10.5)
    with pytest.raises(ValueError, match="at most"):
        tr.quintic(np.zeros(7), np.ones(7), 1.0, samples=10 ** 7)
    with pytest.raises(TypeError, match="text is never evaluated"):
        tr.quintic(["0"], [1], 1.0)
    with pytest.raises(ValueError, match="overflow"):
        tr.quintic([0], [1e300], 1e-10)
    # still: a given duration of a motion with no displacement is fine
    m = tr.trapezoidal([1.0, 2.0], [1.0, 2.0], 1.0, 1.0, duration=1.0)
    np.testing.assert_array_equal(m.q, np.tile([1.0, 2.0], (200, 1)))
    assert not m.qd.any() and not m.qdd.any()


def test_sample_of_one_time_gives_one_state_and_of_times_a_motion():
    m = tr.quintic([0.0, 0.0, 0.0], [1.0, -0.5, 2.0], duration=2.0)
    state = m.sample(0.7)
    assert state.q.shape == state.qd.shape == state.qdd.shape == (3,) and state.t == 0.7 and state.dof == 3
    q, qd, qdd = m.sample(np.float64(0.7))                  # unpacks as the three (n,) arrays
    rows = m.sample([0.7, 1.1])
    assert isinstance(rows, tr.Motion) and rows.q.shape == (2, 3) and m.sample([0.7]).q.shape == (1, 3)
    for one, row in zip((q, qd, qdd), (rows.q[0], rows.qd[0], rows.qdd[0])):
        np.testing.assert_array_equal(one, row)
    assert not state.q.flags.writeable
