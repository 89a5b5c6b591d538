"""Test session setup: local-only DDS discovery and a domain ID of this session's own."""

from __future__ import annotations

import os
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT))

# Network rule: DDS discovery never leaves this machine (set before anything imports rclpy).
os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
os.environ.setdefault("FASTRTPS_DEFAULT_PROFILES_FILE", str(ROOT / "config" / "fastdds_localhost.xml"))
# Concurrent test sessions get their own domain; node tests add offsets from here.
os.environ.setdefault("ROS_DOMAIN_ID", str(10 + os.getpid() % 40))
