"""The 3D view of an arm in meshcat: :class:`ArmView`.

The public module ``spacedyn.view``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.view import (
    SPACECRAFT,
    ArmView,
    MeshcatServer,
    meshcat_server,
    shutdown_server,
    spacecraft_box,
)

__all__ = ["SPACECRAFT", "ArmView", "MeshcatServer", "meshcat_server", "shutdown_server", "spacecraft_box"]
