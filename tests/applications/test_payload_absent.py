"""A log recorded without a payload: identify_payload says the mass cannot be told from zero (its centre of
mass and inertia, divided by ~0, mean nothing) instead of giving them as a payload."""

from __future__ import annotations

import warnings

import numpy as np
import pytest

import spacedyn as sd
from spacedyn.applications.identification import IdentificationWarning


def _log(robot, seed=1):
    rng = np.random.default_rng(seed)
    q, qd, qdd = (rng.uniform(-1, 1, (200, robot.dof)) for _ in range(3))
    return (q, qd, qdd), sd.inverse_dynamics(robot, q, qd, qdd) + rng.normal(0, 0.01, (200, robot.dof))


@pytest.mark.parametrize("consistent", [False, True])
def test_no_payload_in_the_log_is_said(consistent):
    arm = sd.load_robot("panda")
    motion, tau = _log(arm)
    with pytest.warns(IdentificationWarning, match=r"the payload's mass cannot be told from zero \(.* kg, std .* kg, "
                                                   r"against .* kg of arm\): the data show no payload"):
        sd.identify_payload(arm, motion, tau, consistent=consistent)


def test_a_real_payload_is_not_taken_for_none():
    arm = sd.load_robot("panda")
    motion, tau = _log(arm.with_payload(0.8, com=[0, 0, 0.05]))
    with warnings.catch_warnings():
        warnings.simplefilter("error", IdentificationWarning)
        estimate = sd.identify_payload(arm, motion, tau)
    assert estimate.mass == pytest.approx(0.8, abs=0.01)
