"""Identification from simulated measurements: exact without noise, within the stated uncertainty with
noise, physically consistent when asked; the payload alone; the excitation trajectory."""

from __future__ import annotations

import re
import warnings
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
from support.chains import chain_robot, joint_mixes
from support.robots import load_quietly, random_payload

import spacedyn as sd
from spacedyn.applications.identification import (
    IdentificationWarning,
    differentiate,
    is_consistent,
    regressor_condition,
)


def with_friction(robot, rng):
    links = [replace(link, viscous=sp.Float(rng.uniform(0.5, 2)), coulomb=sp.Float(rng.uniform(0.2, 1)))
             for link in robot.links]
    return replace(robot, links=tuple(links))


@pytest.fixture(scope="module")
def puma():
    return with_friction(load_quietly("puma560"), np.random.default_rng(3))


@pytest.fixture(scope="module")
def motion():
    arm = load_quietly("planar_2r")
    return sd.excitation_trajectory(arm, period=4, harmonics=3, samples=120, candidates=8, iterations=60)


def states(robot, count, seed):
    rng = np.random.default_rng(seed)
    n = robot.dof
    return rng.uniform(-np.pi, np.pi, (count, n)), rng.normal(0, 1.5, (count, n)), rng.normal(0, 3, (count, n))


def test_identify_exact_without_noise(puma):
    q, qd, qdd = states(puma, 300, 1)
    tau = sd.inverse_dynamics(puma, q, qd, qdd)
    result = sd.identify(puma, q, qd, qdd, tau, friction=True)
    truth = result.base(puma.standard_parameters(friction=True))
    assert len(result.names) == 36 + 12
    np.testing.assert_allclose(result.values, truth, rtol=1e-8, atol=1e-8)
    assert np.all(result.residual_std < 1e-9)
    assert "ZZ1R" in result.names and "FV1" in result.names
    # the full standard set returned reproduces the torques
    Y = sd.regressor(puma, q, qd, qdd, friction=True)
    np.testing.assert_allclose(Y @ result.standard, tau, atol=1e-8)


def test_identify_with_noise_within_uncertainty(puma):
    q, qd, qdd = states(puma, 400, 2)
    rng = np.random.default_rng(7)
    noise = np.array([0.5, 0.8, 0.3, 0.05, 0.05, 0.02])  # per joint [N m]
    tau = sd.inverse_dynamics(puma, q, qd, qdd) + noise * rng.standard_normal(q.shape)
    result = sd.identify(puma, q, qd, qdd, tau, friction=True)
    truth = result.base(puma.standard_parameters(friction=True))
    z = (result.values - truth) / result.std
    assert np.all(np.abs(z) < 4.5), z
    assert 0.4 < np.mean(z ** 2) < 2.0  # the stated std is the actual spread, not far too wide or too narrow
    np.testing.assert_allclose(result.residual_std, noise, rtol=0.15)
    assert result.condition_number > 1
    assert "ZZ1R" in result.table()


def test_consistent_identification_stays_consistent(puma):
    q, qd, qdd = states(puma, 200, 4)
    rng = np.random.default_rng(8)
    tau = sd.inverse_dynamics(puma, q, qd, qdd) + 0.3 * rng.standard_normal(q.shape)
    result = sd.identify(puma, q, qd, qdd, tau, friction=True, consistent=True)
    assert result.consistent
    for i in range(puma.dof):
        assert is_consistent(result.standard[10 * i: 10 * i + 10], tol=1e-12)
    assert np.all(result.standard[60:] >= 0)
    updated = result.updated_robot()
    np.testing.assert_allclose(updated.standard_parameters(friction=True), result.standard, rtol=1e-9, atol=1e-12)
    truth = result.base(puma.standard_parameters(friction=True))
    assert np.all(np.abs(result.values - truth) < 6 * result.std + 1e-6)


def test_identify_from_positions_only(motion):
    arm = load_quietly("planar_2r")
    tau = sd.inverse_dynamics(arm, motion.q, motion.qd, motion.qdd)
    dense = motion.sample(np.linspace(0, motion.duration, 2001))
    tau = sd.inverse_dynamics(arm, dense.q, dense.qd, dense.qdd)
    q, qd, qdd = differentiate(dense.t, dense.q)
    assert np.abs(qd - dense.qd)[20:-20].max() < 1e-3 * np.abs(dense.qd).max()
    # exact torques: the filter's 0.1 % error in qdd is the only error left, and it is said
    with pytest.warns(IdentificationWarning, match=r"rates computed from positions limit the identification.*ZZ1R"):
        result = sd.identify(arm, dense.q, tau=tau, t=dense.t)
    truth = result.base(arm.standard_parameters())
    np.testing.assert_allclose(result.values, truth, rtol=5e-3, atol=5e-4)
    # torque noise well above what the filter costs: the standard deviations cover the error, nothing said
    noisy = tau + 0.05 * np.random.default_rng(4).standard_normal(tau.shape)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentificationWarning)
        result = sd.identify(arm, dense.q, tau=noisy, t=dense.t)
    assert np.all(np.abs(result.values - truth) < 4.5 * result.std)


def test_a_payload_from_positions_says_when_the_filter_limits_it():
    """Sampled at 100 Hz, the 7-sample filter biases qdd by 5e-4: the payload's mass moves by 5 of its
    standard deviations, which count only the torque noise. The warning says so, with a check that
    estimates that bias well (a degree-5 filter)."""
    arm = load_quietly("puma560")
    truth = arm.with_payload(0.8, com=(0.02, 0, 0.05))
    motion = sd.excitation_trajectory(arm, period=8, harmonics=4, payload=True, candidates=4, iterations=0)
    t = np.linspace(0, 8, 801)
    s = motion.sample(t)
    tau = sd.inverse_dynamics(truth, s.q, s.qd, s.qdd) + 0.01 * np.random.default_rng(0).standard_normal(s.q.shape)
    with pytest.warns(IdentificationWarning, match=r"payload's parameters.*moves Mp by") as caught:
        est = sd.identify_payload(arm, (t, s.q), tau)
    moved = float(re.search(r"moves Mp by ([0-9.e-]+)", str(caught[0].message)).group(1))
    exact = sd.identify_payload(arm, (s.q, s.qd, s.qdd), tau)
    assert abs(est.mass - exact.mass) > 3 * exact.mass_std  # the filter's bias, not in the std
    assert moved == pytest.approx(abs(est.mass - exact.mass), rel=0.3)
    assert "no window from 1/4 to 4 times this one passes this check" in str(caught[0].message)
    assert caught[0].message.window is None


def test_the_filter_warning_names_a_window_that_passes():
    """Positions sampled at 250 Hz, filtered over 0.1 s: the filter's bias moves the payload's mass by
    more than its uncertainty. The warning names a window that passes the check; with it there is no
    warning and the payload is found within its uncertainty. (The PUMA without its joint ranges: the
    excitation then keeps within +/- pi rad, the motion these numbers were chosen on; over the file's
    wider ranges of joints 2 and 3 the faster motion calls for a higher-degree filter instead.)"""
    arm = load_quietly("puma560")
    arm = replace(arm, links=tuple(replace(link, limits=None) for link in arm.links))
    truth = arm.with_payload(0.8, com=(0.02, 0, 0.05))
    motion = sd.excitation_trajectory(arm, period=8, harmonics=4, payload=True, candidates=4, iterations=0)
    t = np.arange(0, 8, 0.004)
    s = motion.sample(t)
    rng = np.random.default_rng(5)
    tau = sd.inverse_dynamics(truth, s.q, s.qd, s.qdd) + 0.2 * rng.standard_normal(s.q.shape)
    q = s.q + 1e-5 * rng.standard_normal(s.q.shape)
    with pytest.warns(IdentificationWarning, match=r"payload's parameters.*moves Mp") as caught:
        biased = sd.identify_payload(arm, (t, q), tau, window=0.1)
    assert abs(biased.mass - 0.8) > 4 * biased.mass_std
    found = re.search(r"use a window of [0-9.]+ s \(\d+ samples: window=([0-9.]+), --window \1\)",
                      str(caught[0].message))
    window = float(found[1])
    assert window < 0.1 and caught[0].message.window == window
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentificationWarning)
        est = sd.identify_payload(arm, (t, q), tau, window=window)
    assert abs(est.mass - 0.8) < 4 * est.mass_std
    assert np.all(np.abs(est.com - [0.02, 0, 0.05]) < 4 * est.com_std)


def test_unexcited_parameters_are_reported():
    """Static poses only weigh the arm: the inertias ZZ1R, ZZ2 are not seen."""
    arm = load_quietly("planar_2r")
    q = np.random.default_rng(2).uniform(-3, 3, (50, 2))
    zero = np.zeros_like(q)
    tau = sd.inverse_dynamics(arm, q, zero, zero)
    with pytest.warns(IdentificationWarning, match="do not excite"):
        result = sd.identify(arm, q, zero, zero, tau)
    assert {"ZZ1R", "ZZ2"} <= set(result.unexcited)
    assert "MX1R" not in result.unexcited


def test_identify_payload(puma):
    rng = np.random.default_rng(11)
    truth = random_payload(puma, rng)
    q, qd, qdd = states(puma, 300, 5)
    tau = sd.inverse_dynamics(truth, q, qd, qdd)
    est = sd.identify_payload(puma, (q, qd, qdd), tau)
    p = truth.payload
    assert est.mass == pytest.approx(float(p.mass), rel=1e-9)
    np.testing.assert_allclose(est.com, [float(c) for c in p.com], atol=1e-9)
    np.testing.assert_allclose(est.inertia, np.array(p.inertia, dtype=float), atol=1e-9)
    # with noise: within the stated uncertainty
    noisy = tau + 0.05 * rng.standard_normal(tau.shape)
    est = sd.identify_payload(puma, (q, qd, qdd), noisy)
    assert abs(est.mass - float(p.mass)) < 4.5 * est.mass_std
    assert np.all(np.abs(est.com - np.array([float(c) for c in p.com], dtype=float)) < 4.5 * est.com_std)
    assert np.all(np.abs(est.inertia - np.array(p.inertia, dtype=float)) < 4.5 * est.inertia_std + 1e-12)
    consistent = sd.identify_payload(puma, (q, qd, qdd), noisy, consistent=True)
    assert is_consistent(consistent.parameters)
    assert consistent.updated_robot().payload is not None
    assert "mass" in est.table()


def test_payload_the_planar_arm_cannot_see(motion):
    """A planar arm sees only the payload's mass, its com in the plane and Izz: the rest is reported."""
    arm = load_quietly("planar_2r")
    truth = arm.with_payload(0.7, com=(0.05, 0.02, 0.0))
    tau = sd.inverse_dynamics(truth, motion.q, motion.qd, motion.qdd)
    with pytest.warns(IdentificationWarning):
        est = sd.identify_payload(arm, motion, tau)
    assert est.mass == pytest.approx(0.7, rel=1e-8)
    np.testing.assert_allclose(est.com[:2], [0.05, 0.02], atol=1e-8)
    assert {"XXp", "MZp"} <= set(est.unexcited)


def test_excitation_trajectory(motion):
    arm = load_quietly("planar_2r")
    lower, upper = -np.pi, np.pi
    assert np.all(motion.q >= lower) and np.all(motion.q <= upper)
    assert np.all(np.abs(motion.qd) <= 3) and np.all(np.abs(motion.qdd) <= 20)
    np.testing.assert_allclose(motion.qd[[0, -1]], 0, atol=1e-9)
    np.testing.assert_allclose(motion.q[0], motion.q[-1], atol=1e-9)
    good = regressor_condition(arm, motion.q, motion.qd, motion.qdd)
    assert f"{good:.3g}" in motion.description
    # a poor motion: a small swing of joint 1 only
    poor = sd.trajectory.quintic([0, 0], [0.2, 0.0], duration=2)
    assert regressor_condition(arm, poor.q, poor.qd, poor.qdd) > 20 * good


def test_the_fast_condition_number_is_the_condition_number():
    from spacedyn.applications.identification import _fast_condition
    rng = np.random.default_rng(3)
    U, _ = np.linalg.qr(rng.standard_normal((300, 12)))
    V, _ = np.linalg.qr(rng.standard_normal((12, 12)))
    for top in (1.0, 30.0, 1e4, 1e9, 1e14):  # the last two are past what squaring keeps
        W = U @ np.diag(np.geomspace(top, 1.0, 12)) @ V
        assert _fast_condition(W) == pytest.approx(np.linalg.cond(W), rel=1e-6)
        assert _fast_condition(W) == pytest.approx(top, rel=1e-3)


# ------------------------------------------------------------------------------------------------
# A robot file with friction (issue #24)
# ------------------------------------------------------------------------------------------------

@pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")
@pytest.mark.parametrize("mode", [None, True, False])
def test_the_files_friction_is_fitted_or_held_never_ignored(puma, mode):
    """Noise-free torques of an arm with friction: every inertial base parameter (and the friction) comes
    back to 1e-9 relative whether friction is fitted (None: the default when the file has it; True) or held
    at the file's values (False, said in one warning). Fitting without it, as identify once did, leaves
    the friction torques in the residual and biases the inertial estimates: the last assertion shows
    that bias is large (not round-off), so this test would fail on the old behaviour."""
    q, qd, qdd = states(puma, 300, 11)
    tau = sd.inverse_dynamics(puma, q, qd, qdd)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        result = sd.identify(puma, q, qd, qdd, tau, friction=mode)
    said = [str(w.message) for w in caught if issubclass(w.category, IdentificationWarning)]
    fitted = mode is not False
    assert result.base.friction == fitted
    assert ("FV1" in result.names) == fitted
    truth = result.base(puma.standard_parameters(friction=fitted))
    np.testing.assert_allclose(result.values, truth, rtol=1e-9, atol=1e-9 * np.abs(truth).max())
    if fitted:
        assert said == []
    else:
        assert said == [("friction held fixed at the robot file's values (their torques subtracted before the "
                         "fit); friction=True (--friction) fits it too")]
    fresh = states(puma, 20, 12)
    np.testing.assert_allclose(sd.inverse_dynamics(result.updated_robot(), *fresh),
                               sd.inverse_dynamics(puma, *fresh), rtol=1e-9, atol=1e-9)
    # the old behaviour: the friction columns dropped and nothing subtracted
    base = sd.base_parameters(puma, symbolic=False)
    W = base.regressor(sd.regressor(puma, q, qd, qdd).reshape(-1, 60))
    biased = np.linalg.lstsq(W, tau.reshape(-1), rcond=None)[0]
    assert np.max(np.abs(biased - base(puma.standard_parameters()))) > 1e-2


def test_no_warning_without_friction_in_the_file():
    arm = load_quietly("planar_2r")
    q, qd, qdd = states(arm, 100, 13)
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentificationWarning)
        result = sd.identify(arm, q, qd, qdd, sd.inverse_dynamics(arm, q, qd, qdd), friction=False)
    assert not result.base.friction
    assert not sd.identify(arm, q, qd, qdd, sd.inverse_dynamics(arm, q, qd, qdd)).base.friction


# ------------------------------------------------------------------------------------------------
# Rates from positions: a motion too fast for the sampling rate or the window (issue #24)
# ------------------------------------------------------------------------------------------------

def _fast_motion(rate, f0=3.0, duration=4.0):
    """Two joints: 3 Hz and 0.5 Hz on joint 1, 1 Hz on joint 2, sampled at ``rate`` [Hz], exact rates."""
    t = np.arange(0, duration, 1 / rate)
    w0, w1, w2 = 2 * np.pi * f0, np.pi, 2 * np.pi
    q = np.column_stack([0.5 * np.sin(w0 * t) + 0.3 * np.sin(w1 * t), 0.4 * np.cos(w2 * t)])
    qd = np.column_stack([0.5 * w0 * np.cos(w0 * t) + 0.3 * w1 * np.cos(w1 * t), -0.4 * w2 * np.sin(w2 * t)])
    qdd = np.column_stack([-0.5 * w0 ** 2 * np.sin(w0 * t) - 0.3 * w1 ** 2 * np.sin(w1 * t),
                           -0.4 * w2 ** 2 * np.cos(w2 * t)])
    return t, q, qd, qdd


def _rate_warnings(caught):
    return [str(w.message) for w in caught if "the motion has components up to" in str(w.message)]


def test_a_sampling_rate_too_low_for_the_motion_is_said_with_the_rate_needed():
    """3 Hz sampled at 50 Hz: even the shortest (7-sample) filter misses over 10 % of the accelerations, and the
    fit is biased by several per cent; one warning names the rate needed. Sampled at that rate with the window
    it names, the accelerations are within 1 % and nothing about the rate is said."""
    from spacedyn.applications.identification import highest_frequency

    arm = load_quietly("planar_2r")
    t, q, qd, qdd = _fast_motion(50)
    assert 3.0 <= highest_frequency(t, q) < 4.0  # 3 Hz, to the spectrum's resolution (0.25 Hz over 4 s)
    tau = sd.inverse_dynamics(arm, q, qd, qdd)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        biased = sd.identify(arm, q, tau=tau, t=t)
    said = _rate_warnings(caught)
    assert len(said) == 1 and "\n" not in said[0]
    match = re.search(r"misses by (\d+) %.*sample at ([0-9.]+) Hz or more .*window of ([0-9.e-]+) s or less", said[0])
    assert match, said[0]
    assert re.match(r"the motion has components up to 3\.\d+ Hz, whose accelerations the 7-sample filter "
                    r"\(0\.14 s\) computing them from positions at 50 Hz misses by 1\d %, which biases the fit: "
                    r"sample at", said[0]), said[0]
    exact = sd.identify(arm, q, qd, qdd, tau)
    assert np.max(np.abs(biased.values - exact.values)) > 0.02 * np.max(np.abs(exact.values))
    needed, window = float(match.group(2)), float(match.group(3))
    assert 100 < needed < 400
    t, q, qd, qdd = _fast_motion(needed * 1.01)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sd.identify(arm, q, tau=sd.inverse_dynamics(arm, q, qd, qdd), t=t, window=window)
    assert _rate_warnings(caught) == []
    _, _, qdd_filtered = differentiate(t, q, window)
    inner = slice(20, -20)
    assert np.abs(qdd_filtered - qdd)[inner].max() < 0.012 * np.abs(qdd).max()


def test_a_window_too_long_for_the_motion_is_said_with_the_window_that_resolves_it():
    arm = load_quietly("planar_2r")
    t, q, qd, qdd = _fast_motion(1000)
    tau = sd.inverse_dynamics(arm, q, qd, qdd)
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sd.identify(arm, q, tau=tau, t=t)
    said = _rate_warnings(caught)
    assert len(said) == 1
    window = float(re.search(r"use a window of ([0-9.]+) s or less \(window=", said[0]).group(1))
    assert window < 0.05
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        sd.identify(arm, q, tau=tau, t=t, window=window)
    assert _rate_warnings(caught) == []


# ------------------------------------------------------------------------------------------------
# Random chains of every joint mix (issue #24: an RRPRRR arm came out 73 % off)
# ------------------------------------------------------------------------------------------------

@pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")
@pytest.mark.parametrize("types", joint_mixes())
def test_identified_chains_give_the_torques_of_fresh_states(types):
    """Noise-free torques at 200 random states of a random chain (friction, payload and mount varied with the
    mix): the updated robot's torques on 50 fresh states are the truth's to 1e-8 relative. Before friction was
    fitted by default, a chain with friction in its file came out biased here (0.3 % on PPP, an unphysical
    estimate on RRPRRR): this is the test that catches it."""
    index = joint_mixes().index(types)
    rng = np.random.default_rng(100 + index)
    robot = chain_robot(types, rng, friction=index % 2 == 0, payload=index % 3 == 0, mount=index % 4 < 2)
    q, qd, qdd = states(robot, 200, index)
    result = sd.identify(robot, q, qd, qdd, sd.inverse_dynamics(robot, q, qd, qdd))
    fresh = states(robot, 50, 1000 + index)
    truth = sd.inverse_dynamics(robot, *fresh)
    got = sd.inverse_dynamics(result.updated_robot(), *fresh)
    assert np.abs(got - truth).max() <= 1e-8 * np.abs(truth).max()


def test_excitation_trajectory_keeps_its_torques_within_the_effort_limits():
    # tight drives: the best-conditioned motion is scaled down until every |tau| <= 90 % of the effort
    arm = sd.load_robot("planar_2r").with_limits(effort=[13.0, 4.0])  # unlimited, it needs 14.6 and 3.7 N m
    motion = sd.excitation_trajectory(arm, period=2, harmonics=3, samples=120, candidates=4, iterations=20)
    tau = np.abs(sd.inverse_dynamics(arm, motion.q, motion.qd, motion.qdd))
    assert (tau <= 0.9 * np.array([13.0, 4.0]) * (1 + 1e-9)).all()
    assert np.isclose(tau / [13.0, 4.0], 0.9, rtol=1e-6).any()  # scaled just enough: one joint at 90 %
    assert motion.description.endswith("torques within 90 % of the effort limits")
    fine = motion.sample(np.linspace(0, 2, 2001))
    report = sd.check_task(arm, fine)
    assert report.feasible
