"""MJCF for a lumped chain: bodies on slide joints with joint springs and dampers."""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from satsim.modelgen.mjcf import fmt, new_mujoco, option, to_text
from satsim.modelgen.types import GeneratedModel, OutputSpec, SensorTerm, SpringForceTerm
from satsim.scenario.schema import Analysis, LumpedModel

_AXES = {"x": (1.0, 0.0, 0.0), "y": (0.0, 1.0, 0.0), "z": (0.0, 0.0, 1.0)}
_SPACING_M = 0.25  # drawing distance between successive masses (visual only)


def chain_mjcf(model: LumpedModel, analysis: Analysis, *, name: str) -> GeneratedModel:
    """Build the chain base -k1,c1- m1 -k2,c2- m2 ... with a drive force on the last mass.

    Each stage is a body on a slide joint along ``model.axis`` relative to the stage below, so
    the joint stiffness and damping are exactly the chain's springs and dashpots. Outputs:
    ``transmissibility`` (force into the fixed base per newton of drive) and
    ``accel_<stage>`` (acceleration of each mass along the axis, m/s^2 per N).
    """
    axis = np.array(_AXES[model.axis.value])
    comp = int(np.argmax(axis))
    root = new_mujoco(name)
    option(root, analysis)
    world = ET.SubElement(root, "worldbody")
    ET.SubElement(world, "light", pos="0 0 3", dir="0 0 -1")
    ET.SubElement(world, "geom", name="base", type="box", size="0.2 0.2 0.01",
                  pos=fmt(-0.5 * _SPACING_M * axis), rgba="0.5 0.5 0.5 1",
                  contype="0", conaffinity="0")
    parent = world
    for i, stage in enumerate(model.chain):
        body = ET.SubElement(parent, "body", name=stage.name,
                             pos=fmt(_SPACING_M * axis if i else np.zeros(3)))
        # Inertia is irrelevant on a slide joint but must be positive: a solid sphere.
        radius = 0.05 * (stage.mass / 8.0) ** (1.0 / 3.0)
        inertia = 0.4 * stage.mass * radius**2
        ET.SubElement(body, "inertial", pos="0 0 0", mass=fmt(stage.mass),
                      diaginertia=fmt([inertia] * 3))
        ET.SubElement(body, "joint", name=f"{stage.name}_slide", type="slide", axis=fmt(axis),
                      stiffness=fmt(stage.stiffness), damping=fmt(stage.damping), springref="0")
        ET.SubElement(body, "geom", type="sphere", size=fmt(radius), mass="0",
                      contype="0", conaffinity="0", rgba="0.2 0.4 0.8 1")
        ET.SubElement(body, "site", name=f"{stage.name}_site", size="0.01")
        parent = body

    base_joint = f"{model.chain[0].name}_slide"
    last = model.chain[-1].name
    actuators = ET.SubElement(root, "actuator")
    ET.SubElement(actuators, "general", name="drive", site=f"{last}_site",
                  gear=fmt(np.concatenate([axis, np.zeros(3)])), gainprm="1", biasprm="0 0 0")
    sensors = ET.SubElement(root, "sensor")
    ET.SubElement(sensors, "jointpos", name=f"{base_joint}_pos", joint=base_joint)
    ET.SubElement(sensors, "jointvel", name=f"{base_joint}_vel", joint=base_joint)
    for stage in model.chain:
        ET.SubElement(sensors, "accelerometer", name=f"{stage.name}_acc", site=f"{stage.name}_site")

    outputs = [OutputSpec(
        name="transmissibility", unit="N/N",
        terms=(SpringForceTerm("joint", base_joint),),
        description="force into the fixed base per newton of drive",
    )]
    outputs += [OutputSpec(
        name=f"accel_{s.name}", unit="m/s^2/N",
        terms=(SensorTerm(f"{s.name}_acc", comp),),
        description=f"acceleration of mass '{s.name}' along {model.axis.value}",
    ) for s in model.chain]
    return GeneratedModel(name=name, xml=to_text(root), inputs=("drive",),
                          outputs=tuple(outputs))
