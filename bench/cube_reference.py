"""Converged FE reference of the cube (satsim.theory.cube_fe): modes and mean accelerations
against the mesh, observed orders and Richardson values.

    .venv/bin/python bench/cube_reference.py [--meshes 8 12 16 24 32] [--modes 30]
        [--skip-frf] [--npz FILE]

Prints, for the bare box with a rigid and with an elastic bottom joint, free-free modes 1..N
(after the six rigid-body modes) at every mesh with the leading part, the observed order and
the Richardson value from the three finest meshes; then, with the scenario's six wheel units,
mean_accel_1_100hz (top, side) for both joints against the mesh (reduced FRF; the direct
solve at the coarsest mesh shows the two agree), and the first mode led by each face.
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace
from pathlib import Path

import numpy as np
from scipy.optimize import linear_sum_assignment

from satsim.modelgen.laminate import equivalent_shell
from satsim.scenario import load_scenario
from satsim.theory import cube_fe as C
from satsim.theory import shell_fe as fe
from satsim.theory.convergence import richardson

ROOT = Path(__file__).resolve().parents[1]
SCENARIOS = {"rigid": ROOT / "scenarios" / "cube_rigid.yaml",
             "elastic": ROOT / "scenarios" / "cube_elastic.yaml"}


def shell_of(model) -> fe.Shell:
    es = equivalent_shell(model.cube.laminate)
    return fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                    mass_per_area=model.cube.plate_mass / model.cube.size**2)


def spec_for(joint: str, cells: int, wheels: bool) -> C.CubeSpec:
    model = load_scenario(SCENARIOS[joint]).model
    return C.spec_from_model(model, shell_of(model), cells, wheels=wheels)


def fmt_order(r) -> str:
    return "   -  " if np.isnan(r.order) else f"{r.order:6.2f}"


def fmt_value(r) -> str:
    return "      -   " if np.isnan(r.value) else f"{r.value:10.4f}"


#: Sample grid per face for matching modes between meshes (MAC of sampled translations).
SAMPLES_PER_FACE = 7
#: Extra modes solved on the coarser meshes, so that a mode that moved past its neighbours
#: still has its partner.
EXTRA_MODES = 12


def matched(reference: np.ndarray, other: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For each column of ``reference`` (sampled shapes), the column of ``other`` it matches
    (Hungarian assignment on the MAC) and that MAC."""
    a = reference / np.linalg.norm(reference, axis=0)
    b = other / np.linalg.norm(other, axis=0)
    mac = (a.T @ b) ** 2
    rows, cols = linear_sum_assignment(-mac)
    order = np.argsort(rows)
    return cols[order], mac[rows[order], cols[order]]


def overlap(a: np.ndarray, b: np.ndarray) -> float:
    """Mean squared cosine of the principal angles between two sampled subspaces (1 = same)."""
    qa, _ = np.linalg.qr(a)
    qb, _ = np.linalg.qr(b)
    return float(np.sum((qa.T @ qb) ** 2) / a.shape[1])


def mode_table(joint: str, meshes: list[int], count: int) -> None:
    runs, times = [], []
    for n in meshes:
        t0 = time.perf_counter()
        spec = spec_for(joint, n, wheels=False)
        system = C.build_system(spec)
        extra = 0 if n == meshes[-1] else EXTRA_MODES
        m = C.cube_modes(spec, count + 6 + extra, system, keep_shapes=True)
        times.append(time.perf_counter() - t0)
        assert np.all(np.abs(m.frequencies_hz[:6]) < C.RIGID_BODY_HZ), m.frequencies_hz[:7]
        samples = C.sample_matrix(system, SAMPLES_PER_FACE) @ m.shapes[:, 6:]
        runs.append((m, samples))
    fine, fine_samples = runs[-1]
    f = np.empty((len(meshes), count))
    worst = np.ones(count)
    fine_groups = [[i - 6 for i in g] for g in fine.groups if g[0] >= 6]
    for i, (m, samples) in enumerate(runs):
        idx, _ = matched(fine_samples[:, :count], samples)
        f[i] = m.frequencies_hz[6:][idx]
        for g in fine_groups:
            g = [j for j in g if j < count]
            if g:
                worst[g] = min(worst[g[0]], overlap(fine_samples[:, g], samples[:, idx[g]]))
    h = 1.0 / np.array(meshes, float)
    size = {i: len(g) for g in fine.groups for i in g}
    print(f"\n## Bare box, {joint} bottom joint: free-free modes (Hz) after 6 rigid-body modes")
    print("times (s): " + ", ".join(f"{n}: {t:.1f}" for n, t in zip(meshes, times)))
    print("coarser meshes matched to the finest by mode shape (MAC of translations sampled at "
          f"{SAMPLES_PER_FACE} x {SAMPLES_PER_FACE} points per face, Hungarian assignment); "
          "'match' = worst overlap of the matched mode (or degenerate group's subspace) over "
          "the meshes")
    head = "".join(f"{n:>10d}" for n in meshes)
    print(f"{'mode':>4} {'mult':>4}{head}  order  Richardson    match  leading part (finest "
          "mesh; degenerate group: group mean) and the largest share one part can hold")
    for j in range(count):
        i = j + 6
        r = richardson(h, f[:, j])
        row = "".join(f"{v:10.3f}" for v in f[:, j])
        print(f"{j + 1:4d} {size[i]:4d}{row} {fmt_order(r)} {fmt_value(r)}  {worst[j]:7.3f}  "
              f"{fine.leading(i)}; one part up to {fine.peak_share[i]:.2f} "
              f"({fine.peak_part[i]})")


def first_led(modes: C.CubeModes, part: str) -> float:
    for i in range(6, len(modes.frequencies_hz)):
        if modes.energy[i].argmax() == modes.part_names.index(part):
            return float(modes.frequencies_hz[i])
    return float("nan")


#: Fine grid for the diagnostic band mean (Hz): peaks narrower than the 1 Hz grid make the
#: 1 Hz-grid mean jump as they move with the mesh; on this grid the mean is smooth.
FINE_STEP_HZ = 0.05


def frf_table(joint: str, meshes: list[int], npz: dict) -> None:
    print(f"\n## Six default wheels, {joint} bottom joint: mean_accel_1_100hz (m/s^2 per N); "
          f"also the same mean on a {FINE_STEP_HZ} Hz grid")
    f = np.arange(1.0, 101.0)
    f_fine = np.arange(1.0, 100.0 + FINE_STEP_HZ / 2, FINE_STEP_HZ)
    rows = []
    for n in meshes:
        spec = spec_for(joint, n, wheels=True)
        t0 = time.perf_counter()
        system = C.build_system(spec)
        basis = C.reduced_basis(spec, system, float(C.FRF_GRID_HZ.max()))
        frf = C.accel_frf(spec, C.FRF_GRID_HZ, "reduced", system=system, basis=basis)
        t_frf = time.perf_counter() - t0
        res = C.resultants(frf[:100])
        top, side = C.band_mean(res[:, 0], f), C.band_mean(res[:, 1], f)
        res_fine = C.resultants(C.accel_frf(spec, f_fine, "reduced", system=system,
                                            basis=basis))
        top_f, side_f = C.band_mean(res_fine[:, 0], f_fine), C.band_mean(res_fine[:, 1], f_fine)
        modes = C.cube_modes(spec, 6 + 6 * len(spec.wheels) + 40, system)
        led = {p: first_led(modes, p) for p in ("bottom", "top", "side_x1")}
        rows.append((n, top, side, top_f, side_f, led))
        npz[f"{joint}_{n}_frf"] = frf
        print(f"  cells {n:3d}: top {top:.7f}  side {side:.7f}  (fine grid: top {top_f:.7f}  "
              f"side {side_f:.7f});  1-200 Hz reduced FRF {t_frf:.1f} s; first mode led by "
              f"bottom {led['bottom']:.3f} Hz, top {led['top']:.3f} Hz, +x side "
              f"{led['side_x1']:.3f} Hz")
    h = 1.0 / np.array([r[0] for r in rows], float)
    for k, name in ((1, "top"), (2, "side"), (3, "top, fine grid"), (4, "side, fine grid")):
        r = richardson(h, np.array([row[k] for row in rows]))
        value = "-" if np.isnan(r.value) else f"{r.value:.7f}"
        print(f"  {name}: observed order {fmt_order(r).strip()}, Richardson {value}")
    for part in ("top", "side_x1"):
        r = richardson(h, np.array([row[5][part] for row in rows]))
        print(f"  first {part}-led mode: order {fmt_order(r).strip()}, Richardson "
              f"{fmt_value(r).strip()} Hz")
    # the reduced FRF against the direct solve at the coarsest mesh, whole 1..100 Hz grid
    n = meshes[0]
    spec = spec_for(joint, n, wheels=True)
    system = C.build_system(spec)
    t0 = time.perf_counter()
    direct = C.accel_frf(spec, C.FRF_GRID_HZ, "direct", system=system)
    t_d = time.perf_counter() - t0
    reduced = C.accel_frf(spec, C.FRF_GRID_HZ, "reduced", system=system)
    err = np.max(np.abs(reduced - direct) / np.abs(direct).max(axis=0))
    md = C.resultants(direct[:100])
    print(f"  check at {n} cells, 1-200 Hz: direct solve {t_d:.1f} s; reduced - direct <= "
          f"{err:.1e} of each output's peak; direct mean top {C.band_mean(md[:, 0], f):.7f} "
          f"side {C.band_mean(md[:, 1], f):.7f}")


def drill_sensitivity(cells: int) -> None:
    print(f"\n## Drilling penalty 1e-3 vs 1e-4 of G t ({cells} cells, bare box, 30 modes; "
          "six wheels, mean accelerations)")
    for joint in ("rigid", "elastic"):
        base = spec_for(joint, cells, wheels=False)
        soft = replace(base, shell=replace(base.shell, drill_factor=1e-4))
        fa = C.cube_modes(base, 36).frequencies_hz[6:]
        fb = C.cube_modes(soft, 36).frequencies_hz[6:]
        wa = spec_for(joint, cells, wheels=True)
        wb = replace(wa, shell=replace(wa.shell, drill_factor=1e-4))
        ma, mb = C.mean_accel_1_100hz(wa, "reduced"), C.mean_accel_1_100hz(wb, "reduced")
        print(f"  {joint}: max |f(1e-3)/f(1e-4) - 1| = {np.max(np.abs(fa / fb - 1)):.2e}; "
              f"mean accel top {ma['top'] / mb['top'] - 1:+.2e}, "
              f"side {ma['side'] / mb['side'] - 1:+.2e}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--meshes", type=int, nargs="+", default=[8, 12, 16, 24, 32])
    ap.add_argument("--modes", type=int, default=30)
    ap.add_argument("--skip-frf", action="store_true")
    ap.add_argument("--drill-cells", type=int, default=16)
    ap.add_argument("--npz", type=Path, default=None, help="save the 1-200 Hz FRFs here")
    args = ap.parse_args()
    t0 = time.perf_counter()
    for joint in ("rigid", "elastic"):
        mode_table(joint, args.meshes, args.modes)
    npz: dict = {"frequencies_hz": C.FRF_GRID_HZ}
    if not args.skip_frf:
        for joint in ("rigid", "elastic"):
            frf_table(joint, args.meshes, npz)
        drill_sensitivity(args.drill_cells)
    if args.npz:
        np.savez(args.npz, **npz)
    print(f"\ntotal {time.perf_counter() - t0:.0f} s")


if __name__ == "__main__":
    main()
