"""Design sweeps: :func:`spacedyn.check_task` on every combination of link lengths, masses, gravities
and payloads, in local processes or on a Dask cluster.

    result = sd.sweep(arm, motion, over={"L2": np.linspace(0.3, 0.7, 9), "payload": [0, 1, 2, 3]})
    result.table                       # one row per design: the swept values, worst margin, joint, peak
    result.best()                      # the design with the largest worst margin
    result.plot(x="L2", y="payload")   # heat map of the worst margin, the 0 % contour drawn
    sd.sweep(arm, motion, over=..., client=dask_client)      # on an existing Dask cluster

Keys of ``over``:

* a named parameter of the robot file (``"L2"``, ``"m2"``, ``"m_p"``): values [SI units] set by
  :meth:`Robot.with_parameters`;
* ``"gravity"``: values as for :meth:`Robot.with_gravity` (a preset name such as ``"moon"``, which keeps
  the robot's gravity direction; ``{"preset": ..., "direction": ...}``; or a vector [m/s^2] in {0});
  labelled in the table by the preset name or by the vector;
* ``"payload"``: a payload mass [kg] fixed to the tool frame {T}, a point mass at ``payload_com`` [m]
  in {T} (:meth:`Robot.with_payload`; it replaces any payload the robot carries).

A robot-file parameter of the same name wins over ``"gravity"`` and ``"payload"``: a file with
``payload: {mass: m_p}`` and a parameter ``m_p`` is swept with ``"m_p"``.

Designs are the Cartesian product of the values, in the order of ``over``'s keys, the last key
varying fastest (``itertools.product``). The work is sent as data, never as closures: the robot as its
robot-file mapping (:func:`spacedyn.model.save.robot_to_mapping`, reloaded in each worker with
:func:`spacedyn.load_robot`), the motion as its arrays, each design as its values. Every mode runs the
same function on the same data, so serial, process-pool and Dask results are identical to the bit.
"""

from __future__ import annotations

import concurrent.futures
import difflib
import hashlib
import itertools
import math
import numbers
import os
import threading
import warnings
from dataclasses import dataclass, field

import numpy as np

from spacedyn.core.errors import RobotFileWarning

__all__ = ["sweep", "SweepResult", "Design", "MAX_DESIGNS"]

#: largest grid accepted (designs)
MAX_DESIGNS = 1_000_000
#: columns after the swept keys in :attr:`SweepResult.table`
RESULT_COLUMNS = ("worst_margin", "joint", "peak", "feasible")
#: chunks per worker when ``chunk`` is not given (load balance against per-task overhead)
CHUNKS_PER_WORKER = 4

_PARAMETER, _GRAVITY, PAYLOAD_FIELDS = "parameter", "gravity", "payload"


# --------------------------------------------------------------------------------------------- results

@dataclass(frozen=True)
class Design:
    """One design of a sweep and its verdict.

    ``index``: its row in the table (from 0); ``values``: swept key -> value (numbers as floats, gravity
    as given); ``worst_margin`` [%]: the smallest effort margin over the joints that have an effort limit
    (NaN when none has one); ``joint`` (from 1): the joint that sets it (the one with the highest |tau|
    when no joint has a limit); ``peak`` [N m or N]: that joint's peak |tau|; ``feasible``: the
    check_task verdict, every given limit (effort, rate, acceleration, range) respected.
    """

    index: int
    values: dict
    worst_margin: float
    joint: int
    peak: float
    feasible: bool

    def __str__(self) -> str:
        what = ", ".join(f"{k} = {_label_text(v)}" for k, v in self.values.items())
        margin = "no effort limit" if math.isnan(self.worst_margin) else f"worst margin {self.worst_margin:.1f} %"
        return (f"design {self.index + 1} ({what}): {margin}, joint {self.joint}, peak |tau| {self.peak:.4g}, "
                f"{'feasible' if self.feasible else 'NOT feasible'}")


@dataclass
class SweepResult:
    """The verdicts of a sweep, one per design, in grid order (the last key of ``over`` fastest).

    ``keys``: the swept keys; ``values``: key -> its values (floats; gravities as given); ``labels``:
    key -> what the table shows (floats; a gravity's preset name or vector as text); ``shape``: the
    number of values of each key. Arrays over the designs: ``worst_margin`` [%] (NaN without effort
    limits), ``joint`` (from 1), ``peak`` [N m or N], ``feasible``.

    ``len(result)`` designs; iterating gives each :class:`Design`; ``result[i]`` the i-th;
    :attr:`table` is the whole table; :meth:`grid` one quantity shaped as the grid; :meth:`best`,
    :meth:`plot`, :meth:`robot_for`.
    """

    robot: object = field(repr=False)
    motion: str
    keys: tuple
    values: dict
    labels: dict
    worst_margin: np.ndarray
    joint: np.ndarray
    peak: np.ndarray
    feasible: np.ndarray
    payload_com: tuple = (0.0, 0.0, 0.0)
    kinds: dict = field(default_factory=dict, repr=False)

    @property
    def shape(self) -> tuple:
        return tuple(len(self.values[k]) for k in self.keys)

    def __len__(self) -> int:
        return len(self.worst_margin)

    def __getitem__(self, index: int) -> Design:
        n = len(self)
        if isinstance(index, (bool, np.bool_)) or not isinstance(index, (int, np.integer)):
            raise TypeError(f"a design is picked by its row number, not {type(index).__name__}")
        if not -n <= index < n:
            raise IndexError(f"design {index} of {n}")
        index = int(index) % n
        picks = np.unravel_index(index, self.shape) if self.keys else ()
        return Design(index=index, values={k: self.values[k][i] for k, i in zip(self.keys, picks)},
                      worst_margin=float(self.worst_margin[index]), joint=int(self.joint[index]),
                      peak=float(self.peak[index]), feasible=bool(self.feasible[index]))

    def __iter__(self):
        return (self[i] for i in range(len(self)))

    @property
    def table(self):
        """The table, one row per design: the swept keys, then ``worst_margin`` [%], ``joint`` (from 1),
        ``peak`` [N m or N] and ``feasible``.

        A ``pandas.DataFrame`` (index ``design``, from 0) when pandas can be imported; otherwise a numpy
        structured array with the same field names (floats ``f8``, ``joint`` ``i8``, ``feasible``
        ``?``, gravity labels text ``U``), e.g. ``table["worst_margin"]``.
        """
        columns = self._columns()
        try:
            import pandas as pd
        except ImportError:
            dtype = [(name, column.dtype) for name, column in columns.items()]
            out = np.empty(len(self), dtype=dtype)
            for name, column in columns.items():
                out[name] = column
            return out
        frame = pd.DataFrame({name: column for name, column in columns.items()})
        frame.index.name = "design"
        return frame

    def _columns(self) -> dict:
        picks = np.unravel_index(np.arange(len(self)), self.shape) if self.keys else ()
        out = {}
        for key, pick in zip(self.keys, picks):
            labels = self.labels[key]
            if self.kinds.get(key) == _GRAVITY:
                out[key] = np.array(labels, dtype=str)[pick]
            else:
                out[key] = np.asarray(labels, dtype=float)[pick]
        out["worst_margin"] = self.worst_margin
        out["joint"] = self.joint
        out["peak"] = self.peak
        out["feasible"] = self.feasible
        return out

    def grid(self, name: str = "worst_margin") -> np.ndarray:
        """``worst_margin``, ``joint``, ``peak`` or ``feasible`` shaped as the grid: one axis per key,
        in the order of ``over``."""
        if name not in RESULT_COLUMNS:
            raise ValueError(f"grid() takes one of {', '.join(RESULT_COLUMNS)}, not {name!r}")
        return getattr(self, name).reshape(self.shape)

    def best(self) -> Design:
        """The design with the largest worst margin (the first one on a tie); designs without any
        effort limit (NaN) are never best. ValueError when no design has one."""
        if not len(self) or np.all(np.isnan(self.worst_margin)):
            raise ValueError("no design has a joint with an effort limit: there is no margin to compare")
        return self[int(np.nanargmax(self.worst_margin))]

    def robot_for(self, design) -> object:
        """The robot of a design (a :class:`Design` or its row number), built as the sweep built it."""
        design = self[design] if not isinstance(design, Design) else design
        return _apply(self.robot, {k: (self.kinds[k], _normal_key(self.robot, k, self.kinds[k]), v)
                                   for k, v in design.values.items()}, self.payload_com)

    def __str__(self) -> str:
        dims = " x ".join(f"{k} ({n})" for k, n in zip(self.keys, self.shape)) or "nothing"
        text = (f"sweep of {getattr(self.robot, 'name', 'robot')} over {dims}: {len(self)} design"
                f"{'s' if len(self) != 1 else ''}, {int(self.feasible.sum())} feasible; {self.motion}")
        if not np.all(np.isnan(self.worst_margin)):
            text += f"\nbest: {self.best()}"
        return text

    def __repr__(self) -> str:
        return str(self)

    def plot(self, x: str | None = None, y: str | None = None, at: dict | None = None, ax=None):
        """Draw the worst margin [%]: a heat map over two swept keys ``x`` and ``y`` (colour bar
        "worst margin [%]", green above 0, red below, the 0 % contour drawn in black: the edge of what
        the drives allow), or a line over one key ``x`` (the limit 0 % dashed, designs that are not
        feasible marked). The other keys are held at ``at[key]`` (a value or its label), by default at
        their first value. Numeric keys whose values are monotonic are drawn to scale; others (gravity)
        one cell per value. Returns the matplotlib Axes."""
        return _plot(self, x, y, at, ax)


# --------------------------------------------------------------------------------------------- the sweep

@dataclass(frozen=True)
class _Shared:
    """What every task needs, as plain data: the robot file, the motion arrays, the wrench, the kinds."""

    token: str
    mapping: dict
    t: np.ndarray | None
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    f_ext: np.ndarray | None
    keys: tuple           # (kind, name for the robot, key as given) per swept key
    payload_com: tuple
    total: int


def sweep(robot, motion, over: dict, *, f_ext=None, executor=None, client=None, chunk: int | None = None,
          payload_com=(0.0, 0.0, 0.0)) -> SweepResult:
    """:func:`spacedyn.check_task` of ``motion`` on every combination of the values in ``over``.

    ``robot``: a fixed-base :class:`Robot` (or what :func:`spacedyn.load_robot` takes); ``motion``: as
    for check_task (a :class:`spacedyn.trajectory.Motion`, a tuple ``(t, q, qd, qdd)`` or (K, n) static
    poses); ``over``: key -> values (see the module's doc: robot-file parameters, ``"gravity"``,
    ``"payload"`` [kg]; one value alone is a list of one); ``f_ext``: the end-effector wrench [N, N m],
    (6,) or (K, 6), as for check_task; ``payload_com`` [m]: the swept payload's centre of mass in {T}.

    Where it runs:

    * ``executor=None`` (default): local processes, a ``concurrent.futures.ProcessPoolExecutor`` with
      ``os.cpu_count()`` workers (fewer when there are fewer chunks), started and shut down by the call
      (the platform's start method, but forkserver instead of fork while other threads run in this
      process, as in a Jupyter kernel; a script that starts processes by spawn or forkserver needs its
      ``if __name__ == "__main__":`` guard);
    * ``executor="serial"``: in this process, one design after another;
    * any ``concurrent.futures.Executor``: chunks submitted to it (it is left running; threads give the
      same results but no speed-up, the work holding the GIL);
    * ``client=`` a ``dask.distributed.Client``: chunks submitted to its cluster (``client.map``), the
      robot file and the motion scattered to every worker once (needs ``pip install 'spacedyn[dask]'``).

    ``chunk``: designs per task (default: enough for about 4 tasks per worker, so that the cost of a task
    is spread over many designs; a worker loads the robot file once and reuses the robot with the slowest
    keys applied while they stay the same). Returns a :class:`SweepResult`.

    Errors: ValueError for an unknown key (listing the valid ones), a value that does not fit its key, a
    robot with a free-floating base (check_task is for fixed bases), or a design that is not physical
    (naming the design); ImportError for ``client=`` without dask.
    """
    from spacedyn.applications.task import as_motion
    from spacedyn.model.load import load_robot
    from spacedyn.model.save import robot_to_mapping

    robot = load_robot(robot)
    if robot.base is not None:
        raise ValueError(f"{robot.name} has a free-floating base: check_task, and so sweep, is for arms on a "
                         "fixed base; for an arm on a spacecraft use spacedyn.floating")
    if executor is not None and client is not None:
        raise ValueError("give executor= or client=, not both")
    if not (executor is None or executor == "serial" or isinstance(executor, concurrent.futures.Executor)):
        raise TypeError("executor must be None (local processes), 'serial', or a concurrent.futures.Executor; "
                        f"got {executor!r}")
    if chunk is not None and (isinstance(chunk, bool) or not isinstance(chunk, (int, np.integer)) or chunk < 1):
        raise ValueError(f"chunk must be a whole number >= 1 (designs per task), got {chunk!r}")
    if client is not None:
        client_class = _dask_client_class()
        if not isinstance(client, client_class):
            raise TypeError(f"client must be a dask.distributed.Client, got {type(client).__name__}")

    samples = as_motion(robot, motion)
    wrench = _wrench(f_ext, len(samples.q))
    com = _payload_com(payload_com)
    keys, values, labels = _grid(robot, over)
    total = math.prod(len(values[k]) for k in keys)
    if total > MAX_DESIGNS:
        raise ValueError(f"the grid has {total:,} designs; at most {MAX_DESIGNS:,} are swept at once")

    mapping = robot_to_mapping(robot)
    token = hashlib.sha256(repr(mapping).encode()).hexdigest()
    shared = _Shared(token=token, mapping=mapping, t=samples.t, q=samples.q, qd=samples.qd, qdd=samples.qdd,
                     f_ext=wrench, keys=tuple((kind, name, key) for key, (kind, name) in keys.items()),
                     payload_com=com, total=total)
    designs = list(enumerate(itertools.product(*(values[k] for k in keys))))

    if client is not None:
        rows = _on_dask(client, shared, designs, chunk)
    elif executor == "serial":
        rows = [row for part in _chunks(designs, chunk or max(1, len(designs))) for row in _run_chunk(shared, part)]
    elif executor is None:
        rows = _on_local_processes(shared, designs, chunk)
    else:
        workers = getattr(executor, "_max_workers", None) or os.cpu_count() or 1
        rows = _on_executor(executor, shared, designs, _chunk_size(len(designs), workers, chunk))

    margin = np.array([r[0] for r in rows], dtype=float)
    return SweepResult(robot=robot, motion=samples.description, keys=tuple(keys),
                       values={k: tuple(values[k]) for k in keys}, labels={k: tuple(labels[k]) for k in keys},
                       worst_margin=margin, joint=np.array([r[1] for r in rows], dtype=np.int64),
                       peak=np.array([r[2] for r in rows], dtype=float),
                       feasible=np.array([r[3] for r in rows], dtype=bool), payload_com=com,
                       kinds={k: kind for k, (kind, _) in keys.items()})


# --------------------------------------------------------------------------------------------- checking input

def _grid(robot, over):
    """(key -> (kind, name for the robot), key -> values, key -> labels), every value checked alone."""
    from spacedyn.model.checks import check_parameter_values
    from spacedyn.model.fields import normal_name

    if not isinstance(over, dict):
        raise TypeError(f"over must be a dict of key -> values, got {type(over).__name__}")
    keys, values, labels, seen = {}, {}, {}, {}
    for key in over:
        if not isinstance(key, str):
            raise ValueError(f"sweep keys are names (text), got {key!r}; {_valid_keys(robot)}")
        if key in RESULT_COLUMNS:
            raise ValueError(f"{key!r} names a result column ({', '.join(RESULT_COLUMNS)}); it cannot be swept")
        name = normal_name(key)
        if name in robot.parameters:
            kind = _PARAMETER
        elif key in (_GRAVITY, PAYLOAD_FIELDS):
            kind = key
        else:
            hint = difflib.get_close_matches(key, list(robot.parameters) + [_GRAVITY, PAYLOAD_FIELDS], n=1, cutoff=0.5)
            raise ValueError(f"unknown sweep key {key!r}" + (f" (did you mean {hint[0]!r}?)" if hint else "")
                             + f"; {_valid_keys(robot)}")
        if (kind, name) in seen:
            raise ValueError(f"over gives {seen[(kind, name)]!r} and {key!r}: the same parameter twice")
        seen[(kind, name)] = key
        items = _items(over[key], kind)
        if not items:
            raise ValueError(f"over[{key!r}] has no values")
        if kind == _PARAMETER:
            vals = [check_parameter_values(robot.origin, robot.parameters, {name: v})[name] for v in items]
            labs = vals
        elif kind == PAYLOAD_FIELDS:
            vals = [_mass(key, v) for v in items]
            labs = vals
        else:
            vals, labs = [], []
            for v in items:
                value = _gravity_value(v)
                with warnings.catch_warnings():
                    warnings.simplefilter("ignore", RobotFileWarning)
                    robot.with_gravity(_gravity_arg(value))   # a wrong preset or vector fails here, named
                vals.append(value)
                labs.append(_gravity_label(value))
        if len(set(labs)) != len(labs):
            twice = next(lab for lab in labs if labs.count(lab) > 1)
            raise ValueError(f"over[{key!r}] gives {_label_text(twice)} twice; each value once")
        keys[key], values[key], labels[key] = (kind, name), vals, labs
    return keys, values, labels


def _valid_keys(robot) -> str:
    params = ", ".join(robot.parameters)
    return (f"valid keys: {params + ' (parameters of ' + robot.name + '), ' if params else ''}"
            "gravity (presets or vectors [m/s^2]), payload (a mass [kg] at the tool)")


def _items(value, kind) -> list:
    """The values of one key: a sequence, an array, or one value alone."""
    if kind == _GRAVITY:
        one = isinstance(value, (str, dict)) or (
            isinstance(value, (list, tuple, np.ndarray)) and len(value) == 3
            and all(isinstance(c, numbers.Real) and not isinstance(c, bool) for c in value))
        if not one and not isinstance(value, (list, tuple, np.ndarray)):
            raise ValueError(f"the gravities to sweep must be a list (of preset names, dicts or vectors), "
                             f"got {type(value).__name__}")
        return [value] if one else list(value)
    if isinstance(value, (str, bytes)) or np.ndim(value) == 0:
        return [value]
    if np.ndim(value) != 1:
        raise ValueError(f"the values of a swept {kind} must be a flat list, got shape {np.shape(value)}")
    return list(value)


def _mass(key, value) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real):
        raise ValueError(f"over[{key!r}]: a payload mass is a number [kg], got {type(value).__name__}")
    mass = float(value)
    if not (math.isfinite(mass) and 0 <= mass <= 1e12):
        raise ValueError(f"over[{key!r}]: a payload mass must be finite and >= 0 [kg], got {value!r}")
    return mass


def _gravity_value(value):
    """A gravity as plain data: a preset name, a {preset, direction} dict, or a vector (3 floats)."""
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        out = dict(value)
        if "direction" in out:
            out["direction"] = tuple(float(c) for c in out["direction"])
        return out
    arr = np.asarray(value)
    if arr.shape != (3,) or arr.dtype.kind not in "iuf":
        raise ValueError(f"a gravity is a preset name, {{'preset': ..., 'direction': ...}} or a vector of 3 "
                         f"numbers [m/s^2]; got {value!r}")
    return tuple(float(c) for c in arr)


def _gravity_arg(value):
    if isinstance(value, tuple):
        return list(value)
    if isinstance(value, dict) and "direction" in value:
        return {**value, "direction": list(value["direction"])}
    return value


def _gravity_label(value) -> str:
    if isinstance(value, str):
        return value
    if isinstance(value, dict):
        text = str(value.get("preset"))
        return text + (f" along {_vector_text(value['direction'])}" if "direction" in value else "")
    return _vector_text(value)


def _vector_text(vector) -> str:
    return "[" + ", ".join(repr(float(c)) for c in vector) + "]"


def _label_text(value) -> str:
    """A value as people read it: numbers with %g, gravities by their label."""
    if isinstance(value, float):
        return f"{value:g}"
    if isinstance(value, (dict, tuple)):
        return _gravity_label(value)
    return str(value)


def _wrench(f_ext, samples: int):
    if f_ext is None:
        return None
    arr = np.asarray(f_ext, dtype=float)
    if arr.shape not in ((6,), (samples, 6)) or not np.isfinite(arr).all():
        raise ValueError(f"f_ext has shape {arr.shape}; expected (6,) or ({samples}, 6) [N, N m], finite")
    return arr


def _payload_com(com) -> tuple:
    arr = np.asarray(com, dtype=float)
    if arr.shape != (3,) or not np.isfinite(arr).all():
        raise ValueError(f"payload_com must be 3 finite numbers [m] in the tool frame, got {com!r}")
    return tuple(float(c) for c in arr)


def _normal_key(robot, key, kind) -> str:
    from spacedyn.model.fields import normal_name

    return normal_name(key) if kind == _PARAMETER else key


def _dask_client_class():
    try:
        from distributed import Client
    except ImportError:
        raise ImportError("sweep(client=...) runs on a Dask cluster and needs dask.distributed, which is not "
                          "installed: pip install 'spacedyn[dask]' (or 'dask[distributed]'); without it, "
                          "leave client out to use local processes") from None
    return Client


# --------------------------------------------------------------------------------------------- the work

_ROBOTS: dict = {}  # token -> robot loaded from the mapping, per process (a worker keeps a few)


def _base_robot(shared: _Shared):
    robot = _ROBOTS.get(shared.token)
    if robot is None:
        from spacedyn.model.load import load_robot

        with warnings.catch_warnings():
            warnings.simplefilter("ignore", RobotFileWarning)  # given to the caller when the robot was loaded
            robot = load_robot(shared.mapping)
        while len(_ROBOTS) >= 4:
            _ROBOTS.pop(next(iter(_ROBOTS)))
        _ROBOTS[shared.token] = robot
    return robot


def _apply(robot, design: dict, payload_com):
    """The robot of one design: parameters (all at once), then gravity, then payload."""
    params = {name: v for kind, name, v in design.values() if kind == _PARAMETER}
    if params:
        robot = robot.with_parameters(**params)
    for kind, _, v in design.values():
        if kind == _GRAVITY:
            robot = robot.with_gravity(_gravity_arg(v))
    for kind, _, v in design.values():
        if kind == PAYLOAD_FIELDS:
            robot = robot.with_payload(v, com=payload_com, inertia=None)
    return robot


def _run_chunk(shared: _Shared, designs: list) -> list:
    """(worst margin [%], joint, peak [N m or N], feasible) for each (index, values) in ``designs``.

    The one function every mode runs. Robots with the parameters, then the gravity applied are kept
    while they stay the same from one design to the next (the first keys vary slowest), so a design
    usually costs one copy of the robot and one check_task.
    """
    from spacedyn.applications.task import check_task

    base = _base_robot(shared)
    motion = shared.q if shared.t is None else (shared.t, shared.q, shared.qd, shared.qdd)
    kinds = [kind for kind, _, _ in shared.keys]
    stages = {}
    out = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", RobotFileWarning)
        for index, values in designs:
            try:
                params = tuple((name, v) for (kind, name, _), v in zip(shared.keys, values) if kind == _PARAMETER)
                gravity = tuple(v for kind, v in zip(kinds, values) if kind == _GRAVITY)
                payload = tuple(v for kind, v in zip(kinds, values) if kind == PAYLOAD_FIELDS)
                robot = _stage(stages, "parameters", params, base,
                               lambda r: r.with_parameters(**dict(params)) if params else r)
                robot = _stage(stages, "gravity", (params, repr(gravity)), robot,
                               lambda r: r.with_gravity(_gravity_arg(gravity[0])) if gravity else r)
                if payload:
                    robot = robot.with_payload(payload[0], com=shared.payload_com, inertia=None)
                report = check_task(robot, motion, f_ext=shared.f_ext)
            except Exception as exc:  # noqa: BLE001  a plain, picklable error naming the design
                what = ", ".join(f"{key} = {_label_text(v)}" for (_, _, key), v in zip(shared.keys, values))
                raise ValueError(f"design {index + 1} of {shared.total} ({what}): {exc}") from exc
            worst = report.worst
            out.append((math.nan if worst.margin is None else float(worst.margin), int(worst.joint),
                        float(worst.peak), bool(report.feasible)))
    return out


def _stage(stages: dict, name: str, key, robot, build):
    last = stages.get(name)
    if last is not None and last[0] == key:
        return last[1]
    built = build(robot)
    stages[name] = (key, built)
    return built


def _chunks(designs: list, size: int) -> list:
    return [designs[i:i + size] for i in range(0, len(designs), size)]


def _chunk_size(total: int, workers: int, chunk: int | None) -> int:
    if chunk is not None:
        return int(chunk)
    return max(1, math.ceil(total / (CHUNKS_PER_WORKER * max(1, workers))))


def _on_executor(executor, shared, designs, size) -> list:
    futures = [executor.submit(_run_chunk, shared, part) for part in _chunks(designs, size)]
    try:
        return [row for future in futures for row in future.result()]
    except BaseException:
        for future in futures:
            future.cancel()
        raise


def _mp_context():
    """The platform's start method, except fork while other threads run in this process (a Jupyter
    kernel, a Dask client): fork copies their locks in whatever state they are, so forkserver then."""
    import multiprocessing

    if (threading.active_count() > 1 and multiprocessing.get_start_method() == "fork"
            and "forkserver" in multiprocessing.get_all_start_methods()):
        return multiprocessing.get_context("forkserver")
    return None


def _on_local_processes(shared, designs, chunk) -> list:
    cpus = os.cpu_count() or 1
    size = _chunk_size(len(designs), cpus, chunk)
    parts = math.ceil(len(designs) / size)
    pool = concurrent.futures.ProcessPoolExecutor(max_workers=max(1, min(cpus, parts)), mp_context=_mp_context())
    try:
        return _on_executor(pool, shared, designs, size)
    finally:
        pool.shutdown(wait=True, cancel_futures=True)


def _on_dask(client, shared, designs, chunk) -> list:
    workers = sum(client.nthreads().values()) or 1
    parts = _chunks(designs, _chunk_size(len(designs), workers, chunk))
    data = client.scatter(shared, broadcast=True, hash=False)
    futures = client.map(_run_chunk, [data] * len(parts), parts, pure=False)
    try:
        results = client.gather(futures)
    finally:
        client.cancel(futures)
        del data
    return [row for part in results for row in part]


# --------------------------------------------------------------------------------------------- plots

def _axis_values(result, key):
    """(coordinates, tick labels or None): to scale for monotonic numbers, else one cell per value."""
    labels = result.labels[key]
    if result.kinds[key] != _GRAVITY:
        coords = np.asarray(labels, dtype=float)
        steps = np.diff(coords)
        if coords.size < 2 or np.all(steps > 0) or np.all(steps < 0):
            return coords, None
    return np.arange(len(labels), dtype=float), [_label_text(v) for v in labels]


def _axis_label(result, key) -> str:
    return f"{key} [kg]" if result.kinds[key] == PAYLOAD_FIELDS else key


def _pick(result, key, wanted) -> int:
    for i, (value, label) in enumerate(zip(result.values[key], result.labels[key])):
        if _same(value, wanted) or _same(label, wanted):
            return i
    raise ValueError(f"at[{key!r}] = {wanted!r} is not one of its swept values "
                     f"({', '.join(_label_text(v) for v in result.labels[key])})")


def _same(a, b) -> bool:
    if isinstance(a, float) and isinstance(b, numbers.Real) and not isinstance(b, bool):
        return a == float(b)
    if isinstance(a, tuple) and isinstance(b, (list, tuple, np.ndarray)) and np.shape(b) == (3,):
        return a == tuple(float(c) for c in b)
    return type(a) is type(b) and a == b


def _plot(result, x, y, at, ax):
    import matplotlib.pyplot as plt
    from matplotlib.colors import Normalize, TwoSlopeNorm

    if not result.keys:
        raise ValueError("nothing was swept: there is no axis to plot against")
    x = result.keys[0] if x is None else x
    for name in (x, y):
        if name is not None and name not in result.keys:
            raise ValueError(f"{name!r} was not swept; swept: {', '.join(result.keys)}")
    if x == y:
        raise ValueError(f"x and y are both {x!r}; give two different swept keys")
    at = dict(at or {})
    unknown = [k for k in at if k not in result.keys]
    if unknown:
        raise ValueError(f"at: {unknown[0]!r} was not swept; swept: {', '.join(result.keys)}")
    index = []
    held = []
    for key in result.keys:
        if key in (x, y):
            index.append(slice(None))
            continue
        i = _pick(result, key, at[key]) if key in at else 0
        index.append(i)
        held.append(f"{key} = {_label_text(result.labels[key][i])}")
    data = result.grid("worst_margin")[tuple(index)]
    feasible = result.grid("feasible")[tuple(index)]
    if ax is None:
        _, ax = plt.subplots(figsize=(6, 4.5) if y is not None else (6, 4))
    name = getattr(result.robot, "name", "robot")
    suffix = f" ({', '.join(held)})" if held else ""
    xs, xticks = _axis_values(result, x)
    if y is None:
        ax.plot(xs, data, "o-", color="C0", label="worst margin")
        bad = ~feasible
        if bad.any():
            ax.plot(xs[bad], data[bad], "x", color="#c62828", ms=9, mew=2, label="not feasible")
        ax.axhline(0.0, color="k", ls="--", lw=1, label="limit (0 %)")
        ax.set_ylabel("worst margin [%]")
        ax.legend(loc="best", fontsize="small")
        ax.grid(True, alpha=0.3)
    else:
        if result.keys.index(x) > result.keys.index(y):
            data = data.T  # axes of the grid in the order of over; rows of the image are y
        z = np.ma.masked_invalid(data.T)  # (len(y), len(x))
        ys, yticks = _axis_values(result, y)
        finite = z.compressed()
        lo, hi = (float(finite.min()), float(finite.max())) if finite.size else (-1.0, 1.0)
        norm = TwoSlopeNorm(0.0, lo, hi) if lo < 0 < hi else Normalize(min(lo, 0.0) if hi <= 0 else lo,
                                                                       max(hi, 0.0) if lo >= 0 else hi)
        if norm.vmin == norm.vmax:
            norm = Normalize(norm.vmin - 1.0, norm.vmax + 1.0)
        mesh = ax.pcolormesh(xs, ys, z, shading="nearest", cmap="RdYlGn", norm=norm)
        bar = ax.figure.colorbar(mesh, ax=ax, label="worst margin [%]")
        if lo < 0 < hi and xticks is None and yticks is None and z.shape[0] >= 2 and z.shape[1] >= 2:
            lines = ax.contour(xs, ys, z, levels=[0.0], colors="k", linewidths=1.5)
            ax.clabel(lines, fmt={0.0: "0 %"}, fontsize="small")
            bar.add_lines(lines)
        elif lo < 0:  # a categorical axis (gravity): no line between cells, the cells over the limit crossed
            over_y, over_x = np.nonzero(z.filled(np.inf) < 0)
            ax.plot(xs[over_x], ys[over_y], "x", color="k", ms=8, mew=1.5, label="over the limit (< 0 %)")
            ax.legend(loc="upper right", fontsize="small")
        ax.set_ylabel(_axis_label(result, y))
        if yticks is not None:
            ax.set_yticks(ys, yticks)
    ax.set_xlabel(_axis_label(result, x))
    if xticks is not None:
        ax.set_xticks(xs, xticks)
    ax.set_title(f"{name}: worst margin over {x}" + (f" and {y}" if y is not None else "") + suffix,
                 fontsize="medium")
    return ax
