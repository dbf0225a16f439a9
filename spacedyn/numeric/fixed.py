"""Numeric dynamics: tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext.

Each function traces the shared Newton-Euler code once per robot onto a
:class:`~spacedyn.core.tape.Tape`, compiles it to straight-line Python and keeps it
in the robot's cache (:func:`spacedyn.backends.dispatch.run` for all of them). One state (n,) then runs on Python floats; a batch (N, n) runs
every line as one numpy operation over the N states. With a C compiler the same
tape also becomes compiled code (:mod:`spacedyn.backends.compiled`, chosen automatically,
see :func:`spacedyn.backend_info`); M comes from the composite-rigid-body method
(:mod:`spacedyn.algorithms.crba`) and forward dynamics solves M qdd = tau - bias by Cholesky.

Units: q [rad or m], qd [rad/s or m/s], qdd [rad/s^2 or m/s^2], tau [N m or N].
``f_ext`` = [fx, fy, fz, mx, my, mz], the wrench the end-effector exerts on the
environment [N, N m], in base-frame axes, moment about the tool origin.
"""

from __future__ import annotations

import numpy as np

from spacedyn.algorithms import crba
from spacedyn.algorithms.newton_euler import friction, newton_euler, torques
from spacedyn.backends.dispatch import TAPE_MODE, Kernel, run
from spacedyn.core import tape as tp
from spacedyn.core.scalars import prepare


def _record(robot, key):
    """(tape, outputs, signature) of the function ``key``, recorded from the Newton-Euler recursion; M is the
    lower triangle column by column (rows i >= j) by the composite-rigid-body method (:mod:`spacedyn.algorithms.crba`:
    fewer operations than one Newton-Euler run per column)."""
    chain, n, tape = robot.chain(), robot.dof, tp.Tape()
    q = tape.inputs("q", n)
    if key in ("fd", "fd_f"):  # forward dynamics: M and the bias on one tape (shared subexpressions)
        qd = tape.inputs("qd", n)
        f_ext = tape.inputs("w", 6) if key == "fd_f" else None
        outputs = (crba.mass_matrix_lower(chain, q, TAPE_MODE)
                   + torques(chain, q, qd, [0] * n, TAPE_MODE, f_ext=f_ext))
        return tape, outputs, ["q", "qd"] + (["w"] if f_ext else [])
    if key in ("tau", "tau_f"):
        qd, qdd = tape.inputs("qd", n), tape.inputs("qdd", n)
        f_ext = tape.inputs("w", 6) if key == "tau_f" else None
        outputs = torques(chain, q, qd, qdd, TAPE_MODE, f_ext=f_ext)
        signature = ["q", "qd", "qdd"] + (["w"] if f_ext else [])
    elif key == "V":
        qd = tape.inputs("qd", n)
        outputs = torques(chain, q, qd, [0] * n, TAPE_MODE, gravity=False, with_friction=False)
        signature = ["q", "qd"]
    elif key == "G":
        outputs = torques(chain, q, [0] * n, [0] * n, TAPE_MODE, with_friction=False)
        signature = ["q"]
    elif key == "M":
        outputs = crba.mass_matrix_lower(chain, q, TAPE_MODE)
        signature = ["q"]
    else:  # pragma: no cover - internal keys only
        raise KeyError(key)
    return tape, outputs, signature


_STEMS = {"q": "q", "qd": "qd", "qdd": "qdd", "w": "f_ext"}
_SYMBOLIC = "for symbolic {} use spacedyn.derive(robot).{}"


def _kernel(name, inputs, post="plain", symbolic=""):
    """The :class:`~spacedyn.backends.dispatch.Kernel` ``name``: inputs of width n but f_ext's (6)."""
    return Kernel(name=name, tape=name, record=lambda robot: _record(robot, name),
                  inputs=tuple((i, 6 if i == "f_ext" else None) for i in inputs), stems=_STEMS, post=post,
                  rhs=(("tau", None),) if post == "solve" else (), symbolic=symbolic)


#: The kernels of this module's functions (their names are backend_info's).
KERNELS = {k.name: k for k in (
    _kernel("tau", ("q", "qd", "qdd")),
    _kernel("tau_f", ("q", "qd", "qdd", "f_ext")),
    _kernel("M", ("q",), "sym", _SYMBOLIC.format("M", "M")),
    _kernel("V", ("q", "qd"), symbolic=_SYMBOLIC.format("V", "V")),
    _kernel("G", ("q",), symbolic=_SYMBOLIC.format("G", "G")),
    _kernel("fd", ("q", "qd", "tau"), "solve",
            "forward_dynamics is numeric; for symbolic work use spacedyn.derive(robot)"),
    _kernel("fd_f", ("q", "qd", "tau", "f_ext"), "solve",
            "forward_dynamics is numeric; for symbolic work use spacedyn.derive(robot)"),
)}
_TAU, _TAU_F, _M, _V, _G, _FD, _FD_F = (KERNELS[k] for k in ("tau", "tau_f", "M", "V", "G", "fd", "fd_f"))


def inverse_dynamics(robot, q, qd, qdd, f_ext=None):
    """Joint torques/forces tau [N m or N] for one state (n,) or a batch (N, n).

    tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext, with ``f_ext`` the
    wrench the end-effector exerts on the environment (base axes, moment about
    the tool origin), (6,) or (N, 6). Returns (n,) or (N, n). Vectorised over
    the batch; for the full trace of the method use :func:`spacedyn.algorithms.newton_euler`.
    """
    out = run(robot, _TAU, (q, qd, qdd)) if f_ext is None else run(robot, _TAU_F, (q, qd, qdd, f_ext))
    if out is None:  # sympy inputs or a symbolic robot
        return newton_euler(robot, q, qd, qdd, f_ext).tau
    return out


def mass_matrix(robot, q):
    """Joint-space inertia matrix M(q), (n, n) or (N, n, n) [kg m^2, kg m or kg by entry]."""
    return run(robot, _M, (q,))


def coriolis_centrifugal(robot, q, qd):
    """Centrifugal and Coriolis torques V(q, qd) [N m or N], (n,) or (N, n): tau at qdd = 0, no gravity."""
    return run(robot, _V, (q, qd))


def gravity_torques(robot, q):
    """Gravity torques G(q) [N m or N], (n,) or (N, n): tau at rest for the robot's gravity vector."""
    return run(robot, _G, (q,))


def friction_torques(robot, qd):
    """Joint friction F(qd) = viscous * qd + coulomb * sign(qd) [N m or N], (n,) or (N, n); qd [rad/s or m/s].

    sign(qd) = 0 for ``|qd| <= REST_BAND`` (1e-9, :mod:`spacedyn.core.scalars`): a joint at rest has no
    Coulomb term. Sympy input gives sympy's sign(qd)."""
    mode, cols = prepare(robot, {"qd": qd})
    if mode.symbolic:
        return newton_euler(robot, [0] * robot.dof, qd, [0] * robot.dof).friction
    values = friction(robot.chain(), cols["qd"], mode)
    if mode.batch is None:
        return np.array(values, dtype=float)
    out = np.zeros((mode.batch, robot.dof))
    for k, v in enumerate(values):
        out[:, k] = v
    return out


def forward_dynamics(robot, q, qd, tau, f_ext=None):
    """Joint accelerations qdd = M^-1 (tau - V - G - F - J^T f_ext), (n,) or (N, n).

    Inputs as for :func:`inverse_dynamics`, with ``tau`` the applied joint
    torques/forces [N m or N]. Raises numpy.linalg.LinAlgError if M(q) is singular
    (a massless chain).
    """
    return run(robot, _FD, (q, qd, tau)) if f_ext is None else run(robot, _FD_F, (q, qd, tau, f_ext))
