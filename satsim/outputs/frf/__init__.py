"""The FRF product: frf.csv (tables), summary.json (summary), frf.png (plots) and the
universal files frf.uff, frf_nodes.csv, frf_channels.csv (uff)."""
