"""hydraulic_loading.core.analysis."""
