"""Spinning and shutdown: one executor for one or several nodes, clean exit on SIGINT/SIGTERM."""

from __future__ import annotations

import os
import sys
import threading
from typing import Any

import rclpy
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.task import Future


def make_executor() -> Any:
    """EventsExecutor (measured fastest, spun with spin_once: its spin() hangs in the 7.1.6 wheel);
    HYDRAULIC_LOADING_EXECUTOR=single selects SingleThreadedExecutor."""
    if os.environ.get("HYDRAULIC_LOADING_EXECUTOR", "events") == "single":
        return SingleThreadedExecutor()
    from rclpy.experimental import EventsExecutor

    return EventsExecutor()


def spin(nodes: list[Any], finished: Future | None = None) -> int:
    """Spin until shutdown, a signal, or ``finished`` completes; returns an exit code (0 clean).

    spin_until_future_complete with a timeout lets the executor run many callbacks per Python call
    (spin_once dispatches one); the timeout keeps signals responsive (EventsExecutor.spin() hangs).
    """
    ex = make_executor()
    for n in nodes:
        ex.add_node(n)
    finished = finished or Future()
    code = 0
    try:
        while rclpy.ok() and not finished.done() and not STOP.is_set():
            ex.spin_until_future_complete(finished, timeout_sec=0.1)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    except Exception as exc:  # a node's callback raised: log it, exit non-zero
        print(f"{nodes[0].get_name() if nodes else 'node'}: fatal: {exc!r}", file=sys.stderr)
        code = 1
    finally:
        for n in nodes:
            try:
                ex.remove_node(n)
                n.destroy_node()  # a node may still settle how it ended here (the realtime controller's loop)
            except Exception:
                pass
            code = code or getattr(n, "exit_code", 0)
        rclpy.try_shutdown()
    return code


STOP = threading.Event()  # set by SIGINT / SIGTERM: the spin loop ends at the next 0.1 s


def _on_signal(signum: int, frame: Any) -> None:
    STOP.set()


def init(args: list[str] | None) -> list[str]:
    """rclpy.init with ``args`` (None: sys.argv); returns the non-ROS arguments.

    SIGINT / SIGTERM do not shut the context down under a running callback (rclpy's own handler does,
    and a timer that publishes then logs "[FATAL] publisher's context is invalid"): they set ``STOP``;
    the spin loop ends, the nodes (and their timers) are destroyed, and only then is the context shut down."""
    import signal

    from rclpy.signals import SignalHandlerOptions
    from rclpy.utilities import remove_ros_args

    argv = sys.argv if args is None else args
    rclpy.init(args=argv, signal_handler_options=SignalHandlerOptions.NO)
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, _on_signal)
    return remove_ros_args(argv)
