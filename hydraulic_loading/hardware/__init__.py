"""Hardware interfaces: how the controller reads its sensors and writes its valve (ros2_control's SystemInterface)."""

from .interface import HardwareError, HardwareSample, SystemInterface
from .registry import ENTRY_POINT_GROUP, available, load

__all__ = ["ENTRY_POINT_GROUP", "HardwareError", "HardwareSample", "SystemInterface", "available", "load"]
