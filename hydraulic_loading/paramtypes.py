"""Parameter values typed as rcl types them: one rule for scenario files, --set, -p, --params-file and param set.

rcl_yaml_param_parser (``get_value`` in rcl/rcl_yaml_param_parser/src/parse.c) types an unquoted
scalar as: a bool if it is one of y Y yes Yes YES true True TRUE on On ON (or the n / no / false / off
forms); else an INTEGER if ``strtol(value, 0)`` consumes all of it (so 2000, 0x10); else a DOUBLE if
``strtod`` does (2000.0, 2e3, 1e5, .5, inf) or it is one of .nan .inf -.inf (any case as rcl lists);
else a STRING. A quoted scalar is always a string; a sequence must hold one type. PyYAML alone (YAML 1.1)
would read ``2e3`` as a string, which is why the files are not read with ``yaml.safe_load``.

An INTEGER for a DOUBLE parameter is refused everywhere, with the hint to write ``3.0``: rclpy refuses it
at ``declare_parameter`` (``InvalidParameterTypeException``), so the offline tools do the same.
"""

from __future__ import annotations

import math
import re
from array import array
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import yaml

_TRUE = {"Y", "y", "yes", "Yes", "YES", "true", "True", "TRUE", "on", "On", "ON"}
_FALSE = {"N", "n", "no", "No", "NO", "false", "False", "FALSE", "off", "Off", "OFF"}
_SPECIAL = {".nan": math.nan, ".NaN": math.nan, ".NAN": math.nan, ".inf": math.inf, ".Inf": math.inf,
            ".INF": math.inf, "+.inf": math.inf, "+.Inf": math.inf, "+.INF": math.inf, "-.inf": -math.inf,
            "-.Inf": -math.inf, "-.INF": -math.inf}
# what strtod accepts in full (decimal and hex floats, inf / infinity / nan in any case)
_STRTOD = re.compile(r"^\s*[+-]?(?:(?:\d+\.?\d*|\.\d+)(?:[eE][+-]?\d+)?|0[xX](?:[0-9a-fA-F]+\.?[0-9a-fA-F]*|"
                     r"\.[0-9a-fA-F]+)(?:[pP][+-]?\d+)?|inf(?:inity)?|nan)$", re.IGNORECASE)
_STRTOL = re.compile(r"^\s*[+-]?(?:0[xX][0-9a-fA-F]+|0[0-7]*|[1-9]\d*)$")


class ValueTypeError(ValueError):
    """A value does not type as rcl would accept it; the message names where it came from."""


def scalar(text: str, quoted: bool = False) -> Any:
    """One scalar, typed as rcl's ``get_value``."""
    if quoted:
        return text
    if text in _TRUE:
        return True
    if text in _FALSE:
        return False
    if _STRTOL.match(text):
        return int(text, 0) if not re.match(r"^\s*[+-]?0[0-7]+$", text) else int(text.replace("0", "0o", 1), 0)
    if text in _SPECIAL:
        return _SPECIAL[text]
    if _STRTOD.match(text):
        return float.fromhex(text) if "x" in text.lower() else float(text)
    return text


def _value(node: yaml.Node, where: str) -> Any:
    if isinstance(node, yaml.ScalarNode):
        return scalar(node.value, quoted=node.style in ("'", '"'))
    if isinstance(node, yaml.SequenceNode):
        items = [_value(n, where) for n in node.value]
        kinds = {type(v) for v in items}
        if len(kinds) > 1:
            raise ValueTypeError(f"{where}: a list must hold one type (rcl), got {sorted(k.__name__ for k in kinds)}")
        return items
    raise ValueTypeError(f"{where}: expected a value or a list")


def value_of(text: str, source: str) -> Any:
    """A command-line value (``--set NAME=VALUE``, ``-p NAME:=VALUE``, ``param set``) typed as rcl does."""
    try:
        node = yaml.compose(text) if text.strip() else None
    except yaml.YAMLError:
        return text
    if node is None:
        return text
    return _value(node, source)


def flatten_nodes(node: yaml.MappingNode, path: Path, prefix: str = "") -> dict[str, tuple[Any, int]]:
    out: dict[str, tuple[Any, int]] = {}
    seen: dict[str, int] = {}
    for key, val in node.value:
        name = f"{prefix}{key.value}"
        line = key.start_mark.line + 1
        if key.value in seen:  # YAML leaves the last one; a tuning file that says two things is a mistake
            raise ValueTypeError(f"{path}:{line}: {name}: given twice (first on line {seen[key.value]}); keep one")
        seen[key.value] = line
        if isinstance(val, yaml.MappingNode):
            out.update(flatten_nodes(val, path, name + "."))
        else:
            out[name] = (_value(val, f"{path}:{line}: {name}"), line)
    return out


def params_file(path: Path) -> dict[str, tuple[Any, int]]:
    """A ROS parameter file (``node: ros__parameters:`` or ``/**:``) as {dotted name: (value, line)}."""
    try:
        root = yaml.compose(path.read_text())
    except yaml.YAMLError as exc:
        raise ValueTypeError(f"{path}: malformed YAML: {str(exc).splitlines()[0]}") from None
    if not isinstance(root, yaml.MappingNode) or not root.value:
        raise ValueTypeError(f"{path}: expected a map with '/**: ros__parameters:'")
    flat: dict[str, tuple[Any, int]] = {}
    for node_key, body in root.value:
        params = None
        if isinstance(body, yaml.MappingNode):
            params = next((v for k, v in body.value if k.value == "ros__parameters"), None)
        if not isinstance(params, yaml.MappingNode):
            raise ValueTypeError(f"{path}:{node_key.start_mark.line + 1}: key '{node_key.value}' needs a "
                                 "'ros__parameters:' map")
        flat.update(flatten_nodes(params, path))
    return flat


def ros_literal(value: Any) -> str:
    """A value written so that rcl types it back to the same type (floats always as doubles)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, float):
        if math.isnan(value):
            return ".nan"
        if math.isinf(value):
            return ".inf" if value > 0 else "-.inf"
        text = repr(value)
        mantissa, e, exponent = text.partition("e")
        if "." not in mantissa:  # 8e-05 -> 8.0e-05: YAML 1.1 (PyYAML) reads a float only with its dot
            mantissa += ".0"
        return mantissa + e + exponent
    if isinstance(value, str):
        typed = scalar(value)
        return value if isinstance(typed, str) and value and ":" not in value and "#" not in value else repr(value)
    if isinstance(value, Sequence | array):  # list, tuple, and the array('d', ...) rclpy returns for arrays
        return "[" + ", ".join(ros_literal(v) for v in value) + "]"
    return str(value)
