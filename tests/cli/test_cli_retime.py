"""``spacedyn retime``: the fastest timing of a motion file, checked by check-task; its messages."""

from __future__ import annotations

import numpy as np

import spacedyn as sd
from spacedyn import cli
from spacedyn import trajectory as tj

Q0 = np.array([0, -0.3, 0, -1.5, 0, 1.5, 0.0])


def run(capsys, *args):
    code = cli.main([str(a) for a in args])
    out, err = capsys.readouterr()
    return code, out, err


def motion_file(path, duration=0.4):
    m = tj.quintic(Q0, Q0 + 0.7, duration=duration, samples=101)
    header = "t," + ",".join(f"{x}{i}" for x in ("q", "qd", "qdd") for i in range(1, 8))
    np.savetxt(path, np.column_stack([m.t, m.q, m.qd, m.qdd]), delimiter=",", header=header, comments="")
    return m


def test_retime_writes_a_motion_that_check_task_finds_feasible(tmp_path, capsys):
    source, fast = tmp_path / "m.csv", tmp_path / "fast.csv"
    motion = motion_file(source)
    code, out, err = run(capsys, "retime", "panda", source, "-o", fast, "--margin", "10%")
    assert code == 0, err
    expected = sd.retime(sd.load_robot("panda"), motion, margin=0.1)
    assert f"retimed within every limit less 10 %: {expected.duration:.4g} s" in err and str(fast.name) in err
    table = np.loadtxt(fast, delimiter=",", skiprows=1)
    assert abs(table[-1, 0] - expected.duration) < 1e-9
    np.testing.assert_allclose(table[[0, -1], 1:8], motion.q[[0, -1]], atol=1e-9)
    code, out, err = run(capsys, "check-task", "panda", "--trajectory", fast)
    assert code == 0 and "FEASIBLE" in out
    # the source is too fast: check-task gives the uniform-slowing and the retimed durations
    code, out, err = run(capsys, "check-task", "panda", "--trajectory", source)
    assert code == 3 and "Slowed uniformly (same shape, time stretched), it needs at least" in out
    assert "Retimed along the same path (the fastest timing within every limit, spacedyn.retime):" in out


def test_retime_messages_name_the_option_and_the_file(tmp_path, capsys):
    source = tmp_path / "m.csv"
    motion_file(source)
    code, out, err = run(capsys, "retime", "panda", source, "--margin", "150%")
    assert code == 1 and "--margin must be between 0 % and 100 %" in err
    code, out, err = run(capsys, "retime", "panda", source, "--margin", "ten")
    assert code == 1 and "--margin: 'ten' is not a number" in err
    code, out, err = run(capsys, "retime", "canadarm2", tmp_path / "m.csv")
    assert code == 1 and "m.csv" in err
    code, out, err = run(capsys, "retime", "puma560", tmp_path / "missing.csv")
    assert code == 1 and "missing.csv" in err
