"""Excitation stage: what drives a run-up. ``imbalance``: static and dynamic imbalance and the
harmonic disturbance table as loads on each wheel (and each wheel's starting angle);
``schedule``: the speed profile as angle, speed and acceleration against time."""
