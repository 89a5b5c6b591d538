"""Spinning and shutdown: one executor for one or several nodes, clean exit on SIGINT/SIGTERM."""

from __future__ import annotations

import os
import sys
from collections.abc import Callable
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor


def make_executor() -> Any:
    """EventsExecutor (measured fastest, spun with spin_once: its spin() hangs in the 7.1.6 wheel);
    HYDRAULIC_LOADING_EXECUTOR=single selects SingleThreadedExecutor."""
    if os.environ.get("HYDRAULIC_LOADING_EXECUTOR", "events") == "single":
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor

    return EventsExecutor()


def spin(nodes: list[Any], done: Callable[[], bool] = lambda: False) -> int:
    """Spin until shutdown, a signal, or ``done()``; returns an exit code (0 clean)."""
    ex = make_executor()
    for n in nodes:
        ex.add_node(n)
    code = 0
    try:
        while rclpy.ok() and not done():
            ex.spin_once(timeout_sec=0.05)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:  # a node's callback raised: log it, exit non-zero
        print(f"{nodes[0].get_name() if nodes else 'node'}: fatal: {exc!r}", file=sys.stderr)
        code = 1
    finally:
        for n in nodes:
            exit_code = getattr(n, "exit_code", 0)
            code = code or exit_code
            try:
                ex.remove_node(n)
                n.destroy_node()
            except Exception:
                pass
        rclpy.try_shutdown()
    return code


def init(args: list[str] | None) -> list[str]:
    """rclpy.init with ``args`` (None: sys.argv); returns the non-ROS arguments."""
    from rclpy.utilities import remove_ros_args

    argv = sys.argv if args is None else args
    rclpy.init(args=argv)
    return remove_ros_args(argv)
