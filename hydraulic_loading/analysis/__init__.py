"""Analysis of bags: metrics (core.analysis.metrics), plots, reports, comparisons."""
