"""The Newton-Euler recursion and the composite bodies with a moving base (a free-floating spacecraft).

Conventions as in :mod:`spacedyn.numeric.floating`: the base pose is the base centre of mass and the
quaternion xyzw of {B} in {I}; twists [v_b; omega_b] in inertial axes.
"""

from __future__ import annotations

from dataclasses import dataclass

import sympy as sp

from spacedyn.algorithms import crba
from spacedyn.algorithms.newton_euler import friction, inward, outward, tool_wrench
from spacedyn.core import vec3
from spacedyn.core.expressions import as_expr

IDENTITY_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)


@dataclass(frozen=True)
class BaseData:
    """The robot's free-floating base evaluated at its parameters' values (floats; exact 0 and 1 as ints).

    ``mass`` [kg]; ``com`` [m] in {B}; ``inertia`` rows [kg m^2] about the base centre of mass,
    {B} axes; ``rotation`` rows of R(B,0); ``mount`` [m], origin of {0} in {B}; ``offset`` [m],
    origin of {0} relative to the base centre of mass, {B} axes; ``linear_momentum`` [N s] and
    ``angular_momentum`` [N m s] (about the system centre of mass), inertial axes.
    """

    mass: float
    com: tuple
    inertia: tuple
    rotation: tuple
    mount: tuple
    offset: tuple
    linear_momentum: tuple
    angular_momentum: tuple


def base_data(robot) -> BaseData:
    """The evaluated free-floating base of ``robot`` (kept in ``robot.cache.floating_base``).

    Raises ValueError for a fixed-base robot or a non-zero gravity, TypeError for a symbolic robot.
    """
    cached = robot.cache.floating_base
    if cached is not None:
        return cached
    if robot.base is None:
        raise ValueError(f"{robot.name} has a fixed base; give its robot file a "
                         "`base: {type: free_floating, mass, com, inertia, mount}` to let it float")
    if robot.is_symbolic:
        raise TypeError("the free-floating functions are numeric; use robot.numeric()")
    chain = robot.chain()
    if any(g != 0 for g in chain.gravity):
        raise ValueError(f"{robot.name}: a free-floating base is in free fall; its gravity must be zero, "
                         f"got {list(chain.gravity)} m/s^2 (use robot.with_gravity('zero'))")
    value = robot.evaluate
    b = robot.base
    roll, pitch, yaw = (as_expr(a).xreplace(robot.values) for a in b.mount_rpy)
    rotation = (sp.rot_axis3(yaw).T * sp.rot_axis2(pitch).T * sp.rot_axis1(roll).T)  # Rz Ry Rx (active)
    com = tuple(value(c) for c in b.com)
    mount = tuple(value(c) for c in b.mount_xyz)
    data = BaseData(
        mass=value(b.mass), com=com,
        inertia=tuple(tuple(value(b.inertia[r, c]) for c in range(3)) for r in range(3)),
        rotation=tuple(tuple(value(rotation[r, c]) for c in range(3)) for r in range(3)),
        mount=mount, offset=tuple(value(m - c) for m, c in zip(b.mount_xyz, b.com)),
        linear_momentum=tuple(float(value(c)) for c in b.linear_momentum),
        angular_momentum=tuple(float(value(c)) for c in b.angular_momentum),
    )
    robot.cache.floating_base = data
    return data


def quaternion_rows(x, y, z, w):
    """Rows of the rotation matrix of the unit quaternion (x, y, z, w), scalar last."""
    return ((1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)),
            (2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)),
            (2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)))


def generalized_forces(chain, base, quat, q, twist, qd, twist_dot, qdd, mode, f_ext=None, with_friction=True):
    """[F_b, N_b, tau] (6 + n scalars) for the motion (twist, qd, twist_dot, qdd), module conventions.

    The outward recursion starts from the motion of frame {0}: with R0 = R_b R(B,0) and
    rho = R_b (mount - com) the arm base origin seen from the base centre of mass,
    omega_0 = R0^T omega_b, omega_dot_0 = R0^T omega_dot_b, v_0 = R0^T (v_b + omega_b x rho),
    v_dot_0 = R0^T (v_dot_b + omega_dot_b x rho + omega_b x (omega_b x rho)). The inward
    recursion gives f_1, n_1 (exerted on link 1 by the spacecraft); one more step moves them to
    {0} and to the base centre of mass, where the spacecraft's own m_b v_dot_b and
    I omega_dot + omega x I omega are added.
    """
    rb = quaternion_rows(*quat)
    r0 = vec3.mat_mat(rb, base.rotation)
    rho = vec3.mat_vec(rb, base.offset)
    v_b, w_b = tuple(twist[:3]), tuple(twist[3:])
    a_b, wd_b = tuple(twist_dot[:3]), tuple(twist_dot[3:])
    start = (
        vec3.mat_t_vec(r0, w_b),
        vec3.mat_t_vec(r0, wd_b),
        vec3.mat_t_vec(r0, vec3.add(v_b, vec3.cross(w_b, rho))),
        vec3.mat_t_vec(r0, vec3.add(vec3.add(a_b, vec3.cross(wd_b, rho)),
                                    vec3.cross(w_b, vec3.cross(w_b, rho)))),
    )
    motions, frames = outward(chain, q, qd, qdd, mode, gravity=False, base=start)
    if f_ext is None:
        f_tip, n_tip = vec3.ZERO, vec3.ZERO
    else:
        in_base = vec3.mat_t_vec(r0, tuple(f_ext[:3])) + vec3.mat_t_vec(r0, tuple(f_ext[3:]))
        f_tip, n_tip = tool_wrench(frames, in_base)
    f, n, tau = inward(chain, motions, frames, f_tip, n_tip)
    # One step further in: the wrench the spacecraft exerts on link 1, at the origin of {0}, then
    # in inertial axes about the base centre of mass.
    r01, p01 = frames[0]
    f0 = vec3.mat_vec(r01, f[0])
    n0 = vec3.add(vec3.mat_vec(r01, n[0]), vec3.cross(p01, f0))
    force = vec3.mat_vec(r0, f0)
    moment = vec3.add(vec3.mat_vec(r0, n0), vec3.cross(rho, force))
    # The spacecraft's own inertial force and moment (body axes for the inertia tensor).
    w_c, wd_c = vec3.mat_t_vec(rb, w_b), vec3.mat_t_vec(rb, wd_b)
    inertia = base.inertia
    n_c = vec3.add(vec3.mat_vec(inertia, wd_c), vec3.cross(w_c, vec3.mat_vec(inertia, w_c)))
    force = vec3.add(vec3.scale(base.mass, a_b), force)
    moment = vec3.add(vec3.mat_vec(rb, n_c), moment)
    if with_friction:
        tau = [t + fr for t, fr in zip(tau, friction(chain, qd, mode))]
    return list(force) + list(moment) + list(tau)


def floating_mass_columns(chain, base, quat, q, mode):
    """The lower triangle of H, column by column (rows i >= j), by the composite-rigid-body method
    (:func:`spacedyn.algorithms.crba.floating_mass_matrix_lower`, the same recursion as the fixed base's M)."""
    return crba.floating_mass_matrix_lower(chain, base, quaternion_rows(*quat), q, mode)
