"""The run-up product: runup.csv and summary.json (files), the order, waterfall and
Campbell plots (plots), the settings both summary.json and log.mcap record (settings)."""
