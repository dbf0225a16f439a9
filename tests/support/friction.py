"""A small arm with Coulomb friction on a revolute and a prismatic joint, and the rates that probe the
friction model's zero-rate band (``spacedyn.core.scalars.REST_BAND``)."""

from __future__ import annotations

import numpy as np

import spacedyn as sd

#: viscous [N m s/rad, N s/m] and Coulomb [N m, N] coefficients of the two joints
VISCOUS = (0.8, 0.0)
COULOMB = (1.5, 2.0)
#: a rate that is zero gone through floating point (a held joint's rate in a CSV)
ROUND_OFF = 1e-16
#: a rate just above the band: a (very slow) real motion, with the full Coulomb term
ABOVE = 2e-9
#: rates of one state per row: at rest (0, +-round-off), just inside the band, just above it
RATES = np.array([[0.0, 0.0], [ROUND_OFF, -ROUND_OFF], [-ROUND_OFF, 1e-9], [ABOVE, -ABOVE], [-ABOVE, 0.5]])


def friction_mapping() -> dict:
    """RP arm: revolute joint 1 (Coulomb 1.5 N m, viscous 0.8), prismatic joint 2 (Coulomb 2 N)."""
    return {
        "name": "coulomb arm",
        "gravity": [0, -9.81, 0],
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0.3, "theta": 0, "mass": 2, "com": [0.1, 0, 0],
             "inertia": {"xx": 0.01, "yy": 0.02, "zz": 0.02},
             "friction": {"viscous": VISCOUS[0], "coulomb": COULOMB[0]}},
            {"type": "prismatic", "a": 0.2, "alpha": "-pi/2", "d": 0.1, "theta": 0, "mass": 1,
             "com": [0, 0, -0.05], "inertia": {"xx": 0.005, "yy": 0.005, "zz": 0.001},
             "friction": {"coulomb": COULOMB[1]}},
        ],
    }


def friction_robot():
    return sd.load_robot(friction_mapping())


def expected_friction(qd) -> np.ndarray:
    """viscous qd + coulomb sign(qd) with sign(qd) = 0 for |qd| <= 1e-9, written out here: (n,) or (N, n)."""
    qd = np.asarray(qd, dtype=float)
    moving = np.where(np.abs(qd) > 1e-9, np.sign(qd), 0.0)
    return np.asarray(VISCOUS) * qd + np.asarray(COULOMB) * moving
