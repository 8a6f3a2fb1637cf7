"""Output stage: run folders, FRF tables, summaries and plots."""
