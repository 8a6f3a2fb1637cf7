"""Whirl sense of a rotor's modes: forward (+1), backward (-1) or none (0), from the
housing's tilt about the spin axis (for Campbell diagrams of MuJoCo's model and of the
analytic spinning platform alike: a labelling convention, not physics)."""

from __future__ import annotations

import numpy as np


def whirl_sense(rotation: np.ndarray, spin_axis: np.ndarray, tol: float = 1e-3) -> np.ndarray:
    """Sense of each mode's tilt whirl about the spin axis (+1 forward, -1 backward, 0 none).

    rotation: (3 x n) complex rotation amplitudes of modes e^{st}, Im s > 0. In the plane
    (e1, e2 = a x e1) normal to a, the tilt is Re(v e^{i w t}); a forward circle is
    v = (1, -i), so -Im(conj(v1) v2) / ((|v1|^2 + |v2|^2) / 2) is +1 forward, -1 backward.
    ``tol``: below this (relative to the whole rotation) a mode is counted as not whirling.
    """
    a = np.asarray(spin_axis, float) / np.linalg.norm(spin_axis)
    e1 = np.cross(a, [1.0, 0, 0]) if abs(a[0]) < 0.9 else np.cross(a, [0, 1.0, 0])
    e1 /= np.linalg.norm(e1)
    e2 = np.cross(a, e1)
    v1 = e1 @ rotation
    v2 = e2 @ rotation
    circ = -np.imag(np.conj(v1) * v2)
    size = np.abs(v1) ** 2 + np.abs(v2) ** 2 + np.abs(a @ rotation) ** 2
    with np.errstate(invalid="ignore", divide="ignore"):
        rel = np.where(size > 0, 2 * circ / np.where(size > 0, size, 1), 0.0)
    return np.where(np.abs(rel) > tol, np.sign(rel), 0.0).astype(int)


#: A mode counts as whirling only if at least this share of its kinetic energy is tilt of
#: the spin axis (else its tiny rotation is round-off, e.g. a pure translation).
MIN_TILT_SHARE = 1e-3


def mode_whirl(V: np.ndarray, M: np.ndarray, rot: np.ndarray | slice,
               spin_axis: np.ndarray) -> np.ndarray:
    """Whirl sense (+1, -1, 0) of modes V (n_dof x n) of a system with mass matrix M, whose
    DOFs ``rot`` are the housing's small rotation (3): 0 unless the tilt normal to the spin axis
    holds at least MIN_TILT_SHARE of the mode's kinetic energy v^H M v."""
    a = np.asarray(spin_axis, float) / np.linalg.norm(spin_axis)
    R = np.asarray(V[rot])
    tilt = np.zeros_like(V)
    tilt[rot] = R - np.outer(a, a @ R)
    num = np.real(np.einsum("in,ij,jn->n", tilt.conj(), M, tilt))
    den = np.real(np.einsum("in,ij,jn->n", V.conj(), M, V))
    sense = whirl_sense(R, a)
    return np.where(num >= MIN_TILT_SHARE * den, sense, 0)
