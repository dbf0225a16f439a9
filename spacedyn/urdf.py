"""URDF in and out: :func:`from_urdf`, :func:`to_urdf`; the URDF of an example-robot-data robot by name:
:func:`example_robot_urdf` (``sd.urdf.example_robot_urdf("panda")``), the names it knows: :func:`example_robot_names`.

The public module ``spacedyn.urdf``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.urdf import (
    MAX_URDF_BYTES,
    example_robot_names,
    example_robot_urdf,
    from_urdf,
    from_urdf_mapping,
    to_urdf,
)

__all__ = ["MAX_URDF_BYTES", "example_robot_names", "example_robot_urdf", "from_urdf", "from_urdf_mapping", "to_urdf"]
