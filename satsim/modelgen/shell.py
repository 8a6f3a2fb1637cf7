"""MJCF pieces of a shell over vertex bodies: the membrane flex and the bending tendons.

The flex carries the membrane only (``elastic2d="stretch"``: MuJoCo's 2D stretching is the
constant-strain triangle in plane stress, equal to it to 1e-9 in tests), the vertex masses sit
on the bodies, and the bending energy of ``satsim.modelgen.bending`` becomes fixed tendons on
the vertices' slide joints: a term 1/2 k (c . u)^2 is a tendon of length c . q (q the slide
displacements; springlength 0) with stiffness k and damping beta k.

Damping model: stiffness-proportional (beta) on the whole bending energy (curvature and
dispersion terms: C = beta K_bending, so zeta = pi beta f for bending modes whatever the
mesh); the membrane is undamped. Against MuJoCo's own flex bending with flex damping beta on
the same mesh the explicit step limit is 1.4-2.5x larger (tests/validation/test_plate_modes.py); leaving
the dispersion terms undamped would gain another 5-35 % but lower zeta by their energy share
(2-12 % at 10 cells).
"""

from __future__ import annotations

import xml.etree.ElementTree as ET
from collections.abc import Callable

import numpy as np

from satsim.modelgen.bending import BendingTerm
from satsim.modelgen.laminate import EquivalentShell
from satsim.modelgen.mjcf import fmt

#: Flex (membrane) damping, s. The membrane is undamped in satsim's damping model (plate
#: damping is stiffness-proportional on the bending energy only); damping its top in-plane
#: mesh modes would halve the explicit step limit. MuJoCo (4.0.1, 4.2.0) warns that a stretch-only flex
#: without damping "has no passive forces" (it has), so the flex gets this nil value:
#: zeta = pi f 1e-12 is below 1e-8 at the highest in-plane mode.
MEMBRANE_DAMPING_S = 1e-12

#: Joint suffixes by term axis: slides; a plate's hinges phi_x, phi_z (modelgen.mindlin); a
#: box vertex's hinges about world x, y, z (modelgen.cube).
_AXES = ("x", "y", "z", "px", "pz", "rx", "ry", "rz")


def add_membrane_flex(deformable: ET.Element, name: str, *, bodies: list[str], vertex: list[str],
                      triangles: np.ndarray, shell: EquivalentShell, radius: float,
                      rgba: str, flex_bending_beta: float | None = None) -> ET.Element:
    """A ``<flex dim="2">`` over ``bodies`` (one per vertex; "world" with a position in
    ``vertex`` for pinned ones) with the shell's membrane stiffness and no bending.

    ``flex_bending_beta``: for comparisons only (tests, bench, docs/flex_bending.md), MuJoCo's
    own flex bending instead (``elastic2d="both"``, flex damping beta on all of it).
    """
    flex = ET.SubElement(deformable, "flex", name=name, dim="2", radius=fmt(radius),
                         body=" ".join(bodies), vertex=" ".join(vertex),
                         element=" ".join(str(int(v)) for v in np.asarray(triangles).ravel()),
                         rgba=rgba)
    ET.SubElement(flex, "contact", contype="0", conaffinity="0", selfcollide="none")
    own = flex_bending_beta is not None
    ET.SubElement(flex, "elasticity", young=fmt(shell.young), poisson=fmt(shell.poisson),
                  thickness=fmt(shell.thickness),
                  damping=fmt(flex_bending_beta if own else MEMBRANE_DAMPING_S),
                  elastic2d="both" if own else "stretch")
    return flex


def add_bending_tendons(tendons: ET.Element, terms: list[BendingTerm], *,
                        joint: Callable[[int, str], str | list[tuple[str, float]]], beta: float,
                        prefix: str = "bend") -> int:
    """Fixed tendons ``<prefix><r>`` realising ``terms`` on the slide joints ``joint(v, axis)``.

    Args:
      tendons: the MJCF ``<tendon>`` element.
      terms: rank-one terms (vertex indices as the mesh numbers them).
      joint: name of vertex v's slide joint along "x", "y" or "z"; or, for a vertex carried
        by a rigid body, [(joint, weight)]: its displacement along that axis as a linear
        combination of the body's slide and hinge joints (exact to first order).
      beta: stiffness-proportional damping (s): each tendon's damping is beta k.
    Returns:
      the number of tendons written.
    """
    names: dict[tuple[int, int], str | list] = {}  # asked for once per (vertex, axis)
    for r, term in enumerate(terms):
        el = ET.SubElement(tendons, "fixed", name=f"{prefix}{r}", stiffness=fmt(term.stiffness),
                           damping=fmt(beta * term.stiffness), springlength="0")
        combined: dict[str, float] = {}  # a carrier's joints can appear for several vertices
        for key, c in zip(zip(term.vertices.tolist(), term.axes.tolist()), term.coef.tolist()):
            name = names.get(key)
            if name is None:
                name = names[key] = joint(key[0], _AXES[key[1]])
            if isinstance(name, str):
                combined[name] = combined.get(name, 0.0) + c
            else:
                for j, w in name:
                    combined[j] = combined.get(j, 0.0) + c * w
        for name, c in combined.items():
            ET.SubElement(el, "joint", joint=name, coef=repr(c))  # as fmt: repr round-trips
    return len(terms)
