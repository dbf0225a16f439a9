"""Free-floating space arms (spacedyn.floating): against Pinocchio's free flyer, physics and limits.

* Against Pinocchio with a ``JointModelFreeFlyer`` root built from the same file
  (``tests/pinocchio_floating.py``, conventions converted there): the full mass matrix, the
  nonlinear effects, inverse and forward dynamics (with end-effector and base wrenches), the
  transmitted (reaction) wrench, momenta, centre of mass, kinetic energy and tool pose, to 1e-9
  relative, on the Canadarm2 mounted on a spacecraft and on random chains, one state and batches.
* Simulation with no external wrench (``solve_ivp``, tight tolerances): linear and angular
  momentum conserved to 1e-9 relative over 10 s (checked with Pinocchio's centroidal momentum
  too), kinetic energy equal to the work of the joint torques; for applied torques and for a
  prescribed joint motion.
* The generalized Jacobian against finite differences of the simulated end-effector motion.
* Limits: with a spacecraft a million times heavier than the arm, the free-floating results
  (generalized inertia, torques, Jacobian, a simulated motion) tend to the fixed-base ones.
"""

from __future__ import annotations

import functools
import math
import warnings

import numpy as np
import pytest
import sympy as sp
from scipy.integrate import solve_ivp
from scipy.spatial.transform import Rotation
from support import pinocchio_floating as pf
from support.robots import load_quietly, random_payload

import spacedyn as sd
from spacedyn import floating as fl
from spacedyn.numeric import floating as floating_impl

RTOL = 1e-9
SPACECRAFT = "canadarm2_on_spacecraft"
RANDOM_CASES = [f"random-n{n}-s{s}" for n in (1, 2, 3, 6, 7, 12) for s in (0, 1)]
# With a payload fixed to the tool frame (a box at a random pose in {T}), as Pinocchio's appended body
PAYLOAD_CASES = [f"payload-{SPACECRAFT}", "payload-random-n6-s0", "payload-random-n3-s1"]
CASES = [SPACECRAFT] + RANDOM_CASES + PAYLOAD_CASES


def assert_close(ours, ref, what="", rtol=RTOL):
    ours, ref = np.asarray(ours, dtype=float), np.asarray(ref, dtype=float)
    assert ours.shape == ref.shape, f"{what}: shape {ours.shape}, reference {ref.shape}"
    np.testing.assert_allclose(ours, ref, rtol=rtol, atol=rtol * max(1.0, float(np.linalg.norm(ref))),
                               err_msg=what)


def relative(ours, ref):
    ours, ref = np.asarray(ours, dtype=float), np.asarray(ref, dtype=float)
    return float(np.linalg.norm(ours - ref) / np.linalg.norm(ref))


# --------------------------------------------------------------------------------------------
# Robots
# --------------------------------------------------------------------------------------------

def random_rotation(rng):
    return Rotation.random(random_state=rng).as_matrix()


def random_inertia(rng, mass, spread=(0.0005, 0.05)):
    """R diag(b + c, a + c, a + b) R^T from second moments a, b, c >= 0: a physically valid tensor."""
    a, b, c = mass * rng.uniform(*spread, size=3)
    rot = random_rotation(rng)
    tensor = rot @ np.diag([b + c, a + c, a + b]) @ rot.T
    return (tensor + tensor.T) / 2


def inertia_fields(tensor, scale=""):
    keys = {"xx": (0, 0), "yy": (1, 1), "zz": (2, 2), "xy": (0, 1), "xz": (0, 2), "yz": (1, 2)}
    return {k: (f"{scale}*({float(tensor[r, c])!r})" if scale else float(tensor[r, c])) for k, (r, c) in keys.items()}


def random_floating_mapping(seed, n, tool=None):
    """A random n-joint chain on a random spacecraft (mass parameter ``mb``), zero gravity."""
    rng = np.random.default_rng([seed, n, 61])
    joints = []
    for _ in range(n):
        mass = float(rng.uniform(0.5, 8.0))
        angle = lambda: (str(rng.choice(["0", "pi/2", "-pi/2", "pi"])) if rng.random() < 0.3  # noqa: E731
                         else float(rng.uniform(-math.pi, math.pi)))
        joints.append({
            "type": "revolute" if rng.random() < 0.7 else "prismatic",
            "a": float(rng.uniform(-0.6, 0.6)), "alpha": angle(), "d": float(rng.uniform(-0.6, 0.6)),
            "theta": angle(), "mass": mass, "com": [float(c) for c in rng.uniform(-0.3, 0.3, 3)],
            "inertia": inertia_fields(random_inertia(rng, mass)),
        })
    base_mass = float(rng.uniform(20.0, 300.0))
    base_inertia = random_inertia(rng, 1.0, (0.05, 0.5))  # per kg of base: scales with mb
    mapping = {
        "name": f"floating_random_{n}_{seed}", "gravity": "zero", "parameters": {"mb": base_mass},
        "joints": joints,
        "base": {"type": "free_floating", "mass": "mb", "com": [float(c) for c in rng.uniform(-0.2, 0.2, 3)],
                 "inertia": inertia_fields(base_inertia, "mb"),
                 "mount": {"xyz": [float(c) for c in rng.uniform(-0.6, 0.6, 3)],
                           "rpy": [float(c) for c in rng.uniform(-math.pi, math.pi, 3)]}},
    }
    if tool is None:
        tool = rng.random() < 0.5
    if tool:
        mapping["tool"] = {"a": float(rng.uniform(-0.3, 0.3)), "alpha": angle(), "d": float(rng.uniform(-0.3, 0.3))}
    return mapping


@functools.lru_cache(maxsize=None)
def build_case(case):
    if case.startswith("payload-"):
        bare, _ = build_case(case.removeprefix("payload-"))
        robot = random_payload(bare, np.random.default_rng([sum(map(ord, case)), 7]))
        return robot, pf.build_floating(robot)
    if case.startswith("random-"):
        _, n, s = case.split("-")
        with warnings.catch_warnings():
            warnings.simplefilter("error", sd.RobotFileWarning)
            robot = sd.load_robot(random_floating_mapping(int(s[1:]), int(n[1:]), tool=s == "s0"))
    else:
        robot = sd.load_robot(case)
    return robot, pf.build_floating(robot)


@pytest.fixture(params=CASES)
def case(request):
    robot, ref = build_case(request.param)
    return request.param, robot, ref


def random_state(robot, rng, count=None):
    """pose, q, twist, qd, twist_dot, qdd, f_ext, tau, base_wrench for one state or a batch."""
    n = robot.dof
    lead = () if count is None else (count,)
    revolute = np.array([link.joint == "revolute" for link in robot.links])
    pose = np.concatenate([rng.normal(0, 2.0, lead + (3,)), rng.normal(size=lead + (4,))], axis=-1)
    q = np.where(revolute, rng.uniform(-math.pi, math.pi, lead + (n,)), rng.uniform(-0.5, 0.5, lead + (n,)))
    return dict(pose=pose, q=q, twist=rng.uniform(-1, 1, lead + (6,)), qd=rng.uniform(-2, 2, lead + (n,)),
                twist_dot=rng.uniform(-3, 3, lead + (6,)), qdd=rng.uniform(-5, 5, lead + (n,)),
                f_ext=rng.uniform(-10, 10, lead + (6,)), tau=rng.uniform(-20, 20, lead + (n,)),
                base_wrench=rng.uniform(-50, 50, lead + (6,)))


def rng_for(name, salt):
    return np.random.default_rng([sum(map(ord, name)), len(name), salt])


# --------------------------------------------------------------------------------------------
# The shipped spacecraft file
# --------------------------------------------------------------------------------------------

def test_spacecraft_file_carries_the_shipped_canadarm2_unchanged():
    arm, mounted = sd.load_robot("canadarm2"), sd.load_robot(SPACECRAFT)
    assert mounted.links == arm.links and mounted.tool == arm.tool
    assert arm.base is None and mounted.base is not None
    assert all(float(g) == 0 for g in mounted.gravity)


def test_spacecraft_mass_properties_are_the_composite_of_bus_and_base_end_effector():
    """The file's expressions equal an independent composition: uniform box + B1 at the mount point."""
    robot = sd.load_robot(SPACECRAFT)
    p = robot.parameters
    base = fl.base_data(robot)
    m_bus, m_lee = p["m_bus"], p["m_lee"]
    lx, ly, lz = p["Lx"], p["Ly"], p["Lz"]
    mount = np.array([p["xm"], 0.0, p["zm"]])
    box = m_bus / 12 * np.diag([ly**2 + lz**2, lx**2 + lz**2, lx**2 + ly**2])
    lee = np.diag([44.413, 44.413, 9.336])  # B1's roll axis (9.336) is z of {0} = z of {B}
    com = m_lee * mount / (m_bus + m_lee)

    def shifted(inertia, mass, where):
        d = where - com
        return inertia + mass * (d @ d * np.eye(3) - np.outer(d, d))

    expected = shifted(box, m_bus, np.zeros(3)) + shifted(lee, m_lee, mount)
    assert base.mass == pytest.approx(m_bus + m_lee, rel=1e-15)
    assert_close(base.com, com, "com", rtol=1e-14)
    assert_close(np.array(base.inertia, dtype=float), expected, "inertia", rtol=1e-14)
    assert_close(base.mount, mount, "mount", rtol=1e-15)
    assert base.rotation == ((1, 0, 0), (0, 1, 0), (0, 0, 1))


# --------------------------------------------------------------------------------------------
# Against Pinocchio's free flyer
# --------------------------------------------------------------------------------------------

def test_mass_matrix_and_nonlinear_effects(case):
    name, robot, ref = case
    rng = rng_for(name, 1)
    for _ in range(3):
        s = random_state(robot, rng)
        H = fl.floating_mass_matrix(robot, s["pose"], s["q"])
        assert_close(H, ref.mass_matrix(s["pose"], s["q"]), f"{name} H")
        np.testing.assert_array_equal(H, H.T)
        assert np.linalg.eigvalsh(H).min() > 0
        c = fl.floating_nonlinear_effects(robot, s["pose"], s["q"], s["twist"], s["qd"])
        assert_close(c, ref.nonlinear_effects(s["pose"], s["q"], s["twist"], s["qd"]), f"{name} c")
        c_f = fl.floating_nonlinear_effects(robot, s["pose"], s["q"], s["twist"], s["qd"], s["f_ext"])
        assert_close(c_f, ref.nonlinear_effects(s["pose"], s["q"], s["twist"], s["qd"], s["f_ext"]),
                     f"{name} c(f_ext)")


def test_inverse_dynamics(case):
    name, robot, ref = case
    rng = rng_for(name, 2)
    for _ in range(3):
        s = random_state(robot, rng)
        args = (s["pose"], s["q"], s["twist"], s["qd"], s["twist_dot"], s["qdd"])
        assert_close(fl.floating_inverse_dynamics(robot, *args), ref.inverse_dynamics(*args), f"{name} ID")
        assert_close(fl.floating_inverse_dynamics(robot, *args, f_ext=s["f_ext"]),
                     ref.inverse_dynamics(*args, f_ext=s["f_ext"]), f"{name} ID(f_ext)")


def test_forward_dynamics(case):
    name, robot, ref = case
    rng = rng_for(name, 3)
    for _ in range(3):
        s = random_state(robot, rng)
        args = (s["pose"], s["q"], s["twist"], s["qd"], s["tau"])
        nu_dot = fl.floating_forward_dynamics(robot, *args)
        assert_close(nu_dot, ref.forward_dynamics(*args), f"{name} FD")
        assert_close(fl.floating_forward_dynamics(robot, *args, base_wrench=s["base_wrench"], f_ext=s["f_ext"]),
                     ref.forward_dynamics(*args, base_wrench=s["base_wrench"], f_ext=s["f_ext"]), f"{name} FD(w)")
        # and back: ID(FD) is the applied generalized force, with no wrench on the spacecraft
        back = fl.floating_inverse_dynamics(robot, *args[:4], nu_dot[:6], nu_dot[6:])
        assert_close(back, np.concatenate([np.zeros(6), s["tau"]]), f"{name} ID(FD)")


def test_prescribed_joint_motion_and_its_reaction_wrench(case):
    """No wrench on the spacecraft; the reaction equals the wrench Pinocchio transmits through joint 1."""
    name, robot, ref = case
    rng = rng_for(name, 4)
    for _ in range(3):
        s = random_state(robot, rng)
        response = fl.prescribed_joint_motion(robot, s["pose"], s["q"], s["twist"], s["qd"], s["qdd"])
        full = ref.inverse_dynamics(s["pose"], s["q"], s["twist"], s["qd"], response.twist_dot, s["qdd"])
        assert_close(full[:6], np.zeros(6), f"{name} base wrench of the prescribed motion")
        assert_close(response.tau, full[6:], f"{name} implied torques")
        assert_close(response.reaction, ref.reaction_on_spacecraft(s["pose"], s["q"], s["twist"], s["qd"],
                                                                  response.twist_dot, s["qdd"]),
                     f"{name} reaction wrench")


def test_momentum_com_energy_and_tool_pose(case):
    name, robot, ref = case
    rng = rng_for(name, 5)
    for _ in range(3):
        s = random_state(robot, rng)
        args = (s["pose"], s["q"], s["twist"], s["qd"])
        P, L = fl.floating_momentum(robot, *args)
        P_ref, L_ref, com_ref = ref.centroidal_momentum(*args)
        assert_close(P, P_ref, f"{name} P")
        assert_close(L, L_ref, f"{name} L")
        assert_close(fl.system_com(robot, s["pose"], s["q"]), com_ref, f"{name} com")
        assert_close(fl.floating_kinetic_energy(robot, *args), ref.kinetic_energy(*args), f"{name} T")
        assert_close(fl.end_effector_pose(robot, s["pose"], s["q"]), ref.tool_pose(s["pose"], s["q"]),
                     f"{name} tool pose")


def test_batches_equal_one_state_at_a_time_and_pinocchio(case):
    name, robot, ref = case
    count = 8
    s = random_state(robot, rng_for(name, 6), count)
    rows = [{k: v[i] for k, v in s.items()} for i in range(count)]
    motion = ("pose", "q", "twist", "qd", "twist_dot", "qdd")
    checks = {
        "H": (fl.floating_mass_matrix(robot, s["pose"], s["q"]),
              lambda r: fl.floating_mass_matrix(robot, r["pose"], r["q"]),
              lambda r: ref.mass_matrix(r["pose"], r["q"])),
        "ID": (fl.floating_inverse_dynamics(robot, *(s[k] for k in motion), f_ext=s["f_ext"]),
               lambda r: fl.floating_inverse_dynamics(robot, *(r[k] for k in motion), f_ext=r["f_ext"]),
               lambda r: ref.inverse_dynamics(*(r[k] for k in motion), f_ext=r["f_ext"])),
        "FD": (fl.floating_forward_dynamics(robot, s["pose"], s["q"], s["twist"], s["qd"], s["tau"], s["base_wrench"]),
               lambda r: fl.floating_forward_dynamics(robot, r["pose"], r["q"], r["twist"], r["qd"], r["tau"],
                                                      r["base_wrench"]),
               lambda r: ref.forward_dynamics(r["pose"], r["q"], r["twist"], r["qd"], r["tau"], r["base_wrench"])),
        "P": (fl.floating_momentum(robot, s["pose"], s["q"], s["twist"], s["qd"])[0],
              lambda r: fl.floating_momentum(robot, r["pose"], r["q"], r["twist"], r["qd"])[0],
              lambda r: ref.centroidal_momentum(r["pose"], r["q"], r["twist"], r["qd"])[0]),
        "L": (fl.floating_momentum(robot, s["pose"], s["q"], s["twist"], s["qd"])[1],
              lambda r: fl.floating_momentum(robot, r["pose"], r["q"], r["twist"], r["qd"])[1],
              lambda r: ref.centroidal_momentum(r["pose"], r["q"], r["twist"], r["qd"])[1]),
        "J*": (fl.generalized_jacobian(robot, s["pose"], s["q"]),
               lambda r: fl.generalized_jacobian(robot, r["pose"], r["q"]), None),
        "tau": (fl.prescribed_joint_motion(robot, s["pose"], s["q"], s["twist"], s["qd"], s["qdd"]).tau,
                lambda r: fl.prescribed_joint_motion(robot, r["pose"], r["q"], r["twist"], r["qd"], r["qdd"]).tau,
                None),
    }
    for what, (batch, single, reference) in checks.items():
        assert batch.shape[0] == count, what
        assert_close(batch, np.stack([single(r) for r in rows]), f"{name} batch {what} vs one state")
        if reference is not None:
            assert_close(batch, np.stack([reference(r) for r in rows]), f"{name} batch {what} vs Pinocchio")


# --------------------------------------------------------------------------------------------
# Structure and conventions
# --------------------------------------------------------------------------------------------

def test_blocks_of_the_mass_matrix():
    robot = build_case(SPACECRAFT)[0]
    s = random_state(robot, rng_for("blocks", 0))
    blocks = fl.floating_inertia(robot, s["pose"], s["q"])
    H = blocks.H
    assert_close(blocks.H_m, sd.mass_matrix(robot, s["q"]), "H_m is the fixed-base M(q)")
    assert_close(blocks.H_bm, fl.coupling_inertia_matrix(robot, s["pose"], s["q"]), "coupling matrix")
    total = fl.total_mass(robot)
    assert total == pytest.approx(4243.66 + 1261.66, rel=1e-12)
    assert_close(H[:3, :3], total * np.eye(3), "H_b linear block = total mass")
    lever = fl.system_com(robot, s["pose"], s["q"]) - s["pose"][:3]
    assert_close(H[:3, 3:6], -total * floating_impl._skew(lever), "H_b coupling block = -M [r_G - r_b]x")
    assert_close(blocks.J_bm, -np.linalg.solve(blocks.H_b, blocks.H_bm), "J_bm")
    # H_star qdd is the joint torque for a free-floating motion at rest
    response = fl.prescribed_joint_motion(robot, s["pose"], s["q"], np.zeros(6), np.zeros(robot.dof), s["qdd"])
    assert_close(response.tau, blocks.H_star @ s["qdd"], "H_star qdd")
    assert np.linalg.eigvalsh(blocks.H_star).min() > 0
    assert np.all(np.linalg.eigvalsh(blocks.H_m - blocks.H_star) > -1e-9 * np.abs(blocks.H_m).max())


def test_invariance_under_moving_and_turning_the_whole_system():
    """Translation changes nothing; turning the spacecraft by R turns H as blockdiag(R, R, 1)."""
    robot = build_case("random-n6-s0")[0]
    s = random_state(robot, rng_for("invariance", 0))
    pose = s["pose"] / np.r_[1, 1, 1, [np.linalg.norm(s["pose"][3:])] * 4]
    turn = Rotation.random(random_state=3)
    moved = np.concatenate([turn.apply(pose[:3]) + [5.0, -7.0, 2.0],
                            (turn * Rotation.from_quat(pose[3:])).as_quat()])
    n = robot.dof
    T = np.eye(6 + n)
    T[:3, :3] = T[3:6, 3:6] = turn.as_matrix()
    assert_close(fl.floating_mass_matrix(robot, moved, s["q"]), T @ fl.floating_mass_matrix(robot, pose, s["q"]) @ T.T,
                 "H turned")
    twist = s["twist"]
    twist_moved = np.concatenate([turn.apply(twist[:3]), turn.apply(twist[3:])])
    c = fl.floating_nonlinear_effects(robot, pose, s["q"], twist, s["qd"])
    assert_close(fl.floating_nonlinear_effects(robot, moved, s["q"], twist_moved, s["qd"]), T @ c, "c turned")
    # a quaternion need not be normalised, and q and -q are the same rotation
    assert_close(fl.floating_mass_matrix(robot, np.r_[pose[:3], -3 * pose[3:]], s["q"]),
                 fl.floating_mass_matrix(robot, pose, s["q"]), "scaled quaternion")


def test_base_twist_from_momentum_gives_that_momentum():
    robot = build_case(SPACECRAFT)[0]
    s = random_state(robot, rng_for("momentum", 0))
    P, L = np.array([30.0, -10.0, 5.0]), np.array([-100.0, 250.0, 40.0])
    twist = fl.base_twist_from_momentum(robot, s["pose"], s["q"], s["qd"], P, L)
    P2, L2 = fl.floating_momentum(robot, s["pose"], s["q"], twist, s["qd"])
    assert_close(P2, P, "P")
    assert_close(L2, L, "L")
    still = fl.base_twist_from_momentum(robot, s["pose"], s["q"], s["qd"])  # the file's momentum: zero
    assert_close(still, fl.floating_inertia(robot, s["pose"], s["q"]).J_bm @ s["qd"], "J_bm qd")
    scale = np.linalg.norm(fl.coupling_inertia_matrix(robot, s["pose"], s["q"]) @ s["qd"])  # the arm's own momentum
    assert np.abs(np.concatenate(fl.floating_momentum(robot, s["pose"], s["q"], still, s["qd"]))).max() < 1e-12 * scale


def test_friction_adds_to_the_joint_rows():
    mapping = random_floating_mapping(5, 4)
    for joint in mapping["joints"]:
        joint["friction"] = {"viscous": 0.7, "coulomb": 0.3}
    robot = sd.load_robot(mapping)
    frictionless = sd.load_robot(random_floating_mapping(5, 4))
    s = random_state(robot, rng_for("friction", 0))
    args = (s["pose"], s["q"], s["twist"], s["qd"], s["twist_dot"], s["qdd"])
    diff = fl.floating_inverse_dynamics(robot, *args) - fl.floating_inverse_dynamics(frictionless, *args)
    assert_close(diff, np.r_[np.zeros(6), sd.friction_torques(robot, s["qd"])], "friction")
    assert_close(fl.floating_mass_matrix(robot, s["pose"], s["q"]),
                 fl.floating_mass_matrix(frictionless, s["pose"], s["q"]), "H without friction")


def test_refusals():
    robot = build_case(SPACECRAFT)[0]
    s = random_state(robot, rng_for("refusals", 0))
    with pytest.raises(ValueError, match="fixed base"):
        fl.floating_mass_matrix(sd.load_robot("canadarm2"), s["pose"], s["q"])
    with pytest.raises(ValueError, match="free fall"):
        fl.floating_mass_matrix(robot.with_gravity("earth"), s["pose"], s["q"])
    with pytest.raises(TypeError):
        fl.floating_mass_matrix(robot.symbolic(), s["pose"], s["q"])
    with pytest.raises(TypeError):
        fl.floating_mass_matrix(robot, s["pose"], sp.symbols("q1:8"))
    with pytest.raises(ValueError, match="pose"):
        fl.floating_mass_matrix(robot, s["pose"][:6], s["q"])
    with pytest.raises(ValueError, match="quaternion"):
        fl.floating_mass_matrix(robot, np.r_[s["pose"][:3], 0, 0, 0, 0], s["q"])
    with pytest.raises(ValueError, match="non-finite"):
        fl.floating_inverse_dynamics(robot, s["pose"], s["q"], np.r_[np.nan, np.zeros(5)], s["qd"],
                                     s["twist_dot"], s["qdd"])
    with pytest.raises(ValueError):
        fl.simulate_floating(robot, (0, 1), joints=lambda t: (np.zeros(7),) * 3, torques=np.zeros(7))


# --------------------------------------------------------------------------------------------
# Simulation
# --------------------------------------------------------------------------------------------

TIGHT = dict(rtol=1e-12, atol=1e-12)


def spacecraft_torques(t, q, qd):
    """Smooth joint torques that swing the whole Canadarm2 (and damp it a little)."""
    k = np.arange(7)
    return 150.0 * np.sin(0.6 * t + k) * np.array([1, 1, 2, 2, 1, 0.5, 0.5]) - 40.0 * qd


def prescribed(t):
    """A smooth prescribed motion of the Canadarm2's joints (q, qd, qdd)."""
    k = np.arange(7)
    amp, freq, phase = 0.4 + 0.05 * k, 0.3 + 0.07 * k, 0.5 * k
    q = np.linspace(-0.6, 0.6, 7) + amp * np.sin(freq * t + phase)
    return q, amp * freq * np.cos(freq * t + phase), -amp * freq**2 * np.sin(freq * t + phase)


@functools.lru_cache(maxsize=None)
def torque_run():
    robot, ref = build_case(SPACECRAFT)
    pose0 = np.r_[1.0, -2.0, 0.5, Rotation.from_rotvec([0.3, -0.2, 0.5]).as_quat()]
    twist0 = np.array([0.05, -0.02, 0.01, 0.01, 0.02, -0.015])
    return fl.simulate_floating(robot, (0.0, 10.0), q0=np.linspace(-0.5, 0.5, 7), qd0=np.full(7, 0.02),
                                torques=spacecraft_torques, pose0=pose0, twist0=twist0,
                                t_eval=np.linspace(0, 10, 41), **TIGHT)


@functools.lru_cache(maxsize=None)
def prescribed_run():
    robot = build_case(SPACECRAFT)[0]
    pose0 = np.r_[0.0, 0.0, 0.0, Rotation.from_rotvec([0.0, 0.4, 0.0]).as_quat()]
    twist0 = np.array([0.0, 0.03, -0.01, 0.005, 0.0, 0.01])
    return fl.simulate_floating(robot, (0.0, 10.0), joints=prescribed, pose0=pose0, twist0=twist0,
                                t_eval=np.linspace(0, 10, 41), **TIGHT)


@pytest.mark.parametrize("run", [torque_run, prescribed_run], ids=["torques", "prescribed"])
def test_momentum_is_conserved_and_energy_balances(run):
    trajectory = run()
    robot, ref = build_case(SPACECRAFT)
    P, L = trajectory.linear_momentum, trajectory.angular_momentum
    P0, L0 = np.linalg.norm(P[0]), np.linalg.norm(L[0])
    assert P0 > 1 and L0 > 10
    assert np.abs(P - P[0]).max() <= 1e-9 * P0
    assert np.abs(L - L[0]).max() <= 1e-9 * L0
    for k in (0, 20, 40):  # the same, measured by Pinocchio
        P_ref, L_ref, com_ref = ref.centroidal_momentum(trajectory.pose[k], trajectory.q[k], trajectory.twist[k],
                                                        trajectory.qd[k])
        assert np.abs(P_ref - P[0]).max() <= 1e-9 * P0
        assert np.abs(L_ref - L[0]).max() <= 1e-9 * L0
        assert_close(trajectory.com[k], com_ref, "com")
    # the centre of mass drifts uniformly at P / M
    drift = trajectory.com - trajectory.com[0] - np.outer(trajectory.t, P[0] / fl.total_mass(robot))
    assert np.abs(drift).max() <= 1e-9 * max(1.0, np.abs(trajectory.com).max())
    # kinetic energy changes by the work of the joint torques (no friction, no base wrench)
    T = trajectory.kinetic_energy
    assert np.abs(trajectory.base_work).max() == 0
    assert np.abs(T - T[0] - trajectory.work).max() <= 1e-9 * max(T.max(), np.abs(trajectory.work).max())
    assert np.abs(trajectory.work).max() > 100.0  # the torques did real work [J]
    # the spacecraft moved and turned, the joints moved
    turned = (Rotation.from_quat(trajectory.pose[-1, 3:]) * Rotation.from_quat(trajectory.pose[0, 3:]).inv())
    assert turned.magnitude() > 0.05
    assert np.abs(trajectory.q[-1] - trajectory.q[0]).max() > 0.2


def test_simulated_states_satisfy_the_dynamics():
    """Along both runs: no wrench on the spacecraft, and the returned torques drive the returned motion."""
    robot = build_case(SPACECRAFT)[0]
    for trajectory in (torque_run(), prescribed_run()):
        full = fl.floating_inverse_dynamics(robot, trajectory.pose, trajectory.q, trajectory.twist, trajectory.qd,
                                            trajectory.twist_dot, trajectory.qdd)
        scale = np.abs(trajectory.tau).max()
        assert np.abs(full[:, :6]).max() <= 1e-9 * scale
        assert np.abs(full[:, 6:] - trajectory.tau).max() <= 1e-9 * scale
        assert_close(trajectory.reaction, fl.base_inertial_wrench(robot, trajectory.pose, trajectory.twist,
                                                                  trajectory.twist_dot), "reaction")
    run = prescribed_run()
    for k in (0, 17, 40):
        q, qd, qdd = prescribed(run.t[k])
        assert_close(run.q[k], q, "prescribed q")
        assert_close(run.qd[k], qd, "prescribed qd")
        assert_close(run.qdd[k], qdd, "prescribed qdd")


def test_random_chain_with_base_wrench_energy_balance():
    """A random chain pushed by a thruster: momentum changes by the impulse, energy by all the work."""
    robot = build_case("random-n6-s1")[0]
    wrench = np.array([3.0, -2.0, 1.0, 0.5, 0.2, -0.4])
    run = fl.simulate_floating(robot, (0.0, 3.0), q0=np.full(6, 0.2), qd0=np.full(6, 0.3),
                               torques=lambda t, q, qd: np.sin(t + np.arange(6)), base_wrench=lambda t: wrench,
                               t_eval=np.linspace(0, 3, 13), **TIGHT)
    P, t = run.linear_momentum, run.t
    assert_close(P - P[0], np.outer(t, wrench[:3]), "impulse")
    T = run.kinetic_energy
    assert np.abs(T - T[0] - run.work - run.base_work).max() <= 1e-9 * T.max()
    assert np.abs(run.base_work).max() > 0.01 * T.max()


def _fd_twist(poses, h):
    """Central differences of (3, 4, 4) tool poses at t - h, t, t + h: [v; omega] at t, inertial axes."""
    v = (poses[2, :3, 3] - poses[0, :3, 3]) / (2 * h)
    omega = Rotation.from_matrix(poses[2, :3, :3] @ poses[0, :3, :3].T).as_rotvec() / (2 * h)
    return np.concatenate([v, omega])


@pytest.mark.parametrize("name", [SPACECRAFT, "random-n7-s0"])
def test_generalized_jacobian_against_finite_differences_of_the_simulation(name):
    robot = build_case(name)[0]
    n, h = robot.dof, 1e-4
    times = np.array([1.0, 2.5, 4.0])
    t_eval = np.sort(np.concatenate([times - h, times, times + h]))
    torques = (spacecraft_torques if name == SPACECRAFT
               else lambda t, q, qd: 3 * np.sin(1.3 * t + np.arange(n)))
    run = fl.simulate_floating(robot, (0.0, 4.0 + h), q0=np.full(n, 0.3), qd0=np.full(n, 0.2), torques=torques,
                               t_eval=t_eval, **TIGHT)
    poses = run.end_effector_pose().reshape(len(times), 3, 4, 4)
    for k in range(len(times)):
        i = 3 * k + 1
        assert run.t[i] == pytest.approx(times[k])
        fd = _fd_twist(poses[k], h)
        J_star = fl.generalized_jacobian(robot, run.pose[i], run.q[i])
        assert relative(J_star @ run.qd[i], fd) < 1e-6, (name, times[k])
        # and the base twist is the reaction J_bm qd (zero momentum, from the file)
        assert_close(run.twist[i], fl.floating_inertia(robot, run.pose[i], run.q[i]).J_bm @ run.qd[i], "J_bm qd")
    fixed = sd.jacobian(robot, run.q[1])  # the fixed-base Jacobian is really different here
    assert relative(fl.floating_jacobians(robot, run.pose[1], run.q[1])[1] @ run.qd[1],
                    fl.generalized_jacobian(robot, run.pose[1], run.q[1]) @ run.qd[1]) > 1e-3
    assert fixed.shape == (6, n)


def test_end_effector_twist_with_momentum_against_finite_differences():
    run = torque_run()  # non-zero momentum
    robot = run.robot
    h = 1e-4
    t = 3.0
    fine = fl.simulate_floating(robot, (0.0, t + h), q0=run.q[0], qd0=run.qd[0], torques=spacecraft_torques,
                                pose0=run.pose[0], twist0=run.twist[0], t_eval=[t - h, t, t + h], **TIGHT)
    fd = _fd_twist(fine.end_effector_pose(), h)
    twist = fl.end_effector_twist(robot, fine.pose[1], fine.q[1], fine.twist[1], fine.qd[1])
    assert relative(twist, fd) < 1e-6
    P, L = fine.linear_momentum[1], fine.angular_momentum[1]
    J_b, _ = fl.floating_jacobians(robot, fine.pose[1], fine.q[1])
    drift = J_b @ fl.base_twist_from_momentum(robot, fine.pose[1], fine.q[1], np.zeros(7), P, L)
    assert_close(fl.generalized_jacobian(robot, fine.pose[1], fine.q[1]) @ fine.qd[1] + drift, twist, "J* qd + drift")


# --------------------------------------------------------------------------------------------
# Limit: a very heavy spacecraft is a fixed base
# --------------------------------------------------------------------------------------------

def heavier(robot, ratio):
    """The same system with a spacecraft ``ratio`` times heavier than the arm (inertia scaled alike)."""
    arm = sum(float(link.mass.xreplace(robot.values)) for link in robot.links)
    if "m_bus" in robot.parameters:
        return robot.with_parameters(m_bus=ratio * arm - robot.parameters["m_lee"])
    return robot.with_parameters(mb=ratio * arm)


@pytest.mark.parametrize("name", [SPACECRAFT, "random-n6-s0", "random-n3-s1"])
def test_heavy_spacecraft_tends_to_the_fixed_base(name):
    robot = build_case(name)[0]
    s = random_state(robot, rng_for(name, 7))
    pose, q, qd, qdd = s["pose"], s["q"], s["qd"], s["qdd"]
    R0 = (fl.spacecraft_pose(robot, pose) @ floating_impl._mount_transform(fl.base_data(robot)))[:3, :3]
    fixed_tau = sd.inverse_dynamics(robot, q, qd, qdd)
    fixed_J = np.vstack([R0 @ sd.jacobian(robot, q)[:3], R0 @ sd.jacobian(robot, q)[3:]])
    errors = {}
    for ratio in (1e3, 1e6):
        heavy = heavier(robot, ratio)
        arm = sum(link.mass for link in heavy.chain().links)
        assert fl.base_data(heavy).mass == pytest.approx(ratio * arm, rel=1e-12)
        response = fl.prescribed_joint_motion(heavy, pose, q, np.zeros(6), qd, qdd)  # spacecraft at rest
        errors[ratio] = (
            relative(fl.floating_inertia(heavy, pose, q).H_star, sd.mass_matrix(robot, q)),
            relative(response.tau, fixed_tau),
            relative(fl.generalized_jacobian(heavy, pose, q), fixed_J),
            np.abs(response.twist_dot).max() / np.abs(qdd).max(),
        )
    assert max(errors[1e6]) < 1e-4, errors
    for small, large in zip(errors[1e6], errors[1e3]):
        assert small < 3e-3 * large, errors  # about 1 / ratio: a thousand times heavier, a thousand times closer
    ordinary = (relative(fl.floating_inertia(robot, pose, q).H_star, sd.mass_matrix(robot, q)))
    assert ordinary > 1e-3  # with the real spacecraft the difference is not small


def test_heavy_spacecraft_simulation_follows_the_fixed_base_one():
    """Same torques for 5 s: joint motion of the floating arm on a 10^6-times heavier spacecraft
    against the fixed-base forward dynamics integrated the same way."""
    robot = heavier(build_case(SPACECRAFT)[0], 1e6)
    q0, qd0 = np.linspace(-0.5, 0.5, 7), np.zeros(7)
    t_eval = np.linspace(0, 5, 11)
    floating = fl.simulate_floating(robot, (0.0, 5.0), q0=q0, qd0=qd0, torques=spacecraft_torques, t_eval=t_eval,
                                    rtol=1e-11, atol=1e-12)

    def fixed_rhs(t, y):
        q, qd = y[:7], y[7:]
        return np.concatenate([qd, sd.forward_dynamics(robot, q, qd, spacecraft_torques(t, q, qd))])

    fixed = solve_ivp(fixed_rhs, (0.0, 5.0), np.concatenate([q0, qd0]), method="DOP853", t_eval=t_eval,
                      rtol=1e-11, atol=1e-12)
    moved = np.abs(fixed.y[:7].T - q0).max()
    assert moved > 0.05
    assert np.abs(floating.q - fixed.y[:7].T).max() < 1e-5 * moved
    assert np.abs(floating.pose[:, :3]).max() < 1e-5  # the spacecraft hardly moves


def test_simulate_floating_takes_a_motion_and_refuses_unknown_keywords():
    from spacedyn import trajectory as tj

    robot = load_quietly(SPACECRAFT)
    n = robot.dof
    motion = tj.quintic(np.zeros(n), np.full(n, 0.3), duration=1.0)

    def as_function(t):
        return tuple(motion.sample(t))

    t = np.linspace(0.0, 1.0, 5)
    by_motion = fl.simulate_floating(robot, (0.0, 1.0), joints=motion, t_eval=t, max_step=0.5)
    by_function = fl.simulate_floating(robot, (0.0, 1.0), joints=as_function, t_eval=t, max_step=0.5)
    np.testing.assert_allclose(by_motion.q, motion.sample(t).q, atol=1e-15)
    np.testing.assert_allclose(by_motion.tau, by_function.tau, rtol=1e-12, atol=1e-12)
    assert np.abs(by_motion.tau).max() > 1e-3                   # driven, not torque-free
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'motion'.*joints="):
        fl.simulate_floating(robot, (0.0, 1.0), motion=motion)
    with pytest.raises(TypeError, match=r"arguments 'events', 'jac'"):
        fl.simulate_floating(robot, (0.0, 1.0), joints=motion, jac=None, events=None)
    with pytest.raises(ValueError, match=r"the motion joints has 2 joints; the model has 7"):
        fl.simulate_floating(robot, (0.0, 1.0), joints=tj.quintic([0, 0], [1, 1], duration=1.0))
