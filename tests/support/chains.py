"""Random serial chains of any joint mix (R/P), as robot-file mappings, with friction, a payload, a mount."""

from __future__ import annotations

import itertools
import warnings

import numpy as np

import spacedyn as sd


def chain_mapping(types: str, rng, friction: bool = False, payload: bool = False, mount: bool = False) -> dict:
    """A modified-DH chain with joints ``types`` ("RRPRRR"): random lengths, twists of 0 or +-pi/2, boxes of
    random mass and size off their frame origins; with ``friction`` viscous and Coulomb on every joint, with
    ``payload`` a body in {n}, with ``mount`` the base off the world origin, turned."""
    joints = []
    for kind in types:
        mass = float(rng.uniform(0.5, 5))
        a, b, c = rng.uniform(0.05, 0.4, 3)
        joint = {"type": "revolute" if kind == "R" else "prismatic", "a": float(rng.uniform(0, 0.5)),
                 "alpha": float(rng.choice([0, np.pi / 2, -np.pi / 2])), "d": float(rng.uniform(0, 0.4)),
                 "theta": float(rng.uniform(-1, 1)) if kind == "P" else 0.0, "mass": mass,
                 "com": [float(x) for x in rng.uniform(-0.1, 0.1, 3)],
                 "inertia": {"xx": float(mass * (b * b + c * c) / 12), "yy": float(mass * (a * a + c * c) / 12),
                             "zz": float(mass * (a * a + b * b) / 12)}}
        if friction:
            joint["friction"] = {"viscous": float(rng.uniform(0.1, 1)), "coulomb": float(rng.uniform(0.1, 1))}
        joints.append(joint)
    out = {"name": f"chain {types}", "gravity": [0, 0, -9.81], "joints": joints}
    if payload:
        out["payload"] = {"mass": 1.2, "com": [0.02, 0.01, 0.05], "inertia": {"xx": 0.01, "yy": 0.012, "zz": 0.008}}
    if mount:
        out["base"] = {"type": "fixed", "mount": {"xyz": [0.3, -0.2, 0.8], "rpy": [0.4, -0.3, 1.1]}}
    return out


def chain_robot(types: str, rng, **extras):
    """:func:`chain_mapping` loaded (its random inertias may warn: silenced)."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)
        return sd.load_robot(chain_mapping(types, rng, **extras))


def joint_mixes(sizes=(3, 4, 5, 6), sampled=(), seed=0) -> list:
    """Every R/P mix of each length in ``sizes``; ``count`` random ones of each (length, count) in ``sampled``,
    with the report's RRPRRR and the all-R and all-P six-joint chains."""
    rng = np.random.default_rng(seed)
    out = ["".join(m) for size in sizes for m in itertools.product("RP", repeat=size)]
    for size, count in sampled:
        out += ["".join(rng.choice(["R", "P"], size)) for _ in range(count)]
    return list(dict.fromkeys(out + ["RRPRRR", "RRRRRR", "PPPPPP"]))
