"""The identified robot as a robot file keeps the original file's named parameters where it can.

    robot, kept, replaced = keep_parameters(original, identified)

An identified robot (:meth:`IdentificationResult.updated_robot`) holds plain numbers in its inertial fields
(mass, com, inertia, friction, payload). Where a field of the original file was just one named parameter
(``mass: m1``) used by no geometric field (DH, tool, mount, limits, gravity), that parameter keeps its name
with the identified value; every other inertial field keeps its expression if it gives the identified number
at the parameters' new values, and becomes that number otherwise. The parameters whose fields became
numbers are named, so that the caller can say so.
"""

from __future__ import annotations

from dataclasses import replace

import sympy as sp

from spacedyn.core.expressions import as_expr

#: an expression is kept when it gives the identified number to this relative tolerance
SAME = 1e-12

_INERTIAL = ("mass", "com", "inertia", "viscous", "coulomb")


def _fields(part, keys):
    """(key, index or None, expression) of the inertial fields of a link or payload."""
    for key in keys:
        value = getattr(part, key)
        if key == "com":
            for k, c in enumerate(value):
                yield key, k, as_expr(c)
        elif key == "inertia":
            for r in range(3):
                for c in range(r, 3):
                    yield key, (r, c), as_expr(value[r, c])
        else:
            yield key, None, as_expr(value)


def _set(part, key, index, expr):
    if index is None:
        return replace(part, **{key: expr})
    if key == "com":
        com = list(part.com)
        com[index] = expr
        return replace(part, com=tuple(com))
    r, c = index
    inertia = sp.Matrix(part.inertia)
    inertia[r, c] = inertia[c, r] = expr
    return replace(part, inertia=sp.ImmutableMatrix(inertia))


def _parts(robot):
    """(link or payload, its inertial keys) pairs, payload last (with ``mass``, ``com``, ``inertia``)."""
    out = [(link, _INERTIAL) for link in robot.links]
    if robot.payload is not None:
        out.append((robot.payload, _INERTIAL[:3]))
    return out


def keep_parameters(original, identified):
    """(robot, kept, replaced): ``identified`` (same chain as ``original``, plain numbers in its inertial
    fields) with the original's expressions wherever they give its numbers (relative ``SAME``) once each
    parameter that was a whole inertial field of its own (``mass: m1``), and is used by no other kind of
    field, takes its identified value; ``kept`` the names of the parameters whose value changed that way,
    sorted; ``replaced`` the names of the parameters of the fields now written as numbers (a kept one too, where
    another field over it no longer holds), sorted."""
    geometric = replace(original, links=tuple(replace(link, mass=sp.Integer(0), com=(sp.Integer(0),) * 3,
                                                      inertia=sp.ImmutableMatrix.zeros(3, 3), viscous=sp.Integer(0),
                                                      coulomb=sp.Integer(0)) for link in original.links),
                        payload=None).used_parameters()
    before, after = _parts(original), _parts(identified)
    if len(before) != len(after):  # the payload was fitted into link n, or added: compare the links only
        before, after = before[:len(original.links)], after[:len(original.links)]
    values = dict(original.parameters)
    candidates: dict = {}
    for (old, keys), (new, _) in zip(before, after):
        for (key, index, expr), (_, _, number) in zip(_fields(old, keys), _fields(new, keys)):
            if expr.is_Symbol and expr.name in values and expr.name not in geometric:
                candidates.setdefault(expr.name, set()).add(float(identified.evaluate(number)))
    kept = sorted(name for name, found in candidates.items() if len(found) == 1 and found != {values[name]})
    for name in kept:
        values[name] = next(iter(candidates[name]))
    at = {sp.Symbol(name, real=True): value for name, value in values.items()}
    replaced: set = set()
    parts = []
    for (old, keys), (new, _) in zip(before, after):
        part = new
        for (key, index, expr), (_, _, number) in zip(_fields(old, keys), _fields(new, keys)):
            target = float(identified.evaluate(number))
            if not expr.free_symbols:
                continue
            value = float(expr.xreplace(at))
            if abs(value - target) <= SAME * abs(target):
                part = _set(part, key, index, expr)
            else:
                replaced |= {s.name for s in expr.free_symbols}
        parts.append(part)
    links = tuple(parts[:len(original.links)]) + identified.links[len(parts):]
    payload = parts[len(original.links)] if len(parts) > len(original.links) else identified.payload
    robot = replace(identified, links=links, payload=payload, parameters=values)
    return robot, kept, sorted(replaced)
