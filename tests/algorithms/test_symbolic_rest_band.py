"""Coulomb friction's zero-rate band in the symbolic model: the closed form writes sympy's sign(qd), and
the numpy functions of ``derive(robot).function`` apply the band as every numeric function does."""

from __future__ import annotations

import numpy as np
import sympy as sp
from support.friction import COULOMB, RATES, VISCOUS, expected_friction, friction_robot

import spacedyn as sd

Q = np.array([0.4, 0.15])


def test_the_closed_form_keeps_sympys_sign():
    model = sd.derive(friction_robot())
    qd1, qd2 = model.qd
    want = sp.Matrix([sp.nsimplify(VISCOUS[0]) * qd1 + sp.nsimplify(COULOMB[0]) * sp.sign(qd1),
                      sp.nsimplify(COULOMB[1]) * sp.sign(qd2)])
    assert sp.simplify(model.F - want) == sp.zeros(2, 1)


def test_derived_functions_apply_the_band():
    model = sd.derive(friction_robot())
    F, tau = model.function("F"), model.function("tau")
    want = expected_friction(RATES)
    for k, qd in enumerate(RATES):
        np.testing.assert_allclose(F(qd), want[k], atol=1e-15, err_msg=str(qd))
        np.testing.assert_allclose(tau(Q, qd, [0, 0]) - tau(Q, [0, 0], [0, 0]), want[k], atol=1e-8, err_msg=str(qd))
    # and the same as inverse_dynamics, at rest and just above the band
    arm = friction_robot()
    for qd in RATES:
        np.testing.assert_allclose(tau(Q, qd, [0, 0]), sd.inverse_dynamics(arm, Q, qd, [0, 0]), atol=1e-12)
