"""hydraulic_loading.core.control."""
