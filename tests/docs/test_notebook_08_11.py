"""What notebooks 08-11 state, computed again through the library and asserted (the notebooks print it in
words and assert nothing). Each test names the notebook and the cell's claim; the numbers are the
notebooks' own (the same robots, motions and tolerances)."""

from __future__ import annotations

import json
import re
import tempfile
from pathlib import Path

import numpy as np
import pytest
from scipy.interpolate import make_interp_spline
from scipy.spatial.transform import Rotation

import spacedyn as sd
from spacedyn import computed_torque, simulate, trajectory
from spacedyn import floating as fl
from spacedyn.analysis import quintic
from spacedyn.exercises import nb08, nb09, nb11

NOTEBOOKS = Path(__file__).resolve().parents[2] / "notebooks"
MINE = ("08_design_your_arm", "09_free_floating", "10_on_site_customization", "11_motion_and_control")


def _cells(stem):
    return json.loads((NOTEBOOKS / f"{stem}.ipynb").read_text(encoding="utf-8"))["cells"]


def _text(cell):
    return "".join(cell["source"])


# --- the course's rules, on these four notebooks ----------------------------------------------------------

@pytest.mark.parametrize("stem", MINE)
def test_opens_with_goals_time_and_prerequisites_and_ends_with_exercises_and_a_next_link(stem):
    cells = _cells(stem)
    first = _text(cells[0])
    assert re.search(r"about \d+ minutes, exercises included", first) and "Needs first:" in first
    assert "What you will learn" in first
    number = int(stem[:2])
    following = next(p.stem for p in sorted(NOTEBOOKS.glob("[0-9][0-9]_*.ipynb")) if int(p.stem[:2]) == number + 1)
    last = _text(cells[-1])
    assert last.startswith("**Next:**") and f"]({following}.ipynb)" in last and "last notebook" not in last
    checks = [i for i, c in enumerate(cells) if c["cell_type"] == "code" and "check_exercise(" in _text(c)]
    assert checks and all(i > len(cells) - 11 for i in checks), "the exercises come at the end"
    for i in checks:
        assert re.search(r"^answer = None", _text(cells[i - 1]), re.M) or "answer = None" in _text(cells[i - 1])
        shown = json.dumps(cells[i]["outputs"])
        assert "not answered yet" in shown and "the right choice" not in shown and "expected:" not in shown


@pytest.mark.parametrize("stem", MINE)
def test_no_assert_solution_private_name_or_silenced_warning_on_the_page(stem):
    for cell in _cells(stem):
        text = _text(cell)
        if cell["cell_type"] == "code":
            assert not re.search(r"^\s*assert\b", text, re.M), text[:120]
            assert not re.search(r"\.\_[a-z]", text), text[:120]
            assert "filterwarnings" not in text and "simplefilter" not in text
        else:
            assert "<summary>Solution" not in text


# --- 08 · Design your arm ---------------------------------------------------------------------------------

def test_08_the_designer_walkthrough():
    from spacedyn.designer import ArmDesigner
    from spacedyn.model.save import same_robot

    designer = ArmDesigner("planar_2r", view=False, symbolic=True)
    designer.set_state(q=[0.3, 0.2], qd=[0.1, -0.4], qdd=[1.0, 2.0])
    assert np.allclose(designer.tau, sd.inverse_dynamics(designer.arm, [0.3, 0.2], [0.1, -0.4], [1.0, 2.0]))
    assert designer.wait_closed_form(120)

    earth = designer.gravity_part.copy()
    designer.gravity.value = "moon"                       # the gravity torques scale with g
    assert np.allclose(designer.gravity_part, earth * 1.62 / 9.81)
    bare = designer.arm
    designer.payload_input.value = "2"                    # at rest: tau_payload = -m_p J_v^T g
    g = designer.model.gravity_vector()
    expected = sd.gravity_torques(bare, designer.q) - 2.0 * sd.jacobian(bare, designer.q)[:3].T @ g
    assert np.allclose(designer.gravity_part, expected)

    designer.waypoints_text.value = "0, 0\n1.2, -0.8\n0.3, 0.9"
    assert designer.task_report.feasible
    assert designer.payload_limit.joint == 1
    # exercise 08.2's premise: the Moon's heaviest payload the notebook prints is the exercise module's
    assert np.isclose(designer.payload_limit.mass, nb08.heaviest_payload("moon").mass, rtol=1e-9)
    designer.fields["joints[0].limits.effort"].value = "1"
    assert not designer.task_report.feasible
    designer.fields["joints[0].limits.effort"].value = "40"

    designer.fields["parameters.L2"].value = "0.6"
    assert np.isclose(designer.arm.parameters["L2"], 0.6)
    designer.add_joint()
    assert designer.arm.dof == 3 and len(designer.sliders["q"]) == 3

    before = designer.arm
    designer.fields["joints[1].mass"].value = "-2"
    assert designer.arm is before and designer.error == "link 2: mass must be >= 0 kg (got -2)"
    designer.fields["joints[1].mass"].value = "m2"
    assert designer.error is None

    path = designer.save(Path(tempfile.mkdtemp()) / "my_arm.yaml")
    again = sd.load_robot(path)
    assert same_robot(again, designer.arm)
    assert designer.load(path) and same_robot(designer.arm, again)


def test_08_arm_model_and_the_static_view_page(tmp_path):
    from spacedyn.designer import ArmModel
    from spacedyn.view import ArmView

    arm = ArmModel("planar_2r")
    arm.edit({"payload.mass": "1.5", "joints[1].limits.effort": "4"})
    report, heaviest = arm.check()
    assert not report.feasible and heaviest.mass is None and heaviest.joint == 2

    view = ArmView(sd.load_robot("panda"), server=False, payload=1.0)
    t, qs, _, _ = quintic(np.zeros(7), [0.5, -0.6, 0.3, -2.0, 0.2, 1.6, 0.7], duration=2.0, steps=61)
    view.animate(t, qs)
    page = view.to_html(tmp_path / "panda.html")
    assert "MeshCat.Viewer" in page.read_text() and page.stat().st_size > 100_000


def test_08_exercises_premises():
    """08.1: a payload never changes the designer's motion, so only an effort limit can be reached, and on
    Earth joint 1's; 08.2: Earth's heaviest payload lies between a sixth of the Moon's and the Moon's."""
    from spacedyn.designer import ArmModel

    bare, loaded = ArmModel("planar_2r"), ArmModel("planar_2r")
    loaded.edit({"payload.mass": "3"})
    for arm in (bare, loaded):
        arm.set_gravity("earth")
        arm.waypoints = np.array(nb08.WAYPOINTS)
    assert np.array_equal(bare.motion().q, loaded.motion().q) and np.array_equal(bare.motion().t, loaded.motion().t)
    earth, moon = nb08.heaviest_payload("earth"), nb08.heaviest_payload("moon")
    assert earth.joint == 1
    assert 1.62 / 9.80665 * 1.5 < earth.mass / moon.mass < 0.9


# --- 09 · A free-floating arm -----------------------------------------------------------------------------

@pytest.fixture(scope="module")
def floating():
    """Notebook 09's arm, spacecraft, motion and free-floating run."""
    arm, craft = sd.load_robot("canadarm2"), sd.load_robot("canadarm2_on_spacecraft")
    q_start, q_end, duration = np.radians(nb09.Q_START_DEG), np.radians(nb09.Q_END_DEG), nb09.DURATION
    t, q, qd, qdd = quintic(q_start, q_end, duration, steps=181)
    spline = make_interp_spline(t, q, k=5)

    def joints(time):
        return spline(time), spline(time, 1), spline(time, 2)

    run = fl.simulate_floating(craft, (0.0, duration), joints=joints, t_eval=t, rtol=1e-12, atol=1e-12)
    return dict(arm=arm, craft=craft, t=t, q=q, qd=qd, qdd=qdd, spline=spline, joints=joints, run=run,
                duration=duration, q_start=q_start, q_end=q_end)


def test_09_the_same_arm_and_a_motion_within_the_rate_limit(floating):
    f = floating
    assert f["craft"].links == f["arm"].links and f["craft"].tool == f["arm"].tool
    assert np.allclose(f["spline"](f["t"], 1), f["qd"], atol=1e-12)
    assert np.allclose(f["spline"](f["t"], 2), f["qdd"], atol=1e-12)
    assert np.abs(f["qd"]).max() < 0.0698                      # Canadarm2's joint-rate limit [rad/s]


def test_09_held_still_the_joint_torques_are_the_fixed_base_ones(floating):
    f = floating
    steps = len(f["t"])
    at_rest, start = np.zeros((steps, 6)), np.tile(fl.IDENTITY_POSE, (steps, 1))
    held = fl.floating_inverse_dynamics(f["craft"], start, f["q"], at_rest, f["qd"], at_rest, f["qdd"])
    assert np.allclose(held[:, 6:], sd.inverse_dynamics(f["arm"], f["q"], f["qd"], f["qdd"]), rtol=1e-12, atol=1e-12)


def test_09_the_spacecraft_turns_stops_and_the_system_centre_of_mass_stays(floating):
    run, craft = floating["run"], floating["craft"]
    assert np.degrees(Rotation.from_quat(run.base_quaternion[-1]).magnitude()) > 5.0   # fixed base: 0
    assert np.abs(run.twist[-1]).max() < 1e-9                                       # at rest again
    J_bm = fl.floating_inertia(craft, run.pose, run.q).J_bm
    assert np.allclose(run.twist, np.einsum("kij,kj->ki", J_bm, run.qd), atol=1e-10)   # twist = J_bm qd
    assert np.abs(run.com - run.com[0]).max() < 1e-9
    assert np.allclose(run.reaction, fl.base_inertial_wrench(craft, run.pose, run.twist, run.twist_dot), atol=1e-12)


def test_09_the_floating_arm_is_lighter_and_moves_with_the_generalized_jacobian(floating):
    f = floating
    run, craft, t = f["run"], f["craft"], f["t"]
    inertia = fl.floating_inertia(craft, run.pose[90], run.q[90])
    assert np.allclose(inertia.H_m, sd.mass_matrix(f["arm"], run.q[90]))
    assert np.linalg.eigvalsh(inertia.H_m - inertia.H_star).min() > -1e-9 * np.abs(inertia.H_m).max()

    tool = run.end_effector_pose()[:, :3, 3]
    v_actual = np.gradient(tool, t, axis=0, edge_order=2)
    J_b, J_m = fl.floating_jacobians(craft, run.pose, run.q)
    J_star = fl.generalized_jacobian(craft, run.pose, run.q)

    def relative_error(v):
        return np.linalg.norm(v - v_actual) / np.linalg.norm(v_actual)

    assert relative_error(np.einsum("kij,kj->ki", J_star, run.qd)[:, :3]) < 1e-3
    assert relative_error(np.einsum("kij,kj->ki", J_m, run.qd)[:, :3]) > 0.1
    twist_e = fl.end_effector_twist(craft, run.pose, run.q, run.twist, run.qd)
    assert np.abs(twist_e - np.einsum("kij,kj->ki", J_star, run.qd)).max() < 1e-8 * np.abs(twist_e).max()


def test_09_momentum_and_energy_are_conserved(floating):
    f = floating
    run, t = f["run"], f["t"]
    at_rest, start = np.zeros((len(t), 6)), np.tile(fl.IDENTITY_POSE, (len(t), 1))
    P_arm, L_arm = fl.floating_momentum(f["craft"], start, f["q"], at_rest, f["qd"])
    P, L = run.linear_momentum, run.angular_momentum
    assert np.abs(P - P[0]).max() < 1e-9 * np.linalg.norm(P_arm, axis=1).max()
    assert np.abs(L - L[0]).max() < 1e-9 * np.linalg.norm(L_arm, axis=1).max()
    energy_error = np.abs(run.kinetic_energy - run.kinetic_energy[0] - run.work).max()
    assert energy_error < 1e-9 * np.abs(run.work).max()


def test_09_a_heavy_spacecraft_is_a_fixed_base(floating):
    f = floating
    craft, t, q = f["craft"], f["t"], f["q"]
    tau_fixed = sd.inverse_dynamics(f["arm"], q, f["qd"], f["qdd"])
    start = np.tile(fl.IDENTITY_POSE, (len(t), 1))

    def compare(robot):
        sim = fl.simulate_floating(robot, (0.0, f["duration"]), joints=f["joints"], t_eval=t, rtol=1e-12, atol=1e-12)
        tool_held = fl.end_effector_pose(robot, start, q)[:, :3, 3]
        J_gen = fl.generalized_jacobian(robot, sim.pose, sim.q)
        J_fix = fl.floating_jacobians(robot, sim.pose, sim.q)[1]
        return np.array([
            np.degrees(Rotation.from_quat(sim.base_quaternion[-1]).magnitude()),
            np.abs(sim.base_position - sim.base_position[0]).max(),
            np.linalg.norm(sim.end_effector_pose()[:, :3, 3] - tool_held, axis=1).max(),
            np.abs(sim.tau - tau_fixed).max() / np.abs(tau_fixed).max(),
            np.linalg.norm(J_gen - J_fix) / np.linalg.norm(J_fix),
        ])

    m_bus = craft.parameters["m_bus"]
    light, heavy = compare(craft), compare(craft.with_parameters(m_bus=1e6 * m_bus))
    assert heavy[3] < 1e-4 and heavy[4] < 1e-4                # torques and Jacobian: the fixed base's
    assert np.all(heavy < 1e-4 * light)                       # a million times heavier: about a million times closer


def test_09_the_view_ends_where_the_simulation_ends(floating):
    from spacedyn.view import SPACECRAFT, ArmView

    run, craft = floating["run"], floating["craft"]
    view = ArmView(craft, run.q[0], pose=run.pose[0], server=False)
    view.animate(run.t / 10, run.q, run.pose, loop=True)
    assert np.allclose(view.transforms(run.q[-1])[SPACECRAFT], fl.spacecraft_pose(craft, run.pose[-1]))
    assert np.allclose(view.pose, run.pose[-1]) and np.allclose(view.q, run.q[-1])
    assert not view.floor                                     # in orbit: no floor


def test_09_exercise_1_the_spacecraft_turns_back_by_most_of_the_joint_turn(floating):
    arm, craft, q_start = floating["arm"], floating["craft"], floating["q_start"]
    axis_1 = fl.floating_frame_poses(craft, fl.IDENTITY_POSE, q_start)[2][:3, 2]
    assert np.allclose(axis_1, [0, 0, 1])                     # joint 1's axis: the spacecraft's z axis
    phi = nb09.spacecraft_turn_about_joint_1()
    I_arm = sd.mass_matrix(arm, q_start)[0, 0]
    I_sc = np.array(fl.base_data(craft).inertia, dtype=float)[2, 2]
    assert -30.0 < phi < -1.0 and abs(phi + 30.0 * I_arm / (I_arm + I_sc)) < 2.0   # opposite, most of it


def test_09_exercise_2_twice_as_slowly_the_same_attitude_change(floating):
    f = floating
    slow_t, *_ = quintic(f["q_start"], f["q_end"], 2 * f["duration"], steps=181)
    spline = make_interp_spline(slow_t, f["q"], k=5)          # the same path, at half the speed
    slow = fl.simulate_floating(f["craft"], (0.0, 2 * f["duration"]),
                                joints=lambda time: (spline(time), spline(time, 1), spline(time, 2)),
                                t_eval=slow_t, rtol=1e-12, atol=1e-12)
    fast = Rotation.from_quat(f["run"].base_quaternion[-1]).as_euler("ZYX", degrees=True)
    assert np.allclose(Rotation.from_quat(slow.base_quaternion[-1]).as_euler("ZYX", degrees=True), fast, atol=1e-6)


# --- 10 · On-site customisation ---------------------------------------------------------------------------

EFFORT = [1000, 1000, 1000, 1000, 600, 600, 600]              # N m, notebook 10's assumed drives
VMAX = np.radians(4.0)


@pytest.fixture(scope="module")
def site():
    """Notebook 10's Canadarm2 with its assumed drives, the ORU and the task."""
    arm = sd.load_robot("canadarm2").with_limits(effort=EFFORT, velocity=[VMAX] * 7)
    com = [0.3, 0.0, 1.0]
    a, b, c = 1.0, 1.0, 1.5
    shape = np.diag([b**2 + c**2, a**2 + c**2, a**2 + b**2]) / 12
    loaded = arm.with_payload(800.0, com=com, inertia=800.0 * shape)
    q_start, q_end = np.radians([0, 0, -30, 60, -30, 0, 0]), np.radians([60, 20, -60, 100, -40, 20, 30])
    motion = trajectory.quintic(q_start, q_end, vmax=VMAX)
    ground = {"preset": "earth", "direction": [-1, 0, 0]}
    return dict(arm=arm, com=com, shape=shape, loaded=loaded, q_start=q_start, q_end=q_end, motion=motion,
                ground=ground)


def test_10_the_drives_and_the_fastest_quintic(site):
    arm, motion = site["arm"], site["motion"]
    assert [arm.evaluate(limit.effort) for limit in arm.limits] == EFFORT
    assert np.isclose(motion.duration, 15 / 8 * np.radians(60) / VMAX)
    peak_rate = np.abs(motion.qd).max(axis=0)
    assert peak_rate.max() <= VMAX and peak_rate[0] > 0.999 * VMAX     # joint 1 just reaches its rate limit
    assert np.allclose(motion.qd[[0, -1]], 0) and np.allclose(motion.qdd[[0, -1]], 0)


def test_10_in_orbit_every_newton_metre_is_inertia(site):
    loaded, motion = site["loaded"], site["motion"]
    report = sd.check_task(loaded, motion, gravity="orbit")
    assert report.feasible and report.worst.joint == 3
    orbit = loaded.with_gravity("orbit")
    k = report.joints[2].worst
    M_qdd = sd.mass_matrix(orbit, motion.q[k]) @ motion.qdd[k]
    V = sd.coriolis_centrifugal(orbit, motion.q[k], motion.qd[k])
    G = sd.gravity_torques(orbit, motion.q[k])
    assert np.isclose(M_qdd[2] + V[2] + G[2], report.tau[k, 2]) and abs(G[2]) < 0.1
    assert abs(V[2]) > abs(M_qdd[2])                          # the text: the larger part is V, not M qdd
    assert all(abs(j.parts["gravity"]) < 1e-3 * j.peak for j in report.joints)
    bare = sd.check_task(site["arm"], motion, gravity="orbit")
    assert all(lj.peak > bj.peak for lj, bj in zip(report.joints, bare.joints))


def test_10_on_earth_the_weight_breaks_the_limits_and_the_floor_test_works(site):
    loaded, motion, ground, q_start = site["loaded"], site["motion"], site["ground"], site["q_start"]
    on_earth = sd.check_task(loaded, motion, gravity=ground)
    assert not on_earth.feasible
    assert all(j.parts["gravity"] ** 2 > 0.99 * sum(v ** 2 for v in j.parts.values())
               for j in on_earth.joints if not j.ok)
    holding = sd.gravity_torques(site["arm"].with_gravity(ground), q_start)
    assert np.abs(holding).max() > 50 * max(EFFORT)           # it could not even hold itself

    q_flat_end = q_start.copy()
    q_flat_end[2:5] = site["q_end"][2:5]
    flat = trajectory.quintic(q_start, q_flat_end, vmax=VMAX)
    floor = sd.check_task(loaded, flat, gravity=ground)
    space = sd.check_task(loaded, flat, gravity="zero")
    assert np.allclose(floor.tau[:, [2, 3, 4]], space.tau[:, [2, 3, 4]], atol=1e-6)
    assert all(floor.joints[i].peak > 10 * EFFORT[i] for i in (0, 1, 5))


def test_10_the_heaviest_payload_is_the_bisection_of_check_task(site):
    arm, motion, com, shape, ground = site["arm"], site["motion"], site["com"], site["shape"], site["ground"]
    in_orbit = sd.max_payload(arm, motion, com=com, shape=shape, gravity="orbit")
    on_ground = sd.max_payload(arm, motion, com=com, shape=shape, gravity=ground)

    def fits(mass, gravity):
        heavy = arm.with_payload(mass, com=com, inertia=mass * shape)
        return sd.check_task(heavy, motion, gravity=gravity).feasible

    low, high = 0.0, 10_000.0
    for _ in range(50):
        middle = 0.5 * (low + high)
        low, high = (middle, high) if fits(middle, "orbit") else (low, middle)
    assert abs(low - in_orbit.mass) < 1e-6 * in_orbit.mass
    assert in_orbit.joint == 3 and 800.0 < in_orbit.mass
    assert on_ground.mass is None and not fits(0.0, ground)


def test_10_where_the_centre_of_mass_sits(site):
    arm, motion, shape = site["arm"], site["motion"], site["shape"]

    def heaviest(com):
        return sd.max_payload(arm, motion, com=com, shape=shape, gravity="orbit").mass

    def com_path(com):
        T = sd.forward_kinematics(arm, motion.q)
        points = T[:, :3, 3] + T[:, :3, :3] @ np.asarray(com, dtype=float)
        return float(np.linalg.norm(np.diff(points, axis=0), axis=1).sum())

    assert all(np.diff([heaviest([0, 0, d]) for d in np.linspace(0, 3, 16)]) < 0)   # outward: always lighter
    assert heaviest([0, 2, 0]) > heaviest([0, 0, 0]) > heaviest([0, -2, 0])
    assert com_path([0, 2, 0]) < com_path([0, 0, 0]) < com_path([0, -2, 0])


def test_10_the_2r_arm_on_four_worlds():
    planar = sd.load_robot("planar_2r")
    rates = [planar.evaluate(limit.velocity) for limit in planar.limits]
    accelerations = [planar.evaluate(limit.acceleration) for limit in planar.limits]
    lift = trajectory.quintic(np.radians([-90, 0]), np.radians([0, 0]), 2.0, vmax=rates, amax=accelerations)
    worlds = ["earth", "moon", "mars", "orbit"]
    assert sd.check_task(planar.with_payload(2.5), lift, gravity=worlds).feasible
    heaviest = sd.max_payload(planar, lift, gravity=worlds)
    masses = [heaviest[w].mass for w in worlds]
    assert masses[0] < masses[2] < masses[1] < masses[3]      # earth < mars < moon < orbit
    assert heaviest["earth"].time == lift.t[-1] and heaviest["mars"].time == lift.t[-1]   # holding, at the end
    assert heaviest["moon"].time < 1.0 and heaviest["orbit"].time < 1.0                  # accelerating


def test_10_exercise_1_joint_2_limits_the_bent_path():
    planar = sd.load_robot("planar_2r")
    bent = trajectory.quintic(np.radians([-90, 90]), np.radians([0, 90]), 3.0)
    limit = sd.max_payload(planar, bent, gravity="earth")
    held = sd.check_task(planar.with_payload(limit.mass), bent, gravity="earth")
    assert limit.joint == 2 and abs(held.joints[1].peak - 20) < 1e-9 and held.joints[0].peak < 40


def test_10_exercise_2_twice_as_slow_in_zero_gravity(site):
    arm, loaded, motion, com, shape = site["arm"], site["loaded"], site["motion"], site["com"], site["shape"]
    fast = sd.max_payload(arm, motion, com=com, shape=shape)  # zero gravity (the file's)
    slow_motion = trajectory.quintic(site["q_start"], site["q_end"], 2 * motion.duration)
    slow = sd.max_payload(arm, slow_motion, com=com, shape=shape)
    j, k = slow.joint - 1, slow.worst
    state = (motion.q[k], motion.qd[k], motion.qdd[k])
    slow_state = (slow_motion.q[k], slow_motion.qd[k], slow_motion.qdd[k])
    assert np.allclose(sd.inverse_dynamics(loaded, *slow_state), sd.inverse_dynamics(loaded, *state) / 4)
    a_k = sd.inverse_dynamics(arm.with_payload(0, com=com), *state)[j]                     # the arm itself
    b_k = sd.inverse_dynamics(arm.with_payload(1, com=com, inertia=shape), *state)[j] - a_k  # per kg
    assert np.isclose(slow.mass, (4 * EFFORT[j] * np.sign(b_k) - a_k) / b_k)               # (4E - a) / b
    assert slow.joint == fast.joint and 4 * fast.mass < slow.mass < 5 * fast.mass


# --- 11 · Motion and control ------------------------------------------------------------------------------

KP, KD = 400.0, 40.0


@pytest.fixture(scope="module")
def control():
    """Notebook 11's arm, payload, reference and the runs of its sections 3-5."""
    arm = sd.load_robot("planar_2r")
    loaded = arm.with_payload(0.5)
    move = trajectory.quintic([0.0, 0.0], np.radians([90.0, 90.0]), 2.0)
    t_run = np.linspace(0.0, 3.0, 301)

    def track(model, robot):
        controller = computed_torque(model, move, KP, KD)
        run = simulate(robot, (0.0, 3.0), q0=move.q[0], qd0=move.qd[0], torques=controller, t_eval=t_run)
        return run, controller.reference_at(run.t)[0] - run.q

    return dict(arm=arm, loaded=loaded, move=move, t=t_run, track=track,
                exact=track(arm, arm), stale=track(arm, loaded), updated=track(loaded, loaded))


def test_11_released_arm_conserves_energy_and_friction_only_takes_it_out():
    arm = sd.load_robot("planar_2r")
    times = np.linspace(0.0, 4.0, 401)
    free = simulate(arm, (0.0, 4.0), q0=[0.0, 0.0], t_eval=times)
    assert np.all(free.work == 0) and np.all(free.friction_work == 0)
    assert np.abs(free.energy_balance).max() < 1e-6 * free.kinetic_energy.max()

    mapping = sd.robot_to_mapping(arm)
    for joint in mapping["joints"]:
        joint["friction"] = {"viscous": 0.1}
    damped = simulate(sd.load_robot(mapping), (0.0, 4.0), q0=[0.0, 0.0], t_eval=times)
    lost = damped.energy[0] - damped.energy
    assert np.abs(lost - damped.friction_work).max() < 1e-6 * damped.kinetic_energy.max()
    assert np.all(np.diff(damped.friction_work) >= 0)


def test_11_the_exact_model_tracks_and_the_updated_one_too(control):
    exact, e_exact = control["exact"]
    assert np.abs(e_exact).max() < 1e-6
    assert np.abs(exact.energy_balance).max() < 1e-6 * exact.kinetic_energy.max()
    assert np.abs(control["updated"][1]).max() < 1e-6


def test_11_the_stale_model_settles_at_the_missing_weight(control):
    arm, loaded = control["arm"], control["loaded"]
    stale, e_stale = control["stale"]
    assert np.abs(e_stale).max() > 1e-2                      # over half a degree: visible
    q_end = stale.q[-1]
    predicted = np.linalg.solve(KP * sd.mass_matrix(arm, q_end),
                                sd.gravity_torques(loaded, q_end) - sd.gravity_torques(arm, q_end))
    assert np.allclose(e_stale[-1], predicted, rtol=1e-2)
    # the exercise module's run is the notebook's
    assert np.allclose(nb11.stale_error("earth"), e_stale, atol=1e-9)


def test_11_section_4_the_signs_the_text_states(control):
    """Joint 2 lags (positive error) while the arm accelerates, and its error is negative from 1.1 s to the
    end; joint 1's error is negative while joint 2 lags (it runs ahead), its largest is negative, and it
    ends small and negative."""
    t, e = control["t"], np.degrees(control["stale"][1])
    e1, e2 = e[:, 0], e[:, 1]
    early = t < 0.8
    assert e2[early].max() > 9.0 and t[np.argmax(e2)] < 0.5            # about 10 deg at 0.4 s
    assert np.all(e2[t >= 1.15] < 0)                                   # negative from about 1.1 s on
    assert np.all(e1[(t > 0.05) & early] < 0)                          # joint 1 runs ahead while joint 2 lags
    assert e1[np.argmax(np.abs(e1))] < -1.5 and t[np.argmax(np.abs(e1))] < 0.6   # about -1.6 deg at 0.5 s
    assert -0.5 < e1[-1] < 0 and abs(e1[-1]) < 0.1 * abs(e2[-1])
    # the coupling the text names: M_model[0, 1] > 0 along the reference
    M = sd.mass_matrix(control["arm"], control["move"].q)
    assert np.all(M[:, 0, 1] > 0)


def test_11_section_5_earth_and_moon(control):
    arm, loaded, track = control["arm"], control["loaded"], control["track"]
    e_earth = control["stale"][1]
    e_moon = track(arm.with_gravity("moon"), loaded.with_gravity("moon"))[1]
    updated_moon = track(loaded.with_gravity("moon"), loaded.with_gravity("moon"))[1]
    assert np.abs(e_earth).max() > 2 * np.abs(e_moon).max()            # larger on Earth
    ratio = np.abs(e_earth[-1]).max() / np.abs(e_moon[-1]).max()
    assert abs(ratio - 9.81 / 1.62) < 0.1 * 9.81 / 1.62                 # holding: about a sixth on the Moon
    peak_ratio = np.abs(e_earth).max() / np.abs(e_moon).max()
    assert 2.4 < peak_ratio < 2.9                                       # "about 2.6 at the peak"
    assert np.abs(updated_moon).max() < 1e-6


def test_11_exercise_1_without_gravity_an_error_while_moving_none_when_holding():
    e = np.degrees(nb11.stale_error("zero"))
    assert np.abs(e[:201]).max() > 1.0                                  # the payload's inertia, while moving
    assert np.abs(e[-1]).max() < 1e-3                                   # no weight, no holding offset
    assert nb11.holding_error("zero") == pytest.approx([0.0, 0.0], abs=1e-12)


def test_11_exercise_2_the_holding_error_on_mars(control):
    arm, loaded, track = control["arm"], control["loaded"], control["track"]
    mars_model, mars_arm = arm.with_gravity("mars"), loaded.with_gravity("mars")
    stale_mars, e_mars = track(mars_model, mars_arm)
    q_held = stale_mars.q[-1]
    settled = np.linalg.solve(KP * sd.mass_matrix(mars_model, q_held),
                              sd.gravity_torques(mars_arm, q_held) - sd.gravity_torques(mars_model, q_held))
    assert np.allclose(e_mars[-1], settled, rtol=1e-2, atol=1e-5)
    e_moon = track(arm.with_gravity("moon"), loaded.with_gravity("moon"))[1]
    assert np.abs(e_moon[-1]).max() < np.abs(e_mars[-1]).max() < np.abs(control["stale"][1][-1]).max()
    # at the reference's end pose joint 1's holding error is zero by physics: the expected answer is exact
    q_hold = np.radians([90.0, 90.0])
    raw = np.linalg.solve(KP * sd.mass_matrix(mars_model, q_hold),
                          sd.gravity_torques(mars_arm, q_hold) - sd.gravity_torques(mars_model, q_hold))
    assert abs(raw[0]) < 1e-12 * abs(raw[1])
    expected = nb11.holding_error("mars")
    assert expected[0] == 0.0 and np.isclose(expected[1], np.degrees(raw[1]), rtol=1e-12)
