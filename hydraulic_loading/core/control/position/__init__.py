"""hydraulic_loading.core.control.position."""
