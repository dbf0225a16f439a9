"""What notebooks 12 (identification) and 13 (an arm from its URDF) show and claim, computed through the
library and asserted here (the notebooks print it; they assert nothing)."""

from __future__ import annotations

import warnings
from dataclasses import replace

import mujoco
import numpy as np
import pinocchio as pin
import pytest
from support.robots import load_quietly

import spacedyn as sd

# ------------------------------------------------------------------------------------------------
# 12: the experiment of the notebook, with the same seeds in the same order
# ------------------------------------------------------------------------------------------------

PAYLOAD_COM = (0.02, -0.01, 0.12)
PAYLOAD_INERTIA = np.array([[0.02, 0.001, 0], [0.001, 0.025, 0.002], [0, 0.002, 0.012]])


@pytest.fixture(scope="module")
def experiment():
    puma = load_quietly("puma560")
    motion = sd.excitation_trajectory(puma, period=6, harmonics=3, samples=150, candidates=6, iterations=80)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)  # the PUMA's link 1, shown in the notebook
        truth = puma.with_payload(2.5, com=PAYLOAD_COM, inertia=PAYLOAD_INERTIA)
    rng = np.random.default_rng(0)
    measured = sd.inverse_dynamics(truth, motion.q, motion.qd, motion.qdd) + 0.05 * rng.standard_normal((151, 6))
    poor = sd.trajectory.quintic([0, -0.5, 0.5, 0, 0.3, 0], [0.8, -0.2, 0.9, 0.5, 0.8, 0.6], duration=6, samples=151)
    measured_poor = sd.inverse_dynamics(truth, poor.q, poor.qd, poor.qdd) + 0.05 * rng.standard_normal(poor.q.shape)
    return {"puma": puma, "motion": motion, "truth": truth, "measured": measured, "poor": poor,
            "measured_poor": measured_poor}


def test_12_the_regressor_times_pi_is_the_recursion():
    arm = sd.load_robot("planar_2r")
    rng = np.random.default_rng(5)
    for q, qd, qdd in rng.uniform(-2, 2, (10, 3, 2)):
        np.testing.assert_allclose(sd.regressor(arm, q, qd, qdd) @ arm.standard_parameters(),
                                   sd.inverse_dynamics(arm, q, qd, qdd), rtol=1e-12, atol=1e-12)


def test_12_base_parameter_counts(experiment):
    arm = sd.load_robot("planar_2r")
    assert len(sd.base_parameters(arm)) == 6
    assert len(sd.base_parameters(arm.with_gravity("zero"))) == 4  # exercise 12.2's answer
    assert len(sd.base_parameters(experiment["puma"], symbolic=False)) == 36
    assert len(sd.parameter_names(experiment["puma"])) == 60


def test_12_the_puma_file_warns_of_link_1_only():
    with warnings.catch_warnings(record=True) as said:
        warnings.simplefilter("always")
        sd.load_robot("puma560")
    assert [str(w.message) for w in said] == [
        "robots/puma560.yaml: joints[0] (joint 1).inertia: principal moments 0, 0, 0.35 kg m^2 break the triangle "
        "inequality (no real body has them); accepted as given"]


def test_12_the_payload_is_found_within_its_standard_deviations(experiment):
    est = sd.identify_payload(experiment["puma"], experiment["motion"], experiment["measured"])
    assert abs(est.mass - 2.5) < 4 * est.mass_std
    assert np.all(np.abs(est.com - PAYLOAD_COM) < 4 * est.com_std)
    assert abs(est.inertia[2, 2] - 0.012) < 4 * est.inertia_std[2, 2]


def test_12_a_poor_trajectory_is_far_worse_conditioned_and_misses_the_inertia(experiment):
    est = sd.identify_payload(experiment["puma"], experiment["motion"], experiment["measured"])
    bad = sd.identify_payload(experiment["puma"], experiment["poor"], experiment["measured_poor"])
    assert bad.condition_number > 100 * est.condition_number
    assert np.abs(bad.inertia - PAYLOAD_INERTIA).max() > 100 * np.abs(est.inertia - PAYLOAD_INERTIA).max()


def test_12_the_filter_warning_names_a_window_that_passes(experiment):
    puma, truth, motion = experiment["puma"], experiment["truth"], experiment["motion"]
    t = np.arange(0, 6, 0.004)
    logged = motion.sample(t)
    rng = np.random.default_rng(1)
    q_log = logged.q + 1e-5 * rng.standard_normal(logged.q.shape)
    tau_log = sd.inverse_dynamics(truth, logged.q, logged.qd, logged.qdd) + 0.05 * rng.standard_normal(logged.q.shape)
    with pytest.warns(sd.IdentificationWarning) as said:
        sd.identify_payload(puma, (t, q_log), tau_log, window=0.1)
    window = said[0].message.window
    assert window is not None and window < 0.1
    with warnings.catch_warnings():
        warnings.simplefilter("error", sd.IdentificationWarning)
        sd.identify_payload(puma, (t, q_log), tau_log, window=window)


@pytest.fixture(scope="module")
def fits(experiment):
    """Notebook 12's section 6: both fits of the whole arm from the neutral guess, on both motions."""
    puma, truth = experiment["puma"], experiment["truth"]
    neutral = np.zeros(len(sd.parameter_names(puma)))
    unseen = np.random.default_rng(2).uniform(-np.pi, np.pi, (3, 200, 6))
    tau_unseen = sd.inverse_dynamics(truth, *unseen)
    out = {}
    for label, log, tau in (("rich", experiment["motion"], experiment["measured"]),
                            ("poor", experiment["poor"], experiment["measured_poor"])):
        with warnings.catch_warnings(record=True) as said:
            warnings.simplefilter("always")
            for kind in ("ordinary", "consistent"):
                fit = sd.identify(puma, log.q, log.qd, log.qdd, tau, consistent=(kind == "consistent"), prior=neutral)
                unseen_error = np.sqrt(np.mean((sd.regressor(puma, *unseen) @ fit.standard - tau_unseen) ** 2, axis=0))
                exact = sd.inverse_dynamics(truth, log.q, log.qd, log.qdd)
                seen_error = np.linalg.norm(sd.regressor(puma, log.q, log.qd, log.qdd) @ fit.standard - exact)
                out[label, kind] = {"fit": fit, "unseen": unseen_error.max(), "seen": seen_error}
        out[label, "warnings"] = [str(w.message) for w in said]
    return out


def test_12_on_the_rich_motion_the_consistent_fit_is_a_little_closer_and_physical(fits):
    ordinary, consistent = fits["rich", "ordinary"], fits["rich", "consistent"]
    assert consistent["unseen"] < ordinary["unseen"] < 1.15 * consistent["unseen"]   # "about 6 % closer"
    assert ordinary["unseen"] < 0.05 / 2                                              # "a third of the noise"
    assert consistent["fit"].unphysical_bodies() == []
    assert ordinary["fit"].unphysical_bodies() == [1, 2, 3, 4, 5]
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", sd.RobotFileWarning)  # link 1's triangle inequality: warned, accepted
        with pytest.raises(sd.RobotFileError):                # "could not be saved as a robot file"
            ordinary["fit"].updated_robot()
    assert fits["rich", "warnings"] == []


def test_12_on_the_poor_motion_the_consistent_fit_is_hundreds_of_times_closer(fits):
    ordinary, consistent = fits["poor", "ordinary"], fits["poor", "consistent"]
    assert ordinary["unseen"] > 1000 and consistent["unseen"] < 10
    assert 300 < ordinary["unseen"] / consistent["unseen"] < 600                     # "about 460 times"
    assert consistent["fit"].unphysical_bodies() == [] and ordinary["fit"].unphysical_bodies()
    assert any("do not excite" in w for w in fits["poor", "warnings"])


@pytest.mark.parametrize("label", ["rich", "poor"])
def test_12_the_consistent_fit_is_never_farther_in_the_metric_of_the_data(fits, label):
    # the projection onto a convex set holding the truth: the torques along the identification motion
    assert fits[label, "consistent"]["seen"] <= fits[label, "ordinary"]["seen"] * (1 + 1e-6)


def test_12_the_truths_base_values_belong_to_possible_bodies(experiment):
    puma, truth, motion = experiment["puma"], experiment["truth"], experiment["motion"]
    exact = sd.inverse_dynamics(truth, motion.q, motion.qd, motion.qdd)
    fit = sd.identify(puma, motion.q, motion.qd, motion.qdd, exact, consistent=True,
                      prior=np.zeros(len(sd.parameter_names(puma))))
    target = fit.base(truth.standard_parameters())
    assert fit.unphysical_bodies() == []
    np.testing.assert_allclose(fit.values, target, atol=1e-4 * np.abs(target).max())


def test_12_link_6s_mass_is_not_identified(fits, experiment):
    updated = fits["rich", "consistent"]["fit"].updated_robot()
    truth_mass = float(experiment["truth"].evaluate(experiment["puma"].links[-1].mass)) + 2.5
    assert abs(float(updated.evaluate(updated.links[-1].mass)) - truth_mass) > 0.1


# ------------------------------------------------------------------------------------------------
# 13: the UR5 from its URDF
# ------------------------------------------------------------------------------------------------

@pytest.fixture(scope="module")
def ur5():
    urdf = sd.urdf.example_robot_urdf("ur5")
    with pytest.warns(sd.RobotFileWarning) as said:
        arm = sd.from_urdf(urdf.read_text(), tip_link="tool0")
    return urdf, arm, [str(w.message) for w in said]


def test_13_the_ur5_warns_of_gazebo_and_transmission_only(ur5):
    _, _, said = ur5
    assert said == ["<urdf text>: 8 top-level <gazebo> elements not read: simulator settings",
                    "<urdf text>: 6 top-level <transmission> elements not read: spacedyn's torques are the joints' "
                    "(no gear ratio or actuator applied)"]


def test_13_the_mount_is_0089_m_up_turned_half_a_revolution(ur5):
    _, arm, _ = ur5
    T0 = sd.forward_kinematics(arm, np.zeros(6)) @ np.linalg.inv(sd.forward_kinematics(replace(arm, mount=None),
                                                                                        np.zeros(6)))
    np.testing.assert_allclose(T0[:3, 3], [0, 0, 0.089159], atol=1e-12)
    np.testing.assert_allclose(T0[:3, :3], np.diag([-1, -1, 1]), atol=1e-12)


def test_13_the_table_has_pinocchios_dynamics(ur5):
    urdf, arm, _ = ur5
    model = pin.buildModelFromUrdf(str(urdf))
    model.gravity.linear = np.array([float(arm.evaluate(g)) for g in arm.gravity])
    data, tool0 = model.createData(), model.getFrameId("tool0")
    rng = np.random.default_rng(0)
    for _ in range(20):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, 6))
        M = pin.crba(model, data, q)
        pin.framesForwardKinematics(model, data, q)
        theirs = {"tau": pin.rnea(model, data, q, qd, qdd), "M": np.triu(M) + np.triu(M, 1).T,
                  "G": pin.computeGeneralizedGravity(model, data, q), "T": data.oMf[tool0].homogeneous,
                  "J": pin.computeFrameJacobian(model, data, q, tool0, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)}
        ours = {"tau": sd.inverse_dynamics(arm, q, qd, qdd), "M": sd.mass_matrix(arm, q),
                "G": sd.gravity_torques(arm, q), "T": sd.forward_kinematics(arm, q), "J": sd.jacobian(arm, q)}
        for key, value in ours.items():
            scale = max(1.0, np.abs(theirs[key]).max())
            assert np.abs(value - theirs[key]).max() < 1e-9 * scale, key


def test_13_mujoco_loads_the_exported_urdf_with_the_same_torques_and_it_comes_back(ur5):
    _, arm, _ = ur5
    text = sd.to_urdf(arm)
    assert text.count("<link ") == 8 and text.count("<joint ") == 7 and "<mesh" not in text
    mj = mujoco.MjModel.from_xml_string(text)
    mj.opt.gravity[:] = [float(arm.evaluate(g)) for g in arm.gravity]
    state = mujoco.MjData(mj)
    rng = np.random.default_rng(4)
    for _ in range(5):
        q, qd, qdd = rng.uniform(-np.pi, np.pi, (3, 6))
        state.qpos[:], state.qvel[:], state.qacc[:] = q, qd, qdd
        mujoco.mj_inverse(mj, state)
        np.testing.assert_allclose(state.qfrc_inverse, sd.inverse_dynamics(arm, q, qd, qdd), rtol=1e-9, atol=1e-9)
    back = sd.from_urdf(text)
    assert sd.robot_to_mapping(back) == sd.robot_to_mapping(arm)
