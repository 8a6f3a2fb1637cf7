"""A run-up's settings as both its summary.json and its log.mcap record them (``run_up``).

Kept apart from ``files`` (which loads the run-up pipeline) so that ``satsim.outputs.logs.runup``
can build its metadata record from the same values without importing it.
"""

from __future__ import annotations

from typing import Any

import numpy as np


def runup_settings(result) -> dict[str, Any]:
    """A RunUpResult's profile, orders, imbalance method, motor reaction, windows, phases."""
    sc = result.scenario
    a = sc.analysis
    return {
        "profile": a.run_up.profile.model_dump(),
        "orders": [float(h) for h in result.track.orders],
        "imbalance_method": sc.excitation.imbalance.method.value,
        "motor_reaction": a.run_up.motor_reaction,
        "windows": len(result.track.time_s),
        "wheel_phases_deg": np.degrees(result.phases_rad).tolist(),
        "dynamic_phase_deg": np.degrees(result.dynamic_phases_rad).tolist(),
    }
