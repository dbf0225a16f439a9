"""A robot file read as a plain mapping: a safe YAML loader, bounded in size, duplicate keys refused.

A syntax error becomes a :class:`~spacedyn.RobotFileError` with the file and the line; nothing in the
file is evaluated (no tags that build objects). YAML merge keys (``<<: *anchor``) are refused with the
line: a merge lets a later key silently override a merged one, and a robot file says each field once
(anchors and aliases are read, bounded in size).
"""

from __future__ import annotations

from typing import Any

import yaml

from spacedyn.core.errors import RobotFileError
from spacedyn.model.bounds import MAX_FILE_BYTES
from spacedyn.model.messages import brief, clip


class _UniqueKeyLoader(getattr(yaml, "CSafeLoader", yaml.SafeLoader)):  # libyaml's parser when present
    """SafeLoader that refuses duplicate keys instead of silently keeping the last one."""

    def construct_mapping(self, node, deep=False):
        seen = set()
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                raise yaml.constructor.ConstructorError(
                    None, None, "merge keys (<<:) are not accepted; write each field out", key_node.start_mark)
            key = self.construct_object(key_node, deep=deep)
            if not isinstance(key, (str, int, float, bool)) and key is not None:
                raise yaml.constructor.ConstructorError(
                    None, None, "a key must be a plain name, not a list or a mapping", key_node.start_mark)
            if key in seen:
                raise yaml.constructor.ConstructorError(
                    None, None, f"duplicate key {brief(key)}", key_node.start_mark)
            seen.add(key)
        return super().construct_mapping(node, deep=deep)


def read_yaml(text: str, source: str) -> Any:
    """Parse YAML text safely; a syntax error becomes a RobotFileError with its line."""
    if len(text) > MAX_FILE_BYTES:
        raise RobotFileError(source, "", f"the robot file has {len(text)} characters; at most {MAX_FILE_BYTES} "
                                         "are read")
    try:
        return yaml.load(text, Loader=_UniqueKeyLoader)  # noqa: S506  (a SafeLoader subclass)
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        problem = getattr(exc, "problem", None) or str(exc)
        raise RobotFileError(source, "", f"YAML syntax error: {clip(problem)}",
                             line=None if mark is None else mark.line + 1) from None
    except (ValueError, OverflowError) as exc:  # e.g. an integer literal of thousands of digits
        raise RobotFileError(source, "", f"unreadable value: {clip(str(exc))}") from None
