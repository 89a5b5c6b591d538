"""Shared ROS glue: parameter descriptors from the params metadata, QoS, messages, spinning."""
