"""The spacedyn version (part of every compiled module's cache key)."""

__version__ = "0.1.0"
