"""Feedback of spacedyn.teaching.check and choice: where and how an answer is wrong, never the answer itself.

The wrong answers are the ones students write for the 2R arm of the notebooks: a missing 1/2, a sign
error in a cos term, a forgotten gravity or payload term, two components swapped, a number off by 10 %.
"""

import time

import numpy as np
import pytest
import sympy as sp

import spacedyn as sd
from spacedyn.algorithms.symbolic import latex
from spacedyn.teaching import Check, check, choice


@pytest.fixture(scope="module")
def arm():
    robot = sd.load_robot("planar_2r")
    model = sd.derive(robot)
    symbols = robot.symbolic().symbols
    no_wrench = {s: 0 for s in model.f_ext}
    return dict(robot=robot, model=model, no_wrench=no_wrench, **{k: symbols[k] for k in ("L1", "L2", "m1", "m2", "g")},
                q1=model.q[0], q2=model.q[1], qd1=model.qd[0], qd2=model.qd[1], qdd1=model.qdd[0], qdd2=model.qdd[1])


def hidden(result, *expected):
    """Neither the text nor the LaTeX of any expected entry (or part) is in the message."""
    for e in expected:
        for entry in (sp.Matrix(e) if isinstance(e, sp.MatrixBase) else [e]):
            assert sp.sstr(entry) not in result.message, (sp.sstr(entry), result.message)
            assert str(entry) not in result.message
            assert latex(entry) not in result.message
    assert result.expected_latex is None and "expected:" not in result.message


def tau_parts(a, joint):
    m = a["model"]
    return m.M[joint, 0] * a["qdd1"], m.M[joint, 1] * a["qdd2"], m.V[joint], m.G[joint]


# --- expressions: which part is wrong, and how -------------------------------------------------------

def test_a_missing_half_in_a_qdd_coefficient(arm):
    m, cos = arm["model"], sp.cos
    expected = m.tau[0].xreplace(arm["no_wrench"])
    M12 = arm["m2"] * arm["L2"] ** 2 / 3 + arm["m2"] * arm["L1"] * arm["L2"] * cos(arm["q2"])   # forgot the 1/2
    inertia1, _, V1, G1 = tau_parts(arm, 0)
    result = check(inertia1 + M12 * arm["qdd2"] + V1 + G1, expected, "tau_1")
    assert not result.ok and result.status == "wrong" and not bool(result)
    assert result.message.startswith("not quite: tau_1: your qdd2 coefficient is a factor 2 too large in its term "
                                     "in cos(q2)")
    assert "right" in result.message.split(";", 1)[1]                # the other parts are said to be right
    assert "gravity" not in result.message.split(";", 1)[0]
    hidden(result, expected, m.M[0, 1], m.M[0, 1] * arm["qdd2"])


def test_a_sign_error_in_a_cos_term_of_the_gravity_part(arm):
    L1, L2, m1, m2, g, q1, q2 = (arm[k] for k in ("L1", "L2", "m1", "m2", "g", "q1", "q2"))
    expected = arm["model"].tau[0].xreplace(arm["no_wrench"])
    G1 = g * (m1 * L1 / 2 * sp.cos(q1) + m2 * L1 * sp.cos(q1) - m2 * L2 / 2 * sp.cos(q1 + q2))   # - instead of +
    inertia1, inertia2, V1, _ = tau_parts(arm, 0)
    result = check(inertia1 + inertia2 + V1 + G1, expected, "tau_1")
    assert "your gravity part has the wrong sign in its term in cos(q1 + q2)" in result.message
    assert "qdd" not in result.message.split(";")[0]
    hidden(result, expected, arm["model"].G[0])


def test_a_forgotten_gravity_term(arm):
    expected = arm["model"].tau[1].xreplace(arm["no_wrench"])
    inertia1, inertia2, V2, _ = tau_parts(arm, 1)
    result = check(inertia1 + inertia2 + V2, expected, "tau_2")
    assert result.message.startswith("not quite: tau_2: your gravity part is missing;")
    assert "qdd1 coefficient, qdd2 coefficient and qd1**2 coefficient are right" in result.message
    hidden(result, expected, arm["model"].G[1])


def test_a_forgotten_wrench_at_the_tool(arm):
    expected = arm["model"].tau[1]                                   # with f_x ... n_z
    result = check(sum(tau_parts(arm, 1)), expected, "tau_2")
    assert "your f_x, f_y and n_z coefficients are missing" in result.message
    hidden(result, expected, (arm["model"].J.T * arm["model"].f_ext)[1])


def test_a_forgotten_payload_term(arm):
    """Notebook 03's exercise: tau_2 at rest holding a weight W at the tool."""
    m, W = arm["model"], sp.Symbol("W", positive=True)
    at_rest = {**{s: 0 for s in [*m.qd, *m.qdd]}, **arm["no_wrench"], m.f_ext[1]: W}
    expected = m.tau[1].xreplace(at_rest)
    L2, m2, g, q1, q2 = (arm[k] for k in ("L2", "m2", "g", "q1", "q2"))
    assert check(L2 * sp.cos(q1 + q2) * (m2 * g / 2 + W), expected, "tau_2").ok
    result = check(L2 * sp.cos(q1 + q2) * m2 * g / 2, expected, "tau_2")
    assert "your terms in q only are missing" in result.message and "with W (not in your answer)" in result.message
    assert "your gravity part is right" in result.message
    hidden(result, expected)


def test_a_wrong_mass_names_the_symbols_involved(arm):
    L2, m1, m2, g, q1, q2 = (arm[k] for k in ("L2", "m1", "m2", "g", "q1", "q2"))
    expected = arm["model"].G[1]
    result = check(L2 * g * m1 * sp.cos(q1 + q2) / 2, expected, "G_2")
    assert "differs by a factor involving m1 and m2" in result.message
    assert "note: your answer uses m1, which the expected answer does not" in result.message
    hidden(result, expected)


def test_a_whole_entry_off_by_a_factor_or_a_sign(arm):
    V = arm["model"].V
    assert check(2 * V[0], V[0], "V_1").message == "not quite: V_1 is a factor 2 too large."
    assert check(V[0] / 2, V[0], "V_1").message == "not quite: V_1 is a factor 2 too small."
    # any other factor is not named (the expected expression would be the answer divided by it): a band only
    assert check(V[0] / 3, V[0], "V_1").message == ("not quite: V_1 is too small by a constant factor, less than "
                                                    "half what it should be.")
    assert check(-3 * V[0], V[0], "V_1").message == ("not quite: V_1 has the wrong sign and is too large by a "
                                                     "constant factor, more than twice what it should be.")
    assert check(-V[1], V[1], "V_2").message == "not quite: V_2 has the wrong sign."
    result = check(V[1] * sp.Rational(11, 10), V[1], "V_2")
    assert result.message == "not quite: V_2 is too large by a constant factor, by 5 % to 25 %."


def test_a_velocity_product_coefficient(arm):
    m, L1, L2, m2, q2, qd1, qd2 = (arm[k] for k in ("model", "L1", "L2", "m2", "q2", "qd1", "qd2"))
    answer = -m2 * L1 * L2 * sp.sin(q2) * (qd1 * qd2 + qd2 ** 2)   # qd2^2 without its 1/2
    result = check(answer, m.V[0], "V_1")
    assert "your qd2**2 coefficient is a factor 2 too large" in result.message
    assert "qd1*qd2 coefficient is right" in result.message
    hidden(result, m.V[0])


def test_wrong_functions_are_named_by_kind(arm):
    L1, L2, m2, q2 = (arm[k] for k in ("L1", "L2", "m2", "q2"))
    expected = arm["model"].M[0, 1]
    result = check(m2 * L2 ** 2 / 3 + m2 * L1 * L2 * sp.sin(q2) / 2, expected, "M_12")
    assert result.message == "not quite: M_12 has an extra term in sin(q2) and is missing a term in cos(q2)."
    result = check(m2 * L2 ** 2 / 3, expected, "M_12")
    assert result.message == "not quite: M_12 is missing a term in cos(q2) with L1 (not in your answer)."
    hidden(result, expected)


def test_a_sign_error_inside_a_sum_of_angles(arm):
    L1, L2, q1, q2 = (arm[k] for k in ("L1", "L2", "q1", "q2"))
    x = L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2)
    result = check(L1 * sp.cos(q1) - L2 * sp.cos(q1 + q2), x, "the x coordinate of the tool")
    assert result.message == "not quite: the x coordinate of the tool has the wrong sign in its term in cos(q1 + q2)."
    expanded = L1 * sp.cos(q1) + L2 * (sp.cos(q1) * sp.cos(q2) - sp.sin(q1) * sp.sin(q2))
    assert check(expanded, x).ok                                      # equal in another form


def test_a_function_that_is_the_whole_answer_stays_hidden():
    q1, q2 = sp.symbols("q1 q2", real=True)
    result = check(sp.sin(q1 + q2), sp.cos(q1 + q2), "c12")
    assert not result.ok and "cos(q1 + q2)" not in result.message and "a function of q1 and q2" in result.message
    assert "cos(q1 + q2)" in check(sp.sin(q1 + q2), sp.cos(q1 + q2), "c12", reveal=True).message


# --- vectors and matrices ----------------------------------------------------------------------------

def test_swapped_components_of_a_vector(arm):
    p = sd.forward_kinematics(arm["robot"].symbolic(), arm["model"].q)[:3, 3]
    result = check(sp.Matrix([p[1], p[0], p[2]]), p, "the tool position")
    assert result.message == ("not quite: the tool position differs in 2 of 3 components:\n"
                              "  components x and y are swapped")
    hidden(result, p)


def test_a_joint_space_vector_names_its_entries_by_joint_counted_from_1():
    q2, qd1, qd2 = sp.symbols("q2 qd1 qd2", real=True)
    tau = sp.Matrix([qd1 * sp.sin(q2), qd1 * sp.cos(q2), qd2])
    result = check([qd1 * sp.sin(q2), qd1 * sp.cos(q2), -qd2], tau, "tau", entries="joints")
    assert result.message == "not quite: tau differs in 1 of 3 joints:\n  joint 3 has the wrong sign"
    swapped = check([qd1 * sp.cos(q2), qd1 * sp.sin(q2), qd2], tau, "tau", entries="joints")
    assert "joints 1 and 2 are swapped" in swapped.message and " x" not in swapped.message
    hint = check(None, tau, "tau", entries="joints").message
    assert "a 3-vector (one per joint)" in hint and "(x, y, z)" not in hint
    assert "expected 3 (one per joint)" in check([1, 2], [1, 2, 3], "G", entries="joints").message
    assert "joint 2 of G is still None" in check([1, None, 3], [1, 2, 3], "G", entries="joints").message
    assert "component z" in check([1, 2, 4], [1, 2, 3], "f", entries="xyz").message     # Cartesian: x, y, z
    with pytest.raises(ValueError, match="entries='xyz' but the expected answer has 2 entries"):
        check([1, 2], [1, 2], entries="xyz")
    with pytest.raises(ValueError, match="entries='joint'; use 'joints'"):
        check([1, 2], [1, 2], entries="joint")


def test_the_differing_component_and_the_right_part_are_named():
    q2, qd1, qd2 = sp.symbols("q2 qd1 qd2", real=True)
    expected = sp.Matrix([qd1 * sp.sin(q2), qd1 * sp.cos(q2), qd2])
    result = check([qd1 * sp.sin(q2), qd1 * sp.cos(q2), -qd2], expected, "omega_2")
    assert result.message == "not quite: omega_2 differs in 1 of 3 components:\n  component z has the wrong sign"
    expected = sp.Matrix([0, 0, qd1 + qd2])
    result = check(sp.Matrix([[0, 0, qd1]]), expected, "omega_2")             # a row is read as the vector
    assert "component z: your qd2 coefficient is missing; your qd1 coefficient is right" in result.message
    v = sp.Matrix([qd1, qd2, qd1, qd2 * 2])
    assert "component 4" in check([qd1, qd2, qd1, qd2], v).message           # 1-based beyond 3 components


def test_matrix_entries_and_a_transposed_matrix(arm):
    J = arm["model"].J
    wrong = J.copy()
    wrong[0, 1] = -wrong[0, 1]
    result = check(wrong, J, "J")
    assert result.message == "not quite: J differs in 1 of 12 entries:\n  entry (1, 2) has the wrong sign"
    assert "is 2 x 6; expected 6 x 2 (transposed?)" in check(J.T, J, "J").message
    q2 = arm["q2"]
    A = sp.Matrix([[1, sp.cos(q2)], [sp.sin(q2), 2]])
    assert check(A.T, A, "A").message == "not quite: A is the transpose of the expected matrix."


# --- numbers -----------------------------------------------------------------------------------------

def test_a_number_off_by_ten_percent_says_which_way_and_a_coarse_band_never_by_how_much(arm):
    tau = sd.inverse_dynamics(arm["robot"], [0.3, 0.2], [0.1, -0.4], [1.0, 2.0])
    assert tau[1] > 0 and tau[0] > 0
    answer = tau * [1.0, 1.1]
    result = check(answer, tau, "tau", unit="N m")
    assert result.message == ("not quite: tau differs in 1 of 2 components:\n"
                              "  component 2 is too large, by 5 % to 25 %")
    for value in (*tau, 0.1 * tau[1]):
        assert str(value) not in result.message and f"{value:.3g}" not in result.message
    assert "10" not in result.message and "N m" not in result.message     # no percentage, no difference
    assert check(tau * [1, -1], tau, "tau").message.endswith("component 2 has the wrong sign")
    doubled = check(tau * [2, 1], tau, "tau").message                        # no factor for a number
    assert doubled.endswith("component 1 is too large, by more than half (at most twice what it should be)")
    assert check(tau[0] * 0.9, tau[0], "tau_1", unit="N m").message == "not quite: tau_1 is too small, by 5 % to 25 %."


@pytest.mark.parametrize("factor, says", [
    (0.01, "is too small, by an order of magnitude or more"),
    (0.3, "is too small, less than half what it should be"),
    (0.6, "is too small, by a quarter to a half"),
    (0.9, "is too small, by 5 % to 25 %"),
    (0.99, "is too small, but close (within 5 %): check your rounding and the values you used"),
    (1.01, "is too large, but close (within 5 %): check your rounding and the values you used"),
    (1.2, "is too large, by 5 % to 25 %"),
    (1.4, "is too large, by a quarter to a half"),
    (1.8, "is too large, by more than half (at most twice what it should be)"),
    (5.0, "is too large, more than twice what it should be"),
    (30.0, "is too large, by an order of magnitude or more"),
    (-1.0, "has the wrong sign"),
    (-1.3, "has the wrong sign and is too large in magnitude, by a quarter to a half"),
    (-0.2, "has the wrong sign and is too small in magnitude, less than half what it should be"),
    (-1.02, "has the wrong sign, and its magnitude is a little off (within 5 %)"),
    (0.0, "is zero, which it should not be"),
])
def test_the_bands_of_a_wrong_number(factor, says):
    assert check(19.33 * factor, 19.33, "tau_1", unit="N m", atol=0.01).message == f"not quite: tau_1 {says}."


def test_a_negative_expected_number_is_described_by_its_magnitude():
    assert check(-2.5, -1.66, "e", unit="deg").message == ("not quite: e is too large in magnitude, by more than "
                                                           "half (at most twice what it should be).")
    assert check(-1.5, -1.66, "e").message == "not quite: e is too small in magnitude, by 5 % to 25 %."
    assert check(1.66, -1.66, "e", atol=0.01).message == "not quite: e has the wrong sign."


def test_an_expected_number_within_round_off_of_zero_is_zero():
    """11.2's joint 1: a solve leaves 7.75e-17 deg where the error is exactly zero; no band, no factor."""
    expected = [7.75e-17, -1.66]
    result = check([0.5, -1.66], expected, "e", unit="deg", atol=0.01, entries="joints")
    assert result.message == "not quite: e differs in 1 of 2 joints:\n  joint 1 is too large"
    assert check([-0.5, -1.66], expected, "e", unit="deg", atol=0.01).message.endswith("component 1 is too small")
    assert check([1e-3, 2.0], [1e-15, 2.0], "x").message.endswith("component 1 is too large")   # no atol: round-off
    assert check(1e-3, 1e-15, "x").message.endswith("by an order of magnitude or more.")  # alone, it is the scale
    assert check(0.004, 0.0, "x", atol=0.01).ok
    assert check(0.3, 0.005, "x", atol=0.01).message == "not quite: x is too large."    # within atol of zero
    assert check(0.0, 0.3, "x", atol=0.01).message == "not quite: x is zero, which it should not be."


@pytest.mark.parametrize("answer, expected, unit, says", [
    (np.radians([30.0, -45.0]), [30.0, -45.0], "deg", "this looks like radians: give it in deg"),
    ([30.0, -45.0], np.radians([30.0, -45.0]), "rad", "this looks like degrees: give it in rad"),
    ([0.0, -0.029], [0.0, -1.6616], "deg", "this looks like radians: give it in deg"),     # rounded, one zero
    ([114.6], [2.0], "rad/s", "this looks like degrees: give it in rad/s"),
])
def test_an_angle_in_the_other_unit_is_named(answer, expected, unit, says):
    result = check(answer, expected, "q", unit=unit, atol=1e-3)
    assert not result.ok and result.message.endswith(f"\n  hint: {says}")
    assert "looks like" not in check(np.array(answer) * 1.5, expected, "q", unit=unit, atol=1e-3).message
    assert "looks like" not in check(answer, expected, "q", unit="N m", atol=1e-3).message


def test_matches_tells_equality_alone():
    from spacedyn.applications.teaching import matches

    q1 = sp.Symbol("q1", real=True)
    assert matches(2.0, 2.0 + 1e-4, atol=1e-3, name="x", unit="N m") and not matches(2.0, 2.1, atol=1e-3)
    assert matches([1, 2], sp.Matrix([1, 2])) and matches(sp.Matrix([[1, 2]]), [1, 2])
    assert matches(sp.cos(q1) ** 2, 1 - sp.sin(q1) ** 2) and not matches(sp.cos(q1), sp.sin(q1))
    assert not matches(None, 1.0) and not matches("text", 1.0) and not matches([1, 2, 3], [1, 2])


def test_numbers_are_exact_up_to_round_off_or_within_atol():
    assert check(0.1 + 0.2, 0.3).ok and check(1.5707963267948966, sp.pi / 2).ok
    assert not check(1.0 + 1e-9, 1.0).ok
    assert check(1.0 + 1e-9, 1.0, atol=1e-6).ok
    result = check(1.0 + 1e-3, 1.0, "x", atol=1e-6, unit="m")
    assert result.message == ("not quite: x is too large, but close (within 5 %): check your rounding and the "
                              "values you used.")
    assert check([2.0, 1e-17], [2.0, 0.0]).ok                         # round-off of a zero entry


def test_numbers_and_expressions_mixed_up(arm):
    q1 = arm["q1"]
    assert "contains q1, but the expected answer is a number" in check(q1, 2.5).message
    assert "is a number, but the expected answer is an expression" in check(2.5, arm["model"].G[1]).message


# --- not answered, malformed -------------------------------------------------------------------------

def test_not_answered_yet_hints_at_the_shape_never_the_value(arm):
    G = arm["model"].G
    result = check(None, G, "G")
    assert result.status == "unanswered" and not result.ok
    assert result.message.startswith("not answered yet: G should be a 2-vector of expressions")
    hidden(result, G)
    assert "a number in N m" in check(None, 2.5, "tau_1", unit="N m").message
    assert "3-vector (x, y, z)" in check(..., sp.Matrix([1, 2, 3])).message
    partial = check([G[0], None], G, "G")
    assert partial.status == "unanswered" and "component 2 of G is still None" in partial.message
    assert Check(False, "not answered yet: later").status == "unanswered"


@pytest.mark.parametrize("answer, says", [
    ("L1*cos(q1)", "is text ('L1*cos(q1)'), not a formula"),
    ([1, 2, 3], "has 3 components; expected 2"),
    ([[1, 2], [3]], "has rows of different lengths"),
    ([1.0, float("nan")], "component 2 is nan"),
    (np.array([1.0, np.inf]), "component 2 is infinite"),
    (np.zeros((2, 2, 2)), "is an array of shape (2, 2, 2)"),
    ({"tau_1": 1.0}, "is a dict"),
    ({1.0, 2.0}, "is a set"),
    ([], "is empty"),
    (True, "is True, a yes/no value"),
    (print, "is a function"),
    (1 + 2j, "is the complex number"),
    (sp.Eq(sp.Symbol("tau"), 1), "is an equation (sp.Eq)"),
    (sp.Symbol("x") / 0, "is infinite"),
    (sp.nan, "is nan"),
    (["1.0", 2.0], "component 1 is text"),
    ("x" * 500, "..."),
])
def test_malformed_answers_are_feedback_not_exceptions(answer, says):
    result = check(answer, [1.0, 2.0], "tau")
    assert not result.ok and result.status == "wrong" and result.message.startswith("not quite: tau")
    assert says in result.message
    assert len(result.message) < 300


def test_symbols_created_without_assumptions_still_match(arm):
    L2, m2 = sp.Symbol("L2"), sp.Symbol("m2")                        # no real=True: other sympy symbols
    assert check(m2 * L2 ** 2 / 3, arm["model"].M[1, 1], "M_22").ok
    result = check(sp.Symbol("m2") * sp.Symbol("l2") ** 2 / 3, arm["model"].M[1, 1], "M_22")
    assert "note: your answer uses l2, which the expected answer does not" in result.message


# --- friction, custom variables, equality fallbacks, bounded time ------------------------------------

def test_friction_parts():
    qd1, qdd1 = sp.symbols("qd1 qdd1", real=True)
    b1, c1, I1 = sp.symbols("b1 c1 I1", positive=True)
    expected = I1 * qdd1 + b1 * qd1 + c1 * sp.sign(qd1)
    result = check(I1 * qdd1 + b1 * qd1, expected, "tau_1")
    assert "your Coulomb friction term (sign(qd1)) is missing" in result.message
    result = check(I1 * qdd1 - b1 * qd1 + c1 * sp.sign(qd1), expected, "tau_1")
    assert "your viscous friction term (qd1 coefficient) has the wrong sign" in result.message
    hidden(result, expected)


def test_variables_choose_the_motion_symbols():
    theta, omega, k = sp.symbols("theta omega k", real=True)
    expected = k * theta * omega + omega ** 2 / 2
    result = check(k * theta * omega + omega ** 2, expected, "E", variables=[omega])
    assert result.message == ("not quite: E: your omega**2 coefficient is a factor 2 too large; "
                              "your omega coefficient is right.")
    with pytest.raises(TypeError):
        check(theta, expected, variables=[theta + 1])                  # the author's mistake, not the learner's


def test_equality_falls_back_to_random_points():
    q1, m = sp.symbols("q1 m", real=True)
    assert check(sp.cos(q1 / 2) ** 2, (1 + sp.cos(q1)) / 2).ok          # half angles: not canonical, equal numerically
    assert check(0.5 * m * sp.cos(q1), m * sp.cos(q1) / 2).ok           # a float for an exact 1/2
    assert check(sp.tan(q1) * sp.cos(q1), sp.sin(q1)).ok
    assert not check(0.5001 * m * sp.cos(q1), m * sp.cos(q1) / 2).ok
    assert check(0.5001 * m * sp.cos(q1), m * sp.cos(q1) / 2).message == (
        "not quite: your answer is too large by a constant factor, but close (within 5 %; a rounded number?).")


def test_a_large_expression_is_checked_in_bounded_time():
    q = sp.symbols("q1:5", real=True)
    qd = sp.symbols("qd1:5", real=True)
    qdd = sp.symbols("qdd1:5", real=True)
    big = sum(sp.cos(q[i] + q[j]) * sp.sin(q[k]) * qdd[i] * sp.Symbol(f"m{k}") + qd[i] * qd[j] * sp.sin(q[k] - q[i])
              for i in range(4) for j in range(4) for k in range(4))
    start = time.perf_counter()
    assert check(big, big).ok
    result = check(big + sp.cos(q[0]) * qdd[1], big, "tau_1")
    assert "your qdd2 coefficient has an extra term in cos(q1)" in result.message
    assert time.perf_counter() - start < 20


# --- reveal, display ---------------------------------------------------------------------------------

def test_reveal_shows_the_expected_answer_in_latex(arm):
    G = arm["model"].G
    result = check(sp.Matrix([G[0], 0]), G, "G", reveal=True)
    assert not result.ok and result.expected_latex == latex(sp.ImmutableMatrix(G))
    assert "$$" + result.expected_latex.replace("&", "&amp;") + "$$" in result._repr_html_()
    assert f"\n  expected: {sp.sstr(list(G))}" in result.message
    right = check(G, G, "G", reveal=True)
    assert right.ok and right.expected_latex and right.message.startswith("right: G is correct.")
    unanswered = check(None, G[1], "G_2", reveal=True)
    assert unanswered.status == "unanswered" and latex(G[1]) == unanswered.expected_latex


def test_html_is_a_coloured_verdict_box_and_text_stays_plain():
    x = sp.Symbol("x")
    boxes = {status: result._repr_html_() for status, result in
             (("right", check(x, x)), ("wrong", check(2 * x, x, "a < b")), ("unanswered", check(None, x)))}
    assert "#2e7d32" in boxes["right"] and ">right</strong>" in boxes["right"]
    assert "#c62828" in boxes["wrong"] and ">not quite</strong>" in boxes["wrong"]
    assert "a &lt; b is a factor 2 too large" in boxes["wrong"]               # escaped, the reason shown
    assert "#757575" in boxes["unanswered"] and ">not answered yet</strong>" in boxes["unanswered"]
    assert all(f"spacedyn-check-{status}" in box for status, box in boxes.items())
    result = check(2 * x, x, "a")
    assert repr(result) == str(result) == result.message == "not quite: a is a factor 2 too large."
    with pytest.raises(ValueError):
        Check(True, "right", "wrong")


# --- multiple choice ---------------------------------------------------------------------------------

OPTIONS = {"a": "joint 1", "b": "joint 2", "c": "both at once"}
WHY = {"a": "Look at the start pose: what lever arm does joint 1 have?", "b": "Joint 2 has half the drive."}


def test_choice():
    unanswered = choice(None, "b", OPTIONS, WHY)
    assert unanswered.status == "unanswered" and "'a': joint 1; 'b': joint 2; 'c': both at once" in unanswered.message
    wrong = choice("a", "b", OPTIONS, WHY)
    assert wrong.status == "wrong" and WHY["a"] in wrong.message
    assert "'b'" not in wrong.message and "joint 2" not in wrong.message and WHY["b"] not in wrong.message
    assert choice("c", "b", OPTIONS, WHY).message == "not quite: 'c' (both at once) is not the right choice."
    right = choice(" B ", "b", OPTIONS, WHY)
    assert right.ok and right.message == "right: 'b' (joint 2). Joint 2 has half the drive."
    assert choice("joint 2", "b", OPTIONS).ok                        # the option's text names it too
    unknown = choice("d", "b", OPTIONS, WHY)
    assert unknown.status == "wrong" and "'d' is not one of the options" in unknown.message and "'c'" in unknown.message
    assert not choice(["a"], "b", OPTIONS).ok and not choice(True, 2, {1: "one", 2: "two"}).ok
    assert choice(np.int64(2), 2, {1: "one", 2: "two"}).ok
    assert "the right choice: 'b' (joint 2)" in choice("a", "b", OPTIONS, WHY, reveal=True).message
    assert "#c62828" in wrong._repr_html_()
    with pytest.raises(ValueError):
        choice("a", "z", OPTIONS)


# --- the notebooks' existing exercises ---------------------------------------------------------------

def test_the_notebooks_exercise_answers_are_still_right(arm):
    m, L1, L2, m1, m2, g, q1, q2, qd2 = (arm[k] for k in ("model", "L1", "L2", "m1", "m2", "g", "q1", "q2", "qd2"))
    sym = arm["robot"].symbolic()
    T0T = sd.forward_kinematics(sym, m.q)                                                   # notebook 01
    assert check(sp.Matrix([-L2, L1, 0]), sd.forward_kinematics(sym, [sp.pi / 2, sp.pi / 2])[:3, 3],
                 "the tool position at q = [pi/2, pi/2]").ok
    assert check(L1 * sp.cos(q1) + L2 * sp.cos(q1 + q2), T0T[0, 3], "the x coordinate of the tool").ok
    twisted = sd.load_robot({                                                                # notebook 02
        "name": "twisted_2r", "parameters": {"L1": 0.5, "L2": 0.48, "m1": 1.0, "m2": 1.0}, "gravity": "zero",
        "joints": [
            {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": "m1", "com": ["L1/2", 0, 0]},
            {"type": "revolute", "a": "L1", "alpha": "pi/2", "d": 0, "theta": 0, "mass": "m2", "com": ["L2/2", 0, 0]},
        ]})
    trace = sd.newton_euler(twisted.symbolic(), m.q, m.qd, m.qdd)
    qd1, qdd1, qdd2 = arm["qd1"], arm["qdd1"], arm["qdd2"]
    assert check(sp.Matrix([qd1 * sp.sin(q2), qd1 * sp.cos(q2), qd2]), trace.omega[1], "omega_2").ok
    omega_dot = sp.Matrix([qdd1 * sp.sin(q2) + qd1 * qd2 * sp.cos(q2),
                           qdd1 * sp.cos(q2) - qd1 * qd2 * sp.sin(q2), qdd2])
    assert check(omega_dot, trace.omega_dot[1], "omega_dot_2").ok
    W = sp.Symbol("W", positive=True)                                                         # notebook 03
    holding = {**{s: 0 for s in [*m.qd, *m.qdd]}, **arm["no_wrench"], m.f_ext[1]: W}
    assert check(L2 * sp.cos(q1 + q2) * (m2 * g / 2 + W), m.tau[1].xreplace(holding), "tau_2").ok
    assert check(m2 * L2 ** 2 / 3, m.M[1, 1], "M_22").ok                                      # notebook 04
    assert check(m2 * L2 ** 2 / 3 + m2 * L1 * L2 * sp.cos(q2) / 2, m.M[0, 1], "M_12").ok
    G = sp.Matrix([g * (m1 * L1 / 2 * sp.cos(q1) + m2 * (L1 * sp.cos(q1) + L2 / 2 * sp.cos(q1 + q2))),
                   g * m2 * L2 / 2 * sp.cos(q1 + q2)])                                        # notebook 05
    assert check(G, m.G, "G").ok
    assert check(-m2 * L1 * L2 / 2 * sp.sin(q2) * qd2 ** 2, m.V[0].subs(qd1, 0), "V_1 at qd1 = 0").ok
    expected = np.round(sd.gravity_torques(arm["robot"], [0.5, 0.8]), 9).tolist()              # notebook 07
    assert check(expected, expected, "G of the arm").ok and check("oops", expected, "G").status == "wrong"


def test_a_component_that_should_be_zero_says_so():
    from spacedyn.teaching import check

    m2, g = sp.symbols("m2 g")
    verdict = check(sp.Matrix([m2 * g, 0, 1]), sp.Matrix([0, 0, 1]))
    assert not verdict.ok and "component x should be zero" in verdict.message
