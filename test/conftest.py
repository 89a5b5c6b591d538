"""Test session setup: local-only DDS discovery and ROS domain IDs of this session's own."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# Network rule: DDS discovery never leaves this machine (set before anything imports rclpy).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(ROOT / "config" / "fastdds_localhost.xml"))

from hydraulic_loading.runs.launch import reserved_domain  # noqa: E402

# this session's own domain (a lock file per ID, shared with `hydraulic-loading run`)
_session_domain = reserved_domain()
os.environ["ROS_DOMAIN_ID"] = str(_session_domain.__enter__())


@pytest.fixture
def domain():
    """A ROS_DOMAIN_ID reserved for one test (its child processes and its in-process clients)."""
    with reserved_domain() as dom:
        old = os.environ.get("ROS_DOMAIN_ID")
        os.environ["ROS_DOMAIN_ID"] = str(dom)
        try:
            yield dom
        finally:
            os.environ["ROS_DOMAIN_ID"] = old or ""


# Markers (setup.cfg registers them): `ros` starts ROS nodes or processes, `slow` is a long study or a run
# beside a CPU hog, `unit` is the rest: `make check` runs the unit tests alone, `make test` everything.
ROS_DIRS = {"ros", "nodes", "runs", "bags"}
NOT_ROS = {"test_bench_pacing.py", "test_sync.py"}  # pure modules that live beside the nodes


def pytest_collection_modifyitems(config: pytest.Config, items: list[pytest.Item]) -> None:
    for item in items:
        rel = Path(str(item.fspath)).resolve().relative_to(ROOT / "test")
        if (rel.parts[0] in ROS_DIRS and rel.name not in NOT_ROS) or "domain" in getattr(item, "fixturenames", ()):
            item.add_marker(pytest.mark.ros)
        if item.get_closest_marker("ros") is None and item.get_closest_marker("slow") is None:
            item.add_marker(pytest.mark.unit)
