"""Analysis of bags: metrics (core.metrics), plots, reports, comparisons."""
