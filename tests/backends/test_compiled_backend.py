"""The compiled backend (spacedyn.compiled): Pinocchio's cross-checks on it, the Python tape's results, its cache.

* The existing cross-checks against Pinocchio (``test_against_pinocchio.py``, ``test_floating.py``) run
  again on the compiled backend for a few robots (every function compiled at its first call).
* The two backends agree to 1e-12 on every function, one state and batches, fixed and floating.
* No compiler (``CC`` a missing program, a compiler that fails, ``SPACEDYN_BACKEND=python``): the same
  results through the Python tape, and :func:`spacedyn.backend_info` says why.
* The cache: a new spacedyn version compiles anew; two processes compiling at once both succeed and
  agree; a corrupt cached module is rebuilt. Every test uses the session's temporary cache
  (``tests/conftest.py`` sets ``SPACEDYN_CACHE_DIR``) or its own ``tmp_path``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
import zlib
from pathlib import Path

import numpy as np
import pytest
import sympy as sp
from numeric import test_against_pinocchio as fixed_checks
from numeric import test_floating as floating_checks

import spacedyn as sd
from spacedyn import floating as fl
from spacedyn.backends import compiled as cb
from spacedyn.backends.dispatch import kernel_spec
from spacedyn.core import version
from spacedyn.numeric import fixed as dy

ROOT = Path(__file__).resolve().parents[2]
AGREE = 1e-12


def agree(a, b, what):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    assert a.shape == b.shape, what
    np.testing.assert_allclose(a, b, rtol=AGREE, atol=AGREE * max(1.0, float(np.linalg.norm(b))), err_msg=what)


# --------------------------------------------------------------------------------------------
# Pinocchio's cross-checks on the compiled backend
# --------------------------------------------------------------------------------------------

FIXED_CASES = ["panda", "puma560", "random-n1-s0", "random-n5-s2", "payload-random-n3-s1"]
FIXED_CHECKS = ("test_inverse_dynamics", "test_inverse_dynamics_with_wrench", "test_mass_matrix",
                "test_coriolis_centrifugal", "test_gravity_torques", "test_forward_dynamics", "test_batch")
FLOATING_CASES = [floating_checks.SPACECRAFT, "random-n3-s1"]
FLOATING_CHECKS = ("test_mass_matrix_and_nonlinear_effects", "test_inverse_dynamics", "test_forward_dynamics",
                   "test_prescribed_joint_motion_and_its_reaction_wrench", "test_momentum_com_energy_and_tool_pose",
                   "test_batches_equal_one_state_at_a_time_and_pinocchio")


@pytest.mark.parametrize("name", FIXED_CASES)
def test_fixed_base_cross_checks_on_the_compiled_backend(compiled, name):
    robot, ref = fixed_checks.build_case.__wrapped__(name)     # a robot of its own: compiled here only
    for check in FIXED_CHECKS:
        getattr(fixed_checks, check)((name, robot, ref))
    functions = cb.backend_info(robot)["functions"]
    assert set(functions) == {"tau", "tau_f", "M", "V", "G", "fd", "fd_f"}
    assert set(functions.values()) == {"compiled"}


@pytest.mark.parametrize("name", FLOATING_CASES)
def test_free_floating_cross_checks_on_the_compiled_backend(compiled, name):
    robot, ref = floating_checks.build_case.__wrapped__(name)
    for check in FLOATING_CHECKS:
        getattr(floating_checks, check)((name, robot, ref))
    functions = cb.backend_info(robot)["functions"]
    assert {"fl_id", "fl_id_f", "fl_bias", "fl_H", "fl_fd", "fl_fd_w", "fl_fd_wf"} <= set(functions)
    assert set(functions.values()) == {"compiled"}


# --------------------------------------------------------------------------------------------
# The two backends agree
# --------------------------------------------------------------------------------------------

def _fixed_results(robot, rng):
    n = robot.dof
    out = {}
    for count in (None, 16):
        shape = (n,) if count is None else (count, n)
        q, qd, qdd, tau = (rng.uniform(-2, 2, shape) for _ in range(4))
        f_ext = rng.uniform(-10, 10, (6,) if count is None else (count, 6))
        tag = "one" if count is None else "batch"
        out[f"tau {tag}"] = sd.inverse_dynamics(robot, q, qd, qdd)
        out[f"tau f_ext {tag}"] = sd.inverse_dynamics(robot, q, qd, qdd, f_ext)
        out[f"M {tag}"] = sd.mass_matrix(robot, q)
        out[f"V {tag}"] = sd.coriolis_centrifugal(robot, q, qd)
        out[f"G {tag}"] = sd.gravity_torques(robot, q)
        out[f"FD {tag}"] = sd.forward_dynamics(robot, q, qd, tau)
        out[f"FD f_ext {tag}"] = sd.forward_dynamics(robot, q, qd, tau, f_ext)
        out[f"Y {tag}"] = sd.regressor(robot, q, qd, qdd)
        out[f"Y friction payload {tag}"] = sd.regressor(robot, q, qd, qdd, friction=True, payload=True)
    return out


def _floating_results(robot, rng):
    out = {}
    for count in (None, 8):
        s = floating_checks.random_state(robot, rng, count)
        motion = [s[k] for k in ("pose", "q", "twist", "qd", "twist_dot", "qdd")]
        tag = "one" if count is None else "batch"
        out[f"ID {tag}"] = fl.floating_inverse_dynamics(robot, *motion)
        out[f"ID f_ext {tag}"] = fl.floating_inverse_dynamics(robot, *motion, f_ext=s["f_ext"])
        out[f"c {tag}"] = fl.floating_nonlinear_effects(robot, *motion[:4])
        out[f"H {tag}"] = fl.floating_mass_matrix(robot, s["pose"], s["q"])
        out[f"FD {tag}"] = fl.floating_forward_dynamics(robot, *motion[:4], s["tau"])
        out[f"FD w f_ext {tag}"] = fl.floating_forward_dynamics(robot, *motion[:4], s["tau"], s["base_wrench"],
                                                                s["f_ext"])
    return out


@pytest.mark.parametrize("name, results", [("panda", _fixed_results), (floating_checks.SPACECRAFT, _floating_results)])
def test_both_backends_agree_to_1e_12(compiled, name, results):
    robot = sd.load_robot(name)
    ours = results(robot, np.random.default_rng(5))
    assert set(cb.backend_info(robot)["functions"].values()) == {"compiled"}
    cb.set_backend("python")
    assert cb.backend_info()["backend"] == "python"
    tape = results(robot, np.random.default_rng(5))       # the same robot object: its kernels are not used
    for what in ours:
        agree(ours[what], tape[what], f"{name} {what}: compiled vs Python tape")


def test_inputs_that_are_not_plain_float64_arrays_and_the_errors(compiled):
    robot = fixed_checks.build_case.__wrapped__("random-n3-s0")[0]
    rng = np.random.default_rng(0)
    Q, QD, QDD = rng.uniform(-1, 1, (3, 4, 3))
    batch = sd.inverse_dynamics(robot, Q, QD, QDD)
    agree(sd.inverse_dynamics(robot, Q.tolist(), QD[0], QDD[0].tolist())[0],
          sd.inverse_dynamics(robot, Q[0], QD[0], QDD[0]), "lists and broadcasting")
    agree(sd.inverse_dynamics(robot, Q[:, ::-1][:, ::-1], QD, np.asfortranarray(QDD)), batch,
          "a non-contiguous view")
    agree(sd.inverse_dynamics(robot, np.zeros(3, dtype=int), [0, 0, 0], np.zeros(3)),
          sd.inverse_dynamics(robot, np.zeros(3), np.zeros(3), np.zeros(3)), "integers")
    assert sd.inverse_dynamics(robot, Q[:1], QD[0], QDD[0]).shape == (1, 3)
    assert sd.inverse_dynamics(robot, Q[0], QD[:1], QDD[0]).shape == (1, 3)
    bad = Q.copy()
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match="q holds non-finite values"):
        sd.inverse_dynamics(robot, bad, QD, QDD)
    with pytest.raises(ValueError, match="qdd holds non-finite values"):
        sd.inverse_dynamics(robot, Q[0], QD[0], np.array([0.0, np.inf, 0.0]))
    with pytest.raises(ValueError, match="shape"):
        sd.mass_matrix(robot, np.zeros(4))
    with pytest.raises(ValueError, match="shape"):
        sd.mass_matrix(robot, np.zeros((2, 2, 3)))
    x = sp.Symbol("x")                                   # sympy input: still the symbolic result
    assert isinstance(sd.inverse_dynamics(robot, [x, 0, 0], [0, 0, 0], [0, 0, 0]), sp.MatrixBase)
    spacecraft = sd.load_robot(floating_checks.SPACECRAFT)
    with pytest.raises(ValueError, match="quaternion is zero"):
        fl.floating_mass_matrix(spacecraft, np.zeros(7), np.zeros(7))
    with pytest.raises(ValueError, match="an orientation quaternion is zero"):
        fl.floating_mass_matrix(spacecraft, np.array([[0, 0, 0, 0, 0, 0, 1.0], np.zeros(7)]), np.zeros((2, 7)))
    with pytest.raises(ValueError, match="fixed base"):
        fl.floating_mass_matrix(robot, [0, 0, 0, 0, 0, 0, 1], np.zeros(3))


def test_simulations_on_both_backends_agree_to_the_integrator_tolerance(compiled):
    spacecraft = sd.load_robot(floating_checks.SPACECRAFT)
    arm = sd.load_robot("panda")

    def runs():
        floating = fl.simulate_floating(spacecraft, (0, 2), q0=np.zeros(7),
                                        torques=lambda t, q, qd: 50 * np.sin(t) * np.ones(7))
        fixed = sd.simulate(arm, (0, 0.5), np.full(7, 0.3), torques=np.ones(7))
        return floating, fixed

    floating, fixed = runs()
    assert cb.backend_info(spacecraft)["functions"]["fl_rate"] == "compiled"
    assert cb.backend_info(arm)["functions"]["fd"] == "compiled"
    cb.set_backend("python")
    floating_py, fixed_py = runs()
    for what in ("pose", "q", "qd", "twist"):
        agree_to = 1e-8 * max(1.0, float(np.abs(getattr(floating_py, what)).max()))
        assert np.abs(getattr(floating, what)[-1] - getattr(floating_py, what)[-1]).max() < agree_to, what
    assert np.abs(fixed.q[-1] - fixed_py.q[-1]).max() < 1e-7


# --------------------------------------------------------------------------------------------
# Without a compiler: the Python tape, and the reason
# --------------------------------------------------------------------------------------------

@pytest.mark.parametrize("setting", ["missing", "failing", "python"])
def test_without_a_compiler_the_fallback_gives_the_same_results(compiled, monkeypatch, setting):
    expected = _fixed_results(sd.load_robot("panda"), np.random.default_rng(3))
    if setting == "missing":
        monkeypatch.setenv("CC", "/nonexistent/bin/cc")
    elif setting == "failing":
        monkeypatch.setenv("CC", "false")           # runs, and fails every compile
    else:
        monkeypatch.setenv("SPACEDYN_BACKEND", "python")
    cb.set_backend(None)
    robot = sd.load_robot("panda")
    results = _fixed_results(robot, np.random.default_rng(3))
    info = cb.backend_info(robot)
    assert info["backend"] == "python"
    assert {"missing": "CC=", "failing": "compiler failed", "python": "SPACEDYN_BACKEND=python"}[setting] \
        in info["reason"]
    assert set(info["functions"].values()) == {"python"}
    for what in expected:
        agree(results[what], expected[what], f"{what}: fallback ({setting}) vs compiled")


def test_compiled_required_but_unavailable_is_an_error(monkeypatch):
    monkeypatch.setenv("SPACEDYN_BACKEND", "compiled")
    monkeypatch.setenv("CC", "/nonexistent/bin/cc")
    cb.set_backend(None)
    try:
        with pytest.raises(RuntimeError, match="SPACEDYN_BACKEND=compiled"):
            sd.backend_info()
    finally:
        monkeypatch.delenv("SPACEDYN_BACKEND")
        monkeypatch.delenv("CC")
        cb.set_backend(None)


# --------------------------------------------------------------------------------------------
# The cache
# --------------------------------------------------------------------------------------------

def _unique_mapping(tag):
    """A small random arm with its own numbers (a cold cache), different for each ``tag``."""
    seed = zlib.crc32(tag.encode())
    mapping = fixed_checks.random_mapping(seed % 10_000, 3, tool=True)
    mapping["joints"][0]["com"][0] = 0.1 + (seed % 997) / 10_000
    mapping["gravity"] = [0.5, -1.0, -9.0]
    mapping["name"] = f"cache test {tag}"
    return mapping


def _unique_robot(tag):
    return sd.load_robot(_unique_mapping(tag))


def _modules(folder):
    return sorted(p.name for p in Path(folder).glob("_spacedyn_*"))


def test_a_new_version_compiles_anew_and_the_old_module_stays(compiled, monkeypatch, tmp_path):
    monkeypatch.setenv("SPACEDYN_CACHE_DIR", str(tmp_path))
    q = np.full(3, 0.4)
    first = sd.gravity_torques(_unique_robot("version"), q)
    before = _modules(tmp_path)
    assert len(before) == 1
    again = _unique_robot("version")          # same robot, same version: the cached module is loaded
    agree(sd.gravity_torques(again, q), first, "cached")
    assert _modules(tmp_path) == before
    monkeypatch.setattr(version, "__version__", sd.__version__ + ".post1")
    upgraded = _unique_robot("version")
    agree(sd.gravity_torques(upgraded, q), first, "after the upgrade")
    assert cb.backend_info(upgraded)["functions"]["G"] == "compiled"
    after = _modules(tmp_path)
    assert len(after) == 2 and set(before) < set(after)


_WORKER = r"""
import json, sys, numpy as np
import spacedyn as sd
robot = sd.load_robot(json.loads(sys.argv[1]))
q = np.linspace(-1, 1, robot.dof)
tau = sd.inverse_dynamics(robot, q, q, q)
M = sd.mass_matrix(robot, np.stack([q, -q]))
print(json.dumps(dict(tau=tau.tolist(), M=M.tolist(), functions=sd.backend_info(robot)["functions"])))
"""


def test_two_processes_compiling_at_once_both_succeed_and_agree(tmp_path):
    env = dict(os.environ, SPACEDYN_CACHE_DIR=str(tmp_path), SPACEDYN_COMPILE_AFTER="0",
               PYTHONPATH=os.pathsep.join([str(ROOT), os.environ.get("PYTHONPATH", "")]))
    env.pop("SPACEDYN_BACKEND", None)
    env.pop("CC", None)
    mapping = json.dumps(_unique_mapping("two processes"))
    procs = [subprocess.Popen([sys.executable, "-c", _WORKER, mapping], env=env, stdout=subprocess.PIPE,
                              stderr=subprocess.PIPE, text=True) for _ in range(2)]
    outs = [p.communicate(timeout=300) for p in procs]
    for p, (out, err) in zip(procs, outs):
        assert p.returncode == 0, err
    results = [json.loads(out.strip().splitlines()[-1]) for out, _ in outs]
    assert results[0] == results[1]
    assert set(results[0]["functions"].values()) == {"compiled"}
    assert len(_modules(tmp_path)) == 2                     # tau and M, each once; no temporary left
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


@pytest.mark.parametrize("damage", ["garbage", "truncated", "another module"])
def test_a_corrupt_cached_module_is_rebuilt(compiled, monkeypatch, tmp_path, damage):
    monkeypatch.setenv("SPACEDYN_CACHE_DIR", str(tmp_path))
    donor = _unique_robot(f"donor {damage}")
    sd.gravity_torques(donor, np.zeros(3))
    donor_file = tmp_path / _modules(tmp_path)[0]
    robot = _unique_robot(f"corrupt {damage}")
    path = cb.cached_path(kernel_spec(robot, dy.KERNELS["G"]))
    content = {"garbage": b"\x7fELF not really" * 100, "truncated": donor_file.read_bytes()[:2000],
               "another module": donor_file.read_bytes()}[damage]
    path.write_bytes(content)
    q = np.array([0.3, -0.2, 0.1])
    result = sd.gravity_torques(robot, q)
    assert cb.backend_info(robot)["functions"]["G"] == "compiled"
    assert path.read_bytes() != content
    cb.set_backend("python")
    agree(result, sd.gravity_torques(robot, q), "rebuilt module vs Python tape")


def test_a_kernel_that_pays_is_compiled_in_the_background_while_the_caller_goes_on(monkeypatch):
    """Past SPACEDYN_COMPILE_AFTER seconds on the Python tape, a kernel is compiled in a thread: no call
    waits for the compiler, and once it is ready the calls run on it with the same results."""
    import threading
    import time

    monkeypatch.setenv("SPACEDYN_COMPILE_AFTER", "1e-9")
    monkeypatch.delenv("SPACEDYN_BACKEND", raising=False)
    cb.set_backend(None)
    robot = sd.load_robot("planar_2r").with_parameters(L1=0.515)  # a robot of its own: never compiled before
    q, qd, qdd = np.array([0.3, -0.2]), np.array([0.5, 0.1]), np.array([1.0, -2.0])
    expected = sd.inverse_dynamics(robot, q, qd, qdd)  # on the tape: it pays from now on
    start = time.perf_counter()
    got = sd.inverse_dynamics(robot, q, qd, qdd)       # starts the compile, answers from the tape
    answered = time.perf_counter() - start
    agree(got, expected, "tau while compiling")
    assert any(t.name == "spacedyn-compile" for t in threading.enumerate()) or \
        cb.backend_info(robot)["functions"]["tau"] == "compiled"
    deadline = time.monotonic() + 120
    while cb.backend_info(robot)["functions"]["tau"] != "compiled" and time.monotonic() < deadline:
        sd.inverse_dynamics(robot, q, qd, qdd)
        time.sleep(0.01)
    assert cb.backend_info(robot)["functions"]["tau"] == "compiled"
    agree(sd.inverse_dynamics(robot, q, qd, qdd), expected, "tau compiled")
    assert answered < 0.1, f"a call waited {answered:.2f} s for the compiler"
    cb.set_backend(None)


# --------------------------------------------------------------------------------------------
# A cache that cannot be trusted, a planted module
# --------------------------------------------------------------------------------------------

def _plant(robot, other, seal):
    """The module of ``other``'s gravity torques, planted under ``robot``'s cached name and key, sealed by
    ``seal(bytes) -> trailer``: what someone who can write the cache but holds no key can make."""
    chain = cb.toolchain()
    spec = kernel_spec(robot, dy.KERNELS["G"])
    path = cb.cached_path(spec)
    key = cb._key(cb.c_source(spec), chain)
    assert cb._build(cb.c_source(kernel_spec(other, dy.KERNELS["G"])), key, chain) is not None
    size = len(cb._TRAILER) + 32
    body = path.read_bytes()[:-size]
    path.write_bytes(body + seal(body))
    return path


@pytest.mark.parametrize("forgery", ["plain sha256", "another key"])
def test_a_planted_module_without_this_users_key_is_never_loaded(compiled, monkeypatch, tmp_path, forgery):
    import hashlib
    import hmac

    monkeypatch.setenv("SPACEDYN_CACHE_DIR", str(tmp_path))
    robot, other = _unique_robot(f"victim {forgery}"), _unique_robot(f"planted {forgery}")
    seal = {"plain sha256": lambda body: b"SPACEDYN-SHA256:" + hashlib.sha256(body).digest(),
            "another key": lambda body: cb._TRAILER + hmac.new(os.urandom(32), body, hashlib.sha256).digest()}[forgery]
    path = _plant(robot, other, seal)
    planted = path.read_bytes()
    q = np.array([0.3, -0.2, 0.1])
    result = sd.gravity_torques(robot, q)
    assert path.read_bytes() != planted                      # rebuilt, sealed with this user's key
    cb.set_backend("python")
    agree(result, sd.gravity_torques(robot, q), "the robot's own torques, not the planted module's")
    assert not np.allclose(sd.gravity_torques(other, q), result)


def test_the_sealing_key_lives_outside_the_cache_and_only_its_owner_can_read_it(compiled, monkeypatch, tmp_path):
    import stat

    monkeypatch.setenv("SPACEDYN_CACHE_DIR", str(tmp_path / "cache"))
    monkeypatch.setenv("XDG_CONFIG_HOME", str(tmp_path / "config"))
    sd.gravity_torques(_unique_robot("key"), np.zeros(3))
    key = cb.key_path()
    assert key == tmp_path / "config" / "spacedyn" / "cache-key"
    assert len(key.read_bytes()) == 32 and not list((tmp_path / "cache").rglob("*key*"))
    assert stat.S_IMODE(key.stat().st_mode) == 0o600 and stat.S_IMODE(key.parent.stat().st_mode) == 0o700
    key.chmod(0o644)
    with pytest.warns(RuntimeWarning, match=r"the cache key .*cache-key is readable or writable by others \(mode 0644\)"):
        robot = _unique_robot("key readable")
        sd.gravity_torques(robot, np.zeros(3))
    assert cb.backend_info(robot)["functions"]["G"] == "python"
    assert "mode 0644" in cb.backend_info()["reason"] and cb.backend_info()["backend"] == "python"


def _warnings_of(call):
    import warnings

    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always")
        value = call()
    return value, [str(w.message) for w in caught if issubclass(w.category, RuntimeWarning)]


@pytest.mark.parametrize("danger", ["mode 0777", "another owner", "a regular file"])
def test_a_cache_others_can_write_is_not_used_and_says_why_once(compiled, monkeypatch, tmp_path, danger):
    folder = tmp_path / "cache"
    monkeypatch.setenv("SPACEDYN_CACHE_DIR", str(folder))
    q = np.array([0.3, -0.2, 0.1])
    tag = f"untrusted {danger}"
    sd.gravity_torques(_unique_robot(tag), q)                # compiled and cached while the folder was fine
    assert len(_modules(folder)) == 1
    if danger == "mode 0777":
        folder.chmod(0o777)
        why = r"is writable by others \(mode 0777\)"
    elif danger == "another owner":
        if os.getuid() == 0:
            os.chown(folder, 54321, -1)
        else:
            real = os.getuid()
            monkeypatch.setattr(os, "getuid", lambda: real + 1)
        why = r"belongs to another user"
    else:
        shutil_rm = __import__("shutil").rmtree
        shutil_rm(folder)
        folder.write_text("not a folder")
        why = r"is not a directory"
    robots = [_unique_robot(tag + " after"), _unique_robot(tag + " second")]
    results, messages = _warnings_of(lambda: [sd.gravity_torques(r, q) for r in robots])
    assert len(messages) == 1, messages
    assert str(folder) in messages[0]
    import re
    assert re.search(why, messages[0]), messages[0]
    assert "the Python tape is used" in messages[0]
    assert [cb.backend_info(r)["functions"]["G"] for r in robots] == ["python", "python"]
    info = cb.backend_info()
    assert info["backend"] == "python" and re.search(why, info["reason"])
    if danger == "a regular file":
        assert folder.read_text() == "not a folder"
    else:
        assert len(_modules(folder)) == 1                   # nothing written there either
    cb.set_backend("python")
    agree(results[0], sd.gravity_torques(robots[0], q), "the Python tape")
    monkeypatch.setenv("SPACEDYN_BACKEND", "compiled")
    cb.set_backend(None)
    with pytest.raises(RuntimeError, match=why):
        sd.gravity_torques(_unique_robot(tag + " required"), q)
