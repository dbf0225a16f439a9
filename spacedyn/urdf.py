"""URDF in and out: :func:`from_urdf`, :func:`to_urdf`.

The public module ``spacedyn.urdf``: it re-exports what the layers below define (see ARCHITECTURE.md)."""


from spacedyn.applications.urdf import MAX_URDF_BYTES, from_urdf, from_urdf_mapping, to_urdf

__all__ = ["MAX_URDF_BYTES", "from_urdf", "from_urdf_mapping", "to_urdf"]
