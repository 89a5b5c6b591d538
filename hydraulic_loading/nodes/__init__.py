"""The rig's ROS 2 nodes: thin shells that translate messages and parameters to core calls."""
