"""Shared fixtures: robots and seeded random states."""

import atexit
import os
import shutil
import tempfile
import warnings

import numpy as np
import pytest

# Compiled kernels (spacedyn.compiled) go to a cache of this test session, never to ~/.cache; notebook
# kernels started by nbval inherit it.
_CACHE = tempfile.mkdtemp(prefix="spacedyn-test-cache-")
os.environ["SPACEDYN_CACHE_DIR"] = _CACHE
atexit.register(shutil.rmtree, _CACHE, ignore_errors=True)
# The suite runs on the Python tape; tests/test_compiled_backend.py compiles the robots it checks on the
# compiled backend (SPACEDYN_COMPILE_AFTER=0 would compile every robot's functions at their first call).
os.environ.setdefault("SPACEDYN_COMPILE_AFTER", "inf")

import spacedyn as sd  # noqa: E402


def load_quietly(name):
    """Load a shipped robot, silencing the accepted-as-published inertia warnings (PUMA link 1)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(name)


@pytest.fixture(scope="session")
def robots():
    return {name: load_quietly(name) for name in sd.shipped_robots()}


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
