"""The parameter part of a ROS 2 command line: ``--ros-args --params-file FILE -p name:=value``.

The rclpy host resolves a node's parameters as the embedded graph does (its class's defaults,
then these files, then these overrides), so it can refuse a parameter given to the node by name
that the node does not declare, as the embedded graph does; rclpy itself applies the same values.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

from eaxle_params.schema import ParameterError


def parameter_arguments(argv: Sequence[str]) -> tuple[list[Path], dict[str, Any]]:
    """(``--params-file`` files, ``-p``/``--param`` overrides) of every ``--ros-args`` section, in order."""
    files: list[Path] = []
    overrides: dict[str, Any] = {}
    inside = False
    args = iter(argv)
    for arg in args:
        if arg == "--ros-args":
            inside = True
        elif arg == "--":
            inside = False
        elif inside and arg == "--params-file":
            files.append(Path(_value(args, arg)))
        elif inside and arg in ("-p", "--param"):
            text = _value(args, arg)
            name, sep, raw = text.partition(":=")
            if not sep or not name:
                raise ParameterError(f"{arg} {text!r}: expected name:=value")
            try:
                overrides[name] = yaml.safe_load(raw)
            except yaml.YAMLError:
                raise ParameterError(f"{arg} {text!r}: the value is not valid YAML") from None
    return files, overrides


def _value(args: Any, flag: str) -> str:
    try:
        return str(next(args))
    except StopIteration:
        raise ParameterError(f"{flag} needs a value") from None
