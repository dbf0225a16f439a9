"""spacedyn.simulate: the fixed-base simulator against physics and closed forms, and computed-torque control."""

import functools
import math

import numpy as np
import pytest

import spacedyn as sd
from spacedyn import trajectory as tj
from spacedyn.applications.simulate import (
    ComputedTorque,
    Trajectory,
    computed_torque,
    kinetic_energy,
    potential_energy,
    simulate,
)

G_EARTH = 9.81   # planar_2r's g [m/s^2]


@functools.lru_cache(maxsize=None)
def arm():
    return sd.load_robot("planar_2r")


def with_friction(viscous=0.0, coulomb=0.0):
    """planar_2r with joint friction on both joints, from its own mapping."""
    mapping = sd.robot_to_mapping(arm())
    for joint in mapping["joints"]:
        joint["friction"] = {"viscous": viscous, "coulomb": coulomb}
    return sd.load_robot(mapping)


def pendulum(mass=2.0, length=0.4, inertia=0.01, g=G_EARTH):
    """One revolute joint, a body of ``inertia`` [kg m^2] about its centre of mass ``length`` [m] from the axis."""
    return sd.load_robot({
        "name": "pendulum", "gravity": [0, -g, 0],
        "joints": [{"type": "revolute", "a": 0, "alpha": 0, "d": 0, "theta": 0, "mass": mass,
                    "com": [length, 0, 0], "inertia": {"xx": 0, "yy": inertia, "zz": inertia}}],
    })


def relative(balance, run):
    """|energy balance| against the energy the motion exchanges (peak kinetic energy)."""
    return float(np.abs(balance).max() / np.abs(run.kinetic_energy).max())


# --------------------------------------------------------------------------------------------- energy

@functools.lru_cache(maxsize=None)
def released(robot_name="bare"):
    robot = {"bare": arm(), "viscous": with_friction(viscous=0.1),
             "payload": arm().with_payload(0.7, com=[0.05, 0.02, 0])}[robot_name]
    return simulate(robot, (0.0, 3.0), [0.0, 0.0], t_eval=np.linspace(0.0, 3.0, 301))


def test_the_2r_released_from_horizontal_conserves_energy():
    run = released()
    assert isinstance(run, Trajectory) and run.q.shape == (301, 2) and run.tau.shape == (301, 2)
    assert np.allclose(run.t, np.linspace(0, 3, 301))
    assert run.kinetic_energy.max() > 5                         # it really falls and swings
    assert np.all(run.work == 0) and np.all(run.friction_work == 0) and run.wrench_work is None and run.f_ext is None
    assert relative(run.energy_balance, run) < 1e-6
    assert relative(run.energy - run.energy[0], run) < 1e-6      # no drive, no friction: KE + PE constant
    # PE starts at 0 (horizontal: every centre of mass at y = 0) and the arm falls below it.
    assert abs(run.potential_energy[0]) < 1e-12 and run.potential_energy.min() < -5


def test_the_payload_counts_in_the_energies():
    run = released("payload")
    assert relative(run.energy_balance, run) < 1e-6
    bare_pe = potential_energy(arm(), run.q)
    assert not np.allclose(bare_pe, run.potential_energy)       # the payload's weight is in PE


def test_viscous_friction_dissipates_exactly_the_friction_work():
    run = released("viscous")
    loss = run.energy[0] - run.energy                             # mechanical energy lost [J]
    assert run.friction_work[-1] > 1.0 and np.all(np.diff(run.friction_work) >= 0)
    assert np.abs(loss - run.friction_work).max() < 1e-6 * run.kinetic_energy.max()
    assert relative(run.energy_balance, run) < 1e-6
    # The integrated friction work is the integral of viscous qd^2 (checked on the samples).
    power = 0.1 * (run.qd ** 2).sum(axis=1)
    trapezoid = np.concatenate([[0], np.cumsum(np.diff(run.t) * (power[1:] + power[:-1]) / 2)])
    assert np.allclose(trapezoid, run.friction_work, rtol=1e-3, atol=1e-4)


def test_coulomb_friction_work_is_positive_and_balances():
    robot = with_friction(viscous=0.02, coulomb=0.05)
    run = simulate(robot, (0.0, 0.6), [0.0, 0.0], t_eval=np.linspace(0, 0.6, 61))   # still falling: qd != 0
    assert run.friction_work[-1] > 0 and np.all(np.diff(run.friction_work) >= 0)
    assert relative(run.energy_balance, run) < 1e-6


def test_drive_and_wrench_work_enter_the_balance():
    f_ext = [0.0, -3.0, 0.0, 0.0, 0.0, 0.2]          # the tool presses down on the environment, and twists
    run = simulate(arm(), (0.0, 2.0), [0.3, -0.4], [0.5, 0.0], torques=lambda t, q, qd: [6 * np.cos(2 * t), 1.0],
                   f_ext=f_ext, t_eval=np.linspace(0, 2, 101))
    assert abs(run.work[-1]) > 0.1 and abs(run.wrench_work[-1]) > 0.1
    assert run.f_ext.shape == (101, 6) and np.allclose(run.f_ext, f_ext)
    assert np.allclose(run.tau[:, 0], 6 * np.cos(2 * run.t)) and np.allclose(run.tau[:, 1], 1.0)
    assert relative(run.energy_balance, run) < 1e-6
    # The balance needs every term: without the wrench work it is off.
    assert np.abs(run.energy_balance - run.wrench_work).max() > 0.1
    # qdd is the forward dynamics of the stored state.
    k = 37
    assert np.allclose(run.qdd[k], sd.forward_dynamics(arm(), run.q[k], run.qd[k], run.tau[k], f_ext))


def test_potential_energy_gradient_is_the_gravity_torque_and_kinetic_energy_is_half_qd_M_qd():
    robot = arm().with_payload(0.8, com=[0.03, -0.02, 0.01], inertia=np.diag([1e-3, 2e-3, 3e-3]).tolist())
    rng = np.random.default_rng(3)
    for q in rng.uniform(-np.pi, np.pi, (5, 2)):
        h = 1e-6
        gradient = [(potential_energy(robot, q + h * e) - potential_energy(robot, q - h * e)) / (2 * h)
                    for e in np.eye(2)]
        assert np.allclose(gradient, sd.gravity_torques(robot, q), atol=1e-7)
    q, qd = rng.uniform(-np.pi, np.pi, (4, 2)), rng.normal(size=(4, 2))
    M = sd.mass_matrix(robot, q)
    assert np.allclose(kinetic_energy(robot, q, qd), [0.5 * v @ m @ v for v, m in zip(qd, M)])
    assert potential_energy(robot, q).shape == (4,) and np.ndim(potential_energy(robot, q[0])) == 0


# --------------------------------------------------------------------------------------------- closed forms

def test_holding_torque_equal_to_gravity_keeps_the_arm_still():
    q0 = np.array([0.3, -0.5])
    hold = sd.gravity_torques(arm(), q0)
    run = simulate(arm(), (0.0, 2.0), q0, torques=hold, t_eval=np.linspace(0, 2, 21))
    assert np.abs(run.qd).max() < 1e-9 and np.abs(run.q - q0).max() < 1e-9
    assert np.allclose(run.tau, hold)
    released_ = simulate(arm(), (0.0, 2.0), q0, t_eval=np.linspace(0, 2, 21))   # without it, it falls
    assert np.abs(released_.qd).max() > 1


def test_small_angle_period_of_a_pendulum():
    mass, length, inertia = 2.0, 0.4, 0.01
    robot = pendulum(mass, length, inertia)
    I_pivot = inertia + mass * length ** 2
    period = 2 * math.pi * math.sqrt(I_pivot / (mass * G_EARTH * length))
    t_end = 5.2 * period
    run = simulate(robot, (0.0, t_end), [-math.pi / 2 + 1e-3], t_eval=np.linspace(0, t_end, 5201))
    x = run.q[:, 0] + math.pi / 2                                 # angle from hanging straight down
    down = np.flatnonzero((x[:-1] > 0) & (x[1:] <= 0))           # downward zero crossings
    crossings = run.t[down] + (run.t[down + 1] - run.t[down]) * x[down] / (x[down] - x[down + 1])
    assert len(crossings) == 5
    measured = np.diff(crossings).mean()
    assert abs(measured / period - 1) < 1e-6                      # amplitude 1e-3 rad: correction ~6e-8
    assert abs(x.max() - 1e-3) < 1e-9                             # and the amplitude stays


# --------------------------------------------------------------------------------------------- control

MOVE = tj.quintic([0.0, 0.0], np.radians([90.0, 90.0]), 2.0)
KP, KD = 400.0, 40.0
PAYLOAD = 0.5   # kg, at the tool


def tracking(model, simulated, reference=MOVE, t_end=3.0):
    controller = computed_torque(model, reference, KP, KD)
    run = simulate(simulated, (0.0, t_end), reference.q[0], reference.qd[0], torques=controller,
                   t_eval=np.linspace(0.0, t_end, 151))
    q_ref = controller.reference_at(run.t)[0]
    return np.abs(q_ref - run.q).max(), run, controller


def test_computed_torque_with_the_exact_model_tracks_a_quintic():
    error, run, controller = tracking(arm(), arm())
    assert isinstance(controller, ComputedTorque)
    assert error < 1e-6
    assert np.allclose(run.q[-1], np.radians([90, 90]), atol=1e-6)
    assert relative(run.energy_balance, run) < 1e-6
    # The controller is the model's inverse dynamics of the commanded acceleration.
    q, qd = np.array([0.2, 0.1]), np.array([0.3, -0.2])
    q_ref, qd_ref, qdd_ref = controller.reference_at(0.7)
    command = qdd_ref + KD * (qd_ref - qd) + KP * (q_ref - q)
    M, V = sd.mass_matrix(arm(), q), sd.coriolis_centrifugal(arm(), q, qd)
    expected = M @ command + V + sd.gravity_torques(arm(), q) + sd.friction_torques(arm(), qd)
    assert np.allclose(controller(0.7, q, qd), expected)


@pytest.mark.parametrize("gravity", ["earth", "moon"])
def test_a_stale_model_leaves_an_error_that_updating_the_model_removes(gravity):
    bare = arm().with_gravity(gravity)
    loaded = arm().with_payload(PAYLOAD).with_gravity(gravity)
    stale, _, _ = tracking(bare, loaded)
    updated, _, _ = tracking(loaded, loaded)
    assert stale > 1e-2                                           # over half a degree
    assert updated < 1e-6


def test_the_stale_model_costs_more_on_earth_than_on_the_moon():
    errors = {g: tracking(arm().with_gravity(g), arm().with_payload(PAYLOAD).with_gravity(g))[0]
              for g in ("earth", "moon")}
    assert errors["earth"] > 2 * errors["moon"]


def test_a_reference_given_as_samples_is_interpolated_and_held_after_its_end():
    fine = MOVE.sample(np.linspace(0, 2, 401))
    logged = tj.from_samples(fine.t, fine.q, fine.qd, fine.qdd)
    error, run, controller = tracking(arm(), arm(), reference=logged, t_end=2.5)
    assert error < 1e-6
    q_ref, qd_ref, qdd_ref = controller.reference_at(1.234)
    exact = MOVE.sample(1.234)
    assert np.allclose(q_ref, exact.q, atol=1e-9) and np.allclose(qd_ref, exact.qd, atol=1e-6)
    after = controller.reference_at(np.array([2.0, 2.5, 10.0]))
    assert np.allclose(after[0], np.radians([90, 90])) and np.allclose(after[1:], 0)
    before = computed_torque(arm(), MOVE, KP, KD).reference_at(-1.0)
    assert np.allclose(before[0], 0) and np.allclose(before[1], 0)


def test_a_callable_reference():
    def reference(t):
        return np.array([0.1 * t, 0.0]), np.array([0.1, 0.0]), np.zeros(2)

    error, _, _ = tracking(arm(), arm(), reference=tj.quintic([0, 0], [0.1, 0], 1.0), t_end=1.0)
    controller = computed_torque(arm(), reference, 100, 20)
    run = simulate(arm(), (0.0, 1.0), [0, 0], [0.1, 0], torques=controller, t_eval=[0.0, 0.5, 1.0])
    assert error < 1e-6 and np.allclose(run.q[:, 0], [0, 0.05, 0.1], atol=1e-6)


# --------------------------------------------------------------------------------------------- bad inputs

def test_a_free_floating_robot_is_refused_with_a_pointer_to_simulate_floating():
    robot = sd.load_robot("canadarm2_on_spacecraft")
    with pytest.raises(ValueError, match="free-floating.*simulate_floating"):
        simulate(robot, (0, 1), np.zeros(7))


@pytest.mark.parametrize("kwargs, match", [
    ({"q0": [0, 0, 0]}, r"q0 has shape \(3,\); expected \(2,\)"),
    ({"qd0": [0]}, r"qd0 has shape \(1,\); expected \(2,\)"),
    ({"q0": [0, np.nan]}, "q0 holds non-finite"),
    ({"torques": [1, 2, 3]}, r"torques has shape \(3,\); expected \(2,\)"),
    ({"torques": lambda t, q, qd: np.zeros(3)}, r"torques\(t, q, qd\) returned shape \(3,\); expected \(2,\)"),
    ({"torques": lambda t, q, qd: [np.inf, 0]}, "non-finite"),
    ({"f_ext": [0, -5, 0]}, r"f_ext has shape \(3,\); expected \(6,\)"),
    ({"t_span": (1, 0)}, "t1 > t0"),
    ({"t_span": (0, 1, 2)}, "two finite times"),
    ({"t_eval": [0.5, 2.0]}, "within t_span"),
    ({"t_eval": [0.5, 0.2]}, "strictly increasing"),
    ({"rtol": 0}, "rtol must be a positive"),
    ({"max_step": -1}, "max_step must be a positive"),
])
def test_bad_simulation_inputs_raise_clear_value_errors(kwargs, match):
    args = {"t_span": (0, 1), "q0": [0, 0]}
    args.update(kwargs)
    with pytest.raises(ValueError, match=match):
        simulate(arm(), args.pop("t_span"), args.pop("q0"), **args)


def test_a_symbolic_robot_is_refused():
    with pytest.raises(TypeError, match="numeric"):
        simulate(arm().symbolic(), (0, 1), [0, 0])


def test_a_massless_chain_is_refused():
    robot = pendulum(mass=0.0, inertia=0.0)
    with pytest.raises(ValueError, match="not positive definite"):
        simulate(robot, (0, 1), [0.0])


@pytest.mark.parametrize("args, match", [
    ((MOVE, [1, 2, 3], 20), r"kp has shape \(3,\)"),
    ((MOVE, -1, 20), "kp must be finite and >= 0"),
    ((MOVE, 100, [np.nan, 1]), "kd must be finite"),
    ((tj.quintic([0, 0, 0], [1, 1, 1], 1.0), 100, 20), "the reference has 3 joints; the model has 2"),
    (("quintic", 100, 20), "reference must be a spacedyn.trajectory.Motion"),
])
def test_bad_controller_inputs_raise_clear_value_errors(args, match):
    with pytest.raises(ValueError, match=match):
        computed_torque(arm(), *args)


def test_a_controller_for_another_arm_is_caught_before_the_solver_runs():
    controller = computed_torque(pendulum(), tj.quintic([0], [1], 1.0), 100, 20)
    with pytest.raises(ValueError):
        simulate(arm(), (0, 1), [0, 0], torques=controller)
