"""hydraulic_loading.core.bench."""
