"""Untrusted robot files and text given to the library: nothing runs, nothing is lost, every input
gets one clear answer in bounded time and memory.

The malformed-file battery (tests/bad_robots, tests/test_robot_files.py) covers each field; here are
the paths around it: special files as robot files, sizes and counts, expressions that would make a
symbolic simplify run for minutes, text handed to numeric and symbolic functions (which sympy would
evaluate), Unicode names, and what save_robot must keep.
"""

from __future__ import annotations

import os
import threading
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from support.hostile import run_cli, snapshot
from support.robots import load_quietly

import spacedyn as sd
from spacedyn import floating as fl
from spacedyn.model.bounds import MAX_JOINTS
from spacedyn.model.save import same_robot
from spacedyn.model.yamlfile import MAX_FILE_BYTES
from spacedyn.teaching import check

CANARY = "PWNED"
PAYLOAD = f"__import__('os').system('touch {CANARY}')"
JOINT = "  - {type: revolute, a: 0.1, alpha: 0.3, d: 0.01, theta: 0, mass: 1, com: [0.05, 0, 0]}\n"


def _arm(joints: int = 2, extra: str = "") -> str:
    return f"name: arm\ngravity: earth\n{extra}joints:\n" + JOINT * joints


# ------------------------------------------------------------------ special files, sizes and counts

def _special_files(tmp_path: Path) -> dict:
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    big = tmp_path / "big.yaml"
    big.write_text(_arm() + "# padding\n" * (6 * 1024 * 1024 // 10))
    (tmp_path / "folder.yaml").mkdir()
    (tmp_path / "latin1.yaml").write_bytes(_arm().replace("arm", "\xe9t\xe9").encode("latin-1"))
    loop = tmp_path / "loop.yaml"
    loop.symlink_to(loop)
    return {"/dev/zero": ("device", "/dev/zero"), "pipe.yaml": ("named pipe", str(fifo)),
            "big.yaml": ("at most 256 KiB", str(big)), "folder.yaml": ("folder", str(tmp_path / "folder.yaml")),
            "latin1.yaml": ("not UTF-8", str(tmp_path / "latin1.yaml")),
            "loop.yaml": ("cannot read", str(loop))}


@pytest.mark.parametrize("case", ["/dev/zero", "pipe.yaml", "big.yaml", "folder.yaml", "latin1.yaml", "loop.yaml"])
def test_special_files_are_refused_at_once_without_reading_them(case, tmp_path):
    keyword, path = _special_files(tmp_path)[case]
    before = snapshot(tmp_path)
    run = run_cli(["check", path], cwd=tmp_path, timeout=30)
    line = run.one_line_error()
    assert run.code == 1 and keyword in line and path in line, line
    assert run.seconds < 15 and run.peak_mb < 400, (run.seconds, run.peak_mb)
    assert snapshot(tmp_path) == before
    assert "padding" not in run.stdout + run.stderr  # a big file is never echoed


def test_the_library_refuses_a_fifo_without_blocking(tmp_path):
    fifo = tmp_path / "pipe.yaml"
    os.mkfifo(fifo)
    outcome = {}

    def load():
        try:
            sd.load_robot(fifo)
        except sd.RobotFileError as exc:
            outcome["error"] = exc

    worker = threading.Thread(target=load, daemon=True)
    worker.start()
    worker.join(10)
    if worker.is_alive():  # unblock the reader so the test process can end, then fail
        with open(fifo, "w"):
            pass
        pytest.fail("load_robot blocked on a FIFO")
    assert "named pipe" in outcome["error"].reason and outcome["error"].source == str(fifo)


def test_limits_leave_room_for_real_arms():
    for name in sd.shipped_robots():
        assert (sd.ROBOTS_DIR / f"{name}.yaml").stat().st_size * 20 < MAX_FILE_BYTES
    assert MAX_JOINTS >= 50


def test_the_largest_accepted_arm_loads_and_the_next_is_refused(tmp_path):
    (tmp_path / "most.yaml").write_text(_arm(MAX_JOINTS))
    assert sd.load_robot(tmp_path / "most.yaml").dof == MAX_JOINTS
    (tmp_path / "over.yaml").write_text(_arm(MAX_JOINTS + 1))
    with pytest.raises(sd.RobotFileError, match=f"{MAX_JOINTS + 1} joints; at most {MAX_JOINTS}") as err:
        sd.load_robot(tmp_path / "over.yaml")
    assert err.value.field == "joints"


def test_an_alias_bomb_answers_in_bounded_time_and_memory(tmp_path):
    path = Path(__file__).parent.parent / "bad_robots" / "alias_bomb_joint_type.yaml"
    run = run_cli(["check", path], cwd=tmp_path, timeout=30)
    line = run.one_line_error()
    assert "joints[0] (joint 1).type" in line and len(line) < 300
    assert run.seconds < 15 and run.peak_mb < 400, (run.seconds, run.peak_mb)


def test_a_merge_key_is_refused_naming_the_file_and_the_line(tmp_path):
    text = ((Path(__file__).parents[2] / "robots" / "planar_2r.yaml").read_text()
            + "defaults: &link\n  mass: 1\nextra:\n  <<: *link\n  mass: 2\n")
    path = tmp_path / "merged.yaml"
    path.write_text(text)
    with pytest.raises(sd.RobotFileError) as err:
        sd.load_robot(path)
    line = text.splitlines().index("  <<: *link") + 1
    assert str(err.value).startswith(f"{path}, line {line}:"), str(err.value)
    assert str(err.value).endswith("YAML syntax error: merge keys (<<:) are not accepted; write each field out")


# ------------------------------------------------------------------ expressions

HARD_SYMMETRY = ("  - type: revolute\n    a: 0\n    alpha: 0\n    d: 0\n    theta: 0\n    mass: 1\n"
                 "    com: [0, 0, 0]\n    inertia: [[(a+b)**16*(a-b)**16 + 1, {xy}, 0],\n"
                 "              [(1-cos(a)**2)*(a+b)**8*(a-b)**8, (a+b)**16*(a-b)**16 + 1, 0],\n"
                 "              [0, 0, (a+b)**16*(a-b)**16 + 1]]\n")


def test_a_symmetric_inertia_of_hard_expressions_is_accepted_quickly(tmp_path):
    path = tmp_path / "hard.yaml"
    path.write_text("name: hard\ngravity: earth\nparameters: {a: 1.0, b: 2.0}\njoints:\n"
                    + HARD_SYMMETRY.format(xy="sin(a)**2*(a**2-b**2)**8"))
    run = run_cli(["check", path], cwd=tmp_path, timeout=60)
    assert run.code == 0, run.stderr
    assert run.seconds < 20, run.seconds
    inertia = sd.load_robot(path).links[0].inertia
    assert inertia == inertia.T  # one expression for both off-diagonal entries


def test_an_asymmetric_inertia_of_hard_expressions_is_refused_quickly(tmp_path):
    path = tmp_path / "hard.yaml"
    path.write_text("name: hard\ngravity: earth\nparameters: {a: 1.0, b: 2.0}\njoints:\n"
                    + HARD_SYMMETRY.format(xy="sin(b)**2*(a**2-b**2)**8"))
    run = run_cli(["check", path], cwd=tmp_path, timeout=60)
    line = run.one_line_error()
    assert "joints[0] (joint 1).inertia[0][1]" in line and "symmetric" in line
    assert run.seconds < 20


def test_unicode_parameter_names_are_declared_as_they_are_read(tmp_path):
    path = tmp_path / "mu.yaml"
    path.write_text(_arm(1, extra="parameters: {\u00b5: 2.0}\n").replace("mass: 1", "mass: \u03bc"))
    robot = sd.load_robot(path)  # declared with the micro sign, used with the Greek mu: one parameter
    assert list(robot.parameters) == ["\u03bc", "g"] and robot.evaluate(robot.links[0].mass) == 2  # g: the preset
    assert robot.with_parameters(**{"\u00b5": 3.0}).evaluate(robot.links[0].mass) == 3


def test_parameter_overrides_are_checked_like_the_file(tmp_path):
    robot = sd.load_robot("planar_2r")
    with pytest.raises(sd.RobotFileError, match="beyond the accepted range") as err:
        robot.with_parameters(m1=1e300)
    assert err.value.field == "parameters.m1"


# ------------------------------------------------------------------ text handed to the library

@pytest.fixture
def in_tmp(tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    assert not (tmp_path / CANARY).exists(), "text given to the library was executed"


@pytest.mark.parametrize("call", [
    lambda r: sd.forward_kinematics(r.symbolic(), [PAYLOAD, "0"]),
    lambda r: sd.jacobian(r.symbolic(), [sp.Symbol("x"), PAYLOAD]),
    lambda r: sd.newton_euler(r.symbolic(), [0, 0], [PAYLOAD, 0], [0, 0]),
    lambda r: sd.inverse_dynamics(r, [sp.Symbol("x"), 0], [0, 0], [0, 0], [PAYLOAD, 0, 0, 0, 0, 0]),
    lambda r: sd.link_transforms(r.symbolic(), np.array([PAYLOAD, "1"], dtype=object)),
    lambda r: sd.friction_torques(r.symbolic(), (PAYLOAD, 1)),
], ids=["forward_kinematics", "jacobian", "newton_euler", "inverse_dynamics f_ext", "object array", "tuple"])
def test_text_in_symbolic_input_is_refused_not_evaluated(call, in_tmp):
    with pytest.raises(TypeError, match="text is never evaluated"):
        call(sd.load_robot("planar_2r"))


@pytest.mark.parametrize("call", [
    lambda r: sd.forward_kinematics(r, [PAYLOAD, "0"]),
    lambda r: sd.inverse_dynamics(r, ["1", "2"], [0, 0], [0, 0]),
    lambda r: sd.gravity_torques(r, np.array(["1", "2"])),
    lambda r: sd.mass_matrix(r, [[PAYLOAD, 0]]),
], ids=["forward_kinematics", "inverse_dynamics", "gravity_torques", "mass_matrix batch"])
def test_text_in_numeric_input_is_refused(call, in_tmp):
    with pytest.raises(TypeError, match="text is never evaluated"):
        call(sd.load_robot("planar_2r"))


def test_text_answers_to_exercises_get_feedback_not_evaluation(in_tmp):
    verdict = check(PAYLOAD, sp.Symbol("m1"))
    assert not verdict.ok and "quotes" in verdict.message and "text" in verdict.message
    assert check([sp.Symbol("m1"), 2], [sp.Symbol("m1"), 2]).ok


def test_a_long_text_is_not_echoed_whole():
    with pytest.raises(TypeError) as err:
        sd.forward_kinematics(sd.load_robot("planar_2r").symbolic(), ["x" * 100_000, "0"])
    assert len(str(err.value)) < 400


# ------------------------------------------------------------------ nothing lost on save

def test_a_free_floating_base_survives_save_and_load(tmp_path):
    robot = load_quietly("canadarm2_on_spacecraft")
    back = sd.load_robot(sd.save_robot(robot, tmp_path / "arm.yaml"))
    assert back.base is not None and back.base == robot.base and same_robot(back, robot)
    pose, q = [0.1, -0.2, 0.3, 0, 0, 0.2, 0.98], np.linspace(-1, 1, 7)
    pose[3:] = list(np.array(pose[3:]) / np.linalg.norm(pose[3:]))
    np.testing.assert_array_equal(fl.floating_mass_matrix(back, pose, q), fl.floating_mass_matrix(robot, pose, q))


def test_same_robot_notices_every_field():
    robot = load_quietly("canadarm2_on_spacecraft")
    from dataclasses import replace

    changed = [
        replace(robot, base=None),
        replace(robot, base=replace(robot.base, mount_rpy=(0, 0, sp.Float(0.1)))),
        replace(robot, base=replace(robot.base, angular_momentum=(0, 0, sp.Integer(1)))),
        replace(robot, tool=None),
        replace(robot, links=robot.links[:-1] + (replace(robot.links[-1], coulomb=sp.Float(0.5)),)),
        replace(robot, source=robot.source + "."),
    ]
    assert same_robot(robot, robot)
    assert not any(same_robot(robot, other) for other in changed)
