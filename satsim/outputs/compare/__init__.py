"""The compare products: two runs overlaid (runs.py), a run against a measurement
(measured.py), the FRF curves both read (curves.py)."""
