"""GeneratedCode.load_python and GeneratedCode.compile_c: the generated Python imported and the generated C
compiled and called, each against the library's own functions at random states, and the errors."""

from __future__ import annotations

import numpy as np
import pytest

import spacedyn as sd
from spacedyn.codegen import C_FLAGS, CompiledC, CompilerError

STATES = 10
TOL = 1e-9


def close(got, want):
    want = np.asarray(want, dtype=float)
    scale = max(1.0, float(np.abs(want).max()))
    return got.shape == want.shape and np.allclose(got, want, rtol=TOL, atol=TOL * scale)


def states(robot, seed):
    rng = np.random.default_rng(seed)
    n = robot.dof
    return (rng.uniform(-np.pi, np.pi, (STATES, n)), rng.normal(0.0, 1.5, (STATES, n)),
            rng.normal(0.0, 3.0, (STATES, n)), rng.normal(0.0, 5.0, (STATES, 6)))


def library(robot, q, qd, qdd, f_ext):
    return {
        "tau": sd.inverse_dynamics(robot, q, qd, qdd), "tau_f": sd.inverse_dynamics(robot, q, qd, qdd, f_ext),
        "M": sd.mass_matrix(robot, q), "V": sd.coriolis_centrifugal(robot, q, qd),
        "G": sd.gravity_torques(robot, q), "F": sd.friction_torques(robot, qd),
        "pose": sd.forward_kinematics(robot, q), "J": sd.jacobian(robot, q),
    }


def generated(functions, q, qd, qdd, f_ext, **params):
    return {
        "tau": functions.tau(q, qd, qdd, **params), "tau_f": functions.tau(q, qd, qdd, f_ext, **params),
        "M": functions.M(q, **params), "V": functions.V(q, qd, **params), "G": functions.G(q, **params),
        "F": functions.F(qd, **params), "pose": functions.pose(q, **params), "J": functions.J(q, **params),
    }


def friction_arm():
    """planar_2r with viscous and Coulomb friction (F is not zero)."""
    spec = sd.robot_to_mapping(sd.load_robot("planar_2r"))
    for joint, (viscous, coulomb) in zip(spec["joints"], ((0.3, 0.8), (0.1, 0.4))):
        joint["friction"] = {"viscous": viscous, "coulomb": coulomb}
    return sd.load_robot(spec)


@pytest.mark.parametrize("name", ["planar_2r", "panda", "friction"])
@pytest.mark.parametrize("how", ["python", "c"])
def test_generated_functions_agree_with_the_library(name, how):
    robot = friction_arm() if name == "friction" else sd.load_robot(name)
    q, qd, qdd, f_ext = states(robot, 3)
    code = sd.generate(robot, how)
    functions = code.load_python() if how == "python" else code.compile_c()
    want = library(robot, q, qd, qdd, f_ext)
    for key, got in generated(functions, q, qd, qdd, f_ext).items():
        assert close(got, want[key]), (name, how, key)
    one = functions.tau(q[0], qd[0], qdd[0], f_ext[0])                          # one state: (n,)
    assert close(one, sd.inverse_dynamics(robot, q[0], qd[0], qdd[0], f_ext[0]))
    if name == "friction":
        assert np.abs(want["F"]).max() > 0.1


@pytest.mark.parametrize("how", ["python", "c"])
def test_a_kept_parameter_is_an_input_with_the_file_value_as_default(how):
    robot = sd.load_robot("planar_2r")
    q, qd, qdd, _ = states(robot, 4)
    code = sd.generate(robot, how, parameters=["m2"])
    functions = code.load_python() if how == "python" else code.compile_c()
    assert close(functions.G(q), sd.gravity_torques(robot, q))
    for mass in (0.5, 3.0):
        heavy = robot.with_parameters(m2=mass)
        assert close(functions.tau(q, qd, qdd, params={"m2": mass}), sd.inverse_dynamics(heavy, q, qd, qdd))
        assert close(functions.M(q, params={"m2": mass}), sd.mass_matrix(heavy, q))
    assert not close(functions.G(q, params={"m2": 3.0}), sd.gravity_torques(robot, q))


def test_compiled_c_is_clean_and_says_how_it_was_built():
    lib = sd.generate("planar_2r", "c").compile_c()
    assert isinstance(lib, CompiledC)
    assert lib.messages == ""                                   # no compiler warning under -Wall -Wextra
    assert lib.dof == 2 and lib.functions == ("tau", "M", "V", "G", "F", "pose", "J")
    assert "-ffp-contract=off" in C_FLAGS and lib.compiler in repr(lib)


def test_the_regressor_compiled():
    robot = sd.load_robot("planar_2r")
    q, qd, qdd, _ = states(robot, 5)
    lib = sd.generate(robot, "c", regressor=True).compile_c()
    Y = lib.Y(q, qd, qdd)
    assert close(Y, sd.regressor(robot, q, qd, qdd))
    pi = np.asarray(robot.standard_parameters(), dtype=float)
    assert close(np.einsum("kij,j->ki", Y, pi), sd.inverse_dynamics(robot, q, qd, qdd))
    with pytest.raises(AttributeError, match="regressor=True"):
        sd.generate(robot, "c").compile_c().Y(q, qd, qdd)


def test_another_language_is_printed_in_the_one_asked_for():
    robot = sd.load_robot("planar_2r")
    q = states(robot, 6)[0]
    code = sd.generate(robot, "octave")
    assert close(code.compile_c().M(q), sd.mass_matrix(robot, q))
    assert close(code.load_python().M(q), sd.mass_matrix(robot, q))


def test_the_python_module_is_imported_without_a_file(tmp_path, monkeypatch):
    import sys

    monkeypatch.chdir(tmp_path)
    module = sd.generate("planar_2r", "python", parameters=["m2"]).load_python()
    assert module.__name__ == "planar_2r_dynamics" and module.PARAMETERS == {"m2": 1.0}
    assert "planar_2r_dynamics" not in sys.modules and list(tmp_path.iterdir()) == []


def test_bad_inputs_are_named():
    lib = sd.generate("planar_2r", "c", parameters=["m2"]).compile_c()
    with pytest.raises(ValueError, match=r"q should have shape \(2,\) or \(N, 2\), not \(3,\)"):
        lib.G([0.0, 0.0, 0.0])
    with pytest.raises(ValueError, match="unknown parameter 'm3'.*m2"):
        lib.G([0.0, 0.0], params={"m3": 1.0})
    with pytest.raises(ValueError, match="hold 2 and 3 states"):
        lib.V(np.zeros((2, 2)), np.zeros((3, 2)))


def test_no_compiler_is_a_clear_error(monkeypatch):
    code = sd.generate("planar_2r", "c")
    monkeypatch.delenv("CC", raising=False)
    monkeypatch.setenv("PATH", "")
    with pytest.raises(CompilerError, match=r"compile_c needs a C compiler: no C compiler \(cc or gcc\) on the PATH; "
                                            r"install one \(gcc, clang\) or set CC"):
        code.compile_c()
    monkeypatch.setenv("CC", "/nonexistent/bin/gcc-99")
    with pytest.raises(CompilerError, match="the compiler CC='/nonexistent/bin/gcc-99' was not found"):
        code.compile_c()


def test_a_failed_compile_is_a_clear_error(monkeypatch, tmp_path):
    failing = tmp_path / "failing-cc"
    failing.write_text("#!/bin/sh\necho 'error: this compiler refuses everything' >&2\nexit 1\n")
    failing.chmod(0o755)
    monkeypatch.setenv("CC", str(failing))
    with pytest.raises(CompilerError, match="the C compiler failed .*: error: this compiler refuses everything"):
        sd.generate("planar_2r", "c").compile_c()
