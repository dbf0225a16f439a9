"""What notebooks 00-04 claim, computed again through the library and asserted (the notebooks print it
in words; these are the checks that guard them, moved out of the cells)."""

from __future__ import annotations

import copy
from functools import lru_cache
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
import yaml

import spacedyn as sd
from spacedyn.paper import FIG5_CONFIGURATIONS
from spacedyn.reference import pinocchio_reference

TIGHT = {"rtol": 0, "atol": 1e-12}
ROBOTS = Path(__file__).resolve().parents[2] / "robots"


@lru_cache(maxsize=None)
def arm():
    return sd.load_robot("planar_2r")


@lru_cache(maxsize=None)
def model():
    return sd.derive(arm())


def no_wrench(m):
    return {s: 0 for s in m.f_ext}


def zero(expr):
    return sd.tidy(expr) == sp.zeros(*expr.shape)


# ---------------------------------------------------------------- 00 start here

def test_00_the_arms_named_in_the_text_are_shipped():
    assert {"planar_2r", "puma560", "panda", "canadarm2"} <= set(sd.shipped_robots())


def test_00_holding_torques_at_rest_are_the_moments_of_the_weights():
    p = arm().parameters
    at_rest = sd.inverse_dynamics(arm(), [0, 0], [0, 0], [0, 0])
    by_hand = [p["m1"] * p["g"] * p["L1"] / 2 + p["m2"] * p["g"] * (p["L1"] + p["L2"] / 2),
               p["m2"] * p["g"] * p["L2"] / 2]
    assert np.allclose(at_rest, by_hand, **TIGHT)
    assert np.allclose(at_rest, [9.7119, 2.3544], atol=5e-5)     # the numbers the notebook prints


def test_00_a_batch_is_one_call_per_state_and_zero_with_the_arm_vertical():
    angles = np.linspace(0, np.pi, 91)
    Q = np.column_stack([angles, np.zeros_like(angles)])
    Z = np.zeros_like(Q)
    taus = sd.inverse_dynamics(arm(), Q, Z, Z)
    assert taus.shape == (91, 2)
    one_by_one = np.array([sd.inverse_dynamics(arm(), Q[k], Z[k], Z[k]) for k in range(len(Q))])
    assert np.allclose(taus, one_by_one, **TIGHT)
    assert np.allclose(taus[45], 0, **TIGHT)                      # q1 = 90 deg: straight up
    assert np.allclose(taus[90], -taus[0], **TIGHT)               # 180 deg: the mirror of 0 deg


def test_00_on_the_moon_only_the_gravity_part_changes():
    q, qd, qdd = [0.3, 0.2], [0.1, -0.4], [1.0, 2.0]
    moon = arm().with_gravity("moon")
    assert np.allclose(moon.gravity_vector, [0, -1.62, 0], **TIGHT)   # the file's direction, -y0
    G_earth, G_moon = sd.gravity_torques(arm(), q), sd.gravity_torques(moon, q)
    assert np.allclose(G_moon, G_earth * 1.62 / arm().parameters["g"], **TIGHT)
    tau, tau_moon = sd.inverse_dynamics(arm(), q, qd, qdd), sd.inverse_dynamics(moon, q, qd, qdd)
    assert np.allclose(tau_moon - G_moon, tau - G_earth, **TIGHT)
    assert np.allclose(tau, [10.1273, 2.4144], atol=5e-5) and np.allclose(tau_moon, [2.5342, 0.6895], atol=5e-5)


# ---------------------------------------------------------------- 01 kinematics

def test_01_one_dh_row_is_the_product_of_four_elementary_motions():
    one_row = sd.load_robot({
        "name": "one_revolute_row", "parameters": {"a": 0.0, "alpha": 0.0, "d": 0.0}, "gravity": "zero",
        "joints": [{"type": "revolute", "a": "a", "alpha": "alpha", "d": "d", "theta": 0, "mass": 0,
                    "com": [0, 0, 0]}]})
    theta = sp.Symbol("theta", real=True)
    T_row = sd.link_transforms(one_row.symbolic(), [theta])[0]
    a, alpha, d = (one_row.symbols[name] for name in ("a", "alpha", "d"))
    c, s = sp.cos, sp.sin
    R_X = sp.Matrix([[1, 0, 0, 0], [0, c(alpha), -s(alpha), 0], [0, s(alpha), c(alpha), 0], [0, 0, 0, 1]])
    D_X = sp.Matrix([[1, 0, 0, a], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    R_Z = sp.Matrix([[c(theta), -s(theta), 0, 0], [s(theta), c(theta), 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])
    D_Z = sp.Matrix([[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, d], [0, 0, 0, 1]])
    assert sp.simplify(R_X * D_X * R_Z * D_Z - T_row) == sp.zeros(4, 4)


def test_01_the_tool_pose_is_the_chain_product_and_the_jacobian_its_derivative():
    sym = arm().symbolic()
    q1, q2 = sp.symbols("q1 q2", real=True)
    q = sp.Matrix([q1, q2])
    T01, T12, T2T = sd.link_transforms(sym, q)
    T0T = sd.forward_kinematics(sym, q)
    assert sp.simplify(T01 * T12 * T2T - T0T) == sp.zeros(4, 4)
    L1, L2 = sym.symbols["L1"], sym.symbols["L2"]
    assert sp.simplify(T0T[:3, 3] - sp.Matrix([L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2),
                                               L1 * sp.sin(q1) + L2 * sp.sin(q1 + q2), 0])) == sp.zeros(3, 1)
    J = sd.tidy(sd.jacobian(sym, q))
    assert sp.simplify(J[:3, :] - T0T[:3, 3].jacobian(q)) == sp.zeros(3, 2)
    assert sp.simplify(sp.factor(sp.simplify(J[:2, :].det())) - L1 * L2 * sp.sin(q2)) == 0


def test_01_the_three_configurations_of_fig_5():
    L1, L2 = arm().parameters["L1"], arm().parameters["L2"]
    tool = {name: sd.forward_kinematics(arm(), q)[:3, 3] for name, q in FIG5_CONFIGURATIONS.items()}
    stretched, up, folded = FIG5_CONFIGURATIONS
    assert np.allclose(tool[stretched], [0.98, 0, 0], **TIGHT)                       # the paper's value
    assert np.allclose(tool[up], [L1 * np.cos(np.pi / 6), L1 * np.sin(np.pi / 6) + L2, 0], **TIGHT)
    assert np.allclose(tool[folded], [L2, L1, 0], **TIGHT)
    for name, (a1, a2) in FIG5_CONFIGURATIONS.items():
        assert np.allclose(tool[name], [L1 * np.cos(a1) + L2 * np.cos(a1 + a2),
                                        L1 * np.sin(a1) + L2 * np.sin(a1 + a2), 0], **TIGHT)


def test_01_the_jacobian_matches_finite_differences_of_the_pose():
    q0, h = np.array([0.3, -0.7]), 1e-6
    J_fd = np.zeros((6, 2))
    R0 = sd.forward_kinematics(arm(), q0)[:3, :3]
    for j in range(2):
        step = np.zeros(2)
        step[j] = h
        T_plus, T_minus = sd.forward_kinematics(arm(), q0 + step), sd.forward_kinematics(arm(), q0 - step)
        J_fd[:3, j] = (T_plus[:3, 3] - T_minus[:3, 3]) / (2 * h)
        W = (T_plus[:3, :3] - T_minus[:3, :3]) / (2 * h) @ R0.T
        J_fd[3:, j] = [W[2, 1], W[0, 2], W[1, 0]]
    assert np.allclose(sd.jacobian(arm(), q0), J_fd, rtol=0, atol=1e-8)


# ---------------------------------------------------------------- 02 outward iteration

def test_02_gravity_enters_as_the_upward_acceleration_of_the_base():
    m = model()
    trace = m.trace
    weightless = sd.newton_euler(arm().with_gravity("zero").symbolic(), m.q, m.qd, m.qdd)
    gravity_part = sd.tidy(trace.v_dot[1] - weightless.v_dot[1])
    base_acceleration = -sp.Matrix(arm().symbolic().gravity)
    assert base_acceleration == sp.Matrix([0, arm().symbols["g"], 0])
    assert zero(gravity_part - (trace.R[0] * trace.R[1]).T * base_acceleration)


def test_02_the_symbolic_trace_at_a_state_is_the_numeric_trace():
    m = model()
    q, qd, qdd = [0.3, 0.2], [0.1, -0.4], [1.0, 2.0]
    numeric = sd.newton_euler(arm(), q, qd, qdd)
    state = {**dict(zip(m.q, q)), **dict(zip(m.qd, qd)), **dict(zip(m.qdd, qdd)), **arm().values}
    for name in ("omega", "omega_dot", "v", "v_dot", "vc_dot", "F", "N"):
        for link in range(2):
            from_formula = np.array(getattr(m.trace, name)[link].xreplace(state), dtype=float).ravel()
            assert np.allclose(from_formula, getattr(numeric, name)[link], **TIGHT), (name, link)
    assert np.allclose(numeric.v_dot[0], [2.8991, 9.3719, 0], atol=5e-5)       # a row the notebook prints


def test_02_a_prismatic_joint_adds_the_coriolis_and_the_sliding_terms():
    m = model()
    rp = sd.load_robot({
        "name": "rp_slide", "parameters": {"m1": 1.0, "m2": 1.0}, "gravity": "zero",
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": "m1", "com": [0, 0, 0]},
            {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": 0, "mass": "m2", "com": [0, 0, 0]}]})
    t = sd.newton_euler(rp.symbolic(), m.q, m.qd, m.qdd)
    qd2, qdd2 = m.qd[1], m.qdd[1]
    v_dot_2 = sd.tidy(t.v_dot[1])
    bracket = v_dot_2.subs({qd2: 0, qdd2: 0})
    coriolis = v_dot_2.subs(qdd2, 0) - bracket
    sliding = v_dot_2 - v_dot_2.subs(qdd2, 0)
    Z = sp.Matrix([0, 0, 1])
    assert sp.expand(coriolis - 2 * t.omega[1].cross(qd2 * Z)) == sp.zeros(3, 1)
    assert sliding == qdd2 * Z


def test_02_the_worked_step_of_the_twisted_arm():
    from spacedyn.exercises.nb02 import TWISTED_2R

    m = model()
    twisted = sd.load_robot(TWISTED_2R)
    t = sd.newton_euler(twisted.symbolic(), m.q, m.qd, m.qdd)
    (q1, q2), (qd1, qd2) = m.q, m.qd
    assert zero(t.omega[1] - sp.Matrix([qd1 * sp.sin(q2), qd1 * sp.cos(q2), qd2]))


# ---------------------------------------------------------------- 03 inward iteration

def test_03_the_trace_obeys_the_force_and_moment_balance_of_link_1():
    m = model()
    t = m.trace
    L1 = arm().symbols["L1"]
    R12, P12 = t.R[1], t.P[1]
    Pc1 = sp.Matrix([L1 / 2, 0, 0])
    assert zero(t.f[0] - (R12 * t.f[1] + t.F[0]))
    assert zero(t.n[0] - (t.N[0] + R12 * t.n[1] + Pc1.cross(t.F[0]) + P12.cross(R12 * t.f[1])))


def test_03_the_joint_torques_are_the_z_components_and_the_closed_form():
    m = model()
    free = no_wrench(m)
    n1, n2 = (sd.tidy(m.trace.n[i].xreplace(free)) for i in range(2))
    tau_free = sd.tidy(m.trace.tau.xreplace(free))
    assert tau_free[0] == n1[2] and tau_free[1] == n2[2]
    assert zero(tau_free - m.tau.xreplace(free))
    assert n1[0] == 0 and n1[1] == 0 and n2[0] == 0 and n2[1] == 0       # a planar arm: moments about z only


def test_03_the_numeric_trace_at_a_state():
    m = model()
    q, qd, qdd = np.array([0.3, 0.7]), np.array([0.8, -0.5]), np.array([1.2, 0.6])
    num = sd.newton_euler(arm(), q, qd, qdd)
    state = {**dict(zip(m.q, q)), **dict(zip(m.qd, qd)), **dict(zip(m.qdd, qdd)), **arm().values, **no_wrench(m)}
    at = lambda expr: np.array(expr.xreplace(state), dtype=float).reshape(-1)  # noqa: E731
    for i in range(2):
        assert np.allclose(num.f[i], at(m.trace.f[i]), **TIGHT) and np.allclose(num.n[i], at(m.trace.n[i]), **TIGHT)
    assert np.allclose(num.tau, sd.inverse_dynamics(arm(), q, qd, qdd), **TIGHT)
    assert np.allclose(num.tau, at(m.trace.tau), **TIGHT)
    assert np.allclose(num.tau, [9.1571, 1.5699], atol=5e-5)


def test_03_gravity_torques_are_the_torques_at_rest_and_scale_with_g():
    m = model()
    g = arm().symbols["g"]
    at_rest = {**{s: 0 for s in [*m.qd, *m.qdd]}, **no_wrench(m)}
    assert zero(m.trace.tau.xreplace(at_rest) - m.G)
    assert zero((m.trace.tau - m.trace.tau.xreplace({g: 0})).xreplace(no_wrench(m)) - m.G)
    assert zero(m.trace.v_dot[0].xreplace(at_rest) - sp.Matrix([g * sp.sin(m.q[0]), g * sp.cos(m.q[0]), 0]))
    q, rest = np.array([0.3, 0.7]), np.zeros(2)
    G_earth = sd.newton_euler(arm(), q, rest, rest).tau
    assert np.allclose(G_earth, sd.gravity_torques(arm(), q), **TIGHT)
    for value in (9.81, sd.GRAVITY_PRESETS["moon"], sd.GRAVITY_PRESETS["orbit"]):
        assert np.allclose(sd.gravity_torques(arm().with_parameters(g=value), q), G_earth * value / 9.81, **TIGHT)


def test_03_the_wrench_enters_as_j_transpose_f_and_agrees_with_pinocchio():
    m = model()
    wrench_part = sd.tidy(m.trace.tau - m.trace.tau.xreplace(no_wrench(m)))
    assert sp.simplify(wrench_part - m.J.T * m.f_ext) == sp.zeros(2, 1)
    q, qd, qdd = np.array([0.3, 0.7]), np.array([0.8, -0.5]), np.array([1.2, 0.6])
    f_ext = np.array([3.0, -5.0, 2.0, 0.1, -0.2, 0.4])
    tau_push = sd.inverse_dynamics(arm(), q, qd, qdd, f_ext)
    tau_free = sd.inverse_dynamics(arm(), q, qd, qdd)
    assert np.allclose(tau_push - tau_free, sd.jacobian(arm(), q).T @ f_ext, **TIGHT)
    assert np.allclose(tau_push, pinocchio_reference(arm()).inverse_dynamics(q, qd, qdd, f_ext), rtol=0, atol=1e-10)


@lru_cache(maxsize=None)
def rp_slider():
    from spacedyn.exercises.nb03 import RP_SLIDER

    return sd.load_robot(RP_SLIDER)


def test_03_friction_is_added_at_the_joint():
    rp = rp_slider()
    rp_model = sd.derive(rp)
    t = rp_model.trace
    free = no_wrench(rp_model)
    n1_z, f2_z = sd.tidy(t.n[0][2].xreplace(free)), sd.tidy(t.f[1][2].xreplace(free))
    assert zero(t.tau.xreplace(free) - sp.Matrix([n1_z, f2_z]) - t.friction)
    assert t.friction == rp_model.F
    assert zero(t.f[1].xreplace(free) - t.F[1])                         # nothing beyond the slider
    q, qd, qdd = np.array([0.3, 0.5]), np.array([1.0, -0.2]), np.array([0.5, 0.1])
    no_friction = rp.with_parameters(b1=0.0, c1=0.0, b2=0.0, c2=0.0)
    tau = sd.inverse_dynamics(rp, q, qd, qdd)
    by_hand = np.array([0.08 * 1.0 + 0.4 * 1, 1.2 * (-0.2) + 2.0 * (-1)])
    assert np.allclose(tau - sd.inverse_dynamics(no_friction, q, qd, qdd), by_hand, **TIGHT)
    assert np.allclose(sd.friction_torques(rp, qd), by_hand, **TIGHT)
    assert np.allclose(tau, sd.newton_euler(rp, q, qd, qdd).tau, **TIGHT)


def test_03_the_coulomb_step_of_the_slider_is_twice_its_coefficient():
    rp = rp_slider()
    hold, rest = np.array([0.3, 0.5]), np.zeros(2)
    up = sd.inverse_dynamics(rp, hold, [0.0, 1e-6], rest)[1]
    down = sd.inverse_dynamics(rp, hold, [0.0, -1e-6], rest)[1]
    assert up - down == pytest.approx(2 * rp.parameters["c2"] + 2 * 1e-6 * rp.parameters["b2"], abs=1e-12)


# ---------------------------------------------------------------- 04 mass matrix, Coriolis and gravity

def test_04_special_runs_of_the_recursion_give_m_v_g():
    m = model()
    sym = arm().symbolic()
    weightless = sym.with_gravity("zero")
    q, qd, rest = list(m.q), list(m.qd), [0, 0]
    assert zero(sd.newton_euler(sym, q, rest, rest).tau - m.G)
    assert zero(sd.newton_euler(weightless, q, qd, rest).tau - m.V)
    M_run = sp.Matrix.hstack(*[sd.newton_euler(weightless, q, rest, unit).tau for unit in ([1, 0], [0, 1])])
    assert zero(M_run - m.M)
    assert sp.simplify(sd.tidy(m.trace.tau - m.tau)) == sp.zeros(2, 1)


def test_04_the_mass_matrix_is_symmetric_positive_definite():
    m = model()
    L1, L2, m1, m2 = (arm().symbols[n] for n in ("L1", "L2", "m1", "m2"))
    q2 = m.q[1]
    assert m.M == m.M.T
    assert sd.tidy(sd.tidy(m.M.det()) - L1**2 * L2**2 * m2 * (4 * m1 + 12 * m2 - 9 * m2 * sp.cos(q2)**2) / 36) == 0
    assert sp.simplify(m.M[1, 1] - m2 * L2**2 / 3) == 0                  # a rod turning about its end
    Q = np.random.default_rng(4).uniform(-np.pi, np.pi, size=(1000, 2))
    eigenvalues = np.linalg.eigvalsh(sd.mass_matrix(arm(), Q))
    assert (eigenvalues > 0).all()
    assert eigenvalues[:, 0].min() == pytest.approx(0.0157, abs=5e-5)
    assert eigenvalues[:, 1].max() == pytest.approx(0.7112, abs=5e-5)


def test_04_mdot_minus_2c_is_skew_and_c_qd_is_v():
    m = model()
    C = sd.tidy(m.coriolis_matrix())
    N = sd.tidy(m.mass_matrix_derivative() - 2 * C)
    assert zero(N + N.T)
    assert zero(C * m.qd - m.V)


def test_04_the_point_mass_2r_is_craigs_closed_form():
    m = model()
    pm = sd.derive(sd.load_robot("planar_2r_point_masses"))
    L1, L2, m1, m2, g = (arm().symbols[n] for n in ("L1", "L2", "m1", "m2", "g"))
    q1, q2 = m.q
    qd1, qd2 = m.qd
    qdd1, qdd2 = pm.qdd
    c1, c2, s2, c12 = sp.cos(q1), sp.cos(q2), sp.sin(q2), sp.cos(q1 + q2)
    craig = sp.Matrix([
        m2 * L2**2 * (qdd1 + qdd2) + m2 * L1 * L2 * c2 * (2 * qdd1 + qdd2) + (m1 + m2) * L1**2 * qdd1
        - m2 * L1 * L2 * s2 * qd2**2 - 2 * m2 * L1 * L2 * s2 * qd1 * qd2 + m2 * L2 * g * c12 + (m1 + m2) * L1 * g * c1,
        m2 * L1 * L2 * c2 * qdd1 + m2 * L1 * L2 * s2 * qd1**2 + m2 * L2 * g * c12 + m2 * L2**2 * (qdd1 + qdd2)])
    assert sp.simplify(pm.tau.xreplace(no_wrench(pm)) - craig) == sp.zeros(2, 1)


def test_04_generated_functions_agree_with_the_numeric_path():
    m = model()
    M_fun, V_fun, G_fun, tau_fun = (m.function(name) for name in ("M", "V", "G", "tau"))
    rng = np.random.default_rng(4)
    for _ in range(5):
        qs, qds, qdds = rng.uniform(-2, 2, size=(3, 2))
        w = rng.uniform(-5, 5, size=6)
        assert np.allclose(M_fun(qs), sd.mass_matrix(arm(), qs), **TIGHT)
        assert np.allclose(V_fun(qs, qds), sd.coriolis_centrifugal(arm(), qs, qds), **TIGHT)
        assert np.allclose(G_fun(qs), sd.gravity_torques(arm(), qs), **TIGHT)
        assert np.allclose(tau_fun(qs, qds, qdds, w), sd.inverse_dynamics(arm(), qs, qds, qdds, w), rtol=0, atol=1e-11)
    assert np.allclose(M_fun(np.array([0.3, 0.7])), [[0.5937, 0.1686], [0.1686, 0.0768]], atol=5e-5)


@lru_cache(maxsize=None)
def puma():
    with pytest.warns(sd.RobotFileWarning, match=r"joint 1.*triangle inequality"):
        return sd.load_robot("puma560")


@lru_cache(maxsize=None)
def puma_model():
    return sd.derive(puma())


def test_04_the_puma_warning_is_about_inertia_that_never_reaches_a_torque():
    """The notebook shows the loader's warning and explains it: link 1's Ixx, Iyy (0 as published) enter no
    torque. A PUMA whose link 1 has a physical tensor (Ixx = Iyy = Izz / 2) has the same M, V, G."""
    data = yaml.safe_load((ROBOTS / "puma560.yaml").read_text())
    physical = copy.deepcopy(data)
    physical["joints"][0]["inertia"].update(xx=0.175, yy=0.175)
    rounder = sd.load_robot(physical)                         # no warning: the triangle inequality holds
    rng = np.random.default_rng(0)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-2, 2, size=(3, 6))
        assert np.allclose(sd.inverse_dynamics(rounder, q, qd, qdd), sd.inverse_dynamics(puma(), q, qd, qdd), **TIGHT)
        assert np.allclose(sd.mass_matrix(rounder, q), sd.mass_matrix(puma(), q), **TIGHT)
        assert np.allclose(sd.newton_euler(rounder, q, qd, qdd).n[0], sd.newton_euler(puma(), q, qd, qdd).n[0], **TIGHT)


def test_04_the_puma_model_structure():
    pm = puma_model()
    assert pm.M == pm.M.T
    depends = lambda expr: sorted(s.name for s in expr.free_symbols if s in set(pm.q))  # noqa: E731
    assert depends(pm.M) == ["q2", "q3", "q4", "q5"]        # not q1 (the waist) nor q6 (a symmetric last link)
    assert depends(pm.G) == ["q2", "q3", "q4", "q5"]
    assert sp.count_ops(pm.M[0, 0]) == max(sp.count_ops(e) for e in pm.M)


def test_04_the_puma_numbers_agree_with_the_library_and_pinocchio():
    pm = puma_model()
    pq = np.array([0.1, -0.6, 0.9, 0.4, -0.7, 0.3])
    pqd = np.array([0.5, -0.3, 0.8, -1.0, 0.6, 0.9])
    reference = pinocchio_reference(puma())
    M = pm.function("M")(pq)
    assert np.allclose(M, sd.mass_matrix(puma(), pq), **TIGHT)
    assert np.allclose(M, reference.mass_matrix(pq), rtol=0, atol=1e-10)
    assert np.allclose(pm.function("V")(pq, pqd), sd.coriolis_centrifugal(puma(), pq, pqd), rtol=0, atol=1e-11)
    assert np.allclose(pm.function("G")(pq), sd.gravity_torques(puma(), pq), rtol=0, atol=1e-11)
    assert np.allclose(pm.function("G")(pq), reference.gravity_torques(pq), rtol=0, atol=1e-10)
    assert (np.linalg.eigvalsh(M) > 0).all()
    args = [list(pm.q), list(pm.qd)]
    C = np.array(sp.lambdify(args, pm.coriolis_matrix(), "numpy", cse=True)(pq.tolist(), pqd.tolist()), dtype=float)
    dM = np.array(sp.lambdify(args, pm.mass_matrix_derivative(), "numpy", cse=True)(pq.tolist(), pqd.tolist()),
                  dtype=float)
    N = dM - 2 * C
    assert np.allclose(N + N.T, 0, rtol=0, atol=1e-12)
    assert np.allclose(C @ pqd, sd.coriolis_centrifugal(puma(), pq, pqd), rtol=0, atol=1e-11)


def test_04_a_unit_acceleration_run_gives_a_column_of_m():
    q = np.radians([0, 30, -20, 10, 25, 0])
    column = sd.newton_euler(puma().with_gravity("zero"), q, np.zeros(6), [0, 1, 0, 0, 0, 0]).tau
    assert np.allclose(column, sd.mass_matrix(puma(), q)[:, 1], **TIGHT)
