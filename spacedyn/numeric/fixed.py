"""Numeric dynamics: tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext.

Each function traces the shared Newton-Euler code once per robot onto a
:class:`~spacedyn.core.tape.Tape`, compiles it to straight-line Python and caches it
on the robot. One state (n,) then runs on Python floats; a batch (N, n) runs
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
from spacedyn.backends import compiled as compiled_backend
from spacedyn.core import tape as tp
from spacedyn.core.scalars import Mode, prepare

_TAPE_MODE = Mode(False, None, tp.sin, tp.cos, tp.sign)


def _recorded(robot, key):
    """:func:`_record`, kept for the Python backend's :func:`_run` (one tracing serves both backends)."""
    return tp.recorded(robot, key, _record)


def _mass_columns(chain, q, mode):
    """The lower triangle of M, column by column (rows i >= j), by the composite-rigid-body method
    (:mod:`spacedyn.algorithms.crba`: fewer operations than one Newton-Euler run per column)."""
    return crba.mass_matrix_lower(chain, q, mode)


def _record(robot, key):
    """(tape, outputs, signature) of the function ``key``, recorded from the Newton-Euler recursion."""
    chain, n, tape = robot.chain(), robot.dof, tp.Tape()
    q = tape.inputs("q", n)
    if key in ("fd", "fd_f"):  # forward dynamics: M and the bias on one tape (shared subexpressions)
        qd = tape.inputs("qd", n)
        f_ext = tape.inputs("w", 6) if key == "fd_f" else None
        outputs = _mass_columns(chain, q, _TAPE_MODE) + torques(chain, q, qd, [0] * n, _TAPE_MODE, f_ext=f_ext)
        return tape, outputs, ["q", "qd"] + (["w"] if f_ext else [])
    if key in ("tau", "tau_f", "bias", "bias_f"):
        qd = tape.inputs("qd", n)
        qdd = tape.inputs("qdd", n) if key.startswith("tau") else [0] * n
        f_ext = tape.inputs("w", 6) if key.endswith("_f") else None
        outputs = torques(chain, q, qd, qdd, _TAPE_MODE, f_ext=f_ext)
        signature = ["q", "qd"] + (["qdd"] if key.startswith("tau") else []) + (["w"] if f_ext else [])
    elif key == "V":
        qd = tape.inputs("qd", n)
        outputs = torques(chain, q, qd, [0] * n, _TAPE_MODE, gravity=False, with_friction=False)
        signature = ["q", "qd"]
    elif key == "G":
        outputs = torques(chain, q, [0] * n, [0] * n, _TAPE_MODE, with_friction=False)
        signature = ["q"]
    elif key == "M":
        outputs = _mass_columns(chain, q, _TAPE_MODE)
        signature = ["q"]
    else:  # pragma: no cover - internal keys only
        raise KeyError(key)
    return tape, outputs, signature


#: Compiled kernels (spacedyn.backends.compiled): key -> (public inputs, their tape stems, output kind).
_KERNELS = {
    "tau": (("q", "qd", "qdd"), "plain"),
    "tau_f": (("q", "qd", "qdd", "f_ext"), "plain"),
    "M": (("q",), "sym"),
    "V": (("q", "qd"), "plain"),
    "G": (("q",), "plain"),
    "fd": (("q", "qd", "tau"), "solve"),
    "fd_f": (("q", "qd", "tau", "f_ext"), "solve"),
}
_STEMS = {"q": "q", "qd": "qd", "qdd": "qdd", "w": "f_ext"}


def _kernel_spec(robot, key):
    """The :class:`spacedyn.backends.compiled.KernelSpec` of ``key``: the same tape as the Python backend's."""
    names, post = _KERNELS[key]
    n = robot.dof
    tape, outputs, _ = _recorded(robot, key)
    widths = {"f_ext": 6}
    shape = {"plain": (n,), "sym": (n, n), "solve": (n,)}[post]
    return compiled_backend.KernelSpec(
        name=f"{robot.name} {key}", tape=tape, outputs=outputs,
        inputs=tuple((name, widths.get(name, n)) for name in names), stems=_STEMS, out_shape=shape,
        post=post, size=n, rhs=(("tau", n),) if post == "solve" else ())


_kernel = compiled_backend.call   # (robot, key, args, _kernel_spec): the compiled result, or None (Python tape)


def _warm(robot, key):
    """Compile ``key`` for ``robot`` now (the simulators: the loops that pay); True if it is compiled code."""
    return compiled_backend.warm(robot, key, _kernel_spec)


def _run(robot, key, mode, columns, names, record=None):
    """The Python tape of ``key`` (recorded by ``record``, default :func:`_record`) on ``columns``, its time
    counted towards compiling it."""
    start = compiled_backend.timer()
    compiled = tp.traced(robot, key, record or _record)
    args = [columns[name] for name in names]
    if mode.batch is None:
        out = np.array(compiled.scalar(*args), dtype=float)
    else:
        out = compiled.batch(mode.batch, *args)
    compiled_backend.spend(robot, key, compiled_backend.timer() - start)
    return out


def inverse_dynamics(robot, q, qd, qdd, f_ext=None):
    """Joint torques/forces tau [N m or N] for one state (n,) or a batch (N, n).

    tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext, with ``f_ext`` the
    wrench the end-effector exerts on the environment (base axes, moment about
    the tool origin), (6,) or (N, 6). Returns (n,) or (N, n). Vectorised over
    the batch; for the full trace of the method use :func:`spacedyn.algorithms.newton_euler`.
    """
    if f_ext is None:
        out = _kernel(robot, "tau", (q, qd, qdd), _kernel_spec)
    else:
        out = _kernel(robot, "tau_f", (q, qd, qdd, f_ext), _kernel_spec)
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q, "qd": qd, "qdd": qdd, "f_ext": f_ext}, {"f_ext": 6})
    if mode.symbolic:
        return newton_euler(robot, q, qd, qdd, f_ext).tau
    if f_ext is None:
        return _run(robot, "tau", mode, cols, ("q", "qd", "qdd"))
    return _run(robot, "tau_f", mode, cols, ("q", "qd", "qdd", "f_ext"))


def mass_matrix(robot, q):
    """Joint-space inertia matrix M(q), (n, n) or (N, n, n) [kg m^2, kg m or kg by entry]."""
    out = _kernel(robot, "M", (q,), _kernel_spec)
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q})
    if mode.symbolic:
        raise TypeError("for symbolic M use spacedyn.derive(robot).M")
    n = robot.dof
    lower = _run(robot, "M", mode, cols, ("q",))
    rows, cols_ = np.tril_indices(n)
    order = np.lexsort((rows, cols_))  # the compiled outputs run column by column, rows i >= j
    out = np.zeros(lower.shape[:-1] + (n, n))
    out[..., rows[order], cols_[order]] = lower
    out[..., cols_[order], rows[order]] = lower
    return out


def coriolis_centrifugal(robot, q, qd):
    """Centrifugal and Coriolis torques V(q, qd) [N m or N], (n,) or (N, n): tau at qdd = 0, no gravity."""
    out = _kernel(robot, "V", (q, qd), _kernel_spec)
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q, "qd": qd})
    if mode.symbolic:
        raise TypeError("for symbolic V use spacedyn.derive(robot).V")
    return _run(robot, "V", mode, cols, ("q", "qd"))


def gravity_torques(robot, q):
    """Gravity torques G(q) [N m or N], (n,) or (N, n): tau at rest for the robot's gravity vector."""
    out = _kernel(robot, "G", (q,), _kernel_spec)
    if out is not None:
        return out
    mode, cols = prepare(robot, {"q": q})
    if mode.symbolic:
        raise TypeError("for symbolic G use spacedyn.derive(robot).G")
    return _run(robot, "G", mode, cols, ("q",))


def friction_torques(robot, qd):
    """Joint friction F(qd) = viscous * qd + coulomb * sign(qd) [N m or N], (n,) or (N, n)."""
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
    if f_ext is None:
        out = _kernel(robot, "fd", (q, qd, tau), _kernel_spec)
    else:
        out = _kernel(robot, "fd_f", (q, qd, tau, f_ext), _kernel_spec)
    if out is not None:
        return out
    start = compiled_backend.timer()
    mode, cols = prepare(robot, {"q": q, "qd": qd, "tau": tau, "f_ext": f_ext}, {"f_ext": 6})
    if mode.symbolic:
        raise TypeError("forward_dynamics is numeric; for symbolic work use spacedyn.derive(robot)")
    if f_ext is None:
        bias = _run(robot, "bias", mode, cols, ("q", "qd"))
    else:
        bias = _run(robot, "bias_f", mode, cols, ("q", "qd", "f_ext"))
    applied = np.asarray(tau, dtype=float)
    if mode.batch is not None:
        applied = np.broadcast_to(applied, bias.shape)
    out = np.linalg.solve(mass_matrix(robot, q), (applied - bias)[..., None])[..., 0]
    compiled_backend.spend(robot, "fd" if f_ext is None else "fd_f", compiled_backend.timer() - start)
    return out
