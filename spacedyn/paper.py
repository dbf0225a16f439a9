"""The source paper's validation case: the 2R arm, Fig. 5's configurations, Fig. 6's sweep.

The public module ``spacedyn.paper``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.paper import FIG5_CONFIGURATIONS, FIG6_SWEEP_DEG, ROBOT, tool_at_zero

__all__ = ["ROBOT", "FIG5_CONFIGURATIONS", "FIG6_SWEEP_DEG", "tool_at_zero"]
