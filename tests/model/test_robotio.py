"""Writing robots back to robot files: exact round trips, atomic writes, refusal of what cannot be written."""

import os
from dataclasses import replace

import numpy as np
import pytest
import sympy as sp
import yaml
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.model.save import expression_text, robot_to_mapping, robot_to_yaml, same_robot, save_robot, written


@pytest.mark.parametrize("name", sd.shipped_robots())
def test_every_shipped_robot_round_trips_exactly(name, tmp_path):
    robot = load_quietly(name)
    variants = [robot, robot.symbolic(inertial=True).numeric()]
    if robot.base is None:
        variants.append(robot.with_gravity({"preset": "moon", "direction": [1, 2, 3]}))
    else:
        assert robot_to_mapping(robot)["base"]["type"] == "free_floating"
        with pytest.raises(sd.RobotFileError, match="free fall"):
            robot.with_gravity("moon")
    for variant in variants:
        assert same_robot(load_quietly(robot_to_mapping(variant)), written(variant))
        path = save_robot(variant, tmp_path / f"{name}.yaml")
        assert same_robot(load_quietly(path), written(variant))
        assert yaml.safe_load(path.read_text()) == robot_to_mapping(variant)


def test_parameter_names_and_expressions_are_kept(tmp_path):
    text = save_robot(sd.load_robot("planar_2r"), tmp_path / "arm.yaml").read_text()
    assert "mass: m1" in text and "com: [L1/2, 0, 0]" in text and "gravity: [0, -g, 0]" in text
    assert "tool: {a: L2, alpha: 0, d: 0, theta: 0}" in text


@pytest.mark.parametrize("text", ["0.1 + 0.2*L", "L**(3/2)", "sqrt(2)*L", "e**2*L", "-pi/2 + L", "sin(L)*tan(L)",
                                  "1/(L + 1)", "L**(-2)", "5e-324 + L", "1.7976931348623157e+300*L", "cos(pi/7)"])
def test_awkward_expressions_read_back_identically(text):
    symbols = {"L": sp.Symbol("L", real=True)}
    from spacedyn.core.expressions import parse_expression

    expr = parse_expression(text, symbols)
    printed = expression_text(expr)
    again = parse_expression(printed, symbols) if isinstance(printed, str) else sp.Float(printed)
    assert again == expr, (text, printed)


def test_floats_keep_every_bit(tmp_path):
    value = 0.1 + 0.2  # 0.30000000000000004: 15 significant digits would lose it
    robot = sd.load_robot("planar_2r").with_parameters(m1=value)
    mapping = robot_to_mapping(robot)
    assert mapping["parameters"]["m1"] == value
    link = replace(robot.links[0], d=sp.Float(value))
    odd = replace(robot, links=(link,) + robot.links[1:])
    back = sd.load_robot(save_robot(odd, tmp_path / "odd.yaml"))
    assert float(back.links[0].d) == value and same_robot(back, odd)


def test_a_written_zero_stays_a_float_and_defaults_are_left_out():
    robot = sd.load_robot({"name": "one", "gravity": "zero",
                           "joints": [{"type": "revolute", "a": 0.0, "alpha": 0, "d": 0, "theta": 0,
                                       "mass": 1, "com": [0, 0, 0]}]})
    mapping = robot_to_mapping(robot)
    assert mapping["joints"][0]["a"] == 0.0 and isinstance(mapping["joints"][0]["a"], float)
    assert "inertia" not in mapping["joints"][0] and "friction" not in mapping["joints"][0]
    assert "tool" not in mapping and mapping["gravity"] == [0, 0, 0]
    assert same_robot(sd.load_robot(mapping), robot)


def test_save_is_atomic_and_leaves_no_temporary_file(tmp_path, monkeypatch):
    path = tmp_path / "arm.yaml"
    save_robot(sd.load_robot("planar_2r"), path)
    before = path.read_text()

    def broken(src, dst):
        raise OSError("disk full")

    monkeypatch.setattr(os, "replace", broken)
    with pytest.raises(OSError):
        save_robot(load_quietly("puma560"), path)
    assert path.read_text() == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["arm.yaml"]


def test_an_expression_the_file_cannot_hold_is_refused_and_nothing_written(tmp_path):
    robot = sd.load_robot("planar_2r")
    L1 = robot.symbols["L1"]
    link = replace(robot.links[0], mass=sp.Abs(L1) + 1)  # Abs is not in the robot-file whitelist
    bad = replace(robot, links=(link,) + robot.links[1:])
    with pytest.raises(sd.RobotFileError):
        save_robot(bad, tmp_path / "bad.yaml")
    assert not (tmp_path / "bad.yaml").exists()


def test_the_text_is_a_readable_robot_file():
    text = robot_to_yaml(sd.load_robot("stanford_arm"))
    assert text.startswith("# spacedyn robot file")
    assert "type: prismatic" in text and "alpha: -pi/2" in text


def test_parameters_no_field_uses_are_left_out_of_the_file(tmp_path):
    moon = sd.load_robot("planar_2r").with_gravity({"preset": "moon", "direction": [0, -1, 0]})
    assert "g" in moon.parameters and "g" not in moon.used_parameters()
    import warnings

    with warnings.catch_warnings():
        warnings.simplefilter("error", sd.RobotFileWarning)  # no "defined but no field uses it"
        back = sd.load_robot(save_robot(moon, tmp_path / "moon.yaml"))
    assert "g" not in back.parameters and same_robot(back, written(moon))
    np.testing.assert_allclose(sd.gravity_torques(back, [0.3, 0.2]), sd.gravity_torques(moon, [0.3, 0.2]))
