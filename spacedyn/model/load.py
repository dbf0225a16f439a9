"""Loading a robot: a file, a shipped robot's name or a mapping; the shipped robot files."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Mapping

from spacedyn.core.errors import RobotFileError
from spacedyn.core.resources import data_folder
from spacedyn.core.safeio import InputFileError, read_text
from spacedyn.model.build import parse_robot
from spacedyn.model.robot import Robot
from spacedyn.model.yamlfile import MAX_FILE_BYTES, read_yaml

#: The folder of the shipped robot files (``load_robot("puma560")`` reads ``ROBOTS_DIR / "puma560.yaml"``).
ROBOTS_DIR = data_folder("robots")


def shipped_robots() -> list[str]:
    """Names of the robot files shipped in the repository's ``robots/`` folder."""
    return sorted(p.stem for p in ROBOTS_DIR.glob("*.yaml"))


def load_robot(path_or_mapping: str | Path | Mapping[str, Any] | Robot) -> Robot:
    """Load a robot from a YAML file, a shipped robot's name, or a mapping of the same shape.

    ``load_robot("robots/puma560.yaml")``, ``load_robot("puma560")`` (a file in
    the shipped ``robots/`` folder) and ``load_robot({...})`` are accepted.
    Raises :class:`spacedyn.RobotFileError` (file, field, reason) for any
    malformed input; warns with :class:`spacedyn.RobotFileWarning` for an
    inertia that breaks the triangle inequality.
    """
    if isinstance(path_or_mapping, Robot):
        return path_or_mapping
    if isinstance(path_or_mapping, Mapping):
        return parse_robot(path_or_mapping, "<mapping>")
    if not isinstance(path_or_mapping, (str, Path)):
        raise TypeError("load_robot takes a file path, a shipped robot's name or a mapping, "
                        f"not {type(path_or_mapping).__name__}")
    path, label = _resolve(path_or_mapping)
    try:
        text = read_text(path, MAX_FILE_BYTES, what="robot file")
    except InputFileError as exc:
        reason = str(exc).removeprefix(f"{path}: ")
        raise RobotFileError(label, "", reason) from None
    return parse_robot(read_yaml(text, label), label)


def _resolve(name: str | Path) -> tuple[Path, str]:
    """(path, label for messages): a shipped robot is named ``robots/NAME.yaml`` wherever the repo is."""
    path = Path(name)
    if path.exists() or path.suffix or len(path.parts) > 1:
        return path, str(path)
    shipped = ROBOTS_DIR / f"{name}.yaml"
    if shipped.exists():
        return shipped, f"robots/{name}.yaml"
    raise RobotFileError(str(name), "", "no such file, and no shipped robot of that name "
                                        f"(shipped: {', '.join(shipped_robots())})")
