"""Torques along one joint's sweep and peaks over a batch, for plots and sizing actuators.

The public module ``spacedyn.analysis``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.analysis import peak_torques, quintic, sweep

__all__ = ["sweep", "quintic", "peak_torques"]
