"""``spacedyn identify``: a simulated log in, the parameters with their uncertainty out, the robot file updated."""

from __future__ import annotations

import numpy as np
import pytest
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.cli import main


@pytest.fixture(scope="module")
def log(tmp_path_factory):
    arm = load_quietly("planar_2r")
    motion = sd.excitation_trajectory(arm, period=4, harmonics=3, samples=300, candidates=4, iterations=20)
    truth = arm.with_payload(0.7, com=(0.05, 0.02, 0))
    tau = sd.inverse_dynamics(truth, motion.q, motion.qd, motion.qdd)
    path = tmp_path_factory.mktemp("log") / "measured.csv"
    np.savetxt(path, np.column_stack([motion.t, motion.q, motion.qd, motion.qdd, tau]), delimiter=",",
               header="t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2", comments="")
    return path


def test_identify_payload_only(log, capsys):
    assert main(["identify", "planar_2r", "--log", str(log), "--payload-only"]) == 0
    out, err = capsys.readouterr()
    assert "mass      0.7 +/- " in out
    assert "not excited" in out and "warning" in err


def test_identify_writes_the_robot(log, tmp_path, capsys):
    target = tmp_path / "identified.yaml"
    assert main(["identify", "planar_2r", "--log", str(log), "--consistent", "-o", str(target)]) == 0
    out, _ = capsys.readouterr()
    assert "ZZ1R" in out and "condition number" in out
    updated = sd.load_robot(target)
    arm = load_quietly("planar_2r").with_payload(0.7, com=(0.05, 0.02, 0))
    q = np.array([[0.3, -0.2], [1.0, 0.5]])
    np.testing.assert_allclose(sd.inverse_dynamics(updated, q, q, q), sd.inverse_dynamics(arm, q, q, q),
                               rtol=1e-6, atol=1e-6)


def test_identify_bad_log(tmp_path, capsys):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,q1,q2,tau1\n0,0,0,0\n1,0,0,0\n")
    assert main(["identify", "planar_2r", "--log", str(bad)]) == 1
    assert "missing column tau2" in capsys.readouterr().err
    bad.write_text("t,q1,q2,tau1,tau2\n0,0,x,0,0\n")
    assert main(["identify", "planar_2r", "--log", str(bad)]) == 1
    assert "line 2, column q2" in capsys.readouterr().err


def test_a_log_whose_times_cannot_be_differentiated_is_named(tmp_path, capsys):
    """Positions only, with one sample time off the grid: one line naming the log, nothing written."""
    t = np.linspace(0, 1, 101)
    t[5] += 0.003
    q = np.column_stack([np.sin(t), np.cos(t)])
    log = tmp_path / "uneven.csv"
    np.savetxt(log, np.column_stack([t, q, q]), delimiter=",", header="t,q1,q2,tau1,tau2", comments="")
    target = tmp_path / "out.yaml"
    for extra in ([], ["--payload-only"]):
        assert main(["identify", "planar_2r", "--log", str(log), "-o", str(target), *extra]) == 1
        err = capsys.readouterr().err
        assert "uneven.csv: t must be strictly increasing and evenly spaced" in err
        assert not target.exists()


def test_a_file_payload_is_said_to_be_fitted_in_the_last_link(log, tmp_path, capsys):
    """The robot file carries a payload: the whole-arm fit says it is part of link n, and the written
    robot has it there (no second payload on top of it)."""
    loaded = tmp_path / "loaded.yaml"
    sd.save_robot(load_quietly("planar_2r").with_payload(0.3, com=(0.02, 0, 0)), loaded)
    target = tmp_path / "identified.yaml"
    assert main(["identify", str(loaded), "--log", str(log), "--consistent", "-o", str(target)]) == 0
    out, _ = capsys.readouterr()
    assert "note: the file's payload (0.3 kg) is fitted as part of link 2" in out
    updated = sd.load_robot(target)
    assert updated.payload is None
    truth = load_quietly("planar_2r").with_payload(0.7, com=(0.05, 0.02, 0))
    q = np.array([[0.3, -0.2], [1.0, 0.5]])
    np.testing.assert_allclose(sd.inverse_dynamics(updated, q, q, q), sd.inverse_dynamics(truth, q, q, q),
                               rtol=1e-6, atol=1e-6)


def test_excitation_to_identification_from_the_command_line(tmp_path, capsys):
    """excitation writes the motion to run (inside the limits, at rest at both ends); with the torques
    the arm would measure added, identify reads it back and finds the payload."""
    motion_csv = tmp_path / "excite.csv"
    assert main(["excitation", "planar_2r", "--payload", "--period", "4", "--harmonics", "3", "--rate", "50",
                 "-o", str(motion_csv)]) == 0
    out, _ = capsys.readouterr()
    assert "base regressor condition number" in out and "201 samples at 50 Hz" in out
    assert f"spacedyn check-task planar_2r --trajectory {motion_csv}" in out
    assert "spacedyn identify planar_2r --log measured.csv --payload-only" in out
    table = np.loadtxt(motion_csv, delimiter=",", skiprows=1)
    assert motion_csv.read_text().splitlines()[0] == "t,q1,q2,qd1,qd2,qdd1,qdd2"
    assert table.shape == (201, 7) and table[-1, 0] == pytest.approx(4.0)
    assert np.all(np.abs(table[:, 1:3]) <= 0.9 * np.pi + 1e-9)      # 90 % of the limits [-pi, pi]
    assert np.all(np.abs(table[:, 3:5]) <= 0.9 * 3 + 1e-9)          # and of the velocity limits
    np.testing.assert_allclose(table[[0, -1], 3:], 0, atol=1e-9)    # at rest at both ends
    assert main(["check-task", "planar_2r", "--trajectory", str(motion_csv)]) == 0
    capsys.readouterr()
    truth = load_quietly("planar_2r").with_payload(0.7, com=(0.05, 0.02, 0))
    tau = sd.inverse_dynamics(truth, table[:, 1:3], table[:, 3:5], table[:, 5:7])
    log = tmp_path / "measured.csv"
    np.savetxt(log, np.column_stack([table, tau]), delimiter=",", comments="",
               header=motion_csv.read_text().splitlines()[0] + ",tau1,tau2")
    assert main(["identify", "planar_2r", "--log", str(log), "--payload-only"]) == 0
    assert "mass      0.7 +/- " in capsys.readouterr().out


def test_excitation_to_standard_output_reports_on_standard_error(capsys):
    assert main(["excitation", "planar_2r", "--period", "2", "--harmonics", "2", "--rate", "10"]) == 0
    out, err = capsys.readouterr()
    assert out.splitlines()[0] == "t,q1,q2,qd1,qd2,qdd1,qdd2" and len(out.splitlines()) == 22
    assert "condition number" in err and "check-task planar_2r --trajectory excite.csv" in err


@pytest.mark.parametrize("args, message", [
    (["--rate", "0"], "--rate must be in (0, 10000] Hz, got 0"),
    (["--period", "-1"], "--period must be in (0, 3600] s, got -1"),
    (["--harmonics", "0"], "--harmonics must be from 1 to 20, got 0"),
    (["--period", "3600", "--rate", "10000"], "more than 2,000,000; lower --rate"),
])
def test_excitation_refuses_bad_options_and_writes_nothing(args, message, tmp_path, capsys):
    target = tmp_path / "excite.csv"
    assert main(["excitation", "planar_2r", *args, "-o", str(target)]) == 1
    assert message in capsys.readouterr().err
    assert not target.exists()


def test_a_non_physical_payload_estimate_has_its_own_message_and_exit_code(tmp_path, capsys):
    """Torques whose payload part is that of -0.3 kg (the model is linear in the parameters): the estimate,
    not the robot file, is at fault; exit code 4 (NOT_PHYSICAL), one line saying so, nothing written."""
    from spacedyn.cli.identify import NOT_PHYSICAL

    arm = load_quietly("planar_2r")
    motion = sd.excitation_trajectory(arm, period=4, harmonics=3, samples=300, candidates=4, iterations=20)
    states = (motion.q, motion.qd, motion.qdd)
    heavy = arm.with_payload(0.3, com=(0.05, 0.02, 0))
    tau = 2 * sd.inverse_dynamics(arm, *states) - sd.inverse_dynamics(heavy, *states)
    log = tmp_path / "measured.csv"
    np.savetxt(log, np.column_stack([motion.t, *states, tau]), delimiter=",",
               header="t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2", comments="")
    target = tmp_path / "out.yaml"
    assert NOT_PHYSICAL == 4
    assert main(["identify", "planar_2r", "--log", str(log), "--payload-only", "-o", str(target)]) == NOT_PHYSICAL
    out, err = capsys.readouterr()
    assert "mass      -0.3 +/- " in out
    lines = [line for line in err.splitlines() if "warning" not in line]
    assert len(lines) == 1, err
    assert lines[0].startswith("spacedyn: the identified payload is not physical (payload.mass: must be >= 0 kg, "
                               "got -0.3")
    assert lines[0].endswith("): the data do not determine it; use --consistent or a richer motion (spacedyn "
                             f"excitation); nothing written to {target}")
    assert "planar_2r" not in lines[0]
    assert not target.exists() and list(tmp_path.iterdir()) == [log]


def test_identify_help_names_the_exit_codes(capsys):
    with pytest.raises(SystemExit):
        main(["identify", "--help"])
    help_text = " ".join(capsys.readouterr().out.split())
    assert "4 when the estimate is not physical" in help_text


@pytest.mark.parametrize("value", ["-1", "0", "nan", "100"])
def test_a_window_out_of_range_is_one_line_naming_it(log, tmp_path, capsys, value):
    target = tmp_path / "new.yaml"
    assert main(["identify", "planar_2r", "--log", str(log), "--window", value, "-o", str(target)]) == 1
    err = capsys.readouterr().err
    assert err == f"spacedyn: --window must be in (0, 60] s (the filter window for rates from positions), got {value}\n"
    assert not target.exists()


def test_the_api_refuses_a_window_that_is_not_a_duration():
    t = np.linspace(0, 1, 101)
    q = np.column_stack([np.sin(t), np.cos(t)])
    for window in (-1.0, 0.0, float("nan")):
        with pytest.raises(ValueError, match="window must be a duration > 0 s"):
            sd.identify(load_quietly("planar_2r"), q, tau=q, t=t, window=window)


def test_the_written_file_says_how_it_was_made_and_keeps_the_named_masses(tmp_path, capsys):
    """planar_2r names its masses (mass: m1) and writes its inertias over them (m1*L1**2/12): -o keeps m1, m2
    as parameters with the identified values, writes the fields that no longer hold as numbers and says so in
    one line; its source: names the command, the log, the robot file, and keeps the original source."""
    import yaml

    arm = load_quietly("planar_2r")
    truth = arm.with_parameters(m1=1.3)
    motion = sd.excitation_trajectory(arm, period=4, harmonics=3, samples=300, candidates=4, iterations=20)
    states = (motion.q, motion.qd, motion.qdd)
    log = tmp_path / "measured.csv"
    np.savetxt(log, np.column_stack([motion.t, *states, sd.inverse_dynamics(truth, *states)]), delimiter=",",
               header="t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2", comments="")
    target = tmp_path / "new.yaml"
    assert main(["identify", "planar_2r", "--log", str(log), "--consistent", "-o", str(target)]) == 0
    err = capsys.readouterr().err
    assert (f"spacedyn: {target}: parameters m1, m2 kept with their identified values; the fields over L1, L2, m1, "
            "m2 that no longer give the identified values are written as numbers\n") in err
    written = yaml.safe_load(target.read_text())
    assert written["source"].startswith("identified by spacedyn identify from measured.csv (301 samples) with the "
                                        "robot file planar_2r.yaml; the original source: Link lengths from the "
                                        "validation of White")
    assert [joint["mass"] for joint in written["joints"]] == ["m1", "m2"]
    assert written["joints"][1]["a"] == "L1"
    updated = sd.load_robot(target)
    assert updated.parameters["m1"] == pytest.approx(updated.evaluate(updated.links[0].mass), rel=0)
    assert updated.parameters["m1"] != arm.parameters["m1"]
    fresh = (np.array([[0.3, -0.2], [1.0, 0.5]]),) * 3
    np.testing.assert_allclose(sd.inverse_dynamics(updated, *fresh), sd.inverse_dynamics(truth, *fresh),
                               rtol=1e-6, atol=1e-6)


@pytest.mark.filterwarnings("ignore::spacedyn.RobotFileWarning")
@pytest.mark.parametrize("types, extras", [
    ("RRPRRR", {"friction": True, "payload": True, "mount": True}),
    ("RRPRRR", {"friction": True}),
    ("RRPRRR", {"payload": True}),
    ("RRPRRR", {"mount": True}),
    ("RRRR", {}),
])
def test_identify_a_chain_through_the_cli_and_load_the_file_back(tmp_path, capsys, types, extras):
    """The issue's route: a robot file, a log of noise-free torques at 200 random states, identify -o, the
    written file loaded back: its torques on fresh states are the truth's to 1e-8 relative."""
    import yaml
    from support.chains import chain_mapping

    rng = np.random.default_rng(7)
    source = tmp_path / "robot.yaml"
    source.write_text(yaml.safe_dump(chain_mapping(types, rng, **extras)))
    robot = sd.load_robot(source)
    n = robot.dof
    q, qd, qdd = rng.uniform(-np.pi, np.pi, (200, n)), rng.normal(0, 1.5, (200, n)), rng.normal(0, 3, (200, n))
    log = tmp_path / "log.csv"
    header = ",".join(f"{x}{i}" for x in ("q", "qd", "qdd", "tau") for i in range(1, n + 1))
    np.savetxt(log, np.column_stack([q, qd, qdd, sd.inverse_dynamics(robot, q, qd, qdd)]), delimiter=",",
               header=header, comments="")
    target = tmp_path / "new.yaml"
    assert main(["identify", str(source), "--log", str(log), "-o", str(target)]) == 0
    capsys.readouterr()
    updated = sd.load_robot(target)
    assert (updated.mount is not None) == bool(extras.get("mount"))
    fresh = (rng.uniform(-np.pi, np.pi, (50, n)), rng.normal(0, 1.5, (50, n)), rng.normal(0, 3, (50, n)))
    truth = sd.inverse_dynamics(robot, *fresh)
    assert np.abs(sd.inverse_dynamics(updated, *fresh) - truth).max() <= 1e-8 * np.abs(truth).max()
def test_the_excitation_help_prints_its_percent_sign_once(capsys):
    from spacedyn import cli

    with pytest.raises(SystemExit):
        cli.main(["excitation", "--help"])
    out = capsys.readouterr().out
    assert "inside 90 % of the joint limits" in out and "%%" not in out
