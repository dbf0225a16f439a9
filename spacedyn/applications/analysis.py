"""Torques along sweeps and trajectories, for plots and sizing actuators."""

from __future__ import annotations

import numpy as np

from spacedyn.numeric.fixed import inverse_dynamics


def joint_sweep(robot, joint: int, values, hold, qd=None, qdd=None, f_ext=None) -> np.ndarray:
    """Joint torques with joint ``joint`` (0-based: 0 is joint 1) swept over ``values``.

    The other joints stay at ``hold`` (n,) [rad or m]; ``qd``, ``qdd`` (n,)
    default to rest. Returns tau (len(values), n) [N m or N], one row per value,
    computed as one batch.
    """
    values = np.asarray(values, dtype=float)
    q = np.tile(np.asarray(hold, dtype=float), (len(values), 1))
    q[:, joint] = values
    zeros = np.zeros(robot.dof)
    return inverse_dynamics(robot, q, zeros if qd is None else qd, zeros if qdd is None else qdd, f_ext)


def quintic(q_start, q_end, duration: float, steps: int = 200):
    """A smooth rest-to-rest motion: (t [s], q, qd, qdd), each (steps, n), zero rate and
    acceleration at both ends (fifth-order polynomial in time)."""
    q_start, q_end = np.asarray(q_start, dtype=float), np.asarray(q_end, dtype=float)
    t = np.linspace(0.0, duration, steps)
    s = t / duration
    blend = 10 * s**3 - 15 * s**4 + 6 * s**5
    rate = (30 * s**2 - 60 * s**3 + 30 * s**4) / duration
    accel = (60 * s - 180 * s**2 + 120 * s**3) / duration**2
    delta = q_end - q_start
    return t, q_start + blend[:, None] * delta, rate[:, None] * delta, accel[:, None] * delta


def peak_torques(tau) -> np.ndarray:
    """Largest magnitude of each joint's torque over a batch (N, n) -> (n,)."""
    return np.abs(np.asarray(tau, dtype=float)).max(axis=0)
