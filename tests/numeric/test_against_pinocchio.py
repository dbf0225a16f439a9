"""spacedyn against Pinocchio, built independently from the same modified-DH rows.

Every shipped robot and random chains of 1 to 20 joints (revolute and prismatic mixed,
random DH rows, masses, centres of mass, physically valid inertias, gravity vectors,
with and without a tool frame) are compared with the Pinocchio model of
``spacedyn/reference.py`` on: inverse dynamics with and without an end-effector
wrench, M, V, G, the tool pose, the tool Jacobian and forward dynamics (``pin.aba``),
for one state and for batches. Agreement is required to 1e-9 relative to the norm of
the reference.

Random chains are written as mappings of the robot-file shape and go through
``load_robot``, so the loader (expressions, parameters, gravity presets) is exercised too.
"""

from __future__ import annotations

import functools
import math
import warnings

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st
from support.robots import random_payload

import spacedyn as sd
from spacedyn.applications import reference as pm

RTOL = 1e-9
SIZES = (1, 2, 3, 5, 8, 13, 20)
SEEDS = (0, 1, 2)
STATES = 4     # random single states per test and robot
BATCH = 32     # states in a batch


def assert_close(ours, ref, what=""):
    ours, ref = np.asarray(ours, dtype=float), np.asarray(ref, dtype=float)
    assert ours.shape == ref.shape, f"{what}: shape {ours.shape}, reference {ref.shape}"
    np.testing.assert_allclose(ours, ref, rtol=RTOL, atol=RTOL * max(1.0, float(np.linalg.norm(ref))),
                               err_msg=what)


# --------------------------------------------------------------------------------------------
# Random chains
# --------------------------------------------------------------------------------------------

_SPECIAL_ANGLES = ("0", "pi/2", "-pi/2", "pi", "pi/4")


def random_rotation(rng) -> np.ndarray:
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q * np.sign(np.diag(r))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def random_inertia(rng, mass: float) -> np.ndarray:
    """R diag(p) R^T with principal moments p from second moments (a, b, c) >= 0: p = (b+c, a+c, a+b),
    so p always satisfies the triangle inequality (a real body)."""
    second = mass * rng.uniform(0.0005, 0.05, size=3)
    if rng.random() < 0.15:
        second[rng.integers(3)] = 0.0  # a flat body: the triangle inequality holds with equality
    a, b, c = second
    p = np.array([b + c, a + c, a + b])
    rot = random_rotation(rng)
    tensor = rot @ np.diag(p) @ rot.T
    return (tensor + tensor.T) / 2


def _angle(rng, span=math.pi):
    """A random angle, sometimes an exact special one written as an expression."""
    if rng.random() < 0.3:
        return str(rng.choice(_SPECIAL_ANGLES))
    return float(rng.uniform(-span, span))


def random_mapping(seed: int, n: int, tool: bool | None = None, friction: bool = False) -> dict:
    """A random n-joint chain as a robot-file mapping for ``load_robot``."""
    rng = np.random.default_rng([seed, n, 7])
    params = {}
    joints = []
    for i in range(1, n + 1):
        revolute = rng.random() < 0.65
        mass = float(rng.uniform(0.2, 5.0))
        inertia = random_inertia(rng, mass)
        com = rng.uniform(-0.3, 0.3, size=3)
        a = float(rng.uniform(-0.5, 0.5)) if rng.random() < 0.8 else 0
        d = float(rng.uniform(-0.5, 0.5)) if rng.random() < 0.8 else 0
        joint = {
            "type": "revolute" if revolute else "prismatic",
            "a": a, "alpha": _angle(rng), "d": d, "theta": _angle(rng),
            "mass": mass,
            "com": [float(c) for c in com],
            "inertia": {"xx": float(inertia[0, 0]), "yy": float(inertia[1, 1]), "zz": float(inertia[2, 2]),
                        "xy": float(inertia[0, 1]), "xz": float(inertia[0, 2]), "yz": float(inertia[1, 2])},
        }
        if rng.random() < 0.3:  # some fields as named parameters and expressions
            params[f"L{i}"] = 2 * a
            params[f"m{i}"] = mass
            joint["a"] = f"L{i}/2"
            joint["mass"] = f"m{i}"
        if friction:
            joint["friction"] = {"viscous": float(rng.uniform(0, 2)), "coulomb": float(rng.uniform(0, 1))}
        joints.append(joint)
    choice = rng.random()
    if choice < 0.1:
        gravity = "earth"
    elif choice < 0.2:
        gravity = {"preset": "moon", "direction": [float(x) for x in rng.normal(size=3)]}
    elif choice < 0.25:
        gravity = [0, 0, 0]
    else:
        gravity = [float(x) for x in rng.normal(scale=6.0, size=3)]
    mapping = {"name": f"random_{n}_{seed}", "gravity": gravity, "joints": joints}
    if params:
        mapping["parameters"] = params
    if tool is None:
        tool = rng.random() < 0.5
    if tool:
        mapping["tool"] = {"a": float(rng.uniform(-0.3, 0.3)), "alpha": _angle(rng),
                           "d": float(rng.uniform(-0.3, 0.3)), "theta": _angle(rng)}
    return mapping


def load_valid(mapping):
    """load_robot on a physically valid mapping: a RobotFileWarning here would be a false alarm."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", sd.RobotFileWarning)
        return sd.load_robot(mapping)


def random_state(robot, rng, count=None):
    """(q, qd, qdd, f_ext) for one state, or a batch of ``count``."""
    n = robot.dof
    shape = (n,) if count is None else (count, n)
    revolute = np.array([link.joint == "revolute" for link in robot.links])
    q = np.where(revolute, rng.uniform(-math.pi, math.pi, shape), rng.uniform(-0.5, 0.5, shape))
    qd = rng.uniform(-2.0, 2.0, shape)
    qdd = rng.uniform(-5.0, 5.0, shape)
    f_ext = rng.uniform(-10.0, 10.0, (6,) if count is None else (count, 6))
    return q, qd, qdd, f_ext


# --------------------------------------------------------------------------------------------
# Cases: shipped robots and random chains, each built once
# --------------------------------------------------------------------------------------------

RANDOM_CASES = [f"random-n{n}-s{s}" for n in SIZES for s in SEEDS]
SHIPPED = sd.shipped_robots()
# The same arms holding a payload fixed to the tool frame (Pinocchio: a body appended to the last joint
# at the tool placement): a prismatic, a Stanford, random chains with and without a tool frame.
PAYLOAD_CASES = ["payload-planar_2r", "payload-puma560", "payload-panda", "payload-stanford_arm",
                 "payload-random-n5-s0", "payload-random-n3-s1", "payload-random-n1-s1"]
CASES = SHIPPED + RANDOM_CASES + PAYLOAD_CASES




def _random_case(case):
    _, n, s = case.split("-")
    n, s = int(n[1:]), int(s[1:])
    # seed 0: always a tool; seed 1: never; seed 2: chosen at random
    return random_mapping(s, n, tool={0: True, 1: False}.get(s))


@functools.lru_cache(maxsize=None)
def build_case(case):
    if case.startswith("payload-"):
        bare, _ = build_case(case.removeprefix("payload-"))
        robot = random_payload(bare, np.random.default_rng([sum(map(ord, case)), 7]))
        return robot, pm.build(robot)
    if case.startswith("random-"):
        robot = load_valid(_random_case(case))
    else:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore", sd.RobotFileWarning)  # puma560's link 1: Izz only (as published)
            robot = sd.load_robot(case)
        assert not np.any(sd.friction_torques(robot, np.ones(robot.dof))), f"{case} has friction"
    return robot, pm.build(robot)


@pytest.fixture(params=CASES)
def case(request):
    robot, ref = build_case(request.param)
    return request.param, robot, ref


def rng_for(case_name, salt):
    return np.random.default_rng([sum(map(ord, case_name)), len(case_name), salt])


def test_cases_cover_the_brief():
    """Random chains span 1..20 joints, both joint types, with and without a tool."""
    robots = [build_case(c)[0] for c in RANDOM_CASES]
    assert {r.dof for r in robots} == set(SIZES)
    kinds = {link.joint for r in robots for link in r.links}
    assert kinds == {"revolute", "prismatic"}
    assert any(r.tool is None for r in robots) and any(r.tool is not None for r in robots)
    assert any(any(link.joint == "prismatic" for link in r.links) and any(link.joint == "revolute" for link in r.links)
               for r in robots if r.dof > 3)


# --------------------------------------------------------------------------------------------
# One state
# --------------------------------------------------------------------------------------------

def test_inverse_dynamics(case):
    name, robot, ref = case
    rng = rng_for(name, 1)
    for _ in range(STATES):
        q, qd, qdd, _ = random_state(robot, rng)
        expected = ref.inverse_dynamics(q, qd, qdd)
        assert_close(sd.inverse_dynamics(robot, q, qd, qdd), expected, f"{name} tau")
        assert_close(sd.newton_euler(robot, q, qd, qdd).tau, expected, f"{name} newton_euler tau")


def test_inverse_dynamics_with_wrench(case):
    name, robot, ref = case
    rng = rng_for(name, 2)
    for _ in range(STATES):
        q, qd, qdd, f_ext = random_state(robot, rng)
        expected = ref.inverse_dynamics(q, qd, qdd, f_ext)
        assert_close(sd.inverse_dynamics(robot, q, qd, qdd, f_ext), expected, f"{name} tau(f_ext)")
        assert_close(sd.newton_euler(robot, q, qd, qdd, f_ext).tau, expected, f"{name} newton_euler tau(f_ext)")
        # the documented decomposition tau = M qdd + V + G + J^T f_ext (friction-free)
        J = ref.jacobian(q)
        assert_close(ref.mass_matrix(q) @ qdd + ref.coriolis_centrifugal(q, qd) + ref.gravity_torques(q)
                     + J.T @ f_ext, expected, f"{name} reference decomposition")


def test_mass_matrix(case):
    name, robot, ref = case
    rng = rng_for(name, 3)
    for _ in range(STATES):
        q = random_state(robot, rng)[0]
        M = sd.mass_matrix(robot, q)
        assert_close(M, ref.mass_matrix(q), f"{name} M")
        np.testing.assert_array_equal(M, M.T)


def test_coriolis_centrifugal(case):
    name, robot, ref = case
    rng = rng_for(name, 4)
    for _ in range(STATES):
        q, qd, _, _ = random_state(robot, rng)
        assert_close(sd.coriolis_centrifugal(robot, q, qd), ref.coriolis_centrifugal(q, qd), f"{name} V")


def test_gravity_torques(case):
    name, robot, ref = case
    rng = rng_for(name, 5)
    for _ in range(STATES):
        q = random_state(robot, rng)[0]
        assert_close(sd.gravity_torques(robot, q), ref.gravity_torques(q), f"{name} G")


def test_forward_kinematics(case):
    name, robot, ref = case
    rng = rng_for(name, 6)
    for _ in range(STATES):
        q = random_state(robot, rng)[0]
        assert_close(sd.forward_kinematics(robot, q), ref.forward_kinematics(q), f"{name} tool pose")


def test_jacobian(case):
    name, robot, ref = case
    rng = rng_for(name, 7)
    for _ in range(STATES):
        q = random_state(robot, rng)[0]
        assert_close(sd.jacobian(robot, q), ref.jacobian(q), f"{name} J")


def test_forward_dynamics(case):
    name, robot, ref = case
    rng = rng_for(name, 8)
    for _ in range(STATES):
        q, qd, _, f_ext = random_state(robot, rng)
        tau = rng.uniform(-20.0, 20.0, robot.dof)
        qdd = sd.forward_dynamics(robot, q, qd, tau)
        assert_close(qdd, ref.forward_dynamics(q, qd, tau), f"{name} qdd")
        assert_close(sd.forward_dynamics(robot, q, qd, tau, f_ext), ref.forward_dynamics(q, qd, tau, f_ext),
                     f"{name} qdd(f_ext)")
        assert_close(sd.inverse_dynamics(robot, q, qd, qdd), tau, f"{name} ID(FD(tau))")


# --------------------------------------------------------------------------------------------
# Batches: a (N, n) batch equals the per-state results (and Pinocchio's)
# --------------------------------------------------------------------------------------------

def _per_state(function, *columns):
    return np.stack([function(*row) for row in zip(*columns)])


def test_batch(case):
    name, robot, ref = case
    rng = rng_for(name, 9)
    q, qd, qdd, f_ext = random_state(robot, rng, BATCH)
    tau = rng.uniform(-20.0, 20.0, (BATCH, robot.dof))

    def check(ours, scalar, reference, what):
        assert_close(ours, _per_state(scalar, *inputs), f"{name} batch {what} vs per state")
        assert_close(ours, _per_state(reference, *inputs), f"{name} batch {what} vs Pinocchio")

    inputs = (q, qd, qdd)
    check(sd.inverse_dynamics(robot, q, qd, qdd), lambda *s: sd.inverse_dynamics(robot, *s),
          ref.inverse_dynamics, "tau")
    check(sd.newton_euler(robot, q, qd, qdd).tau, lambda *s: sd.newton_euler(robot, *s).tau,
          ref.inverse_dynamics, "newton_euler tau")
    inputs = (q, qd, qdd, f_ext)
    check(sd.inverse_dynamics(robot, q, qd, qdd, f_ext), lambda *s: sd.inverse_dynamics(robot, *s),
          ref.inverse_dynamics, "tau(f_ext)")
    check(sd.newton_euler(robot, q, qd, qdd, f_ext).tau, lambda *s: sd.newton_euler(robot, *s).tau,
          ref.inverse_dynamics, "newton_euler tau(f_ext)")
    inputs = (q,)
    check(sd.mass_matrix(robot, q), lambda s: sd.mass_matrix(robot, s), ref.mass_matrix, "M")
    check(sd.gravity_torques(robot, q), lambda s: sd.gravity_torques(robot, s), ref.gravity_torques, "G")
    check(sd.forward_kinematics(robot, q), lambda s: sd.forward_kinematics(robot, s), ref.forward_kinematics,
          "tool pose")
    check(sd.jacobian(robot, q), lambda s: sd.jacobian(robot, s), ref.jacobian, "J")
    inputs = (q, qd)
    check(sd.coriolis_centrifugal(robot, q, qd), lambda *s: sd.coriolis_centrifugal(robot, *s),
          ref.coriolis_centrifugal, "V")
    inputs = (q, qd, tau)
    check(sd.forward_dynamics(robot, q, qd, tau), lambda *s: sd.forward_dynamics(robot, *s),
          ref.forward_dynamics, "qdd")
    inputs = (q, qd, tau, f_ext)
    check(sd.forward_dynamics(robot, q, qd, tau, f_ext), lambda *s: sd.forward_dynamics(robot, *s),
          ref.forward_dynamics, "qdd(f_ext)")


@pytest.mark.parametrize("name", ["panda", "random-n5-s2", "random-n1-s0"])
def test_batch_of_one_state(name):
    robot, ref = build_case(name)
    q, qd, qdd, f_ext = random_state(robot, rng_for(name, 10), 1)
    tau = sd.inverse_dynamics(robot, q, qd, qdd, f_ext)
    assert tau.shape == (1, robot.dof)
    assert_close(tau[0], ref.inverse_dynamics(q[0], qd[0], qdd[0], f_ext[0]), f"{name} (1, n) batch")
    M = sd.mass_matrix(robot, q)
    assert M.shape == (1, robot.dof, robot.dof)
    assert_close(M[0], ref.mass_matrix(q[0]), f"{name} (1, n) batch M")
    assert_close(sd.forward_dynamics(robot, q, qd, tau, f_ext)[0], qdd[0], f"{name} (1, n) batch FD")


# --------------------------------------------------------------------------------------------
# Friction: spacedyn's F is added to what Pinocchio (friction-free) computes
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("n", [1, 4, 9])
def test_friction_is_added_to_the_rigid_body_torques(n):
    robot = load_valid(random_mapping(11, n, friction=True))
    ref = pm.build(robot)
    rng = np.random.default_rng([11, n])
    for count in (None, BATCH):
        q, qd, qdd, f_ext = random_state(robot, rng, count)
        friction = sd.friction_torques(robot, qd)
        pin_id = ref.inverse_dynamics if count is None else functools.partial(_per_state, ref.inverse_dynamics)
        pin_fd = ref.forward_dynamics if count is None else functools.partial(_per_state, ref.forward_dynamics)
        rigid = pin_id(q, qd, qdd, f_ext)
        assert_close(sd.inverse_dynamics(robot, q, qd, qdd, f_ext) - friction, rigid, f"n={n} tau - F")
        applied = rigid + friction
        assert_close(sd.forward_dynamics(robot, q, qd, applied, f_ext), pin_fd(q, qd, applied - friction, f_ext),
                     f"n={n} FD with friction")
        assert_close(sd.forward_dynamics(robot, q, qd, applied, f_ext), qdd, f"n={n} FD(ID(qdd)) with friction")


# --------------------------------------------------------------------------------------------
# Hypothesis: more random chains, fixed budget, reproducible
# --------------------------------------------------------------------------------------------

@settings(max_examples=25, deadline=None, derandomize=True, database=None,
          suppress_health_check=[HealthCheck.too_slow])
@given(n=st.integers(1, 20), seed=st.integers(100, 10**6), tool=st.booleans())
def test_hypothesis_random_chains(n, seed, tool):
    robot = load_valid(random_mapping(seed, n, tool=tool))
    ref = pm.build(robot)
    rng = np.random.default_rng(seed)
    q, qd, qdd, f_ext = random_state(robot, rng)
    assert_close(sd.inverse_dynamics(robot, q, qd, qdd, f_ext), ref.inverse_dynamics(q, qd, qdd, f_ext), "tau")
    assert_close(sd.mass_matrix(robot, q), ref.mass_matrix(q), "M")
    assert_close(sd.jacobian(robot, q), ref.jacobian(q), "J")
    assert_close(sd.forward_kinematics(robot, q), ref.forward_kinematics(q), "tool pose")
    tau = rng.uniform(-20.0, 20.0, n)
    assert_close(sd.forward_dynamics(robot, q, qd, tau, f_ext), ref.forward_dynamics(q, qd, tau, f_ext), "qdd")


# --------------------------------------------------------------------------------------------
# Changed parameters, and the closed-form model of derive(), against the same reference
# --------------------------------------------------------------------------------------------

def test_with_parameters_matches_a_model_built_from_the_new_values():
    robot = sd.load_robot("planar_2r")
    q, qd, qdd, f_ext = random_state(robot, np.random.default_rng(12))
    before = sd.inverse_dynamics(robot, q, qd, qdd, f_ext)  # compiles (and caches) the original robot
    changed = robot.with_parameters(L1=0.9, m2=3.0, g=1.62)
    assert_close(sd.inverse_dynamics(changed, q, qd, qdd, f_ext),
                 pm.build(changed).inverse_dynamics(q, qd, qdd, f_ext), "changed robot")
    assert_close(sd.inverse_dynamics(robot, q, qd, qdd, f_ext), before, "original robot after the change")
    assert_close(before, build_case("planar_2r")[1].inverse_dynamics(q, qd, qdd, f_ext), "original robot")


@pytest.mark.parametrize("name", ["planar_2r", "planar_2r_point_masses", "stanford_arm", "random-n3-s0"])
def test_derived_closed_form_model(name):
    robot, ref = build_case(name)
    model = sd.derive(robot)
    rng = rng_for(name, 13)
    for _ in range(2):
        q, qd, qdd, f_ext = random_state(robot, rng)
        assert_close(model.function("tau")(q, qd, qdd, f_ext), ref.inverse_dynamics(q, qd, qdd, f_ext),
                     f"{name} derived tau")
        assert_close(model.function("M")(q), ref.mass_matrix(q), f"{name} derived M")
        assert_close(model.function("V")(q, qd), ref.coriolis_centrifugal(q, qd), f"{name} derived V")
        assert_close(model.function("G")(q), ref.gravity_torques(q), f"{name} derived G")
        assert_close(model.function("J")(q), ref.jacobian(q), f"{name} derived J")


def test_the_reference_says_clearly_when_pinocchio_is_missing(monkeypatch):
    monkeypatch.setattr(pm, "pin", None)
    with pytest.raises(pm.ReferenceUnavailable, match="pip install pin"):
        pm.pinocchio_reference(sd.load_robot("planar_2r"))
    assert issubclass(pm.ReferenceUnavailable, ImportError)
