"""An independent reference for spacedyn.floating: the robot on a Pinocchio free-flyer root joint.

Test helper only. The arm is built exactly as in ``spacedyn/reference.py`` (from the raw
DH rows and inertial fields, never from ``robot.chain()`` or spacedyn's base evaluation);
the spacecraft is a ``JointModelFreeFlyer`` whose joint frame is the body frame {B}, carrying
``pin.Inertia(mass, com, inertia)``, and the first arm joint sits at ``mount`` (rotation
``pin.rpy.rpyToMatrix(roll, pitch, yaw)``) times its DH placement.

Pinocchio's conventions differ from spacedyn.floating's, and are converted here:

* configuration [p_B (origin of {B} in world), quaternion xyzw, q] against spacedyn's pose
  [r_b (base centre of mass), quaternion xyzw]: p_B = r_b - R c;
* velocity [v_l; omega_l; qd], the spatial velocity of {B} in {B} axes (v_l of {B}'s origin),
  against [v_b; omega_b] of the centre of mass, inertial axes: omega_l = R^T omega_b,
  v_l = R^T v_b - omega_l x c, i.e. nu_pin = T nu with T = [[R^T, [c]x R^T], [0, R^T]] (and 1
  for the joints);
* acceleration: d/dt of nu_pin's components, so a_pin = T nu_dot + T_dot nu with
  T_dot nu = [-omega_l x (R^T v_b); 0];
* generalized force: equal power, tau_mine = T^T tau_pin: [R f; R (n - c x f)].
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import sympy as sp

from spacedyn import reference as pm


def _value(robot, expr) -> float:
    return float(sp.sympify(expr).xreplace(robot.values))


def _skew(v):
    return np.array([[0.0, -v[2], v[1]], [v[2], 0.0, -v[0]], [-v[1], v[0], 0.0]])


class FloatingPinocchio:
    """Pinocchio free-flyer model of a robot with ``base: free_floating``; spacedyn's conventions in and out."""

    def __init__(self, robot):
        assert robot.base is not None
        b = robot.base
        self.mass = _value(robot, b.mass)
        self.com = np.array([_value(robot, c) for c in b.com])
        inertia = np.array([[_value(robot, b.inertia[r, c]) for c in range(3)] for r in range(3)])
        rpy = [_value(robot, a) for a in b.mount_rpy]
        xyz = np.array([_value(robot, c) for c in b.mount_xyz])
        model = pin.Model()
        model.name = robot.name + "_floating"
        root = model.addJoint(0, pin.JointModelFreeFlyer(), pin.SE3.Identity(), "spacecraft")
        model.appendBodyToJoint(root, pin.Inertia(self.mass, self.com, inertia), pin.SE3.Identity())
        mount = pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)
        parent = root
        for i, row in enumerate(pm.dh_rows(robot), start=1):
            placement = pm.dh_placement(row.a, row.alpha, row.theta, row.d)
            if i == 1:
                placement = mount * placement
            joint = pin.JointModelRZ() if row.revolute else pin.JointModelPZ()
            jid = model.addJoint(parent, joint, placement, f"joint{i}")
            model.appendBodyToJoint(jid, pin.Inertia(row.mass, row.com, row.inertia), pin.SE3.Identity())
            parent = jid
        self.last_joint = parent
        tool = pm.tool_row(robot)
        tool_placement = pin.SE3.Identity() if tool is None else pm.dh_placement(tool[0], tool[1], tool[3], tool[2])
        self.tool_frame = model.addFrame(pin.Frame("tool", parent, tool_placement, pin.FrameType.OP_FRAME))
        if robot.payload is not None:
            mass, com, inertia = pm.payload_values(robot)
            model.appendBodyToJoint(parent, pin.Inertia(mass, com, inertia), tool_placement)
        model.gravity.linear = np.zeros(3)
        self.model = model
        self.data = model.createData()
        self.n = robot.dof
        assert model.nv == 6 + self.n and model.nq == 7 + self.n

    # --- conversions ----------------------------------------------------------------------------
    def rotation(self, pose):
        quat = np.asarray(pose[3:], dtype=float)
        return pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).normalized().toRotationMatrix()

    def configuration(self, pose, q):
        pose = np.asarray(pose, dtype=float)
        R = self.rotation(pose)
        quat = pose[3:] / np.linalg.norm(pose[3:])
        return np.concatenate([pose[:3] - R @ self.com, quat, np.asarray(q, dtype=float)])

    def transform(self, pose):
        """T (6+n, 6+n): nu_pin = T nu."""
        R = self.rotation(pose)
        T = np.eye(6 + self.n)
        T[:3, :3] = R.T
        T[:3, 3:6] = _skew(self.com) @ R.T
        T[3:6, 3:6] = R.T
        return T

    def velocity(self, pose, twist, qd):
        return self.transform(pose) @ np.concatenate([twist, qd])

    def acceleration(self, pose, twist, qd, twist_dot, qdd):
        R = self.rotation(pose)
        nu_dot = np.concatenate([twist_dot, qdd])
        a = self.transform(pose) @ nu_dot
        omega_l = R.T @ np.asarray(twist[3:], dtype=float)
        a[:3] -= np.cross(omega_l, R.T @ np.asarray(twist[:3], dtype=float))
        return a

    def force_to_ours(self, pose, tau_pin):
        T = self.transform(pose)
        return T.T @ tau_pin

    def force_to_pinocchio(self, pose, tau_ours):
        return np.linalg.solve(self.transform(pose).T, tau_ours)

    def acceleration_to_ours(self, pose, twist, qd, a_pin):
        R = self.rotation(pose)
        a = np.array(a_pin, dtype=float)
        omega_l = R.T @ np.asarray(twist[3:], dtype=float)
        a[:3] += np.cross(omega_l, R.T @ np.asarray(twist[:3], dtype=float))
        return np.linalg.solve(self.transform(pose), a)

    def _fext(self, qp, f_ext):
        """-f_ext (inertial axes, about the tool origin) on the last body, in its joint frame."""
        model, data = self.model, self.data
        forces = pin.StdVec_Force()
        for _ in range(model.njoints):
            forces.append(pin.Force.Zero())
        f_ext = np.asarray(f_ext, dtype=float)
        pin.forwardKinematics(model, data, qp)
        pin.updateFramePlacements(model, data)
        tool_origin = data.oMf[self.tool_frame].translation
        world = pin.SE3(np.eye(3), tool_origin).act(pin.Force(-f_ext[:3], -f_ext[3:]))
        forces[self.last_joint] = data.oMi[self.last_joint].actInv(world)
        return forces

    # --- reference quantities, in spacedyn's conventions ------------------------------------------
    def mass_matrix(self, pose, q):
        qp = self.configuration(pose, q)
        M = np.array(pin.crba(self.model, self.data, qp))
        M = np.triu(M) + np.triu(M, 1).T
        T = self.transform(pose)
        return T.T @ M @ T

    def inverse_dynamics(self, pose, q, twist, qd, twist_dot, qdd, f_ext=None):
        qp = self.configuration(pose, q)
        v = self.velocity(pose, twist, qd)
        a = self.acceleration(pose, twist, qd, twist_dot, qdd)
        if f_ext is None:
            tau = pin.rnea(self.model, self.data, qp, v, a)
        else:
            tau = pin.rnea(self.model, self.data, qp, v, a, self._fext(qp, f_ext))
        return self.force_to_ours(pose, np.array(tau))

    def reaction_on_spacecraft(self, pose, q, twist, qd, twist_dot, qdd):
        """The wrench the arm exerts on the spacecraft: minus what Pinocchio's rnea transmits through the
        first arm joint (``data.f``), moved to world axes and to the base centre of mass."""
        self.inverse_dynamics(pose, q, twist, qd, twist_dot, qdd)
        pin.forwardKinematics(self.model, self.data, self.configuration(pose, q))  # rnea leaves oMi stale
        first = 2  # joint 1 is the free flyer
        world = self.data.oMi[first].act(self.data.f[first])  # on the arm, world axes, about the world origin
        com = self.data.oMi[1].act(self.com)
        force = np.array(world.linear)
        return -np.concatenate([force, np.array(world.angular) - np.cross(com, force)])

    def nonlinear_effects(self, pose, q, twist, qd, f_ext=None):
        zero6, zero = np.zeros(6), np.zeros(self.n)
        return self.inverse_dynamics(pose, q, twist, qd, zero6, zero, f_ext)

    def forward_dynamics(self, pose, q, twist, qd, tau, base_wrench=None, f_ext=None):
        qp = self.configuration(pose, q)
        v = self.velocity(pose, twist, qd)
        ours = np.concatenate([np.zeros(6) if base_wrench is None else base_wrench, tau])
        tau_pin = self.force_to_pinocchio(pose, ours)
        if f_ext is None:
            a = pin.aba(self.model, self.data, qp, v, tau_pin)
        else:
            a = pin.aba(self.model, self.data, qp, v, tau_pin, self._fext(qp, f_ext))
        return self.acceleration_to_ours(pose, twist, qd, np.array(a))

    def centroidal_momentum(self, pose, q, twist, qd):
        """(P, L about the system centre of mass, world axes), and the centre of mass."""
        qp = self.configuration(pose, q)
        v = self.velocity(pose, twist, qd)
        h = pin.computeCentroidalMomentum(self.model, self.data, qp, v)
        return np.array(h.linear), np.array(h.angular), np.array(self.data.com[0])

    def tool_pose(self, pose, q):
        pin.framesForwardKinematics(self.model, self.data, self.configuration(pose, q))
        return self.data.oMf[self.tool_frame].homogeneous.copy()

    def kinetic_energy(self, pose, q, twist, qd):
        qp = self.configuration(pose, q)
        return float(pin.computeKineticEnergy(self.model, self.data, qp, self.velocity(pose, twist, qd)))


def build_floating(robot) -> FloatingPinocchio:
    """The Pinocchio free-flyer reference model of ``robot`` (which must have a free-floating base)."""
    return FloatingPinocchio(robot)
