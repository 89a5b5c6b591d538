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
