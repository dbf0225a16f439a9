"""The one dispatch of the numeric functions: compiled code when there is some, else the Python tape.

Every numeric function of :mod:`spacedyn.numeric` (fixed base, free floating, the regressor) is
described by a :class:`Kernel`: how to record it on a :class:`~spacedyn.core.tape.Tape` from the
shared algorithms, its inputs, and what its outputs mean. :func:`run` then

* calls the robot's compiled kernel when there is one (the hot path: float64 arrays straight to C,
  two lookups on the robot's cache);
* else asks the compiled backend (:func:`spacedyn.backends.compiled.call`: load a cached module,
  compile once the function pays, convert inputs it does not take as they are);
* else checks the inputs (:func:`spacedyn.core.scalars.prepare`), records the tape once per robot
  (one recording serves both backends), compiles it to straight-line Python, runs it on one state
  or a batch and post-processes the outputs (``plain``, ``sym``: a symmetric matrix from its lower
  triangle, ``solve``: M^-1 (rhs - bias), with ``rate`` the free-floating simulator's state rate), and
  counts the time towards compiling the function (``SPACEDYN_COMPILE_AFTER``).

Symbolic inputs are not this module's: :func:`run` returns None for them (or raises the kernel's
TypeError), and the numeric function takes its symbolic path. Units and frames are those of the
function a kernel describes (SI; see :mod:`spacedyn.numeric.fixed` and :mod:`spacedyn.numeric.floating`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Callable

import numpy as np

from spacedyn.backends import compiled as cb
from spacedyn.backends.csource import KernelSpec
from spacedyn.core import tape as tp
from spacedyn.core.scalars import Mode, prepare

#: The mode the recipes record in: numeric, one state, the tape's sin, cos and sign.
TAPE_MODE = Mode(False, None, tp.sin, tp.cos, tp.sign)


@dataclass(frozen=True, eq=False)
class Kernel:
    """One numeric function as the dispatch sees it.

    ``name``: its name in ``robot.cache.kernels`` and :func:`spacedyn.backend_info` (``"tau"``, ``"fl_H"``).
    ``tape``: the name of its recorded tape in ``robot.cache.tapes`` / ``python`` (kernels that share one
    have the same ``record``). ``record(robot) -> (tape, outputs, signature)``: the recipe, the
    algorithms run on the tape's inputs ``signature`` (stems: ``q``, ``qd``, ``o`` the quaternion ...).
    ``inputs``: ((public name, width), ...) in call order, width an int, None for the robot's n, or a
    function of n. ``stems``: tape stem -> public name, or (public name, offset) into it (a dict, or a
    function of n giving one). ``post``: ``plain`` (the outputs, shaped by ``shape(n, count)`` when
    given, else (count,)), ``sym`` (the lower triangle, column by column, of a symmetric
    (n + ``extra``)-square matrix) or ``solve`` (that triangle, then a bias b: the result is
    M^-1 (r - b), r the concatenation of ``rhs``: (public name or None for zeros, width) pairs).
    ``quaternion``: the public input whose entries 3:7 are the orientation quaternion [x, y, z, w]
    (normalised into the tape's ``o``). ``rate``: ``solve`` gives the free-floating simulator's state
    rate (:func:`state_rate`). ``check(robot)``: called before the inputs are checked (raises for a
    robot the function does not take). ``symbolic``: the TypeError message for sympy inputs; empty:
    :func:`run` returns None and the caller computes symbolically. ``label``: put in the C name.
    """

    name: str
    tape: str
    record: Callable
    inputs: tuple
    stems: object
    post: str = "plain"
    extra: int = 0
    shape: Callable | None = None
    rhs: tuple = ()
    quaternion: str | None = None
    rate: bool = False
    check: Callable | None = None
    symbolic: str = ""
    label: str = ""


def _width(width, n: int) -> int:
    if width is None:
        return n
    return width(n) if callable(width) else width


def recorded(robot, kernel: Kernel):
    """(tape, outputs, signature) of ``kernel`` for ``robot``, recorded once and kept in ``robot.cache.tapes``
    until :func:`python_tape` compiles it: one recording serves the Python tape and the compiled backend."""
    tapes = robot.cache.tapes
    found = tapes.get(kernel.tape)
    if found is None:
        found = tapes[kernel.tape] = kernel.record(robot)
    return found


def python_tape(robot, kernel: Kernel) -> tp.Compiled:
    """The straight-line Python of ``kernel``'s tape for ``robot`` (kept in ``robot.cache.python``)."""
    python = robot.cache.python
    found = python.get(kernel.tape)
    if found is None:
        done = robot.cache.tapes.pop(kernel.tape, None)  # recorded already for the compiled backend
        tape, outputs, signature = done or kernel.record(robot)
        found = python[kernel.tape] = tape.compile(outputs, signature)
    return found


def kernel_spec(robot, kernel: Kernel) -> KernelSpec:
    """The compiled backend's :class:`~spacedyn.backends.csource.KernelSpec` of ``kernel`` for ``robot``: the
    same recorded tape as the Python backend's."""
    n = robot.dof
    size = n + kernel.extra
    tape, outputs, _ = recorded(robot, kernel)
    stems = kernel.stems(n) if callable(kernel.stems) else kernel.stems
    if kernel.post == "sym":
        shape = (size, size)
    elif kernel.rate:
        shape = (15 + 2 * n,)
    elif kernel.post == "solve":
        shape = (size,)
    else:
        shape = kernel.shape(n, len(outputs)) if kernel.shape is not None else (len(outputs),)
    rhs = tuple((name, _width(width, n)) for name, width in kernel.rhs) if kernel.post == "solve" else ()
    return KernelSpec(name=f"{robot.name} {kernel.label}{kernel.name}", tape=tape, outputs=outputs,
                      inputs=tuple((name, _width(width, n)) for name, width in kernel.inputs), stems=stems,
                      out_shape=shape, post=kernel.post, size=size, rhs=rhs, quaternion=kernel.quaternion,
                      rate=n if kernel.rate else None)


def run(robot, kernel: Kernel, args):
    """``kernel`` of ``robot`` on ``args`` (its inputs in call order: one state or a batch (N, ...)).

    Returns the function's numpy result; None for symbolic inputs when the kernel has no ``symbolic``
    message (the caller's symbolic path). Raises ValueError naming an input of the wrong shape or
    with non-finite values. Units and frames: those of the numeric function ``kernel`` describes.
    """
    found = robot.cache.kernels.get(kernel.name)
    if found is not None and cb.ENABLED:
        function = found.function
        if function is not None:
            out = function(*args)               # the hot path: float64 arrays straight to C
            if type(out) is not int:
                return out
    return _run(robot, kernel, args)


def _run(robot, kernel: Kernel, args):
    out = cb.call(robot, kernel.name, args, lambda: kernel_spec(robot, kernel))
    if out is not None:
        return out
    start = cb.timer()
    if kernel.check is not None:
        kernel.check(robot)
    n = robot.dof
    names = [name for name, _ in kernel.inputs]
    mode, cols = prepare(robot, dict(zip(names, args)), {name: _width(w, n) for name, w in kernel.inputs})
    if mode.symbolic:
        if kernel.symbolic:
            raise TypeError(kernel.symbolic)
        return None
    if kernel.quaternion is not None:
        cols["o"] = _unit_quaternion(cols[kernel.quaternion][3:7], mode)
    compiled = python_tape(robot, kernel)
    stems = kernel.stems(n) if callable(kernel.stems) else kernel.stems
    tape_args = []
    for stem in compiled.signature:
        source = "o" if stem == "o" else stems[stem]
        if isinstance(source, str):
            tape_args.append(cols[source])
        else:
            name, offset = source
            tape_args.append(cols[name][offset:offset + compiled.widths[stem]])
    if mode.batch is None:
        out = np.array(compiled.scalar(*tape_args), dtype=float)
    else:
        out = compiled.batch(mode.batch, *tape_args)
    out = _post(kernel, n, out, dict(zip(names, args)))
    cb.spend(robot, kernel.name, cb.timer() - start)
    return out


def _unit_quaternion(quat, mode):
    if mode.batch is None:
        norm = math.sqrt(sum(c * c for c in quat))
        if norm == 0:
            raise ValueError("pose: the orientation quaternion is zero")
    else:
        norm = np.sqrt(sum(c * c for c in quat))
        if not np.all(norm > 0):
            raise ValueError("pose: an orientation quaternion is zero")
    return [c / norm for c in quat]


def _post(kernel: Kernel, n: int, out, inputs):
    size = n + kernel.extra
    if kernel.post == "plain":
        return out if kernel.shape is None else out.reshape(out.shape[:-1] + kernel.shape(n, out.shape[-1]))
    if kernel.post == "sym":
        return unpack_symmetric(out, size)
    split = size * (size + 1) // 2
    bias = out[..., split:split + size]
    applied = np.zeros(bias.shape)
    offset = 0
    for name, width in kernel.rhs:
        width = _width(width, n)
        if name is not None:
            applied[..., offset:offset + width] = np.asarray(inputs[name], dtype=float)
        offset += width
    nu_dot = np.linalg.solve(unpack_symmetric(out[..., :split], size), (applied - bias)[..., None])[..., 0]
    if not kernel.rate:
        return nu_dot
    return state_rate(np.asarray(inputs["y"], dtype=float), n, nu_dot, np.asarray(inputs["tau"], dtype=float),
                      np.asarray(inputs["base_wrench"], dtype=float))


@lru_cache(maxsize=None)
def lower_indices(size: int):
    """(rows, cols): the indices of a ``size``-square lower triangle column by column (rows i >= j), the
    order the recipes record M and H in."""
    rows = np.array([i for j in range(size) for i in range(j, size)])
    cols = np.array([j for j in range(size) for _ in range(j, size)])
    rows.setflags(write=False)
    cols.setflags(write=False)
    return rows, cols


def unpack_symmetric(lower, size: int) -> np.ndarray:
    """The symmetric (..., size, size) matrix whose lower triangle, column by column, is ``lower`` (..., L)
    (M [kg m^2, kg m, kg by entry] or the free-floating H, in the units of the entries)."""
    rows, cols = lower_indices(size)
    out = np.empty(lower.shape[:-1] + (size, size))
    out[..., rows, cols] = lower
    out[..., cols, rows] = lower
    return out


def state_rate(y, n: int, nu_dot, tau, wb):
    """dy/dt of the free-floating simulator's state y = [pose (7), twist (6), q, qd, work, base work].

    The pose is the base centre of mass [m] and the quaternion [x, y, z, w] of {B} in {I}; the twist
    [v_b; omega_b] in inertial axes [m/s, rad/s]; ``nu_dot`` = [twist_dot; qdd]; ``tau`` the joint torques
    [N m or N]; ``wb`` the base wrench [N, N m] (inertial axes). The rate is [v_b, 1/2 (omega_b, 0) * quat,
    nu_dot[:6], qd, nu_dot[6:], tau . qd [W], wb . twist [W]] (the compiled ``rate`` kernels' C form)."""
    out = np.empty(y.shape)
    out[..., 0:3] = y[..., 7:10]
    x, yq, z, w = (y[..., k] for k in range(3, 7))
    ox, oy, oz = (y[..., k] for k in range(10, 13))
    out[..., 3] = 0.5 * (w * ox + (oy * z - oz * yq))
    out[..., 4] = 0.5 * (w * oy + (oz * x - ox * z))
    out[..., 5] = 0.5 * (w * oz + (ox * yq - oy * x))
    out[..., 6] = -0.5 * (ox * x + oy * yq + oz * z)
    out[..., 7:13] = nu_dot[..., :6]
    out[..., 13:13 + n] = y[..., 13 + n:13 + 2 * n]
    out[..., 13 + n:13 + 2 * n] = nu_dot[..., 6:]
    if y.ndim == 1:
        out[-2] = tau @ y[13 + n:13 + 2 * n]
        out[-1] = wb @ y[7:13]
    else:
        out[..., -2] = np.einsum("...i,...i->...", np.broadcast_to(tau, y[..., 13 + n:].shape[:-1] + (n,)),
                                 y[..., 13 + n:13 + 2 * n])
        out[..., -1] = np.einsum("...i,...i->...", np.broadcast_to(wb, y.shape[:-1] + (6,)), y[..., 7:13])
    return out


def warm(robot, kernel: Kernel) -> bool:
    """Compile ``kernel`` for ``robot`` now (the simulators: the loops that pay), unless compiling is off
    (``SPACEDYN_COMPILE_AFTER=inf``, or no compiler). True if it is compiled code."""
    return cb.warm(robot, kernel.name, lambda: kernel_spec(robot, kernel))


__all__ = ["TAPE_MODE", "Kernel", "kernel_spec", "lower_indices", "python_tape", "recorded", "run", "state_rate",
           "unpack_symmetric", "warm"]
