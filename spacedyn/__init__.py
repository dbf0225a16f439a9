"""spacedyn: dynamics of serial manipulators from modified Denavit-Hartenberg tables.

Load a robot file, then compute kinematics, the recursive Newton-Euler torques
(numerically, batched, or symbolically with every step kept) and the closed-form
model tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext. Arms on a
free-floating spacecraft: :mod:`spacedyn.floating`. The interactive designer and
3D view (:mod:`spacedyn.designer`, :mod:`spacedyn.view`) need the ``notebooks`` extra.
"""

from . import floating, trajectory
from .codegen import generate
from .compiled import backend_info
from .dynamics import (coriolis_centrifugal, forward_dynamics, friction_torques, gravity_torques,
                       inverse_dynamics, mass_matrix)
from .errors import RobotFileError, RobotFileWarning
from .floating import (FloatingTrajectory, floating_forward_dynamics, floating_inverse_dynamics,
                       floating_mass_matrix, generalized_jacobian, prescribed_joint_motion, simulate_floating)
from .kinematics import forward_kinematics, frame_poses, jacobian, link_transforms
from .newton_euler import NewtonEulerResult, newton_euler
from .robot import Base, Limits, Link, Mount, Payload, Robot, Tool
from .robotfile import GRAVITY_PRESETS, ROBOTS_DIR, load_robot, shipped_robots
from .robotio import robot_to_mapping, save_robot
from .regression import BaseParameters, base_parameters, regressor
from .identification import (IdentificationResult, IdentificationWarning, PayloadEstimate, excitation_trajectory,
                             identify, identify_payload)
from .symbolic import SymbolicModel, derive, joint_symbols, latex, tidy
from .simulate import ComputedTorque, Trajectory, computed_torque, simulate
from .sweep import Design, SweepResult, sweep
from .task import TaskComparison, TaskReport, check_task, max_payload
from .trajectory import Motion
from .urdf import from_urdf, to_urdf

__version__ = "0.1.0"

__all__ = [
    "GRAVITY_PRESETS", "ROBOTS_DIR", "Base", "Mount", "FloatingTrajectory", "Limits", "Link", "NewtonEulerResult", "Payload",
    "Robot",
    "RobotFileError", "RobotFileWarning", "SymbolicModel", "Tool",
    "coriolis_centrifugal", "derive", "floating", "floating_forward_dynamics", "floating_inverse_dynamics",
    "floating_mass_matrix", "forward_dynamics", "generate", "forward_kinematics", "frame_poses", "friction_torques",
    "generalized_jacobian", "gravity_torques", "inverse_dynamics", "jacobian", "joint_symbols", "latex",
    "link_transforms", "load_robot", "mass_matrix", "newton_euler", "prescribed_joint_motion",
    "robot_to_mapping", "save_robot", "shipped_robots", "simulate_floating", "tidy",
    "ComputedTorque", "Design", "Motion", "Trajectory", "computed_torque", "simulate", "SweepResult", "TaskComparison", "TaskReport", "check_task", "max_payload", "sweep",
    "trajectory",
    "from_urdf", "to_urdf", "backend_info",
    "BaseParameters", "IdentificationResult", "IdentificationWarning", "PayloadEstimate", "base_parameters",
    "excitation_trajectory", "identify", "identify_payload", "regressor",
]
