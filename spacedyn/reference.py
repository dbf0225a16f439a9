"""The same robot as an independent Pinocchio model, to check spacedyn against.

The public module ``spacedyn.reference``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.reference import (
    DHRow,
    PinocchioRobot,
    ReferenceUnavailable,
    build,
    dh_placement,
    dh_rows,
    gravity_vector,
    mount_placement,
    payload_values,
    pinocchio_reference,
    rot_x,
    rot_z,
    tool_row,
)

__all__ = [
    "ReferenceUnavailable", "rot_x", "rot_z", "dh_placement", "mount_placement", "DHRow", "dh_rows",
    "tool_row", "payload_values", "gravity_vector", "PinocchioRobot", "pinocchio_reference", "build"
]
