"""hydraulic_loading.core.control.force."""
