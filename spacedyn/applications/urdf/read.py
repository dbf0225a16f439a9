"""Reading a URDF serial chain as a modified-DH robot (:func:`from_urdf`).

How the URDF becomes a robot file (every step exact, to round-off):

* The chain runs from ``base_link`` (default: the URDF's root) to ``tip_link`` (default: the leaf reached
  from the last moving joint's child through fixed joints, the URDF's tool frame; where fixed links
  branch there, the branching link, with a warning naming the leaves; the moving joints must form one
  chain, otherwise a
  :class:`~spacedyn.RobotFileError` lists the leaves to choose from). ``base_link`` is fixed in the
  world: the world frame of the robot is ``base_link``'s frame.
* ``revolute``, ``continuous`` and ``prismatic`` joints on the chain become the robot's joints, in
  order; ``floating``, ``planar`` and ``mimic`` joints on the chain are refused.
* Every link rigid with a chain body at q = 0 is merged into that body: links behind ``fixed`` joints,
  and also side branches behind moving joints off the chain (fingers of a gripper), which are then
  frozen at their zero position (a :class:`~spacedyn.RobotFileWarning` says so). Masses add up, the
  centre of mass is the mass-weighted mean, inertias are moved to it (parallel axes) and re-expressed
  in the axes of the DH frame {i}.
* The DH frames come from the joint axes (:func:`spacedyn.urdf.frames.dh_frames`; two axes within
  ``parallel_tolerance`` of parallel are taken as parallel, with a warning: the one approximation,
  stated): z_i is the URDF axis of joint i, oriented as the URDF's axis, so that q, its sign and its zero are the URDF's (a
  joint axis along -z of the child link needs no ``direction`` flag: the DH frame is flipped instead).
  The joint offsets go into theta(i) (revolute) or d(i) (prismatic).
* Frame {0} is frame {1} at q = 0, and the pose of {0} in ``base_link`` is the fixed base's mount
  (``base: {type: fixed, mount: {xyz, rpy}}``). The tip link's frame is the tool frame {T}: frame {n}
  is chosen along axis n so that T(n,T) is one DH row.
* ``limit`` (effort, velocity, lower, upper) goes into ``joints[i].limits`` (a zero effort or velocity,
  URDF's "not given", and an empty range are left out); ``dynamics`` damping and friction into
  ``joints[i].friction`` (viscous, Coulomb). Joint and link names go into ``joints[i].name`` and
  ``joints[i].link``. Geometry (visual, collision, meshes) is not read.
* Gravity is not in URDF: ``gravity`` (default ``earth``, along -z of the world) is given as in a
  robot file, in world axes.
* A URDF written by :func:`spacedyn.to_urdf` holds the robot file in a ``<spacedyn>`` element: the robot is
  read from it (exactly as written: DH rows, gravity unless ``gravity`` is given, acceleration limits,
  friction, parameters, tool, payload), after a check against the links
  (:mod:`spacedyn.applications.urdf.extension`); asked for another chain, the links alone are read.
* What the robot cannot keep is said, one :class:`~spacedyn.RobotFileWarning` line per kind
  (:func:`unmapped`): ``<safety_controller>``, ``<calibration>``, a continuous joint's lower/upper, a
  missing or zero effort/velocity, lower = upper, ``<transmission>``, ``<gazebo>`` and other top-level
  elements, links above ``base_link``, joints off the chain (frozen). A negative effort or velocity,
  or lower > upper, is a :class:`~spacedyn.RobotFileError`.

The XML is parsed by the standard library with document type declarations refused (so no entity is
ever expanded; a comment or CDATA section that mentions ``<!DOCTYPE`` is fine) and a size limit; malformed or hostile input raises a
:class:`~spacedyn.RobotFileError` naming the element, the attribute and the reason.
"""

from __future__ import annotations

import math
import warnings
import xml.etree.ElementTree as ET
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from spacedyn.applications.urdf import frames as fr
from spacedyn.core.errors import RobotFileError, RobotFileWarning
from spacedyn.core.safeio import InputFileError, read_text

#: largest URDF read [bytes] (a humanoid's URDF is about 300 KiB)
MAX_URDF_BYTES = 8 * 1024 * 1024
#: most links (and joints) in one URDF: a humanoid has about a hundred
MAX_URDF_LINKS = 10_000
MOVING = ("revolute", "continuous", "prismatic")
KNOWN_JOINTS = MOVING + ("fixed", "floating", "planar")


@dataclass
class UrdfJoint:
    name: str
    type: str
    parent: str
    child: str
    origin: np.ndarray            # 4x4 pose of the joint frame (= child frame at q = 0) in the parent link
    axis: np.ndarray              # unit axis in the joint frame
    limits: dict = field(default_factory=dict)
    damping: float = 0.0
    friction: float = 0.0
    mimic: bool = False
    unread: tuple = ()            # sub-elements spacedyn has no field for (safety_controller, calibration)


@dataclass
class UrdfLink:
    name: str
    mass: float = 0.0
    com: np.ndarray = field(default_factory=lambda: np.zeros(3))         # in the link frame
    inertia: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # about the com, link axes


@dataclass
class UrdfModel:
    name: str
    links: dict
    joints: dict       # by name
    parent_joint: dict  # child link name -> joint
    source: str
    child_joints: dict = field(default_factory=dict)  # link name -> the joints it is the parent of
    unread: dict = field(default_factory=dict)  # top-level tag not read -> how many
    extension: object = None  # the <spacedyn> element written by to_urdf, if any

    def __post_init__(self):
        for joint in self.joints.values():
            self.child_joints.setdefault(joint.parent, []).append(joint)

    @property
    def root(self) -> str:
        return next(name for name in self.links if name not in self.parent_joint)

    def children(self, link: str) -> list:
        return self.child_joints.get(link, [])


# ---------------------------------------------------------------------------------------------
# XML
# ---------------------------------------------------------------------------------------------

def read_urdf_text(path_or_text) -> tuple:
    """(text, label): the URDF's text from a path or the text itself (anything starting with ``<``)."""
    if isinstance(path_or_text, bytes):
        path_or_text = path_or_text.decode("utf-8", errors="replace")
    if isinstance(path_or_text, str) and path_or_text.lstrip().startswith("<"):
        return path_or_text, "<urdf text>"
    if not isinstance(path_or_text, (str, Path)):
        raise TypeError(f"from_urdf takes a path or the URDF's text, not {type(path_or_text).__name__}")
    label = str(path_or_text)
    try:
        return read_text(Path(path_or_text), MAX_URDF_BYTES, what="URDF file"), label
    except InputFileError as exc:
        raise RobotFileError(label, "", str(exc).removeprefix(f"{label}: ")) from None


def parse_urdf(text: str, label: str) -> UrdfModel:
    """The URDF's links and joints, checked (see the module docstring)."""
    if len(text) > MAX_URDF_BYTES:
        raise RobotFileError(label, "", f"the URDF has {len(text)} characters; at most {MAX_URDF_BYTES} are read")
    if _declares_doctype(text):
        raise RobotFileError(label, "", "a document type declaration (<!DOCTYPE or <!ENTITY) is not accepted: "
                                        "a URDF needs none, and entities are never expanded")
    try:
        root = ET.fromstring(text)
    except ET.ParseError as exc:
        line = exc.position[0] if getattr(exc, "position", None) else None
        raise RobotFileError(label, "", f"malformed XML: {exc}", line=line) from None
    if root.tag != "robot":
        raise RobotFileError(label, root.tag, "the root element of a URDF must be <robot>")
    name = root.get("name") or "urdf_robot"
    for tag in ("link", "joint"):
        count = len(root.findall(tag))
        if count > MAX_URDF_LINKS:
            raise RobotFileError(label, tag, f"{count} <{tag}> elements; at most {MAX_URDF_LINKS} are accepted")
    links, joints, parent_joint = {}, {}, {}
    for element in root.findall("link"):
        link = _link(element, label)
        if link.name in links:
            raise RobotFileError(label, f"link[name={link.name}]", "two links have this name")
        links[link.name] = link
    for element in root.findall("joint"):
        joint = _joint(element, label)
        where = f"joint[name={joint.name}]"
        if joint.name in joints:
            raise RobotFileError(label, where, "two joints have this name")
        for role in ("parent", "child"):
            if getattr(joint, role) not in links:
                raise RobotFileError(label, f"{where}.{role}.link", f"no link named {getattr(joint, role)!r}")
        if joint.child in parent_joint:
            raise RobotFileError(label, f"{where}.child.link", f"link {joint.child!r} already has a parent joint "
                                                               f"({parent_joint[joint.child].name!r}): a URDF is a tree")
        joints[joint.name] = joint
        parent_joint[joint.child] = joint
    if not links:
        raise RobotFileError(label, "robot", "the URDF has no <link>")
    roots = [n for n in links if n not in parent_joint]
    if len(roots) != 1:
        raise RobotFileError(label, "robot", f"a URDF is one tree with one root link; found roots {_names(roots)}"
                             if roots else "the joints form a loop (no root link)")
    model = UrdfModel(name=name, links=links, joints=joints, parent_joint=parent_joint, source=label)
    for element in root:
        if not isinstance(element.tag, str) or element.tag in ("link", "joint", "material", "mujoco"):
            continue
        if element.tag == "spacedyn":
            if model.extension is not None:
                raise RobotFileError(label, "spacedyn", "two <spacedyn> elements")
            model.extension = element
        else:
            model.unread[element.tag] = model.unread.get(element.tag, 0) + 1
    seen, stack = set(), [model.root]
    while stack:  # every link reachable from the root: no loop
        link = stack.pop()
        seen.add(link)
        stack.extend(j.child for j in model.children(link))
    if len(seen) != len(links):
        raise RobotFileError(label, "robot", "the joints form a loop: links "
                             + _names(sorted(set(links) - seen)) + " are not below the root")
    return model


def _declares_doctype(text: str) -> bool:
    """True if the XML declares a document type or an entity outside comments and CDATA sections (a
    comment that merely mentions ``<!DOCTYPE`` is harmless; the parser would expand a real one)."""
    lowered, at = text.lower(), 0
    while True:
        at = lowered.find("<!", at)
        if at < 0:
            return False
        for opener, closer in (("<!--", "-->"), ("<![cdata[", "]]>")):
            if lowered.startswith(opener, at):
                end = lowered.find(closer, at + len(opener))
                if end < 0:
                    return False  # unterminated: the parser reports the malformed XML
                at = end + len(closer)
                break
        else:
            if lowered.startswith("<!doctype", at) or lowered.startswith("<!entity", at):
                return True
            at += 2


def _names(names) -> str:
    names = list(names)
    shown = ", ".join(repr(n) for n in names[:12])
    return shown + (f" and {len(names) - 12} more" if len(names) > 12 else "")


def _attr(element, key, label, where, required=True, default=None) -> str | None:
    value = element.get(key)
    if value is None:
        if required:
            raise RobotFileError(label, f"{where}.{key}", "missing attribute")
        return default
    return value


def _numbers(text, label, where, count) -> np.ndarray:
    parts = text.split()
    if len(parts) != count:
        raise RobotFileError(label, where, f"must be {count} numbers separated by spaces, got {text[:60]!r}")
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        raise RobotFileError(label, where, f"must be {count} number{'s' if count > 1 else ''}, got {text[:60]!r}") from None
    if not np.all(np.isfinite(values)) or np.abs(values).max(initial=0) > 1e12:
        raise RobotFileError(label, where, f"must be finite numbers of magnitude at most 1e12, got {text[:60]!r}")
    return values


def _number(element, key, label, where, default=None) -> float:
    text = _attr(element, key, label, where, required=default is None)
    return default if text is None else float(_numbers(text, label, f"{where}.{key}", 1)[0])


def _origin(element, label, where) -> np.ndarray:
    origin = element.find("origin")
    if origin is None:
        return np.eye(4)
    xyz = _numbers(origin.get("xyz", "0 0 0"), label, f"{where}.origin.xyz", 3)
    rpy = _numbers(origin.get("rpy", "0 0 0"), label, f"{where}.origin.rpy", 3)
    return fr.pose(fr.rpy_matrix(rpy), xyz)


def _link(element, label) -> UrdfLink:
    name = _attr(element, "name", label, "link")
    where = f"link[name={name}]"
    link = UrdfLink(name=name)
    inertial = element.find("inertial")
    if inertial is None:
        return link
    mass = inertial.find("mass")
    if mass is None:
        raise RobotFileError(label, f"{where}.inertial.mass", "missing element: an <inertial> needs its <mass>")
    link.mass = _number(mass, "value", label, f"{where}.inertial.mass")
    if link.mass < 0:
        raise RobotFileError(label, f"{where}.inertial.mass.value", f"must be >= 0 kg, got {link.mass:g}")
    frame = _origin(inertial, label, f"{where}.inertial")
    tensor = np.zeros((3, 3))
    inertia = inertial.find("inertia")
    if inertia is not None:
        for key, (r, c) in {"ixx": (0, 0), "iyy": (1, 1), "izz": (2, 2), "ixy": (0, 1), "ixz": (0, 2),
                            "iyz": (1, 2)}.items():
            tensor[r, c] = tensor[c, r] = _number(inertia, key, label, f"{where}.inertial.inertia",
                                                  default=0.0)
    moments = np.linalg.eigvalsh(tensor)
    if moments.min() < -1e-9 * max(1.0, float(np.abs(tensor).max())):
        raise RobotFileError(label, f"{where}.inertial.inertia", "the inertia tensor must be positive "
                             f"semi-definite; its principal moments are {', '.join(f'{m:.6g}' for m in moments)}")
    link.com = frame[:3, 3].copy()
    link.inertia = frame[:3, :3] @ tensor @ frame[:3, :3].T  # URDF: the tensor is in the inertial frame's axes
    return link


def _joint(element, label) -> UrdfJoint:
    name = _attr(element, "name", label, "joint")
    where = f"joint[name={name}]"
    kind = _attr(element, "type", label, where)
    if kind not in KNOWN_JOINTS:
        raise RobotFileError(label, f"{where}.type", f"unknown joint type {kind[:40]!r}; URDF's are "
                                                     + ", ".join(KNOWN_JOINTS))
    ends = {}
    for role in ("parent", "child"):
        sub = element.find(role)
        if sub is None:
            raise RobotFileError(label, f"{where}.{role}", "missing element")
        ends[role] = _attr(sub, "link", label, f"{where}.{role}")
    axis = np.array([1.0, 0.0, 0.0])  # URDF's default
    sub = element.find("axis")
    if sub is not None:
        axis = _numbers(sub.get("xyz", "1 0 0"), label, f"{where}.axis.xyz", 3)
    if kind in MOVING:
        size = float(np.linalg.norm(axis))
        if size < 1e-9:
            raise RobotFileError(label, f"{where}.axis.xyz", "the joint axis must not be the zero vector")
        axis = axis / size
    joint = UrdfJoint(name=name, type=kind, origin=_origin(element, label, where), axis=axis, **ends)
    limit = element.find("limit")
    if limit is not None:
        for key in ("effort", "velocity", "lower", "upper"):
            if limit.get(key) is not None:
                joint.limits[key] = _number(limit, key, label, f"{where}.limit")
        for key in ("effort", "velocity"):
            if joint.limits.get(key, 0) < 0:
                raise RobotFileError(label, f"{where}.limit.{key}", f"must be >= 0 (a bound on |{key}|), got "
                                     f"{joint.limits[key]:g}")
        if kind != "continuous" and joint.limits.get("lower", -math.inf) > joint.limits.get("upper", math.inf):
            raise RobotFileError(label, f"{where}.limit.lower", f"lower ({joint.limits['lower']:g}) is above upper "
                                 f"({joint.limits['upper']:g})")
    dynamics = element.find("dynamics")
    if dynamics is not None:
        joint.damping = _number(dynamics, "damping", label, f"{where}.dynamics", default=0.0)
        joint.friction = _number(dynamics, "friction", label, f"{where}.dynamics", default=0.0)
        for key in ("damping", "friction"):
            if getattr(joint, key) < 0:
                raise RobotFileError(label, f"{where}.dynamics.{key}", f"must be >= 0, got {getattr(joint, key):g}")
    joint.mimic = element.find("mimic") is not None
    joint.unread = tuple(tag for tag in ("safety_controller", "calibration") if element.find(tag) is not None)
    return joint


# ---------------------------------------------------------------------------------------------
# The chain
# ---------------------------------------------------------------------------------------------

def _default_tip(model: UrdfModel, base: str) -> str:
    """The child of the deepest moving joint below ``base``, when every moving joint below ``base`` is on
    the path to it (the moving joints form one chain)."""
    below = set(_below(model, base)) - {base}  # the joint above base_link is not below it
    moving = [j for j in model.joints.values() if j.type in MOVING and j.child in below]
    if not moving:
        raise RobotFileError(model.source, "robot", f"no moving joint below {base!r}: nothing to import")
    depth, order = {base: 0}, _below(model, base)
    for link in order:  # parents come before their children
        for j in model.children(link):
            depth[j.child] = depth[link] + 1
    deepest = max(moving, key=lambda j: depth[j.child])
    on_path = {j.name for j in _path(model, base, deepest.child)}
    if all(j.name in on_path for j in moving):
        return _fixed_end(model, deepest.child)
    leaves = [n for n in _below(model, base) if not model.children(n)]
    raise RobotFileError(model.source, "tip_link", "the URDF's moving joints branch; choose the chain's end with "
                         f"tip_link= (--tip-link), e.g. one of the leaves {_names(leaves)}")


def _fixed_end(model: UrdfModel, link: str) -> str:
    """The leaf reached from ``link`` (the last moving joint's child) through fixed joints alone, when they
    form one line (a flange, then a tool link: the URDF's tool frame); where they branch, the link at the
    branch, with a :class:`~spacedyn.RobotFileWarning` naming the leaves to choose from."""
    while len(model.children(link)) == 1:
        link = model.children(link)[0].child
    if model.children(link):
        leaves = sorted(n for n in _below(model, link) if not model.children(n))
        warnings.warn(f"{model.source}: tip_link not given: the tool frame is {link!r}, where the fixed links "
                      f"behind the last moving joint branch; give tip_link= (--tip-link) to put it on one of the "
                      f"leaves {_names(leaves)}", RobotFileWarning, stacklevel=6)
    return link


def _below(model: UrdfModel, link: str) -> list:
    out, stack = [], [link]
    while stack:
        name = stack.pop()
        out.append(name)
        stack.extend(j.child for j in model.children(name))
    return out


def _path(model: UrdfModel, base: str, tip: str) -> list:
    """Joints from ``base`` down to ``tip``."""
    return fr.joint_path(model, base, tip, "tip_link", f"base_link {base!r}")


@dataclass
class Body:
    """A rigid body of the chain: its links' inertial data, merged, in world axes at q = 0."""

    mass: float = 0.0
    moment: np.ndarray = field(default_factory=lambda: np.zeros(3))   # sum of m c [kg m]
    second: np.ndarray = field(default_factory=lambda: np.zeros((3, 3)))  # sum of I_c + m (c.c 1 - c c^T)

    def add(self, mass, com, inertia):
        self.mass += mass
        self.moment = self.moment + mass * com
        self.second = self.second + inertia + mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))

    def in_frame(self, frame) -> tuple:
        """(mass, com, inertia about the com) in the axes and origin of the world pose ``frame``."""
        r, p = frame[:3, :3], frame[:3, 3]
        if self.mass <= 0:  # massless (a rotor's inertia only): the same about every point
            return 0.0, np.zeros(3), r.T @ self.second @ r
        com = self.moment / self.mass
        about_com = self.second - self.mass * (np.dot(com, com) * np.eye(3) - np.outer(com, com))
        return self.mass, r.T @ (com - p), r.T @ about_com @ r


def urdf_chain(model: UrdfModel, base_link=None, tip_link=None) -> dict:
    """Everything :func:`from_urdf` needs, at q = 0 in ``base_link``'s frame: the chain's joints, their
    axes, the tool pose, the merged bodies and the names of frozen side joints."""
    source = model.source
    base = model.root if base_link is None else base_link
    if base not in model.links:
        raise RobotFileError(source, "base_link", f"no link named {str(base)[:60]!r}; links: {_names(model.links)}")
    tip = _default_tip(model, base) if tip_link is None else tip_link
    if tip not in model.links:
        raise RobotFileError(source, "tip_link", f"no link named {str(tip)[:60]!r}; links: {_names(model.links)}")
    path = _path(model, base, tip)
    for j in path:
        if j.type not in MOVING + ("fixed",):
            raise RobotFileError(source, f"joint[name={j.name}].type", f"a {j.type} joint cannot be a joint of a "
                                 "serial arm's DH table (revolute, continuous, prismatic and fixed only)")
        if j.mimic:
            raise RobotFileError(source, f"joint[name={j.name}].mimic", "a mimic joint moves with another one: "
                                 "the chain's joints must be independent")
    chain = [j for j in path if j.type in MOVING]
    if not chain:
        raise RobotFileError(source, "tip_link", f"no moving joint between {base!r} and {tip!r}")
    index = {j.name: k for k, j in enumerate(chain, start=1)}
    world = {base: np.eye(4)}   # link frames at q = 0, in base_link's frame
    body_of = {base: 0}         # 0: the ground (rigid with base_link); k: moved by chain joint k
    frozen = []
    for name in _below(model, base):  # parents before children
        for j in model.children(name):
            world[j.child] = world[name] @ j.origin
            body_of[j.child] = index.get(j.name, body_of[name])
            if j.type != "fixed" and j.name not in index:
                frozen.append(j.name)
    bodies = [Body() for _ in range(len(chain) + 1)]
    for name, k in body_of.items():
        link = model.links[name]
        if link.mass > 0 or np.any(link.inertia):
            r, p = world[name][:3, :3], world[name][:3, :3] @ link.com + world[name][:3, 3]
            bodies[k].add(link.mass, p, r @ link.inertia @ r.T)
    axes = [(world[j.child][:3, 3].copy(), world[j.child][:3, :3] @ j.axis) for j in chain]
    return {"base": base, "tip": tip, "chain": chain, "axes": axes, "tool": world[tip], "bodies": bodies[1:],
            "frozen": frozen}


# ---------------------------------------------------------------------------------------------
# The robot file
# ---------------------------------------------------------------------------------------------

_ANGLES = {0: 0, 1: "pi/2", 2: "pi", -1: "-pi/2", -2: "-pi"}


def _angle(x: float):
    """An angle [rad] for the file: an exact multiple of pi/2 when within 1e-12 of one (so that cos
    and sin are exact), else the number."""
    k = round(x / (math.pi / 2))
    if abs(x - k * math.pi / 2) < 1e-12 and k in _ANGLES:
        return _ANGLES[k]
    return float(x)


def _length(x: float):
    return 0 if abs(x) < 1e-12 else float(x)


def _tiny(x: float, scale: float) -> float:
    return 0 if abs(x) <= 1e-15 * scale else float(x)


def from_urdf_mapping(path_or_text, base_link=None, tip_link=None, gravity=None,
                      parallel_tolerance=fr.PARALLEL) -> dict:
    """The robot file (as a mapping) of :func:`from_urdf`; ``source:`` cites the URDF."""
    return _mapping(*read_urdf_text(path_or_text), base_link, tip_link, gravity, parallel_tolerance)


def _mapping(text, label, base_link, tip_link, gravity, parallel_tolerance=fr.PARALLEL) -> dict:
    model = parse_urdf(text, label)
    if model.extension is not None:
        from spacedyn.applications.urdf.extension import extension_mapping

        out = extension_mapping(model, label, base_link, tip_link)
        if out is not None:
            if gravity is not None and gravity != out.get("gravity"):
                warnings.warn(f"{label}: gravity {str(gravity)[:60]} replaces the <spacedyn> robot's "
                              f"{str(out.get('gravity'))[:60]}, as asked", RobotFileWarning, stacklevel=4)
                out["gravity"] = gravity
            return out
    if gravity is None:
        gravity = "earth"
    data = urdf_chain(model, base_link, tip_link)
    if data["frozen"]:
        warnings.warn(f"{label}: joints off the chain {_names(data['frozen'])} are frozen at 0 and their links "
                      "merged into the chain's bodies (or the fixed ground)", RobotFileWarning, stacklevel=4)
    above = [name for name in model.links if name not in _below(model, data["base"])]
    if above:
        warnings.warn(f"{label}: links {_names(above)} are not below base_link {data['base']!r}: not read "
                      "(the robot's world is base_link's frame)", RobotFileWarning, stacklevel=4)
    for line in unmapped(model, data["chain"]):
        warnings.warn(f"{label}: {line}", RobotFileWarning, stacklevel=4)
    frames, near = fr.dh_frames(data["axes"], data["tool"], parallel_tolerance)
    chain = data["chain"]
    names = [f"joint {j.name!r}" for j in data["chain"]] + [f"the tip link {data['tip']!r}"]
    approximate = {k for k, _ in near}
    dropped = {}  # pair index -> how far the DH row misses the URDF's transform
    joints = []
    previous = frames[0]  # frame {0} is frame {1} at q = 0
    for k, (joint, frame, body) in enumerate(zip(chain, frames, data["bodies"])):
        a, alpha, theta, d, residual = fr.dh_row(np.linalg.inv(previous) @ frame)
        _check_exact(label, joint, residual, k - 1 if k - 1 in approximate else None, dropped)
        mass, com, inertia = body.in_frame(frame)
        scale = max(1e-300, float(np.abs(inertia).max(initial=0)))
        entry = {"type": "prismatic" if joint.type == "prismatic" else "revolute", "name": joint.name,
                 "link": joint.child, "a": _length(a), "alpha": _angle(alpha), "d": _length(d),
                 "theta": _angle(theta), "mass": float(mass), "com": [_length(c) for c in com],
                 "inertia": {key: _tiny(inertia[r, c], scale) for key, (r, c) in
                             (("xx", (0, 0)), ("yy", (1, 1)), ("zz", (2, 2)), ("xy", (0, 1)), ("xz", (0, 2)),
                              ("yz", (1, 2)))}}
        limits = _limits(joint)
        if limits:
            entry["limits"] = limits
        if joint.damping or joint.friction:
            entry["friction"] = {"viscous": joint.damping, "coulomb": joint.friction}
        joints.append(entry)
        previous = frame
    a, alpha, theta, d, residual = fr.dh_row(np.linalg.inv(frames[-1]) @ data["tool"])
    _check_exact(label, None, residual, len(chain) - 1 if len(chain) - 1 in approximate else None, dropped)
    for k, s in near:
        if dropped.get(k, 0) > 1e-12:  # below, the angle dropped is the URDF's own round-off
            warnings.warn(f"{label}: the axes of {names[k]} and {names[k + 1]} are {math.asin(min(s, 1)):.2g} rad "
                          "from parallel (rounded angles in the URDF?): taken as parallel (parallel_tolerance "
                          f"{parallel_tolerance:g}), which moves the next frame by up to {dropped[k]:.2g} (m, rad) "
                          "from the URDF's; exact modified DH would put their common normal "
                          f"{1 / s:.2g} times their distance away", RobotFileWarning, stacklevel=4)
    mount = frames[0]
    rpy = fr.matrix_rpy(mount[:3, :3])
    if float(np.abs(fr.rpy_matrix(rpy) - mount[:3, :3]).max()) > 1e-12:  # pragma: no cover - matrix_rpy is exact
        raise RobotFileError(label, "base", "internal error: the mount's roll-pitch-yaw does not reproduce it")
    out = {"name": model.name,
           "description": f"Imported from URDF: chain {data['base']} -> {data['tip']} ({len(chain)} joints).",
           "source": f"URDF {label}, base_link {data['base']}, tip_link {data['tip']} (spacedyn.from_urdf)",
           "gravity": gravity, "joints": joints}
    tool = {"a": _length(a), "alpha": _angle(alpha), "d": _length(d), "theta": _angle(theta)}
    if any(v != 0 for v in tool.values()):
        out["tool"] = tool
    xyz = [_length(c) for c in mount[:3, 3]]
    angles = [_angle(c) for c in rpy]
    if any(v != 0 for v in xyz + angles):
        out["base"] = {"type": "fixed", "mount": {"xyz": xyz, "rpy": angles}}
    return out


#: what spacedyn does not read, said once per kind: (test on a chain joint, the sentence after the names)
_UNMAPPED_JOINTS = (
    (lambda j: "safety_controller" in j.unread, "<safety_controller> of joints {} not read: spacedyn keeps no "
                                                "soft limits (the hard <limit> is kept)"),
    (lambda j: "calibration" in j.unread, "<calibration> of joints {} not read: q is the URDF's joint value, "
                                          "with no calibration offset"),
    (lambda j: j.type == "continuous" and ("lower" in j.limits or "upper" in j.limits),
     "lower/upper of the continuous joints {} not kept: a continuous joint has no stops"),
    (lambda j: j.limits.get("effort", 0) == 0 or j.limits.get("velocity", 0) == 0,
     "joints {} give no effort or velocity limit (missing or 0, URDF's \"not given\"): none kept for them"),
    (lambda j: j.type != "continuous" and "lower" in j.limits and j.limits.get("lower") == j.limits.get("upper"),
     "joints {} give lower = upper: an empty range, no position limits kept"),
)


def unmapped(model: UrdfModel, chain) -> list:
    """One line per kind of URDF content the robot does not keep (for :class:`~spacedyn.RobotFileWarning`)."""
    lines = []
    for test, sentence in _UNMAPPED_JOINTS:
        names = [j.name for j in chain if test(j)]
        if names:
            lines.append(sentence.format(_names(names)))
    for tag, count in model.unread.items():
        why = ("spacedyn's torques are the joints' (no gear ratio or actuator applied)" if tag == "transmission"
               else "simulator settings" if tag == "gazebo" else "spacedyn has no field for it")
        lines.append(f"{count} top-level <{tag[:40]}> element{'s' if count > 1 else ''} not read: {why}")
    return lines


def _check_exact(label, joint, residual, pair, dropped):
    if pair is not None:  # two axes nearly parallel, taken as parallel: the caller warns with the change
        dropped[pair] = residual
        return
    if not residual <= 1e-9:  # pragma: no cover - dh_frames builds DH-form transforms by construction (or NaN)
        where = "tool" if joint is None else f"joint[name={joint.name}]"
        raise RobotFileError(label, where, f"internal error: the DH row reproduces the URDF only to {residual:.2g}")


def _limits(joint: UrdfJoint) -> dict:
    out = {}
    for key in ("effort", "velocity"):
        if joint.limits.get(key, 0) > 0:
            out[key] = joint.limits[key]
    if joint.type != "continuous" and "lower" in joint.limits and "upper" in joint.limits \
            and joint.limits["lower"] < joint.limits["upper"]:
        out["lower"], out["upper"] = joint.limits["lower"], joint.limits["upper"]
    return out


def from_urdf(path_or_text, base_link=None, tip_link=None, gravity=None, parallel_tolerance=fr.PARALLEL):
    """A serial arm from its URDF, as a modified-DH :class:`~spacedyn.Robot` with the same dynamics.

    ``path_or_text``: a URDF file's path or its XML text. ``base_link``, ``tip_link``: the chain's ends
    (link names; default the root and the leaf behind the last moving joint's fixed links, see
    :mod:`spacedyn.applications.urdf.read` for every rule). ``gravity``: as a robot file's field, in the world
    (``base_link``) frame's axes [m/s^2]; default: the ``<spacedyn>`` extension's, else ``earth``, along -z.
    A URDF written by :func:`spacedyn.to_urdf` carries the robot file in its ``<spacedyn>`` element: the
    robot comes back from it exactly (DH rows as written, gravity, acceleration limits, payload, tool),
    after a check that it agrees with the URDF's links (:mod:`spacedyn.applications.urdf.extension`).
    The robot's world frame is
    ``base_link``'s: :func:`spacedyn.forward_kinematics` gives the pose of ``tip_link`` in it, and q is
    the URDF's joint values (same sign, same zero, [rad] or [m]). Raises
    :class:`~spacedyn.RobotFileError` naming the element and attribute for a bad URDF.

    ``parallel_tolerance``: two consecutive joint axes less than this (sine of their angle, default
    1e-5) from parallel are taken as parallel, with a :class:`~spacedyn.RobotFileWarning` giving the
    change: exact modified DH would put their common normal far away (rounded angles such as 1.5708
    in a URDF do that). Every other step is exact.
    """
    from spacedyn.model.build import parse_robot

    text, label = read_urdf_text(path_or_text)
    return parse_robot(_mapping(text, label, base_link, tip_link, gravity, parallel_tolerance), label)
