"""Joint-space motions: quintic, trapezoidal, through waypoints, from samples (:class:`Motion`).

The public module ``spacedyn.trajectory``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.trajectory import (
    JointState,
    Motion,
    fastest_quintic_duration,
    fastest_trapezoidal_duration,
    from_samples,
    quintic,
    trapezoidal,
    waypoints,
)

__all__ = [
    "JointState", "Motion", "quintic", "trapezoidal", "waypoints", "fastest_quintic_duration",
    "fastest_trapezoidal_duration", "from_samples"
]
