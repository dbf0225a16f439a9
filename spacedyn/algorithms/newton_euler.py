"""The recursive Newton-Euler method, written once for numbers, batches, sympy and compiled code.

Outward iteration (i = 1..n), all vectors of link i in its own frame {i}:

    omega_i     = R^T omega_{i-1} + qd_i z                                  (revolute)
    omega_dot_i = R^T omega_dot_{i-1} + (R^T omega_{i-1}) x qd_i z + qdd_i z
    v_i         = R^T (v_{i-1} + omega_{i-1} x P_i) [+ qd_i z, prismatic]
    v_dot_i     = R^T (v_dot_{i-1} + omega_dot_{i-1} x P_i + omega_{i-1} x (omega_{i-1} x P_i))
                  [+ 2 omega_i x qd_i z + qdd_i z, prismatic]
    vc_dot_i    = omega_dot_i x Pc_i + omega_i x (omega_i x Pc_i) + v_dot_i
    F_i = m_i vc_dot_i,   N_i = I_i omega_dot_i + omega_i x I_i omega_i

where (R, P) = T(i-1,i). A payload fixed to the tool is a second body of link n, with its
centre of mass Pc_p and inertia I_p expressed in {n}: vc_dot_p, F_p and N_p as above, and it adds
F_p to f_n and N_p + Pc_p x F_p to n_n. Gravity enters as an acceleration of the base,
v_dot_0 = -g, so v_dot, vc_dot and F include it. Inward iteration (i = n..1),
with (R, P) = T(i,i+1) and f_{n+1}, n_{n+1} the wrench the tool exerts on the
environment, in the tool frame:

    f_i = R f_{i+1} + F_i
    n_i = N_i + R n_{i+1} + Pc_i x F_i + P x (R f_{i+1})
    tau_i = n_i . z (revolute) or f_i . z (prismatic), plus joint friction.
"""

from __future__ import annotations

from dataclasses import dataclass

from spacedyn.core import vec3
from spacedyn.core.scalars import pack, prepare
from spacedyn.model.chain import chain_frames


@dataclass
class LinkMotion:
    """Outward-iteration quantities of one link, each in the link's own frame {i}."""

    rotation: tuple      # R(i-1,i), rows
    position: tuple      # P(i-1,i): origin of {i} in {i-1} [m]
    omega: tuple         # angular velocity [rad/s]
    omega_dot: tuple     # angular acceleration [rad/s^2]
    v: tuple             # linear velocity of the frame origin [m/s]
    v_dot: tuple         # linear acceleration of the frame origin, gravity included [m/s^2]
    vc_dot: tuple        # linear acceleration of the centre of mass, gravity included [m/s^2]
    F: tuple             # inertial force m vc_dot [N]
    N: tuple             # inertial moment about the centre of mass [N m]
    payload: tuple | None = None  # last link with a payload: its (vc_dot, F, N), in {n}, N about its com


def body_wrench(mass, com, inertia, omega, omega_dot, v_dot):
    """(vc_dot, F, N) of a rigid body of the link moving with (omega, omega_dot, v_dot) at the frame
    origin: centre of mass ``com`` and inertia about it, in the link frame (equations (5)-(7))."""
    vc_dot = vec3.add(vec3.add(vec3.cross(omega_dot, com), vec3.cross(omega, vec3.cross(omega, com))), v_dot)
    moment = vec3.add(vec3.mat_vec(inertia, omega_dot), vec3.cross(omega, vec3.mat_vec(inertia, omega)))
    return vc_dot, vec3.scale(mass, vc_dot), moment


def standard_wrench(first_moments, inertia, mass, omega, omega_dot, v_dot):
    """(F, N_O) of a rigid body of the link given by its standard parameters, linear in them:
    ``first_moments`` m c [kg m], ``inertia`` [kg m^2] about the link frame origin (rows, link
    axes), ``mass`` [kg]; moving with (omega, omega_dot, v_dot) at the frame origin, gravity in
    v_dot. F [N] = m v_dot + omega_dot x mc + omega x (omega x mc); N_O [N m], the moment about the
    frame origin, = I_O omega_dot + omega x I_O omega + mc x v_dot (= N + c x F of body_wrench).
    The regressor (:mod:`spacedyn.numeric.regressor`) feeds the recursion with it, one unit parameter at a time."""
    force = vec3.add(vec3.add(vec3.scale(mass, v_dot), vec3.cross(omega_dot, first_moments)),
                     vec3.cross(omega, vec3.cross(omega, first_moments)))
    moment = vec3.add(vec3.add(vec3.mat_vec(inertia, omega_dot), vec3.cross(omega, vec3.mat_vec(inertia, omega))),
                      vec3.cross(first_moments, v_dot))
    return force, moment


def outward(chain, q, qd, qdd, mode, gravity=True, base=None):
    """Outward iteration: a :class:`LinkMotion` per link (lists of scalars for q, qd, qdd).

    Returns ``(motions, frames)`` where ``frames`` are the (R, P) of every
    T(i-1,i) and finally T(n,T). ``gravity=False`` drops the base acceleration.
    ``base``: the motion of frame {0} when the base moves (a free-floating
    spacecraft), ``(omega_0, omega_dot_0, v_0, v_dot_0)`` in {0} axes; default
    None, a base at rest. Gravity, if on, is then added as ``v_dot_0 - g``.
    """
    frames = chain_frames(chain, q, mode)
    if base is None:
        omega = omega_dot = v = vec3.ZERO
        v_dot = tuple(-g for g in chain.gravity) if gravity else vec3.ZERO
    else:
        omega, omega_dot, v, v_dot = base
        if gravity:
            v_dot = vec3.sub(v_dot, tuple(chain.gravity))
    motions = []
    for link, (rotation, position), qd_i, qdd_i in zip(chain.links, frames, qd, qdd):
        omega_in = vec3.mat_t_vec(rotation, omega)
        v_dot = vec3.mat_t_vec(rotation, vec3.add(
            vec3.add(v_dot, vec3.cross(omega_dot, position)),
            vec3.cross(omega, vec3.cross(omega, position))))
        v = vec3.mat_t_vec(rotation, vec3.add(v, vec3.cross(omega, position)))
        omega_dot = vec3.mat_t_vec(rotation, omega_dot)
        if link.revolute:
            omega = vec3.add(omega_in, vec3.z_axis(qd_i))
            omega_dot = vec3.add(vec3.add(omega_dot, vec3.cross(omega_in, vec3.z_axis(qd_i))),
                                 vec3.z_axis(qdd_i))
        else:
            omega = omega_in
            v = vec3.add(v, vec3.z_axis(qd_i))
            v_dot = vec3.add(vec3.add(v_dot, vec3.scale(2, vec3.cross(omega, vec3.z_axis(qd_i)))),
                             vec3.z_axis(qdd_i))
        vc_dot, force, moment = body_wrench(link.mass, link.com, link.inertia, omega, omega_dot, v_dot)
        payload = None if link.payload is None else body_wrench(*link.payload, omega, omega_dot, v_dot)
        motions.append(LinkMotion(
            rotation=rotation, position=position, omega=omega, omega_dot=omega_dot, v=v, v_dot=v_dot,
            vc_dot=vc_dot, F=force, N=moment, payload=payload,
        ))
    return motions, frames


def inward(chain, motions, frames, f_tip=vec3.ZERO, n_tip=vec3.ZERO):
    """Inward iteration from the tool to the base: ``(f, n, tau)`` per link.

    ``f_tip``, ``n_tip``: force [N] and moment [N m] that the tool exerts on the
    environment, in tool-frame axes, the moment about the tool origin.
    ``f[i]``, ``n[i]`` are exerted on link i by link i-1, in frame {i}; ``tau``
    excludes friction.
    """
    f_next, n_next = f_tip, n_tip
    f_out, n_out, tau = [], [], []
    next_frames = frames[1:]
    for link, motion, (rotation, position) in zip(reversed(chain.links), reversed(motions), reversed(next_frames)):
        f_rot = vec3.mat_vec(rotation, f_next)
        f_i = vec3.add(f_rot, motion.F)
        n_i = vec3.add(vec3.add(vec3.add(motion.N, vec3.mat_vec(rotation, n_next)),
                                vec3.cross(link.com, motion.F)),
                       vec3.cross(position, f_rot))
        if motion.payload is not None:
            _, force, moment = motion.payload
            f_i = vec3.add(f_i, force)
            n_i = vec3.add(n_i, vec3.add(moment, vec3.cross(link.payload[1], force)))
        f_out.append(f_i)
        n_out.append(n_i)
        tau.append(n_i[2] if link.revolute else f_i[2])
        f_next, n_next = f_i, n_i
    return f_out[::-1], n_out[::-1], tau[::-1]


def friction(chain, qd, mode):
    """Joint friction viscous * qd + coulomb * sign(qd) [N m or N], per joint; qd [rad/s or m/s].

    ``mode.sign`` is 0 within the zero-rate band (numeric modes: ``|qd| <= REST_BAND`` of
    :mod:`spacedyn.core.scalars`, 1e-9): a joint at rest has no Coulomb term (static friction is not
    modelled); symbolic mode writes sympy's sign(qd)."""
    return [link.viscous * w + link.coulomb * mode.sign(w) if link.coulomb != 0 else link.viscous * w
            for link, w in zip(chain.links, qd)]


def tool_wrench(frames, f_ext, mount=None):
    """(force, moment) of the base-axes wrench ``f_ext`` (6 scalars) in tool-frame axes; ``mount``: a
    chain's mount (then ``f_ext`` is in world axes)."""
    rotation = vec3.IDENTITY if mount is None else mount[0]
    for r, _ in frames:
        rotation = vec3.mat_mat(rotation, r)
    return vec3.mat_t_vec(rotation, tuple(f_ext[:3])), vec3.mat_t_vec(rotation, tuple(f_ext[3:]))


def torques(chain, q, qd, qdd, mode, f_ext=None, gravity=True, with_friction=True):
    """Joint torques/forces only (the scalar path the compiled functions are traced from)."""
    motions, frames = outward(chain, q, qd, qdd, mode, gravity)
    f_tip, n_tip = tool_wrench(frames, f_ext, chain.mount) if f_ext is not None else (vec3.ZERO, vec3.ZERO)
    tau = inward(chain, motions, frames, f_tip, n_tip)[2]
    if with_friction:
        tau = [t + fr for t, fr in zip(tau, friction(chain, qd, mode))]
    return tau


@dataclass
class NewtonEulerResult:
    """Every quantity of the method for one call of :func:`newton_euler`.

    Per-link lists (index 0 is link 1), each vector in the link's own frame {i}:
    ``R``, ``P`` (T(i-1,i)); outward ``omega``, ``omega_dot``, ``v``, ``v_dot``,
    ``vc_dot``, ``F``, ``N``; inward ``f``, ``n``. ``tau`` is the joint
    torque/force vector including ``friction``; ``f_tip``, ``n_tip`` the
    end-effector wrench in tool axes. Numeric vectors are arrays (3,) (or
    (N, 3) for a batch), symbolic ones sympy 3x1 Matrices.
    """

    R: list
    P: list
    omega: list
    omega_dot: list
    v: list
    v_dot: list
    vc_dot: list
    F: list
    N: list
    f: list
    n: list
    friction: object
    f_tip: object
    n_tip: object
    tau: object


def newton_euler(robot, q, qd, qdd, f_ext=None):
    """Run the recursive Newton-Euler method and keep every intermediate quantity.

    ``q``, ``qd``, ``qdd``: joint positions [rad or m], rates and accelerations,
    one state (n,), a batch (N, n), or sympy values (then every result is a
    sympy expression; a robot from :meth:`Robot.symbolic` keeps its parameters
    as symbols). ``f_ext``: wrench [fx, fy, fz, mx, my, mz] that the end-effector
    exerts on the environment [N, N m], base-frame axes (world axes for a mounted fixed base),
    moment about the tool origin; then tau = M qdd + V + G + F + J^T f_ext.
    """
    mode, cols = prepare(robot, {"q": q, "qd": qd, "qdd": qdd, "f_ext": f_ext}, {"f_ext": 6})
    chain = robot.chain()
    motions, frames = outward(chain, cols["q"], cols["qd"], cols["qdd"], mode)
    f_tip, n_tip = tool_wrench(frames, cols["f_ext"], chain.mount) if f_ext is not None else (vec3.ZERO, vec3.ZERO)
    f, n, tau = inward(chain, motions, frames, f_tip, n_tip)
    fr = friction(chain, cols["qd"], mode)
    column = (lambda v: [[c] for c in v]) if mode.symbolic else list
    vectors = lambda items: [pack(mode, column(v)) for v in items]  # noqa: E731
    return NewtonEulerResult(
        R=[pack(mode, m.rotation) for m in motions],
        P=vectors(m.position for m in motions),
        omega=vectors(m.omega for m in motions),
        omega_dot=vectors(m.omega_dot for m in motions),
        v=vectors(m.v for m in motions),
        v_dot=vectors(m.v_dot for m in motions),
        vc_dot=vectors(m.vc_dot for m in motions),
        F=vectors(m.F for m in motions),
        N=vectors(m.N for m in motions),
        f=vectors(f), n=vectors(n),
        friction=pack(mode, column(fr)),
        f_tip=pack(mode, column(f_tip)), n_tip=pack(mode, column(n_tip)),
        tau=pack(mode, column([t + x for t, x in zip(tau, fr)])),
    )
