"""The ``<spacedyn>`` element of a URDF written by :func:`spacedyn.to_urdf`: the robot file itself.

URDF has no field for gravity, acceleration limits, named parameters, a payload apart from its link,
or the robot's own DH rows (a URDF reader picks its own frames: same kinematics, other numbers). So
:func:`spacedyn.to_urdf` writes the robot file (YAML, as :func:`spacedyn.save_robot` writes it) as the
text of a top-level ``<spacedyn version="1" base_link=... tool_link=... payload_link=...>`` element,
which other URDF readers (ROS's urdfdom, Pinocchio, MuJoCo) ignore. :func:`spacedyn.from_urdf` reads
the robot from it, so that ``from_urdf(to_urdf(robot))`` is ``robot`` field by field, after checking
that it agrees with the URDF's links (somebody may have edited one and not the other): the pose of
every link on the chain and of the tool link at two configurations, and the inertial of every link,
of the payload link and of a free-floating robot's spacecraft, each to 1e-9 (relative to the size of
the quantity, at least 1). A disagreement is a :class:`~spacedyn.RobotFileError` naming the URDF, the
link and the quantity.
"""

from __future__ import annotations

import math
import warnings

import numpy as np

from spacedyn.applications.urdf import frames as fr
from spacedyn.applications.urdf.write import EXTENSION_VERSION, link_inertias
from spacedyn.core.errors import RobotFileError, RobotFileWarning

#: largest disagreement accepted between the <spacedyn> robot and the URDF's links (relative, at least 1)
AGREEMENT = 1e-9


def extension_mapping(model, label: str, base_link=None, tip_link=None) -> dict | None:
    """The robot file (mapping) of the URDF's ``<spacedyn>`` element, checked against the links; None
    (with a :class:`~spacedyn.RobotFileWarning`) when ``base_link``/``tip_link`` ask for another chain
    than the one it describes. ``model``: the parsed URDF (:func:`spacedyn.applications.urdf.read.parse_urdf`)."""
    from spacedyn.model.build import parse_robot
    from spacedyn.model.yamlfile import read_yaml

    element, where = model.extension, "spacedyn"
    version = element.get("version")
    if version != EXTENSION_VERSION:
        raise RobotFileError(label, f"{where}.version", f"this spacedyn reads version {EXTENSION_VERSION} of the "
                                                        f"<spacedyn> element, not {str(version)[:20]!r}")
    ends = {}
    for key in ("base_link", "tool_link"):
        ends[key] = element.get(key)
        if ends[key] not in model.links:
            raise RobotFileError(label, f"{where}.{key}", f"no link named {str(ends[key])[:60]!r}")
    if base_link not in (None, ends["base_link"]) or tip_link not in (None, ends["tool_link"]):
        warnings.warn(f"{label}: the <spacedyn> element describes the chain {ends['base_link']} -> "
                      f"{ends['tool_link']}, not the one asked for: read from the links alone (gravity, "
                      "acceleration limits and the DH rows as written are not kept)", RobotFileWarning, stacklevel=5)
        return None
    mapping = read_yaml(element.text or "", f"{label} <spacedyn>")
    if not isinstance(mapping, dict):
        raise RobotFileError(label, where, "the <spacedyn> element must hold a robot file (a YAML mapping)")
    with warnings.catch_warnings():  # the caller builds the robot again from the mapping and warns then
        warnings.simplefilter("ignore", RobotFileWarning)
        robot = parse_robot(mapping, f"{label} <spacedyn>")
    check_agreement(model, robot, label, ends["base_link"], ends["tool_link"], element.get("payload_link"))
    return mapping


def _rotation(axis, angle) -> np.ndarray:
    k = np.asarray(axis, dtype=float)
    cross = np.array([[0.0, -k[2], k[1]], [k[2], 0.0, -k[0]], [-k[1], k[0], 0.0]])
    return np.eye(3) + math.sin(angle) * cross + (1 - math.cos(angle)) * cross @ cross


def _urdf_poses(model, base, tool, q) -> dict:
    """Link name -> pose in ``base``'s frame of every link from ``base`` to ``tool``, the moving joints
    at ``q`` (in order), and the names of the moving joints' children."""
    joints = fr.joint_path(model, base, tool, "spacedyn.tool_link", repr(base))
    poses, pose, moved, values = {base: np.eye(4)}, np.eye(4), [], iter(q)
    for joint in joints:
        pose = pose @ joint.origin
        if joint.type in ("revolute", "continuous", "prismatic"):
            value = next(values, 0.0)
            motion = fr.pose(origin=joint.axis * value) if joint.type == "prismatic" else \
                fr.pose(_rotation(joint.axis, value))
            pose = pose @ motion
            moved.append(joint)
        elif joint.type != "fixed":
            raise RobotFileError(model.source, f"joint[name={joint.name}].type", f"a {joint.type} joint on the chain")
        poses[joint.child] = pose
    return {"poses": poses, "moved": moved}


def _disagree(label, what, error):
    raise RobotFileError(label, "spacedyn", f"the robot file in <spacedyn> and the URDF's links disagree: {what} "
                                            f"differs by {error:.3g}; was one edited without the other? (remove the "
                                            "<spacedyn> element to read the links alone)")


def _compare(label, what, ours, theirs):
    ours, theirs = np.asarray(ours, dtype=float), np.asarray(theirs, dtype=float)
    error = float(np.abs(ours - theirs).max(initial=0))
    if not error <= AGREEMENT * max(1.0, float(np.abs(theirs).max(initial=0))):
        _disagree(label, what, error)


def check_agreement(model, robot, label, base, tool, payload_link=None):
    """Raise a :class:`~spacedyn.RobotFileError` unless ``robot`` (from the ``<spacedyn>`` element) has the
    kinematics and inertials of the URDF's links: see the module docstring."""
    from spacedyn.algorithms.kinematics import frame_poses

    v = lambda expr: float(robot.evaluate(expr))  # noqa: E731
    numeric = robot.numeric()
    chain = numeric.chain()
    start = np.eye(4)
    if robot.base is not None:
        start = fr.pose(fr.rpy_matrix([v(x) for x in robot.base.mount_rpy]), [v(x) for x in robot.base.mount_xyz])
    rng = np.random.default_rng(0)
    for q in (np.zeros(robot.dof), rng.uniform(-1.0, 1.0, robot.dof)):
        urdf = _urdf_poses(model, base, tool, q)
        moved = urdf["moved"]
        kinds = ["prismatic" if j.type == "prismatic" else "revolute" for j in moved]
        if kinds != [link.joint for link in robot.links]:
            _disagree(label, f"the joints ({', '.join(kinds) or 'none'} in the URDF, "
                             f"{', '.join(link.joint for link in robot.links)} in the robot file)", math.inf)
        ours = [start @ np.asarray(p, dtype=float) for p in frame_poses(numeric, q)]
        for i, joint in enumerate(moved, start=1):
            _compare(label, f"the pose of link {joint.child!r} at q = {np.round(q, 3).tolist()}", ours[i],
                     urdf["poses"][joint.child])
        _compare(label, f"the pose of the tool link {tool!r}", ours[-1], urdf["poses"][tool])
    inertias, _ = link_inertias(robot, chain)
    for joint, row, inertia in zip(moved, chain.links, inertias):
        link = model.links[joint.child]
        _compare(label, f"the inertial (mass, com, inertia) of link {joint.child!r}",
                 [link.mass, *link.com, *link.inertia.ravel()],
                 [row.mass, *row.com, *np.asarray(inertia, dtype=float).ravel()])
    body = robot.payload
    if (body is None) != (payload_link is None):
        _disagree(label, "whether there is a payload", math.inf)
    if body is not None:
        if payload_link not in model.links or model.parent_joint.get(payload_link) is None \
                or model.parent_joint[payload_link].parent != tool:
            raise RobotFileError(label, "spacedyn.payload_link", f"no link {str(payload_link)[:60]!r} fixed to {tool!r}")
        joint, link = model.parent_joint[payload_link], model.links[payload_link]
        r, p = joint.origin[:3, :3], joint.origin[:3, 3]
        _compare(label, f"the inertial of the payload link {payload_link!r}",
                 [link.mass, *(r @ link.com + p), *(r @ link.inertia @ r.T).ravel()],
                 [v(body.mass), *[v(c) for c in body.com], *[v(x) for x in body.inertia]])
    if robot.base is not None:
        link, b = model.links[base], robot.base
        _compare(label, f"the inertial of the spacecraft link {base!r}", [link.mass, *link.com, *link.inertia.ravel()],
                 [v(b.mass), *[v(c) for c in b.com], *[v(x) for x in b.inertia]])
