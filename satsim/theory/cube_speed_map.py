"""Speed-map reference of the cube: the FE cube (``cube_fe``) with its wheels spinning.

Every wheel runs at the same speed Omega; each wheel's static and dynamic imbalance
(``cube_fe.imbalance_loads``: U_s Omega^2, U_d Omega^2, order 1) drives the FE cube linearised
about the spinning rotors (M, C + Omega sum_u G_u, K). Per speed, wheel and imbalance: the
complex steady response of each quantity's components. Nothing here comes from MuJoCo or
satsim's model generation: geometry from ``wheel_unit`` (documented), shells from
``shell_fe``, the phase combinations by brute force over the phase circle.

Quantities (SI): ``accel_top``, ``accel_side`` (m/s^2, x, y, z at the top and +x side plate
centres), ``accel_payload`` (m/s^2 at the payload's mass centre), ``los_payload`` (rad, its
rotation about x and z: the line of sight of a +y boresight).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
import scipy.optimize
import scipy.sparse as sp

from satsim.theory import cube_fe, fe_solve

#: Rad/s per rpm.
RAD_S_PER_RPM = 2 * np.pi / 60.0
#: Points on the phase circle of the brute-force maximum over a relative phase (0.1 deg: the
#: maximum of a sinusoid in the phase is then found within cos(0.05 deg) ~ 4e-7).
PHASE_POINTS = 3600
#: Modes in the reduced basis: up to this multiple of the highest excitation frequency.
CUTOFF_FACTOR = 3.0


@dataclass(frozen=True)
class Quantity:
    """One quantity: rows of the system's output maps; ``accel`` = displacement x -w^2."""

    rows: tuple[int, ...]
    payload: bool
    accel: bool
    unit: str


QUANTITIES = {
    "accel_top": Quantity((0, 1, 2), False, True, "m/s^2"),
    "accel_side": Quantity((3, 4, 5), False, True, "m/s^2"),
    "accel_payload": Quantity((0, 1, 2), True, True, "m/s^2"),
    "los_payload": Quantity((3, 5), True, False, "rad"),
}


@dataclass(frozen=True)
class SpeedMapReference:
    """Per-wheel responses over the speeds.

    Attributes:
      speeds_rpm: (k,) every wheel's speed.
      static, dynamic: {quantity: (k, n_wheels, n_components) complex} the response to each
        wheel's static (``static_kg_m``) and dynamic (``dynamic_kg_m2``) imbalance alone,
        every wheel at angle 0 and relative phase 0 (``cube_fe.imbalance_loads``).
      units: {quantity: unit}.
    """

    speeds_rpm: np.ndarray
    static: dict[str, np.ndarray]
    dynamic: dict[str, np.ndarray]
    units: dict[str, str]

    def worst_any_phase(self, name: str) -> np.ndarray:
        """(k,) sum over wheels of max over the relative phase d of |F + e^{id} D| (the
        resultant over components): no wheel angles or relative phases give more."""
        return worst_any_phase(self.static[name], self.dynamic[name])

    def worst(self, name: str, delta_rad: np.ndarray) -> np.ndarray:
        """(k,) sum over wheels of |F + e^{i delta_w} D|: the wheels' own relative phases,
        their angles unknown."""
        return np.linalg.norm(self._each(name, delta_rad), axis=-1).sum(axis=1)

    def coherent(self, name: str, theta_rad: np.ndarray, delta_rad: np.ndarray) -> np.ndarray:
        """(k,) |sum_w e^{i theta_w} (F + e^{i delta_w} D)|: the wheels at their angles."""
        turn = np.exp(1j * np.asarray(theta_rad, float))[None, :, None]
        return np.linalg.norm(np.sum(turn * self._each(name, delta_rad), axis=1), axis=-1)

    def _each(self, name: str, delta_rad: np.ndarray) -> np.ndarray:
        turn = np.exp(1j * np.asarray(delta_rad, float))[None, :, None]
        return self.static[name] + turn * self.dynamic[name]


def worst_any_phase(static: np.ndarray, dynamic: np.ndarray) -> np.ndarray:
    """(k,) sum over wheels of max_d sqrt(sum_c |F_c + e^{id} D_c|^2), d on PHASE_POINTS
    points of the circle; static, dynamic (k, n_wheels, n_components)."""
    best = np.zeros(static.shape[:2])
    for d in 2 * np.pi * np.arange(PHASE_POINTS) / PHASE_POINTS:
        best = np.maximum(best, np.linalg.norm(static + np.exp(1j * d) * dynamic, axis=-1))
    return best.sum(axis=1)


def _output_map(system: cube_fe.CubeSystem, q: Quantity) -> sp.csr_matrix:
    if q.payload and system.payload_outputs is None:
        raise ValueError("the cube has no payload")
    out = system.payload_outputs if q.payload else system.outputs
    return sp.csr_matrix(out)[list(q.rows)]


def basis(spec: cube_fe.CubeSpec, system: cube_fe.CubeSystem, max_hz: float,
          cutoff_factor: float = CUTOFF_FACTOR) -> np.ndarray:
    """Ritz basis for the spinning cube's imbalance responses up to ``max_hz``: modes at rest
    to cutoff_factor * max_hz, the static residuals of every imbalance load (real and
    imaginary parts) and the damping and gyroscopic residuals (``fe_solve.ritz_basis``)."""
    loads = cube_fe.imbalance_loads(spec, system).reshape(-1, system.stiffness.shape[0]).T
    cutoff = cutoff_factor * max_hz
    q, _ = fe_solve.ritz_basis(system.stiffness, system.mass, system.damping,
                               np.column_stack([loads.real, loads.imag]), cutoff,
                               cube_fe.expected_mode_count(spec, cutoff),
                               couplings=(system.gyroscopic_common,))
    return q


class SpinningCube:
    """The FE cube with every wheel spinning at one speed, ready to solve at any speed.

    Args:
      spec: the cube (with wheel units; a payload for the payload's quantities).
      max_rpm: the highest speed to be solved (sets the reduced basis).
      static_kg_m, dynamic_kg_m2: every wheel's U_s and U_d.
      method: 'reduced' (Galerkin projection on :func:`basis`) or 'direct' (one sparse LU of
        the full system per speed).
    """

    def __init__(self, spec: cube_fe.CubeSpec, max_rpm: float, static_kg_m: float,
                 dynamic_kg_m2: float, method: str = "reduced",
                 system: cube_fe.CubeSystem | None = None):
        if not spec.wheels:
            raise ValueError("the cube has no wheel units")
        if method not in ("reduced", "direct"):
            raise ValueError(f"method must be 'reduced' or 'direct', not {method!r}")
        system = cube_fe.build_system(spec) if system is None else system
        self.method, self.scale = method, (static_kg_m, dynamic_kg_m2)
        self.names = tuple(n for n, q in QUANTITIES.items()
                           if not q.payload or system.payload_outputs is not None)
        n = system.stiffness.shape[0]
        loads = cube_fe.imbalance_loads(spec, system)  # (w, 2, n)
        self.n_wheels = loads.shape[0]
        f = loads.reshape(-1, n).T  # (n, 2 w): wheel-major, static then dynamic
        outs = {q: _output_map(system, QUANTITIES[q]) for q in self.names}
        mats = (system.stiffness, system.mass, system.damping, system.gyroscopic_common)
        if method == "reduced":
            v = basis(spec, system, max_rpm * RAD_S_PER_RPM / (2 * np.pi))
            mats = tuple(v.T @ (a @ v) for a in mats)
            f = v.T @ f
            outs = {q: o @ v for q, o in outs.items()}
        self.mats, self.loads, self.outputs = mats, f, outs

    @fe_solve.one_blas_thread
    def responses(self, speeds_rpm: np.ndarray) -> SpeedMapReference:
        """Each wheel's static and dynamic imbalance responses at every speed (rpm, > 0)."""
        rpm = np.atleast_1d(np.asarray(speeds_rpm, float))
        K, M, C, G = self.mats
        result = {q: np.empty((len(rpm), self.n_wheels, 2, len(QUANTITIES[q].rows)), complex)
                  for q in self.names}
        for i, r in enumerate(rpm):
            w = r * RAD_S_PER_RPM
            a = K - w**2 * M + 1j * w * (C + w * G)
            if self.method == "reduced":
                x = scipy.linalg.solve(a, self.loads, check_finite=False)
            else:
                x = fe_solve.factor(sp.csc_matrix(a), symmetric=False).solve(self.loads)
            x = x * w**2  # loads U Omega^2
            for q in self.names:
                y = np.asarray(self.outputs[q] @ x)  # (components, 2 w)
                if QUANTITIES[q].accel:
                    y = -(w**2) * y
                result[q][i] = y.T.reshape(self.n_wheels, 2, -1)
        us, ud = self.scale
        return SpeedMapReference(rpm, {q: us * v[:, :, 0] for q, v in result.items()},
                                 {q: ud * v[:, :, 1] for q, v in result.items()},
                                 {q: QUANTITIES[q].unit for q in self.names})


#: A peak's speed is refined to this (rpm) by a bounded scalar search between its grid
#: neighbours.
PEAK_XATOL_RPM = 1e-3


def peak(cube: SpinningCube, rpm: np.ndarray, values: np.ndarray, value_at
         ) -> tuple[float, float]:
    """(speed rpm, value) of the largest value over speed, refined between the grid
    neighbours of the grid's largest ``values`` (over ``rpm``); ``value_at(reference)`` gives
    the combination (k,) from a SpeedMapReference."""
    k = int(np.argmax(values))
    if k in (0, len(rpm) - 1):
        return float(rpm[k]), float(values[k])
    res = scipy.optimize.minimize_scalar(
        lambda r: -float(value_at(cube.responses([r]))[0]), bounds=(rpm[k - 1], rpm[k + 1]),
        method="bounded", options={"xatol": PEAK_XATOL_RPM})
    if -res.fun < values[k]:
        return float(rpm[k]), float(values[k])
    return float(res.x), float(-res.fun)
