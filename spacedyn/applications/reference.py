"""An independent reference: the same modified-DH robot built as a Pinocchio model.

    from spacedyn.reference import pinocchio_reference
    ref = pinocchio_reference(robot)          # says clearly when Pinocchio is not installed
    ref.inverse_dynamics(q, qd, qdd)          # pin.rnea; also mass_matrix, gravity_torques, jacobian, ...

The tests cross-check spacedyn against it, and the notebooks show the agreement. It shares nothing
with spacedyn's kinematics or Newton-Euler code: the model is built from the robot's *raw* fields
(the sympy expressions of ``robot.links``, ``robot.tool`` and ``robot.payload`` evaluated at the
parameters' defaults), never from ``robot.chain()``. Pinocchio is optional (``pip install pin``, in
the ``test`` extra); :func:`pinocchio_reference` raises :class:`ReferenceUnavailable` without it.

Frames (Craig's modified DH): T(i-1,i) = Rx(alpha(i-1)) Tx(a(i-1)) Rz(theta_i) Tz(d_i).
A revolute joint i is a ``JointModelRZ`` placed at Rx(alpha) Tx(a) Rz(theta) Tz(d) in
joint i-1 (Rz(theta) Tz(d) Rz(q) = Rz(theta + q) Tz(d)); a prismatic joint is a
``JointModelPZ`` placed at Rx(alpha) Tx(a) Rz(theta) Tz(d_offset). The joint frame is
then the DH frame {i}, so the link's centre of mass and inertia (about the centre of
mass, axes of {i}) go straight into ``pin.Inertia``. The tool is an operational frame
on the last joint, placed at its DH row (identity when the robot has none); a payload
is a body appended to the last joint at the tool placement.

A mounted fixed base (``robot.mount``) places joint 1 at mount * row 1; the robot's gravity is then
in world axes, as Pinocchio's is, and so are poses, Jacobians and ``f_ext``.

The end-effector wrench ``f_ext`` (what the tool exerts on the environment, base axes,
moment about the tool origin) becomes the force the environment applies to the last
body, -f_ext, moved into the last joint's local frame about the joint origin, which is
what ``pin.rnea``/``pin.aba`` take.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from spacedyn.core.expressions import as_expr

try:
    import pinocchio as pin
except ImportError:  # optional: pinocchio_reference says so
    pin = None


class ReferenceUnavailable(ImportError):
    """Pinocchio, the independent reference, is not installed."""


def _value(robot, expr) -> float:
    return float(as_expr(expr).xreplace(robot.values))


def rot_x(angle: float) -> np.ndarray:
    """The 3x3 rotation about x by ``angle`` [rad] (active, right-handed), for Pinocchio's SE3."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[1.0, 0.0, 0.0], [0.0, c, -s], [0.0, s, c]])


def rot_z(angle: float) -> np.ndarray:
    """The 3x3 rotation about z by ``angle`` [rad] (active, right-handed), for Pinocchio's SE3."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def dh_placement(a: float, alpha: float, theta: float, d: float) -> pin.SE3:
    """Rx(alpha) Tx(a) Rz(theta) Tz(d) as a Pinocchio SE3."""
    rx = pin.SE3(rot_x(alpha), np.zeros(3))
    tx = pin.SE3(np.eye(3), np.array([a, 0.0, 0.0]))
    rz = pin.SE3(rot_z(theta), np.zeros(3))
    tz = pin.SE3(np.eye(3), np.array([0.0, 0.0, d]))
    return rx * tx * rz * tz


def mount_placement(robot) -> pin.SE3:
    """The pose of {0} in the world frame (a mounted fixed base) as a Pinocchio SE3, from ``robot.mount``."""
    roll, pitch, yaw = (_value(robot, x) for x in robot.mount.rpy)
    return pin.SE3(pin.rpy.rpyToMatrix(roll, pitch, yaw), np.array([_value(robot, x) for x in robot.mount.xyz]))


@dataclass
class DHRow:
    """One evaluated row of the table, read from the raw sympy fields."""

    revolute: bool
    a: float
    alpha: float
    d: float
    theta: float
    mass: float
    com: np.ndarray
    inertia: np.ndarray


def dh_rows(robot) -> list[DHRow]:
    """The robot's DH rows and inertial data as floats, from ``robot.links`` (not ``robot.chain()``)."""
    rows = []
    for link in robot.links:
        rows.append(DHRow(
            revolute=link.joint == "revolute",
            a=_value(robot, link.a), alpha=_value(robot, link.alpha),
            d=_value(robot, link.d), theta=_value(robot, link.theta),
            mass=_value(robot, link.mass),
            com=np.array([_value(robot, c) for c in link.com]),
            inertia=np.array([[_value(robot, link.inertia[r, c]) for c in range(3)] for r in range(3)]),
        ))
    return rows


def tool_row(robot):
    """(a, alpha, d, theta) of the tool as floats, or None."""
    if robot.tool is None:
        return None
    t = robot.tool
    return tuple(_value(robot, x) for x in (t.a, t.alpha, t.d, t.theta))


def payload_values(robot):
    """(mass, com in {T}, inertia about it in {T} axes) of the payload, as floats, from ``robot.payload``."""
    p = robot.payload
    return (_value(robot, p.mass), np.array([_value(robot, c) for c in p.com]),
            np.array([[_value(robot, p.inertia[r, c]) for c in range(3)] for r in range(3)]))


def gravity_vector(robot) -> np.ndarray:
    """The robot's gravity (3,) [m/s^2], in {0} (or the world frame of a mounted robot), as numbers."""
    return robot.gravity_vector


class PinocchioRobot:
    """Pinocchio model of a spacedyn robot, with the quantities spacedyn computes, per state."""

    def __init__(self, robot):
        self.robot = robot
        model = pin.Model()
        model.name = robot.name
        parent = 0
        for i, row in enumerate(dh_rows(robot), start=1):
            placement = dh_placement(row.a, row.alpha, row.theta, row.d)
            if i == 1 and robot.mount is not None:  # a mounted fixed base: {0} stands at the mount in the world
                placement = mount_placement(robot) * placement
            joint = pin.JointModelRZ() if row.revolute else pin.JointModelPZ()
            jid = model.addJoint(parent, joint, placement, f"joint{i}")
            model.appendBodyToJoint(jid, pin.Inertia(row.mass, row.com, row.inertia), pin.SE3.Identity())
            parent = jid
        self.last_joint = parent
        tool = tool_row(robot)
        tool_placement = pin.SE3.Identity() if tool is None else dh_placement(tool[0], tool[1], tool[3], tool[2])
        self.tool_frame = model.addFrame(pin.Frame("tool", parent, tool_placement, pin.FrameType.OP_FRAME))
        if robot.payload is not None:  # a rigid body fixed to the tool frame, given in the tool frame
            mass, com, inertia = payload_values(robot)
            model.appendBodyToJoint(parent, pin.Inertia(mass, com, inertia), tool_placement)
        model.gravity.linear = gravity_vector(robot)
        self.model = model
        self.data = model.createData()
        self.n = model.nv
        assert self.n == robot.dof

    # --- helpers -------------------------------------------------------------------------
    @staticmethod
    def _vec(x) -> np.ndarray:
        return np.ascontiguousarray(np.asarray(x, dtype=float))

    def _fext(self, q, f_ext):
        """Per-joint external forces for pin.rnea/pin.aba: -f_ext on the last body, local frame."""
        model, data = self.model, self.data
        forces = pin.StdVec_Force()
        for _ in range(model.njoints):
            forces.append(pin.Force.Zero())
        if f_ext is None:
            return forces
        f_ext = self._vec(f_ext)
        pin.forwardKinematics(model, data, q)
        pin.updateFramePlacements(model, data)
        tool_origin = data.oMf[self.tool_frame].translation
        # Force of the environment on the tool, in a frame with base axes at the tool origin ...
        on_tool = pin.Force(-f_ext[:3], -f_ext[3:])
        world = pin.SE3(np.eye(3), tool_origin).act(on_tool)       # ... about the base origin
        forces[self.last_joint] = data.oMi[self.last_joint].actInv(world)  # ... in the last joint frame
        return forces

    # --- the reference quantities --------------------------------------------------------------
    def inverse_dynamics(self, q, qd, qdd, f_ext=None) -> np.ndarray:
        q, qd, qdd = self._vec(q), self._vec(qd), self._vec(qdd)
        if f_ext is None:
            return pin.rnea(self.model, self.data, q, qd, qdd).copy()
        return pin.rnea(self.model, self.data, q, qd, qdd, self._fext(q, f_ext)).copy()

    def mass_matrix(self, q) -> np.ndarray:
        M = np.array(pin.crba(self.model, self.data, self._vec(q))).reshape(self.n, self.n)
        return np.triu(M) + np.triu(M, 1).T  # crba may fill only the upper triangle

    def coriolis_centrifugal(self, q, qd) -> np.ndarray:
        q, qd = self._vec(q), self._vec(qd)
        zero = np.zeros(self.n)
        return pin.rnea(self.model, self.data, q, qd, zero).copy() - pin.rnea(self.model, self.data, q, zero, zero)

    def gravity_torques(self, q) -> np.ndarray:
        return pin.computeGeneralizedGravity(self.model, self.data, self._vec(q)).copy()

    def forward_kinematics(self, q) -> np.ndarray:
        pin.framesForwardKinematics(self.model, self.data, self._vec(q))
        return self.data.oMf[self.tool_frame].homogeneous.copy()

    def jacobian(self, q) -> np.ndarray:
        J = pin.computeFrameJacobian(self.model, self.data, self._vec(q), self.tool_frame,
                                     pin.ReferenceFrame.LOCAL_WORLD_ALIGNED)
        return np.array(J).reshape(6, self.n)  # a 6x1 Jacobian comes back as a (6,) vector

    def forward_dynamics(self, q, qd, tau, f_ext=None) -> np.ndarray:
        q, qd, tau = self._vec(q), self._vec(qd), self._vec(tau)
        if f_ext is None:
            return pin.aba(self.model, self.data, q, qd, tau).copy()
        return pin.aba(self.model, self.data, q, qd, tau, self._fext(q, f_ext)).copy()


def pinocchio_reference(robot) -> "PinocchioRobot":
    """The Pinocchio model of ``robot`` (fixed base), with the quantities spacedyn computes, one state at
    a time: ``inverse_dynamics``, ``mass_matrix``, ``coriolis_centrifugal``, ``gravity_torques``,
    ``forward_kinematics``, ``jacobian``, ``forward_dynamics`` (units as in spacedyn).

    Raises :class:`ReferenceUnavailable` when Pinocchio is not installed (``pip install pin``).
    """
    if pin is None:
        raise ReferenceUnavailable("the Pinocchio reference needs Pinocchio: pip install pin (or install "
                                   "spacedyn's test extra: pip install -e '.[test]')")
    return PinocchioRobot(robot)


build = pinocchio_reference
