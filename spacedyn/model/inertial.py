"""Standard inertial parameters: a body's mass, centre of mass and inertia as the ten numbers the regressor
multiplies (Khalil's order XX, XY, XZ, YY, YZ, ZZ, MX, MY, MZ, M, in the link frame {i}), and back.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import sympy as sp

from spacedyn.core import vec3

#: the ten standard parameters of a link, in order
LINK_PARAMETERS = ("XX", "XY", "XZ", "YY", "YZ", "ZZ", "MX", "MY", "MZ", "M")
FRICTION_PARAMETERS = ("FV", "FC")


def parameter_names(robot, friction: bool = False, payload: bool = False) -> list:
    """Names of the entries of pi in order: XX1 .. M1, ..., [FV1, FC1, ...], [XXp .. Mp]."""
    names = [f"{p}{i}" for i in range(1, robot.dof + 1) for p in LINK_PARAMETERS]
    if friction:
        names += [f"{p}{i}" for i in range(1, robot.dof + 1) for p in FRICTION_PARAMETERS]
    if payload:
        names += [f"{p}p" for p in LINK_PARAMETERS]
    return names


def parameter_unit(robot, name: str) -> str:
    """The SI unit of a standard (or base) parameter named as :func:`parameter_names` does (a base
    parameter is named after the standard one it is built on: ``ZZ1R``): inertia about the link frame
    origin [kg m^2], first moment [kg m], mass [kg], viscous [N m s/rad or N s/m], Coulomb [N m or N]."""
    stem = name[:-1] if name.endswith("R") else name
    kind = stem.rstrip("0123456789p")
    index = stem[len(kind):]
    revolute = True
    if index.isdigit() and 1 <= int(index) <= robot.dof:
        revolute = robot.links[int(index) - 1].is_revolute
    units = {"XX": "kg m^2", "XY": "kg m^2", "XZ": "kg m^2", "YY": "kg m^2", "YZ": "kg m^2", "ZZ": "kg m^2",
             "MX": "kg m", "MY": "kg m", "MZ": "kg m", "M": "kg",
             "FV": "N m s/rad" if revolute else "N s/m", "FC": "N m" if revolute else "N"}
    if kind not in units:
        raise ValueError(f"{name!r} is not a standard parameter name (XX1 .. M1, FV1, FC1, XXp .. Mp)")
    return units[kind]


def parameter_count(robot, friction: bool = False, payload: bool = False) -> int:
    """The number of standard parameters: 10 per link, 2 more per joint with ``friction``, 10 for the ``payload``."""
    return 10 * robot.dof + 2 * robot.dof * bool(friction) + 10 * bool(payload)


def inertia_rows(p):
    """The inertia rows of a 10-parameter list (XX, XY, XZ, YY, YZ, ZZ, ...)."""
    xx, xy, xz, yy, yz, zz = p[:6]
    return ((xx, xy, xz), (xy, yy, yz), (xz, yz, zz))


def body_parameters(mass, com, inertia):
    """The ten standard parameters of a body from its mass [kg], centre of mass ``com`` [m] and
    inertia rows about the centre of mass [kg m^2], all in one frame: I_O = I_c + m (|c|^2 E - c c^T).
    Works on numbers and sympy expressions."""
    c = tuple(com)
    cc = vec3.dot(c, c)
    i_o = [[inertia[r][k] + mass * ((cc if r == k else 0) - c[r] * c[k]) for k in range(3)] for r in range(3)]
    return [i_o[0][0], i_o[0][1], i_o[0][2], i_o[1][1], i_o[1][2], i_o[2][2],
            mass * c[0], mass * c[1], mass * c[2], mass]


def body_from_parameters(p, where: str = "parameters"):
    """(mass [kg], com (3,) [m], inertia (3, 3) about the com [kg m^2]) from ten standard parameters
    (floats). A zero mass needs zero first moments (ValueError otherwise)."""
    p = np.asarray(p, dtype=float)
    mass, h = float(p[9]), p[6:9]
    inertia_o = np.array(inertia_rows(p), dtype=float)
    if mass == 0:
        if np.any(h != 0):
            raise ValueError(f"{where}: a zero mass with non-zero first moments {h.tolist()} has no centre of mass")
        return 0.0, np.zeros(3), inertia_o
    com = h / mass
    return mass, com, inertia_o - mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))


def tool_to_last(p, rotation, position):
    """A body's ten standard parameters in {T} -> the same body's in {n}, with (R, P) = T(n,T) (rows,
    origin of {T} in {n}). Linear in ``p``; works on numbers, sympy, tape and ring scalars."""
    mass = p[9]
    h = vec3.mat_vec(rotation, tuple(p[6:9]))
    rot = inertia_rows(p)
    # R I_T R^T
    ri = [vec3.mat_vec(rotation, tuple(rot[r][k] for r in range(3))) for k in range(3)]  # columns of R I_T
    rir = [[vec3.dot(tuple(ri[k][r] for k in range(3)), rotation[c]) for c in range(3)] for r in range(3)]
    pp, ph = vec3.dot(position, position), vec3.dot(position, h)
    out = [[rir[r][c] + mass * ((pp if r == c else 0) - position[r] * position[c])
            + ((2 * ph) if r == c else 0) - position[r] * h[c] - h[r] * position[c]
            for c in range(3)] for r in range(3)]
    hn = vec3.add(vec3.scale(mass, position), h)
    return [out[0][0], out[0][1], out[0][2], out[1][1], out[1][2], out[2][2], hn[0], hn[1], hn[2], mass]


def standard_parameters(robot, friction: bool = False, payload: bool = False) -> np.ndarray:
    """pi of ``robot`` at its parameters' defaults, in the order of :func:`parameter_names`.

    Without ``payload=True`` the robot's payload (if any) is lumped into link n; with it, link n is
    the bare link and the last ten are the payload's in {T} (zeros without a payload)."""
    robot = robot.numeric()
    chain = robot.without_payload().chain()
    out = []
    for link in chain.links:
        out += body_parameters(link.mass, link.com, link.inertia)
    if robot.payload is not None and not payload:
        last = robot.chain().links[-1].payload
        extra = body_parameters(*last)
        out[-10:] = [a + b for a, b in zip(out[-10:], extra)]
    if friction:
        for link in chain.links:
            out += [link.viscous, link.coulomb]
    if payload:
        out += payload_in_tool(robot) if robot.payload is not None else [0.0] * 10
    return np.array(out, dtype=float)


def payload_in_tool(robot):
    """The payload's ten standard parameters in the tool frame {T}, at the parameters' values (see
    :func:`body_parameters`)."""
    p = robot.payload
    mass = robot.evaluate(p.mass)
    com = [robot.evaluate(c) for c in p.com]
    inertia = [[robot.evaluate(p.inertia[r, c]) for c in range(3)] for r in range(3)]
    return body_parameters(mass, com, inertia)


def from_standard_parameters(robot, pi, friction: bool = False, payload: bool = False):
    """A copy of ``robot`` whose links (and friction, payload) hold the values of ``pi`` (order of
    :func:`parameter_names`), as numbers. Without ``payload=True`` link n takes the lumped values and
    the payload is dropped; with it the last ten become the payload (in {T}; none when all zero).
    Raises :class:`spacedyn.RobotFileError` if the result is unphysical (negative mass, an inertia that
    is not positive semi-definite or breaks the triangle inequality) and ValueError for a wrong length."""
    from spacedyn.model.checks import check_physics

    pi = np.asarray(pi, dtype=float).reshape(-1)
    count = parameter_count(robot, friction, payload)
    if pi.size != count or not np.all(np.isfinite(pi)):
        raise ValueError(f"pi must hold {count} finite values ({robot.dof} links"
                         f"{', friction' if friction else ''}{', payload' if payload else ''}), got {pi.size}")
    n = robot.dof

    def num(x):
        return sp.Integer(0) if abs(x) < 1e-15 else sp.Float(float(x))

    links = []
    for i, link in enumerate(robot.links):
        mass, com, inertia = body_from_parameters(pi[10 * i: 10 * i + 10], f"link {i + 1}")
        fields = dict(mass=num(mass), com=tuple(num(c) for c in com),
                      inertia=sp.ImmutableMatrix(3, 3, [num(x) for x in inertia.flat]))
        if friction:
            fields.update(viscous=num(pi[10 * n + 2 * i]), coulomb=num(pi[10 * n + 2 * i + 1]))
        links.append(replace(link, **fields))
    new = replace(robot, links=tuple(links), payload=None)
    if payload:
        p = pi[-10:]
        if np.any(p != 0):
            mass, com, inertia = body_from_parameters(p, "payload")
            from spacedyn.model.parts import Payload

            new = replace(new, payload=Payload(mass=num(mass), com=tuple(num(c) for c in com),
                                               inertia=sp.ImmutableMatrix(3, 3, [num(x) for x in inertia.flat])))
    check_physics(new)
    return new
