"""The realtime controller: the control stages in one fixed-rate loop reading and writing a hardware interface."""
