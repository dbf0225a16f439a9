"""Plots of arms and torques (matplotlib).

The public module ``spacedyn.plotting``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.plotting import draw_arm, plot_task, plot_torques

__all__ = ["draw_arm", "plot_torques", "plot_task"]
