"""Plates with transverse shear (``shear: first_order``: Mindlin triangles over deflection and
rotation joints) against the shear-deformable reference (issue 27).

    .venv/bin/python bench/plate_shear.py [--rotary 1 4 16]

For the paper's 1 m, 50 kg sandwich and a held-out 0.7 x 0.5 m, 12 kg one, at the default
24 cells: percent error of the first six plate-normal modes against the converged MITC4
reference (satsim.theory.mindlin_plate, hard simple support = w and the tangential rotation
held, clamped, free, and the paper's 60 normal edge springs at their perimeter points), for
each rotary-inertia scale (``model.plate.rotary_inertia_scale``), with the Euler step limit; then
the Kirchhoff model (``shear: kirchhoff``) against the same reference.
"""

from __future__ import annotations

import argparse

import numpy as np
from plate_bending import plate_normal_modes

from satsim.modelgen import laminate as lam
from satsim.scenario.schema import Analysis, ElasticEdges, Laminate, Plate, PlateModel
from satsim.theory import mindlin_plate as mp

ANALYSIS = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                    integrator="Euler")
PLATES = ((1.0, 1.0, 50.0), (0.7, 0.5, 12.0))
BOUNDARIES = {"simply_supported": "ss_hard", "clamped": "clamped", "free": "free",
              "elastic": "free"}


def perimeter_springs(a: float, b: float, count: int, k: float) -> list:
    """``count`` springs of ``k`` at (j + 1/2) P / count by arc length from (0, 0),
    counter-clockwise (as satsim spreads the paper's edge springs, before snapping)."""
    out = []
    for j in range(count):
        s = (j + 0.5) * 2 * (a + b) / count
        if s < a:
            x, z = s, 0.0
        elif s < a + b:
            x, z = a, s - a
        elif s < 2 * a + b:
            x, z = 2 * a + b - s, b
        else:
            x, z = 0.0, 2 * (a + b) - s
        out.append((x, z, k))
    return out


def reference(a: float, b: float, mass: float, boundary: str) -> np.ndarray:
    shell = lam.equivalent_shell(Laminate())
    sx, sz = lam.transverse_shear_stiffness(Laminate())
    p = mp.MindlinPlate(a, b, mp.isotropic_d(shell.bending, shell.poisson), sx, sz,
                        mass / (a * b))
    springs = ()
    if boundary == "elastic":
        e = ElasticEdges()
        springs = perimeter_springs(a, b, e.normal_points, e.normal_stiffness / e.normal_points)
    skip = 1.0 if boundary == "free" else None
    return mp.converged_frequencies(p, (BOUNDARIES[boundary],) * 4, springs=springs,
                                    skip_below_hz=skip)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rotary", type=float, nargs="+", default=[1.0, 4.0, 16.0])
    args = ap.parse_args()
    print("percent error of the first six plate-normal modes vs the MITC4 reference; "
          "Euler step limit")
    for a, b, mass in PLATES:
        for boundary in BOUNDARIES:
            ref = reference(a, b, mass, boundary)
            print(f"{a} x {b} m, {mass:g} kg, {boundary}: reference "
                  + " ".join(f"{f:.2f}" for f in ref) + " Hz")
            skip = 3 if boundary == "free" else 0
            rows = [("kirchhoff", None)] + [("first_order", r) for r in args.rotary]
            for shear, ratio in rows:
                extra = {"rotary_inertia_scale": ratio} if ratio is not None else {}
                model = PlateModel(kind="plate", plate=Plate(size=[a, b], mass=mass,
                                                             boundary=boundary, shear=shear,
                                                             **extra))
                f, dt = plate_normal_modes(model, ANALYSIS, flex_bending=False, skip=skip)
                err = 100 * (f / ref - 1)
                label = "kirchhoff" if ratio is None else f"mindlin, rotary x{ratio:g}"
                print(f"  {label:<24} {' '.join(f'{e:+6.2f}' for e in err)}   max "
                      f"{np.max(np.abs(err)):5.2f} %   dt_Euler {dt:.3g} s")


if __name__ == "__main__":
    main()
