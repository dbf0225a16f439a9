"""Payloads and joint limits in robot files: parsing, checks, save and load, and the payload in every
function (numeric, symbolic, generated code). The payload against Pinocchio's appended body is in
tests/test_against_pinocchio.py and tests/test_floating.py (the ``payload-*`` cases)."""

from __future__ import annotations

import re

import numpy as np
import pytest
import sympy as sp
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.model.save import robot_to_mapping, same_robot

ARM = {
    "name": "arm", "parameters": {"L1": 0.5, "L2": 0.48, "m1": 1.0, "m2": 1.0, "m_p": 2.0, "g": 9.81},
    "gravity": [0, "-g", 0],
    "joints": [
        {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": "m1", "com": ["L1/2", 0, 0],
         "limits": {"effort": 40, "velocity": 3, "lower": "-pi", "upper": "pi", "acceleration": 20}},
        {"type": "revolute", "a": "L1", "alpha": 0, "d": 0, "theta": 0, "mass": "m2", "com": ["L2/2", 0, 0],
         "limits": {"effort": 20}},
    ],
    "tool": {"a": "L2"},
    "payload": {"mass": "m_p", "com": [0.1, 0, 0], "inertia": {"xx": 0.01, "yy": 0.02, "zz": 0.02}},
}


def _arm(**changes):
    import copy

    mapping = copy.deepcopy(ARM)
    for path, value in changes.items():
        target = mapping
        keys = path.split(".")
        for key in keys[:-1]:
            target = target[int(key)] if key.isdigit() else target[key]
        if value is None:
            del target[keys[-1]]
        else:
            target[keys[-1]] = value
    return mapping


def test_payload_and_limits_are_read_with_their_expressions():
    robot = sd.load_robot(ARM)
    assert robot.payload.mass == robot.symbols["m_p"] and robot.payload.com[0] == sp.Float(0.1)
    first, second = robot.limits
    assert first.effort == 40 and first.lower == -sp.pi and first.acceleration == 20
    assert second.effort == 20 and second.velocity is None and second.lower is None
    assert robot.total_mass == pytest.approx(4.0)


def test_a_point_payload_at_the_tool_adds_its_weight_times_the_lever_arm():
    robot = sd.load_robot(_arm(**{"payload.com": None, "payload.inertia": None}))
    bare = robot.without_payload()
    extra = sd.gravity_torques(robot, [0, 0]) - sd.gravity_torques(bare, [0, 0])
    np.testing.assert_allclose(extra, 2.0 * 9.81 * np.array([0.98, 0.48]), rtol=1e-12)
    np.testing.assert_allclose(sd.gravity_torques(robot, [np.pi / 2, 0]), 0, atol=1e-12)  # vertical: none


def test_with_payload_replaces_and_without_payload_removes():
    robot = sd.load_robot(ARM)
    heavier = robot.with_payload(5.0, com=[0, 0, 0])
    assert float(heavier.payload.mass) == 5 and robot.payload.mass == robot.symbols["m_p"]  # copies, not edits
    assert heavier.without_payload().payload is None
    q, qd, qdd = [0.3, -0.2], [0.5, 1.0], [1.0, -2.0]
    tau = sd.inverse_dynamics(heavier, q, qd, qdd)
    # the same payload written as a heavier second link point mass at the tool origin
    link2 = ARM["joints"][1]
    as_link = _arm(**{"payload": None, "parameters.m_p": None, "parameters.m2": 6.0})
    as_link["joints"][1] = dict(link2, mass="m2", com=["(L2/2 + 5*L2)/6", 0, 0],
                                inertia={"xx": 0, "yy": "(1*(L2/2 - (L2/2+5*L2)/6)**2 + 5*(L2 - (L2/2+5*L2)/6)**2)",
                                         "zz": "(1*(L2/2 - (L2/2+5*L2)/6)**2 + 5*(L2 - (L2/2+5*L2)/6)**2)"})
    np.testing.assert_allclose(tau, sd.inverse_dynamics(sd.load_robot(as_link), q, qd, qdd), rtol=1e-12)


def test_payload_mass_stays_a_symbol_in_the_closed_form():
    model = sd.derive(sd.load_robot(ARM))
    m_p = model.robot.symbols["m_p"]
    assert m_p in model.G.free_symbols and m_p in model.M.free_symbols
    assert sp.diff(model.G, m_p, 2) == sp.zeros(2, 1)  # tau is affine in the payload mass
    tau = model.function("tau")
    rng = np.random.default_rng(1)
    robot = sd.load_robot(ARM)
    for _ in range(3):
        q, qd, qdd = rng.normal(size=(3, 2))
        np.testing.assert_allclose(tau(q, qd, qdd), sd.inverse_dynamics(robot, q, qd, qdd), rtol=1e-10)


def test_generated_code_carries_the_payload(tmp_path):
    import importlib.util

    robot = sd.load_robot(ARM)
    paths = sd.generate(robot, "python").write(tmp_path)
    spec = importlib.util.spec_from_file_location("arm_generated", paths[0])
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    q, qd, qdd = np.array([0.3, -0.4]), np.array([1.0, 0.5]), np.array([2.0, -1.0])
    np.testing.assert_allclose(module.tau(q, qd, qdd), sd.inverse_dynamics(robot, q, qd, qdd), rtol=1e-12)
    np.testing.assert_allclose(module.G(q), sd.gravity_torques(robot, q), rtol=1e-12)


@pytest.mark.parametrize("name", sd.shipped_robots())
def test_payload_and_limits_survive_save_and_load(name, tmp_path):
    robot = load_quietly(name)
    limits = sd.Limits(effort=sp.Float(12.5), velocity=sp.Integer(2), lower=-sp.pi / 2, upper=sp.pi / 2)
    from dataclasses import replace

    robot = replace(robot, links=(replace(robot.links[0], limits=limits),) + robot.links[1:])
    robot = robot.with_payload(1.5, com=[0, 0.02, 0.1], inertia=[[0.01, 0.001, 0], [0.001, 0.02, 0], [0, 0, 0.02]])
    back = load_quietly(sd.save_robot(robot, tmp_path / "arm.yaml"))
    assert same_robot(back, robot) and back.payload == robot.payload and back.limits == robot.limits
    assert robot_to_mapping(back) == robot_to_mapping(robot)


@pytest.mark.parametrize("change, field, words", [
    ({"0.limits.effort": -1}, "joints[0].limits.effort", "must be > 0 N m"),
    ({"1.limits": {"velocity": 0}}, "joints[1].limits.velocity", "must be > 0 rad/s"),
    ({"0.limits.upper": "-pi"}, "joints[0].limits.upper", "must be above lower"),
    ({"0.limits.torque": 3}, "joints[0].limits.torque", "unknown field"),
    ({"payload.mass": -1}, "payload.mass", ">= 0 kg"),
    ({"payload.inertia": {"xx": -1, "yy": 1, "zz": 1}}, "payload.inertia.xx", "positive semi-definite"),
    ({"payload.colour": "red"}, "payload.colour", "unknown field"),
    ({"payload.mass": None}, "payload.mass", "missing"),
])
def test_bad_payload_or_limits_name_the_field(change, field, words):
    key, value = next(iter(change.items()))
    with pytest.raises(sd.RobotFileError) as err:
        sd.load_robot(_arm(**{("joints." + key) if key[0].isdigit() else key: value}))
    assert err.value.field == field and words in err.value.reason, str(err.value)


def test_with_payload_checks_like_the_file():
    robot = sd.load_robot("planar_2r")
    with pytest.raises(sd.RobotFileError, match="payload.mass: must be >= 0 kg"):
        robot.with_payload(-1)
    with pytest.raises(ValueError, match="3 components"):
        robot.with_payload(1, com=[0, 0])
    with pytest.raises(TypeError, match="text is never evaluated"):
        robot.with_payload(1, com=["__import__('os')", 0, 0])


def test_with_limits_sets_some_joints_and_keeps_the_rest():
    robot = sd.load_robot("planar_2r").with_limits(effort=[None, 35], velocity=[2.5, None])
    assert float(robot.links[0].limits.effort) == 40 and float(robot.links[1].limits.effort) == 35
    assert float(robot.links[0].limits.velocity) == 2.5 and float(robot.links[1].limits.velocity) == 3
    bare = sd.load_robot("planar_2r_point_masses").with_limits(effort=[10, 5])
    assert [float(x.effort) for x in bare.limits] == [10, 5] and bare.limits[0].velocity is None
    with pytest.raises(sd.RobotFileError, match=r"joints\[1\] \(joint 2\).limits.effort: must be > 0 N m, got -1"):
        robot.with_limits(effort=[1, -1])
    with pytest.raises(ValueError, match="has 3 values"):
        robot.with_limits(effort=[1, 2, 3])
    with pytest.raises(TypeError, match="unknown limit 'torque'"):
        robot.with_limits(torque=[1, 2])


# ---------------------------------------------------------------- traps that give wrong numbers silently

def _one_joint(**changes):
    joint = {"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": 1, "com": [0.3, 0, 0]}
    joint.update(changes.pop("joint", {}))
    return dict({"name": "trap", "gravity": [0, -9.81, 0], "joints": [joint]}, **changes)


@pytest.mark.parametrize("mapping, field, words", [
    (_one_joint(joint={"alpha": 90}), "joints[0] (joint 1).alpha", "in degrees"),
    (_one_joint(joint={"theta": -180}), "joints[0] (joint 1).theta", "in degrees"),
    (_one_joint(tool={"alpha": 45}), "tool.alpha", "in degrees"),
    (_one_joint(parameters={"L9": 1.0}), "parameters.L9", "no field uses it"),
    (_one_joint(gravity="moon"), "gravity", "G(q) = 0 at every q"),
    (_one_joint(gravity={"preset": "mars", "direction": [0, 0, 1]}), "gravity", "direction"),
])
def test_traps_warn_naming_the_field(mapping, field, words):
    with pytest.warns(sd.RobotFileWarning) as record:
        sd.load_robot(mapping)
    messages = [str(w.message) for w in record]
    assert any(f": {field}: " in m and words in m for m in messages), messages


def test_no_false_alarms():
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", sd.RobotFileWarning)
        sd.load_robot(_one_joint(gravity={"preset": "moon", "direction": [0, -1, 0]}))  # the way to say it
        sd.load_robot(_one_joint(joint={"com": [0, 0, 0]}))  # a mass on the axis: no torque, not a trap
        sd.load_robot(_one_joint(gravity="zero"))
        for name in sd.shipped_robots():
            if name != "puma560":
                sd.load_robot(name)


@pytest.mark.parametrize("language", ["python", "c", "octave"])
def test_generated_code_keeps_the_payload_mass_an_input(language):
    code = sd.generate(sd.load_robot(ARM), language, parameters=["m_p"])
    assert code.program.parameters == {"m_p": 2.0}
    text = "\n".join(code.files.values())
    assert "m_p" in text


def test_generated_python_with_the_payload_mass_as_input_equals_the_library(tmp_path):
    import importlib.util

    robot = sd.load_robot(ARM)
    paths = sd.generate(robot, "python", parameters=["m_p"]).write(tmp_path)
    spec = importlib.util.spec_from_file_location("arm_mp", paths[0])
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    q, qd, qdd = np.array([0.3, -0.4]), np.array([1.0, 0.5]), np.array([2.0, -1.0])
    for m_p in (0.0, 2.0, 7.5):
        want = sd.inverse_dynamics(robot.with_parameters(m_p=m_p), q, qd, qdd)
        np.testing.assert_allclose(module.tau(q, qd, qdd, params={"m_p": m_p}), want, rtol=1e-12)


def test_a_payload_inertia_given_as_a_mapping_reads_as_in_a_robot_file():
    arm = sd.load_robot("planar_2r")
    as_mapping = arm.with_payload(1.0, inertia={"xx": 0.1, "yy": 0.2, "zz": 0.3, "xy": 0.01})
    as_matrix = arm.with_payload(1.0, inertia=[[0.1, 0.01, 0], [0.01, 0.2, 0], [0, 0, 0.3]])
    assert as_mapping.payload.inertia == as_matrix.payload.inertia


@pytest.mark.parametrize("inertia, message", [
    ({"xx": 0.1, "yy": 0.2}, "payload.inertia.zz: missing field"),
    ({"xx": 0.1, "yy": 0.2, "zz": 0.3, "Ixy": 0.0}, "payload.inertia.Ixy: unknown field; did you mean 'xy'?"),
    ({"xx": -1, "yy": 0.2, "zz": 0.3}, "payload.inertia.xx: the inertia tensor must be positive semi-definite"),
])
def test_a_wrong_payload_inertia_mapping_names_the_field(inertia, message):
    with pytest.raises(sd.RobotFileError, match=re.escape(message)):
        sd.load_robot("planar_2r").with_payload(1.0, inertia=inertia)
