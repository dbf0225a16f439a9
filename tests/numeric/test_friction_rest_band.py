"""Coulomb friction's zero-rate band in the numeric functions: a rate of round-off (1e-16 rad/s or m/s,
a held joint read from a CSV) has no Coulomb term, a rate just above the band (2e-9) the full one, in
inverse_dynamics (one state, a batch), friction_torques, newton_euler, forward_dynamics and the
regressor's Coulomb columns."""

from __future__ import annotations

import numpy as np
import pytest
from support.friction import ABOVE, COULOMB, RATES, ROUND_OFF, expected_friction, friction_robot

import spacedyn as sd
from spacedyn.core.scalars import REST_BAND, rest_sign, rest_sign_array

Q = np.array([0.4, 0.15])


def test_the_band_is_one_documented_constant():
    assert REST_BAND == 1e-9
    assert [rest_sign(x) for x in (0.0, 1e-16, -1e-9, 1e-9, 2e-9, -2e-9, 3.0)] == [0, 0, 0, 0, 1, -1, 1]
    np.testing.assert_array_equal(rest_sign_array([0.0, -1e-16, 1e-9, 2e-9, -2e-9]), [0, 0, 0, 1, -1])


def test_inverse_dynamics_of_a_round_off_rate_has_no_coulomb_torque_one_state():
    arm = friction_robot()
    held = sd.inverse_dynamics(arm, Q, [0, 0], [0, 0])
    np.testing.assert_allclose(held, sd.gravity_torques(arm, Q), atol=1e-12)
    for qd in ([ROUND_OFF, ROUND_OFF], [-ROUND_OFF, ROUND_OFF]):
        np.testing.assert_allclose(sd.inverse_dynamics(arm, Q, qd, [0, 0]), held, atol=1e-12)


@pytest.mark.parametrize("sign", [1, -1])
def test_a_rate_just_above_the_band_gets_the_full_coulomb_term(sign):
    arm = friction_robot()
    held = sd.inverse_dynamics(arm, Q, [0, 0], [0, 0])
    qd = [sign * ABOVE, sign * ABOVE]
    np.testing.assert_allclose(sd.inverse_dynamics(arm, Q, qd, [0, 0]) - held, sign * np.asarray(COULOMB),
                               atol=1e-8)


def test_batches_apply_the_band_as_one_state_does():
    arm = friction_robot()
    q = np.tile(Q, (len(RATES), 1))
    zero = np.zeros_like(q)
    tau = sd.inverse_dynamics(arm, q, RATES, zero) - sd.inverse_dynamics(arm, q, zero, zero)
    np.testing.assert_allclose(tau, expected_friction(RATES), atol=1e-8)
    np.testing.assert_allclose(sd.friction_torques(arm, RATES), expected_friction(RATES), atol=1e-15)
    for k, qd in enumerate(RATES):
        np.testing.assert_allclose(sd.friction_torques(arm, qd), expected_friction(qd), atol=1e-15)
        np.testing.assert_allclose(sd.inverse_dynamics(arm, q[k], qd, zero[k]), tau[k] + sd.gravity_torques(arm, Q),
                                   atol=1e-12)


def test_newton_euler_and_forward_dynamics_apply_the_band():
    arm = friction_robot()
    assert np.abs(sd.newton_euler(arm, Q, [ROUND_OFF, -ROUND_OFF], [0, 0]).friction).max() < 1e-15
    # held at rest with tau = G(q): no Coulomb term pushes back, so the arm stays (qdd = 0)
    G = sd.gravity_torques(arm, Q)
    np.testing.assert_allclose(sd.forward_dynamics(arm, Q, [ROUND_OFF, ROUND_OFF], G), [0, 0], atol=1e-9)


def test_the_regressor_coulomb_columns_apply_the_band():
    arm = friction_robot()
    n = arm.dof
    q = np.tile(Q, (len(RATES), 1))
    Y = sd.regressor(arm, q, RATES, np.zeros_like(q), friction=True)
    moving = np.where(np.abs(RATES) > 1e-9, np.sign(RATES), 0.0)
    for j in range(n):
        np.testing.assert_array_equal(Y[:, j, 10 * n + 2 * j + 1], moving[:, j])
        np.testing.assert_array_equal(Y[:, j, 10 * n + 2 * j], RATES[:, j])
    one = sd.regressor(arm, Q, [ROUND_OFF, -ABOVE], [0, 0], friction=True)
    assert one[0, 10 * n + 1] == 0.0 and one[1, 10 * n + 3] == -1.0
    # and Y pi reproduces inverse_dynamics, friction included
    pi = arm.standard_parameters(friction=True)
    tau = sd.inverse_dynamics(arm, q, RATES, np.zeros_like(q))
    np.testing.assert_allclose(Y @ pi, tau, atol=1e-10)
