"""What a :class:`~spacedyn.model.robot.Robot` computes once and keeps: one explicit cache per robot.

A robot is immutable, so whatever is derived from it stays valid for its life. Each robot holds one
:class:`RobotCache` (its ``cache`` field: not an argument, not compared, not shown); every copy made by
``dataclasses.replace`` (``with_parameters``, ``symbolic``, ...) starts with an empty one, and a pickled
robot carries an empty one (compiled code and generated functions do not pickle, and are cheap to make
again).
"""

from __future__ import annotations

from dataclasses import dataclass, field


@dataclass(eq=False, repr=False, slots=True)
class RobotCache:
    """The derived data of one robot, each field filled on first use.

    ``chain``: the robot evaluated for computation (:class:`spacedyn.model.chain.Chain`: floats, or
    sympy expressions for a symbolic robot), made by :meth:`Robot.chain`.
    ``floating_base``: the evaluated free-floating base (:class:`spacedyn.algorithms.floating_base.BaseData`:
    mass [kg], centre of mass [m] and inertia [kg m^2] in the body frame {B}, mount of {0} in {B}), made by
    :func:`spacedyn.algorithms.floating_base.base_data`.
    ``tapes``: tape name -> (tape, outputs, signature), a recorded Newton-Euler recursion
    (:class:`spacedyn.core.tape.Tape`) not yet compiled to Python; kept so that one recording serves both
    backends (:mod:`spacedyn.backends.dispatch`).
    ``python``: tape name -> :class:`spacedyn.core.tape.Compiled`, the tape as straight-line Python.
    ``kernels``: kernel name (``"tau"``, ``"M"``, ``"fl_H"``, ``"Y_f"``, ...) -> the compiled backend's slot
    for that function (its C code once there is some, the time spent without it;
    :mod:`spacedyn.backends.compiled`).
    """

    chain: object = None
    floating_base: object = None
    tapes: dict = field(default_factory=dict)
    python: dict = field(default_factory=dict)
    kernels: dict = field(default_factory=dict)

    def clear(self) -> None:
        """Forget everything (the next use computes it again)."""
        self.chain = self.floating_base = None
        self.tapes.clear()
        self.python.clear()
        self.kernels.clear()

    def __reduce__(self):
        # Never pickled: an unpickled robot starts with an empty cache.
        return (RobotCache, ())
