"""URDF in and out: :func:`from_urdf` reads a serial arm's URDF as a modified-DH robot with the same
dynamics (:mod:`spacedyn.applications.urdf.read`), :func:`to_urdf` writes any spacedyn robot as a URDF that ROS,
Pinocchio and MuJoCo load with the same dynamics (:mod:`spacedyn.applications.urdf.write`)."""

from spacedyn.applications.urdf.read import MAX_URDF_BYTES, from_urdf, from_urdf_mapping
from spacedyn.applications.urdf.write import to_urdf

__all__ = ["MAX_URDF_BYTES", "from_urdf", "from_urdf_mapping", "to_urdf"]
