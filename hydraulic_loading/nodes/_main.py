"""Shared ``main`` of the node executables: init, build, spin, exit code."""

from __future__ import annotations

import sys
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.task import Future

from ..core.params import ParameterError
from ..ros.spin import init, spin


def run_nodes(name: str, factory: Callable[[], list[Any]], args: list[str] | None) -> int:
    """Build the nodes (a parameter error exits 2 with its reason) and spin until done."""
    from rclpy.exceptions import InvalidParameterTypeException, InvalidParameterValueException

    init(args)
    try:
        nodes = factory()
    except (InvalidParameterValueException, InvalidParameterTypeException) as exc:
        hint = " (a DOUBLE parameter needs a decimal point: 3.0, not 3)" if "Type" in type(exc).__name__ else ""
        print(f"{name}: invalid parameter: {exc}{hint}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except ParameterError as exc:
        print(f"{name}: invalid parameter: {exc}", file=sys.stderr)
        rclpy.try_shutdown()
        return 2
    except (KeyboardInterrupt, rclpy.executors.ExternalShutdownException):
        rclpy.try_shutdown()
        return 0
    finished = Future()
    for n in nodes:
        n.finished = finished
    return spin(nodes, finished)
