"""The paper's lumped models (Kong et al. 2023, reference.md §1-2) as chains, for overlays.

These are the paper's equivalent single-, two- and three-stage models, with its numbers;
they are references to compare shapes with (Figs. 3 and 12), not exact solutions of satsim's
multi-DOF models.
"""

from __future__ import annotations

import numpy as np

from satsim.theory.chain import chain_response

WHEEL_MASS = 8.0  # kg
K_ISO = {"x": 56_321.0, "y": 56_321.0, "z": 152_527.0}  # N/m, equivalent isolator stage
C_ISO = 600.0  # N s/m
PLATE_MODAL_MASS = 31.7  # kg, edge-restrained fundamental modal mass
K_PLATE = 3_378_239.0  # N/m = (2 pi 51.956)^2 * 31.7
C_PLATE = 10.0  # N s/m
PLATE_MASS = 50.0  # kg


def lumped_chain(axis: str, support: str, *, boundary_k: float = 0.0,
                 boundary_c: float = 0.0) -> tuple[list[float], list[float], list[float], str]:
    """(masses, stiffnesses, dampings, label) of the paper's chain for a drive along ``axis``.

    support: "ground" (1-stage), "restrained" (Y: 2-stage; X, Z: the plate is rigid in-plane,
    1-stage), "elastic" (Y: 3-stage with boundary mass 50 - 31.7 kg; X, Z: 2-mass chain with
    the whole plate on the lateral boundary).
    """
    iso = (WHEEL_MASS, K_ISO[axis], C_ISO)
    if support == "ground" or (support == "restrained" and axis != "y"):
        stages, label = [iso], "lumped 1-stage (paper)"
    elif support == "restrained":
        stages, label = [(PLATE_MODAL_MASS, K_PLATE, C_PLATE), iso], "lumped 2-stage (paper)"
    elif support == "elastic" and axis == "y":
        stages = [(PLATE_MASS - PLATE_MODAL_MASS, boundary_k, boundary_c),
                  (PLATE_MODAL_MASS, K_PLATE, C_PLATE), iso]
        label = "lumped 3-stage (paper)"
    elif support == "elastic":
        stages, label = [(PLATE_MASS, boundary_k, boundary_c), iso], "lumped 3-stage, in-plane (paper)"
    else:
        raise ValueError(f"unknown support {support!r}")
    m, k, c = (list(v) for v in zip(*stages))
    return m, k, c, label


def lumped_transmissibility(axis: str, support: str, freqs_hz: np.ndarray, **boundary
                            ) -> tuple[np.ndarray, str]:
    """Complex transmissibility of the paper's chain and its label."""
    m, k, c, label = lumped_chain(axis, support, **boundary)
    return chain_response(m, k, c, freqs_hz)["transmissibility"], label
