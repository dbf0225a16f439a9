"""Torques along one joint's sweep and peaks over a batch, for plots and sizing actuators.

The public module ``spacedyn.analysis``: it re-exports what the layers below define (see ARCHITECTURE.md).
``sweep`` is the former name of :func:`joint_sweep` (the same function), kept for code that imports it;
``spacedyn.sweep`` is the design sweep, a different thing."""


from spacedyn.applications.analysis import joint_sweep, peak_torques, quintic

#: the former name of :func:`joint_sweep`
sweep = joint_sweep

__all__ = ["joint_sweep", "sweep", "quintic", "peak_torques"]
