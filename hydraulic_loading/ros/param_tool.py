"""`hydraulic-loading param list|get|set|describe NODE [NAME [VALUE]]`: the ros2 param services, here.

Uses the same services as `ros2 param` (rcl_interfaces list/get/set/describe_parameters), so it
works against a real Jazzy install as well.
"""

from __future__ import annotations

from typing import Any

import rclpy
from rclpy.parameter import Parameter
from rclpy.parameter_client import AsyncParameterClient

from ..ros.node import NAMESPACE


class ParamToolError(RuntimeError):
    """The node did not answer, or the request failed; the message says which."""


def full_name(node: str) -> str:
    return node if node.startswith("/") else f"/{NAMESPACE}/{node}"


def parse_value(text: str) -> Any:
    """A command-line value with ROS typing: 3 -> int, 3.0 -> float, true -> bool, [1.0, 2.0] -> list."""
    import yaml

    try:
        return yaml.safe_load(text)
    except yaml.YAMLError:
        return text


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

    def _wait(self, fut: Any) -> Any:
        rclpy.spin_until_future_complete(self.node, fut, timeout_sec=self.timeout)
        if not fut.done() or fut.result() is None:
            raise ParamToolError(f"no answer from {self.target}")
        return fut.result()

    def list(self) -> list[str]:
        return sorted(self._wait(self.client.list_parameters()).result.names)

    def get(self, names: list[str]) -> dict[str, Any]:
        res = self._wait(self.client.get_parameters(names))
        return {n: Parameter.from_parameter_msg(_pmsg(n, v)).value for n, v in zip(names, res.values, strict=True)}

    def describe(self, names: list[str]) -> list[Any]:
        return list(self._wait(self.client.describe_parameters(names)).descriptors)

    def set(self, name: str, value: Any) -> tuple[bool, str]:
        res = self._wait(self.client.set_parameters([Parameter(name, value=value)]))
        r = res.results[0]
        return bool(r.successful), str(r.reason)

    def close(self) -> None:
        self.node.destroy_node()
        if self._own_context:
            rclpy.try_shutdown()


def _pmsg(name: str, value: Any) -> Any:
    from rcl_interfaces.msg import Parameter as ParameterMsg

    return ParameterMsg(name=name, value=value)
