"""The dynamic regressor tau = Y pi: against Pinocchio's computeJointTorqueRegressor, against
inverse_dynamics, symbolic against numeric, and the base parameters (counts and Y_base pi_base = tau)."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pinocchio as pin
import pytest
import sympy as sp

import spacedyn as sd
from numeric.test_against_pinocchio import RANDOM_CASES, SHIPPED, build_case, random_state, rng_for
from spacedyn.numeric import regressor as rg

PAYLOAD = ["payload-planar_2r", "payload-puma560", "payload-panda", "payload-stanford_arm", "payload-random-n5-s0",
           "payload-random-n3-s1"]
CASES = SHIPPED + [c for c in RANDOM_CASES if "n20" not in c] + PAYLOAD
#: Pinocchio's order of a body's ten: m, mc_x, mc_y, mc_z, Ixx, Ixy, Iyy, Ixz, Iyz, Izz; ours: XX, XY, XZ, YY, YZ,
#: ZZ, MX, MY, MZ, M. Both about the joint (= DH) frame origin, in its axes.
FROM_PINOCCHIO = [4, 5, 7, 6, 8, 9, 1, 2, 3, 0]


def pinocchio_regressor(ref, q, qd, qdd):
    Y = pin.computeJointTorqueRegressor(ref.model, ref.data, np.asarray(q, float), np.asarray(qd, float),
                                        np.asarray(qdd, float)).reshape(ref.n, 10 * ref.n)
    return np.concatenate([Y[:, 10 * i: 10 * i + 10][:, FROM_PINOCCHIO] for i in range(ref.n)], axis=1)


@pytest.mark.parametrize("case", CASES)
def test_regressor_matches_pinocchio_and_inverse_dynamics(case):
    robot, ref = build_case(case)
    rng = rng_for(case, 41)
    q, qd, qdd, _ = random_state(robot, rng, count=6)
    Y = sd.regressor(robot, q, qd, qdd)
    assert Y.shape == (6, robot.dof, 10 * robot.dof)
    for k in range(3):
        expected = pinocchio_regressor(ref, q[k], qd[k], qdd[k])
        np.testing.assert_allclose(sd.regressor(robot, q[k], qd[k], qdd[k]), expected, rtol=1e-9,
                                   atol=1e-9 * max(1.0, np.abs(expected).max()))
        np.testing.assert_allclose(Y[k], expected, rtol=1e-9, atol=1e-9 * max(1.0, np.abs(expected).max()))
    tau = sd.inverse_dynamics(robot, q, qd, qdd) - sd.friction_torques(robot, qd)
    np.testing.assert_allclose(Y @ robot.standard_parameters(), tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())


@pytest.mark.parametrize("case", ["payload-puma560", "payload-random-n5-s0", "payload-random-n3-s1"])
def test_friction_and_payload_columns(case):
    """With friction and the payload's own ten columns (in {T}), Y pi is the full inverse dynamics."""
    robot, _ = build_case(case)
    rng = rng_for(case, 42)
    links = [replace(link, viscous=sp.Float(rng.uniform(0.1, 2)), coulomb=sp.Float(rng.uniform(0.1, 1)))
             for link in robot.links]
    robot = replace(robot, links=tuple(links))
    q, qd, qdd, _ = random_state(robot, rng, count=5)
    Y = sd.regressor(robot, q, qd, qdd, friction=True, payload=True)
    pi = robot.standard_parameters(friction=True, payload=True)
    assert Y.shape[-1] == pi.size == 12 * robot.dof + 10
    tau = sd.inverse_dynamics(robot, q, qd, qdd)
    np.testing.assert_allclose(Y @ pi, tau, rtol=1e-9, atol=1e-9 * np.abs(tau).max())
    # the payload's columns alone give the payload's torques
    bare = robot.without_payload()
    np.testing.assert_allclose(Y[..., -10:] @ pi[-10:], tau - sd.inverse_dynamics(bare, q, qd, qdd),
                               rtol=1e-9, atol=1e-9 * np.abs(tau).max())


def test_standard_parameters_round_trip():
    robot, _ = build_case("payload-random-n5-s0")
    pi = robot.standard_parameters(payload=True)
    again = robot.from_standard_parameters(pi, payload=True)
    np.testing.assert_allclose(again.standard_parameters(payload=True), pi, rtol=1e-12, atol=1e-14)
    # lumped: the payload becomes part of link n, same torques
    lumped = robot.from_standard_parameters(robot.standard_parameters())
    assert lumped.payload is None
    q, qd, qdd, _ = random_state(robot, rng_for("rt", 1), count=3)
    np.testing.assert_allclose(sd.inverse_dynamics(lumped, q, qd, qdd), sd.inverse_dynamics(robot, q, qd, qdd),
                               rtol=1e-9, atol=1e-9)
    # the closed form for one uniform slender rod: I about the end = m L^2 / 3
    two_r = build_case("planar_2r")[0]
    p = two_r.standard_parameters()
    assert p[5] == pytest.approx(1.0 * 0.5 ** 2 / 3) and p[6] == pytest.approx(0.25) and p[9] == 1.0
    bad = p.copy()
    bad[9] = -1.0
    with pytest.raises(sd.RobotFileError):
        two_r.from_standard_parameters(bad)
    with pytest.raises(ValueError, match="20 finite values"):
        two_r.from_standard_parameters(p[:5])


def test_symbolic_regressor_lambdified_equals_numeric():
    for name in ("planar_2r", "stanford_arm"):
        robot = build_case(name)[0]
        model = sd.derive(robot)
        Y = model.regressor
        assert not (Y.free_symbols & {sp.Symbol(n, real=True) for n in rg.parameter_names(robot)})
        f = sp.lambdify([list(model.q), list(model.qd), list(model.qdd)], Y.xreplace(model.parameters), "numpy")
        q, qd, qdd, _ = random_state(robot, rng_for(name, 3))
        np.testing.assert_allclose(np.array(f(q, qd, qdd), dtype=float), sd.regressor(robot, q, qd, qdd),
                                   rtol=1e-10, atol=1e-10)


def test_planar_2r_regressor_closed_form():
    """The 2R arm's Y by hand: tau_1 = ZZ1 qdd1 + g (MX1 c1 - MY1 s1) + ..., all linear in pi."""
    robot = build_case("planar_2r")[0]
    model = sd.derive(robot)
    Y = model.regressor
    q1, q2 = model.q
    qdd1, qdd2 = model.qdd
    qd1, qd2 = model.qd
    L1, g = sp.Symbol("L1", real=True), sp.Symbol("g", real=True)
    assert Y[0, 5] == qdd1                              # ZZ1
    assert sp.simplify(Y[0, 6] - g * sp.cos(q1)) == 0    # MX1
    assert sp.simplify(Y[1, 15] - (qdd1 + qdd2)) == 0   # ZZ2
    assert sp.simplify(Y[1, 16] - (L1 * qd1 ** 2 * sp.sin(q2) + L1 * qdd1 * sp.cos(q2) + g * sp.cos(q1 + q2))) == 0
    assert sp.simplify(Y[0, 19] - (L1 ** 2 * qdd1 + L1 * g * sp.cos(q1))) == 0  # M2
    assert Y[1, :10] == sp.zeros(1, 10)                   # link 1 never loads joint 2


def test_derive_in_standard_parameters_equals_derive():
    for name in ("planar_2r", "stanford_arm"):
        robot = build_case(name)[0]
        fast = sd.derive(robot, inertial="symbols")
        slow = sd.derive(robot)
        assert set(fast.standard_symbols) <= set(fast.parameters)
        q, qd, _, _ = random_state(robot, rng_for(name, 5))
        for term, args in (("M", (q,)), ("V", (q, qd)), ("G", (q,)), ("J", (q,))):
            np.testing.assert_allclose(fast.function(term)(*args), slow.function(term)(*args), rtol=1e-10,
                                       atol=1e-10)
        inertial = {s.name for expr in fast.M for s in expr.free_symbols} & set(rg.parameter_names(robot))
        assert inertial  # the model reads in the standard parameters
        assert fast.trace.tau.shape == (robot.dof, 1) and len(fast.trace.omega) == robot.dof
    expanded = sd.derive(robot, inertial="symbols", simplify=False)
    np.testing.assert_allclose(expanded.function("V")(q, qd), slow.function("V")(q, qd), rtol=1e-10, atol=1e-10)
    with pytest.raises(ValueError, match="inertial"):
        sd.derive(robot, inertial="numbers")


def test_base_parameters_planar_2r_closed_form():
    """2R in its vertical plane: ZZ1R = ZZ1 + ZZ2... exactly six base parameters (Khalil): ZZ1R, MX1R, MY1,
    ZZ2, MX2, MY2, with ZZ1R = ZZ1 + L1^2 M2 and MX1R = MX1 + L1 M2; without gravity four (MX1R, MY1 vanish)."""
    robot = build_case("planar_2r")[0]
    base = sd.base_parameters(robot)
    assert base.names == ["ZZ1", "MX1", "MY1", "ZZ2", "MX2", "MY2"]
    s = {name: sp.Symbol(name, real=True) for name in rg.parameter_names(robot)}
    L1 = sp.Symbol("L1", real=True)
    assert base.expressions[0] == s["ZZ1"] + L1 ** 2 * s["M2"]
    assert base.expressions[1] == s["MX1"] + L1 * s["M2"]
    numeric = sd.base_parameters(robot, symbolic=False)
    assert numeric.expressions[0] == s["ZZ1"] + sp.Rational(1, 4) * s["M2"]   # L1 = 0.5 m
    np.testing.assert_allclose(numeric.K, base.K)
    assert "M1" in base.unidentifiable and "XX2" in base.unidentifiable
    assert len(sd.base_parameters(robot.with_gravity([0, 0, 0]))) == 4


@pytest.mark.parametrize("name, count", [("puma560", 36), ("panda", 43), ("stanford_arm", 33)])
def test_base_parameter_counts(name, count):
    """Counts by Khalil and Dombre's regrouping rules: 7 per revolute link (YY, MZ, M regrouped), 4 per
    prismatic link (MX, MY, MZ, M), link 1 about the gravity axis only ZZ1R. PUMA 560: 6 x 7 - 6 = 36
    (the classical count, without rotor inertias and friction); Panda: 7 x 7 - 6 = 43 (as Gaz et al.
    2019 found); Stanford arm (RRPRRR): 1 + 7 + 4 + 3 x 7 = 33. Friction adds two per joint."""
    robot = build_case(name)[0]
    base = sd.base_parameters(robot, symbolic=False)
    assert len(base) == count
    q, qd, qdd, _ = random_state(robot, rng_for(name, 9), count=8)
    Y = sd.regressor(robot, q, qd, qdd)
    pi = robot.standard_parameters()
    np.testing.assert_allclose(base.regressor(Y) @ base(pi), Y @ pi, rtol=1e-9, atol=1e-9 * np.abs(Y @ pi).max())
    assert len(sd.base_parameters(robot, friction=True, symbolic=False)) == count + 2 * robot.dof


def test_base_parameters_prismatic_chain():
    """Y_base pi_base = tau on a chain with prismatic joints, and a Cartesian PPP gantry in closed form."""
    robot, _ = build_case("random-n5-s1")
    base = sd.base_parameters(robot, symbolic=False)
    q, qd, qdd, _ = random_state(robot, rng_for("p", 9), count=8)
    Y = sd.regressor(robot, q, qd, qdd)
    pi = robot.standard_parameters()
    np.testing.assert_allclose(base.regressor(Y) @ base(pi), Y @ pi, rtol=1e-9, atol=1e-9 * np.abs(Y @ pi).max())
    body = {"mass": 1, "com": [0.1, -0.2, 0.05], "inertia": {"xx": 0.1, "yy": 0.2, "zz": 0.25}}
    gantry = sd.load_robot({"name": "gantry", "gravity": [0, 0, -9.81], "joints": [
        {"type": "prismatic", "a": 0, "alpha": 0, "d": 0, "theta": 0, **body},
        {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": "-pi/2", **body},
        {"type": "prismatic", "a": 0, "alpha": "-pi/2", "d": 0, "theta": "pi/2", **body}]})
    base = sd.base_parameters(gantry)
    # the links only translate: their masses are all that acts, each its own base parameter
    assert base.names == ["M1", "M2", "M3"]
    assert base.expressions == [sp.Symbol(f"M{i}", real=True) for i in (1, 2, 3)]


def test_puma560_symbolic_regrouping():
    """Khalil's regrouping rules on the PUMA 560 (alpha = +-pi/2 between the wrist axes): the inertias of a
    revolute link's successor regroup onto it, XXjR = XXj - YYj, and the exact coefficients match K."""
    robot = build_case("puma560")[0]
    base = sd.base_parameters(robot)
    s = {name: sp.Symbol(name, real=True) for name in rg.parameter_names(robot)}
    named = dict(zip(base.names, base.expressions))
    assert named["XX6"] == s["XX6"] - s["YY6"]
    assert named["ZZ4"] == s["ZZ4"] + s["YY5"]
    assert named["XX4"] == s["XX4"] - s["YY4"] + s["YY5"]
    assert {s["ZZ1"], s["YY2"], s["YY3"]} <= set(named["ZZ1"].args)
    for row, expr in enumerate(base.expressions):
        coefficients = [float(expr.coeff(s[name])) for name in rg.parameter_names(robot)]
        np.testing.assert_allclose(coefficients, base.K[row], rtol=1e-9, atol=1e-12)


def test_generated_regressor_python_c_octave(tmp_path):
    """generate(..., regressor=True) emits Y in every language; each equals spacedyn.regressor."""
    import importlib.util
    import shutil
    import subprocess

    robot = build_case("payload-stanford_arm")[0]
    rng = rng_for("codegen", 1)
    q, qd, qdd, _ = random_state(robot, rng)
    expected = sd.regressor(robot, q, qd, qdd)
    n = robot.dof

    code = sd.generate(robot, "python", tmp_path / "py", regressor=True)
    name = next(iter(code.files))
    spec = importlib.util.spec_from_file_location("gen_y", tmp_path / "py" / name)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    np.testing.assert_allclose(module.Y(q, qd, qdd), expected, rtol=1e-12, atol=1e-12)
    assert "Y" in module.__all__
    assert "Y" not in sd.generate(robot, "python").program.functions  # opt-in: the default files are unchanged

    sd.generate(robot, "c", tmp_path / "c", regressor=True)
    prefix = robot.name
    driver = tmp_path / "c" / "driver.c"
    values = ", ".join(repr(float(x)) for x in (*q, *qd, *qdd))
    driver.write_text(f"""#include <stdio.h>
#include "{prefix}_dynamics.h"
int main(void) {{
    const double v[] = {{{values}}};
    double Y[{n} * 10 * {n}];
    {prefix}_Y(v, v + {n}, v + {2 * n}, Y);
    for (int k = 0; k < {n} * 10 * {n}; ++k) printf("%.17g\\n", Y[k]);
    return 0;
}}
""")
    exe = tmp_path / "c" / "driver"
    subprocess.run(["gcc", "-std=c99", "-O1", "-o", str(exe), str(driver), str(tmp_path / "c" / f"{prefix}_dynamics.c"),
                    "-lm"], check=True)
    out = subprocess.run([str(exe)], check=True, capture_output=True, text=True).stdout.split()
    np.testing.assert_allclose(np.array(out, dtype=float).reshape(n, 10 * n), expected, rtol=1e-12, atol=1e-12)

    sd.generate(robot, "octave", tmp_path / "m", regressor=True)
    octave = shutil.which("octave-cli") or shutil.which("octave")
    vec = lambda v: "[" + " ".join(repr(float(x)) for x in v) + "]"  # noqa: E731
    script = (f"addpath('{tmp_path / 'm'}'); Y = {prefix}_Y({vec(q)}, {vec(qd)}, {vec(qdd)}); "
              "printf('%.17g\\n', Y');")
    out = subprocess.run([octave, "--no-gui", "--quiet", "--no-init-file", "--eval", script], check=True,
                         capture_output=True, text=True, timeout=120).stdout.split()
    np.testing.assert_allclose(np.array(out, dtype=float).reshape(n, 10 * n), expected, rtol=1e-12, atol=1e-12)
