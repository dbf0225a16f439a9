"""Notebook helpers: answer checks, sweeps, trajectories and drawings."""

import matplotlib

matplotlib.use("Agg")

import numpy as np  # noqa: E402
import sympy as sp  # noqa: E402

import spacedyn as sd  # noqa: E402
from spacedyn.analysis import joint_sweep, peak_torques, quintic  # noqa: E402
from spacedyn.plotting import draw_arm, plot_torques  # noqa: E402
from spacedyn.teaching import check, equation  # noqa: E402


def test_check_names_the_differing_component():
    qd1, qd2 = sp.symbols("qd1 qd2", real=True)
    expected = sp.Matrix([0, 0, qd1 + qd2])
    assert check([0, 0, qd2 + qd1], expected).ok
    wrong = check([0, 0, qd1], expected, "omega_2")
    assert not wrong.ok and "component z" in wrong.message and "qd2 coefficient is missing" in wrong.message
    assert "qd1 + qd2" not in wrong.message                  # the expected answer is never given away
    assert not check([0, 0], expected).ok
    x = sp.Symbol("x")
    assert check(sp.sin(x) ** 2 + sp.cos(x) ** 2, 1).ok   # equal after exact simplification


def test_check_with_a_numeric_tolerance():
    tau = np.array([1.0, 2.0])
    assert not check(tau + 1e-12, tau).ok                  # exact by default
    assert check(tau + 1e-12, tau, atol=1e-9).ok
    wrong = check(tau + [0, 1e-3], tau, "tau", atol=1e-9)
    assert not wrong.ok and "component 2" in wrong.message


def test_equation_uses_dotted_rates():
    qd1 = sp.Symbol("qd1")
    assert equation(r"\omega", 2 * qd1) == r"\omega = 2 \dot{q}_{1}"


def test_sweep_holds_the_other_joints():
    arm = sd.load_robot("planar_2r")
    angles = np.linspace(0, np.pi, 5)
    tau = joint_sweep(arm, 1, angles, hold=[0.3, 0.0], qd=[0.0, 1.0])
    for k, angle in enumerate(angles):
        np.testing.assert_allclose(tau[k], sd.inverse_dynamics(arm, [0.3, angle], [0, 1.0], [0, 0]), atol=1e-12)


def test_quintic_is_rest_to_rest_and_consistent():
    t, q, qd, qdd = quintic([0, 1], [1, -1], 2.0, steps=401)
    np.testing.assert_allclose(q[0], [0, 1]) and np.testing.assert_allclose(q[-1], [1, -1])
    np.testing.assert_allclose(qd[[0, -1]], 0, atol=1e-12)
    np.testing.assert_allclose(qdd[[0, -1]], 0, atol=1e-12)
    np.testing.assert_allclose(np.gradient(q, t, axis=0)[1:-1], qd[1:-1], atol=1e-4)
    np.testing.assert_allclose(peak_torques([[1, -3], [-2, 2]]), [2, 3])


def test_drawings_have_labelled_axes():
    ax = draw_arm(sd.load_robot("planar_2r"), [0.3, 0.5])
    assert ax.get_xlabel() == "x$_0$ [m]" and ax.name == "rectilinear"
    ax3 = draw_arm(sd.load_robot("panda"), np.zeros(7))
    assert ax3.name == "3d"
    ax = plot_torques(np.arange(3), np.ones((3, 2)), "q1 [deg]")
    assert ax.get_ylabel() == "torque [N m]" and len(ax.lines) == 2
    matplotlib.pyplot.close("all")
