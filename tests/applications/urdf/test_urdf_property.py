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


@pytest.mark.parametrize("seed", range(12))
def test_without_tip_link_the_tool_is_the_fixed_leaf_behind_the_last_joint(seed):
    """The tip link behind fixed joints is the tool frame when tip_link is not given (it used to be the
    last moving joint's child: the tool in the wrong place, by an order-one relative error, silently)."""
    rng = np.random.default_rng(2000 + seed)
    text, tip = "", None
    while tip != "tip":
        text, tip = random_serial_urdf(rng, int(rng.integers(1, 7)))
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        robot = sd.from_urdf(text)
    model, frame = pinocchio_chain(text, robot, "tip")
    for q, qd, qdd in states(robot, rng, 2):
        assert_same(spacedyn_quantities(robot, q, qd, qdd), pinocchio_quantities(model, frame, q, qd, qdd),
                    rtol=1e-9, what=f"seed {seed}")


def test_a_branch_of_fixed_links_behind_the_last_joint_is_said():
    text, _ = random_serial_urdf(np.random.default_rng(5), 2)
    text = text.replace("</robot>", '<link name="camera"/><joint name="cam" type="fixed"><parent link="l2"/>'
                                    '<child link="camera"/><origin xyz="0 0.1 0"/></joint></robot>')
    text = text.replace('<parent link="l2"/><child link="tip"/>', '<parent link="l2"/><child link="tip"/>') \
        if "<child link=\"tip\"/>" in text else text.replace("</robot>", '<link name="tip"/><joint name="t" '
                                                             'type="fixed"><parent link="l2"/><child link="tip"/></joint></robot>')
    with pytest.warns(sd.RobotFileWarning, match=r"tip_link not given: the tool frame is 'l2'.*'camera', 'tip'"):
        robot = sd.from_urdf(text, gravity="zero")  # no gravity: this planar chain would warn that G = 0
    assert robot.links[-1].link_name == "l2"
