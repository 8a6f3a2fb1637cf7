"""MuJoCo's native 2D flex bending (4.2's CR1) against satsim's bending tendons (issue 26).

    .venv/bin/python bench/native_bending.py [--fe 32 40 48] [--repeats 5] [--skip-box]

At the default meshes (plates 24 cells, the cube 12), percent error of the first six elastic
plate-normal modes of
- NAFEMS FV12 (free 10 m steel plate) against Leissa's Kirchhoff values,
- the paper's free 1 m, 50 kg plate against Ritz (satsim.theory.plate),
- a held-out 0.7 x 0.5 m, 12 kg paper-laminate plate simply supported (Navier) and clamped
  (Ritz),
with ``elastic2d="both"`` (MuJoCo's bending, flex damping beta) and with satsim's tendons,
each with its explicit Euler step limit; then the bare box (no wheels) with a rigid and an
elastic bottom, first 30 elastic modes against the shell FE reference's Richardson value
(satsim.theory.cube_fe, sorted, as bench/cube_convergence.py), and ``mj_step`` of the main
job's 12-cell cube (wheels included) with each bending, alternated ``--repeats`` times, the
fastest of each. Run it with nothing else on the machine.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import mujoco
import numpy as np
from cube_convergence import RIGID_HZ, fe_modes, scenario
from plate_bending import FV12_LEISSA_LAMBDA, plate_normal_modes

from satsim.modelgen import laminate as lam
from satsim.modelgen.cube import cube_mjcf
from satsim.scenario import load_raw, validate
from satsim.scenario.load import load_scenario
from satsim.scenario.schema import Analysis, Integrator, Laminate, Plate, PlateModel
from satsim.simulation import linear, stability
from satsim.simulation.plant import compile_plant
from satsim.theory import plate as theory
from satsim.theory.convergence import richardson

ROOT = Path(__file__).resolve().parents[1]
HELD_OUT = (0.7, 0.5, 12.0)  # size (m) and mass (kg): no shipped plate has it
ANALYSIS = Analysis(method="frequency_domain", frequencies_hz=[10.0], timestep_s=1e-7,
                    integrator="Euler")


def plate(size, mass, boundary, laminate=None) -> PlateModel:
    return PlateModel(kind="plate", plate=Plate(size=list(size), mass=mass, boundary=boundary,
                                                laminate=laminate or Laminate()))


def plate_cases() -> list[tuple[str, PlateModel, np.ndarray, int]]:
    """(label, model, reference Hz, rigid modes to skip)."""
    fv12 = load_scenario(ROOT / "scenarios" / "nafems_fv12.yaml").model
    fv12 = fv12.model_copy(update={"plate": fv12.plate.model_copy(update={"mesh": None})})
    s = lam.equivalent_shell(fv12.plate.laminate)
    leissa = FV12_LEISSA_LAMBDA / (2 * np.pi * 100.0) * np.sqrt(s.bending / 400.0)
    paper = lam.equivalent_shell(Laminate())
    cases = [("FV12 free 10 m steel (Leissa)", fv12, leissa, 3)]
    free = plate((1.0, 1.0), 50.0, "free")
    cases.append(("paper 1 m 50 kg free (Ritz)", free, theory.kirchhoff_frequencies(
        1.0, 1.0, paper.bending, paper.poisson, 50.0, boundary="free"), 3))
    a, b, m = HELD_OUT
    for boundary in ("simply_supported", "clamped"):
        ref = theory.kirchhoff_frequencies(a, b, paper.bending, paper.poisson, m / (a * b),
                                           boundary=boundary)
        cases.append((f"{a}x{b} m {m:g} kg {boundary}", plate((a, b), m, boundary), ref, 0))
    return cases


def box_modes(joint: str, native: bool, count: int) -> np.ndarray:
    sc = scenario(joint, 12, wheels=False, size=1.145, mass=50.0)
    lin = linear.linearize(compile_plant(cube_mjcf(sc.model, sc.analysis, name="nb",
                                                   native_bending=native)))
    f = linear.modes(lin, count + 12).frequencies_hz
    return f[f > RIGID_HZ][:count]


def fe_reference(joint: str, fe: list[int], count: int) -> np.ndarray:
    vals = {c: fe_modes(joint, c, count, size=1.145, mass=50.0) for c in fe}
    h = np.array([1.0 / c for c in fe])
    ref = np.array([richardson(h, [vals[c][i] for c in fe]).value for i in range(count)])
    return np.sort(np.where(np.isnan(ref), vals[max(fe)], ref))


def step_costs(repeats: int, nstep: int = 300) -> None:
    sc = validate(load_raw(ROOT / "scenarios" / "cube_elastic.yaml"))
    models = {}
    for native in (False, True):
        plant = compile_plant(cube_mjcf(sc.model, sc.analysis, name="nb", native_bending=native))
        lim = stability.step_limit(linear.linearize(plant), Integrator.EULER)
        models[native] = (plant.model, mujoco.MjData(plant.model), lim.limit_s)
    best = {k: np.inf for k in models}
    for _ in range(repeats):
        for native, (m, d, _) in models.items():
            t = time.perf_counter()
            mujoco.mj_step(m, d, nstep)
            best[native] = min(best[native], (time.perf_counter() - t) / nstep)
    print(f"\nmj_step, main job's cube (12 cells, wheels; fastest of {repeats} x {nstep} steps)")
    for native, (m, _, limit) in models.items():
        name = "MuJoCo CR1 bending" if native else "satsim tendons"
        print(f"  {name:<20} nv {m.nv}  tendons {m.ntendon:>6}  {best[native] * 1e3:6.2f} ms/step"
              f"  Euler limit {limit:.3g} s  ->  {best[native] / limit * 1e-3:6.2f} ms per ms "
              f"simulated")
    print(f"  step ratio CR1 / tendons {best[True] / best[False]:.2f}; cost per simulated "
          f"second ratio {best[True] / models[True][2] / (best[False] / models[False][2]):.2f}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fe", type=int, nargs="+", default=[32, 40, 48])
    ap.add_argument("--modes", type=int, default=30)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--skip-box", action="store_true")
    args = ap.parse_args()
    print(f"MuJoCo {mujoco.__version__}; percent error of the first six elastic plate-normal "
          f"modes; Euler step limit")
    for label, model, ref, skip in plate_cases():
        print(label)
        for native in (True, False):
            f, dt = plate_normal_modes(model, ANALYSIS, flex_bending=native, skip=skip)
            err = 100 * (f / ref - 1)
            name = "MuJoCo CR1" if native else "satsim"
            print(f"  {name:<11} {' '.join(f'{e:+6.2f}' for e in err)}   max "
                  f"{np.max(np.abs(err)):5.2f} %   dt_Euler {dt:.3g} s")
    if not args.skip_box:
        for joint in ("rigid", "elastic"):
            ref = fe_reference(joint, args.fe, args.modes)
            print(f"bare box, {joint} bottom, 12 cells: first {args.modes} elastic modes vs FE "
                  f"Richardson ({'/'.join(map(str, args.fe))} quads)")
            for native in (True, False):
                err = 100 * (box_modes(joint, native, args.modes) / ref - 1)
                worst = int(np.argmax(np.abs(err)))
                name = "MuJoCo CR1" if native else "satsim"
                print(f"  {name:<11} max |error| {abs(err[worst]):5.2f} % (mode {worst + 1}, "
                      f"{ref[worst]:.1f} Hz), median {np.median(np.abs(err)):.2f} %; modes 1-6 "
                      + " ".join(f"{e:+.2f}" for e in err[:6]))
    step_costs(args.repeats)


if __name__ == "__main__":
    main()
