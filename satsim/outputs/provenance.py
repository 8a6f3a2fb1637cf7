"""Provenance of a run: the versions and settings that every output records.

``versions`` is the common record (satsim, MuJoCo, NumPy, Python and any named packages);
``version_keys`` is how the summaries state it (run, run-up and study summaries);
``summary_header`` opens summary.json (``outputs.frf.summary``, ``outputs.runup.files``);
``simulation_settings`` is the logs' settings record (MCAP metadata ``simulation``, the Rerun
run info).
"""

from __future__ import annotations

import json
import platform
from importlib.metadata import PackageNotFoundError, version
from typing import Any

import mujoco
import numpy as np

import satsim

#: Beside satsim, mujoco, numpy and python: the other packages a summary's numbers depend on
#: (eigen solves and factorisations; the recording's format).
RESULT_PACKAGES = ("scipy", "rerun-sdk")


def versions(*packages: str) -> dict[str, str]:
    """satsim, mujoco, numpy and python versions, then each named distribution's version
    ("not installed" where it is not)."""
    out = {"satsim": satsim.__version__, "mujoco": mujoco.__version__,
           "numpy": np.__version__, "python": platform.python_version()}
    for pkg in packages:
        try:
            out[pkg] = version(pkg)
        except PackageNotFoundError:
            out[pkg] = "not installed"
    return out


def version_keys() -> dict[str, str]:
    """satsim_version and mujoco_version: how every summary (run, run-up, study) states them."""
    ver = versions()
    return {"satsim_version": ver["satsim"], "mujoco_version": ver["mujoco"]}


def summary_header(scenario, *, force_amplitude: bool = True) -> dict[str, Any]:
    """The keys that open summary.json: scenario, description, satsim_version,
    mujoco_version, versions (every package the numbers depend on: satsim, mujoco, numpy,
    scipy, python, and rerun-sdk for the recording), method, integrator, timestep_s,
    force_amplitude_n (with ``force_amplitude``; a run-up has none) and model_file."""
    a = scenario.analysis
    out: dict[str, Any] = {
        "scenario": scenario.name,
        "description": scenario.description,
        **version_keys(),
        "versions": versions(*RESULT_PACKAGES),
        "method": a.method,
        "integrator": a.integrator.value,
        "timestep_s": a.timestep_s,
    }
    if force_amplitude:
        out["force_amplitude_n"] = a.force_amplitude_n
    out["model_file"] = "model.xml"
    return out


def simulation_settings(scenario, model: mujoco.MjModel | None) -> dict[str, str]:
    """The simulation settings of a logged run, as text: ``model`` (the first case's
    compiled model, None without one) gives the timestep, integrator and gravity used."""
    a, log = scenario.analysis, scenario.outputs.log
    return {
        "method": a.method,
        "timestep_s": repr(float(model.opt.timestep if model else a.timestep_s)),
        "integrator": a.integrator.value,
        "mujoco_integrator": (mujoco.mjtIntegrator(model.opt.integrator).name if model else ""),
        "force_amplitude_n": repr(float(a.force_amplitude_n)),
        "frames_per_period": str(log.frames_per_period),
        "periods": repr(float(log.periods)),
        "gravity_m_s2": json.dumps(model.opt.gravity.tolist() if model else None),
    }
