"""`hydraulic-loading param list|get|set|describe NODE [NAME [VALUE]]`: the ros2 param services, here.

Uses the same services as `ros2 param` (rcl_interfaces list/get/set/describe_parameters), so it
works against a real Jazzy install as well.
"""

from __future__ import annotations

from typing import Any

import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from .node import NAMESPACE


class ParamToolError(RuntimeError):
    """The node did not answer, or the request failed; the message says which."""


def full_name(node: str) -> str:
    return node if node.startswith("/") else f"/{NAMESPACE}/{node}"


def parse_value(text: str) -> Any:
    """A command-line value typed as rcl types it (``ros2 param set`` does the same): 3 -> INTEGER, 3.0 and
    1.0e9 and 2e3 -> DOUBLE, true -> BOOL, [1.0, 2.0] -> DOUBLE_ARRAY, anything else a STRING."""
    from ..paramtypes import value_of

    return value_of(text, "value")


class ParamClient:
    """A short-lived node talking to one node's parameter services."""

    def __init__(self, node: str, timeout: float = 10.0) -> None:
        self.target = full_name(node)
        self.timeout = timeout
        self._own_context = not rclpy.ok()
        if self._own_context:
            rclpy.init(args=[])
        self.node = rclpy.create_node(f"param_tool_{id(self) % 100000}")
        self.client = AsyncParameterClient(self.node, self.target)
        if not self.client.wait_for_services(timeout_sec=timeout):
            self.close()
            raise ParamToolError(f"node {self.target} did not answer within {timeout:g} s; is it running in this ROS_DOMAIN_ID?")

    def _wait(self, request: Any) -> Any:
        """Call ``request()`` (a future factory) and wait; a request whose answer is lost (the server's
        response writer may not have matched this client yet, right after discovery) is sent again, up to
        three times within the timeout. Every request here is idempotent (get, list, describe, set)."""
        for _ in range(3):
            fut = request()
            rclpy.spin_until_future_complete(self.node, fut, timeout_sec=self.timeout / 3.0)
            if fut.done() and fut.result() is not None:
                return fut.result()
        raise ParamToolError(f"no answer from {self.target} within {self.timeout:g} s")

    def list(self) -> list[str]:
        return sorted(self._wait(lambda: self.client.list_parameters()).result.names)

    def get(self, names: list[str]) -> dict[str, Any]:
        res = self._wait(lambda: self.client.get_parameters(names))
        return {n: Parameter.from_parameter_msg(_pmsg(n, v)).value for n, v in zip(names, res.values, strict=True)}

    def get_messages(self, names: list[str]) -> list[Any]:
        """The raw ParameterValue messages (type and value), as ``ros2 param get`` prints them."""
        return list(self._wait(lambda: self.client.get_parameters(names)).values)

    def set_many(self, values: dict[str, Any]) -> list[tuple[str, bool, str]]:
        res = self._wait(lambda: self.client.set_parameters([Parameter(n, value=v) for n, v in values.items()]))
        return [(n, bool(r.successful), str(r.reason)) for n, r in zip(values, res.results, strict=True)]

    def describe(self, names: list[str]) -> list[Any]:
        return list(self._wait(lambda: self.client.describe_parameters(names)).descriptors)

    def set(self, name: str, value: Any) -> tuple[bool, str]:
        res = self._wait(lambda: self.client.set_parameters([Parameter(name, value=value)]))
        r = res.results[0]
        return bool(r.successful), str(r.reason)

    def close(self) -> None:
        self.node.destroy_node()
        if self._own_context:
            rclpy.try_shutdown()


def _pmsg(name: str, value: Any) -> Any:
    from rcl_interfaces.msg import Parameter as ParameterMsg

    return ParameterMsg(name=name, value=value)


TYPE_NAMES = {1: "boolean", 2: "integer", 3: "double", 4: "string", 5: "byte array", 6: "boolean array",
              7: "integer array", 8: "double array", 9: "string array"}
GET_LABELS = {0: "Parameter not set.", 1: "Boolean value is:", 2: "Integer value is:", 3: "Double value is:",
              4: "String value is:", 5: "Byte values are:", 6: "Boolean values are:", 7: "Integer values are:",
              8: "Double values are:", 9: "String values are:"}
FIELDS = {1: "bool_value", 2: "integer_value", 3: "double_value", 4: "string_value", 5: "byte_array_value",
          6: "bool_array_value", 7: "integer_array_value", 8: "double_array_value", 9: "string_array_value"}


def format_get(value: Any) -> str:
    """``ros2 param get``'s line for one ParameterValue."""
    if value.type not in FIELDS:
        return GET_LABELS.get(value.type, f"Unknown parameter type '{value.type}'")
    v = getattr(value, FIELDS[value.type])
    return f"{GET_LABELS[value.type]} {list(v) if value.type >= 5 else v}"


def format_describe(d: Any) -> str:
    """``ros2 param describe``'s block for one ParameterDescriptor."""
    lines = [f"Parameter name: {d.name}", f"  Type: {TYPE_NAMES.get(d.type, 'not set')}"]
    if d.description:
        lines.append(f"  Description: {d.description}")
    lines.append("  Constraints:")
    if d.read_only:
        lines.append("    Read only: true")
    ranges = [*d.floating_point_range, *d.integer_range]
    if ranges:
        lines += [f"    Min value: {ranges[0].from_value}", f"    Max value: {ranges[0].to_value}"]
        if ranges[0].step:
            lines.append(f"    Step: {ranges[0].step}")
    if d.additional_constraints:
        lines.append(f"    Additional constraints: {d.additional_constraints}")
    return "\n".join(lines)
