"""Small helpers for writing MJCF with ElementTree."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Iterable

from satsim.scenario.schema import Analysis


def fmt(values: float | Iterable[float]) -> str:
    """Numbers as MJCF attribute text, full precision (repr round-trips doubles)."""
    if isinstance(values, (int, float)):
        return repr(float(values))
    return " ".join(repr(float(v)) for v in values)


def new_mujoco(name: str) -> ET.Element:
    """Root <mujoco> element with the compiler settings every satsim model uses."""
    root = ET.Element("mujoco", model=name)
    ET.SubElement(root, "compiler", angle="radian", autolimits="true")
    return root


def option(root: ET.Element, analysis: Analysis) -> ET.Element:
    """<option> for a micro-vibration run: no gravity (orbit), no contacts."""
    opt = ET.SubElement(root, "option", timestep=fmt(analysis.timestep_s),
                        integrator=analysis.integrator.value, gravity="0 0 0")
    ET.SubElement(opt, "flag", contact="disable")
    return opt


def to_text(root: ET.Element) -> str:
    """Pretty-printed MJCF text."""
    ET.indent(root, space="  ")
    return ET.tostring(root, encoding="unicode") + "\n"
