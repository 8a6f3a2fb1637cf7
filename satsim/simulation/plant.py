"""Compile a generated model and resolve its inputs and outputs against the MjModel."""

from __future__ import annotations

from dataclasses import dataclass

import mujoco
import numpy as np

from satsim.modelgen.types import GeneratedModel, SensorTerm, SpringForceTerm


@dataclass(frozen=True)
class Plant:
    """A compiled model with linear output maps.

    Attributes:
      model: the compiled MjModel.
      actuator_ids: (n_inputs,) actuator index of each drive input.
      output_names, output_units: (n_outputs,) names and FRF units.
      weights: (n_outputs x nsensordata) y = weights @ sensordata + offsets.
      offsets: (n_outputs,) constant part (spring reference terms).
    """

    source: GeneratedModel
    model: mujoco.MjModel
    actuator_ids: np.ndarray
    output_names: tuple[str, ...]
    output_units: tuple[str, ...]
    weights: np.ndarray
    offsets: np.ndarray

    def outputs_from_sensors(self, sensordata: np.ndarray) -> np.ndarray:
        """(... x nsensordata) sensor readings -> (... x n_outputs) outputs."""
        return sensordata @ self.weights.T + self.offsets


def _sensor_slice(model: mujoco.MjModel, name: str) -> tuple[int, int]:
    sensor = model.sensor(name)
    return int(sensor.adr[0]), int(sensor.dim[0])


def _spring_terms(model: mujoco.MjModel, term: SpringForceTerm) -> tuple[list[SensorTerm], float]:
    """Expand a spring-dashpot force into pos/vel sensor terms plus a constant."""
    if term.element_type == "joint":
        joint = model.joint(term.element)
        k = float(joint.stiffness[0])
        c = float(model.dof_damping[joint.dofadr[0]])
        ref = float(model.qpos_spring[joint.qposadr[0]])
    elif term.element_type == "tendon":
        tendon = model.tendon(term.element)
        k = float(tendon.stiffness[0])
        c = float(tendon.damping[0])
        lo, hi = tendon.lengthspring
        if lo != hi:
            raise ValueError(f"tendon {term.element!r} has a dead band; satsim needs one length")
        ref = float(lo)
    else:
        raise ValueError(f"unknown element type {term.element_type!r}")
    w = term.weight
    terms = [SensorTerm(f"{term.element}_pos", 0, w * k), SensorTerm(f"{term.element}_vel", 0, w * c)]
    return terms, -w * k * ref


def compile_plant(generated: GeneratedModel) -> Plant:
    """Compile the MJCF and build the output weight matrix from the compiled model."""
    model = mujoco.MjModel.from_xml_string(generated.xml)
    actuator_ids = np.array([model.actuator(n).id for n in generated.inputs], dtype=int)
    weights = np.zeros((len(generated.outputs), model.nsensordata))
    offsets = np.zeros(len(generated.outputs))
    for row, spec in enumerate(generated.outputs):
        for term in spec.terms:
            expanded = [term]
            if isinstance(term, SpringForceTerm):
                expanded, const = _spring_terms(model, term)
                offsets[row] += const
            for t in expanded:
                adr, dim = _sensor_slice(model, t.sensor)
                if not 0 <= t.component < dim:
                    raise ValueError(f"sensor {t.sensor!r} has {dim} components, not {t.component}")
                weights[row, adr + t.component] += t.weight
    return Plant(
        source=generated,
        model=model,
        actuator_ids=actuator_ids,
        output_names=tuple(o.name for o in generated.outputs),
        output_units=tuple(o.unit for o in generated.outputs),
        weights=weights,
        offsets=offsets,
    )
