"""Numeric dynamics against physics: decomposition, symmetry, energy, inversion, finite differences."""

import numpy as np
import pytest
import sympy as sp
from support.robots import random_states

import spacedyn as sd

ROBOTS = ["planar_2r", "planar_2r_point_masses", "puma560", "stanford_arm", "panda", "canadarm2"]


def friction_arm():
    return sd.load_robot({
        "name": "rprr", "gravity": "mars",
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0.3, "theta": 0, "mass": 3, "com": [0.02, 0.01, -0.1],
             "inertia": {"xx": 0.05, "yy": 0.06, "zz": 0.04}, "friction": {"viscous": 0.8, "coulomb": 1.5}},
            {"type": "prismatic", "a": 0.1, "alpha": "-pi/2", "d": 0.2, "theta": 0.3, "mass": 2,
             "com": [0, 0, -0.2], "inertia": {"xx": 0.03, "yy": 0.03, "zz": 0.01}, "friction": {"viscous": 5}},
            {"type": "revolute", "a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "mass": 1, "com": [0.15, 0, 0],
             "inertia": {"xx": 0.002, "yy": 0.01, "zz": 0.01, "xy": 0.001}, "friction": {"coulomb": 0.4}},
            {"type": "revolute", "a": 0.3, "alpha": 0.2, "d": 0.05, "theta": -0.1, "mass": 0.5, "com": [0.1, 0, 0.01],
             "inertia": {"xx": 0.001, "yy": 0.004, "zz": 0.004}},
        ],
        "tool": {"a": 0.2, "alpha": "pi/2", "d": 0.1},
    })


@pytest.fixture(scope="module", params=ROBOTS + ["friction_arm"])
def robot(request, robots):
    return friction_arm() if request.param == "friction_arm" else robots[request.param]


def test_batch_equals_one_state_at_a_time(robot):
    q, qd, qdd = random_states(robot, 6)
    w = np.random.default_rng(1).normal(size=(6, 6))
    batch = {
        "tau": sd.inverse_dynamics(robot, q, qd, qdd, w), "M": sd.mass_matrix(robot, q),
        "V": sd.coriolis_centrifugal(robot, q, qd), "G": sd.gravity_torques(robot, q),
        "F": sd.friction_torques(robot, qd), "qdd": sd.forward_dynamics(robot, q, qd, qdd, w),
        "T": sd.forward_kinematics(robot, q), "J": sd.jacobian(robot, q),
    }
    for k in range(6):
        single = {
            "tau": sd.inverse_dynamics(robot, q[k], qd[k], qdd[k], w[k]), "M": sd.mass_matrix(robot, q[k]),
            "V": sd.coriolis_centrifugal(robot, q[k], qd[k]), "G": sd.gravity_torques(robot, q[k]),
            "F": sd.friction_torques(robot, qd[k]), "qdd": sd.forward_dynamics(robot, q[k], qd[k], qdd[k], w[k]),
            "T": sd.forward_kinematics(robot, q[k]), "J": sd.jacobian(robot, q[k]),
        }
        for key, value in single.items():
            assert batch[key][k].shape == value.shape, key
            np.testing.assert_allclose(batch[key][k], value, rtol=1e-12, atol=1e-12, err_msg=key)


def test_traced_recursion_equals_compiled(robot):
    q, qd, qdd = random_states(robot, 4, seed=2)
    w = np.random.default_rng(3).normal(size=6)
    trace = sd.newton_euler(robot, q, qd, qdd, w)
    np.testing.assert_allclose(trace.tau, sd.inverse_dynamics(robot, q, qd, qdd, w), rtol=1e-12, atol=1e-10)
    one = sd.newton_euler(robot, q[0], qd[0], qdd[0])
    assert one.omega[0].shape == (3,) and trace.omega[0].shape == (4, 3)
    np.testing.assert_allclose(one.tau, sd.inverse_dynamics(robot, q[0], qd[0], qdd[0]), rtol=1e-12, atol=1e-10)


def test_decomposition(robot):
    # tau = M qdd + V + G + F + J^T f_ext, the model the method extracts.
    q, qd, qdd = random_states(robot, 5, seed=4)
    w = np.random.default_rng(5).normal(size=(5, 6)) * 10
    tau = sd.inverse_dynamics(robot, q, qd, qdd, w)
    parts = (np.einsum("kij,kj->ki", sd.mass_matrix(robot, q), qdd) + sd.coriolis_centrifugal(robot, q, qd)
             + sd.gravity_torques(robot, q) + sd.friction_torques(robot, qd)
             + np.einsum("kji,kj->ki", sd.jacobian(robot, q), w))
    np.testing.assert_allclose(tau, parts, rtol=1e-10, atol=1e-9 * np.abs(tau).max())


def test_mass_matrix_symmetric_positive_definite(robot):
    q, _, _ = random_states(robot, 50, seed=6)
    M = sd.mass_matrix(robot, q)
    np.testing.assert_allclose(M, np.swapaxes(M, 1, 2), atol=1e-12)
    assert (np.linalg.eigvalsh(M) > 0).all()


def test_forward_dynamics_inverts_inverse_dynamics(robot):
    q, qd, qdd = random_states(robot, 8, seed=7)
    w = np.random.default_rng(8).normal(size=(8, 6))
    tau = sd.inverse_dynamics(robot, q, qd, qdd, w)
    np.testing.assert_allclose(sd.forward_dynamics(robot, q, qd, tau, w), qdd, rtol=1e-7, atol=1e-7)


def _com_positions_and_energy(robot, q):
    """Potential energy U(q) = -sum m_i g . p_ci [J] from the frame poses (independent of the recursion)."""
    poses = sd.frame_poses(robot, q)
    chain = robot.chain()
    energy = 0.0
    for link, pose in zip(chain.links, poses[1:]):
        p = pose[:3, :3] @ np.array(link.com, dtype=float) + pose[:3, 3]
        energy -= link.mass * np.dot(chain.gravity, p)
    return energy


def test_gravity_is_the_gradient_of_potential_energy(robot):
    q, _, _ = random_states(robot, 3, seed=9)
    h = 1e-6
    for state in q:
        grad = [(_com_positions_and_energy(robot, state + h * e) - _com_positions_and_energy(robot, state - h * e))
                / (2 * h) for e in np.eye(robot.dof)]
        G = sd.gravity_torques(robot, state)
        np.testing.assert_allclose(G, grad, rtol=1e-6, atol=1e-6 * max(1, np.abs(G).max()))


def test_kinetic_energy_from_link_velocities(robot):
    # 1/2 qd^T M qd = sum 1/2 m |v_c|^2 + 1/2 omega^T I omega, with the velocities of the outward iteration.
    q, qd, qdd = random_states(robot, 3, seed=10)
    chain = robot.chain()
    for k in range(3):
        trace = sd.newton_euler(robot, q[k], qd[k], qdd[k])
        energy = 0.0
        for link, omega, v in zip(chain.links, trace.omega, trace.v):
            vc = v + np.cross(omega, np.array(link.com, dtype=float))
            energy += 0.5 * link.mass * vc @ vc + 0.5 * omega @ np.array(link.inertia, dtype=float) @ omega
        M = sd.mass_matrix(robot, q[k])
        np.testing.assert_allclose(0.5 * qd[k] @ M @ qd[k], energy, rtol=1e-10, atol=1e-12)


def test_power_balance_of_coriolis_terms(robot):
    # qd . V = 1/2 qd^T (dM/dt) qd, since qd^T (dM/dt - 2C) qd = 0; dM/dt by central differences along qd.
    q, qd, _ = random_states(robot, 3, seed=11)
    h = 1e-6
    for k in range(3):
        dM = (sd.mass_matrix(robot, q[k] + h * qd[k]) - sd.mass_matrix(robot, q[k] - h * qd[k])) / (2 * h)
        power = qd[k] @ sd.coriolis_centrifugal(robot, q[k], qd[k])
        np.testing.assert_allclose(power, 0.5 * qd[k] @ dM @ qd[k], rtol=1e-5, atol=1e-6 * max(1, abs(power)))


def test_jacobian_against_finite_differences(robot):
    q, _, _ = random_states(robot, 2, seed=12)
    h = 1e-6
    for state in q:
        J = sd.jacobian(robot, state)
        T = sd.forward_kinematics(robot, state)
        for j, e in enumerate(np.eye(robot.dof)):
            plus, minus = sd.forward_kinematics(robot, state + h * e), sd.forward_kinematics(robot, state - h * e)
            np.testing.assert_allclose(J[:3, j], (plus[:3, 3] - minus[:3, 3]) / (2 * h), atol=1e-6)
            dR = (plus[:3, :3] - minus[:3, :3]) / (2 * h) @ T[:3, :3].T  # skew matrix of the angular rate
            np.testing.assert_allclose(J[3:, j], [dR[2, 1], dR[0, 2], dR[1, 0]], atol=1e-6)


def test_wrench_is_virtual_work():
    # With no motion and no gravity, tau = J^T f: the joint torques that hold a wrench on the environment.
    q = np.array([0.2, 0.1, -0.7, 1.1])
    w = np.array([3.0, -1.0, 2.0, 0.5, 0.2, -0.4])
    zero_g = sd.load_robot({**_mapping_without_gravity()})
    tau = sd.inverse_dynamics(zero_g, q, np.zeros(4), np.zeros(4), w)
    np.testing.assert_allclose(tau, sd.jacobian(zero_g, q).T @ w, atol=1e-12)
    assert np.abs(tau).max() > 0.1


def _mapping_without_gravity():
    robot = friction_arm()
    joints = []
    for link in robot.links:
        joints.append({"type": link.joint, "a": float(link.a), "alpha": float(link.alpha), "d": float(link.d),
                       "theta": float(link.theta), "mass": float(link.mass), "com": [float(c) for c in link.com],
                       "inertia": [[float(x) for x in link.inertia.row(r)] for r in range(3)]})
    return {"name": "no_gravity", "gravity": "zero", "joints": joints,
            "tool": {key: float(getattr(robot.tool, key)) for key in ("a", "alpha", "d", "theta")}}


def test_friction_closed_form():
    robot = friction_arm()
    qd = np.array([0.5, -0.2, 0.0, 2.0])
    np.testing.assert_allclose(sd.friction_torques(robot, qd), [0.8 * 0.5 + 1.5, 5 * -0.2, 0.0, 0.0])


def test_gravity_presets_scale_the_gravity_torques():
    base = sd.load_robot("planar_2r")
    q = [0.3, 0.4]
    earth = sd.gravity_torques(base, q)
    for preset, g in sd.GRAVITY_PRESETS.items():
        mapping = {"name": "x", "gravity": {"preset": preset, "direction": [0, -1, 0]},
                   "parameters": {k: v for k, v in base.parameters.items() if k != "g"}, "joints": [
                       {"type": "revolute", "a": a, "alpha": 0, "d": 0, "theta": 0, "mass": m, "com": [c, 0, 0],
                        "inertia": {"xx": 0, "yy": i, "zz": i}}
                       for a, m, c, i in (("0", "m1", "L1/2", "m1*L1**2/12"), ("L1", "m2", "L2/2", "m2*L2**2/12"))]}
        np.testing.assert_allclose(sd.gravity_torques(sd.load_robot(mapping), q), earth * g / 9.81, rtol=1e-12,
                                   atol=1e-15)


def test_symbolic_trace_of_the_outward_iteration():
    robot = sd.load_robot("planar_2r").symbolic()
    q, qd, qdd = (sp.Matrix(sp.symbols(f"{s}1:3", real=True)) for s in ("q", "qd", "qdd"))
    trace = sd.newton_euler(robot, q, qd, qdd)
    assert trace.omega[1] == sp.Matrix([0, 0, qd[0] + qd[1]])
    assert trace.omega_dot[1] == sp.Matrix([0, 0, qdd[0] + qdd[1]])
    L1 = robot.symbols["L1"]
    # Linear velocity of frame {2}'s origin (the elbow), in frame {2}: L1 qd1 [sin q2, cos q2, 0].
    assert sp.simplify(trace.v[1] - L1 * qd[0] * sp.Matrix([sp.sin(q[1]), sp.cos(q[1]), 0])) == sp.zeros(3, 1)


@pytest.mark.parametrize("args, message", [
    (([0.1], [0, 0], [0, 0]), "q has shape (1,)"),
    (([0, 0], np.zeros((3, 2)), np.zeros((4, 2))), "has 4 states"),
    (([0, 0], [np.nan, 0], [0, 0]), "qd holds non-finite"),
    (([0, 0], ["a", 0], [0, 0]), "qd must be an array of numbers"),
])
def test_bad_state_arrays_are_named(args, message):
    with pytest.raises((ValueError, TypeError), match=message.replace("(", r"\(").replace(")", r"\)")):
        sd.inverse_dynamics(sd.load_robot("planar_2r"), *args)


def test_forward_dynamics_of_a_massless_chain_says_so():
    robot = sd.load_robot({"name": "ghost", "gravity": "zero", "joints": [
        {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": 0, "com": [0, 0, 0]}]})
    with pytest.raises(np.linalg.LinAlgError):
        sd.forward_dynamics(robot, [0], [0], [1])


def test_with_gravity_changes_only_gravity():
    arm = sd.load_robot("planar_2r")
    q = [0.3, 0.4]
    moon = arm.with_gravity({"preset": "moon", "direction": [0, -1, 0]})
    np.testing.assert_allclose(sd.gravity_torques(moon, q), sd.gravity_torques(arm, q) * 1.62 / 9.81, rtol=1e-12)
    np.testing.assert_allclose(sd.gravity_torques(arm.with_gravity("zero"), q), 0, atol=1e-15)
    np.testing.assert_allclose(sd.mass_matrix(moon, q), sd.mass_matrix(arm, q), rtol=1e-15)
    with pytest.raises(sd.RobotFileError, match="gravity.preset: unknown gravity preset 'jupiter'"):
        arm.with_gravity({"preset": "jupiter"})
    # A bare preset name keeps the arm's own gravity direction (here -y, in the plane of motion).
    np.testing.assert_allclose(sd.gravity_torques(arm.with_gravity("moon"), q), sd.gravity_torques(moon, q),
                               rtol=1e-12)
    np.testing.assert_allclose(arm.with_gravity("zero").with_gravity("mars").chain().gravity, [0, 0, -3.71])
    assert arm.total_mass == 2.0
