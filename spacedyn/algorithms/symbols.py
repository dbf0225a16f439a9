"""The symbols the derivations run on: joint variables, the end-effector wrench, and the robot with exact numbers."""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from spacedyn.core.exact import exact, exact_number
from spacedyn.core.expressions import as_expr


def joint_symbols(n: int):
    """(q, qd, qdd) as n x 1 sympy Matrices of real symbols q1.., qd1.., qdd1.."""
    make = lambda stem: sp.Matrix(sp.symbols(f"{stem}1:{n + 1}", real=True))  # noqa: E731
    return make("q"), make("qd"), make("qdd")


def wrench_symbols():
    """[f_x, f_y, f_z, n_x, n_y, n_z]: the tool's wrench on the environment, base axes, about the tool origin."""
    return sp.Matrix(sp.symbols("f_x f_y f_z n_x n_y n_z", real=True))


def exact_robot(robot, fold: bool = False):
    """A symbolic copy of ``robot`` whose fields hold exact numbers (:func:`exact`): the robot
    that :func:`derive` works on. With ``fold=True`` the parameters' default values are put in
    first, as exact numbers too, and the copy has no parameters."""
    values = {robot.symbols[name]: exact_number(sp.Float(value) if isinstance(value, float) else value)
              for name, value in robot.parameters.items()} if fold else {}

    def fix(value):
        value = as_expr(value)
        return exact(value.xreplace(values) if values else value)

    def matrix(m):
        return sp.ImmutableMatrix(m.shape[0], m.shape[1], [fix(x) for x in m])

    links = tuple(replace(link, a=fix(link.a), alpha=fix(link.alpha), d=fix(link.d), theta=fix(link.theta),
                          mass=fix(link.mass), com=tuple(fix(c) for c in link.com), inertia=matrix(link.inertia),
                          viscous=fix(link.viscous), coulomb=fix(link.coulomb)) for link in robot.links)
    tool = None if robot.tool is None else replace(robot.tool, **{k: fix(getattr(robot.tool, k))
                                                                  for k in ("a", "alpha", "d", "theta")})
    payload = None if robot.payload is None else replace(
        robot.payload, mass=fix(robot.payload.mass), com=tuple(fix(c) for c in robot.payload.com),
        inertia=matrix(robot.payload.inertia))
    return replace(robot, links=links, tool=tool, payload=payload, gravity=tuple(fix(g) for g in robot.gravity),
                   parameters={} if fold else dict(robot.parameters), is_symbolic=True)
