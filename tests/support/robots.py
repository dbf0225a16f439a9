"""Shipped robots loaded quietly, and seeded random states and payloads for them."""

import warnings

import numpy as np

import spacedyn as sd


def load_quietly(name):
    """Load a shipped robot, silencing the accepted-as-published inertia warnings (PUMA link 1)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(name)


def random_states(robot, count, seed=0):
    """(q, qd, qdd) batches of ``count`` states with magnitudes typical of a moving arm."""
    rng = np.random.default_rng(seed)
    n = robot.dof
    return (rng.uniform(-np.pi, np.pi, (count, n)), rng.normal(0, 1.5, (count, n)), rng.normal(0, 3, (count, n)))


def random_payload(robot, rng):
    """A physically consistent payload: a box of random size and mass, at a random pose in {T}."""
    mass = float(rng.uniform(0.5, 8.0))
    a, b, c = rng.uniform(0.02, 0.3, 3)
    principal = mass / 12 * np.diag([b * b + c * c, a * a + c * c, a * a + b * b])
    rotation, _ = np.linalg.qr(rng.normal(size=(3, 3)))
    inertia = rotation @ principal @ rotation.T
    return robot.with_payload(mass, com=rng.uniform(-0.2, 0.2, 3).tolist(), inertia=inertia.tolist())
