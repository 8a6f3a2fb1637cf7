"""The Mindlin triangle of satsim.modelgen.mindlin on satsim's plate mesh, without MuJoCo, and
its shear stabilisation (issue 27, lead (b)).

    .venv/bin/python bench/mindlin_triangle.py [--cells 12 24]

The element (satsim.modelgen.mindlin.triangle_stiffness) is assembled in numpy on the
generator's own near-equilateral mesh (the "free" layout, supports applied to its boundary
vertices), area-lumped masses, no rotary inertia: the accuracy of the element alone, for any
``--alpha`` (the Lyly-Stenberg weight; 0: the plain element, which locks as S grows). Percent error of the first six modes against the MITC4 reference
(satsim.theory.mindlin_plate), the paper's 1 m, 50 kg plate and a 0.7 x 0.5 m, 12 kg one, with
the paper's core and with S x 1e6 (the Kirchhoff limit: shear locking shows there).
"""

from __future__ import annotations

import argparse

import numpy as np
import scipy.sparse as sp

from satsim.modelgen import laminate as lam
from satsim.modelgen.mindlin import STABILISATION, triangle_stiffness
from satsim.modelgen.plate_mesh import plate_mesh, recommended_mesh
from satsim.scenario.schema import Laminate
from satsim.theory import fe_solve
from satsim.theory import mindlin_plate as mp

EDGES = {"simply_supported": "ss_hard", "clamped": "clamped", "free": "free"}
#: Stabilisation weight (``--alpha``; the generator's STABILISATION); 0 is the plain element.
ALPHA = STABILISATION


def modes(a: float, b: float, mass: float, boundary: str, cells: int, scale: float) -> np.ndarray:
    shell = lam.equivalent_shell(Laminate())
    sx, sz = (scale * s for s in lam.transverse_shear_stiffness(Laminate()))
    D = mp.isotropic_d(shell.bending, shell.poisson)
    nx, ny = recommended_mesh(a, b, "free", cells=cells)
    mesh = plate_mesh(a, b, nx, ny, "free", mass / (a * b))
    v, tri = mesh.vertices, mesh.triangles
    n = len(v)
    K = sp.lil_matrix((3 * n, 3 * n))
    M = np.zeros(3 * n)
    for t in tri:
        ke = triangle_stiffness(v[t], D, sx, sz, alpha=ALPHA)
        dofs = np.array([3 * i + c for i in t for c in range(3)])
        K[np.ix_(dofs, dofs)] += ke
        area = 0.5 * abs(np.linalg.det(np.array([v[t[1]] - v[t[0]], v[t[2]] - v[t[0]]])))
        M[3 * t] += mass / (a * b) * area / 3
    tol = 1e-9 * max(a, b)
    on_x = (np.abs(v[:, 0]) < tol) | (np.abs(v[:, 0] - a) < tol)
    on_z = (np.abs(v[:, 1]) < tol) | (np.abs(v[:, 1] - b) < tol)
    held = set()
    if boundary in ("simply_supported", "clamped"):
        for i in np.flatnonzero(on_x | on_z):
            held.add(3 * int(i))
        if boundary == "clamped":
            held.update(3 * int(i) + c for i in np.flatnonzero(on_x | on_z) for c in (1, 2))
        else:  # hard support: the rotation about the edge's normal
            held.update(3 * int(i) + 2 for i in np.flatnonzero(on_x))
            held.update(3 * int(i) + 1 for i in np.flatnonzero(on_z))
    keep = np.array(sorted(set(range(3 * n)) - held))
    Kk = fe_solve.restrict(K.tocsr(), keep)
    Mk = fe_solve.restrict(sp.diags(M), keep)
    f = fe_solve.modes(Kk, Mk, 10)[0]
    return f[f > 1.0][:6]


def main() -> None:
    global ALPHA
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--cells", type=int, nargs="+", default=[12, 24])
    ap.add_argument("--alpha", type=float, default=ALPHA)
    args = ap.parse_args()
    ALPHA = args.alpha
    print(f"stabilisation alpha {ALPHA:g}")
    shell = lam.equivalent_shell(Laminate())
    sx, sz = lam.transverse_shear_stiffness(Laminate())
    for a, b, mass in ((1.0, 1.0, 50.0), (0.7, 0.5, 12.0)):
        for scale in (1.0, 1e6):
            p = mp.MindlinPlate(a, b, mp.isotropic_d(shell.bending, shell.poisson), scale * sx,
                                scale * sz, mass / (a * b))
            label = "core" if scale == 1.0 else "S x 1e6"
            for boundary, edge in EDGES.items():
                ref = mp.converged_frequencies(p, (edge,) * 4,
                                               skip_below_hz=1.0 if edge == "free" else None)
                for cells in args.cells:
                    err = 100 * (modes(a, b, mass, boundary, cells, scale) / ref - 1)
                    print(f"{a} x {b} m {label:<8} {boundary:<17} {cells:>3} cells: "
                          + " ".join(f"{e:+6.2f}" for e in err)
                          + f"   max {np.max(np.abs(err)):5.2f} %", flush=True)


if __name__ == "__main__":
    main()
