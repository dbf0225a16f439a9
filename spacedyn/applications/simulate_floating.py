"""Simulation of a free-floating robot: the spacecraft and the arm integrated with scipy's solve_ivp.

Conventions as in :mod:`spacedyn.numeric.floating` (pose, twist, momentum about the system centre of mass).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spacedyn.algorithms.floating_base import IDENTITY_POSE, base_data
from spacedyn.applications.simulate import joint_reference
from spacedyn.backends.dispatch import run, state_rate, unpack_symmetric, warm
from spacedyn.numeric.floating import (
    KERNELS,
    base_inertial_wrench,
    base_twist_from_momentum,
    end_effector_pose,
    floating_forward_dynamics,
    floating_frame_poses,
    floating_kinetic_energy,
    floating_momentum,
    prescribed_joint_motion,
    system_com,
)

_H_BIAS, _FD_W, _RATE = KERNELS["fl_H_bias"], KERNELS["fl_fd_w"], KERNELS["fl_rate"]
#: the keywords of ``solve_ivp`` and its step-size control that pass through; others (``jac``, ``events``,
#: ``args``, ``vectorized``) would act on the simulator's internal state, which is not the user's
SOLVER_OPTIONS = ("max_step", "first_step", "dense_output")


@dataclass
class FloatingTrajectory:
    """A simulated free-floating motion, every array with time first (K samples).

    ``t`` (K,) [s]; ``pose`` (K, 7) [base centre of mass, quaternion xyzw]; ``twist`` (K, 6)
    [v_b; omega_b] and ``twist_dot`` (K, 6), inertial axes; ``q``, ``qd``, ``qdd`` (K, n);
    ``tau`` (K, n) the joint torques (applied, or implied by a prescribed motion); ``base_wrench``
    (K, 6) applied to the spacecraft; ``reaction`` (K, 6) the wrench the arm exerts on the
    spacecraft (moment about the base centre of mass); ``linear_momentum`` P and
    ``angular_momentum`` L about the system centre of mass (K, 3), inertial axes; ``com`` (K, 3)
    the system centre of mass; ``kinetic_energy`` (K,) [J]; ``work`` (K,) [J] done by the joint
    torques since the start, ``base_work`` (K,) [J] by the base wrench (with no friction,
    kinetic_energy - kinetic_energy[0] = work + base_work); ``solution`` scipy's OdeResult.
    """

    robot: object
    t: np.ndarray
    pose: np.ndarray
    twist: np.ndarray
    twist_dot: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    base_wrench: np.ndarray
    reaction: np.ndarray
    linear_momentum: np.ndarray
    angular_momentum: np.ndarray
    com: np.ndarray
    kinetic_energy: np.ndarray
    work: np.ndarray
    base_work: np.ndarray
    solution: object

    @property
    def base_position(self):
        """(K, 3) position of the base centre of mass [m] in {I}."""
        return self.pose[:, :3]

    @property
    def base_quaternion(self):
        """(K, 4) unit quaternion [qx, qy, qz, qw] of the spacecraft in {I}."""
        return self.pose[:, 3:]

    def end_effector_pose(self):
        """(K, 4, 4) tool poses in {I}."""
        return end_effector_pose(self.robot, self.pose, self.q)

    def frame_poses(self):
        """Poses in {I} of {B}, {0}, ..., {n}, {T}: a list of (K, 4, 4), as :func:`floating_frame_poses`."""
        return floating_frame_poses(self.robot, self.pose, self.q)


def _quaternion_rate(quat, omega):
    """d/dt of [x, y, z, w] for the angular velocity ``omega`` in inertial axes: 1/2 (omega, 0) * quat."""
    vec, w = quat[:3], quat[3]
    return np.concatenate([0.5 * (w * omega + np.cross(omega, vec)), [-0.5 * np.dot(omega, vec)]])


def _as_function(value, width, name, arity):
    """None, a constant array or a callable -> a callable returning a (width,) float array."""
    if value is None:
        zero = np.zeros(width)
        return lambda *args: zero
    if callable(value):
        def call(*args):
            out = np.asarray(value(*args[:arity]), dtype=float)
            if out.shape != (width,):
                raise ValueError(f"{name} returned shape {out.shape}; expected ({width},)")
            return out
        return call
    constant = np.asarray(value, dtype=float)
    if constant.shape != (width,):
        raise ValueError(f"{name} has shape {constant.shape}; expected ({width},)")
    return lambda *args: constant


class _Model:
    """H, c and nu_dot of one state (the simulator's hot path), through the one dispatch: compiled kernels
    when there are, else the Python tape."""

    def __init__(self, robot, keys=()):
        self.robot = robot
        for key in keys:               # a simulation is the loop that pays for compiling its kernel
            warm(robot, KERNELS[key])
        self.size = 6 + robot.dof
        self.split = self.size * (self.size + 1) // 2

    def __call__(self, pose, q, twist, qd):
        """(H, c) at the pose (7,) [position, quaternion] and q, twist, qd (module conventions)."""
        out = run(self.robot, _H_BIAS, (pose, q, twist, qd))
        return unpack_symmetric(out[:self.split], self.size), out[self.split:]

    def forward(self, pose, q, twist, qd, tau, wb):
        """nu_dot = H^-1 ([wb; tau] - c): one compiled call (Cholesky in C), else H and c and a solve."""
        return run(self.robot, _FD_W, (pose, q, twist, qd, tau, wb))


def simulate_floating(robot, t_span, q0=None, qd0=None, *, torques=None, joints=None, pose0=None, twist0=None,
                      base_wrench=None, t_eval=None, method="DOP853", rtol=1e-10, atol=1e-12,
                      **solver_options) -> FloatingTrajectory:
    """Simulate the spacecraft and the arm with ``scipy.integrate.solve_ivp``.

    Two ways to drive the arm:

    * ``torques``: joint torques [N m or N], None (zero), a constant (n,) or a callable
      ``torques(t, q, qd) -> (n,)``; the state is the base pose and twist and q, qd, from
      ``q0``, ``qd0`` (default zero);
    * ``joints``: a prescribed joint motion, a :class:`spacedyn.trajectory.Motion` (evaluated exactly
      with its ``sample(t)``, or interpolated if it is given as samples; at rest at its end positions
      outside its times) or a callable ``joints(t) -> (q, qd, qdd)``; the state is the base pose
      and twist, and the torques that the motion needs are returned.

    ``pose0`` (7,) the initial [base centre of mass, quaternion xyzw] (default the origin,
    identity); ``twist0`` (6,) the initial [v_b; omega_b] in inertial axes, by default the one
    that gives the momentum of the robot file's ``base.momentum`` (zero unless given).
    ``base_wrench``: None (free floating), a constant (6,) or a callable ``base_wrench(t) ->
    (6,)`` [F_b; N_b] on the spacecraft (inertial axes, moment about its centre of mass).
    The orientation is integrated as a quaternion (q_dot = 1/2 (omega, 0) * q, renormalised
    when used). ``t_eval``, ``method`` (default DOP853), ``rtol``, ``atol`` and the keywords
    ``max_step`` [s], ``first_step`` [s], ``dense_output`` (and ``min_step`` [s] with ``method="LSODA"``)
    go to ``solve_ivp``; any other keyword is a TypeError naming it. Returns a :class:`FloatingTrajectory`.
    """
    from scipy.integrate import solve_ivp

    allowed = SOLVER_OPTIONS + (("min_step",) if method == "LSODA" else ())
    unknown = sorted(set(solver_options) - set(allowed))
    if unknown:
        raise TypeError(f"simulate_floating() got unexpected keyword argument{'s' * (len(unknown) > 1)} "
                        f"{', '.join(map(repr, unknown))}: the arm is driven by torques= or joints= (a Motion or "
                        f"t -> (q, qd, qdd)); the solve_ivp options passed on are {', '.join(allowed)}")
    n = robot.dof
    base_data(robot)
    model = _Model(robot, ("fl_H_bias",) if joints is not None else ())
    # the torque-driven state rate in one compiled call; H for the momentum and energy of the output
    rate = joints is None and warm(robot, _RATE)
    warm(robot, KERNELS["fl_H"])
    t0 = float(t_span[0])
    pose0 = np.array(IDENTITY_POSE if pose0 is None else pose0, dtype=float)
    if pose0.shape != (7,):
        raise ValueError(f"pose0 has shape {pose0.shape}; expected (7,)")
    pose0[3:] /= np.linalg.norm(pose0[3:])
    wrench = _as_function(base_wrench, 6, "base_wrench", 1)
    prescribed = joints is not None
    if prescribed:
        if torques is not None or q0 is not None or qd0 is not None:
            raise ValueError("give either a prescribed motion `joints` or torques with q0, qd0, not both")

        reference = joint_reference(joints, n, "joints")

        def joint_motion(t):
            return reference(float(t))

        q0, qd0, _ = joint_motion(t0)
    else:
        q0 = np.zeros(n) if q0 is None else np.asarray(q0, dtype=float)
        qd0 = np.zeros(n) if qd0 is None else np.asarray(qd0, dtype=float)
        if q0.shape != (n,) or qd0.shape != (n,):
            raise ValueError(f"q0 and qd0 must have shape ({n},)")
        torque = _as_function(torques, n, "torques", 3)
    twist0 = (base_twist_from_momentum(robot, pose0, q0, qd0) if twist0 is None
              else np.asarray(twist0, dtype=float))
    if twist0.shape != (6,):
        raise ValueError(f"twist0 has shape {twist0.shape}; expected (6,)")

    def base_rates(y, twist_dot, wb):
        return [y[7:10], _quaternion_rate(y[3:7], y[10:13]), twist_dot]

    if prescribed:
        def rhs(t, y):
            q, qd, qdd = joint_motion(t)
            twist = y[7:13]
            H, c = model(y[:7], q, twist, qd)
            wb = wrench(t)
            twist_dot = np.linalg.solve(H[:6, :6], wb - c[:6] - H[:6, 6:] @ qdd)
            tau = H[6:, :6] @ twist_dot + H[6:, 6:] @ qdd + c[6:]
            return np.concatenate(base_rates(y, twist_dot, wb) + [[tau @ qd, wb @ twist]])

        y0 = np.concatenate([pose0, twist0, [0.0, 0.0]])
    else:
        def rhs(t, y):
            twist, q, qd = y[7:13], y[13:13 + n], y[13 + n:13 + 2 * n]
            wb, tau = wrench(t), torque(t, q, qd)
            if rate:
                return run(robot, _RATE, (y, tau, wb))
            return state_rate(y, n, model.forward(y[:7], q, twist, qd, tau, wb), tau, wb)

        y0 = np.concatenate([pose0, twist0, q0, qd0, [0.0, 0.0]])

    sol = solve_ivp(rhs, t_span, y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol, **solver_options)
    if not sol.success:
        raise RuntimeError(f"the simulation failed: {sol.message}")
    t, Y = sol.t, sol.y.T
    pose = Y[:, :7].copy()
    pose[:, 3:] /= np.linalg.norm(pose[:, 3:], axis=1, keepdims=True)
    twist = Y[:, 7:13]
    W = np.array([wrench(tk) for tk in t]).reshape(len(t), 6)
    if prescribed:
        motion = [joint_motion(tk) for tk in t]
        q, qd, qdd = (np.array([m[k] for m in motion]).reshape(len(t), n) for k in range(3))
        response = prescribed_joint_motion(robot, pose, q, twist, qd, qdd, base_wrench=W)
        twist_dot, tau, reaction = response.twist_dot, response.tau, response.reaction
    else:
        q, qd = Y[:, 13:13 + n], Y[:, 13 + n:13 + 2 * n]
        tau = np.array([torque(tk, qk, qdk) for tk, qk, qdk in zip(t, q, qd)]).reshape(len(t), n)
        nu_dot = floating_forward_dynamics(robot, pose, q, twist, qd, tau, base_wrench=W)
        twist_dot, qdd = nu_dot[:, :6], nu_dot[:, 6:]
        reaction = base_inertial_wrench(robot, pose, twist, twist_dot) - W
    P, L = floating_momentum(robot, pose, q, twist, qd)
    return FloatingTrajectory(
        robot=robot, t=t, pose=pose, twist=twist, twist_dot=twist_dot, q=q, qd=qd, qdd=qdd, tau=tau,
        base_wrench=W, reaction=reaction, linear_momentum=P, angular_momentum=L,
        com=system_com(robot, pose, q), kinetic_energy=floating_kinetic_energy(robot, pose, q, twist, qd),
        work=Y[:, -2], base_work=Y[:, -1], solution=sol,
    )
