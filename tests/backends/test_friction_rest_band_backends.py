"""Coulomb friction's zero-rate band on both backends: the compiled C (``sd_sign``) and the Python tape
give a round-off rate (1e-16) no Coulomb term and a rate just above the band (2e-9) the full one, one
state and batches, inverse and forward dynamics and the regressor alike."""

from __future__ import annotations

import numpy as np
from support.friction import ABOVE, COULOMB, RATES, ROUND_OFF, expected_friction, friction_robot

import spacedyn as sd
from spacedyn.backends import compiled as cb

Q = np.array([0.4, 0.15])


def _results(arm):
    q = np.tile(Q, (len(RATES), 1))
    zero = np.zeros_like(q)
    held = sd.inverse_dynamics(arm, Q, [0, 0], [0, 0])
    return {
        "one state, round-off": sd.inverse_dynamics(arm, Q, [ROUND_OFF, -ROUND_OFF], [0, 0]) - held,
        "one state, above": sd.inverse_dynamics(arm, Q, [ABOVE, -ABOVE], [0, 0]) - held,
        "batch": sd.inverse_dynamics(arm, q, RATES, zero) - sd.inverse_dynamics(arm, q, zero, zero),
        "fd held": sd.forward_dynamics(arm, Q, [ROUND_OFF, ROUND_OFF], sd.gravity_torques(arm, Q)),
        "Y": sd.regressor(arm, q, RATES, zero, friction=True),
    }


def _check(results, arm, backend):
    n = arm.dof
    np.testing.assert_allclose(results["one state, round-off"], [0, 0], atol=1e-12, err_msg=backend)
    np.testing.assert_allclose(results["one state, above"], [COULOMB[0], -COULOMB[1]], atol=1e-8, err_msg=backend)
    np.testing.assert_allclose(results["batch"], expected_friction(RATES), atol=1e-8, err_msg=backend)
    np.testing.assert_allclose(results["fd held"], [0, 0], atol=1e-9, err_msg=backend)
    moving = np.where(np.abs(RATES) > 1e-9, np.sign(RATES), 0.0)
    for j in range(n):
        np.testing.assert_array_equal(results["Y"][:, j, 10 * n + 2 * j + 1], moving[:, j], err_msg=backend)


def test_the_compiled_backend_and_the_python_tape_apply_the_band(compiled):
    arm = friction_robot()
    _check(_results(arm), arm, "compiled")
    functions = cb.backend_info(arm)["functions"]
    assert functions["tau"] == functions["fd"] == "compiled", functions
    cb.set_backend("python")
    assert cb.backend_info()["backend"] == "python"
    _check(_results(arm), arm, "Python tape")

