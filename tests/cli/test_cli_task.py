"""The on-site commands: check-task, max-payload, and torques with --gravity / --payload; the warnings
and notes that keep a wrong answer from being silent; trajectories of positions only."""

from __future__ import annotations

import numpy as np
import pytest
from support.hostile import run_cli, snapshot

import spacedyn as sd
from spacedyn import cli
from spacedyn import trajectory as tj
from spacedyn.cli.task import NOT_FEASIBLE


def run(capsys, *args):
    code = cli.main(list(args))
    out, err = capsys.readouterr()
    return code, out, err


MOVE = ["--waypoints", "0,0; 1.57,0.5", "--duration", "2"]


def test_a_feasible_task_exits_0_with_the_table_and_the_verdict(capsys):
    code, out, err = run(capsys, "check-task", "planar_2r", *MOVE)
    assert code == 0 and "FEASIBLE" in out and "margin" in out and "joint 1" in out
    report = sd.check_task(sd.load_robot("planar_2r"), tj.waypoints([[0, 0], [1.57, 0.5]], [2.0]))
    assert "peak |tau| [N m]" in out and "margin [%]" in out
    row = next(line.split() for line in out.splitlines() if line.startswith("1 "))
    assert row[1:4] == [f"{report.joints[0].peak:.4g}", "40", f"{report.joints[0].margin:.1f}"]


def test_an_infeasible_task_exits_with_its_own_code(capsys):
    code, out, err = run(capsys, "check-task", "planar_2r", *MOVE, "--payload", "5")
    assert code == NOT_FEASIBLE == 3 and "NOT FEASIBLE" in out and "joint 1: torque" in out
    # a verdict, not an error; stderr says only what the payload was taken to be
    assert err == ("spacedyn: --payload 5 kg: a point mass at the tool origin (the file has no payload; give "
                   "--payload-com for another centre of mass)\n")


def test_several_gravities_give_one_table_and_a_plot_per_gravity(capsys, tmp_path):
    plot = tmp_path / "task.png"
    code, out, err = run(capsys, "check-task", "planar_2r", "--waypoints", "0,0; 90,30", "--deg",
                         "--payload", "1.5", "--payload-com", "0.05,0,0", "--gravity", "earth,moon", "--plot", str(plot))
    assert code == NOT_FEASIBLE and "margin (earth)" in out and "margin (moon)" in out
    assert "NOT FEASIBLE under earth" in out and "FEASIBLE under moon" in out
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and "wrote the plot" in err


def test_max_payload_prints_the_library_s_answer(capsys):
    code, out, err = run(capsys, "max-payload", "planar_2r", *MOVE, "--payload-com", "0.05,0,0")
    best = sd.max_payload(sd.load_robot("planar_2r"), tj.waypoints([[0, 0], [1.57, 0.5]], [2.0]), com=[0.05, 0, 0])
    assert code == 0 and f"{best.mass:.4g} kg: joint {best.joint}" in out


def test_the_fastest_motion_uses_the_file_s_rate_limits_and_says_so_when_there_are_none(capsys):
    code, out, _ = run(capsys, "check-task", "planar_2r", "--waypoints", "0,0; 1.57,0.5")
    assert code == 0 and "fastest within vmax and amax" in out
    code, _, err = run(capsys, "check-task", "canadarm2", "--waypoints", "0,0,0,0,0,0,0; 1,1,1,1,1,1,1")
    assert code == 1 and "joint 1 has no velocity or acceleration limit" in err and "--duration" in err


def test_torques_with_a_payload_and_another_gravity_equal_the_library(capsys):
    code, out, err = run(capsys, "torques", "planar_2r", "--q", "0.3,0.2", "--payload", "2", "--payload-com",
                         "0.1,0,0", "--gravity", "moon")
    robot = sd.load_robot("planar_2r").with_payload(2.0, com=[0.1, 0, 0]).with_gravity("moon")
    tau = sd.inverse_dynamics(robot, [0.3, 0.2], [0, 0], [0, 0])
    assert code == 0 and f"{tau[0]:.6g}" in out and f"{tau[1]:.6g}" in out


@pytest.mark.parametrize("args, words", [
    (["torques", "planar_2r", "--q", "0,0", "--gravity", "jupiter"], "unknown preset 'jupiter'"),
    (["torques", "planar_2r", "--q", "0,0", "--gravity", "earth,moon"], "one preset here"),
    (["torques", "planar_2r", "--q", "0,0", "--payload-com", "0,0,0"], "--payload-com needs --payload"),
    (["torques", "planar_2r", "--q", "0,0", "--payload", "-1"], "must be >= 0 kg"),
    (["check-task", "planar_2r"], "--trajectory FILE.csv or --waypoints"),
    (["check-task", "planar_2r", "--waypoints", "0,0"], "at least two"),
    (["check-task", "planar_2r", "--waypoints", "0,0; 1,2,3"], "point 2"),
    (["check-task", "planar_2r", *MOVE[:2], "--duration", "-1"], "must be > 0 s"),
    (["check-task", "canadarm2_on_spacecraft", "--waypoints", "0,0,0,0,0,0,0; 1,1,1,1,1,1,1", "--duration", "9"],
     "free-floating base"),
    (["check-task", "planar_2r", *MOVE, "--plot", "task.xyz"], "not an image format"),
])
def test_bad_task_input_is_one_line(capsys, args, words):
    code, out, err = run(capsys, *args)
    lines = [line for line in err.splitlines() if line.strip()]
    assert code == 1 and len(lines) == 1 and words in lines[0], err


def test_degrees_given_as_radians_warn(capsys):
    code, _, err = run(capsys, "torques", "planar_2r", "--q", "90,0")
    assert code == 0 and "more than a full turn: degrees?" in err and "--deg" in err
    code, _, err = run(capsys, "torques", "planar_2r", "--q", "90,0", "--deg")
    assert code == 0 and "degrees?" not in err
    code, _, err = run(capsys, "check-task", "planar_2r", "--waypoints", "0,0; 90,30", "--duration", "60")
    assert "--waypoints: joint 1 = 90, joint 2 = 30 rad are more than a full turn" in err


def test_torques_of_a_free_floating_robot_say_what_they_are(capsys):
    code, _, err = run(capsys, "torques", "canadarm2_on_spacecraft", "--q", "0,0,0,0,0,0,0")
    assert code == 0 and "spacecraft held at rest" in err and "spacedyn.floating" in err


def test_a_trajectory_of_positions_only_gets_its_rates_from_a_spline(tmp_path):
    t = np.linspace(0, 2, 201)
    q = np.column_stack([np.sin(t), 0.5 * t ** 2])
    qd, qdd = np.column_stack([np.cos(t), t]), np.column_stack([-np.sin(t), np.ones_like(t)])
    (tmp_path / "pos.csv").write_text("t,q1,q2\n" + "".join(f"{a:.17g},{b:.17g},{c:.17g}\n" for a, b, c in zip(t, *q.T)))
    before = snapshot(tmp_path)
    result = run_cli(["torques", "planar_2r", "--trajectory", "pos.csv", "-o", "tau.csv"], cwd=tmp_path)
    assert result.code == 0 and "smoothing spline" in result.stderr, result.stderr
    assert set(snapshot(tmp_path)) - set(before) == {"tau.csv"}
    got = np.loadtxt(tmp_path / "tau.csv", delimiter=",", skiprows=1)[:, 1:]
    want = sd.inverse_dynamics(sd.load_robot("planar_2r"), q, qd, qdd)
    assert np.abs(got - want).max() < 1e-5 * np.abs(want).max()
    (tmp_path / "nott.csv").write_text("q1,q2\n0,0\n1,1\n")
    result = run_cli(["torques", "planar_2r", "--trajectory", "nott.csv"], cwd=tmp_path)
    assert result.code == 1 and "needs a t column" in result.one_line_error()
    (tmp_path / "part.csv").write_text("t,q1,q2,qd1\n0,0,0,0\n1,1,1,1\n")
    result = run_cli(["torques", "planar_2r", "--trajectory", "part.csv"], cwd=tmp_path)
    assert result.code == 1 and "missing column qd2" in result.one_line_error()


def test_check_task_reads_a_trajectory_file(capsys, tmp_path):
    motion = tj.quintic([0, 0], [1.0, 0.3], 1.5, samples=61)
    rows = np.column_stack([motion.t, motion.q, motion.qd, motion.qdd])
    (tmp_path / "m.csv").write_text("t,q1,q2,qd1,qd2,qdd1,qdd2\n"
                                    + "".join(",".join(repr(float(x)) for x in r) + "\n" for r in rows))
    code, out, _ = run(capsys, "check-task", "planar_2r", "--trajectory", str(tmp_path / "m.csv"))
    report = sd.check_task(sd.load_robot("planar_2r"), motion)
    row = next(line.split() for line in out.splitlines() if line.startswith("2 "))
    assert code == 0 and row[1] == f"{report.joints[1].peak:.4g}" and "61 rows of" in out
