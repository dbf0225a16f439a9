"""Simulating a fixed-base arm: forward dynamics integrated in time, with its energy bookkeeping.

:func:`simulate` integrates M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext = tau with
``scipy.integrate.solve_ivp`` (DOP853 by default) on the state [q, qd], with qdd from
:func:`spacedyn.forward_dynamics` (one state per call, the compiled one-state path). The drive is
none (the arm falls or swings), constant torques, or a controller ``torques(t, q, qd)``;
:func:`computed_torque` builds one from a model of the arm and a reference :class:`~spacedyn.trajectory.Motion`.
For an arm on a free-floating spacecraft use :func:`spacedyn.floating.simulate_floating`.

Units and frames (as in the rest of spacedyn):

* t [s]; q [rad or m], qd [rad/s or m/s], qdd [rad/s^2 or m/s^2]; tau [N m or N];
* ``f_ext`` = [fx, fy, fz, mx, my, mz] [N, N m]: the wrench the end-effector **exerts on** the
  environment, base-frame {0} axes, moment about the tool origin (tau = ... + J^T f_ext);
* energies and work [J]. Kinetic energy 1/2 qd^T M(q) qd; potential energy -sum m_i g . c_i over
  the links and the payload, with g the robot's gravity [m/s^2] and c_i the centres of mass [m],
  both in {0} (zero when every centre of mass is at the origin of {0}: only differences matter);
* ``work``: done on the arm by the joint drives, integral of tau . qd; ``friction_work``: dissipated
  by the joint friction, integral of F(qd) . qd >= 0; ``wrench_work``: done by the end-effector on
  the environment, integral of f_ext . (J qd). The three are integrated as extra ODE states, so
  they are as accurate as the motion itself, and

      (KE + PE) - (KE0 + PE0) = work - friction_work - wrench_work     (the energy balance).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from spacedyn.algorithms.kinematics import frame_poses, jacobian
from spacedyn.applications.trajectory import Motion
from spacedyn.backends.dispatch import warm
from spacedyn.model.chain import world_gravity
from spacedyn.numeric.fixed import KERNELS, forward_dynamics, friction_torques, inverse_dynamics, mass_matrix

__all__ = ["ComputedTorque", "Trajectory", "computed_torque", "kinetic_energy", "potential_energy", "simulate"]


# --------------------------------------------------------------------------------------------
# Energies
# --------------------------------------------------------------------------------------------

def _bodies(chain):
    """(link index from 0, mass, centre of mass in {i}) of every link body and of the payload (in {n})."""
    for i, link in enumerate(chain.links):
        yield i, float(link.mass), np.array(link.com, dtype=float)
    payload = chain.links[-1].payload if chain.links else None
    if payload is not None:
        yield len(chain.links) - 1, float(payload[0]), np.array(payload[1], dtype=float)


def potential_energy(robot, q):
    """Gravitational potential energy -sum m_i g . c_i [J] of the links and the payload, scalar or (N,).

    ``g`` is the robot's gravity [m/s^2] and ``c_i`` each centre of mass [m], in base-frame {0}
    axes, measured from the origin of {0}. Its gradient is G(q): dPE/dq = gravity_torques(robot, q).
    """
    _numeric(robot, "potential_energy")
    chain = robot.chain()
    gravity = np.array(world_gravity(chain), dtype=float)  # the poses are in world axes when mounted
    poses = frame_poses(robot, q)                      # {0}, {1} ... {n}, {T}
    energy = 0.0
    for i, mass, com in _bodies(chain):
        T = poses[i + 1]
        centre = T[..., :3, :3] @ com + T[..., :3, 3]
        energy = energy - mass * (centre @ gravity)
    return energy


def kinetic_energy(robot, q, qd):
    """Kinetic energy 1/2 qd^T M(q) qd [J] of the links and the payload, scalar or (N,)."""
    _numeric(robot, "kinetic_energy")
    qd = np.asarray(qd, dtype=float)
    M = mass_matrix(robot, q)
    return 0.5 * np.einsum("...i,...ij,...j->...", qd, M, qd)


# --------------------------------------------------------------------------------------------
# The result
# --------------------------------------------------------------------------------------------

@dataclass
class Trajectory:
    """A simulated motion of a fixed-base arm, every array with time first (K samples).

    ``t`` (K,) [s]; ``q``, ``qd``, ``qdd`` (K, n) [rad, rad/s, rad/s^2 or m, m/s, m/s^2];
    ``tau`` (K, n) the applied joint torques [N m or N]; ``f_ext`` (K, 6) the end-effector wrench
    [N, N m] (base axes, moment about the tool origin), None without one; ``kinetic_energy`` and
    ``potential_energy`` (K,) [J] (see :func:`kinetic_energy`, :func:`potential_energy`);
    ``work`` (K,) [J] done by the drives since t_span[0], integral of tau . qd;
    ``friction_work`` (K,) [J] dissipated by joint friction, integral of F(qd) . qd (>= 0,
    non-decreasing); ``wrench_work`` (K,) [J] done by the end-effector on the environment,
    integral of f_ext . (J qd), None without ``f_ext``; ``solution`` scipy's OdeResult.
    """

    robot: object
    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    tau: np.ndarray
    f_ext: np.ndarray | None
    kinetic_energy: np.ndarray
    potential_energy: np.ndarray
    work: np.ndarray
    friction_work: np.ndarray
    wrench_work: np.ndarray | None
    solution: object

    @property
    def energy(self) -> np.ndarray:
        """(K,) mechanical energy KE + PE [J]."""
        return self.kinetic_energy + self.potential_energy

    @property
    def energy_balance(self) -> np.ndarray:
        """(K,) [J] (KE + PE) - (KE0 + PE0) - work + friction_work (+ wrench_work): ~0 up to the
        integration error. Measured from the first sample (t[0])."""
        balance = (self.energy - self.energy[0]) - (self.work - self.work[0]) \
            + (self.friction_work - self.friction_work[0])
        if self.wrench_work is not None:
            balance = balance + (self.wrench_work - self.wrench_work[0])
        return balance

    def __repr__(self) -> str:
        name = getattr(self.robot, "name", "robot")
        return (f"Trajectory({name}, {self.t.size} samples, t = {self.t[0]:g} ... {self.t[-1]:g} s, "
                f"work {self.work[-1]:.6g} J, friction work {self.friction_work[-1]:.6g} J)")


# --------------------------------------------------------------------------------------------
# Input checks
# --------------------------------------------------------------------------------------------

def _numeric(robot, what):
    if getattr(robot, "is_symbolic", False):
        raise TypeError(f"{what} is numeric; use robot.numeric() for a symbolic robot")


def _fixed_base(robot, what="simulate"):
    if not hasattr(robot, "dof") or not hasattr(robot, "chain"):
        raise ValueError(f"{what} needs a robot (spacedyn.load_robot), got {type(robot).__name__}")
    if robot.base is not None:
        raise ValueError(f"{robot.name} has a free-floating base: {what} is for a fixed-base arm; "
                         "use spacedyn.floating.simulate_floating(robot, t_span, q0, qd0, torques=...), "
                         "which moves the spacecraft too")
    _numeric(robot, what)


def _array(name, value, shape, unit):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be numbers [{unit}], got {type(value).__name__}") from None
    if arr.shape != shape:
        raise ValueError(f"{name} has shape {arr.shape}; expected {shape} [{unit}]")
    if not np.isfinite(arr).all():
        raise ValueError(f"{name} holds non-finite values")
    return arr


def _positive(name, value, unit=""):
    try:
        x = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a positive number{unit}, got {value!r}") from None
    if not (math.isfinite(x) and x > 0):
        raise ValueError(f"{name} must be a positive number{unit}, got {x}")
    return x


def _drive(value, width, name, unit):
    """None, a constant (width,) or a callable f(t, q, qd) -> a checked callable returning (width,)."""
    if value is None:
        zero = np.zeros(width)
        return lambda t, q, qd: zero
    if callable(value):
        def call(t, q, qd):
            raw = value(t, q, qd)
            try:
                out = np.asarray(raw, dtype=float)
            except (TypeError, ValueError):
                raise ValueError(f"{name}(t, q, qd) must return numbers [{unit}], got "
                                 f"{type(raw).__name__}") from None
            if out.shape != (width,):
                raise ValueError(f"{name}(t, q, qd) returned shape {out.shape}; expected ({width},) [{unit}]")
            if not np.isfinite(out).all():
                raise ValueError(f"{name}(t, q, qd) returned non-finite values at t = {t:.9g} s: {out}")
            return out
        return call
    constant = _array(name, value, (width,), unit)
    return lambda t, q, qd: constant


# --------------------------------------------------------------------------------------------
# The simulator
# --------------------------------------------------------------------------------------------

def simulate(robot, t_span, q0, qd0=None, torques=None, *, f_ext=None, t_eval=None, rtol=1e-9, atol=1e-9,
             method="DOP853", max_step=None) -> Trajectory:
    """Simulate a fixed-base arm from (q0, qd0) over ``t_span`` = (t0, t1) [s] with ``solve_ivp``.

    ``q0`` (n,) [rad or m] and ``qd0`` (n,) [rad/s or m/s] (default zero) start the motion.
    ``torques`` [N m or N] drives the joints: None (no drive: the arm falls or swings under its
    weight and friction), a constant (n,), or a callable ``torques(t, q, qd) -> (n,)`` (a
    controller, e.g. :func:`computed_torque`; called at the solver's stages and again at the
    output times, so it should not keep state). ``f_ext`` [N, N m]: None, a constant (6,) or a
    callable ``f_ext(t, q, qd) -> (6,)``, the wrench the end-effector exerts on the environment
    (base axes, moment about the tool origin). Joint friction F(qd) comes from the robot file.

    ``t_eval`` (K,) [s] the output times (increasing, within t_span; default: the solver's steps);
    ``rtol``, ``atol``, ``method`` (default DOP853) and ``max_step`` [s] go to ``solve_ivp``. The
    state is [q, qd, work, friction_work, wrench_work]: the work terms are integrated with the
    motion. Returns a :class:`Trajectory` (its ``energy_balance`` is ~0).

    Raises ValueError for a free-floating robot (use :func:`spacedyn.floating.simulate_floating`),
    wrong shapes or non-finite inputs, RuntimeError if the solver fails.
    """
    from scipy.integrate import solve_ivp

    _fixed_base(robot)
    n = robot.dof
    try:
        span = [float(x) for x in t_span]
    except (TypeError, ValueError):
        raise ValueError(f"t_span must be (t0, t1) [s], got {t_span!r}") from None
    if len(span) != 2 or not all(map(math.isfinite, span)) or not span[1] > span[0]:
        raise ValueError(f"t_span must be two finite times (t0, t1) [s] with t1 > t0, got {t_span!r}")
    q0 = _array("q0", q0, (n,), "rad or m")
    qd0 = np.zeros(n) if qd0 is None else _array("qd0", qd0, (n,), "rad/s or m/s")
    torque = _drive(torques, n, "torques", "N m or N")
    wrench = None if f_ext is None else _drive(f_ext, 6, "f_ext", "N, N m")
    if t_eval is not None:
        t_eval = np.asarray(t_eval, dtype=float)
        if t_eval.ndim != 1 or t_eval.size == 0 or not np.isfinite(t_eval).all():
            raise ValueError(f"t_eval must be (K,) finite times [s], got shape {t_eval.shape}")
        if (np.diff(t_eval) <= 0).any():
            raise ValueError("t_eval must be strictly increasing")
        if t_eval[0] < span[0] or t_eval[-1] > span[1]:
            raise ValueError(f"t_eval must lie within t_span [{span[0]:g}, {span[1]:g}] s, got "
                             f"[{t_eval[0]:g}, {t_eval[-1]:g}] s")
    rtol = _positive("rtol", rtol)
    max_step = np.inf if max_step is None else _positive("max_step", max_step, " [s]")
    try:
        np.linalg.cholesky(mass_matrix(robot, q0))
    except np.linalg.LinAlgError:
        raise ValueError(f"{robot.name}: the mass matrix M(q0) is not positive definite (a massless "
                         "link or chain?): the motion is not determined by the torques") from None
    # Fail fast on a drive of the wrong shape, before the solver starts.
    torque(span[0], q0, qd0)
    if wrench is not None:
        wrench(span[0], q0, qd0)
    warm(robot, KERNELS["fd" if wrench is None else "fd_f"])     # the per-state forward dynamics, compiled now
    if isinstance(torques, ComputedTorque):
        warm(torques.model, KERNELS["tau"])
    chain = robot.chain()
    frictionless = all(float(link.viscous) == 0 and float(link.coulomb) == 0 for link in chain.links)

    def rhs(t, y):
        q, qd = y[:n], y[n:2 * n]
        tau = torque(t, q, qd)
        if wrench is None:
            qdd = forward_dynamics(robot, q, qd, tau)
            wrench_power = 0.0
        else:
            w = wrench(t, q, qd)
            qdd = forward_dynamics(robot, q, qd, tau, w)
            wrench_power = float(w @ (jacobian(robot, q) @ qd))
        friction_power = 0.0 if frictionless else float(friction_torques(robot, qd) @ qd)
        return np.concatenate([qd, qdd, [float(tau @ qd), friction_power, wrench_power]])

    y0 = np.concatenate([q0, qd0, [0.0, 0.0, 0.0]])
    sol = solve_ivp(rhs, span, y0, method=method, t_eval=t_eval, rtol=rtol, atol=atol, max_step=max_step)
    if not sol.success:
        raise RuntimeError(f"the simulation failed: {sol.message}")
    t, Y = sol.t, sol.y.T
    q, qd = Y[:, :n], Y[:, n:2 * n]
    tau = np.array([torque(tk, qk, qdk) for tk, qk, qdk in zip(t, q, qd)]).reshape(len(t), n)
    if wrench is None:
        W = None
        qdd = forward_dynamics(robot, q, qd, tau)
    else:
        W = np.array([wrench(tk, qk, qdk) for tk, qk, qdk in zip(t, q, qd)]).reshape(len(t), 6)
        qdd = forward_dynamics(robot, q, qd, tau, W)
    return Trajectory(
        robot=robot, t=t, q=q, qd=qd, qdd=qdd, tau=tau, f_ext=W,
        kinetic_energy=kinetic_energy(robot, q, qd), potential_energy=potential_energy(robot, q),
        work=Y[:, 2 * n], friction_work=Y[:, 2 * n + 1], wrench_work=None if W is None else Y[:, 2 * n + 2],
        solution=sol,
    )


# --------------------------------------------------------------------------------------------
# Computed-torque control
# --------------------------------------------------------------------------------------------

class ComputedTorque:
    """A computed-torque controller, ``tau = controller(t, q, qd)`` [N m or N] (see :func:`computed_torque`).

    ``model`` the robot the controller believes it drives; ``reference`` the motion it tracks;
    ``kp`` (n,) [1/s^2], ``kd`` (n,) [1/s] the gains. ``reference_at(t)`` gives the reference
    (q_ref, qd_ref, qdd_ref) at a time [s] ((n,) each) or at times (K,) ((K, n) each).
    """

    def __init__(self, model, reference, kp, kd):
        if not hasattr(model, "dof") or not hasattr(model, "chain"):
            raise ValueError(f"computed_torque needs a model robot (spacedyn.load_robot), got "
                             f"{type(model).__name__}")
        _numeric(model, "computed_torque")
        n = model.dof
        self.model = model
        self.reference = reference
        self.kp = _gain("kp", kp, n, "1/s^2")
        self.kd = _gain("kd", kd, n, "1/s")
        self._sample = joint_reference(reference, n)

    def reference_at(self, t):
        """(q_ref, qd_ref, qdd_ref) at ``t`` [s]: (n,) each for one time, (K, n) each for (K,) times."""
        if np.ndim(t) == 0:
            return self._sample(float(t))
        times = np.asarray(t, dtype=float)
        rows = [self._sample(float(tk)) for tk in times]
        return tuple(np.array([r[k] for r in rows]).reshape(times.size, self.model.dof) for k in range(3))

    def __call__(self, t, q, qd):
        q_ref, qd_ref, qdd_ref = self._sample(float(t))
        q, qd = np.asarray(q, dtype=float), np.asarray(qd, dtype=float)
        command = qdd_ref + self.kd * (qd_ref - qd) + self.kp * (q_ref - q)
        return inverse_dynamics(self.model, q, qd, command)      # M(q) command + V + G + F of the model

    def __repr__(self) -> str:
        return (f"ComputedTorque(model {self.model.name}, kp {self.kp.tolist()} 1/s^2, "
                f"kd {self.kd.tolist()} 1/s, reference {self.reference!r})")


def _gain(name, value, n, unit):
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be one number or one per joint [{unit}], got {type(value).__name__}") from None
    if arr.ndim == 0:
        arr = np.full(n, float(arr))
    if arr.shape != (n,):
        raise ValueError(f"{name} has shape {arr.shape}; expected one number or one per joint, ({n},) [{unit}]")
    if not (np.isfinite(arr).all() and (arr >= 0).all()):
        raise ValueError(f"{name} must be finite and >= 0 [{unit}], got {arr.tolist()}")
    return arr


def joint_reference(reference, n, name="reference"):
    """A function t [s] -> (q, qd, qdd), each (n,) [rad, rad/s, rad/s^2 or m, m/s, m/s^2], from ``reference``:
    a :class:`~spacedyn.trajectory.Motion` (exact with ``sample`` where it has an exact form, else a cubic
    Hermite interpolation of its samples; at rest at its end positions outside its times) or a callable
    t -> (q, qd, qdd). ``name`` is what messages call it."""
    the = "the " if name == "reference" else "the motion "
    if isinstance(reference, Motion):
        if reference.dof != n:
            raise ValueError(f"{the}{name} has {reference.dof} joints; the model has {n}")
        start, end = float(reference.t[0]), float(reference.t[-1])
        first, last = reference.q[0].copy(), reference.q[-1].copy()
        zero = np.zeros(n)
        try:
            reference.sample(start)
            exact = True
        except ValueError:                       # given as samples: no exact form between them
            exact = False
        if exact:
            def inside(t):
                state = reference.sample(t)           # one time: a JointState of (n,) arrays
                return state.q, state.qd, state.qdd
        else:
            from scipy.interpolate import CubicHermiteSpline

            if len(reference) < 2:
                raise ValueError(f"a {name} given as samples needs at least 2 of them")
            position = CubicHermiteSpline(reference.t, reference.q, reference.qd, axis=0)
            rate = CubicHermiteSpline(reference.t, reference.qd, reference.qdd, axis=0)

            def inside(t):
                qdd = np.array([np.interp(t, reference.t, reference.qdd[:, j]) for j in range(n)])
                return position(t), rate(t), qdd

        def sample(t):
            if t <= start:
                return (first, zero, zero) if t < start else inside(start)
            if t >= end:
                return (last, zero, zero) if t > end else inside(end)
            return inside(t)

        return sample
    if callable(reference):
        def call(t):
            out = tuple(np.asarray(x, dtype=float) for x in reference(t))
            if len(out) != 3 or any(x.shape != (n,) for x in out):
                raise ValueError(f"{name}(t) must return (q, qd, qdd), three ({n},) arrays")
            return out
        return call
    raise ValueError(f"{name} must be a spacedyn.trajectory.Motion (quintic, trapezoidal, waypoints, "
                     f"from_samples) or a callable t -> (q, qd, qdd), got {type(reference).__name__}")


def computed_torque(model_robot, reference, kp, kd) -> ComputedTorque:
    """A computed-torque controller tracking ``reference``, for :func:`simulate`'s ``torques=``.

    tau = M(q) (qdd_ref + kd (qd_ref - qd) + kp (q_ref - q)) + V(q, qd) + G(q) + F(qd), with M, V,
    G, F those of ``model_robot``: what the controller believes the arm to be. With a model equal
    to the simulated robot the tracking error e = q_ref - q obeys e'' + kd e' + kp e = 0 (it stays
    0 from a start on the reference); a model that differs (a stale one: a payload the model does
    not know about, another gravity) leaves an error. ``kp`` [1/s^2] and ``kd`` [1/s]: one number
    or one per joint, >= 0 (kd = 2 sqrt(kp) is critically damped).

    ``reference``: a :class:`~spacedyn.trajectory.Motion`, evaluated exactly with ``motion.sample(t)``
    where it can be (quintic, trapezoidal, waypoints), otherwise interpolated between its samples
    (cubic Hermite in q and qd, linear in qdd); before its start and after its end the reference holds
    its first or last position at rest (qd_ref = qdd_ref = 0). A callable ``reference(t) -> (q, qd,
    qdd)`` is accepted too.
    """
    return ComputedTorque(model_robot, reference, kp, kd)
