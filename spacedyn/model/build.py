"""A robot file's mapping built into a :class:`~spacedyn.model.robot.Robot`: :func:`parse_robot`.

The mapping (read from YAML by :mod:`spacedyn.model.yamlfile`, or given in Python) is read field
by field against the schema (:mod:`spacedyn.model.fields`: expressions through the whitelist of
:mod:`spacedyn.core.expressions`), the robot is assembled, and its physics is checked
(:mod:`spacedyn.model.checks`: non-negative masses and friction, symmetric positive semi-definite
inertias). Every problem raises a :class:`~spacedyn.core.errors.RobotFileError` naming the file, the
field and the reason."""

from __future__ import annotations

from dataclasses import replace
from typing import Any

from spacedyn.model.bounds import MAX_JOINTS, MAX_NAME_LENGTH
from spacedyn.model.checks import check_physics, warn_traps
from spacedyn.model.fields import TOP_FIELDS, FieldReader
from spacedyn.model.messages import kind_of
from spacedyn.model.parts import Mount
from spacedyn.model.robot import Robot


def _add_gravity_parameter(robot: Robot, reader: FieldReader) -> Robot:
    """The robot with the parameter its gravity preset stands on (``g`` at the preset's value)."""
    if reader.gravity_parameter is None:
        return robot
    name, value = reader.gravity_parameter
    return replace(robot, parameters={**robot.parameters, name: float(value)})


def parse_robot(data: Any, source: str = "<mapping>") -> Robot:
    """Build a :class:`Robot` from an already-parsed description (see :func:`load_robot`)."""
    reader = FieldReader(source)
    reader.mapping(data, "", TOP_FIELDS)
    params = reader.parameters(data.get("parameters"))
    joints = data["joints"]
    if isinstance(joints, tuple):
        joints = list(joints)
    if not isinstance(joints, list) or not joints:
        reader.fail("joints", f"must be a non-empty list of joints, got {kind_of(joints)}")
    if len(joints) > MAX_JOINTS:
        reader.fail("joints", f"{len(joints)} joints; at most {MAX_JOINTS} are accepted")
    robot = Robot(
        name=reader.text(data["name"], "name", limit=MAX_NAME_LENGTH, one_line=True),
        description=reader.text(data["description"], "description") if "description" in data else "",
        source=reader.text(data["source"], "source") if "source" in data else "",
        parameters=params,
        gravity=reader.gravity(data["gravity"]),
        links=tuple(reader.joint(j, f"joints[{i}]") for i, j in enumerate(joints)),
        tool=reader.tool(data.get("tool")),
        payload=reader.payload(data.get("payload")),
        origin=source,
    )
    base = reader.base(data["base"]) if "base" in data else None
    robot = replace(robot, mount=base) if isinstance(base, Mount) else replace(robot, base=base)
    robot = _add_gravity_parameter(robot, reader)
    check_physics(robot)
    warn_traps(robot, data.get("parameters") or {})
    return robot
