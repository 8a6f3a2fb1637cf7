"""Simulation stage: compiled plant, linearisation, and time-domain sine dwells."""
