"""Exact frequency-domain solution of a lumped spring-mass-dashpot chain (reference.md §2).

base -k1,c1- m1 -k2,c2- m2 ... -kn,cn- mn, force F on mn. Pure numpy, no MuJoCo: this is
the oracle the MuJoCo chain is tested against (the paper's printed closed forms are garbled).
"""

from __future__ import annotations

import numpy as np


def chain_matrices(masses, stiffness, damping) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Mass, stiffness and damping matrices (n x n) of the chain, stage 1 at the base."""
    m, k, c = (np.asarray(x, dtype=float) for x in (masses, stiffness, damping))

    def banded(v):
        A = np.diag(v + np.append(v[1:], 0.0))
        off = -v[1:]
        return A + np.diag(off, 1) + np.diag(off, -1)

    return np.diag(m), banded(k), banded(c)


def chain_response(masses, stiffness, damping, freqs_hz) -> dict[str, np.ndarray]:
    """Complex responses per newton on the last mass.

    Returns:
      'transmissibility': (n_freqs,) force into the base / F, i.e. (k1 + i w c1) X1.
      'displacement': (n_freqs x n) X_i / F (m/N).
      'acceleration': (n_freqs x n) -w^2 X_i / F (m/s^2 per N).
    """
    M, K, C = chain_matrices(masses, stiffness, damping)
    n = M.shape[0]
    f = np.zeros(n)
    f[-1] = 1.0
    w = 2 * np.pi * np.asarray(freqs_hz, dtype=float)
    X = np.array([np.linalg.solve(K - wi**2 * M + 1j * wi * C, f) for wi in w])
    k1, c1 = float(np.asarray(stiffness)[0]), float(np.asarray(damping)[0])
    return {
        "transmissibility": (k1 + 1j * w * c1) * X[:, 0],
        "displacement": X,
        "acceleration": -(w[:, None] ** 2) * X,
    }


def chain_natural_frequencies(masses, stiffness) -> np.ndarray:
    """Undamped natural frequencies (Hz), ascending."""
    M, K, _ = chain_matrices(masses, stiffness, np.zeros(len(masses)))
    lam = np.linalg.eigvals(np.linalg.solve(M, K)).real
    return np.sort(np.sqrt(lam)) / (2 * np.pi)
