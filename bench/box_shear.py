"""The bare box by its shell FE reference, with and without the core's transverse shear
(issue 27: the reference the cube's acceptance moves to).

    .venv/bin/python bench/box_shear.py [--fe 16 24 32] [--modes 30]

For the main job's cube (1.145 m, 50 kg per face, the paper's laminate) with a rigid and an
elastic bottom: the first N elastic modes of satsim.theory.cube_fe with DKQ (Kirchhoff) and
with MITC4 (first-order shear, S = laminate.transverse_shear_stiffness, its ribbon entry along
each face's default ``model.cube.ribbon`` axis), each the Richardson value of the ``--fe``
meshes, and the shift. At a fold the shell shares the rotations of the two faces (each face's
slope is then the rotation plus its own shear strain).
"""

from __future__ import annotations

import argparse

import numpy as np
from cube_convergence import RIGID_HZ, scenario

from satsim.modelgen import laminate as lam
from satsim.theory import cube_fe, shell_fe
from satsim.theory.convergence import richardson


def box_modes(joint: str, cells: int, count: int, shear: bool) -> np.ndarray:
    model = scenario(joint, 8, wheels=False, size=1.145, mass=50.0).model
    es = lam.equivalent_shell(model.cube.laminate)
    s = lam.transverse_shear_stiffness(model.cube.laminate) if shear else None
    shell = shell_fe.Shell(es.bending, es.poisson, es.membrane, 50.0 / 1.145**2, shear=s)
    f = cube_fe.cube_modes(cube_fe.spec_from_model(model, shell, cells, wheels=False),
                           count + 6).frequencies_hz
    return f[f > RIGID_HZ][:count]


def converged(joint: str, fe: list[int], count: int, shear: bool) -> np.ndarray:
    vals = {c: box_modes(joint, c, count, shear) for c in fe}
    h = np.array([1.0 / c for c in fe])
    ref = np.array([richardson(h, [vals[c][i] for c in fe]).value for i in range(count)])
    return np.sort(np.where(np.isnan(ref), vals[max(fe)], ref))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fe", type=int, nargs="+", default=[16, 24, 32])
    ap.add_argument("--modes", type=int, default=30)
    args = ap.parse_args()
    for joint in ("rigid", "elastic"):
        k = converged(joint, args.fe, args.modes, shear=False)
        s = converged(joint, args.fe, args.modes, shear=True)
        shift = 100 * (s / k - 1)
        print(f"bare box, {joint} bottom, FE Richardson {'/'.join(map(str, args.fe))}: "
              f"mode, Kirchhoff Hz, with core shear Hz, shift %")
        for i in range(args.modes):
            print(f"  {i + 1:>3} {k[i]:8.2f} {s[i]:8.2f} {shift[i]:+6.1f}")
        band = (k >= 50) & (k <= 200)
        print(f"  modes in 50-200 Hz (Kirchhoff): shift {shift[band].max():+.1f} to "
              f"{shift[band].min():+.1f} %")


if __name__ == "__main__":
    main()
