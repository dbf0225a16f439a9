"""The command line: ``spacedyn COMMAND ROBOT [options]`` (the interfaces layer, the top of the package).

:func:`main` (in :mod:`spacedyn.cli.app`, with the parser) runs it. Each command group is a module that
registers its subcommands: :mod:`~spacedyn.cli.check` (check), :mod:`~spacedyn.cli.torques` (torques),
:mod:`~spacedyn.cli.closed_form` (derive, generate), :mod:`~spacedyn.cli.task` (check-task, max-payload),
:mod:`~spacedyn.cli.urdf` (import-urdf, export-urdf), :mod:`~spacedyn.cli.identify` (identify,
excitation). What they share, importing no command: :mod:`~spacedyn.cli.output` (the one-line error,
messages, progress, tables), :mod:`~spacedyn.cli.options` (the robot argument, numbers, on-site
options), :mod:`~spacedyn.cli.files` (destination checks, atomic CSV and image writing) and
:mod:`~spacedyn.cli.motion_csv` (the one reader of motion and log CSV files). :mod:`~spacedyn.cli.demo`
is the headless tour (``python -m spacedyn.cli.demo``).
"""

from spacedyn.cli.app import main

__all__ = ["main"]
