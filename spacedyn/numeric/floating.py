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

import math
from dataclasses import dataclass

import numpy as np

from spacedyn.algorithms.floating_base import base_data, floating_mass_columns, generalized_forces, quaternion_rows
from spacedyn.algorithms.kinematics import forward_kinematics, frame_poses, jacobian
from spacedyn.backends import compiled as compiled_backend
from spacedyn.core import tape as tp
from spacedyn.core.scalars import Mode, prepare

_TAPE_MODE = Mode(False, None, tp.sin, tp.cos, tp.sign)


def _trace(robot, key):
    """Record the function ``key`` for ``robot`` and compile it (cached on the robot)."""
    return tp.traced(robot, key, _record, space="_floating")


def _recorded(robot, key):
    """:func:`_record`, kept for the Python backend's :func:`_trace` (one tracing serves both backends)."""
    return tp.recorded(robot, key, _record, space="_floating")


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
        outputs = generalized_forces(chain, base, o, q, v, qd, a, qdd, _TAPE_MODE, f_ext=w)
        signature = ["o", "q", "v", "qd"] + (["a", "qdd"] if key.startswith("id") else []) + (["w"] if w else [])
    elif key == "H":
        outputs = floating_mass_columns(chain, base, o, q, _TAPE_MODE)
        signature = ["o", "q"]
    elif key in ("H_bias", "H_bias_f"):  # H and c in one pass (shared subexpressions): the simulator, FD
        v = tape.inputs("v", 6)
        qd = tape.inputs("qd", n)
        w = tape.inputs("w", 6) if key == "H_bias_f" else None
        outputs = (floating_mass_columns(chain, base, o, q, _TAPE_MODE)
                   + generalized_forces(chain, base, o, q, v, qd, [0] * 6, [0] * n, _TAPE_MODE, f_ext=w))
        signature = ["o", "q", "v", "qd"] + (["w"] if w else [])
    else:  # pragma: no cover - internal keys only
        raise KeyError(key)
    return tape, outputs, signature


#: Compiled kernels (spacedyn.backends.compiled): key -> (tape key, public inputs, output kind, base wrench given).
_KERNELS = {
    "fl_id": ("id", ("pose", "q", "twist", "qd", "twist_dot", "qdd"), "plain"),
    "fl_id_f": ("id_f", ("pose", "q", "twist", "qd", "twist_dot", "qdd", "f_ext"), "plain"),
    "fl_bias": ("bias", ("pose", "q", "twist", "qd"), "plain"),
    "fl_bias_f": ("bias_f", ("pose", "q", "twist", "qd", "f_ext"), "plain"),
    "fl_H": ("H", ("pose", "q"), "sym"),
    "fl_H_bias": ("H_bias", ("pose", "q", "twist", "qd"), "plain"),
    "fl_fd": ("H_bias", ("pose", "q", "twist", "qd", "tau"), "solve"),
    "fl_fd_w": ("H_bias", ("pose", "q", "twist", "qd", "tau", "base_wrench"), "solve"),
    "fl_fd_f": ("H_bias_f", ("pose", "q", "twist", "qd", "tau", "f_ext"), "solve"),
    "fl_fd_wf": ("H_bias_f", ("pose", "q", "twist", "qd", "tau", "base_wrench", "f_ext"), "solve"),
    # the torque-driven simulator's state rate: y = [pose, twist, q, qd, work, base work]
    "fl_rate": ("H_bias", ("y", "tau", "base_wrench"), "solve"),
}


_STEMS = {"q": "q", "v": "twist", "qd": "qd", "a": "twist_dot", "qdd": "qdd", "w": "f_ext"}


def _kernel_spec(robot, key):
    """The :class:`spacedyn.backends.compiled.KernelSpec` of ``key``: the same tape as the Python backend's."""
    tape_key, names, post = _KERNELS[key]
    n, size = robot.dof, 6 + robot.dof
    tape, outputs, _ = _recorded(robot, tape_key)
    widths = {"pose": 7, "twist": 6, "twist_dot": 6, "f_ext": 6, "base_wrench": 6, "y": 15 + 2 * n}
    rhs = (("base_wrench" if "base_wrench" in names else None, 6), ("tau", n))
    shape = {"plain": (len(outputs),), "sym": (size, size), "solve": (size,)}[post]
    stems, quaternion, rate = _STEMS, "pose", None
    if key == "fl_rate":
        stems = {"q": ("y", 13), "v": ("y", 7), "qd": ("y", 13 + n)}
        quaternion, rate, shape = "y", n, (15 + 2 * n,)
    return compiled_backend.KernelSpec(
        name=f"{robot.name} floating {key}", tape=tape, outputs=outputs,
        inputs=tuple((name, widths.get(name, n)) for name in names), stems=stems, out_shape=shape,
        post=post, size=size, rhs=rhs if post == "solve" else (), quaternion=quaternion, rate=rate)


_kernel = compiled_backend.call   # (robot, key, args, _kernel_spec): the compiled result, or None (Python tape)


def _lower_indices(size):
    """Row and column indices of the compiled lower triangle (column by column, rows i >= j)."""
    rows, cols = [], []
    for j in range(size):
        for i in range(j, size):
            rows.append(i)
            cols.append(j)
    return np.array(rows), np.array(cols)


def _unpack_symmetric(lower, size):
    rows, cols = _lower_indices(size)
    out = np.empty(lower.shape[:-1] + (size, size))
    out[..., rows, cols] = lower
    out[..., cols, rows] = lower
    return out


_WIDTHS = {"pose": 7, "twist": 6, "twist_dot": 6, "f_ext": 6, "base_wrench": 6}


def _prepare(robot, **inputs):
    """(mode, columns) with the quaternion normalised into ``columns["o"]``; checks shapes and values."""
    base_data(robot)
    mode, cols = prepare(robot, inputs, _WIDTHS)
    if mode.symbolic:
        raise TypeError("the free-floating functions are numeric (numbers or arrays, not sympy)")
    quat = cols["pose"][3:]
    if mode.batch is None:
        norm = math.sqrt(sum(c * c for c in quat))
        if norm == 0:
            raise ValueError("pose: the orientation quaternion is zero")
        cols["o"] = [c / norm for c in quat]
    else:
        norm = np.sqrt(sum(c * c for c in quat))
        if not np.all(norm > 0):
            raise ValueError("pose: an orientation quaternion is zero")
        cols["o"] = [c / norm for c in quat]
    return mode, cols


def _run(robot, key, mode, cols, names):
    start = compiled_backend.timer()
    compiled = _trace(robot, key)
    args = [cols[name] for name in names]
    if mode.batch is None:
        out = np.array(compiled.scalar(*args), dtype=float)
    else:
        out = compiled.batch(mode.batch, *args)
    compiled_backend.spend(robot, "fl_" + key, compiled_backend.timer() - start)
    return out


def floating_inverse_dynamics(robot, pose, q, twist, qd, twist_dot, qdd, f_ext=None):
    """The generalized force [F_b; N_b; tau] (6 + n) that produces the given motion.

    F_b [N] and N_b [N m] are the force and moment that must act on the spacecraft (inertial
    axes, moment about the base centre of mass: zero for a free-floating motion), tau the joint
    torques [N m or N] (friction included). ``pose`` (7,) [position of the base centre of mass,
    quaternion xyzw], ``twist`` (6,) [v_b; omega_b] and ``twist_dot`` in inertial axes (module
    conventions); ``q``, ``qd``, ``qdd`` (n,); ``f_ext`` (6,) the end-effector wrench on the
    environment, inertial axes, moment about the tool origin. Batches (N, ...) give (N, 6 + n).
    """
    out = (_kernel(robot, "fl_id", (pose, q, twist, qd, twist_dot, qdd), _kernel_spec) if f_ext is None
           else _kernel(robot, "fl_id_f", (pose, q, twist, qd, twist_dot, qdd, f_ext), _kernel_spec))
    if out is not None:
        return out
    mode, cols = _prepare(robot, pose=pose, q=q, twist=twist, qd=qd, twist_dot=twist_dot, qdd=qdd, f_ext=f_ext)
    cols["v"], cols["a"], cols["w"] = cols["twist"], cols["twist_dot"], cols["f_ext"]
    if f_ext is None:
        return _run(robot, "id", mode, cols, ("o", "q", "v", "qd", "a", "qdd"))
    return _run(robot, "id_f", mode, cols, ("o", "q", "v", "qd", "a", "qdd", "w"))


def floating_nonlinear_effects(robot, pose, q, twist, qd, f_ext=None):
    """c(q, nu) (6 + n): the generalized force at zero acceleration (centrifugal, Coriolis, friction, f_ext).

    H nu_dot + c = [F_b; N_b; tau]. Inputs and conventions as :func:`floating_inverse_dynamics`.
    """
    out = (_kernel(robot, "fl_bias", (pose, q, twist, qd), _kernel_spec) if f_ext is None
           else _kernel(robot, "fl_bias_f", (pose, q, twist, qd, f_ext), _kernel_spec))
    if out is not None:
        return out
    mode, cols = _prepare(robot, pose=pose, q=q, twist=twist, qd=qd, f_ext=f_ext)
    cols["v"], cols["w"] = cols["twist"], cols["f_ext"]
    if f_ext is None:
        return _run(robot, "bias", mode, cols, ("o", "q", "v", "qd"))
    return _run(robot, "bias_f", mode, cols, ("o", "q", "v", "qd", "w"))


def floating_mass_matrix(robot, pose, q):
    """The full mass matrix H (6 + n, 6 + n) for nu = [v_b; omega_b; qd] (inertial axes), or (N, 6+n, 6+n).

    Kinetic energy 1/2 nu^T H nu; H = [[H_b, H_bm], [H_bm^T, H_m]] (see :func:`floating_inertia`).
    Units by block: kg (linear), kg m (linear-angular), kg m^2 (angular) and as M(q) for the joints.
    """
    out = _kernel(robot, "fl_H", (pose, q), _kernel_spec)
    if out is not None:
        return out
    mode, cols = _prepare(robot, pose=pose, q=q)
    return _unpack_symmetric(_run(robot, "H", mode, cols, ("o", "q")), 6 + robot.dof)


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
    out = _kernel(robot, key, args, _kernel_spec)
    if out is not None:
        return out
    c = floating_nonlinear_effects(robot, pose, q, twist, qd, f_ext)
    H = floating_mass_matrix(robot, pose, q)
    applied = np.zeros(c.shape)
    applied[..., 6:] = tau
    if base_wrench is not None:
        applied[..., :6] += np.asarray(base_wrench, dtype=float)
    return np.linalg.solve(H, (applied - c)[..., None])[..., 0]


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


