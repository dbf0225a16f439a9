"""Free-floating space manipulators: the arm on a spacecraft that moves too.

The public module ``spacedyn.floating``; the conventions every function here follows are in
:mod:`spacedyn.numeric.floating`. It re-exports what the layers below define (see ARCHITECTURE.md)."""

from spacedyn.algorithms.floating_base import (
    IDENTITY_POSE,
    BaseData,
    base_data,
    floating_mass_columns,
    generalized_forces,
    quaternion_rows,
)
from spacedyn.applications.simulate_floating import FloatingTrajectory, simulate_floating
from spacedyn.numeric.floating import (
    FloatingInertia,
    JointMotionResponse,
    base_inertial_wrench,
    base_twist_from_momentum,
    coupling_inertia_matrix,
    end_effector_pose,
    end_effector_twist,
    floating_forward_dynamics,
    floating_frame_poses,
    floating_inertia,
    floating_inverse_dynamics,
    floating_jacobians,
    floating_kinetic_energy,
    floating_mass_matrix,
    floating_momentum,
    floating_nonlinear_effects,
    generalized_jacobian,
    matrix_quaternion,
    prescribed_joint_motion,
    quaternion_matrix,
    spacecraft_pose,
    system_com,
    total_mass,
)

__all__ = [
    "IDENTITY_POSE", "BaseData", "base_data", "quaternion_rows", "generalized_forces",
    "floating_mass_columns", "floating_inverse_dynamics", "floating_nonlinear_effects",
    "floating_mass_matrix", "FloatingInertia", "floating_inertia", "coupling_inertia_matrix",
    "floating_forward_dynamics", "JointMotionResponse", "prescribed_joint_motion", "base_inertial_wrench",
    "quaternion_matrix", "matrix_quaternion", "spacecraft_pose", "floating_frame_poses",
    "end_effector_pose", "system_com", "total_mass", "floating_momentum", "floating_kinetic_energy",
    "base_twist_from_momentum", "floating_jacobians", "generalized_jacobian", "end_effector_twist",
    "FloatingTrajectory", "simulate_floating"
]
