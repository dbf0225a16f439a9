"""Free-floating space manipulators: the arm on a spacecraft that moves too.

A robot file with ``base: {type: free_floating, mass, com, inertia, mount: {xyz, rpy},
momentum: {linear, angular}}`` describes an arm mounted on a spacecraft in free fall (no
gravity, no external force unless one is given). Every joint motion pushes the spacecraft
back; this module gives the dynamics of the whole system.

Conventions, used by every function of this module:

* frames: the inertial frame {I}; the spacecraft's body frame {B} (the frame of the robot
  file's ``base`` fields); the arm's base frame {0}, fixed in {B} at ``mount`` (rotation
  Rz(yaw) Ry(pitch) Rx(roll)); links {1} ... {n} and the tool {T} as for a fixed base.
* ``pose`` (7,) = [x, y, z, qx, qy, qz, qw]: the position of the **base centre of mass** in
  {I} [m] and the unit quaternion of {B}'s orientation in {I}, scalar last (as scipy and
  Pinocchio); the quaternion is normalised on input.
* ``twist`` (6,) = [v_b; omega_b]: the linear velocity of the base centre of mass [m/s] and
  the spacecraft's angular velocity [rad/s], **both in inertial axes**. ``twist_dot`` is
  their time derivative [m/s^2, rad/s^2] (inertial axes).
* generalized velocity nu = [v_b; omega_b; qd] (6 + n), acceleration nu_dot = [twist_dot; qdd].
* generalized force [F_b; N_b; tau] (6 + n): the force [N] and moment [N m] applied to the
  spacecraft, inertial axes, moment about the base centre of mass, then the joint torques
  [N m or N]. Its power is F_b . v_b + N_b . omega_b + tau . qd.
* mass matrix H (kinetic energy 1/2 nu^T H nu) = [[H_b, H_bm], [H_bm^T, H_m]]: H_b (6x6) the
  system's inertia seen from the base, H_bm (6xn) the coupling inertia matrix, H_m (nxn) the
  arm's (the fixed-base M(q)). H nu_dot + c(q, nu) = [F_b; N_b; tau].
* momentum: linear P [N s] and angular L [N m s] **about the system's centre of mass**, both
  in inertial axes; with no external wrench both are constant.
* ``f_ext`` (6,) = [fx, fy, fz, mx, my, mz]: the wrench the end-effector exerts on the
  environment [N, N m], inertial axes, moment about the tool origin.
* gravity: none. The system is in free fall (a uniform field changes no relative motion);
  a robot file with a free-floating base must say ``gravity: zero``.

Joint friction (if the file has any) is part of the joint rows of c, as in
:func:`spacedyn.inverse_dynamics`. Inputs are one state or a batch (N, ...) for every
function but the simulator; results are numpy arrays with the batch axis first.

The numbers come from the library's own Newton-Euler recursion
(:func:`spacedyn.algorithms.newton_euler.outward`, started from the motion of frame {0} instead of
a base at rest, then :func:`~spacedyn.algorithms.newton_euler.inward`, continued one step to the
spacecraft), recorded on a tape and compiled as in :mod:`spacedyn.numeric.fixed`."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spacedyn.algorithms.floating_base import base_data, floating_mass_columns, generalized_forces, quaternion_rows
from spacedyn.algorithms.kinematics import forward_kinematics, frame_poses, jacobian
from spacedyn.backends.dispatch import TAPE_MODE, Kernel, run
from spacedyn.core import tape as tp


def _record(robot, key):
    """(tape, outputs, signature) of the function ``key``, recorded from the moving-base recursion."""
    chain, base, n, tape = robot.chain(), base_data(robot), robot.dof, tp.Tape()
    o = tape.inputs("o", 4)
    q = tape.inputs("q", n)
    if key in ("id", "id_f", "bias", "bias_f"):
        v = tape.inputs("v", 6)
        qd = tape.inputs("qd", n)
        if key.startswith("id"):
            a, qdd = tape.inputs("a", 6), tape.inputs("qdd", n)
        else:
            a, qdd = [0] * 6, [0] * n
        w = tape.inputs("w", 6) if key.endswith("_f") else None
        outputs = generalized_forces(chain, base, o, q, v, qd, a, qdd, TAPE_MODE, f_ext=w)
        signature = ["o", "q", "v", "qd"] + (["a", "qdd"] if key.startswith("id") else []) + (["w"] if w else [])
    elif key == "H":
        outputs = floating_mass_columns(chain, base, o, q, TAPE_MODE)
        signature = ["o", "q"]
    elif key in ("H_bias", "H_bias_f"):  # H and c in one pass (shared subexpressions): the simulator, FD
        v = tape.inputs("v", 6)
        qd = tape.inputs("qd", n)
        w = tape.inputs("w", 6) if key == "H_bias_f" else None
        outputs = (floating_mass_columns(chain, base, o, q, TAPE_MODE)
                   + generalized_forces(chain, base, o, q, v, qd, [0] * 6, [0] * n, TAPE_MODE, f_ext=w))
        signature = ["o", "q", "v", "qd"] + (["w"] if w else [])
    else:  # pragma: no cover - internal keys only
        raise KeyError(key)
    return tape, outputs, signature


_STEMS = {"q": "q", "v": "twist", "qd": "qd", "a": "twist_dot", "qdd": "qdd", "w": "f_ext"}
_WIDTHS = {"pose": 7, "twist": 6, "twist_dot": 6, "f_ext": 6, "base_wrench": 6, "y": lambda n: 15 + 2 * n}
_RECIPES = {key: (lambda robot, key=key: _record(robot, key))
            for key in ("id", "id_f", "bias", "bias_f", "H", "H_bias", "H_bias_f")}


def _rate_stems(n):
    """The torque-driven simulator's state y = [pose, twist, q, qd, work, base work]: where the tape's inputs are."""
    return {"q": ("y", 13), "v": ("y", 7), "qd": ("y", 13 + n)}


def _kernel(name, tape, inputs, post="plain"):
    """The :class:`~spacedyn.backends.dispatch.Kernel` ``fl_<name>`` on the tape ``tape`` of :func:`_record`."""
    rate = name == "rate"
    rhs = (("base_wrench" if "base_wrench" in inputs else None, 6), ("tau", None))
    return Kernel(name="fl_" + name, tape="fl_" + tape, record=_RECIPES[tape],
                  inputs=tuple((i, _WIDTHS.get(i)) for i in inputs), stems=_rate_stems if rate else _STEMS,
                  post=post, extra=6, rhs=rhs if post == "solve" else (), quaternion="y" if rate else "pose",
                  rate=rate, check=base_data, label="floating ",
                  symbolic="the free-floating functions are numeric (numbers or arrays, not sympy)")


#: The kernels of this module's functions (their names are backend_info's); ``fl_rate`` is the torque-driven
#: simulator's state rate (:func:`spacedyn.floating.simulate_floating`), ``fl_H_bias`` H's lower triangle then c.
KERNELS = {k.name: k for k in (
    _kernel("id", "id", ("pose", "q", "twist", "qd", "twist_dot", "qdd")),
    _kernel("id_f", "id_f", ("pose", "q", "twist", "qd", "twist_dot", "qdd", "f_ext")),
    _kernel("bias", "bias", ("pose", "q", "twist", "qd")),
    _kernel("bias_f", "bias_f", ("pose", "q", "twist", "qd", "f_ext")),
    _kernel("H", "H", ("pose", "q"), "sym"),
    _kernel("H_bias", "H_bias", ("pose", "q", "twist", "qd")),
    _kernel("fd", "H_bias", ("pose", "q", "twist", "qd", "tau"), "solve"),
    _kernel("fd_w", "H_bias", ("pose", "q", "twist", "qd", "tau", "base_wrench"), "solve"),
    _kernel("fd_f", "H_bias_f", ("pose", "q", "twist", "qd", "tau", "f_ext"), "solve"),
    _kernel("fd_wf", "H_bias_f", ("pose", "q", "twist", "qd", "tau", "base_wrench", "f_ext"), "solve"),
    _kernel("rate", "H_bias", ("y", "tau", "base_wrench"), "solve"),
)}
_ID, _ID_F, _BIAS, _BIAS_F, _H = (KERNELS[k] for k in ("fl_id", "fl_id_f", "fl_bias", "fl_bias_f", "fl_H"))


def floating_inverse_dynamics(robot, pose, q, twist, qd, twist_dot, qdd, f_ext=None):
    """The generalized force [F_b; N_b; tau] (6 + n) that produces the given motion.

    F_b [N] and N_b [N m] are the force and moment that must act on the spacecraft (inertial
    axes, moment about the base centre of mass: zero for a free-floating motion), tau the joint
    torques [N m or N] (friction included). ``pose`` (7,) [position of the base centre of mass,
    quaternion xyzw], ``twist`` (6,) [v_b; omega_b] and ``twist_dot`` in inertial axes (module
    conventions); ``q``, ``qd``, ``qdd`` (n,); ``f_ext`` (6,) the end-effector wrench on the
    environment, inertial axes, moment about the tool origin. Batches (N, ...) give (N, 6 + n).
    """
    if f_ext is None:
        return run(robot, _ID, (pose, q, twist, qd, twist_dot, qdd))
    return run(robot, _ID_F, (pose, q, twist, qd, twist_dot, qdd, f_ext))


def floating_nonlinear_effects(robot, pose, q, twist, qd, f_ext=None):
    """c(q, nu) (6 + n): the generalized force at zero acceleration (centrifugal, Coriolis, friction, f_ext).

    H nu_dot + c = [F_b; N_b; tau]. Inputs and conventions as :func:`floating_inverse_dynamics`.
    """
    return run(robot, _BIAS, (pose, q, twist, qd)) if f_ext is None else run(robot, _BIAS_F, (pose, q, twist, qd, f_ext))


def floating_mass_matrix(robot, pose, q):
    """The full mass matrix H (6 + n, 6 + n) for nu = [v_b; omega_b; qd] (inertial axes), or (N, 6+n, 6+n).

    Kinetic energy 1/2 nu^T H nu; H = [[H_b, H_bm], [H_bm^T, H_m]] (see :func:`floating_inertia`).
    Units by block: kg (linear), kg m (linear-angular), kg m^2 (angular) and as M(q) for the joints.
    """
    return run(robot, _H, (pose, q))


@dataclass
class FloatingInertia:
    """The blocks of the free-floating mass matrix (batch axis first for a batch).

    ``H`` (6+n, 6+n) the full matrix; ``H_b`` (6, 6) the whole system's inertia for the base
    twist [v_b; omega_b] (inertial axes, base centre of mass); ``H_bm`` (6, n) the coupling
    inertia matrix: [P; L_b] = H_b [v_b; omega_b] + H_bm qd, with L_b the angular momentum about
    the base centre of mass; ``H_m`` (n, n) the arm's (equal to the fixed-base M(q));
    ``H_star`` (n, n) = H_m - H_bm^T H_b^-1 H_bm, the generalized inertia matrix of the joints when
    the base floats (tau = H_star qdd + ... with no wrench on the spacecraft); ``J_bm`` (6, n) =
    -H_b^-1 H_bm, the base's reaction: [v_b; omega_b] = J_bm qd at zero momentum.
    """

    H: np.ndarray
    H_b: np.ndarray
    H_bm: np.ndarray
    H_m: np.ndarray
    H_star: np.ndarray
    J_bm: np.ndarray


def floating_inertia(robot, pose, q) -> FloatingInertia:
    """H and its blocks H_b, H_bm (coupling inertia matrix), H_m, H_star and J_bm; see :class:`FloatingInertia`."""
    H = floating_mass_matrix(robot, pose, q)
    H_b, H_bm, H_m = H[..., :6, :6], H[..., :6, 6:], H[..., 6:, 6:]
    J_bm = -np.linalg.solve(H_b, H_bm)
    H_star = H_m + np.swapaxes(H_bm, -1, -2) @ J_bm
    return FloatingInertia(H=H, H_b=H_b, H_bm=H_bm, H_m=H_m, H_star=(H_star + np.swapaxes(H_star, -1, -2)) / 2,
                           J_bm=J_bm)


def coupling_inertia_matrix(robot, pose, q):
    """H_bm (6, n): the coupling inertia matrix between the base twist and the joint rates (inertial axes)."""
    return floating_mass_matrix(robot, pose, q)[..., :6, 6:]


def floating_forward_dynamics(robot, pose, q, twist, qd, tau, base_wrench=None, f_ext=None):
    """nu_dot = [v_dot_b; omega_dot_b; qdd] (6 + n) = H^-1 ([F_b; N_b; tau] - c).

    ``tau`` the applied joint torques [N m or N]; ``base_wrench`` (6,) [F_b; N_b] applied to the
    spacecraft (inertial axes, moment about its centre of mass; default none: free floating);
    other inputs as :func:`floating_inverse_dynamics`. Batches give (N, 6 + n).
    """
    key = "fl_fd" + ("_" if base_wrench is not None or f_ext is not None else "") + \
        ("w" if base_wrench is not None else "") + ("f" if f_ext is not None else "")
    args = (pose, q, twist, qd, tau) + ((base_wrench,) if base_wrench is not None else ()) + \
        ((f_ext,) if f_ext is not None else ())
    return run(robot, KERNELS[key], args)


@dataclass
class JointMotionResponse:
    """What a prescribed joint motion does to a free-floating spacecraft (batch axis first for a batch).

    ``twist_dot`` (6,) [v_dot_b; omega_dot_b] the spacecraft's acceleration (inertial axes);
    ``tau`` (n,) the joint torques [N m or N] that drive the motion; ``reaction`` (6,) the wrench
    the arm exerts on the spacecraft (force [N], moment [N m] about the base centre of mass,
    inertial axes), which accelerates it: [m_b v_dot_b; I_b omega_dot_b + omega_b x I_b omega_b].
    """

    twist_dot: np.ndarray
    tau: np.ndarray
    reaction: np.ndarray


def prescribed_joint_motion(robot, pose, q, twist, qd, qdd, f_ext=None, base_wrench=None) -> JointMotionResponse:
    """The base motion and joint torques implied by the joint motion (q, qd, qdd) with no wrench on the spacecraft.

    Solves H_b twist_dot = W_b - c_b - H_bm qdd (W_b = ``base_wrench``, default zero), then
    tau = H_bm^T twist_dot + H_m qdd + c_m. Inputs as :func:`floating_inverse_dynamics`.
    """
    c = floating_nonlinear_effects(robot, pose, q, twist, qd, f_ext)
    H = floating_mass_matrix(robot, pose, q)
    qdd = np.asarray(qdd, dtype=float)
    rhs = -c[..., :6] - (H[..., :6, 6:] @ qdd[..., None])[..., 0]
    if base_wrench is not None:
        rhs = rhs + np.asarray(base_wrench, dtype=float)
    twist_dot = np.linalg.solve(H[..., :6, :6], rhs[..., None])[..., 0]
    tau = (np.swapaxes(H[..., :6, 6:], -1, -2) @ twist_dot[..., None])[..., 0] \
        + (H[..., 6:, 6:] @ qdd[..., None])[..., 0] + c[..., 6:]
    reaction = base_inertial_wrench(robot, pose, twist, twist_dot)
    if base_wrench is not None:
        reaction = reaction - np.asarray(base_wrench, dtype=float)
    return JointMotionResponse(twist_dot=twist_dot, tau=tau, reaction=reaction)


def base_inertial_wrench(robot, pose, twist, twist_dot):
    """[m_b v_dot_b; I omega_dot_b + omega_b x I omega_b] (6,) of the spacecraft body alone, inertial axes."""
    base = base_data(robot)
    pose, twist, twist_dot = (np.asarray(x, dtype=float) for x in (pose, twist, twist_dot))
    R = quaternion_matrix(pose[..., 3:])
    inertia = R @ np.array(base.inertia, dtype=float) @ np.swapaxes(R, -1, -2)
    w, wd = twist[..., 3:], twist_dot[..., 3:]
    Iw = (inertia @ w[..., None])[..., 0]
    moment = (inertia @ wd[..., None])[..., 0] + np.cross(w, Iw)
    force = base.mass * np.broadcast_to(twist_dot[..., :3], moment.shape)
    return np.concatenate([force, moment], axis=-1)


def quaternion_matrix(quat):
    """Rotation matrices (..., 3, 3) of quaternions (..., 4) = [qx, qy, qz, qw] (normalised here)."""
    quat = np.asarray(quat, dtype=float)
    quat = quat / np.linalg.norm(quat, axis=-1, keepdims=True)
    x, y, z, w = np.moveaxis(quat, -1, 0)
    rows = quaternion_rows(x, y, z, w)
    return np.moveaxis(np.array(rows, dtype=float), (0, 1), (-2, -1))


def matrix_quaternion(R):
    """Unit quaternions (..., 4) [qx, qy, qz, qw] with qw >= 0 of rotation matrices (..., 3, 3)."""
    from scipy.spatial.transform import Rotation

    R = np.asarray(R, dtype=float)
    quat = Rotation.from_matrix(R.reshape(-1, 3, 3)).as_quat().reshape(R.shape[:-2] + (4,))
    return np.where(quat[..., 3:] < 0, -quat, quat)


def _homogeneous(R, p):
    T = np.zeros(R.shape[:-2] + (4, 4))
    T[..., :3, :3] = R
    T[..., :3, 3] = p
    T[..., 3, 3] = 1.0
    return T


def _mount_transform(base):
    return _homogeneous(np.array(base.rotation, dtype=float), np.array(base.mount, dtype=float))


def spacecraft_pose(robot, pose):
    """Pose (4x4, or (N, 4, 4)) of the spacecraft body frame {B} in {I}: T(I,B)."""
    base = base_data(robot)
    pose = np.asarray(pose, dtype=float)
    R = quaternion_matrix(pose[..., 3:])
    origin = pose[..., :3] - (R @ np.array(base.com, dtype=float))
    return _homogeneous(R, origin)


def floating_frame_poses(robot, pose, q):
    """Poses in {I} of {B}, {0}, {1}, ..., {n}, {T} (n + 3 transforms, 4x4 or (N, 4, 4)).

    ``pose`` (7,) or (N, 7), ``q`` (n,) or (N, n), module conventions.
    """
    T_IB = spacecraft_pose(robot, pose)
    T_I0 = T_IB @ _mount_transform(base_data(robot))
    return [T_IB] + [T_I0 @ T for T in frame_poses(robot, q)]


def end_effector_pose(robot, pose, q):
    """The tool pose T(I,T) (4x4 or (N, 4, 4)) in the inertial frame."""
    T_I0 = spacecraft_pose(robot, pose) @ _mount_transform(base_data(robot))
    return T_I0 @ np.asarray(forward_kinematics(robot, q), dtype=float)


def system_com(robot, pose, q):
    """Position (3,) or (N, 3) [m] of the whole system's centre of mass (spacecraft and arm) in {I}."""
    base = base_data(robot)
    poses = floating_frame_poses(robot, pose, q)[2:-1]  # {1} ... {n}
    pose = np.asarray(pose, dtype=float)
    total = base.mass * np.asarray(pose[..., :3])
    mass = base.mass
    for link, T in zip(robot.chain().links, poses):
        for body_mass, com in _bodies(link):
            total = total + body_mass * ((T[..., :3, :3] @ np.array(com, dtype=float)) + T[..., :3, 3])
            mass += body_mass
    return total / mass


def _bodies(link):
    """(mass, centre of mass in the link frame) of the link's body and of a payload it carries."""
    yield link.mass, link.com
    if link.payload is not None:
        yield link.payload[0], link.payload[1]


def total_mass(robot) -> float:
    """Mass [kg] of the spacecraft, the arm and its payload."""
    return float(base_data(robot).mass + sum(m for link in robot.chain().links for m, _ in _bodies(link)))


def _skew(v):
    v = np.asarray(v, dtype=float)
    out = np.zeros(v.shape[:-1] + (3, 3))
    out[..., 0, 1], out[..., 0, 2], out[..., 1, 2] = -v[..., 2], v[..., 1], -v[..., 0]
    out[..., 1, 0], out[..., 2, 0], out[..., 2, 1] = v[..., 2], -v[..., 1], v[..., 0]
    return out


def floating_momentum(robot, pose, q, twist, qd):
    """(P, L): linear momentum [N s] and angular momentum [N m s] about the system centre of mass, inertial axes.

    From the generalized momentum H nu: its base rows are P and the angular momentum L_b about
    the base centre of mass, and L = L_b - (r_G - r_b) x P. Shapes (3,) or (N, 3).
    """
    pose, q, twist, qd = (np.asarray(x, dtype=float) for x in (pose, q, twist, qd))
    H = floating_mass_matrix(robot, pose, q)
    nu = _nu(twist, qd)
    generalized = (H[..., :6, :] @ nu[..., None])[..., 0]
    P, L_b = generalized[..., :3], generalized[..., 3:]
    lever = system_com(robot, pose, q) - pose[..., :3]
    return P, L_b - np.cross(lever, P)


def _nu(twist, qd):
    twist, qd = np.asarray(twist, dtype=float), np.asarray(qd, dtype=float)
    lead = np.broadcast_shapes(twist.shape[:-1], qd.shape[:-1])
    return np.concatenate([np.broadcast_to(twist, lead + (6,)), np.broadcast_to(qd, lead + qd.shape[-1:])], axis=-1)


def floating_kinetic_energy(robot, pose, q, twist, qd):
    """Kinetic energy 1/2 nu^T H nu [J] of the spacecraft and the arm, scalar or (N,)."""
    nu = _nu(twist, qd)
    H = floating_mass_matrix(robot, pose, q)
    return 0.5 * np.einsum("...i,...ij,...j->...", nu, H, nu)


def base_twist_from_momentum(robot, pose, q, qd, linear=None, angular=None):
    """The base twist [v_b; omega_b] (6,) giving the system the momentum (P, L) with the joint rates qd.

    ``linear`` P [N s] and ``angular`` L [N m s] about the system centre of mass, inertial axes;
    each defaults to the robot file's ``base.momentum`` (zero if not given). Solves
    H_b [v_b; omega_b] = [P; L + (r_G - r_b) x P] - H_bm qd. At zero momentum this is J_bm qd.
    """
    base = base_data(robot)
    pose, q, qd = (np.asarray(x, dtype=float) for x in (pose, q, qd))
    P = np.asarray(base.linear_momentum if linear is None else linear, dtype=float)
    L = np.asarray(base.angular_momentum if angular is None else angular, dtype=float)
    H = floating_mass_matrix(robot, pose, q)
    lever = system_com(robot, pose, q) - pose[..., :3]
    P = np.broadcast_to(P, lever.shape)
    rhs = np.concatenate([P, L + np.cross(lever, P)], axis=-1) - (H[..., :6, 6:] @ qd[..., None])[..., 0]
    return np.linalg.solve(H[..., :6, :6], rhs[..., None])[..., 0]


def floating_jacobians(robot, pose, q):
    """(J_b (6, 6), J_m (6, n)): the tool twist [v_e; omega_e] = J_b [v_b; omega_b] + J_m qd, inertial axes.

    v_e is the velocity of the tool origin. J_b = [[1, -[p_e - r_b]x], [0, 1]]; J_m is the
    fixed-base Jacobian :func:`spacedyn.jacobian` rotated into inertial axes. Batches give
    (N, 6, 6) and (N, 6, n).
    """
    base = base_data(robot)
    pose = np.asarray(pose, dtype=float)
    T_I0 = spacecraft_pose(robot, pose) @ _mount_transform(base)
    R0 = T_I0[..., :3, :3]
    J = np.asarray(jacobian(robot, q), dtype=float)
    lead = np.broadcast_shapes(R0.shape[:-2], J.shape[:-2])
    R0 = np.broadcast_to(R0, lead + (3, 3))
    J_m = np.concatenate([R0 @ J[..., :3, :], R0 @ J[..., 3:, :]], axis=-2)
    tip = end_effector_pose(robot, pose, q)[..., :3, 3]
    lever = tip - pose[..., :3]
    J_b = np.zeros(lever.shape[:-1] + (6, 6))
    J_b[..., :3, :3] = np.eye(3)
    J_b[..., 3:, 3:] = np.eye(3)
    J_b[..., :3, 3:] = -_skew(lever)
    return J_b, J_m


def generalized_jacobian(robot, pose, q):
    """The generalized Jacobian J* (6, n) of Umetani and Yoshida (1989): [v_e; omega_e] = J* qd.

    J* = J_m - J_b H_b^-1 H_bm = J_m + J_b J_bm, for a free-floating system at zero momentum
    (with momentum (P, L) add J_b times :func:`base_twist_from_momentum` at qd = 0). The tool
    twist is in inertial axes, v_e the velocity of the tool origin. (N, 6, n) for a batch.
    """
    J_b, J_m = floating_jacobians(robot, pose, q)
    return J_m + J_b @ floating_inertia(robot, pose, q).J_bm


def end_effector_twist(robot, pose, q, twist, qd):
    """[v_e; omega_e] (6,) of the tool (inertial axes, v_e of the tool origin) = J_b twist + J_m qd."""
    J_b, J_m = floating_jacobians(robot, pose, q)
    twist, qd = np.asarray(twist, dtype=float), np.asarray(qd, dtype=float)
    return (J_b @ twist[..., None])[..., 0] + (J_m @ qd[..., None])[..., 0]


