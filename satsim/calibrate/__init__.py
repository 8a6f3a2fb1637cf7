"""``satsim calibrate``: fit scenario values to a measured FRF through the linearised model."""

from satsim.calibrate.run import calibrate

__all__ = ["calibrate"]
