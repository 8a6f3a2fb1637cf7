"""The MuJoCo cube against the mesh and against the converged shell FE reference (issue 13).

    .venv/bin/python bench/cube_convergence.py [--cells 8 10 12 16] [--fe 32 40 48]
        [--fe-means 16 24 32] [--modes 30] [--size 1.145 --plate-mass 50]

For the bare box (``model.wheels: []``) with a rigid and with an elastic bottom joint: the
first N non-rigid modes of satsim's MuJoCo model at each ``--cells`` and of the FE reference
(satsim.theory.cube_fe) at each ``--fe`` mesh, the FE's Richardson value (three finest
meshes, sorted) as the converged reference, and the largest |error| of the sorted spectra
against it. The default FE meshes are 32/40/48: between 16 and 32 quads a pair and a single
mode of the elastic box (27-29, ~161 Hz) change order, which spoils a Richardson value taken
index by index over 16/24/32.
With the scenario's six wheel units: ``mean_accel_1_100hz`` (top, side; frequency-domain FRF
on the 1 Hz grid) against cells for both joints, its observed order and Richardson value, the
FE's, and the elastic-vs-rigid reductions. Other sizes and masses (never tuned to the shipped
cube) with ``--size``/``--plate-mass``. Prints one table per quantity; timings per model.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from satsim.analysis.frf import band_mean
from satsim.modelgen.laminate import equivalent_shell
from satsim.pipeline.frf import build, run_case
from satsim.scenario import load_raw, validate
from satsim.simulation import linear
from satsim.theory import cube_fe, shell_fe
from satsim.theory.convergence import richardson

ROOT = Path(__file__).resolve().parents[1]
RIGID_HZ = 0.5  # rigid-body modes and free wheel spins lie below this
GRID = "{spacing: linear, start_hz: 1.0, stop_hz: 100.0, count: 100}"


def scenario(joint: str, cells: int, *, wheels: bool, size: float, mass: float):
    sets = [f"model.cube.cells={cells}", f"model.cube.size={size}",
            f"model.cube.plate_mass={mass}", "analysis.method=frequency_domain",
            f"analysis.frequencies_hz={GRID}"]
    if not wheels:
        sets.append("model.wheels=[]")
    return validate(load_raw(ROOT / "scenarios" / f"cube_{joint}.yaml", sets))


def mujoco_modes(joint: str, cells: int, count: int, **kw) -> np.ndarray:
    _, _, lin = build(scenario(joint, cells, wheels=False, **kw))
    f = linear.modes(lin, count + 12).frequencies_hz
    return f[f > RIGID_HZ][:count]


def mujoco_means(joint: str, cells: int, **kw) -> dict[str, float]:
    case = run_case(scenario(joint, cells, wheels=True, **kw))
    f = case.frf.freqs_hz
    return {s: band_mean(f, np.abs(case.frf.output(f"accel_{s}").response), 1.0, 100.0)
            for s in ("top", "side")}


def fe_spec(joint: str, cells: int, *, wheels: bool, size: float, mass: float):
    model = scenario(joint, 8, wheels=wheels, size=size, mass=mass).model
    es = equivalent_shell(model.cube.laminate)
    shell = shell_fe.Shell(bending=es.bending, poisson=es.poisson, membrane=es.membrane,
                           mass_per_area=mass / size**2)
    return cube_fe.spec_from_model(model, shell, cells, wheels=wheels)


def fe_modes(joint: str, cells: int, count: int, **kw) -> np.ndarray:
    f = cube_fe.cube_modes(fe_spec(joint, cells, wheels=False, **kw), count + 6).frequencies_hz
    return f[f > RIGID_HZ][:count]


def fe_means(joint: str, cells: int, **kw) -> dict[str, float]:
    return cube_fe.mean_accel_1_100hz(fe_spec(joint, cells, wheels=True, **kw),
                                      method="reduced")


def timed(fn, *args, **kw):
    t = time.perf_counter()
    out = fn(*args, **kw)
    return out, time.perf_counter() - t


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--cells", type=int, nargs="+", default=[8, 10, 12, 16])
    ap.add_argument("--fe", type=int, nargs="+", default=[32, 40, 48])
    ap.add_argument("--fe-means", type=int, nargs="+", default=[16, 24, 32])
    ap.add_argument("--modes", type=int, default=30)
    ap.add_argument("--size", type=float, default=1.145)
    ap.add_argument("--plate-mass", type=float, default=50.0)
    ap.add_argument("--skip-means", action="store_true")
    args = ap.parse_args()
    kw = {"size": args.size, "mass": args.plate_mass}
    n = args.modes
    print(f"cube {args.size} m, {args.plate_mass} kg per plate; MuJoCo cells {args.cells}, "
          f"FE quads per edge {args.fe}")
    for joint in ("rigid", "elastic"):
        fe = {}
        for c in args.fe:
            fe[c], t = timed(fe_modes, joint, c, n, **kw)
            print(f"  FE {joint} {c:>2} quads: {t:5.1f} s")
        h = np.array([1.0 / c for c in args.fe])
        ref = np.array([richardson(h, [fe[c][i] for c in args.fe]).value for i in range(n)])
        order = np.array([richardson(h, [fe[c][i] for c in args.fe]).order for i in range(n)])
        ref = np.where(np.isnan(ref), fe[max(args.fe)], ref)  # non-monotone: finest mesh
        order = order[np.argsort(ref)]
        ref = np.sort(ref)
        mj = {}
        for c in args.cells:
            mj[c], t = timed(mujoco_modes, joint, c, n, **kw)
            print(f"  MuJoCo {joint} {c:>2} cells: {t:5.1f} s")
        print(f"\nbare box, {joint} bottom: modes 1-{n} (Hz); error vs the FE Richardson value")
        head = "  mode  FE-ref (order)  " + "  ".join(f"MJ{c:>2} err%" for c in args.cells)
        print(head)
        for i in range(n):
            cols = "  ".join(f"{mj[c][i]:7.2f} {100 * (mj[c][i] / ref[i] - 1):+5.2f}"
                             for c in args.cells)
            print(f"  {i + 1:>4}  {ref[i]:8.2f} ({order[i]:4.2f})  {cols}")
        worst = {c: float(np.max(np.abs(mj[c] / ref - 1))) for c in args.cells}
        print(f"  max |error| over modes 1-{n}: "
              + ", ".join(f"{c} cells {100 * w:.2f} %" for c, w in worst.items()))
        mh = np.array([1.0 / c for c in args.cells])
        orders = [richardson(mh, [mj[c][i] for c in args.cells]).order for i in range(n)]
        print(f"  MuJoCo observed order (three finest): median {np.nanmedian(orders):.2f}")
    if args.skip_means:
        return
    print("\nmean_accel_1_100hz with the six wheel units (m/s^2 per N)")
    means: dict[str, dict[int, dict[str, float]]] = {}
    ref_means: dict[str, dict[str, float]] = {}
    for joint in ("rigid", "elastic"):
        means[joint] = {}
        for c in args.cells:
            means[joint][c], t = timed(mujoco_means, joint, c, **kw)
            print(f"  MuJoCo {joint} {c:>2} cells: top {means[joint][c]['top']:.6f} side "
                  f"{means[joint][c]['side']:.6f}  ({t:.1f} s)")
        fe_vals = {}
        for c in args.fe_means:
            fe_vals[c], t = timed(fe_means, joint, c, **kw)
            print(f"  FE     {joint} {c:>2} quads: top {fe_vals[c]['top']:.6f} side "
                  f"{fe_vals[c]['side']:.6f}  ({t:.1f} s)")
        h = np.array([1.0 / c for c in args.fe_means])
        ref_means[joint] = {}
        for s in ("top", "side"):
            r = richardson(h, [fe_vals[c][s] for c in args.fe_means])
            ref_means[joint][s] = (r.value if np.isfinite(r.value)
                                   else fe_vals[max(args.fe_means)][s])
            mr = richardson(np.array([1.0 / c for c in args.cells]),
                            [means[joint][c][s] for c in args.cells])
            errs = ", ".join(f"{c}: {100 * (means[joint][c][s] / ref_means[joint][s] - 1):+.2f} %"
                             for c in args.cells)
            print(f"  {joint} {s}: FE reference {ref_means[joint][s]:.6f} (FE order "
                  f"{r.order:.2f}); MuJoCo order {mr.order:.2f}, Richardson {mr.value:.6f}; "
                  f"MuJoCo error {errs}")
    for s in ("top", "side"):
        ref_red = 100 * (1 - ref_means["elastic"][s] / ref_means["rigid"][s])
        mj_red = ", ".join(
            f"{c}: {100 * (1 - means['elastic'][c][s] / means['rigid'][c][s]):.1f} %"
            for c in args.cells)
        print(f"  reduction elastic vs rigid, {s}: FE reference {ref_red:.1f} %; MuJoCo {mj_red}")


if __name__ == "__main__":
    main()
