"""Simulation stage: compiled plant, linearisation (at rest and about spinning wheels), the
frequency-domain FRF, and time stepping (sine dwell, multisine, run-up) on one chunked
rollout loop, with the estimators the time-domain methods measure with (harmonic,
transient)."""
