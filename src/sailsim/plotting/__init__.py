"""Publication-quality figures (matplotlib, Agg backend). One module per analysis."""
