"""hydraulic_loading: a servo-hydraulic structural / fatigue loading rig with compliance control."""

__version__ = "0.1.0"
