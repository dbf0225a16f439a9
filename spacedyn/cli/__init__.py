"""The command line: ``spacedyn COMMAND ROBOT [options]`` (the interfaces layer, the top of the package)."""

from spacedyn.cli.app import main

__all__ = ["main"]
