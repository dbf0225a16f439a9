"""The interactive arm designer for Jupyter and Voila: :class:`ArmDesigner`, :class:`ArmModel`.

The public module ``spacedyn.designer``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.designer import (
    SYMBOLIC_MAX_DOF,
    ArmDesigner,
    ArmModel,
    FieldError,
    box_inertia,
    fold_payload,
    rod_inertia,
    user_message,
)

__all__ = [
    "ArmDesigner", "ArmModel", "FieldError", "SYMBOLIC_MAX_DOF", "box_inertia", "fold_payload",
    "rod_inertia", "user_message"
]
