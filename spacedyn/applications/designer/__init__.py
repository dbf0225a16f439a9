"""The interactive arm designer for Jupyter (and, served with Voila, as an app).

Parts, each with one job:

* :mod:`.model`: the arm being edited and its validation (no widgets): :class:`ArmModel`;
* :mod:`.controls`: the tables of fields and the sliders;
* :mod:`.outputs`: the torque table, the tool pose, the bars against the limits, the sweep chart;
* :mod:`.closed_form`: M, V, G in closed form, derived in a background worker process;
* :mod:`.arm_designer`: :class:`ArmDesigner`, all of them as one widget with the 3D view.
"""

from spacedyn.applications.designer.arm_designer import SYMBOLIC_MAX_DOF, ArmDesigner
from spacedyn.applications.designer.model import (
           ArmModel,
           FieldError,
           box_inertia,
           fold_payload,
           rod_inertia,
           user_message,
)

__all__ = ["ArmDesigner", "ArmModel", "FieldError", "SYMBOLIC_MAX_DOF", "box_inertia", "fold_payload",
           "rod_inertia", "user_message"]
