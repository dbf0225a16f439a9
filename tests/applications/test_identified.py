"""keep_parameters: the identified robot keeps the original file's names where they still hold."""

from __future__ import annotations

import numpy as np
import pytest
from support.robots import load_quietly

from spacedyn.applications.identified import keep_parameters


def test_names_kept_where_they_hold_and_numbers_elsewhere():
    arm = load_quietly("planar_2r")
    pi = arm.standard_parameters()
    pi[0:10] *= 1.25  # link 1 uniformly heavier: m1*L1**2/12 still holds with m1 = 1.25, L1/2 does not (mL1/2 moves)
    identified = arm.from_standard_parameters(pi)
    robot, kept, replaced = keep_parameters(arm, identified)
    assert kept == ["m1"]
    assert robot.parameters["m1"] == 1.25 and robot.parameters["m2"] == arm.parameters["m2"]
    assert str(robot.links[0].mass) == "m1" and str(robot.links[1].mass) == "m2"
    assert "m1" in str(robot.links[0].inertia[1, 1])  # m1*L1**2/12 gives 1.25 times the old value
    assert str(robot.links[1].com[0]) == "L2/2"  # link 2 untouched: its expressions all kept
    assert replaced == []
    np.testing.assert_allclose(robot.standard_parameters(), identified.standard_parameters(), rtol=1e-12)


@pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")
def test_a_field_that_no_longer_holds_becomes_a_number_and_is_named():
    arm = load_quietly("planar_2r")
    pi = arm.standard_parameters()
    pi[10 + 5] *= 1.1  # link 2's ZZ only (order XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M)
    identified = arm.from_standard_parameters(pi)
    robot, kept, replaced = keep_parameters(arm, identified)
    assert kept == []
    assert replaced == ["L2", "m2"]
    assert robot.links[1].inertia[2, 2].is_Number and str(robot.links[1].inertia[1, 1]) == "L2**2*m2/12"
    np.testing.assert_allclose(robot.standard_parameters(), identified.standard_parameters(), rtol=1e-12)
