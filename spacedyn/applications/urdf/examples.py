"""The URDF files of example-robot-data, by robot name: :func:`example_robot_urdf`.

example-robot-data (in the ``notebooks`` extra) ships the URDFs of about forty robots (the UR arms,
Panda, Kinova, xArm7, Z1, humanoids and legged robots) as data files under its install prefix
(``cmeel.prefix/share/example-robot-data/robots``), without a Python module that finds them.
"""

from __future__ import annotations

import importlib.metadata
from pathlib import Path

#: the distribution that ships the files, and where in it they are
DISTRIBUTION = "example-robot-data"
ROBOTS_FOLDER = "cmeel.prefix/share/example-robot-data/robots"
INSTALL = "pip install 'spacedyn[notebooks]'"


def example_robots_folder() -> Path:
    """The folder holding example-robot-data's robot descriptions (one ``*_description`` folder a
    robot). Raises ModuleNotFoundError saying how to install it when example-robot-data is not installed."""
    try:
        distribution = importlib.metadata.distribution(DISTRIBUTION)
    except importlib.metadata.PackageNotFoundError:
        raise ModuleNotFoundError(f"example-robot-data is not installed, so its robots' URDFs are not here: "
                                  f"{INSTALL} (or pip install example-robot-data) installs it",
                                  name="example_robot_data") from None
    folder = Path(distribution.locate_file(ROBOTS_FOLDER))
    if not folder.is_dir():
        raise ModuleNotFoundError(f"example-robot-data {distribution.version} is installed but has no {ROBOTS_FOLDER}: "
                                  f"reinstall it ({INSTALL})", name="example_robot_data")
    return folder


def _catalogue(folder: Path) -> dict:
    """name -> the URDF files it may mean: each file by its stem (``panda``, ``ur5_robot``) and, for a
    ``<name>_robot`` file, by ``<name>`` too (``ur5``) unless a file has that stem."""
    files = sorted(folder.rglob("*.urdf"))
    names: dict = {}
    for path in files:
        names.setdefault(path.stem, []).append(path)
    for path in files:
        short = path.stem.removesuffix("_robot")
        if short != path.stem and short not in names:
            names.setdefault(short, []).append(path)
    return names


def example_robot_names() -> list:
    """The names :func:`example_robot_urdf` knows, sorted (the installed example-robot-data's URDF files)."""
    return sorted(_catalogue(example_robots_folder()))


def example_robot_urdf(name: str) -> Path:
    """The path of the URDF of example-robot-data's robot ``name``, for :func:`spacedyn.from_urdf`.

    ``name``: a URDF file's name without ``.urdf`` (``"panda"``, ``"ur5_robot"``, ``"z1"``; a
    ``<name>_robot`` file also answers to ``<name>``: ``"ur5"``), or the file's path inside the robots
    folder (``"ur_description/urdf/ur5_robot.urdf"``) where two robots' files have the same name.
    Raises ModuleNotFoundError (how to install it) when example-robot-data is not installed, and
    ValueError listing the known names for an unknown or ambiguous one.
    """
    folder = example_robots_folder()
    if not isinstance(name, str) or not name.strip():
        raise ValueError(f"give a robot's name as text, got {name!r}")
    if name.endswith(".urdf"):
        path = (folder / name).resolve()
        if path.is_file() and path.is_relative_to(folder.resolve()):
            return path
        raise ValueError(f"example-robot-data has no file {name!r} (paths are inside {ROBOTS_FOLDER}); known robots: "
                         + ", ".join(sorted(_catalogue(folder))))
    catalogue = _catalogue(folder)
    found = catalogue.get(name.strip())
    if found is None:
        raise ValueError(f"example-robot-data has no robot {name!r}; known robots: {', '.join(sorted(catalogue))}")
    if len(found) > 1:
        raise ValueError(f"{len(found)} of example-robot-data's files are named {name!r}: give the one meant by its "
                         "path: " + ", ".join(repr(str(p.relative_to(folder))) for p in found))
    return found[0]
