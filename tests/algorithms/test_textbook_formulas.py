"""Formulas as a textbook prints them (issue 11): exact fractions for the file's decimals, the symbol g
of a gravity preset, sines and cosines of sums of angles, one entry a line on the command line."""

from __future__ import annotations

import math
import re
import subprocess
import sys
import warnings

import numpy as np
import pytest
import sympy as sp
from support.robots import load_quietly, random_states

import spacedyn as sd
from spacedyn.core.exact import exact_number
from spacedyn.model.gravity import GRAVITY_PRESETS
from spacedyn.model.save import same_robot, save_robot, written

L1, L2, L3, m1, m2, m3, g = sp.symbols("L1 L2 L3 m1 m2 m3 g", real=True)
q1, q2, q3 = sp.symbols("q1 q2 q3", real=True)


def _rod(a, length, mass):
    """A uniform slender rod of a planar arm: joint at a(i-1) = a, centre of mass at mid-length."""
    return {"type": "revolute", "a": a, "alpha": 0, "d": 0, "theta": 0, "mass": mass,
            "com": [f"{length}/2", 0, 0],
            "inertia": {"xx": 0, "yy": f"{mass}*{length}**2/12", "zz": f"{mass}*{length}**2/12"}}


def planar(n, gravity=None, parameters=True):
    """An n-R planar arm in the x-y plane of {0}, gravity along -y: L1.., m1.. as parameters, or the
    decimals 0.5, 0.4, 0.3 m and 1.5, 1.2, 0.9 kg written in the fields."""
    lengths, masses = [0.5, 0.4, 0.3][:n], [1.5, 1.2, 0.9][:n]
    names = [f"L{i + 1}" for i in range(n)] if parameters else [repr(x) for x in lengths]
    weights = [f"m{i + 1}" for i in range(n)] if parameters else [repr(x) for x in masses]
    joints = [_rod(0 if i == 0 else names[i - 1], names[i], weights[i]) for i in range(n)]
    data = {"name": f"planar_{n}r", "gravity": gravity or {"preset": "earth", "direction": [0, -1, 0]},
            "joints": joints, "tool": {"a": names[-1]}}
    if parameters:
        data["parameters"] = {**{f"L{i + 1}": lengths[i] for i in range(n)},
                              **{f"m{i + 1}": masses[i] for i in range(n)}}
    return sd.load_robot(data)


def no_floats(model):
    return not any(m.has(sp.Float) for m in (model.M, model.V, model.G, model.J, model.F))


def assert_matches_numeric(robot, model, count=4, seed=0):
    """Every entry of M, V, G (parameters at their values) against the numeric recursion."""
    q, qd, _ = random_states(robot, count, seed=seed)
    M, V, G = model.function("M"), model.function("V"), model.function("G")
    for k in range(count):
        np.testing.assert_allclose(M(q[k]), sd.mass_matrix(robot, q[k]), rtol=1e-11, atol=1e-12)
        np.testing.assert_allclose(V(q[k], qd[k]), sd.coriolis_centrifugal(robot, q[k], qd[k]), rtol=1e-11,
                                   atol=1e-11)
        np.testing.assert_allclose(G(q[k]), sd.gravity_torques(robot, q[k]), rtol=1e-11, atol=1e-11)


# ------------------------------------------------------------------------------------------------
# 1. decimals are exact fractions
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("value, exact", [
    (0.4, sp.Rational(2, 5)), (0.48, sp.Rational(12, 25)), (9.80665, sp.Rational(196133, 20000)),
    (1.62, sp.Rational(81, 50)), (1e-6, sp.Rational(1, 10**6)), (9.80665e-6, sp.Rational(196133, 20000000000)),
    (-2.5, sp.Rational(-5, 2)), (3.0, sp.Integer(3)), (0.0, sp.Integer(0)),
    (0.333333333333333, sp.Rational(1, 3)), (0.1 + 0.2, sp.Rational(3, 10)), (2 / 3, sp.Rational(2, 3)),
    (0.12345678901234, sp.Rational(12345678901234, 10**14)),  # 14 digits: read as written
])
def test_a_decimal_is_the_fraction_it_writes(value, exact):
    assert exact_number(sp.Float(value)) == exact


def test_a_double_that_is_no_decimal_stays_a_float():
    for value in (math.cos(0.3), math.pi, 1 / 7 + 1e-12):
        out = exact_number(sp.Float(value))
        assert out.is_Float and float(out) == value


def test_decimals_written_in_the_fields_become_exact_fractions():
    robot = planar(2, parameters=False)
    model = sd.derive(robot)
    assert no_floats(model)
    c2 = sp.cos(q2)
    # m1 L1^2/3 + m2 (L1^2 + L2^2/3 + L1 L2 c2) with L1 = 1/2, L2 = 2/5, m1 = 3/2, m2 = 6/5
    assert sp.expand(model.M[0, 0] - (sp.Rational(1, 8) + sp.Rational(6, 5) * (sp.Rational(1, 4) + sp.Rational(4, 75)
                                                                                + c2 / 5))) == 0
    assert model.M[1, 1] == sp.Rational(6, 5) * sp.Rational(4, 25) / 3
    assert "0." not in str(model.M) + str(model.G)
    assert_matches_numeric(robot, model)


def test_folded_parameters_are_exact_fractions():
    robot = planar(2)
    model = sd.derive(robot, fold=True)
    assert no_floats(model) and model.parameters == {}
    assert model.M[1, 1] == sp.Rational(6, 5) * sp.Rational(4, 25) / 3   # m2 L2^2 / 3 = 8/125
    assert model.G[1] == sp.Rational(6, 5) * sp.Rational(2, 5) / 2 * sp.Rational(196133, 20000) * sp.cos(q1 + q2)
    assert_matches_numeric(robot, model)


def test_a_decimal_factor_of_a_parameter_makes_no_0333():
    """com: [0.5*L1, 0, 0] gives m1 L1^2/12 + m1 (L1/2)^2 = L1**2*m1/3, not 0.333333333333333*L1**2*m1."""
    data = {"name": "rod", "parameters": {"L1": 0.7, "m1": 2.0}, "gravity": [0, "-9.81", 0],
            "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": "m1",
                        "com": ["0.5*L1", 0, 0], "inertia": {"xx": 0, "yy": "m1*L1**2/12", "zz": "m1*L1**2/12"}}]}
    robot = sd.load_robot(data)
    model = sd.derive(robot)
    assert model.M[0, 0] == L1**2 * m1 / 3
    assert sp.sstr(model.M[0, 0]) == "L1**2*m1/3"
    assert model.G[0] == sp.Rational(981, 200) * L1 * m1 * sp.cos(q1)
    assert_matches_numeric(robot, model)


@pytest.mark.parametrize("name", ["planar_2r", "puma560", "stanford_arm"])
def test_exact_model_has_the_values_of_the_float_recursion(name):
    """The exact closed forms evaluate to what the floating-point recursion (the numeric functions) gives,
    and the symbolic trace is exact too."""
    robot = load_quietly(name)
    model = sd.derive(robot)
    assert no_floats(model)
    assert not any(v.has(sp.Float) for v in model.trace.tau)
    assert_matches_numeric(robot, model, seed=3)


def test_a_robot_with_a_non_rational_constant_is_derived_in_floating_point():
    data = {"name": "twisted", "gravity": "earth",
            "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": 1.0,
                        "com": [0.2, 0, 0], "inertia": {"xx": 0.01, "yy": 0.01, "zz": 0.01}},
                       {"type": "revolute", "a": 0.3, "alpha": 0.3, "d": 0, "theta": 0, "mass": 0.5,
                        "com": [0.1, 0, 0], "inertia": {"xx": 0.01, "yy": 0.01, "zz": 0.01}}]}
    robot = sd.load_robot(data)
    model = sd.derive(robot)
    assert model.M.has(sp.Float)  # cos(3/10) is a float coefficient
    assert_matches_numeric(robot, model)


# ------------------------------------------------------------------------------------------------
# 2. a gravity preset keeps its symbol g
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("preset", [p for p in GRAVITY_PRESETS if p != "zero"])
@pytest.mark.parametrize("form", ["name", "mapping"])
def test_a_preset_is_g_times_its_direction(preset, form):
    gravity = preset if form == "name" else {"preset": preset, "direction": [0, -2, 0]}
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", sd.RobotFileWarning)
        robot = planar(2, gravity=gravity)
    assert not [w for w in caught if "no field uses" in str(w.message)]  # the g added is used
    # -z along the joint axes of a planar arm: the one warning, as before
    assert len(caught) == (1 if form == "name" else 0) and all("G(q) = 0" in str(w.message) for w in caught)
    assert robot.parameters["g"] == GRAVITY_PRESETS[preset]
    assert robot.gravity == ((0, 0, -g) if form == "name" else (0, -g, 0))
    model = sd.derive(robot)
    assert g in model.G.free_symbols or form == "name"
    assert no_floats(model)
    if form == "mapping":
        assert model.G[1] == L2 * g * m2 * sp.cos(q1 + q2) / 2
    assert_matches_numeric(robot, model)


def test_zero_is_an_exact_zero_vector_without_a_symbol():
    robot = planar(2, gravity="zero")
    assert robot.gravity == (0, 0, 0) and "g" not in robot.parameters
    assert sd.derive(robot).G == sp.zeros(2, 1)


def test_with_gravity_sets_the_value_of_the_files_own_g():
    arm = sd.load_robot("planar_2r")
    earth = sd.derive(arm)
    for preset in ("moon", "mars", "earth", "orbit"):
        there = arm.with_gravity(preset)
        assert there.gravity == arm.gravity  # [0, -g, 0]: the expression and the direction are kept
        assert there.parameters["g"] == GRAVITY_PRESETS[preset]
        model = sd.derive(there)
        assert model.G == earth.G and sp.sstr(model.G[1]) == "L2*g*m2*cos(q1 + q2)/2"
        q = [0.3, -0.5]
        np.testing.assert_allclose(sd.gravity_torques(there, q),
                                   sd.gravity_torques(arm, q) * GRAVITY_PRESETS[preset] / 9.81, rtol=1e-12)
        assert_matches_numeric(there, model)


def test_with_gravity_on_a_preset_robot_keeps_g():
    puma = load_quietly("puma560")
    assert puma.gravity == (0, 0, -g) and puma.parameters == {"g": 9.80665}
    moon = puma.with_gravity("moon")
    assert moon.gravity == puma.gravity and moon.parameters == {"g": 1.62}
    G = sd.derive(moon).G
    assert G.free_symbols >= {g} and not G.has(sp.Float)


def test_a_g_used_for_something_else_leaves_the_preset_g_0():
    data = {"name": "g_is_a_length", "parameters": {"g": 0.4}, "gravity": "moon",
            "joints": [{"type": "revolute", "a": 0, "alpha": "pi/2", "d": 0, "theta": 0, "mass": 2,
                        "com": ["g", 0, 0]}]}
    robot = sd.load_robot(data)
    assert robot.parameters == {"g": 0.4, "g_0": 1.62}
    g0 = sp.Symbol("g_0", real=True)
    assert robot.gravity == (0, 0, -g0)
    assert sd.derive(robot).G[0] == 2 * g * g0 * sp.cos(q1)
    moved = robot.with_gravity("mars")  # the preset's own parameter is kept; the length g untouched
    assert moved.parameters == {"g": 0.4, "g_0": 3.71} and moved.gravity == robot.gravity


def test_a_preset_robot_round_trips_through_its_file(tmp_path):
    for robot in (load_quietly("puma560"), sd.load_robot("planar_2r").with_gravity("moon"),
                  planar(2, gravity={"preset": "mars", "direction": [1, 1, 0]})):
        path = save_robot(robot, tmp_path / "arm.yaml")
        back = load_quietly(path)
        assert same_robot(back, written(robot))
        assert "g" in back.used_parameters()


def test_a_free_floating_robot_stays_in_free_fall():
    robot = load_quietly("canadarm2_on_spacecraft")
    with pytest.raises(sd.RobotFileError, match="free fall"):
        robot.with_gravity("moon")
    assert robot.with_gravity("zero").gravity == (0, 0, 0)


# ------------------------------------------------------------------------------------------------
# 3. sums of angles
# ------------------------------------------------------------------------------------------------

def test_planar_2r_reads_as_the_textbook():
    model = sd.derive(sd.load_robot("planar_2r"))
    c2 = sp.cos(q2)
    assert model.M[0, 0] == L1**2 * m1 / 3 + L1**2 * m2 + L1 * L2 * m2 * c2 + L2**2 * m2 / 3
    assert sp.sstr(model.M[0, 0]) == "L1**2*m1/3 + L1**2*m2 + L1*L2*m2*cos(q2) + L2**2*m2/3"
    assert model.M[0, 1] == model.M[1, 0] == L1 * L2 * m2 * c2 / 2 + L2**2 * m2 / 3
    assert model.G[0] == L1 * g * m1 * sp.cos(q1) / 2 + L1 * g * m2 * sp.cos(q1) + L2 * g * m2 * sp.cos(q1 + q2) / 2
    assert model.G[1] == L2 * g * m2 * sp.cos(q1 + q2) / 2
    assert model.J[0, 0] == -L1 * sp.sin(q1) - L2 * sp.sin(q1 + q2)


def test_a_3r_arm_has_the_sum_of_three_angles():
    robot = planar(3)
    model = sd.derive(robot)
    total = sp.cos(q1 + q2 + q3)
    assert model.G[0].has(total) and model.G[1].has(total) and model.G[2] == L3 * g * m3 * total / 2
    assert not model.G.has(sp.sin)
    assert model.J[0, 2] == -L3 * sp.sin(q1 + q2 + q3)
    assert_matches_numeric(robot, model)


def test_puma_gravity_has_the_sum_of_its_parallel_joints():
    robot = load_quietly("puma560")
    model = sd.derive(robot)
    c23, s23 = sp.cos(q2 + q3), sp.sin(q2 + q3)
    assert model.G[0] == 0 and model.G[5] == 0
    for i in (1, 2):
        assert model.G[i].has(c23) and model.G[i].has(s23)
        assert g in model.G[i].free_symbols
    assert not model.G[2].has(sp.cos(q2))  # joint 3 holds only what is beyond it
    q4, q5 = sp.symbols("q4 q5", real=True)
    assert model.G[4] == -9 * g * sp.sin(q5) * c23 / 3125 - 9 * g * s23 * sp.cos(q4) * sp.cos(q5) / 3125
    assert_matches_numeric(robot, model, seed=5)


def test_each_entry_is_the_shorter_form():
    """The form kept has no more operations (sympy.count_ops) than the expanded one (tidy of the
    entry with its sums of angles expanded back is never shorter)."""
    model = sd.derive(load_quietly("puma560"))
    for entry in list(model.G) + [model.M[1, 1], model.M[0, 1]]:
        expanded = sp.expand(sp.expand_trig(entry))
        assert sp.count_ops(entry) <= sp.count_ops(expanded)
        assert sp.expand(expanded - sp.expand_trig(sd.tidy(entry))) == 0


def test_tidy_combines_and_stays_exact():
    x, y, L = sp.symbols("x y L", real=True)
    assert sd.tidy(sp.sin(q1) * sp.cos(q2) + sp.cos(q1) * sp.sin(q2)) == sp.sin(q1 + q2)
    assert sd.tidy(sp.cos(q1 + q2) - sp.cos(q1) * sp.cos(q2) + sp.sin(q1) * sp.sin(q2)) == 0
    assert sd.tidy(sp.sqrt(L) * (sp.sin(x) ** 2 + sp.cos(x) ** 2)) == sp.sqrt(L)
    expr = sp.sin(x) ** 2 * y + sp.cos(x) ** 2 * y + sp.sin(x) ** 3
    assert sp.simplify(sd.tidy(expr) - expr) == 0
    odd = 1 / sp.cos(x) + sp.sin(x) ** 2  # not a polynomial in sin, cos: expanded, sin^2 reduced
    assert sp.simplify(sd.tidy(odd) - odd) == 0 and not sd.tidy(odd).has(sp.sin)


# ------------------------------------------------------------------------------------------------
# 4. the command line
# ------------------------------------------------------------------------------------------------

def run(*args):
    result = subprocess.run([sys.executable, "-m", "spacedyn", *map(str, args)], capture_output=True, text=True,
                            timeout=300)
    assert result.returncode == 0 and "Traceback" not in result.stderr, result.stderr
    return result.stdout


ENTRY = re.compile(r"^(M\[\d+,\d+\]|[VGF]\[\d+\]) = \S.*$")


def test_derive_prints_one_entry_a_line():
    out = run("derive", "planar_2r")
    lines = [line for line in out.splitlines()[1:] if line and not line.startswith("M is symmetric")]
    assert all(ENTRY.match(line) for line in lines), lines
    assert [line.split(" = ")[0] for line in lines] == ["M[1,1]", "M[1,2]", "M[2,2]", "V[1]", "V[2]", "G[1]", "G[2]"]
    assert "G[1] = L1*g*m1*cos(q1)/2 + L1*g*m2*cos(q1) + L2*g*m2*cos(q1 + q2)/2" in lines
    latex = run("derive", "planar_2r", "--latex")
    assert re.search(r"^M_\{1,2\} = ", latex, flags=re.M) and re.search(r"^G_\{2\} = ", latex, flags=re.M)
    assert "\\begin{matrix}" not in latex


def test_derive_prints_g_when_m_and_v_are_too_big():
    out = run("derive", "puma560", "--max-ops", "300")
    assert "too large to print" in out
    assert re.search(r"^M\s+6 x 6, upper triangle\s+\d+\s+M\[\d,\d\]: \d+", out, flags=re.M)
    assert re.search(r"^V\s+6 x 1\s+\d+\s+V\[\d\]: \d+", out, flags=re.M)
    assert not re.search(r"^(M\[|V\[)", out, flags=re.M)
    gravity = [line for line in out.splitlines() if line.startswith("G[")]
    assert len(gravity) == 6 and all(ENTRY.match(line) for line in gravity)
    assert any("cos(q2 + q3)" in line for line in gravity) and "G[1] = 0" in gravity


def test_derive_prints_friction(tmp_path):
    from spacedyn.model.save import robot_to_mapping

    mapping = robot_to_mapping(sd.load_robot("planar_2r"))
    mapping["joints"][0]["friction"] = {"viscous": 0.25, "coulomb": 0.5}
    path = tmp_path / "arm.yaml"
    path.write_text(__import__("yaml").safe_dump(mapping))
    out = run("derive", path)
    assert "F[1] = qd1/4 + sign(qd1)/2" in out.splitlines() and "F[2] = 0" in out.splitlines()
