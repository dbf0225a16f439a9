"""What notebooks 05 (validation on the 2R arm), 06 (real arms) and 07 (generated code) claim, computed
through the library and asserted here (the notebooks print it in words; they hold no assert)."""

from __future__ import annotations

import json
import re
import warnings
from pathlib import Path

import numpy as np
import pytest
import sympy as sp

import spacedyn as sd
from spacedyn import trajectory
from spacedyn.analysis import joint_sweep, peak_torques
from spacedyn.designer import fold_payload
from spacedyn.paper import FIG5_CONFIGURATIONS, FIG6_SWEEP_DEG, tool_at_zero
from spacedyn.reference import pinocchio_reference


def load_puma():
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        puma = sd.load_robot("puma560")
    return puma, [str(w.message) for w in said]


def pinocchio_torques(robot, q, qd, qdd):
    reference = pinocchio_reference(robot)
    return np.array([reference.inverse_dynamics(*state) for state in zip(q, qd, qdd)])


def relative(got, want):
    return np.abs(got - want).max() / np.abs(want).max()


# ------------------------------------------------------------------------------------------------
# 05 · Validation on the 2R planar arm
# ------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def arm2r():
    return sd.load_robot("planar_2r")


@pytest.fixture(scope="module")
def moves(arm2r):
    """The Fig. 6 moves of notebook 05: each joint 0 -> 180 deg in 3 s (quintic), the other held at 0."""
    start, end = np.radians(FIG6_SWEEP_DEG)
    out = {}
    for joint in (0, 1):
        q_from, q_to = np.zeros(2), np.zeros(2)
        q_from[joint], q_to[joint] = start, end
        m = trajectory.quintic(q_from, q_to, 3.0, samples=181)
        out[joint] = (m, sd.inverse_dynamics(arm2r, m.q, m.qd, m.qdd))
    return out


@pytest.fixture(scope="module")
def sweeps(arm2r):
    angles = np.radians(np.arange(FIG6_SWEEP_DEG[0], FIG6_SWEEP_DEG[1] + 1))
    rate = {0: [2.0, 0.0], 1: [0.0, 2.0]}
    return angles, rate, {(joint, kind): joint_sweep(arm2r, joint, angles, [0.0, 0.0],
                                                     **({"qd": rate[joint]} if kind == "moving" else {}))
                          for joint in (0, 1) for kind in ("rest", "moving")}


def test_05_the_tool_positions_are_the_planar_formula(arm2r):
    L1, L2 = arm2r.parameters["L1"], arm2r.parameters["L2"]
    for q in FIG5_CONFIGURATIONS.values():
        p = sd.forward_kinematics(arm2r, q)[:3, 3]
        assert np.allclose(p, [L1 * np.cos(q[0]) + L2 * np.cos(q[0] + q[1]),
                               L1 * np.sin(q[0]) + L2 * np.sin(q[0] + q[1]), 0.0], atol=1e-12)
    assert np.allclose(sd.forward_kinematics(arm2r, [0, 0])[:3, 3], [0.98, 0, 0], atol=1e-12)
    assert np.allclose(tool_at_zero(L1, L2), [0.98, 0, 0])


def test_05_both_torques_vanish_halfway_through_the_moves(moves):
    for joint, (m, _) in moves.items():
        assert np.isclose(m.t[90], 1.5) and np.isclose(np.degrees(m.q[90, joint]), 90.0)
        assert np.isclose(m.qd[90, joint], 15 / 8 * np.pi / 3.0) and abs(m.qdd[90, joint]) < 1e-12
    assert np.allclose(moves[0][1][90], 0.0, atol=1e-12) and abs(moves[1][1][90, 1]) < 1e-12


def test_05_the_sweeps_at_rest_and_their_zero_at_90_degrees(arm2r, sweeps):
    angles, _, found = sweeps
    degrees = np.degrees(angles).round()
    at_90 = found[0, "rest"][degrees == 90][0]
    assert np.allclose(at_90, 0.0, atol=1e-12)
    assert (found[0, "rest"][:90, 0] > 0).all() and (found[0, "rest"][91:, 0] < 0).all()
    m1, m2, g, L1 = (arm2r.parameters[k] for k in ("m1", "m2", "g", "L1"))
    elbow = found[1, "rest"][degrees == 90][0]
    assert abs(elbow[1]) < 1e-12 and np.isclose(elbow[0], g * (m1 * L1 / 2 + m2 * L1))


def test_05_the_velocity_terms_are_the_centrifugal_formula(arm2r, sweeps):
    angles, _, found = sweeps
    m2, L1, L2 = (arm2r.parameters[k] for k in ("m2", "L1", "L2"))
    assert np.allclose(found[0, "moving"] - found[0, "rest"], 0.0, atol=1e-12)
    extra = found[1, "moving"] - found[1, "rest"]
    assert np.allclose(extra[:, 0], -m2 * L1 * L2 / 2 * np.sin(angles) * 2.0**2, atol=1e-12)
    assert np.allclose(extra[:, 1], 0.0, atol=1e-12)
    assert np.isclose(np.abs(extra[:, 0]).max(), 0.48) and np.argmax(np.abs(extra[:, 0])) == 90


def test_05_pinocchio_gives_the_same_torques_and_poses(arm2r, moves, sweeps):
    angles, rate, found = sweeps
    reference = pinocchio_reference(arm2r)
    for (joint, kind), tau in found.items():
        q = np.zeros((len(angles), 2))
        q[:, joint] = angles
        qd = np.zeros((len(angles), 2)) + (0.0 if kind == "rest" else np.array(rate[joint]))
        assert relative(tau, pinocchio_torques(arm2r, q, qd, np.zeros_like(q))) < 1e-9
        poses = sd.forward_kinematics(arm2r, q)
        assert max(np.abs(T - reference.forward_kinematics(qk)).max() for T, qk in zip(poses, q)) < 1e-12
    for m, tau in moves.values():
        assert relative(tau, pinocchio_torques(arm2r, m.q, m.qd, m.qdd)) < 1e-9


def test_05_the_zeros_are_exact_on_the_symbolic_model(arm2r):
    model = sd.derive(arm2r)
    q1, q2 = model.q
    assert sp.simplify(model.G.subs({q1: sp.pi / 2, q2: 0})) == sp.zeros(2, 1)
    elbow_up = sp.simplify(model.G.subs({q1: 0, q2: sp.pi / 2}))
    assert elbow_up[1] == 0 and elbow_up[0] != 0


# ------------------------------------------------------------------------------------------------
# 06 · Real arms
# ------------------------------------------------------------------------------------------------

MOTIONS = {
    "puma560": ([0, 0, 0, 0, 0, 0], np.radians([60, -45, 45, 0, 45, 0]), 2.0),
    "panda": (np.radians([0, -45, 0, -135, 0, 90, 45]), np.radians([60, 0, 0, -90, 0, 90, 45]), 2.0),
    "canadarm2": ([0, 0, 0, 0, 0, 0, 0], [0.5, 0.3, -0.6, 1.0, -0.4, 0.3, 0.2], 60.0),
}


@pytest.fixture(scope="module")
def arms():
    return {"puma560": load_puma()[0], "panda": sd.load_robot("panda"), "canadarm2": sd.load_robot("canadarm2")}


@pytest.fixture(scope="module")
def motions():
    return {name: trajectory.quintic(q0, q1, duration, samples=200) for name, (q0, q1, duration) in MOTIONS.items()}


def test_06_the_puma_warning_is_the_triangle_inequality_of_link_1_and_changes_no_torque(motions):
    puma, said = load_puma()
    assert len(said) == 1 and "joint 1" in said[0] and "triangle inequality" in said[0]
    assert "/" not in said[0].split(":", 1)[1]        # no path in what the notebook prints, but the file's name
    spec = sd.robot_to_mapping(puma)
    spec["joints"][0]["inertia"] = {"xx": 0.175, "yy": 0.175, "zz": 0.35, "xy": 0, "xz": 0, "yz": 0}
    with warnings.catch_warnings():
        warnings.simplefilter("error")                # a physical link 1: no warning at all
        physical = sd.load_robot(spec)
    m = motions["puma560"]
    assert np.allclose(sd.inverse_dynamics(physical, m.q, m.qd, m.qdd), sd.inverse_dynamics(puma, m.q, m.qd, m.qdd),
                       atol=1e-12)                    # link 1's Ixx, Iyy never enter a torque


def test_06_the_motions_are_rest_to_rest_and_canadarm2_within_its_rate_limit(motions):
    assert np.abs(motions["canadarm2"].qd).max() < 0.0698
    for m in motions.values():
        assert np.allclose(m.qd[[0, -1]], 0, atol=1e-12) and np.allclose(m.qdd[[0, -1]], 0, atol=1e-12)


def test_06_the_terms_add_up_and_agree_with_pinocchio(arms, motions):
    for name, robot in arms.items():
        m = motions[name]
        tau = sd.inverse_dynamics(robot, m.q, m.qd, m.qdd)
        inertial = np.einsum("kij,kj->ki", sd.mass_matrix(robot, m.q), m.qdd)
        parts = inertial + sd.coriolis_centrifugal(robot, m.q, m.qd) + sd.gravity_torques(robot, m.q)
        assert np.allclose(parts, tau, atol=1e-9)
        assert relative(tau, pinocchio_torques(robot, m.q, m.qd, m.qdd)) < 1e-9


def test_06_the_verdicts(arms, motions):
    report = sd.check_task(arms["panda"], motions["panda"])
    assert report.feasible and report.unchecked == [] and report.worst.joint == 2
    assert sd.check_task(arms["puma560"], motions["puma560"]).unchecked == list(range(1, 7))


def test_06_gravity_torques_scale_with_g(arms, motions):
    puma, q = arms["puma560"], motions["puma560"].q
    earth = sd.gravity_torques(puma, q)
    for preset in ("moon", "mars", "orbit"):
        ratio = sd.GRAVITY_PRESETS[preset] / sd.GRAVITY_PRESETS["earth"]
        assert np.allclose(sd.gravity_torques(puma.with_gravity(preset), q), ratio * earth, atol=1e-12)
    assert np.allclose(peak_torques(earth)[[0, 3, 5]], 0.0, atol=1e-12)   # joints 1, 4 and 6 carry no weight


def test_06_the_payload_against_the_static_wrench_and_pinocchio(arms, motions):
    panda, m = arms["panda"], motions["panda"]
    carrying = panda.with_payload(3.0)
    tau_payload = sd.inverse_dynamics(carrying, m.q, m.qd, m.qdd)
    f_static = np.array([0.0, 0.0, 3.0 * sd.GRAVITY_PRESETS["earth"], 0.0, 0.0, 0.0])
    tau_static = sd.inverse_dynamics(panda, m.q, m.qd, m.qdd, f_ext=f_static)
    assert np.allclose(tau_payload[[0, -1]], tau_static[[0, -1]], atol=1e-9)           # at rest: the same
    assert relative(tau_payload, pinocchio_torques(carrying, m.q, m.qd, m.qdd)) < 1e-9
    ratio = peak_torques(tau_static) / peak_torques(tau_payload)
    assert ratio[0] < 0.6 and ratio[2] < 0.6        # joints 1 and 3: about half the true peak
    assert (ratio[[1, 3]] > 0.95).all()              # joints 2 and 4, which hold the weight
    assert np.allclose(peak_torques(tau_static)[0], peak_torques(sd.inverse_dynamics(panda, m.q, m.qd, m.qdd))[0])
    folded = fold_payload(panda, 3.0)                # the exercises' combined body: the same torques
    assert np.allclose(sd.inverse_dynamics(folded, m.q, m.qd, m.qdd), tau_payload, atol=1e-9)


def test_06_the_heaviest_payload(arms, motions):
    panda, m = arms["panda"], motions["panda"]
    report = sd.check_task(panda.with_payload(3.0), m)
    heaviest = sd.max_payload(panda, m)
    offset = sd.max_payload(panda, m, com=[0, 0, 0.1])
    assert report.feasible and 10.5 < heaviest.mass < 11.5 and offset.mass < heaviest.mass


def test_06_canadarm2_in_orbit(arms, motions):
    canadarm, m = arms["canadarm2"], motions["canadarm2"]
    assert not sd.gravity_torques(canadarm, m.q).any()
    tau = sd.inverse_dynamics(canadarm, m.q, m.qd, m.qdd)
    inertial = np.einsum("kij,kj->ki", sd.mass_matrix(canadarm, m.q), m.qdd)
    assert np.allclose(tau, inertial + sd.coriolis_centrifugal(canadarm, m.q, m.qd), atol=1e-9)
    fast = trajectory.quintic(*MOTIONS["canadarm2"][:2], 30.0, samples=200)
    assert np.allclose(sd.inverse_dynamics(canadarm, fast.q, fast.qd, fast.qdd), 4 * tau, atol=1e-9)
    orbit = sd.gravity_torques(canadarm.with_gravity("orbit"), m.q)
    assert peak_torques(orbit).max() < 1e-3 * peak_torques(tau).max()


# ------------------------------------------------------------------------------------------------
# 07 · Generated code
# ------------------------------------------------------------------------------------------------

def agree(got, want, tol=1e-9):
    scale = max(1.0, float(np.abs(want).max()))
    return got.shape == want.shape and np.allclose(got, want, rtol=tol, atol=tol * scale)


@pytest.fixture(scope="module")
def states07():
    rng = np.random.default_rng(7)
    return (rng.uniform(-np.pi, np.pi, (50, 2)), rng.normal(0.0, 2.0, (50, 2)), rng.normal(0.0, 5.0, (50, 2)),
            rng.normal(0.0, 5.0, (50, 6)))


def test_07_one_python_file_and_the_reading_of_G(arm2r, states07):
    q = states07[0]
    assert list(sd.generate(arm2r, "python").files) == ["planar_2r_dynamics.py"]
    L1, L2, m1, m2, g = (arm2r.parameters[k] for k in ("L1", "L2", "m1", "m2", "g"))
    G = sd.gravity_torques(arm2r, q)
    G2 = m2 * g * L2 / 2 * np.cos(q[:, 0] + q[:, 1])
    assert np.allclose(G[:, 1], G2) and np.allclose(G[:, 0], (m1 / 2 + m2) * g * L1 * np.cos(q[:, 0]) + G2)
    assert sd.generate(arm2r, "octave").operations["G"] == 21


def test_07_the_generated_python_and_c_agree_with_the_library(arm2r, states07):
    q, qd, qdd, f_ext = states07
    gen = sd.generate(arm2r, "python").load_python()
    lib = sd.generate(arm2r, "c").compile_c()
    assert lib.messages == ""
    for functions in (gen, lib):
        assert agree(functions.tau(q, qd, qdd), sd.inverse_dynamics(arm2r, q, qd, qdd))
        assert agree(functions.tau(q, qd, qdd, f_ext), sd.inverse_dynamics(arm2r, q, qd, qdd, f_ext))
        assert agree(functions.M(q), sd.mass_matrix(arm2r, q))
        assert agree(functions.tau(q[0], qd[0], qdd[0]), sd.inverse_dynamics(arm2r, q[0], qd[0], qdd[0]))
    assert agree(gen.V(q, qd), sd.coriolis_centrifugal(arm2r, q, qd))
    assert agree(gen.G(q), sd.gravity_torques(arm2r, q))
    assert agree(gen.F(qd), sd.friction_torques(arm2r, qd))
    assert agree(gen.pose(q), sd.forward_kinematics(arm2r, q))
    assert agree(gen.J(q), sd.jacobian(arm2r, q))


def test_07_m2_kept_as_an_input(arm2r, states07):
    q, qd, qdd, _ = states07
    gen = sd.generate(arm2r, "python", parameters=["m2"]).load_python()
    assert gen.PARAMETERS == {"m2": 1.0}
    for mass in (0.5, 3.0):
        heavy = arm2r.with_parameters(m2=mass)
        assert agree(gen.G(q, params={"m2": mass}), sd.gravity_torques(heavy, q))
        assert agree(gen.tau(q, qd, qdd, params={"m2": mass}), sd.inverse_dynamics(heavy, q, qd, qdd))
        assert agree(gen.M(q, params={"m2": mass}), sd.mass_matrix(heavy, q))
    assert agree(gen.G(q), sd.gravity_torques(arm2r, q))


def test_07_the_code_sizes(arm2r):
    puma = load_puma()[0]
    ops = sd.generate(puma, "python").operations
    closed = sum(sp.count_ops(e) for e in sd.derive(puma, fold=True).V)
    assert closed > 5 * ops["V"]                       # "several times the generated code" already for 6 joints
    panda = sd.load_robot("panda")
    assert sd.generate(panda, "python").operations["tau"] < 1000     # "under a thousand operations"
    rng = np.random.default_rng(8)
    qp = rng.uniform(-np.pi, np.pi, (20, 7))
    qdp, qddp = rng.normal(0.0, 1.0, (2, 20, 7))
    gen = sd.generate(panda, "python").load_python()
    assert agree(gen.tau(qp, qdp, qddp), sd.inverse_dynamics(panda, qp, qdp, qddp))
    assert agree(gen.M(qp), sd.mass_matrix(panda, qp)) and agree(gen.G(qp), sd.gravity_torques(panda, qp))


def test_07_the_exercise_payload_kept_as_an_input(arm2r, states07):
    from spacedyn.exercises.nb07 import payload_arm

    q, qd, qdd, _ = states07
    arm_p = payload_arm()
    gen = sd.generate(arm_p, "python", parameters=["m_p"]).load_python()
    for mass in (0.5, 1.5, 4.0):
        carrying = arm_p.with_parameters(m_p=mass)
        assert agree(gen.G(q, params={"m_p": mass}), sd.gravity_torques(carrying, q))
        assert agree(gen.tau(q, qd, qdd, params={"m_p": mass}), sd.inverse_dynamics(carrying, q, qd, qdd))
        assert agree(sd.inverse_dynamics(arm2r.with_payload(mass), q, qd, qdd), sd.inverse_dynamics(carrying, q, qd, qdd))
    assert agree(gen.G(q), sd.gravity_torques(arm_p, q))
    q_ex = np.radians([30.0, 45.0])
    rod = sd.gravity_torques(arm2r.with_parameters(m2=2.5), q_ex)
    assert np.isclose(rod[1] / sd.gravity_torques(arm_p, q_ex)[1], 0.625)      # the shortcut is 37.5 % low
    model = sd.derive(arm_p)
    m_p = model.robot.symbols["m_p"]
    assert m_p in model.G.free_symbols and sp.diff(model.G, m_p, 2) == sp.zeros(2, 1)   # affine in m_p


# ------------------------------------------------------------------------------------------------
# The course's rules for these three notebooks (issue 21)
# ------------------------------------------------------------------------------------------------

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"
COURSE = {  # notebook: (minutes, the notebooks it needs first, the next notebook)
    "05_validation_2r": (40, ["04_mass_coriolis_gravity"], "06_real_arms"),
    "06_real_arms": (40, ["05_validation_2r"], "07_generated_code"),
    "07_generated_code": (35, ["04_mass_coriolis_gravity"], "08_design_your_arm"),
}


@pytest.mark.parametrize("name", sorted(COURSE))
def test_the_notebook_follows_the_course_rules(name):
    cells = json.loads((NOTEBOOKS / f"{name}.ipynb").read_text(encoding="utf-8"))["cells"]
    code = "\n".join("".join(c["source"]) for c in cells if c["cell_type"] == "code")
    text = ["".join(c["source"]) for c in cells if c["cell_type"] == "markdown"]
    minutes, needs, following = COURSE[name]
    assert f"**Time:** about {minutes} minutes, exercises included" in text[0]
    assert "**Needs first:**" in text[0] and all(f"]({n}.ipynb)" in text[0] for n in needs)
    assert re.search(rf"\*\*Next:\*\* \[\d\d · [^]]+\]\({following}\.ipynb\)", text[-1])
    assert (NOTEBOOKS / f"{following}.ipynb").is_file()
    assert not re.search(r"\bassert\b", code), "an assert in a notebook: move it to the tests"
    assert not re.search(r"\.(_[A-Za-z]\w*|chain\(\))", code), "a private or internal attribute"
    assert not re.search(r"""(filterwarnings|simplefilter)\(\s*["']ignore""", code), "a suppressed warning"
    assert not re.search(r"\b(ctypes|subprocess|tempfile|importlib|hashlib)\b", code), "plumbing on the page"
    assert not any("<details>" in t for t in text), "a solution on the page: it belongs to the registry"
    checks = re.findall(r'check_exercise\("(\d\d\.\d)", answer\)', code)
    assert checks and all(key.startswith(name[:2]) for key in checks)
    assert code.count("answer = None") == len(checks)
    assert cells[-2]["cell_type"] == "code" and "check_exercise" in "".join(cells[-2]["source"])
