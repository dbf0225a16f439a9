"""One reader of motion CSV files (spacedyn/cli/motion_csv.py): ``torques --trajectory`` and ``identify --log``
(and check-task, max-payload) read by the same rules and refuse with the same messages."""

from __future__ import annotations

import numpy as np
import pytest

import spacedyn as sd
from spacedyn.cli import main

LOG_HEADER = "t,q1,q2,qd1,qd2,qdd1,qdd2,tau1,tau2"
ROW = "0,0.1,0.2,0,0,0,0,1,2"


def run(capsys, monkeypatch, folder, *args):
    """``spacedyn ARGS`` in ``folder``: (exit code, stdout, stderr lines that are not warnings)."""
    monkeypatch.chdir(folder)
    monkeypatch.setenv("SPACEDYN_PROGRESS_DELAY", "inf")
    code = main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, [line for line in err.splitlines() if line.strip() and "warning:" not in line]


BOTH = {"torques": ["torques", "planar_2r", "--trajectory", "m.csv", "-o", "tau.csv"],
        "identify": ["identify", "planar_2r", "--log", "m.csv"]}
SAME_MISTAKES = [
    (f"{LOG_HEADER},t\n{ROW},0\n", "m.csv, line 1: the column 't' appears twice"),
    (f'{LOG_HEADER}\n0,"0.1,0.2,0,0,0,0,1,2\n{ROW}\n', 'm.csv, line 2: a quote (") is not closed on its line'),
    (f"{LOG_HEADER}\n{ROW}\n0,0.1,nan,0,0,0,0,1,2\n", "m.csv, line 3, column q2: 'nan' is not finite"),
    (f"{LOG_HEADER}\n{ROW}\n0,abc,0,0,0,0,0,1,2\n", "m.csv, line 3, column q1: 'abc' is not a number"),
    # Python and numpy read 1_0 as 10: a digit separator in data is a typo, refused like any non-number
    (f"{LOG_HEADER}\n{ROW}\n0,1_0,0,0,0,0,0,1,2\n", "m.csv, line 3, column q1: '1_0' is not a number"),
    (f"{LOG_HEADER}\n{ROW}\n1,2,3\n", "m.csv, line 3: 3 values for 9 columns"),
    (f"{LOG_HEADER},f_x\n{ROW},0\n", "the wrench needs all six columns"),
    ("t,q1,q2,qd1,tau1,tau2\n0,0,0,0,0,0\n", "m.csv: missing column qd2 (planar_2r has 2 joints"),
    ("\n \n", "m.csv: the file is empty"),
    (f"{LOG_HEADER}\n\n", "m.csv: no data rows after the header"),
]


@pytest.mark.parametrize("command", BOTH)
@pytest.mark.parametrize("content, message", SAME_MISTAKES, ids=[m for _, m in SAME_MISTAKES])
def test_a_trajectory_and_a_log_are_refused_with_the_same_message(command, content, message, tmp_path, capsys,
                                                                   monkeypatch):
    (tmp_path / "m.csv").write_text(content)
    code, _, lines = run(capsys, monkeypatch, tmp_path, *BOTH[command])
    assert code == 1 and len(lines) == 1 and message in lines[0], lines
    assert sorted(p.name for p in tmp_path.iterdir()) == ["m.csv"]


@pytest.mark.parametrize("header, message", [
    ("t,q1,q2", "m.csv: missing columns tau1, tau2 (planar_2r has 2 joints: the header needs q1..q2 and "
                "tau1..tau2, and qd1..qd2, qdd1..qdd2 all or none)"),
    ("q1,q2,tau1,tau2", "needs a t column [s]: the missing ones come from a Savitzky-Golay filter"),
    (LOG_HEADER + ",f_x,f_y,f_z,n_x,n_y,n_z", "identify takes no wrench columns"),
])
def test_a_log_needs_the_torques_and_no_wrench(header, message, tmp_path, capsys, monkeypatch):
    width = header.count(",") + 1
    (tmp_path / "m.csv").write_text(header + "\n" + ",".join(["0"] * width) + "\n" + ",".join(["1"] * width) + "\n")
    code, _, lines = run(capsys, monkeypatch, tmp_path, "identify", "planar_2r", "--log", "m.csv")
    assert code == 1 and len(lines) == 1 and message in lines[0], lines


def test_a_log_with_a_bom_crlf_and_quotes_reads_like_plain_csv(tmp_path, capsys, monkeypatch):
    arm = sd.load_robot("planar_2r")
    rng = np.random.default_rng(5)
    q, qd, qdd = rng.uniform(-1, 1, (3, 80, 2))
    tau = sd.inverse_dynamics(arm, q, qd, qdd)
    rows = np.column_stack([np.arange(80) * 0.01, q, qd, qdd, tau])
    plain = LOG_HEADER + "\n" + "".join(",".join(repr(float(x)) for x in row) + "\n" for row in rows)
    (tmp_path / "plain.csv").write_text(plain)
    variant = plain.replace("\n", "\r\n").replace("tau1", '"tau1"')
    (tmp_path / "bom.csv").write_bytes(b"\xef\xbb\xbf" + variant.encode())
    outputs = []
    for name in ("plain.csv", "bom.csv"):
        code, out, lines = run(capsys, monkeypatch, tmp_path, "identify", "planar_2r", "--log", name)
        assert code == 0 and not lines, lines
        outputs.append(out)
    assert outputs[0] == outputs[1] and "base parameters of planar_2r" in outputs[0]


def test_a_motion_file_in_degrees_gets_a_warning(tmp_path, capsys, monkeypatch):
    (tmp_path / "m.csv").write_text("t,q1,q2,qd1,qd2,qdd1,qdd2\n0,90,0,0,0,0,0\n0.1,90,0,0,0,0,0\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("SPACEDYN_PROGRESS_DELAY", "inf")
    assert main(["torques", "planar_2r", "--trajectory", "m.csv", "-o", "tau.csv"]) == 0
    err = capsys.readouterr().err
    assert "warning: m.csv: joint 1 = 90 rad is more than a full turn: degrees?" in err


def test_deg_goes_with_one_state_not_with_a_file(tmp_path, capsys, monkeypatch):
    (tmp_path / "m.csv").write_text("t,q1,q2\n0,0,0\n1,1,1\n")
    code, _, lines = run(capsys, monkeypatch, tmp_path, "torques", "planar_2r", "--trajectory", "m.csv", "--deg")
    assert code == 1 and lines == ["spacedyn: --deg goes with --q, --qd, --qdd, not --trajectory (a motion "
                                   "file's angles are in rad)"]


def test_the_time_column_is_t(tmp_path, capsys, monkeypatch):
    (tmp_path / "m.csv").write_text("time,q1,q2\n0,0,0\n1,1,1\n")
    code, _, lines = run(capsys, monkeypatch, tmp_path, "torques", "planar_2r", "--trajectory", "m.csv")
    assert code == 1 and len(lines) == 1 and "needs a t column" in lines[0] and "name it t" in lines[0], lines
    (tmp_path / "m.csv").write_text("time,q1,q2,qd1,qd2,qdd1,qdd2\n0,0,0,0,0,0,0\n")
    assert main(["torques", "planar_2r", "--trajectory", "m.csv"]) == 0
    out, err = capsys.readouterr()
    assert err == "spacedyn: warning: m.csv: column 'time' ignored (did you mean 't'?)\n"
    assert out.splitlines()[0] == "tau1,tau2"


def test_every_joint_that_looks_like_degrees_is_named_in_one_warning(capsys, monkeypatch, tmp_path):
    code, _, _ = run(capsys, monkeypatch, tmp_path, "torques", "puma560", "--q", "0,30,-45,0,0,0")
    monkeypatch.chdir(tmp_path)
    main(["torques", "puma560", "--q", "0,30,-45,0,0,0"])
    warnings = [line for line in capsys.readouterr().err.splitlines() if "--q" in line]
    assert warnings == ["spacedyn: warning: --q: joint 2 = 30, joint 3 = -45 rad are more than a full turn: degrees? "
                        "(angles are in rad; add --deg for degrees)"], warnings
