"""spacedyn: dynamics of serial manipulators from modified Denavit-Hartenberg tables.

Load a robot file, then compute kinematics, the recursive Newton-Euler torques
(numerically, batched, or symbolically with every step kept) and the closed-form
model tau = M(q) qdd + V(q, qd) + G(q) + F(qd) + J(q)^T f_ext. Arms on a
free-floating spacecraft: :mod:`spacedyn.floating`. The interactive designer and
3D view (:mod:`spacedyn.designer`, :mod:`spacedyn.view`) need the ``notebooks`` extra.
"""

from spacedyn import codegen, floating, trajectory, urdf  # noqa: E402 (the public modules, after the names they re-export)
from spacedyn.algorithms.kinematics import forward_kinematics, frame_poses, jacobian, link_transforms
from spacedyn.algorithms.newton_euler import NewtonEulerResult, newton_euler
from spacedyn.algorithms.symbolic import SymbolicModel, derive, latex, tidy
from spacedyn.algorithms.symbols import joint_symbols
from spacedyn.applications.identification import (
    IdentificationResult,
    IdentificationWarning,
    PayloadEstimate,
    excitation_trajectory,
    identify,
    identify_payload,
)
from spacedyn.applications.retime import PayloadDurations, RetimedMotion, fastest_durations, retime
from spacedyn.applications.simulate import ComputedTorque, Trajectory, computed_torque, simulate
from spacedyn.applications.simulate_floating import FloatingTrajectory, simulate_floating
from spacedyn.applications.sweep import Design, SweepResult, sweep
from spacedyn.applications.task import TaskComparison, TaskReport, check_task, max_payload
from spacedyn.applications.trajectory import Motion
from spacedyn.applications.urdf import from_urdf, to_urdf
from spacedyn.backends.codegen import generate
from spacedyn.backends.compiled import backend_info
from spacedyn.core.errors import RobotFileError, RobotFileWarning
from spacedyn.core.scalars import REST_BAND
from spacedyn.core.version import __version__  # noqa: F401 (spacedyn.__version__)
from spacedyn.model.gravity import GRAVITY_PRESETS
from spacedyn.model.inertial import parameter_names
from spacedyn.model.load import ROBOTS_DIR, load_robot, shipped_robots
from spacedyn.model.parts import Base, Limits, Link, Mount, Payload, Tool
from spacedyn.model.robot import Robot
from spacedyn.model.save import robot_to_mapping, save_robot
from spacedyn.numeric.fixed import (
    coriolis_centrifugal,
    forward_dynamics,
    friction_torques,
    gravity_torques,
    inverse_dynamics,
    mass_matrix,
)
from spacedyn.numeric.floating import (
    floating_forward_dynamics,
    floating_inverse_dynamics,
    floating_mass_matrix,
    generalized_jacobian,
    prescribed_joint_motion,
)
from spacedyn.numeric.regressor import BaseParameters, base_parameters, regressor

__all__ = [
    "GRAVITY_PRESETS", "REST_BAND", "ROBOTS_DIR", "Base", "Mount", "FloatingTrajectory", "Limits", "Link", "NewtonEulerResult", "Payload",
    "Robot",
    "RobotFileError", "RobotFileWarning", "SymbolicModel", "Tool",
    "coriolis_centrifugal", "derive", "floating", "floating_forward_dynamics", "floating_inverse_dynamics",
    "floating_mass_matrix", "forward_dynamics", "generate", "forward_kinematics", "frame_poses", "friction_torques",
    "generalized_jacobian", "gravity_torques", "inverse_dynamics", "jacobian", "joint_symbols", "latex",
    "link_transforms", "load_robot", "mass_matrix", "newton_euler", "prescribed_joint_motion",
    "robot_to_mapping", "save_robot", "shipped_robots", "simulate_floating", "tidy",
    "ComputedTorque", "Design", "Motion", "Trajectory", "computed_torque", "simulate", "SweepResult", "TaskComparison", "TaskReport", "check_task", "max_payload", "sweep",
    "codegen", "trajectory", "urdf",
    "PayloadDurations", "RetimedMotion", "fastest_durations", "retime",
    "from_urdf", "to_urdf", "backend_info",
    "BaseParameters", "IdentificationResult", "IdentificationWarning", "PayloadEstimate", "base_parameters",
    "excitation_trajectory", "identify", "identify_payload", "parameter_names", "regressor",
]
