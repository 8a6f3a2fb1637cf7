"""MJCF for the plate-isolator system: the flywheel's hexapod standing on a flex plate.

The plate comes from ``satsim.modelgen.plate`` (restrained = clamped edges, or elastic
edges); each leg's base is a site on the plate vertex body nearest its base point, so the
six legs load six vertices around the mounting point. Force into the ground: for elastic
edges the edge spring-dashpot forces; for restrained edges (pinned vertices carry no
sensor), Newton's law for everything that moves (drive - dP/dt).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET

import numpy as np

from satsim.errors import ScenarioError
from satsim.modelgen import plate as plate_gen
from satsim.modelgen.isolator import AXES, Parts, add_isolator, isolator_geometry
from satsim.modelgen.mjcf import fmt, to_text
from satsim.modelgen.types import (
    GeneratedModel,
    GroundReactionTerm,
    OutputSpec,
    Report,
    SensorTerm,
    SpringForceTerm,
)
from satsim.scenario.schema import Analysis, Boundary, IsolatorModel, PlateModel


def _section(root: ET.Element, tag: str) -> ET.Element:
    found = root.find(tag)
    return found if found is not None else ET.SubElement(root, tag)


def plate_isolator_mjcf(model: IsolatorModel, analysis: Analysis, *, name: str) -> GeneratedModel:
    """Isolator at ``model.position`` (default: plate centre) on ``model.plate``."""
    plate = model.plate
    a, b = plate.size
    pos = (a / 2, b / 2) if model.position is None else tuple(model.position)
    geo = isolator_geometry(model.isolator, model.flywheel)
    reach = float(np.max(np.linalg.norm(geo.base[:, [0, 2]], axis=1)))
    if not (reach <= pos[0] <= a - reach and reach <= pos[1] <= b - reach):
        raise ScenarioError(
            f"model.position: {list(pos)} puts the isolator's base (radius {reach:g} m) off "
            f"the plate [0, {a:g}] x [0, {b:g}]; allowed: x in [{reach:g}, {a - reach:g}], "
            f"z in [{reach:g}, {b - reach:g}]")
    plate_model = PlateModel(kind="plate", plate=plate, drive_point=list(pos))
    d = plate_gen.design(plate_model, analysis)
    base = plate_gen.plate_mjcf(plate_model, analysis, name=name)
    root = ET.fromstring(base.xml)
    parts = Parts(root, root.find("worldbody"), _section(root, "tendon"),
                  _section(root, "actuator"), _section(root, "sensor"))
    bodies = {b.get("name"): b for b in parts.worldbody.iter("body")}
    mesh = d.mesh
    used: set[int] = set()

    def base_site(i: int, point: np.ndarray) -> str:
        # Nearest moving vertex not yet loaded by another leg, if one is within a cell;
        # otherwise legs share a vertex (coarse mesh).
        dist = np.linalg.norm(mesh.vertices - point[[0, 2]], axis=1)
        dist[mesh.pinned] = np.inf
        order = np.argsort(dist)
        v = next((int(j) for j in order if int(j) not in used and dist[j] <= mesh.cell[0]),
                 int(order[0]))
        used.add(v)
        x, z = mesh.vertices[v]
        body = bodies[plate_gen.vertex_body(v)]
        ET.SubElement(body, "site", name=f"leg{i}_base", pos=fmt(point - np.array([x, 0.0, z])),
                      size="0.006")
        return f"leg{i}_base"

    add_isolator(parts, model.isolator, model.flywheel,
                 origin=np.array([pos[0], 0.0, pos[1]]), base_site=base_site)
    outputs = list(base.outputs)
    if plate.boundary is Boundary.ELASTIC:
        for c, axis in enumerate(AXES):
            terms = tuple(SpringForceTerm("tendon", plate_gen.spring_tendon(v, ax))
                          for (v, ax) in sorted(d.springs) if ax == axis)
            outputs.append(OutputSpec(f"reaction_{axis}", "N/N", terms,
                                      f"force into the ground through the edge springs, {axis}"))
    elif plate.boundary in (Boundary.CLAMPED, Boundary.SIMPLY_SUPPORTED):
        outputs += [OutputSpec(f"reaction_{axis}", "N/N", (GroundReactionTerm(c),),
                               f"force into the ground at the supports (momentum balance), {axis}")
                    for c, axis in enumerate(AXES)]
    else:
        raise ScenarioError(f"model.plate.boundary: {plate.boundary.value!r} leaves the "
                            "plate-isolator unsupported; allowed: clamped, simply_supported, "
                            "elastic")
    outputs += [OutputSpec(f"accel_wheel_{a_}", "m/s^2/N", (SensorTerm("wheel_acc", c),),
                           f"acceleration at the wheel's mass centre, {a_}")
                for c, a_ in enumerate(AXES)]
    reports = [Report(f"transmissibility_{a_}", f"drive_{a_}",
                      tuple(f"reaction_{b_}" for b_ in [a_] + [x for x in AXES if x != a_]),
                      "N/N", f"|total force into the ground| per N of drive along {a_}")
               for a_ in AXES]
    reports.append(Report("accel_center_y", "drive_y", ("accel_center",), "m/s^2/N",
                          "plate-normal acceleration at the plate centre, drive along y"))
    return GeneratedModel(name=name, xml=to_text(root), inputs=("drive_x", "drive_y", "drive_z"),
                          outputs=tuple(outputs), reports=tuple(reports), notes=base.notes)
