"""One instant of a joint-space motion: what :meth:`spacedyn.trajectory.Motion.sample` gives for one time."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True, eq=False)
class JointState:
    """The joint state at one time ``t`` [s]: ``q``, ``qd``, ``qdd``, each (n,) [rad, rad/s, rad/s^2 for a
    revolute joint; m, m/s, m/s^2 for a prismatic one], read-only.

    It unpacks as the three arrays, ``q, qd, qdd = motion.sample(1.0)``, the form
    :func:`spacedyn.floating.simulate_floating` and a computed-torque reference take.
    """

    t: float
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def __iter__(self):
        return iter((self.q, self.qd, self.qdd))

    @property
    def dof(self) -> int:
        """Number of joints n."""
        return self.q.shape[0]

    def __repr__(self) -> str:
        return (f"JointState(t={self.t:g} s, q={self.q.tolist()}, qd={self.qd.tolist()}, "
                f"qdd={self.qdd.tolist()})")


__all__ = ["JointState"]
