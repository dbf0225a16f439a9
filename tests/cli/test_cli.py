"""The ``spacedyn`` command line, run as a subprocess (``python -m spacedyn`` and the console script)."""

from __future__ import annotations

import csv
import importlib.util
import io
import os
import re
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
import yaml
from support.robots import load_quietly

import spacedyn as sd
from spacedyn.analysis import quintic
from spacedyn.cli import main

ROOT = Path(__file__).resolve().parents[2]
BAD = ROOT / "tests" / "bad_robots"
SCRIPT = Path(sys.executable).with_name("spacedyn")


def run(*args, cwd=None, script=False, timeout=120, env=None):
    """Run the command line; the result, with the check that no traceback ever reaches the user."""
    command = [str(SCRIPT)] if script else [sys.executable, "-m", "spacedyn"]
    result = subprocess.run(command + [str(a) for a in args], capture_output=True, text=True, cwd=cwd,
                            timeout=timeout, env=None if env is None else {**os.environ, **env})
    assert "Traceback" not in result.stderr, result.stderr
    return result


def run_all(commands: dict, workers: int = 3) -> dict:
    """Run independent commands concurrently (each is a separate process): key -> (args, kwargs)."""
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = {key: pool.submit(run, *args, **kwargs) for key, (args, kwargs) in commands.items()}
        return {key: future.result() for key, future in futures.items()}


def error_line(result):
    """The one line a user mistake prints (library warnings aside)."""
    lines = [line for line in result.stderr.splitlines() if not line.startswith("spacedyn: warning:")]
    assert len(lines) == 1, result.stderr
    return lines[0]


# ------------------------------------------------------------------------------------------------
# Help
# ------------------------------------------------------------------------------------------------

@pytest.mark.parametrize("command", [[], ["check"], ["torques"], ["derive"], ["generate"]])
def test_help_has_examples(command):
    result = run(*command, "--help")
    assert result.returncode == 0
    assert "examples:" in result.stdout
    assert re.search(r"^\s+spacedyn " + (command[0] if command else r"\w+"), result.stdout, flags=re.M)


def test_no_command_and_unknown_command():
    result = run()
    assert result.returncode == 1 and "give a command" in result.stderr
    result = run("simulate", "panda")
    assert result.returncode == 1
    assert "invalid choice: 'simulate'" in error_line(result)


# ------------------------------------------------------------------------------------------------
# check
# ------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def checked():
    return run_all({name: (("check", name, "--states", 200), {}) for name in sd.shipped_robots()})


@pytest.mark.parametrize("name", sd.shipped_robots())
def test_check_every_shipped_robot(name, checked):
    robot = load_quietly(name)
    result = checked[name]
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert out.startswith(f"robots/{name}.yaml: {robot.name}")
    total = sum(float(link.mass.xreplace(robot.values)) for link in robot.links)
    assert re.search(rf"total mass: {total:.6g} kg", out)
    assert "reach: at most" in out
    assert "M(q) symmetric positive definite at 200 random states" in out
    assert len(re.findall(r"^\d+\s+(revolute|prismatic)\s", out, flags=re.M)) == robot.dof
    assert out.rstrip().splitlines()[-1].startswith("result: OK")


def test_check_reports_the_triangle_inequality_as_a_warning():
    result = run("check", "puma560", "--states", 50, script=True)          # the console script
    assert result.returncode == 0
    assert "[warn] triangle inequality: link 1: principal moments 0, 0, 0.35" in result.stdout
    assert "result: OK (1 warning)" in result.stdout


BAD_FILES = ["negative_mass.yaml", "yaml_syntax_error.yaml", "unknown_parameter_name.yaml", "inertia_not_psd.yaml"]


@pytest.fixture(scope="module")
def checked_bad():
    return run_all({bad: (("check", BAD / bad), {}) for bad in BAD_FILES})


@pytest.mark.parametrize("bad", BAD_FILES)
def test_check_bad_files_give_the_librarys_message(bad, checked_bad):
    path = BAD / bad
    with pytest.raises(sd.RobotFileError) as expected:
        sd.load_robot(path)
    result = checked_bad[bad]
    assert result.returncode == 1
    assert error_line(result) == f"spacedyn: {expected.value}"
    assert result.stdout == ""


def test_check_fails_when_the_mass_matrix_is_singular(tmp_path):
    data = yaml.safe_load((ROOT / "robots" / "planar_2r.yaml").read_text())
    data["joints"][1]["mass"] = 0                       # joint 2 moves nothing: M is singular
    data["joints"][1]["inertia"] = {"xx": 0, "yy": 0, "zz": 0}
    path = tmp_path / "limp.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run("check", path, "--states", 20)
    assert result.returncode == 1
    assert "[FAIL] M(q) is not positive definite" in result.stdout
    assert "M(q) is not positive definite" in error_line(result)


def test_check_measures_the_reach_from_a_mounted_base(tmp_path):
    data = yaml.safe_load((ROOT / "robots" / "planar_2r.yaml").read_text())
    data["base"] = {"type": "fixed", "mount": {"xyz": [3.0, -2.0, 1.5], "rpy": [0, 0, 0.4]}}
    path = tmp_path / "mounted.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run("check", path, "--states", 200)
    assert result.returncode == 0, result.stderr
    assert "mounted at xyz [3, -2, 1.5] m, rpy [0, 0, 0.4] rad" in result.stdout
    reach = re.search(r"reach: at most ([\d.]+) m from the base origin .*; ([\d.]+) m the farthest", result.stdout)
    assert float(reach.group(1)) == pytest.approx(0.98) and float(reach.group(2)) <= 0.98 + 1e-9


def test_check_shows_the_payload_and_checks_its_inertia(tmp_path):
    data = yaml.safe_load((ROOT / "robots" / "planar_2r.yaml").read_text())
    data["payload"] = {"mass": 0.75, "com": [0.05, 0, 0], "inertia": {"xx": 0.001, "yy": 0.002, "zz": 0.004}}
    path = tmp_path / "loaded.yaml"
    path.write_text(yaml.safe_dump(data))
    result = run("check", path, "--states", 20)
    assert result.returncode == 0, result.stderr
    assert re.search(r"^payload\s+in \{T\}\s+0\.75\s+\[0\.05, 0, 0\]\s+0\.001, 0\.002, 0\.004\s+BREAKS$",
                     result.stdout, flags=re.M), result.stdout
    assert "total mass: 2.75 kg (2 kg of links and 0.75 kg of payload)" in result.stdout
    assert "payload: principal moments 0.001, 0.002, 0.004 kg m^2 break the triangle inequality" in result.stdout


def test_check_refuses_zero_states(capsys):
    assert main(["check", "planar_2r", "--states", "0"]) == 1
    assert capsys.readouterr().err == "spacedyn: --states must be at least 1, got 0\n"


def test_missing_file():
    result = run("check", "no_such_robot.yaml")
    assert result.returncode == 1
    assert error_line(result) == "spacedyn: no_such_robot.yaml: cannot read the file (No such file or directory)"


# ------------------------------------------------------------------------------------------------
# torques
# ------------------------------------------------------------------------------------------------

def _printed_tau(out: str, n: int) -> np.ndarray:
    rows = [line.split() for line in out.splitlines() if re.match(r"^\d+\s", line)]
    assert len(rows) == n
    return np.array([float(r[1]) for r in rows])


def _one_state(name):
    n = load_quietly(name).dof
    rng = np.random.default_rng(7)
    return rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-1, 1, n), rng.uniform(-5, 5, 6)


@pytest.fixture(scope="module")
def torques_one_state():
    text = lambda x: ",".join(f"{v:.17g}" for v in x)  # noqa: E731
    commands = {}
    for name in sd.shipped_robots():
        q, qd, qdd, w = _one_state(name)
        commands[name] = (("torques", name, "--q", text(q), "--qd", text(qd), "--qdd", text(qdd), "--f-ext", text(w)),
                          {})
    return run_all(commands)


@pytest.mark.parametrize("name", sd.shipped_robots())
def test_torques_one_state_every_shipped_robot(name, torques_one_state):
    robot = load_quietly(name)
    n = robot.dof
    q, qd, qdd, w = _one_state(name)
    result = torques_one_state[name]
    assert result.returncode == 0, result.stderr
    want = sd.inverse_dynamics(robot, q, qd, qdd, w)
    np.testing.assert_allclose(_printed_tau(result.stdout, n), want, rtol=1e-5, atol=1e-9 * max(1, abs(want).max()))
    assert "tau = M qdd + V + G + F + J^T f_ext" in result.stdout


def test_torques_negative_values_constants_degrees_and_defaults(tmp_path):
    robot = load_quietly("planar_2r")
    result = run("torques", "planar_2r", "--q", "-pi/4,-0.5", "--qd", "-1,2")      # qdd defaults to 0
    assert result.returncode == 0, result.stderr
    np.testing.assert_allclose(_printed_tau(result.stdout, 2),
                               sd.inverse_dynamics(robot, [-np.pi / 4, -0.5], [-1, 2], [0, 0]), rtol=1e-5)
    result = run("torques", "planar_2r", "--q=90,0", "--deg", "-o", tmp_path / "one.csv", script=True)
    assert result.returncode == 0
    np.testing.assert_allclose(_printed_tau(result.stdout, 2), [0, 0], atol=1e-9)   # vertical arm: no torque
    assert (tmp_path / "one.csv").read_text().splitlines()[0] == "tau1,tau2"


TORQUE_MISTAKES = [
    (["--q", "0.1,0.2,0.3"], "--q has 3 values; planar_2r (2 joints) needs 2"),
    (["--q", "0.1,abc"], "--q: value 2 'abc' is not a number (nor a constant such as pi/2)"),
    (["--q", "0.1,"], None),                                     # a trailing comma is forgiven: 1 value
    (["--q", "0,0", "--f-ext", "1,2,3"], "--f-ext has 3 values; the wrench [fx, fy, fz, mx, my, mz] needs 6"),
    (["--q", "0,,1"], "--q: value 2 is empty"),
    ([], "give the joint positions with --q"),
    (["--q", "0,0", "--plot", "x.png"], "--plot needs --trajectory"),
    (["--q", "inf,0"], "--q: value 1 'inf'"),
    (["--q", "0,0", "--qd", "1e999,0"], "--qd: value 1 '1e999'"),
]


def in_process(capsys, *args, cwd=None, monkeypatch=None):
    """``spacedyn ARGS`` through cli.main in this process: (exit code, stdout, stderr)."""
    if cwd is not None:
        monkeypatch.chdir(cwd)
    code = main([str(a) for a in args])
    captured = capsys.readouterr()
    return code, captured.out, captured.err


@pytest.mark.parametrize("args, message", TORQUE_MISTAKES, ids=[" ".join(a) or "nothing" for a, _ in TORQUE_MISTAKES])
def test_torques_user_mistakes(args, message, tmp_path, capsys, monkeypatch):
    code, out, err = in_process(capsys, "torques", "planar_2r", *args, cwd=tmp_path, monkeypatch=monkeypatch)
    assert code == 1
    lines = [line for line in err.splitlines() if not line.startswith("spacedyn: warning:")]
    assert len(lines) == 1 and lines[0].startswith("spacedyn: "), err
    assert (message or "--q has 1 value; planar_2r (2 joints) needs 2") in lines[0]
    assert list(tmp_path.iterdir()) == [] and out == ""


def test_torques_user_mistake_in_a_real_process(tmp_path):
    result = run("torques", "planar_2r", "--q", "0.1,0.2,0.3", "--qd", "-1,x", cwd=tmp_path)
    assert result.returncode == 1
    assert error_line(result) == "spacedyn: --q has 3 values; planar_2r (2 joints) needs 2"
    assert result.stdout == ""


def _trajectory(path: Path, robot, count=25, wrench=True):
    """A rest-to-rest motion written as a CSV file with a t column (and the wrench columns)."""
    n = robot.dof
    t, q, qd, qdd = quintic(np.zeros(n), np.linspace(0.5, -0.5, n), 2.0, count)
    w = np.tile([1.0, -2.0, 3.0, 0.1, 0.2, -0.3], (count, 1))
    header = ["t"] + [f"{stem}{i}" for stem in ("q", "qd", "qdd") for i in range(1, n + 1)] + \
        (["f_x", "f_y", "f_z", "n_x", "n_y", "n_z"] if wrench else [])
    rows = np.column_stack([t, q, qd, qdd] + ([w] if wrench else []))
    with open(path, "w", newline="") as handle:
        writer = csv.writer(handle)
        writer.writerow(header)
        writer.writerows([[repr(float(x)) for x in row] for row in rows])
    return t, q, qd, qdd, (w if wrench else None)


def test_torques_trajectory_to_csv_and_png(tmp_path):
    robot = load_quietly("panda")
    t, q, qd, qdd, w = _trajectory(tmp_path / "motion.csv", robot)
    result = run("torques", "panda", "--trajectory", "motion.csv", "-o", "tau.csv", "--plot", "tau.png", cwd=tmp_path)
    assert result.returncode == 0, result.stderr
    data = np.genfromtxt(tmp_path / "tau.csv", delimiter=",", names=True)
    assert data.dtype.names == ("t",) + tuple(f"tau{i}" for i in range(1, 8))
    tau = np.column_stack([data[f"tau{i}"] for i in range(1, 8)])
    np.testing.assert_allclose(data["t"], t, rtol=1e-11)
    np.testing.assert_allclose(tau, sd.inverse_dynamics(robot, q, qd, qdd, w), rtol=1e-10, atol=1e-10)
    assert (tmp_path / "tau.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["motion.csv", "tau.csv", "tau.png"]


def test_torques_trajectory_to_stdout(tmp_path):
    robot = load_quietly("stanford_arm")
    _, q, qd, qdd, _ = _trajectory(tmp_path / "motion.csv", robot, count=5, wrench=False)
    result = run("torques", "stanford_arm", "--trajectory", tmp_path / "motion.csv")
    assert result.returncode == 0, result.stderr
    rows = list(csv.reader(io.StringIO(result.stdout)))
    assert rows[0] == ["t"] + [f"tau{i}" for i in range(1, 7)]
    np.testing.assert_allclose(np.array(rows[1:], dtype=float)[:, 1:], sd.inverse_dynamics(robot, q, qd, qdd),
                               rtol=1e-10, atol=1e-10)


HEADER = "t,q1,q2,qd1,qd2,qdd1,qdd2"


TRAJECTORY_MISTAKES = [
    ("t,q1,q2,qdx,qd2,qdd1,qdd2\n0,0.1,0.2,0,0,0,0\n", "missing column qd1 (planar_2r has 2 joints"),
    (f"{HEADER}\n0,0.1,0.2,0,0,0,0\n0.5,abc,0,0,0,0,0\n", "m.csv, line 3, column q1: 'abc' is not a number"),
    (f"{HEADER}\n0,0.1,0.2,0,0,0,0\n1,2,3\n", "m.csv, line 3: 3 values for 7 columns"),
    (f"{HEADER}\n0,0.1,nan,0,0,0,0\n", "column q2: 'nan' is not finite"),
    (f"{HEADER},t\n0,0,0,0,0,0,0,0\n", "the column 't' appears twice"),
    (f"{HEADER},f_x\n0,0,0,0,0,0,0,0\n", "the wrench needs all six columns"),
    ("", "the file is empty"),
    (f"{HEADER}\n", "no data rows after the header"),
]


@pytest.mark.parametrize("content, message", TRAJECTORY_MISTAKES, ids=[m for _, m in TRAJECTORY_MISTAKES])
def test_torques_trajectory_mistakes(content, message, tmp_path, capsys, monkeypatch):
    (tmp_path / "m.csv").write_text(content)
    code, out, err = in_process(capsys, "torques", "planar_2r", "--trajectory", "m.csv", "-o", "tau.csv",
                                cwd=tmp_path, monkeypatch=monkeypatch)
    assert code == 1
    lines = [line for line in err.splitlines() if not line.startswith("spacedyn: warning:")]
    assert len(lines) == 1 and message in lines[0], err
    assert not (tmp_path / "tau.csv").exists()


def test_torques_trajectory_missing_file(tmp_path):
    result = run("torques", "planar_2r", "--trajectory", "nothere.csv", cwd=tmp_path)
    assert result.returncode == 1
    assert error_line(result) == "spacedyn: nothere.csv: cannot read the file (No such file or directory)"


def test_torques_trajectory_and_state_together_is_refused(tmp_path):
    result = run("torques", "planar_2r", "--trajectory", "m.csv", "--q", "0,0", cwd=tmp_path)
    assert result.returncode == 1
    assert "give either --trajectory or --q, not both" in error_line(result)


# ------------------------------------------------------------------------------------------------
# derive
# ------------------------------------------------------------------------------------------------

def test_derive_prints_m_v_g():
    result = run("derive", "planar_2r")
    assert result.returncode == 0, result.stderr
    out = result.stdout
    assert "M is symmetric" in out
    for line in ("M[1,1] = L1**2*m1/3 + L1**2*m2 + L1*L2*m2*cos(q2) + L2**2*m2/3",
                 "M[1,2] = L1*L2*m2*cos(q2)/2 + L2**2*m2/3", "M[2,2] = L2**2*m2/3",
                 "V[2] = L1*L2*m2*qd1**2*sin(q2)/2", "G[2] = L2*g*m2*cos(q1 + q2)/2"):
        assert f"\n{line}\n" in out
    assert "M[2,1]" not in out and "V[1] = " in out and "G[1] = " in out
    result = run("derive", "planar_2r", "--latex", "--fold")
    assert result.returncode == 0
    assert re.search(r"^M_\{1,1\} = \\frac\{6 \\cos", result.stdout, flags=re.M)
    assert re.search(r"^G_\{2\} = ", result.stdout, flags=re.M) and "M_{2,1}" not in result.stdout
    assert r"\dot{q}_{1}" in result.stdout and "m_{2}" not in result.stdout and "0." not in result.stdout
    assert "parameters folded in" in result.stdout


def test_derive_size_guard_refuses_and_summarises():
    result = run("derive", "panda")
    assert result.returncode == 1
    assert "panda has 7 joints" in error_line(result) and "--force" in error_line(result)
    result = run("derive", "puma560")
    assert result.returncode == 0
    assert "too large to print" in result.stdout
    assert re.search(r"^V\s+6 x 1\s+\d+\s+V\[\d\]: \d+", result.stdout, flags=re.M)


def test_progress_is_shown_for_long_work(tmp_path):
    """Work longer than SPACEDYN_PROGRESS_DELAY seconds (default 1) says so on stderr; 0 shows every step."""
    result = run("derive", "planar_2r", env={"SPACEDYN_PROGRESS_DELAY": "0"})
    assert result.returncode == 0
    assert "spacedyn: deriving the closed-form model of planar_2r ..." in result.stderr
    assert re.search(r"deriving the closed-form model of planar_2r: done in \d+\.\d s", result.stderr)
    quiet = run("generate", "planar_2r", "--lang", "c", "-o", "out", env={"SPACEDYN_PROGRESS_DELAY": "30"},
                cwd=tmp_path)
    assert quiet.returncode == 0 and "generating" not in quiet.stderr


# ------------------------------------------------------------------------------------------------
# generate
# ------------------------------------------------------------------------------------------------

def test_generate_every_language(tmp_path):
    expected = {"python": ["puma560_dynamics.py"], "c": ["puma560_dynamics.c", "puma560_dynamics.h"],
                "octave": [f"puma560_{k}.m" for k in ("F", "G", "J", "M", "V", "pose", "tau")]}
    for language, files in expected.items():
        result = run("generate", "puma560", "--lang", language, "-o", tmp_path / language,
                     script=language == "c")
        assert result.returncode == 0, result.stderr
        assert sorted(p.name for p in (tmp_path / language).iterdir()) == sorted(files)
        assert "operations after sharing and folding: tau 5" in result.stdout
    assert sorted(p.name for p in tmp_path.iterdir()) == sorted(expected)   # no temporary folders left
    spec = importlib.util.spec_from_file_location("cli_puma", tmp_path / "python" / "puma560_dynamics.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    robot = load_quietly("puma560")
    q = np.linspace(-1, 1, 6)
    np.testing.assert_allclose(module.tau(q, q, q), sd.inverse_dynamics(robot, q, q, q), rtol=1e-12)


def test_generate_the_regressor(tmp_path):
    result = run("generate", "planar_2r", "--lang", "python", "-o", tmp_path, "--regressor")
    assert result.returncode == 0, result.stderr
    spec = importlib.util.spec_from_file_location("cli_2r_y", tmp_path / "planar_2r_dynamics.py")
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    robot = load_quietly("planar_2r")
    q, qd, qdd = np.array([0.3, -0.4]), np.array([0.5, 0.2]), np.array([1.0, -1.5])
    np.testing.assert_allclose(module.Y(q, qd, qdd), sd.regressor(robot, q, qd, qdd), rtol=1e-12, atol=1e-12)


def test_generate_with_parameters(tmp_path):
    result = run("generate", "planar_2r", "--lang", "python", "-o", tmp_path, "--parameters", "m2,L2",
                 "--prefix", "arm")
    assert result.returncode == 0, result.stderr
    assert "parameters kept as inputs: L2, m2" in result.stdout
    text = (tmp_path / "arm_dynamics.py").read_text()
    assert "PARAMETERS = {'L2': 0.48, 'm2': 1.0}" in text


@pytest.mark.parametrize("args, message", [
    (["--lang", "fortran"], "argument --lang: invalid choice: 'fortran'"),
    (["--lang", "c"], "the following arguments are required: -o/--output"),
    (["--lang", "c", "-o", "out", "--parameters", "mass2"], "parameters.mass2: unknown parameter"),
])
def test_generate_mistakes(tmp_path, args, message):
    result = run("generate", "planar_2r", *args, cwd=tmp_path)
    assert result.returncode == 1
    assert message in error_line(result)
    assert list(tmp_path.iterdir()) == []


def test_generate_never_overwrites_foreign_files_or_leaves_partial_output(tmp_path):
    (tmp_path / "src").mkdir()
    (tmp_path / "src" / "planar_2r_dynamics.h").write_text("/* my own header */\n")
    result = run("generate", "planar_2r", "--lang", "c", "-o", "src", cwd=tmp_path)
    assert result.returncode == 1
    assert "src/planar_2r_dynamics.h exists and was not generated by spacedyn" in error_line(result)
    assert [p.name for p in (tmp_path / "src").iterdir()] == ["planar_2r_dynamics.h"]
    assert (tmp_path / "src" / "planar_2r_dynamics.h").read_text() == "/* my own header */\n"
    # A bad robot file: nothing is created at all.
    result = run("generate", BAD / "negative_mass.yaml", "--lang", "c", "-o", "out", cwd=tmp_path)
    assert result.returncode == 1
    assert "joints[" in error_line(result)
    assert sorted(p.name for p in tmp_path.iterdir()) == ["src"]
    # Regenerating over spacedyn's own files is allowed.
    assert run("generate", "planar_2r", "--lang", "c", "-o", "gen", cwd=tmp_path).returncode == 0
    assert run("generate", "planar_2r", "--lang", "c", "-o", "gen", cwd=tmp_path).returncode == 0
