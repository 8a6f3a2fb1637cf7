"""Analysis stage: harmonic fits, FRF tables and summary figures from simulated signals."""
