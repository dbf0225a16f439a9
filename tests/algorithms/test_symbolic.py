"""derive(): the closed forms, against the textbook and against the numeric recursion."""

import numpy as np
import pytest
import sympy as sp
from support.robots import load_quietly, random_states

import spacedyn as sd


def _zero(expr):
    return sp.simplify(sp.expand_trig(sp.expand(expr))) == 0


@pytest.fixture(scope="module")
def point_masses():
    return sd.derive(sd.load_robot("planar_2r_point_masses"))


def test_point_mass_arm_equals_the_textbook_closed_form(point_masses):
    model = point_masses
    q1, q2 = model.q
    qd1, qd2 = model.qd
    qdd1, qdd2 = model.qdd
    L1, L2, m1, m2, g = sp.symbols("L1 L2 m1 m2 g", real=True)
    c1, c2, s2, c12 = sp.cos(q1), sp.cos(q2), sp.sin(q2), sp.cos(q1 + q2)
    # Craig, Introduction to Robotics, example 6.7 (point masses at the link ends, gravity along -y0).
    tau1 = (m2 * L2**2 * (qdd1 + qdd2) + m2 * L1 * L2 * c2 * (2 * qdd1 + qdd2) + (m1 + m2) * L1**2 * qdd1
            - m2 * L1 * L2 * s2 * qd2**2 - 2 * m2 * L1 * L2 * s2 * qd1 * qd2
            + m2 * L2 * g * c12 + (m1 + m2) * L1 * g * c1)
    tau2 = m2 * L1 * L2 * c2 * qdd1 + m2 * L1 * L2 * s2 * qd1**2 + m2 * L2 * g * c12 + m2 * L2**2 * (qdd1 + qdd2)
    # The wrench the tool exerts, [f_x, f_y, f_z, n_x, n_y, n_z], enters through J^T.
    fx, fy, _, _, _, nz = model.f_ext
    s1, s12, c12 = sp.sin(q1), sp.sin(q1 + q2), sp.cos(q1 + q2)
    wrench1 = -(L1 * s1 + L2 * s12) * fx + (L1 * c1 + L2 * c12) * fy + nz
    wrench2 = -L2 * s12 * fx + L2 * c12 * fy + nz
    assert sp.simplify(model.tau[0] - tau1 - wrench1) == 0
    assert sp.simplify(model.tau[1] - tau2 - wrench2) == 0
    # Parameters stay symbols.
    assert {L1, L2, m1, m2, g} <= model.M.free_symbols | model.G.free_symbols


def test_uniform_rod_arm_terms():
    model = sd.derive(sd.load_robot("planar_2r"))
    q1, q2 = model.q
    qd1, qd2 = model.qd
    L1, L2, m1, m2, g = sp.symbols("L1 L2 m1 m2 g", real=True)
    c2, s2 = sp.cos(q2), sp.sin(q2)
    M = sp.Matrix([[m1 * L1**2 / 3 + m2 * (L1**2 + L2**2 / 3 + L1 * L2 * c2), m2 * (L2**2 / 3 + L1 * L2 * c2 / 2)],
                   [m2 * (L2**2 / 3 + L1 * L2 * c2 / 2), m2 * L2**2 / 3]])
    V = sp.Matrix([-m2 * L1 * L2 * s2 * (qd1 * qd2 + qd2**2 / 2), m2 * L1 * L2 * s2 * qd1**2 / 2])
    G = sp.Matrix([(m1 / 2 + m2) * g * L1 * sp.cos(q1) + m2 * g * L2 / 2 * sp.cos(q1 + q2),
                   m2 * g * L2 / 2 * sp.cos(q1 + q2)])
    for ours, theirs in ((model.M, M), (model.V, V), (model.G, G)):
        assert all(_zero(e) for e in ours - theirs)
        assert ours == theirs.applyfunc(sp.expand)  # exact and expanded, cos(q1 + q2) kept whole
    assert model.F == sp.zeros(2, 1)


def test_latex_shows_dotted_rates(point_masses):
    text = point_masses.latex("V")
    assert r"\dot{q}_{2}" in text and "qd" not in text


def _friction_arm():
    """A 3-DoF chain mixing joint types, with friction, a tool and twisted axes."""
    return sd.load_robot({
        "name": "rpr", "parameters": {"m": 2.0, "b": 0.3, "c": 0.7},
        "gravity": [0.0, -1.0, -9.0],
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0.2, "theta": 0, "mass": "m", "com": [0.1, 0, 0.05],
             "inertia": {"xx": 0.02, "yy": 0.03, "zz": 0.04, "xy": 0.001}, "friction": {"viscous": "b", "coulomb": "c"}},
            {"type": "prismatic", "a": 0.3, "alpha": "-pi/2", "d": 0.1, "theta": "pi/6", "mass": 1.5,
             "com": [0, 0.02, -0.1], "inertia": {"xx": 0.01, "yy": 0.012, "zz": 0.005}, "friction": {"viscous": 0.2}},
            {"type": "revolute", "a": 0.05, "alpha": "pi/2", "d": 0, "theta": 0.4, "mass": 0.8,
             "com": [0.05, 0.01, 0.02], "inertia": {"xx": 0.004, "yy": 0.005, "zz": 0.003, "yz": -0.0005}},
        ],
        "tool": {"a": 0.1, "d": 0.05, "alpha": 0.3},
    })


@pytest.fixture(scope="module")
def rpr_model():
    return sd.derive(_friction_arm())


def test_closed_form_equals_the_symbolic_recursion(rpr_model):
    # tau = M qdd + V + G + F + J^T f_ext, against the traced recursion with every symbol present.
    model = rpr_model
    difference = model.tau - model.trace.tau
    rng = np.random.default_rng(4)
    symbols = list(model.q) + list(model.qd) + list(model.qdd) + list(model.f_ext) + list(model.parameters)
    f = sp.lambdify(symbols, difference, "numpy")
    for _ in range(5):
        values = rng.normal(size=len(symbols))
        assert np.abs(f(*values)).max() < 1e-9


def test_the_trace_is_made_when_first_read_and_is_the_recursion():
    arm = load_quietly("planar_2r")
    model = sd.derive(arm)
    assert model.trace._value is None  # M, V, G, J come from the ring: derive does not need it
    eager = sd.newton_euler(arm.symbolic(), model.q, model.qd, model.qdd, model.f_ext)
    assert model.trace.tau == eager.tau and model.trace.omega == eager.omega
    assert repr(model.trace) == repr(eager)


@pytest.mark.parametrize("inertial", [None, "symbols"])
def test_a_derived_model_pickles_and_rebuilds_what_it_made_on_demand(inertial):
    import pickle

    model = sd.derive(load_quietly("planar_2r"), inertial=inertial)
    tau = model.function("tau")  # a numpy function, and Y still to build: neither pickles as such
    again = pickle.loads(pickle.dumps(model))
    assert again.M == model.M and again.trace.tau == model.trace.tau
    assert sp.simplify(again.regressor - model.regressor) == sp.zeros(*model.regressor.shape)
    state = [0.3, -0.7], [0.4, 1.1], [-0.5, 0.9]
    np.testing.assert_allclose(again.function("tau")(*state), tau(*state), rtol=1e-12)


@pytest.mark.parametrize("name", ["planar_2r", "puma560", "stanford_arm"])
def test_lambdified_model_equals_inverse_dynamics(name):
    robot = load_quietly(name)
    model = sd.derive(robot)
    q, qd, qdd = random_states(robot, 5, seed=1)
    w = np.random.default_rng(2).normal(size=(5, 6))
    tau = model.function("tau")
    for k in range(5):
        expected = sd.inverse_dynamics(robot, q[k], qd[k], qdd[k], w[k])
        np.testing.assert_allclose(tau(q[k], qd[k], qdd[k], w[k]), expected, rtol=1e-9,
                                   atol=1e-9 * np.abs(expected).max())
        np.testing.assert_allclose(model.function("M")(q[k]), sd.mass_matrix(robot, q[k]), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(model.function("G")(q[k]), sd.gravity_torques(robot, q[k]), rtol=1e-9,
                                   atol=1e-10)
        np.testing.assert_allclose(model.function("V")(q[k], qd[k]), sd.coriolis_centrifugal(robot, q[k], qd[k]),
                                   rtol=1e-9, atol=1e-10)
        np.testing.assert_allclose(model.function("J")(q[k]), sd.jacobian(robot, q[k]), atol=1e-12)


def test_lambdified_friction_model(rpr_model):
    robot = _friction_arm()
    q, qd, qdd = random_states(robot, 4, seed=3)
    for k in range(4):
        np.testing.assert_allclose(rpr_model.function("tau")(q[k], qd[k], qdd[k], np.zeros(6)),
                                   sd.inverse_dynamics(robot, q[k], qd[k], qdd[k]), rtol=1e-9, atol=1e-12)
        np.testing.assert_allclose(rpr_model.function("F")(qd[k]), sd.friction_torques(robot, qd[k]), atol=1e-14)


@pytest.mark.parametrize("robot_of", [lambda: sd.load_robot("planar_2r"), _friction_arm], ids=["2r", "rpr"])
def test_mass_matrix_derivative_minus_twice_coriolis_is_skew(robot_of):
    model = sd.derive(robot_of(), fold=True)
    C = model.coriolis_matrix()
    N = model.mass_matrix_derivative() - 2 * C
    args = list(model.q) + list(model.qd)
    skew = sp.lambdify(args, N + N.T, "numpy")
    v_from_c = sp.lambdify(args, C * model.qd - model.V, "numpy")
    rng = np.random.default_rng(5)
    n = len(model.q)
    for _ in range(5):
        values = rng.normal(size=len(args))
        assert np.abs(skew(*values)).max() < 1e-10
        assert np.abs(v_from_c(*values)).max() < 1e-10
        q, qd = values[:n], values[n:]
        numeric = model.function("dM")(q, qd) - 2 * model.function("C")(q, qd)
        np.testing.assert_allclose(numeric, -numeric.T, atol=1e-10)


def test_fully_symbolic_inertials_are_symbols():
    robot = load_quietly("puma560").symbolic(inertial=True)
    model = sd.derive(robot)
    names = {s.name for s in model.M.free_symbols}
    assert {"m2", "Izz1", "cx2"} <= names
    # Folding the defaults back in gives the numeric robot's mass matrix.
    q = [0.1, -0.4, 0.3, 0.9, -0.2, 0.5]
    numeric = np.array(model.M.xreplace(model.parameters).xreplace(dict(zip(model.q, q))), dtype=float)
    np.testing.assert_allclose(numeric, sd.mass_matrix(load_quietly("puma560"), q), rtol=1e-9, atol=1e-12)


def test_symbolic_kinematics_match_numeric():
    robot = sd.load_robot("planar_2r")
    q = sp.symbols("q1 q2", real=True)
    pose = sd.forward_kinematics(robot.symbolic(), q)
    values = {**robot.values, q[0]: 0.3, q[1]: -0.8}
    np.testing.assert_allclose(np.array(pose.xreplace(values), dtype=float), sd.forward_kinematics(robot, [0.3, -0.8]),
                               atol=1e-14)


def test_tidy_is_exact_and_reduces_squares():
    x, y = sp.symbols("x y", real=True)
    expr = sp.sin(x) ** 2 * y + sp.cos(x) ** 2 * y + sp.sin(x) ** 3
    tidied = sd.tidy(expr)
    assert not tidied.has(sp.sin(x) ** 2)
    assert sp.simplify(tidied - expr) == 0
