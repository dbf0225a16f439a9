"""URDF in and out: :func:`from_urdf` reads a serial arm's URDF as a modified-DH robot with the same
dynamics (:mod:`spacedyn.applications.urdf.read`), :func:`to_urdf` writes any spacedyn robot as a URDF that ROS,
Pinocchio and MuJoCo load with the same dynamics (:mod:`spacedyn.applications.urdf.write`); :func:`example_robot_urdf` finds the URDF of an example-robot-data
robot by name (:mod:`spacedyn.applications.urdf.examples`)."""

from spacedyn.applications.urdf.examples import example_robot_names, example_robot_urdf
from spacedyn.applications.urdf.read import MAX_URDF_BYTES, from_urdf, from_urdf_mapping
from spacedyn.applications.urdf.write import to_urdf

__all__ = ["MAX_URDF_BYTES", "example_robot_names", "example_robot_urdf", "from_urdf", "from_urdf_mapping", "to_urdf"]
