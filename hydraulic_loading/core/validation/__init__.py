"""hydraulic_loading.core.validation."""
