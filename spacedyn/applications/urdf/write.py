"""Writing a spacedyn robot as a URDF (:func:`to_urdf`).

The URDF's link frames are the DH frames: link i's frame is {i}, so joint i is a joint about (or
along) z of its child link, ``<axis xyz="0 0 1"/>``, placed at the fixed part of T(i-1,i):
Rx(alpha(i-1)) Tx(a(i-1)) Rz(theta(i)) Tz(d(i)) with the joint variable at zero (for joint 1, the
fixed base's mount, or the free-floating base's mount in {B}, in front). The joint variable, its
sign and its zero are spacedyn's q. Inertials are the links' (centre of mass in {i}, tensor about it
in {i} axes, URDF's ixx ... iyz entries). Names: ``joints[i].name`` and ``joints[i].link`` when the
robot file gives them, else ``joint1`` ... and ``link1`` ...

Also written: the root link (``base_link``, the world frame; for a free-floating robot the
spacecraft's body frame {B}, ``spacecraft``, with its inertial), the tool frame {T} as the link
``tool`` on a fixed joint (at {n} without a tool row), a payload as the link ``payload`` fixed at
{T}, friction as ``<dynamics damping (viscous) friction (Coulomb)>``, limits (a revolute joint
without lower/upper is ``continuous``; URDF needs effort and velocity, written 0 when not known, and
a prismatic joint's lower = upper = 0 when not known: :func:`spacedyn.from_urdf` reads these back as
not given), and simple visuals, the shapes the 3D view draws (a cylinder per joint, a segment
between frame origins, a sphere at each centre of mass), no meshes. A ``<mujoco>`` element asks
MuJoCo to drop the visuals, to keep the fixed links ``tool`` and ``payload`` as bodies of their own
(``fusestatic="false"``: the tool frame is MuJoCo's body ``tool``) and to bound masses and inertias
at :data:`MUJOCO_BOUND` (other URDF readers ignore it). MuJoCo also refuses principal moments that break the triangle inequality
(A + B >= C), which no rigid body breaks but some published DH tables do (the PUMA 560's link 1:
only its Izz matters): for link 1 of a fixed base, Ixx and Iyy are written higher, which changes no
joint-space quantity (:func:`link_inertias`); a :class:`~spacedyn.RobotFileWarning` line says so, and
one says which links are massless (bounded by MuJoCo). Values are taken at the parameters'
default values; numbers are written exactly (Python's shortest repr).

What URDF cannot say (gravity, acceleration limits, named parameters, the DH rows themselves, the
payload and tool as the robot's own fields) is kept in a top-level ``<spacedyn version="1">``
element holding the robot file (YAML), which other readers ignore and :func:`spacedyn.from_urdf`
reads back exactly (:mod:`spacedyn.applications.urdf.extension`).
"""

from __future__ import annotations

import warnings
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

from spacedyn.applications.urdf import frames as fr
from spacedyn.core.errors import RobotFileWarning
from spacedyn.core.safeio import write_atomic
from spacedyn.model.checks import principal_moments
from spacedyn.model.save import robot_to_yaml

#: MuJoCo refuses a moving body without mass or with a zero principal moment of inertia (a point mass,
#: a thin rod): the ``<mujoco>`` element asks it to raise them to this bound [kg, kg m^2], a change of
#: the order of 1e-12 in torques of an arm of kilogram links; other URDF readers ignore the element
MUJOCO_BOUND = 1e-12
#: the version of the ``<spacedyn>`` extension element (the robot file that URDF cannot hold)
EXTENSION_VERSION = "1"


def link_inertias(robot, chain) -> tuple:
    """(inertia tensors [kg m^2] written for links 1..n, about their centre of mass in {i} axes; the note
    for the warning, or ""): the robot's, except link 1 of a fixed base whose principal moments break
    the triangle inequality (A + B >= C), which MuJoCo refuses: its Ixx and Iyy are raised (by
    lambda (1 - z z^T), z the joint axis), which changes no joint-space quantity (link 1 turns only
    about its axis z1, fixed in the world: only Izz, Ixz and Iyz enter tau, M and G)."""
    tensors = [np.array(row.inertia, dtype=float) for row in chain.links]
    if robot.base is not None or not tensors or principal_moments(tensors[0])[1]:
        return tensors, ""
    first, step = tensors[0], max(float(np.abs(tensors[0]).max()), 1e-300)
    while not principal_moments(first + step * np.diag([1.0, 1.0, 0.0]))[1]:
        step *= 2
    tensors[0] = first + step * np.diag([1.0, 1.0, 0.0])
    moments = ", ".join(f"{m:.6g}" for m in principal_moments(first)[0])
    return tensors, (f"link 1's principal moments ({moments} kg m^2) break the triangle inequality A + B >= C, "
                     f"which MuJoCo refuses: Ixx and Iyy written {step:.6g} kg m^2 higher, which changes no "
                     "joint-space quantity (link 1 turns only about its fixed z axis); <spacedyn> keeps the "
                     "robot's values")


def _num(x: float) -> str:
    x = float(x)
    return "0" if x == 0 else repr(x)


def _vec(values) -> str:
    return " ".join(_num(v) for v in values)


def _origin(parent, transform):
    ET.SubElement(parent, "origin", xyz=_vec(transform[:3, 3]), rpy=_vec(fr.matrix_rpy(transform[:3, :3])))


def _inertial(link, mass, com, inertia):
    inertial = ET.SubElement(link, "inertial")
    ET.SubElement(inertial, "origin", xyz=_vec(com), rpy="0 0 0")
    ET.SubElement(inertial, "mass", value=_num(mass))
    ET.SubElement(inertial, "inertia", ixx=_num(inertia[0][0]), ixy=_num(inertia[0][1]), ixz=_num(inertia[0][2]),
                  iyy=_num(inertia[1][1]), iyz=_num(inertia[1][2]), izz=_num(inertia[2][2]))


def _visual(link, transform, geometry, **size):
    visual = ET.SubElement(link, "visual")
    _origin(visual, transform)
    ET.SubElement(ET.SubElement(visual, "geometry"), geometry,
                  **{k: v if isinstance(v, str) else _num(v) for k, v in size.items()})


def _segment(link, start, end, radius):
    """A cylinder from ``start`` to ``end`` (points of the link frame), as the 3D view draws a link."""
    start, end = np.asarray(start, dtype=float), np.asarray(end, dtype=float)
    length = float(np.linalg.norm(end - start))
    if length < 1e-9:
        return
    z = (end - start) / length
    x = fr.perpendicular(z)
    _visual(link, fr.pose(np.column_stack([x, np.cross(z, x), z]), (start + end) / 2), "cylinder",
            radius=radius, length=length)


class _Names:
    def __init__(self):
        self.used = set()

    def __call__(self, wanted: str) -> str:
        name, k = wanted, 1
        while name in self.used:
            name, k = f"{wanted}_{k}", k + 1
        self.used.add(name)
        return name


def urdf_text(robot) -> str:
    """The URDF (text) of ``robot``: see the module docstring."""
    from spacedyn.algorithms.kinematics import frame_poses

    v = lambda expr: float(robot.evaluate(expr))  # noqa: E731
    chain = robot.numeric().chain()
    poses = frame_poses(robot.numeric(), np.zeros(robot.dof))
    origins = np.array([p[:3, 3] for p in poses])
    scale = max(float(np.sum(np.linalg.norm(np.diff(origins, axis=0), axis=1))), 0.05)
    root = ET.Element("robot", name=robot.name)
    made_from = f" (robot file {Path(robot.origin).name})" if Path(robot.origin).suffix in (".yaml", ".yml") else ""
    comment = f"Written by spacedyn.to_urdf from the modified-DH robot {robot.name!r}{made_from}; link i's frame is " \
              "DH frame {i}."
    root.append(ET.Comment(" " + comment.replace("--", "- -") + " "))  # "--" may not appear in an XML comment
    mujoco = ET.SubElement(root, "mujoco")
    ET.SubElement(mujoco, "compiler", discardvisual="true", fusestatic="false", boundmass=_num(MUJOCO_BOUND),
                  boundinertia=_num(MUJOCO_BOUND))
    extension = ET.SubElement(root, "spacedyn", version=EXTENSION_VERSION)
    extension.text = "\n" + robot_to_yaml(robot)
    link_names, joint_names = _Names(), _Names()
    inertias, note = link_inertias(robot, chain)
    notes = [note] if note else []
    if not _reads_back(robot, extension.text):
        root.remove(extension)
        notes.append("its robot file would not read back identically (an expression the file cannot hold), so "
                     "the <spacedyn> element is left out: from_urdf will read the links alone (earth gravity, "
                     "no acceleration limits)")
    massless = [i for i, row in enumerate(chain.links, start=1) if not row.mass > 0]
    if massless:
        notes.append(f"link{'s' if len(massless) > 1 else ''} {', '.join(map(str, massless))} without mass: the "
                     f"<mujoco> element has MuJoCo raise masses and principal moments below {MUJOCO_BOUND:g} to it "
                     f"(kg, kg m^2; M changes by about {MUJOCO_BOUND:g} kg m^2), other readers see the robot's")
    broken = [i for i, tensor in enumerate(inertias, start=1) if not principal_moments(tensor)[1]]
    if broken:
        notes.append(f"links {', '.join(map(str, broken))} break the triangle inequality of principal moments: "
                     "MuJoCo will refuse the file (no exact change exists for them)")

    if robot.base is not None:
        b = robot.base
        parent = link_names("spacecraft")
        base = ET.SubElement(root, "link", name=parent)
        _inertial(base, v(b.mass), [v(c) for c in b.com],
                  [[v(b.inertia[r, c]) for c in range(3)] for r in range(3)])
        mount = fr.pose(fr.rpy_matrix([v(x) for x in b.mount_rpy]), [v(x) for x in b.mount_xyz])
    else:
        parent = link_names("base_link")
        base = ET.SubElement(root, "link", name=parent)
        mount = np.eye(4) if robot.mount is None else fr.pose(fr.rpy_matrix([v(x) for x in robot.mount.rpy]),
                                                              [v(x) for x in robot.mount.xyz])
    extension.set("base_link", parent)
    _visual(base, mount @ fr.pose(origin=[0, 0, -0.01 * scale]), "cylinder", radius=0.02 * scale,
            length=0.08 * scale)
    placement = mount
    for i, (link, row) in enumerate(zip(robot.links, chain.links), start=1):
        child = link_names(link.link_name or f"link{i}")
        body = ET.SubElement(root, "link", name=child)
        _inertial(body, row.mass, row.com, inertias[i - 1])
        if row.revolute:
            _visual(body, np.eye(4), "cylinder", radius=0.045 * scale, length=0.09 * scale)
        else:
            _visual(body, np.eye(4), "box", size=_vec([0.045 * scale] * 2 + [0.12 * scale]))
        if row.mass > 0:
            _visual(body, fr.pose(origin=row.com), "sphere", radius=0.02 * scale)
        next_origin = (chain.links[i].a, -chain.links[i].sa * chain.links[i].d, chain.links[i].ca * chain.links[i].d) \
            if i < robot.dof else (_tool_matrix(chain)[:3, 3] if robot.tool is not None else (0, 0, 0))
        _segment(body, (0, 0, 0), next_origin, 0.009 * scale)
        kind = _joint_kind(link, v)
        joint = ET.SubElement(root, "joint", name=joint_names(link.joint_name or f"joint{i}"), type=kind)
        ET.SubElement(joint, "parent", link=parent)
        ET.SubElement(joint, "child", link=child)
        static = fr.dh_matrix_cs(row.a, row.ca, row.sa, row.ct, row.st, row.d)
        _origin(joint, placement @ static)
        ET.SubElement(joint, "axis", xyz="0 0 1")
        _limit(joint, link, kind, v)
        if row.viscous or row.coulomb:
            ET.SubElement(joint, "dynamics", damping=_num(row.viscous), friction=_num(row.coulomb))
        parent, placement = child, np.eye(4)

    tool_name = link_names("tool")
    ET.SubElement(root, "link", name=tool_name)
    joint = ET.SubElement(root, "joint", name=joint_names("tool_joint"), type="fixed")
    ET.SubElement(joint, "parent", link=parent)
    ET.SubElement(joint, "child", link=tool_name)
    _origin(joint, np.eye(4) if robot.tool is None else _tool_matrix(chain))
    extension.set("tool_link", tool_name)
    if robot.payload is not None:
        p = robot.payload
        name = link_names("payload")
        payload = ET.SubElement(root, "link", name=name)
        _inertial(payload, v(p.mass), [v(c) for c in p.com], [[v(p.inertia[r, c]) for c in range(3)] for r in range(3)])
        _visual(payload, fr.pose(origin=[v(c) for c in p.com]), "sphere", radius=0.03 * scale)
        joint = ET.SubElement(root, "joint", name=joint_names("payload_joint"), type="fixed")
        ET.SubElement(joint, "parent", link=tool_name)
        ET.SubElement(joint, "child", link=name)
        ET.SubElement(joint, "origin", xyz="0 0 0", rpy="0 0 0")
        extension.set("payload_link", name)
    ET.indent(root)
    for line in notes:
        warnings.warn(f"to_urdf of {robot.name!r}: {line}", RobotFileWarning, stacklevel=3)
    return '<?xml version="1.0"?>\n' + ET.tostring(root, encoding="unicode") + "\n"


def _reads_back(robot, text: str) -> bool:
    """True if the robot file ``text`` (of the ``<spacedyn>`` element) loads back into ``robot``, field by field."""
    from spacedyn.model.build import parse_robot
    from spacedyn.model.save import same_robot, written
    from spacedyn.model.yamlfile import read_yaml

    with warnings.catch_warnings():  # the robot was accepted already; its warnings were given then
        warnings.simplefilter("ignore", RobotFileWarning)
        return same_robot(written(robot), parse_robot(read_yaml(text, "<spacedyn>"), "<spacedyn>"))


def _tool_matrix(chain) -> np.ndarray:
    t = chain.tool
    return fr.dh_matrix_cs(t.a, t.ca, t.sa, t.ct, t.st, t.d)


def _joint_kind(link, v) -> str:
    if not link.is_revolute:
        return "prismatic"
    limits = link.limits
    if limits is not None and limits.lower is not None and limits.upper is not None:
        return "revolute"
    return "continuous"


def _limit(joint, link, kind, v):
    limits = link.limits
    get = (lambda key: None) if limits is None else (lambda key: getattr(limits, key))  # noqa: E731
    attrs = {key: _num(v(get(key))) if get(key) is not None else "0" for key in ("effort", "velocity")}
    if kind != "continuous":
        for key in ("lower", "upper"):
            attrs[key] = _num(v(get(key))) if get(key) is not None and get("lower") is not None \
                and get("upper") is not None else "0"
    if kind == "continuous" and all(a == "0" for a in attrs.values()):
        return
    ET.SubElement(joint, "limit", **attrs)


def to_urdf(robot, path=None) -> str:
    """The URDF of a spacedyn robot (text), written atomically to ``path`` when given.

    ``robot``: a :class:`~spacedyn.Robot`, a robot file's path, a shipped robot's name or a mapping.
    Link i's frame is DH frame {i}, joint i turns (slides) about (along) its z axis with spacedyn's q;
    the tool frame is the link ``tool``, a free-floating robot's spacecraft the root link
    ``spacecraft`` (see :mod:`spacedyn.applications.urdf.write`). Lengths [m], angles [rad], masses [kg],
    inertias [kg m^2]: SI, as URDF. Gravity is not part of URDF: set it in the tool that loads the
    file (``robot.gravity``, world axes); the ``<spacedyn>`` element keeps it, with everything else
    URDF has no field for, so that :func:`spacedyn.from_urdf` gives ``robot`` back field by field.
    """
    from spacedyn.model.load import load_robot

    robot = load_robot(robot)
    text = urdf_text(robot)
    if path is not None:
        write_atomic(path, text)
    return text

