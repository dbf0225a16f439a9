"""Nothing lost without a word in the on-site commands: units in every table header, the acceleration
column where the file has acceleration limits, --deg output in degrees, the plot title naming the failing
limit, max-payload and --payload keeping the file's payload centre of mass and shape (and saying so), and
the ``source:`` of the robot files the command line writes."""

from __future__ import annotations

import re

import matplotlib
import numpy as np
import pytest
import yaml

import spacedyn as sd
from spacedyn import cli
from spacedyn import trajectory as tj

matplotlib.use("Agg")

#: a revolute shoulder and a prismatic slide carrying a 1.5 kg gripper whose centre of mass is 8 cm out
GRIPPER_RP = """\
name: gripper_rp
description: a revolute shoulder and a prismatic slide with a 1.5 kg gripper
parameters: {m1: 2.0, m2: 1.0}
gravity: [0, -9.81, 0]
joints:
  - {type: revolute, a: 0, alpha: 0, d: 0.3, theta: 0, mass: m1, com: [0.2, 0, 0],
     inertia: {xx: 0.001, yy: 0.02, zz: 0.02},
     limits: {effort: 60, velocity: 2, acceleration: 10, lower: -3, upper: 3}}
  - {type: prismatic, a: 0.4, alpha: pi/2, d: 0, theta: 0, mass: m2, com: [0, 0, -0.1],
     inertia: {xx: 0.01, yy: 0.01, zz: 0.001},
     limits: {effort: 80, velocity: 0.5, acceleration: 2, lower: 0, upper: 0.5}}
tool: {d: 0.1}
payload: {mass: 1.5, com: [0, 0, 0.08], inertia: {xx: 0.004, yy: 0.004, zz: 0.002}}
"""
MOVE = ["--waypoints", "0,0.1; 90,0.4", "--deg", "--duration", "1.5"]
MOTION = tj.waypoints([[0, 0.1], [np.pi / 2, 0.4]], [1.5])


@pytest.fixture
def gripper(tmp_path):
    path = tmp_path / "gripper_rp.yaml"
    path.write_text(GRIPPER_RP)
    return path


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def table_rows(out):
    """The header line and the joint rows of a check-task table (split on two spaces)."""
    lines = out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.startswith("joint "))
    split = lambda line: [c.strip() for c in line.split("  ") if c.strip()]  # noqa: E731
    return split(lines[start]), [split(line) for line in lines[start + 1:] if line[:1].isdigit()]


def test_every_column_of_the_check_task_table_has_its_unit_and_mixed_joints_carry_theirs(capsys, gripper):
    code, out, _ = run(capsys, "check-task", gripper, "--waypoints", "0,0.1; 1.57,0.4", "--duration", "1.5")
    header, rows = table_rows(out)
    assert code == 0
    assert header == ["joint", "peak |tau| [N m | N]", "effort limit [N m | N]", "margin [%]", "worst at t [s]",
                      "share at worst (|part| / sum)", "peak |qd| / limit [rad/s | m/s]",
                      "peak |qdd| / limit [rad/s^2 | m/s^2]", "q range used / limits [rad | m]", "check"]
    assert rows[0][2] == "60 N m" and rows[1][2] == "80 N"
    assert rows[1][6].endswith(" / 0.5 m/s") and rows[1][7].endswith(" / 2 m/s^2")
    assert rows[1][8] == "[0.1, 0.4] / [0, 0.5] m"


def test_one_unit_columns_name_it_in_the_header_only(capsys):
    _, out, _ = run(capsys, "check-task", "planar_2r", "--waypoints", "0,0; 1.57,0.5", "--duration", "2")
    header, rows = table_rows(out)
    assert header[1:4] == ["peak |tau| [N m]", "effort limit [N m]", "margin [%]"]
    assert rows[0][2] == "40" and rows[1][2] == "20"


def test_the_acceleration_column_is_there_only_where_the_file_has_acceleration_limits():
    arm = sd.load_robot("planar_2r")
    with_limits = sd.check_task(arm, MOTION)
    without = sd.check_task(_no_acceleration_limits(arm), MOTION)
    assert "peak |qdd| / limit [rad/s^2]" in with_limits.header()
    assert not any("qdd" in h for h in without.header()) and len(without.rows()[0]) == len(without.header())


def _no_acceleration_limits(arm):
    from dataclasses import replace

    links = tuple(replace(link, limits=replace(link.limits, acceleration=None)) for link in arm.links)
    return replace(arm, links=links)


def test_deg_shows_the_report_in_degrees_and_rad_without_it(capsys, gripper):
    fast = ["--waypoints", "0,0.1; 90,0.4", "--deg", "--duration", "0.3"]
    code, out, _ = run(capsys, "check-task", gripper, *fast)
    header, rows = table_rows(out)
    report = sd.check_task(sd.load_robot(gripper), tj.waypoints([[0, 0.1], [np.pi / 2, 0.4]], [0.3]))
    peak = np.degrees(report.joints[0].peak_rate)
    assert code == 3
    assert header[6] == "peak |qd| / limit [deg/s | m/s]" and header[8] == "q range used / limits [deg | m]"
    assert rows[0][8] == "[0, 90] / [-172, 172] deg"
    said = re.search(r"rate ([\d.]+) deg/s over its 114\.6 deg/s limit", out)  # 2 rad/s = 114.6 deg/s
    assert said and float(said.group(1)) == pytest.approx(peak, rel=1e-3)
    assert "rate 1.875 m/s over its 0.5 m/s limit" in out  # the prismatic joint stays in m
    code, out, _ = run(capsys, "check-task", gripper, "--waypoints", "0,0.1; 1.5708,0.4", "--duration", "0.3")
    said = re.search(r"rate ([\d.]+) rad/s over its 2 rad/s limit", out)
    assert said and float(said.group(1)) == pytest.approx(report.joints[0].peak_rate, rel=1e-3)


def test_the_plot_title_names_each_failing_joint_and_limit():
    arm = sd.load_robot("planar_2r").with_payload(3)
    report = sd.check_task(arm, tj.quintic([0, 0], [1.57, 0.5], duration=0.4))
    title = report.plot().get_title()
    assert title == ("planar_2r, gravity |g| = 9.81 m/s^2: NOT feasible: joint 1 effort, velocity and "
                     "acceleration limits, joint 2 effort limit\n"
                     f"slowed uniformly: {report.uniform_duration:.4g} s or more")
    assert sd.check_task(arm.without_payload(), MOTION).plot().get_title().endswith(": feasible")


def test_max_payload_keeps_the_files_payload_com_and_shape_and_says_so(capsys, gripper):
    robot = sd.load_robot(gripper)
    code, out, _ = run(capsys, "max-payload", gripper, *MOVE)
    assert code == 0
    assert ("payload: centre of mass [0, 0, 0.08] m in the tool frame (the robot's payload's), the inertia per kg "
            "of the robot's payload; in place of the robot's 1.5 kg payload") in out
    shape = np.diag([0.004, 0.004, 0.002]) / 1.5
    kept = sd.max_payload(robot.without_payload(), MOTION, com=[0, 0, 0.08], shape=shape)
    assert f"{kept.mass:.4g} kg" in out and sd.max_payload(robot, MOTION).mass == pytest.approx(kept.mass, rel=1e-12)
    point = sd.max_payload(robot.without_payload(), MOTION, com=[0, 0, 0])
    assert f"{point.mass:.4g}" != f"{kept.mass:.4g}"  # the old default (a point at the tool origin) differs

    code, out, _ = run(capsys, "max-payload", gripper, *MOVE, "--point-mass", "--payload-com", "0,0,0.2")
    given = sd.max_payload(robot, MOTION, com=[0, 0, 0.2], shape=np.zeros((3, 3)))
    assert "payload: centre of mass [0, 0, 0.2] m in the tool frame (given), a point mass; in place of" in out
    assert f"{given.mass:.4g} kg" in out


def test_max_payload_without_a_payload_in_the_file_says_it_takes_a_point_at_the_tool_origin(capsys):
    code, out, _ = run(capsys, "max-payload", "planar_2r", "--waypoints", "0,0; 1.57,0.5", "--duration", "2")
    assert code == 0
    assert "payload: centre of mass [0, 0, 0] m in the tool frame (the tool origin: the robot has no payload), " \
           "a point mass\n" in out


def test_payload_option_keeps_the_files_centre_of_mass_and_shape_and_notes_it(capsys, gripper):
    robot = sd.load_robot(gripper)
    code, out, err = run(capsys, "check-task", gripper, *MOVE, "--payload", "3")
    header, rows = table_rows(out)
    heavier = sd.check_task(robot.with_payload_mass(3), MOTION)
    assert rows[0][1] == f"{heavier.joints[0].peak:.4g} N m"
    assert err.endswith("spacedyn: --payload 3 kg: the file's payload centre of mass [0, 0, 0.08] m in the tool "
                        "frame and its inertia per kg kept (--payload-com for another centre of mass)\n")
    code, out, err = run(capsys, "check-task", gripper, *MOVE, "--payload", "3", "--payload-com", "0.1,0,0")
    assert ("--payload 3 kg: a point mass at [0.1, 0, 0] m in the tool frame (--payload-com); the file's payload "
            "inertia is not used") in err


def test_with_payload_mass_keeps_the_centre_of_mass_and_the_inertia_per_kg():
    arm = sd.load_robot("planar_2r").with_payload(2.0, com=[0.1, 0, 0.02], inertia=np.diag([0.02, 0.04, 0.06]))
    heavier = arm.with_payload_mass(3.0)
    com, shape = heavier.payload_per_kg()
    assert com == pytest.approx([0.1, 0, 0.02]) and shape == pytest.approx(np.diag([0.01, 0.02, 0.03]))
    assert float(heavier.evaluate(heavier.payload.mass)) == 3.0
    bare = sd.load_robot("planar_2r")
    assert bare.with_payload_mass(1.0).payload_per_kg()[0] == pytest.approx([0, 0, 0])


def test_identify_table_gives_each_parameter_its_unit_and_says_about_which_point():
    from spacedyn.model.inertial import parameter_unit

    arm = sd.load_robot("planar_2r")
    rp = sd.load_robot("rp_slide") if "rp_slide" in sd.shipped_robots() else None
    assert [parameter_unit(arm, n) for n in ("ZZ1R", "MX2", "M2", "FV1", "FC2", "XXp")] == \
        ["kg m^2", "kg m", "kg", "N m s/rad", "N m", "kg m^2"]
    if rp is not None:
        assert parameter_unit(rp, "FV2") == "N s/m" and parameter_unit(rp, "FC2") == "N"
    with pytest.raises(ValueError, match="not a standard parameter name"):
        parameter_unit(arm, "Ixx1")
    rng = np.random.default_rng(3)
    q, qd, qdd = (rng.uniform(-2, 2, (60, 2)) for _ in range(3))
    result = sd.identify(arm, q, qd, qdd, sd.inverse_dynamics(arm, q, qd, qdd))
    table = result.table()
    assert "inertia XX..ZZ about the link frame origin" in table
    assert any(line.split()[:1] == ["ZZ1R"] and line.split()[2:4] == ["kg", "m^2"] for line in table.splitlines())


def test_the_robot_table_names_the_inertia_about_the_centre_of_mass_with_units():
    text = str(sd.load_robot("planar_2r"))
    assert "mass [kg]  com [m]" in text and "Ixx Iyy Izz about com [kg m^2]  Ixy Ixz Iyz [kg m^2]" in text
    assert "a(i-1) [m]  alpha(i-1) [rad]  d(i) [m]  theta(i) [rad]" in text


def test_import_urdf_writes_a_source_that_says_how_and_from_which_file(capsys, gripper, tmp_path):
    urdf = tmp_path / "arm.urdf"
    assert run(capsys, "export-urdf", gripper, "-o", urdf)[0] == 0
    assert "robot file gripper_rp.yaml" in urdf.read_text()
    out = tmp_path / "back.yaml"
    assert run(capsys, "import-urdf", urdf, "-o", out)[0] == 0
    source = yaml.safe_load(out.read_text())["source"]
    assert source == "written by spacedyn import-urdf from arm.urdf"
    assert sd.load_robot(out).source == source
    assert run(capsys, "export-urdf", "planar_2r", "-o", urdf)[0] == 0
    assert run(capsys, "import-urdf", urdf, "-o", tmp_path / "p.yaml")[0] == 0
    source = yaml.safe_load((tmp_path / "p.yaml").read_text())["source"]
    assert source == ("written by spacedyn import-urdf from arm.urdf; the original source: "
                      + sd.load_robot("planar_2r").source)


def test_torques_deg_echoes_the_state_in_degrees_and_says_so(capsys):
    code, out, _ = run(capsys, "torques", "planar_2r", "--q", "30,45", "--qd", "10,20", "--deg")
    assert code == 0
    assert out.startswith("planar_2r: q = [30, 45], qd = [10, 20], qdd = [0, 0], f_ext = none\n"
                          "(deg, deg/s, deg/s^2 for revolute joints, m, m/s, m/s^2 for prismatic ones; f_ext in N "
                          "and N m)\n")
    tau = sd.inverse_dynamics(sd.load_robot("planar_2r"), np.radians([30, 45]), np.radians([10, 20]), [0, 0])
    assert f"{tau[0]:.6g}" in out
