"""satsim: MuJoCo time-domain simulator of satellite micro-vibration."""

__version__ = "0.1.0"
