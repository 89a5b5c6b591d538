"""A hardware driver publishing with SensorDataQoS (best effort) connects to the controller nodes in realtime
pacing; lockstep keeps reliable subscriptions (every sample counts), which such a driver cannot match."""

from __future__ import annotations

import time

import pytest
import rclpy
from rclpy.qos import qos_profile_sensor_data
from sensor_msgs.msg import JointState


@pytest.mark.parametrize("pacing, matched", [("realtime", True), ("lockstep", False)])
def test_a_best_effort_driver_matches_only_realtime_subscriptions(domain, pacing, matched):
    rclpy.init(args=["--ros-args", "-p", f"pacing:={pacing}"])
    try:
        from hydraulic_loading.nodes.position_controller import PositionControllerNode

        ctrl = PositionControllerNode()
        driver = rclpy.create_node("driver", namespace="rig")
        pub = driver.create_publisher(JointState, "joint_states", qos_profile_sensor_data)
        deadline = time.monotonic() + 3.0
        while pub.get_subscription_count() == 0 and time.monotonic() < deadline:
            time.sleep(0.05)
        # the reliable subscription is discovered but never matched: wait the same time either way
        assert (pub.get_subscription_count() > 0) == matched
        ctrl.destroy_node()
        driver.destroy_node()
    finally:
        rclpy.try_shutdown()
