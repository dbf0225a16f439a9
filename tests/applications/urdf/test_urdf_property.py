"""Property test of from_urdf: random serial URDF chains read by spacedyn and, independently, by Pinocchio
(its own URDF parser) agree on the tip link's pose, its Jacobian, tau, M and G at random states."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
from support.urdf import (assert_same, pinocchio_chain, pinocchio_quantities, random_serial_urdf,
                          spacedyn_quantities, states)

import spacedyn as sd


@pytest.mark.parametrize("seed", range(40))
def test_random_serial_chain_agrees_with_pinocchio(seed):
    rng = np.random.default_rng(1000 + seed)
    text, tip = random_serial_urdf(rng, int(rng.integers(1, 8)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)  # frozen / nearly parallel notes
        robot = sd.from_urdf(text, tip_link=tip if rng.uniform() < 0.5 or tip == "tip" else None)
    model, frame = pinocchio_chain(text, robot, tip)
    for q, qd, qdd in states(robot, rng, 3):
        assert_same(spacedyn_quantities(robot, q, qd, qdd), pinocchio_quantities(model, frame, q, qd, qdd),
                    rtol=1e-9, what=f"seed {seed}")
