"""Writing a :class:`~spacedyn.Robot` back to a robot file (YAML), exactly.

:func:`robot_to_mapping` gives the mapping that :func:`spacedyn.load_robot`
reads back into the same robot: every field keeps its expression over the
named parameters (``L1/2``, ``m1*L1**2/12``, ``-pi/2``), printed in the
syntax of the loader's whitelist; plain numbers are written as YAML numbers
(floats with Python's shortest exact ``repr``). :func:`save_robot` writes it
atomically (a temporary file in the same folder, then a rename) after checking
that it parses back to an identical robot.

Not kept, because a robot file has no place for them: YAML comments of the
file the robot came from, and the way gravity was written (a preset such as
``moon`` is written as its parameter ``g`` times its direction).
"""

from __future__ import annotations

import warnings
from dataclasses import replace
from pathlib import Path

import yaml
from sympy.printing.str import StrPrinter

from spacedyn.core.errors import RobotFileError, RobotFileWarning
from spacedyn.core.expressions import as_expr
from spacedyn.core.safeio import write_atomic

__all__ = ["expression_text", "robot_to_mapping", "save_robot", "robot_to_yaml", "same_robot", "written"]

_INERTIA = (("xx", 0, 0), ("yy", 1, 1), ("zz", 2, 2), ("xy", 0, 1), ("xz", 0, 2), ("yz", 1, 2))


class _FilePrinter(StrPrinter):
    """sympy's str printer with output the robot-file whitelist parses back to the same expression."""

    def _print_Float(self, expr):
        return repr(float(expr))  # the shortest text that reads back as the same double

    def _print_Exp1(self, expr):
        return "e"

    def _print_exp(self, expr):
        return f"e**({self._print(expr.args[0])})"


_PRINTER = _FilePrinter({"full_prec": True})


def expression_text(expr) -> int | float | str:
    """A field value for the file: an int or float for a plain number, else the expression's text."""
    expr = as_expr(expr)
    if expr.is_Integer:
        return int(expr)
    if expr.is_Float:
        return float(expr)
    return _PRINTER.doprint(expr)


def _zero(expr) -> bool:
    """True only for an exact integer 0 (the loader's default), not for a written 0.0."""
    return bool(expr.is_Integer and expr == 0)


def robot_to_mapping(robot) -> dict:
    """The robot file (as a mapping) that :func:`spacedyn.load_robot` reads back into ``robot``.

    Keys appear in the order of the README's format; optional fields are left out
    when they hold their defaults (no tool, zero inertia, zero friction), and so are
    parameters that no field uses (e.g. ``g`` after ``with_gravity``): see :func:`written`.
    """
    out: dict = {"name": robot.name}
    if robot.description:
        out["description"] = robot.description
    if robot.source:
        out["source"] = robot.source
    used = robot.used_parameters()
    if used:
        out["parameters"] = {name: float(value) for name, value in robot.parameters.items() if name in used}
    out["gravity"] = [expression_text(g) for g in robot.gravity]
    joints = []
    for link in robot.links:
        joint = {"type": link.joint}
        joint.update({key: text for key, text in (("name", link.joint_name), ("link", link.link_name)) if text})
        for key in ("a", "alpha", "d", "theta", "mass"):
            joint[key] = expression_text(getattr(link, key))
        joint["com"] = _vector(link.com)
        if not all(_zero(x) for x in link.inertia):
            joint["inertia"] = _inertia(link.inertia)
        if not (_zero(link.viscous) and _zero(link.coulomb)):
            joint["friction"] = {"viscous": expression_text(link.viscous),
                                 "coulomb": expression_text(link.coulomb)}
        if link.limits is not None:
            joint["limits"] = {key: expression_text(value) for key, value in vars(link.limits).items()
                               if value is not None}
        joints.append(joint)
    out["joints"] = joints
    if robot.tool is not None:
        out["tool"] = {key: expression_text(getattr(robot.tool, key)) for key in ("a", "alpha", "d", "theta")}
    if robot.payload is not None:
        payload = robot.payload
        out["payload"] = {"mass": expression_text(payload.mass)}
        if not all(_zero(c) for c in payload.com):
            out["payload"]["com"] = _vector(payload.com)
        if not all(_zero(x) for x in payload.inertia):
            out["payload"]["inertia"] = _inertia(payload.inertia)
    if robot.base is not None:
        out["base"] = _base(robot.base)
    if robot.mount is not None:
        out["base"] = {"type": "fixed", "mount": {"xyz": _vector(robot.mount.xyz), "rpy": _vector(robot.mount.rpy)}}
    return out


def _vector(values) -> list:
    return [expression_text(v) for v in values]


def _inertia(tensor) -> dict:
    """The inertia mapping: the three moments always, a product only where it is not an exact 0."""
    return {key: expression_text(tensor[r, c]) for key, r, c in _INERTIA
            if key in ("xx", "yy", "zz") or not _zero(tensor[r, c])}


def _base(base) -> dict:
    out = {"type": base.type, "mass": expression_text(base.mass), "com": _vector(base.com),
           "inertia": _inertia(base.inertia)}
    for block, fields in (("mount", (("xyz", base.mount_xyz), ("rpy", base.mount_rpy))),
                          ("momentum", (("linear", base.linear_momentum), ("angular", base.angular_momentum)))):
        kept = {key: _vector(vector) for key, vector in fields if not all(_zero(v) for v in vector)}
        if kept:
            out[block] = kept
    return out


class _Dumper(yaml.SafeDumper):
    """Block style for the file, flow style for short lists and the inertia/friction/tool mappings."""


def _represent_list(dumper, data):
    flow = all(not isinstance(v, (list, dict)) for v in data)
    return dumper.represent_sequence("tag:yaml.org,2002:seq", data, flow_style=flow)


def _represent_dict(dumper, data):
    flow = len(data) <= 6 and all(not isinstance(v, (list, dict)) for v in data.values()) \
        and not any(isinstance(v, str) and len(v) > 40 for v in data.values())
    return dumper.represent_mapping("tag:yaml.org,2002:map", data.items(), flow_style=flow)


_Dumper.add_representer(list, _represent_list)
_Dumper.add_representer(dict, _represent_dict)


def robot_to_yaml(robot) -> str:
    """The robot file's text (YAML) for ``robot``."""
    mapping = robot_to_mapping(robot)
    top = {k: v for k, v in mapping.items()}
    body = yaml.dump(top, Dumper=_Dumper, sort_keys=False, allow_unicode=True, width=100,
                     default_flow_style=False)
    header = "# spacedyn robot file: modified DH (Craig), SI units, angles in rad. Written by spacedyn.save_robot.\n"
    return header + body


def same_robot(a, b) -> bool:
    """True if two robots hold identical fields: name, texts, parameters (values and order), gravity,
    every link (limits included), the tool, the payload, the base and the mount (expressions compared structurally, numbers exactly)."""
    if (a.name, a.description, a.source) != (b.name, b.description, b.source):
        return False
    if list(a.parameters.items()) != list(b.parameters.items()):
        return False
    # Link, Tool and Base are frozen dataclasses of sympy values: == compares every field structurally.
    return (tuple(a.gravity) == tuple(b.gravity) and a.links == b.links and a.tool == b.tool
            and a.payload == b.payload and a.base == b.base and a.mount == b.mount)


def written(robot):
    """``robot`` as its file holds it: without the parameters no field uses (they change no result)."""
    used = robot.used_parameters()
    return replace(robot, parameters={k: v for k, v in robot.parameters.items() if k in used})


def save_robot(robot, path) -> Path:
    """Write ``robot`` as a robot file at ``path`` (YAML), atomically, and return the path.

    The text is checked first: it must load back (``spacedyn.load_robot``) into a
    robot identical to ``robot``, field by field (links, tool, base, parameters, texts);
    otherwise nothing is written and a :class:`spacedyn.RobotFileError` says so. A failed
    write raises :class:`spacedyn.core.safeio.OutputFileError` (an OSError) and leaves any old file
    at ``path`` as it was (see :func:`spacedyn.core.safeio.write_atomic`).
    """
    from spacedyn.model.build import parse_robot
    from spacedyn.model.yamlfile import read_yaml

    path = Path(path)
    text = robot_to_yaml(robot)
    with warnings.catch_warnings():  # the robot was accepted already; its warnings were given then
        warnings.simplefilter("ignore", RobotFileWarning)
        back = parse_robot(read_yaml(text, str(path)), str(path))
    if not same_robot(written(robot), back):
        raise RobotFileError(str(path), "", "the robot would not read back identically (an expression the "
                                            "robot-file syntax cannot hold); nothing was written")
    return write_atomic(path, text)
